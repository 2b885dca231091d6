# bench_snapshots: size and write time of the snapshot files at deflate levels 0, 1, 4, 6, 9, on the
# snapshots of a results folder or on a synthetic bed (docs/outputs.md, "Compression"). A tool, not a
# test: it prints its table and the command line.
add_executable(bench_snapshots bench_snapshots.cpp)
target_link_libraries(bench_snapshots PRIVATE fluidbed_io fluidbed_particles fluidbed_flags)
set_target_properties(bench_snapshots PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
