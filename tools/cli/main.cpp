// `fluidbed`: the command-line entry point. Dispatches to the subcommands of commands.hpp and maps
// errors to exit codes (docs/design.md §4): 0 success, 1 failure while running, 2 bad input.
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "commands.hpp"
#include "common/build_info.hpp"
#include "common/errors.hpp"
#include "common/log.hpp"

namespace fluidbed::cli {

namespace {

const char* kUsage =
    "usage: fluidbed <command> [options]\n"
    "  --version                         print the version\n"
    "  models [--family F] [--json]      list the registered closure models\n"
    "  check CASE.json                   validate a case\n"
    "  run CASE.json [--out DIR] [--set /ptr=value ...] [--threads N] | run --resume DIR\n"
    "  closure eval --family F --model NAME ...   evaluate one closure at one state\n"
    "  closure bench [--family F] [--model NAME] [--n N] [--threads T] [--json]\n"
    "  bench dem --shape sphere|ar4 --state dense|agitated [--threads N] [--steps K] [--json]\n"
    "  mixing RESULTS [--grid NX,NY,NZ] [--csv FILE]\n"
    "  compare SWEEP.json [--out DIR] [--jobs J]\n"
    "common options: --log-level trace|debug|info|warn|error|off (default info)\n";

using Command = std::function<int(const Tokens&)>;

int dispatch(std::vector<std::string> argv) {
  // --log-level is accepted anywhere and removed before the subcommand parses its options.
  std::string level = "info";
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string t = argv[i];
    if (t == "--log-level" || t.rfind("--log-level=", 0) == 0) {
      std::string value;
      if (t == "--log-level") {
        if (i + 1 >= argv.size())
          throw InputError("fluidbed: option --log-level needs a value: trace, debug, info, warn, error, off");
        value = argv[i + 1];
        argv.erase(argv.begin() + static_cast<long>(i), argv.begin() + static_cast<long>(i) + 2);
      } else {
        value = t.substr(12);
        argv.erase(argv.begin() + static_cast<long>(i));
      }
      const std::vector<std::string> levels{"trace", "debug", "info", "warn", "error", "off"};
      if (std::find(levels.begin(), levels.end(), value) == levels.end())
        throw InputError("fluidbed: --log-level '" + value + "' is not a level; valid: " + join(levels));
      level = value;
      --i;
    }
  }
  log::init(level);

  if (argv.empty()) {
    std::cerr << kUsage;
    return 2;
  }
  const std::string first = argv[0];
  if (first == "--version") {
    std::cout << "fluidbed " << build_info::version << "\n";
    return 0;
  }
  if (first == "--help" || first == "-h" || first == "help") {
    std::cout << kUsage;
    return 0;
  }

  // Two-word commands first ("closure eval", "bench dem"), then one-word ones.
  const std::map<std::string, Command> two{
      {"closure eval", cmd_closure_eval}, {"closure bench", cmd_closure_bench}, {"bench dem", cmd_bench_dem}};
  const std::map<std::string, Command> one{
      {"models", cmd_models}, {"check", cmd_check}, {"run", cmd_run}, {"mixing", cmd_mixing}, {"compare", cmd_compare}};
  if (argv.size() >= 2) {
    if (auto it = two.find(first + " " + argv[1]); it != two.end())
      return it->second(Tokens(argv.begin() + 2, argv.end()));
  }
  if (auto it = one.find(first); it != one.end()) return it->second(Tokens(argv.begin() + 1, argv.end()));

  if (first == "closure" || first == "bench") {
    const std::string sub = argv.size() >= 2 ? argv[1] : std::string("<missing>");
    const std::string valid = first == "closure" ? "eval, bench" : "dem";
    throw InputError("fluidbed " + first + ": unknown subcommand '" + sub + "'; valid: " + valid);
  }
  std::vector<std::string> names{"--version", "models", "check", "run", "closure", "bench", "mixing", "compare"};
  const std::string guess = closest_match(first, names);
  throw InputError("fluidbed: unknown command '" + first + "'" +
                   (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; valid commands: " + join(names));
}

}  // namespace
}  // namespace fluidbed::cli

namespace {

// libgomp's default waiting is active: a thread at a barrier spins for a while before it sleeps.
// On a machine with more runnable threads than cores (a shared workstation, ctest -j, a sweep of
// several runs) the spinning thread takes the core of the one it waits for, and each of the DEM's
// and the fluid's per-step barriers then costs a scheduler slice: 2-thread runs measured 5-30x
// slower than 1 thread (docs/dem.md, Threads). Passive waiting costs a few microseconds per
// barrier and nothing under load. libgomp reads OMP_WAIT_POLICY once, when it is loaded, before
// main(): so, unless the user chose a policy, set it and start again. FLUIDBED_NO_REEXEC=1 (or an
// OMP_WAIT_POLICY of one's own) keeps the process as it is.
void choose_omp_wait_policy(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") || std::getenv("FLUIDBED_NO_REEXEC")) return;
  if (::setenv("OMP_WAIT_POLICY", "passive", 1) != 0 || ::setenv("FLUIDBED_NO_REEXEC", "1", 1) != 0) return;
  ::execv("/proc/self/exe", argv);  // returns only on failure: then go on with the active policy
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fluidbed;
  choose_omp_wait_policy(argv);
  try {
    return cli::dispatch(std::vector<std::string>(argv + 1, argv + argc));
  } catch (const InputError& e) {
    for (const auto& line : e.lines()) std::cerr << "error: " << line << "\n";
    return 2;
  } catch (const RunError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "error: internal: " << e.what() << "\n";
    return 1;
  }
}
