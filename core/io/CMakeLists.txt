# HDF5 layer, particle-state files, results folder (results.h5, snapshots, XDMF, summary, manifest).
set(git_info_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/git_info.cpp)
add_custom_target(fluidbed_git_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${git_info_cpp} -P ${CMAKE_CURRENT_SOURCE_DIR}/git_info.cmake
  BYPRODUCTS ${git_info_cpp}
  COMMENT "git state of the source tree for the manifest"
  VERBATIM)
fluidbed_add_core_module(io
  SOURCES hdf5.cpp state_file.cpp sha256.cpp manifest.cpp results.cpp ${git_info_cpp}
  DEPENDS fluidbed_common fluidbed::closures HDF5::HDF5 nlohmann_json::nlohmann_json)
add_dependencies(fluidbed_io fluidbed_git_info)
