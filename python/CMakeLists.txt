# The Python package `fluidbed` (docs/python.md): python/fluidbed/*.py and the C-ABI shim
# libfluidbed_py.so (fluidbed_py.cpp, linking the kernel's registry module), read with ctypes.
# The build tree holds the importable package in <build>/python/fluidbed (PYTHONPATH=<build>/python);
# `cmake --install` puts it in <prefix>/${FLUIDBED_PYTHON_INSTALL_DIR}/fluidbed.
set(FLUIDBED_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the Python package fluidbed (relative to the prefix)")
set(_fbpy_build_dir "${CMAKE_BINARY_DIR}/python/fluidbed")

add_library(fluidbed_py SHARED fluidbed_py.cpp)
target_link_libraries(fluidbed_py PRIVATE fluidbed_registry fluidbed_common fluidbed_flags ${CMAKE_DL_LIBS})
# Only the fluidbed_py_* functions are exported; the kernel's static modules stay inside.
set_target_properties(fluidbed_py PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${_fbpy_build_dir}"
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_link_options(fluidbed_py PRIVATE -Wl,--no-undefined -Wl,--exclude-libs,ALL)
# The installed plugin folder relative to the installed package folder, so that a relocated
# install finds <prefix>/<libdir>/fluidbed/plugins from <prefix>/<python dir>/fluidbed.
if(IS_ABSOLUTE "${FLUIDBED_PYTHON_INSTALL_DIR}")
  set(_fbpy_pkg "${FLUIDBED_PYTHON_INSTALL_DIR}/fluidbed")
else()
  set(_fbpy_pkg "/prefix/${FLUIDBED_PYTHON_INSTALL_DIR}/fluidbed")
endif()
file(RELATIVE_PATH _fbpy_plugin_rel "${_fbpy_pkg}" "/prefix/${FLUIDBED_PLUGIN_INSTALL_DIR}")
if(IS_ABSOLUTE "${FLUIDBED_PYTHON_INSTALL_DIR}")
  set(_fbpy_plugin_rel "${CMAKE_INSTALL_PREFIX}/${FLUIDBED_PLUGIN_INSTALL_DIR}")
endif()
target_compile_definitions(fluidbed_py PRIVATE FLUIDBED_PY_PLUGIN_REL="${_fbpy_plugin_rel}")
# Building the package builds the models it loads.
add_dependencies(fluidbed_py fluidbed_standard_plugins)

set(_fbpy_sources __init__.py _native.py results.py)
set(_fbpy_copies "")
foreach(f IN LISTS _fbpy_sources)
  add_custom_command(OUTPUT "${_fbpy_build_dir}/${f}"
                     COMMAND ${CMAKE_COMMAND} -E copy "${CMAKE_CURRENT_SOURCE_DIR}/fluidbed/${f}" "${_fbpy_build_dir}/${f}"
                     DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fluidbed/${f}" VERBATIM)
  list(APPEND _fbpy_copies "${_fbpy_build_dir}/${f}")
  install(FILES fluidbed/${f} DESTINATION "${FLUIDBED_PYTHON_INSTALL_DIR}/fluidbed")
endforeach()
add_custom_target(fluidbed_python ALL DEPENDS ${_fbpy_copies} fluidbed_py)
install(TARGETS fluidbed_py LIBRARY DESTINATION "${FLUIDBED_PYTHON_INSTALL_DIR}/fluidbed")
