# The simulation driver: case -> bed -> pipeline -> time loop with outputs, checkpoints and resume.
fluidbed_add_core_module(run
  SOURCES initial_bed.cpp checkpoint.cpp stop_signals.cpp driver.cpp benchmark.cpp
  DEPENDS fluidbed_pipeline fluidbed_coupling fluidbed_registry fluidbed_io fluidbed_analysis fluidbed_dem fluidbed_case fluidbed_particles fluidbed_common OpenMP::OpenMP_CXX)
