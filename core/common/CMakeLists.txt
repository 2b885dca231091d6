configure_file(build_info.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/common/build_info.hpp @ONLY)
fluidbed_add_core_module(common
  SOURCES errors.cpp log.cpp files.cpp text.cpp
  DEPENDS spdlog::spdlog nlohmann_json::nlohmann_json)
target_include_directories(fluidbed_common PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
