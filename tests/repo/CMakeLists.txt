# Checks of the repository itself (no C++): what a fresh clone needs to work as the README says.
add_test(NAME repo:readme_commands_executable
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_commands.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(repo:readme_commands_executable PROPERTIES LABELS repo)

# Every document a tracked file cites is in the repository (no folder beside or above the checkout, no
# untracked .md/.json/.py/.sh path): a clone has nothing beside the checkout.
add_test(NAME repo:citations_resolve
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_citations.py ${PROJECT_SOURCE_DIR})
set_tests_properties(repo:citations_resolve PROPERTIES LABELS repo)

# Every Catch TEST_CASE name can be run by ctest (no ';', which CMake splits; no duplicates in a file):
# such a test "passes" without running (three did, found by this check).
add_test(NAME repo:test_names_runnable
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_test_names.py ${PROJECT_SOURCE_DIR})
set_tests_properties(repo:test_names_runnable PROPERTIES LABELS repo)

# Every tracked C++ file is formatted as .clang-format says (clang-format 14, installed by tools/setup.sh;
# exit 77, a skip, where it is missing). Label "format" (ctest -L format / -LE format); a build
# configured with -DFLUIDBED_CHECK_FORMAT=OFF reports it as "Not Run".
add_test(NAME repo:format COMMAND ${PROJECT_SOURCE_DIR}/tools/check_format.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(repo:format PROPERTIES LABELS "repo;format" SKIP_RETURN_CODE 77)
if(NOT FLUIDBED_CHECK_FORMAT)
  set_tests_properties(repo:format PROPERTIES DISABLED TRUE)
endif()
