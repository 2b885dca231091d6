# The Python package fluidbed (python/, docs/python.md) against the built command: ctest label
# "python". Each test is one unittest class of test_fluidbed_python.py, run by the system Python
# (Debian's python3-numpy and python3-h5py, installed by tools/setup.sh).
set(_fbpy_tests models evaluate errors results install)
foreach(t IN LISTS _fbpy_tests)
  add_test(NAME python:${t}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_fluidbed_python.py ${t})
  set_tests_properties(python:${t} PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;FLUIDBED_BUILD_DIR=${PROJECT_BINARY_DIR};FLUIDBED_SOURCE_DIR=${PROJECT_SOURCE_DIR};FLUIDBED_CMAKE=${CMAKE_COMMAND};FLUIDBED_PYTHON_INSTALL_DIR=${FLUIDBED_PYTHON_INSTALL_DIR};PYTHONDONTWRITEBYTECODE=1")
endforeach()
set_tests_properties(python:results PROPERTIES TIMEOUT 120)
set_tests_properties(python:install PROPERTIES TIMEOUT 120)
