# Sweeps of `fluidbed compare`: the sweep file, running the runs as processes (here, or as Slurm
# job arrays), the results table, the error budget, the
# stability map of `fluidbed stress`.
fluidbed_add_core_module(sweep
  SOURCES sweep.cpp runner.cpp slurm.cpp table.cpp accuracy.cpp stress.cpp
  DEPENDS fluidbed_analysis fluidbed_run fluidbed_case fluidbed_registry fluidbed_io fluidbed_common nlohmann_json::nlohmann_json spdlog::spdlog)
