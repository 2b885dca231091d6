# Run at every build (core/io/CMakeLists.txt): writes OUT with the source tree's commit and whether
# tracked files differ from it, so that a results manifest names the commit the binary was built
# from (not the checkout's state when a run starts). OUT is rewritten only when its text changes,
# so an unchanged tree recompiles nothing.
execute_process(COMMAND git -C "${SRC}" rev-parse HEAD
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
set(known false)
set(dirty false)
string(LENGTH "${commit}" length)
if(rc EQUAL 0 AND length EQUAL 40)
  set(known true)
  execute_process(COMMAND git -C "${SRC}" status --porcelain --untracked-files=no
                  OUTPUT_VARIABLE status ERROR_QUIET RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT status STREQUAL "")
    set(dirty true)
  endif()
else()
  set(commit "")
endif()
file(WRITE "${OUT}.tmp" "// Generated at build time by core/io/git_info.cmake.
#include \"io/git_info.hpp\"
namespace fluidbed::build_info {
const bool git_known = ${known};
const char* const git_commit = \"${commit}\";
const bool git_dirty = ${dirty};
}  // namespace fluidbed::build_info
")
execute_process(COMMAND ${CMAKE_COMMAND} -E copy_if_different "${OUT}.tmp" "${OUT}")
file(REMOVE "${OUT}.tmp")
