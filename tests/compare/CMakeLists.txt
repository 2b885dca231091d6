# `fluidbed compare` end to end (the built executable on tiny DEM-only runs), the sweep-file
# validator, and the plot scripts of tools/plots (skipped, saying so, without matplotlib).
fluidbed_add_test_suite(compare
  SOURCES test_compare.cpp
  LIBRARIES fluidbed_sweep fluidbed_io nlohmann_json::nlohmann_json)
add_dependencies(test_compare fluidbed)

# The error budget end to end on the demo (check_accuracy_demo.py): three seeds and two knobs, 0.6 s
# each; label long (about 5 min on 2 cores).
add_test(NAME compare_long:accuracy_demo
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_accuracy_demo.py $<TARGET_FILE:fluidbed>
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/accuracy_demo)
set_tests_properties(compare_long:accuracy_demo PROPERTIES LABELS "compare;long" TIMEOUT 2400
                     ENVIRONMENT "FLUIDBED_PLUGIN_PATH=${FLUIDBED_BUILD_PLUGIN_DIR}")
