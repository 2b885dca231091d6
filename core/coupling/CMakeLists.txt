# The coupling: void fraction and exchange deposition, interpolation to particles (the grid
# kernels), the closure evaluation per fluid step, and the coupling stages of the run driver
# (deposition -> fluid step -> interpolation -> closures, verification measures).
fluidbed_add_core_module(coupling
  SOURCES deposition.cpp interpolation.cpp closure_evaluation.cpp stages.cpp verification.cpp averaging.cpp
  DEPENDS fluidbed_pipeline fluidbed_fluid fluidbed_registry fluidbed_case fluidbed_io fluidbed_particles fluidbed_common OpenMP::OpenMP_CXX)
