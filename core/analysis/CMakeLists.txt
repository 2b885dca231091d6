# Mixing entropy, t95, Lacey index, bed height, orientation statistics.
fluidbed_add_core_module(analysis
  SOURCES mixing.cpp bed_statistics.cpp
  DEPENDS fluidbed_common Eigen3::Eigen)
