fluidbed_add_core_module(fluid
  SOURCES grid.cpp config.cpp fast_poisson.cpp pressure_solver.cpp solver.cpp
  DEPENDS fluidbed_case fluidbed_common OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json)
