fluidbed_add_core_module(particles
  SOURCES particle_store.cpp case_reader.cpp
  DEPENDS fluidbed_case fluidbed_common fluidbed::closures OpenMP::OpenMP_CXX)
