# The standard models through the real plugin path (ModelRegistry, schema resolution, DragModel's
# drag x voidage composition): the reference tables of tests/closures/data, the invariants of
# docs/closures.md §9 for every registered model, stress inputs and bad inputs.
fluidbed_add_test_suite(models
  SOURCES test_model_tables.cpp test_model_invariants.cpp test_model_stress.cpp
  LIBRARIES fluidbed_registry fluidbed::closures nlohmann_json::nlohmann_json)
target_include_directories(test_models PRIVATE ${PROJECT_SOURCE_DIR}/tests/closures ${PROJECT_SOURCE_DIR}/plugins/standard)
add_dependencies(test_models fluidbed_standard_plugins)
