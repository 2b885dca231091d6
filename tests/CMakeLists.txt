# Catch2 v2 suites, one executable per folder. Labels: every test gets its suite name; long
# validation runs also get "long", the real-Slurm test (tests/cluster) "slurm"; both are excluded
# from the default suite of tools/test.sh (`ctest -LE "long|slurm"`); .ci/run runs "slurm" after it.
find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(fluidbed_test_main OBJECT main.cpp)
target_link_libraries(fluidbed_test_main PUBLIC Catch2::Catch2)

# Source folder of the project and build plugin folder, for tests that read data or load plugins.
set(FLUIDBED_TEST_DEFINES
  FLUIDBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FLUIDBED_BINARY_DIR="${PROJECT_BINARY_DIR}"
  FLUIDBED_PLUGIN_DIR="${FLUIDBED_BUILD_PLUGIN_DIR}")

# fluidbed_add_test_suite(<name> SOURCES ... [LIBRARIES ...] [LABELS ...])
function(fluidbed_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  set(target test_${name})
  add_executable(${target} ${ARG_SOURCES} $<TARGET_OBJECTS:fluidbed_test_main>)
  target_link_libraries(${target} PRIVATE Catch2::Catch2 fluidbed_flags ${ARG_LIBRARIES})
  target_compile_definitions(${target} PRIVATE ${FLUIDBED_TEST_DEFINES})
  catch_discover_tests(${target} TEST_PREFIX "${name}:" PROPERTIES LABELS "${name};${ARG_LABELS}"
                       WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()

file(GLOB _suites LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(s IN LISTS _suites)
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${s} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${s}/CMakeLists.txt)
    add_subdirectory(${s})
  endif()
endforeach()
