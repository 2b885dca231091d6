# Mixing entropy, t95, Lacey index, bed height, orientation statistics, the
# observables of the error budget.
fluidbed_add_core_module(analysis
  SOURCES mixing.cpp bed_statistics.cpp observables.cpp
  DEPENDS fluidbed_common Eigen3::Eigen)
