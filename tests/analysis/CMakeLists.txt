fluidbed_add_test_suite(analysis
  SOURCES test_mixing.cpp test_bed_statistics.cpp test_observables.cpp
  LIBRARIES fluidbed_analysis)
