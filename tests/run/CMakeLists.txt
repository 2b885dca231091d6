# The run driver and the `run` / `mixing` commands, end to end through the fluidbed executable.
fluidbed_add_test_suite(run
  SOURCES test_run.cpp test_stages.cpp test_signals.cpp
  LIBRARIES fluidbed_run fluidbed_io fluidbed_analysis)
add_dependencies(test_run fluidbed)
target_compile_definitions(test_run PRIVATE FLUIDBED_CLI="$<TARGET_FILE:fluidbed>")
