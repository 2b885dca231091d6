#pragma once
// Starting the built fluidbed command as a child process, for the tests that signal or kill it.
#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

namespace fluidbed::test {

// Starts the fluidbed executable with `args` in folder `cwd`, stdout and stderr to files.
inline pid_t spawn(const std::vector<std::string>& args, const std::filesystem::path& cwd,
                   const std::filesystem::path& out, const std::filesystem::path& err) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  if (::chdir(cwd.c_str()) != 0) ::_exit(126);
  const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ::dup2(o, 1);
  ::dup2(e, 2);
  std::vector<char*> argv;
  static std::string exe = FLUIDBED_CLI;
  argv.push_back(exe.data());
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ::execv(exe.c_str(), argv.data());
  ::_exit(127);
}

}  // namespace fluidbed::test
