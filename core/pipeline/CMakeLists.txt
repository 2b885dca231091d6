# The stage interface shared by core/run (the driver runs the stages) and core/coupling (it makes
# them): header-only, below both.
add_library(fluidbed_pipeline INTERFACE)
target_include_directories(fluidbed_pipeline INTERFACE ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(fluidbed_pipeline INTERFACE fluidbed_case fluidbed_io fluidbed_particles fluidbed_common)
target_link_libraries(fluidbed_core INTERFACE fluidbed_pipeline)
