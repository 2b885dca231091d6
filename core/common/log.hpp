#pragma once
// Logging for the kernel and the command: spdlog, every line on stderr (stdout carries only what a
// command was asked for, docs/design.md §4). Plugins log through the host callback, which lands here.
#include <spdlog/spdlog.h>

#include <string>

namespace fluidbed::log {

//! Sets up the stderr logger; level is one of trace, debug, info, warn, error, off.
void init(const std::string& level = "info");
//! Also writes every log line to `path` (the run's log file), flushed at each line of warn and above.
void add_file(const std::string& path);
//! Removes the file sink added by add_file (end of a run).
void remove_file();

}  // namespace fluidbed::log
