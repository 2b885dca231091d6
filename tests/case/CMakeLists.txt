fluidbed_add_test_suite(case SOURCES test_case.cpp test_mema2020.cpp test_module_defaults.cpp
  LIBRARIES fluidbed_case fluidbed_registry fluidbed_dem fluidbed_fluid fluidbed_coupling)
# The test plugins of tests/plugins (their folder is fixed, so the order of the suites does not matter),
# and the standard models for the study's cases.
target_compile_definitions(test_case PRIVATE FLUIDBED_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/plugins/lib")
add_dependencies(test_case fluidbed_test_plugins)
if(TARGET fluidbed_standard_plugins)
  add_dependencies(test_case fluidbed_standard_plugins)
endif()
