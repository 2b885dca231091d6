# The plugin SDK (C ABI header + header-only C++ helper, which uses the closures' geometry header) and
# the standard closure plugins.
add_library(fluidbed_plugin_sdk INTERFACE)
add_library(fluidbed::plugin_sdk ALIAS fluidbed_plugin_sdk)
target_include_directories(fluidbed_plugin_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/closures/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fluidbed_plugin_sdk INTERFACE nlohmann_json::nlohmann_json)

foreach(dir standard)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
