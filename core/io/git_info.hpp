#pragma once
// The source tree's git state when this binary was built (core/io/git_info.cmake).
namespace fluidbed::build_info {
extern const bool git_known;          //!< false when built from a tree that is not a git checkout
extern const char* const git_commit;  //!< 40 hex digits, "" when not known
extern const bool git_dirty;          //!< tracked files differed from the commit
}  // namespace fluidbed::build_info
