# The `fluidbed` command. Each subcommand lives in its own cli/cmd_*.cpp.
file(GLOB FLUIDBED_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(fluidbed ${FLUIDBED_CLI_SOURCES})
target_include_directories(fluidbed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(fluidbed PRIVATE fluidbed::core fluidbed::plugin_sdk fluidbed::closures fluidbed_flags OpenMP::OpenMP_CXX)
set_target_properties(fluidbed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS fluidbed RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The plot scripts, where an installed `fluidbed compare` looks for them (<prefix>/share/fluidbed/plots).
install(FILES plots/fluidbed_plots.py plots/plot_run.py plots/plot_sweep.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/fluidbed/plots)

# Benchmarks built beside the command (each folder has its own CMakeLists.txt).
add_subdirectory(bench_fluid)

# Snapshot compression: size and write time per deflate level (docs/outputs.md).
add_subdirectory(bench_io)
