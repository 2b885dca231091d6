#include "run/stop_signals.hpp"

#include <signal.h>

namespace fluidbed::run {
namespace {

volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_count = 0;

constexpr int kSignals[3] = {SIGTERM, SIGINT, SIGUSR1};

// Async-signal-safe: two stores to volatile sig_atomic_t (the other stop signals are blocked
// while it runs, so the count is not torn).
extern "C" void fluidbed_run_stop_handler(int sig) {
  if (g_signal == 0) g_signal = sig;
  g_count = g_count + 1;
}

}  // namespace

StopSignals::StopSignals() {
  g_signal = 0;
  g_count = 0;
  struct sigaction sa {};
  sa.sa_handler = fluidbed_run_stop_handler;
  sigemptyset(&sa.sa_mask);
  for (int s : kSignals) sigaddset(&sa.sa_mask, s);
  sa.sa_flags = SA_RESTART;  // writes in progress go on (HDF5 does not retry on EINTR)
  for (int k = 0; k < 3; ++k) sigaction(kSignals[k], &sa, &old_[k]);
}

StopSignals::~StopSignals() {
  for (int k = 0; k < 3; ++k) sigaction(kSignals[k], &old_[k], nullptr);
}

int stop_signal() noexcept { return g_signal; }
int stop_signal_count() noexcept { return g_count; }

void request_stop(int signal) noexcept { fluidbed_run_stop_handler(signal); }

const char* stop_signal_name(int signal) noexcept {
  switch (signal) {
    case SIGTERM:
      return "SIGTERM";
    case SIGINT:
      return "SIGINT";
    case SIGUSR1:
      return "SIGUSR1";
    default:
      return "a signal";
  }
}

}  // namespace fluidbed::run
