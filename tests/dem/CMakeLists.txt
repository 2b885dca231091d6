# DEM verification (analytic references) and engine behaviour; fast, in the default suite.
fluidbed_add_test_suite(dem
  SOURCES test_segments.cpp test_collisions.cpp test_engine.cpp test_bed_generator.cpp test_lid.cpp
  LIBRARIES fluidbed_dem)
