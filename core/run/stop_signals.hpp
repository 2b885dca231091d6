#pragma once
// Stopping a run on a signal (docs/design.md §4, exit status 3): SIGTERM (kill, a scheduler's time
// limit), SIGINT (Ctrl-C) and SIGUSR1 (Slurm's --signal) only set a flag; the driver's time loop
// reads it at the next step boundary where a checkpoint keeps the run bit-identical, writes the
// checkpoint and summary.json (status "stopped") and returns, and `fluidbed run` exits 3.
//
// The handler is async-signal-safe: it stores the signal number in a volatile std::sig_atomic_t
// and counts the signals, nothing else. It is installed with SA_RESTART, so that a signal
// arriving while a checkpoint or a snapshot is written does not interrupt the write (every file
// is written under a temporary name and renamed: a second signal cannot leave a half file).
#include <csignal>

namespace fluidbed::run {

//! Installs the handler for SIGTERM, SIGINT and SIGUSR1 for the object's lifetime and restores the
//! previous dispositions after. Clears the flag when installed. Not reentrant: one at a time.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_[3];
};

//! The first stop signal received since the handler was installed (SIGTERM, SIGINT, SIGUSR1), or 0.
int stop_signal() noexcept;
//! How many stop signals were received since then.
int stop_signal_count() noexcept;
//! Sets the flag as the handler does (for tests and embedding programs).
void request_stop(int signal) noexcept;
//! "SIGTERM", "SIGINT", "SIGUSR1", else "a signal".
const char* stop_signal_name(int signal) noexcept;

}  // namespace fluidbed::run
