# The study's analysis scripts (tools/*.py) on synthetic results folders with known answers: ctest
# label "tools", run by the system Python (Debian's python3-numpy and python3-h5py).
foreach(t IN ITEMS emulsion_voidage umf_defluidisation long_run_report)
  add_test(NAME tools:${t} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_study_tools.py ${t})
  set_tests_properties(tools:${t} PROPERTIES LABELS tools ENVIRONMENT "FLUIDBED_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
