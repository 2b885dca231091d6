# Verification of the closures/ functions: the independent reference tables (data/, written by
# tools/closure_reference.py), the documented sample values of docs/closures.md, closure-level limits,
# and the SIMD-block instantiation against the scalar one.
fluidbed_add_test_suite(closures
  SOURCES test_reference_tables.cpp test_documented_values.cpp test_simd.cpp
  LIBRARIES fluidbed::closures fluidbed::plugin_sdk nlohmann_json::nlohmann_json)
# closure_kernels.hpp builds each kernel with the plugins' construction functions (standard_models.hpp).
target_include_directories(test_closures PRIVATE ${PROJECT_SOURCE_DIR}/plugins/standard)

# Speed of the closures (a benchmark, not a test: it prints ns/particle and asserts nothing). Run
# it directly, or as the ctest "closures_bench" (labels bench and long, so outside the default suite).
add_executable(bench_closures bench_closures.cpp)
target_link_libraries(bench_closures PRIVATE fluidbed::closures fluidbed_registry fluidbed_flags)
target_compile_definitions(bench_closures PRIVATE ${FLUIDBED_TEST_DEFINES})
add_dependencies(bench_closures fluidbed_standard_plugins)
add_test(NAME closures_bench COMMAND bench_closures --reps 50)
set_tests_properties(closures_bench PROPERTIES LABELS "bench;long")
