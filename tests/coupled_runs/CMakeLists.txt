# The two-way coupling: closure evaluation per fluid step, the coupling stages of the run driver,
# and the fast verification cases through the full coupled driver (cases/verification).
fluidbed_add_test_suite(coupled_runs
  SOURCES test_closure_evaluation.cpp test_pipeline.cpp test_verification.cpp test_averaging.cpp
  LIBRARIES fluidbed_run fluidbed_coupling fluidbed_io)
add_dependencies(test_coupled_runs fluidbed_standard_plugins)
