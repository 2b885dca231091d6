# Checks of the repository itself (no C++): what a fresh clone needs to work as the README says.
add_test(NAME repo:readme_commands_executable
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_readme_commands.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(repo:readme_commands_executable PROPERTIES LABELS repo)
