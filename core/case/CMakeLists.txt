# The case schema is embedded at build time: editing schema.json re-runs CMake and rebuilds.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schema.json)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/schema.json FLUIDBED_CASE_SCHEMA_TEXT)
configure_file(schema_embed.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/schema_embed.cpp @ONLY)

fluidbed_add_core_module(case
  SOURCES case.cpp reference.cpp json_schema.cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/schema_embed.cpp
  DEPENDS fluidbed_common fluidbed_registry nlohmann_json::nlohmann_json spdlog::spdlog)
