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

# The full-size stability map of the paper's AR-1 case (32,500 spheres, every knob, 0.8 s per
# variant at 2.9 U_mf; each variant that changes the bed settles a full bed): no variant may be
# unstable (exit 0 of fluidbed stress). Label long: hours on 2 cores (docs/stability.md).
add_test(NAME compare_long:stress_ar1_full_size
         COMMAND $<TARGET_FILE:fluidbed> stress ${PROJECT_SOURCE_DIR}/cases/mema2020/ar1.json
                 --set /fluid/inlet/u_over_umf=2.9 --max-particles 32500 --time 0.8 --jobs 2 --timeout 7200
                 --out ${CMAKE_CURRENT_BINARY_DIR}/stress_ar1_full_size)
set_tests_properties(compare_long:stress_ar1_full_size PROPERTIES LABELS "compare;long" TIMEOUT 43200
                     ENVIRONMENT "FLUIDBED_PLUGIN_PATH=${FLUIDBED_BUILD_PLUGIN_DIR}")
