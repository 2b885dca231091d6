// `fluidbed`: the command-line entry point. Dispatches to the subcommands of commands.hpp and maps
// errors to exit codes (docs/design.md §4): 0 success, 1 failure while running, 2 bad input, 3 stopped
// by a signal (run, compare: checkpoint written, resumable).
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

#include "args.hpp"
#include "commands.hpp"
#include "common/build_info.hpp"
#include "common/errors.hpp"
#include "common/log.hpp"

namespace fluidbed::cli {

namespace {

using Command = std::function<int(const Tokens&)>;

//! The subcommands: the usage lists them, dispatch() runs them; each takes --help (tools/cli/args.hpp).
struct Subcommand {
  std::string name;      //!< one or two words
  std::string synopsis;  //!< after the name, for the usage
  Command run;
};

const std::vector<Subcommand>& subcommands() {
  static const std::vector<Subcommand> list{
      {"models", "[--family F] [--json]      list the registered closure models", cmd_models},
      {"check", "CASE.json                   validate a case", cmd_check},
      {"run", "CASE.json [--out DIR] [--set /ptr=value ...] [--threads N] | run --resume DIR", cmd_run},
      {"closure eval", "--family F --model NAME ...   evaluate one closure at one state", cmd_closure_eval},
      {"closure bench", "[--family F] [--model NAME] [--n N] [--threads T] [--json]", cmd_closure_bench},
      {"bench dem", "--shape sphere|ar4 --state dense|agitated [--threads N] [--steps K] [--json]", cmd_bench_dem},
      {"bench coupled", "CASE.json [--from RUN_DIR] [--set /ptr=value ...] [--steps N] [--threads T] [--json]",
       cmd_bench_coupled},
      {"mixing", "RESULTS [--grid NX,NY,NZ] [--csv FILE]", cmd_mixing},
      {"compare", "SWEEP.json [--out DIR] [--jobs J]", cmd_compare},
      {"stress", "CASE.json [--out DIR] [--knobs K,...] [--time T] [--jobs J]   map where a case stays stable",
       cmd_stress},
  };
  return list;
}

std::string usage() {
  std::string u =
      "usage: fluidbed <command> [options]      (fluidbed <command> --help: its options)\n"
      "  --version                         print the version\n";
  for (const auto& c : subcommands()) u += "  " + c.name + " " + c.synopsis + "\n";
  u += "common options: --log-level trace|debug|info|warn|error|off (default info)\n";
  u += "exit status: 0 success, 1 a failure while running, 2 bad input, 3 stopped by a signal (resumable)\n";
  return u;
}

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
    std::cerr << usage();
    return 2;
  }
  const std::string first = argv[0];
  if (first == "--version") {
    std::cout << "fluidbed " << build_info::version << "\n";
    return 0;
  }
  if (first == "--help" || first == "-h" || first == "help") {
    std::cout << usage();
    return 0;
  }

  // Two-word commands first ("closure eval", "bench dem"), then one-word ones.
  for (const auto& c : subcommands())
    if (argv.size() >= 2 && c.name == first + " " + argv[1]) return c.run(Tokens(argv.begin() + 2, argv.end()));
  for (const auto& c : subcommands())
    if (c.name == first) return c.run(Tokens(argv.begin() + 1, argv.end()));

  std::vector<std::string> names{"--version"}, groups;
  for (const auto& c : subcommands()) {
    const std::string word = c.name.substr(0, c.name.find(' '));
    if (std::find(names.begin(), names.end(), word) == names.end()) names.push_back(word);
    if (word == first && c.name != word) groups.push_back(c.name.substr(word.size() + 1));
  }
  if (!groups.empty()) {
    const std::string sub = argv.size() >= 2 ? argv[1] : std::string("<missing>");
    if (sub == "--help" || sub == "-h") {
      for (const auto& c : subcommands())
        if (c.name.rfind(first + " ", 0) == 0) std::cout << "usage: fluidbed " << c.name << " " << c.synopsis << "\n";
      return 0;
    }
    throw InputError("fluidbed " + first + ": unknown subcommand '" + sub + "'; valid: " + join(groups));
  }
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
  } catch (const cli::HelpRequested& help) {
    std::cout << help.text;
    return 0;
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
