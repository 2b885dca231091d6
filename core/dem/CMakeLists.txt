fluidbed_add_core_module(dem
  SOURCES parameters.cpp engine.cpp neighbour_list.cpp contact_forces.cpp integration.cpp contact_history.cpp
          bed_generator.cpp state_io.cpp benchmark.cpp
  DEPENDS fluidbed_case fluidbed_particles fluidbed_io fluidbed_common OpenMP::OpenMP_CXX)
# The SIMD contact loop chooses between computed values with selects; under the default
# -ftrapping-math GCC may not speculate a floating-point operation that could raise a flag, so it
# keeps the branches and does not vectorise. The engine never enables FP traps, and this flag
# changes no computed value (unlike -ffast-math, which stays off: NaN checks and IEEE results hold).
target_compile_options(fluidbed_dem PRIVATE -fno-trapping-math)
