cmake_minimum_required(VERSION 3.25)
project(fluidbed VERSION 0.1.0 DESCRIPTION "Plugin-based CFD-DEM kernel for fluidised beds" LANGUAGES C CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "In-source builds are not allowed: use cmake -S . -B build")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLUIDBED_BUILD_TESTS "Build the Catch2 test suite" ON)
option(FLUIDBED_WERROR "Treat warnings as errors" OFF)
# The ctest test repo:format (tools/check_format.sh, label "format") runs only when ON; OFF until the
# tree has been formatted with .clang-format once.
option(FLUIDBED_CHECK_FORMAT "Run the clang-format check (ctest repo:format) in the test suite" ON)

# Instruction set. AVX2+FMA (x86-64-v3) when this CPU has it: the closure batches and the DEM
# pair loop vectorise. Never -ffast-math: it removes NaN checks and changes exp/log edge cases.
set(_fb_default_arch "")
if(EXISTS /proc/cpuinfo)
  file(READ /proc/cpuinfo _fb_cpuinfo)
  if(_fb_cpuinfo MATCHES "avx2" AND _fb_cpuinfo MATCHES " fma ")
    set(_fb_default_arch "x86-64-v3")
  endif()
endif()
set(FLUIDBED_ARCH "${_fb_default_arch}" CACHE STRING "Value for -march (empty: compiler default)")

include(GNUInstallDirs)
set(FLUIDBED_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/fluidbed/plugins")
# Plugins built in this tree land here, so tests and the build-tree executable find them.
set(FLUIDBED_BUILD_PLUGIN_DIR "${CMAKE_BINARY_DIR}/plugins")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(Threads REQUIRED)

# Flags shared by every fluidbed target (not propagated to plugins built outside the tree).
add_library(fluidbed_flags INTERFACE)
target_compile_options(fluidbed_flags INTERFACE -Wall -Wextra -Wpedantic -fno-math-errno)
if(FLUIDBED_ARCH)
  target_compile_options(fluidbed_flags INTERFACE -march=${FLUIDBED_ARCH})
endif()
if(FLUIDBED_WERROR)
  target_compile_options(fluidbed_flags INTERFACE -Werror)
endif()

include(plugins/cmake/FluidbedPlugin.cmake)

add_subdirectory(closures)
add_subdirectory(plugins)
add_subdirectory(core)
add_subdirectory(tools)
add_subdirectory(python)  # the Python package fluidbed over a C-ABI shim (docs/python.md)

# --- Install and export: the package that plugins outside the tree build against -----------------
# (plugins/template). `cmake --install` puts the command in bin/, the standard plugins in
# lib/fluidbed/plugins, the SDK headers in include/fluidbed, and fluidbedConfig.cmake with the
# target fluidbed::plugin_sdk and fluidbed_add_plugin() in lib/cmake/fluidbed.
include(CMakePackageConfigHelpers)
set(FLUIDBED_CMAKE_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/fluidbed")
file(STRINGS plugins/include/fluidbed/plugin_abi.h _fb_abi REGEX "^#define FLUIDBED_ABI_M(AJ|IN)OR ")
string(REGEX REPLACE ".*FLUIDBED_ABI_MAJOR ([0-9]+).*" "\\1" FLUIDBED_ABI_MAJOR "${_fb_abi}")
string(REGEX REPLACE ".*FLUIDBED_ABI_MINOR ([0-9]+).*" "\\1" FLUIDBED_ABI_MINOR "${_fb_abi}")
set_target_properties(fluidbed_plugin_sdk PROPERTIES EXPORT_NAME plugin_sdk)
install(TARGETS fluidbed_plugin_sdk EXPORT fluidbedTargets)
install(FILES plugins/include/fluidbed/plugin_abi.h plugins/include/fluidbed/plugin_sdk.hpp
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/fluidbed")
install(FILES closures/include/fluidbed/closures/geometry.hpp  # plugin_sdk.hpp's volume-equivalent diameter
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/fluidbed/closures")
install(EXPORT fluidbedTargets NAMESPACE fluidbed:: DESTINATION "${FLUIDBED_CMAKE_INSTALL_DIR}")
configure_package_config_file(plugins/cmake/fluidbedConfig.cmake.in "${CMAKE_CURRENT_BINARY_DIR}/fluidbedConfig.cmake"
  INSTALL_DESTINATION "${FLUIDBED_CMAKE_INSTALL_DIR}"
  PATH_VARS FLUIDBED_PLUGIN_INSTALL_DIR CMAKE_INSTALL_INCLUDEDIR)
# 0.x: a new minor version may change the SDK; the plugin ABI itself is checked at load time.
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/fluidbedConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/fluidbedConfig.cmake" "${CMAKE_CURRENT_BINARY_DIR}/fluidbedConfigVersion.cmake"
              plugins/cmake/FluidbedPlugin.cmake
        DESTINATION "${FLUIDBED_CMAKE_INSTALL_DIR}")

if(FLUIDBED_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
