fluidbed_add_test_suite(case SOURCES test_case.cpp test_mema2020.cpp test_module_defaults.cpp
  LIBRARIES fluidbed_case fluidbed_registry fluidbed_dem fluidbed_fluid fluidbed_coupling)
# The test plugins of tests/plugins (their folder is fixed, so the order of the suites does not matter),
# and the standard models for the study's cases.
target_compile_definitions(test_case PRIVATE FLUIDBED_TEST_PLUGIN_DIR="${PROJECT_BINARY_DIR}/tests/plugins/lib")
add_dependencies(test_case fluidbed_test_plugins)
if(TARGET fluidbed_standard_plugins)
  add_dependencies(test_case fluidbed_standard_plugins)
endif()

# `fluidbed check --print-json-schema` against Debian's python3-jsonschema (tools/setup.sh): a valid
# draft 2020-12 schema that agrees with `fluidbed check` on the shipped and broken cases.
add_test(NAME case:json_schema
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_json_schema.py $<TARGET_FILE:fluidbed>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/json_schema_check)
set_tests_properties(case:json_schema PROPERTIES LABELS case TIMEOUT 300)
