# A real Slurm (Debian's slurm-wlm and munge, started on localhost by the test and stopped after it)
# runs a sweep through `fluidbed compare --backend slurm` (test_slurm.sh, docs/cluster.md). Label
# "slurm": it starts daemons as root, so it is not part of tools/test.sh's default suite; .ci/run
# runs it after that suite.
add_test(NAME cluster:slurm
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_slurm.sh $<TARGET_FILE:fluidbed> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/slurm_test)
set_tests_properties(cluster:slurm PROPERTIES LABELS slurm TIMEOUT 900)
