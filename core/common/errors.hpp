#pragma once
// Error types of the kernel. The command line maps them to exit codes (docs/design.md §4):
//   InputError -> 2 (bad usage, case, plugin), RunError -> 1 (a failure while running).
// A message is one line: where, what, and the valid choices or a hint.
#include <stdexcept>
#include <string>
#include <vector>

namespace fluidbed {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! Bad input: usage, case file, plugin. Holds one or more one-line messages, reported together.
class InputError : public Error {
 public:
  explicit InputError(std::string line);
  explicit InputError(std::vector<std::string> lines);
  const std::vector<std::string>& lines() const noexcept { return lines_; }

 private:
  std::vector<std::string> lines_;
};

//! A failure while running (NaN in the state, unstable time step detected at run time, I/O).
class RunError : public Error {
 public:
  using Error::Error;
};

//! Collects input errors so that all of them are reported at once.
class ErrorList {
 public:
  void add(std::string line) { lines_.push_back(std::move(line)); }
  bool empty() const noexcept { return lines_.empty(); }
  std::size_t size() const noexcept { return lines_.size(); }
  const std::vector<std::string>& lines() const noexcept { return lines_; }
  //! Throws InputError with every collected line if there is at least one.
  void throw_if_any() const;

 private:
  std::vector<std::string> lines_;
};

//! "did you mean" helper: the candidate closest to `word` by edit distance, or "" if none is close.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

//! "a, b, c" joined for "valid choices" lists.
std::string join(const std::vector<std::string>& items, const std::string& separator = ", ");

}  // namespace fluidbed
