# The kernel, one static library per module; fluidbed::core links them all.
# Include root is core/, so headers are included as "dem/contacts.hpp", "fluid/solver.hpp", ...
set(FLUIDBED_CORE_MODULES common particles registry case dem fluid pipeline coupling io analysis run sweep)

add_library(fluidbed_core INTERFACE)
add_library(fluidbed::core ALIAS fluidbed_core)

# fluidbed_add_core_module(<module> SOURCES ... [DEPENDS other modules/targets ...])
function(fluidbed_add_core_module module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS" ${ARGN})
  set(target fluidbed_${module})
  add_library(${target} STATIC ${ARG_SOURCES})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/core)
  target_link_libraries(${target} PUBLIC ${ARG_DEPENDS} PRIVATE fluidbed_flags)
  target_link_libraries(fluidbed_core INTERFACE ${target})
endfunction()

foreach(m IN LISTS FLUIDBED_CORE_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${m}/CMakeLists.txt)
    add_subdirectory(${m})
  endif()
endforeach()
