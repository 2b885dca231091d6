# Hostile cases (check_hostile_cases.py): 120 cases drawn with a fixed seed from the case schema, each
# broken at one key, and damaged bed files, checkpoints and plugin files, run through the built
# fluidbed for a few steps: finite results or one clear error, never a crash, a hang, an internal
# error or a NaN. Part of the default suite (about 1.5 min on 2 cores).
foreach(part IN ITEMS cases damaged)
  add_test(NAME hostile:${part}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_hostile_cases.py $<TARGET_FILE:fluidbed>
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${part} --only ${part})
  set_tests_properties(hostile:${part} PROPERTIES LABELS hostile TIMEOUT 900)
endforeach()
