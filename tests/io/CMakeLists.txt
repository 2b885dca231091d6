fluidbed_add_test_suite(io
  SOURCES test_hdf5.cpp test_state_file.cpp test_results.cpp
  LIBRARIES fluidbed_io)

# ParaView's own Xdmf3 readers open particles.xdmf and fluid.xdmf of two tiny runs made by the
# built fluidbed (check_paraview.py; Debian's python3-paraview, installed by tools/setup.sh). Fails
# with a message where ParaView cannot be imported: it never passes without reading.
add_test(NAME io:paraview
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_paraview.py $<TARGET_FILE:fluidbed>
                 ${CMAKE_CURRENT_BINARY_DIR}/paraview_check)
set_tests_properties(io:paraview PROPERTIES LABELS "io;paraview" TIMEOUT 600)
