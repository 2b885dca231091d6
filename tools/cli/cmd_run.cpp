// `fluidbed run CASE.json [--out DIR] [--overlay FILE ...] [--set /json/pointer=value ...] [--threads N]`
// `fluidbed run --resume DIR [--threads N] [--set /time/end=T]`               (docs/design.md §4)
// Exit status 0 finished, 1 failed while running, 2 bad input, 3 stopped by a signal (resumable).
#include <cmath>
#include <cstdlib>

#include "args.hpp"
#include "commands.hpp"
#include "common/errors.hpp"
#include "run/driver.hpp"

namespace fluidbed::cli {

int cmd_run(const Tokens& tokens) {
  const ArgSpec spec{
      "run",
      {{"--out", "DIR", "the results folder (default runs/<case file name without .json>)"},
       {"--overlay", "FILE", "a JSON merge patch on the case, after its extends chain, before --set (repeatable)"},
       {"--set", "/json/pointer=value", "override one case key (repeatable); with --resume only /time/end=T"},
       {"--threads", "N", "OpenMP threads (default OMP_NUM_THREADS, else the cores; --resume: the run's own)"},
       {"--resume", "DIR", "continue the run in DIR from its last checkpoint (bit-identical on the same threads)"}},
      0,
      1,
      "fluidbed run CASE.json [--out DIR] [--overlay FILE ...] [--set /json/pointer=value ...] [--threads N] | "
      "fluidbed run --resume DIR [--threads N] [--set /time/end=T]",
      "Runs a case into a results folder (docs/outputs.md), or continues one. SIGTERM, SIGINT and SIGUSR1\n"
      "write a checkpoint and stop the run (exit 3); --resume continues it.",
      "  CASE.json  the case file (docs/case-reference.md)\n",
      "fluidbed run cases/demo/demo.json --out runs/demo --threads 2",
      "0 finished, 1 a failure while running, 2 bad input, 3 stopped by a signal (checkpoint written, resumable)"};
  const Args args(spec, tokens);
  std::optional<int> threads;
  if (args.has("--threads")) {
    const long n = args.integer("--threads", 0);
    if (n < 1 || n > 4096) throw InputError("fluidbed run --threads: expected 1 to 4096, got " + std::to_string(n));
    threads = static_cast<int>(n);
  }
  std::vector<std::string> command_line{"fluidbed", "run"};
  command_line.insert(command_line.end(), tokens.begin(), tokens.end());

  if (args.has("--resume")) {
    if (!args.positional().empty() || args.has("--out") || args.has("--overlay"))
      throw InputError(
          "fluidbed run --resume: takes only the results folder (and --threads, --set /time/end=T); the "
          "case, overrides and folder are those of the run; usage: " +
          spec.usage);
    // The one override a resumed run takes: a later end time, to run a run on.
    std::optional<double> new_end;
    for (const std::string& set : args.values("--set")) {
      const std::string key = "/time/end=";
      if (set.rfind(key, 0) != 0 || new_end)
        throw InputError("fluidbed run --resume: --set " + set +
                         ": a resumed run takes one override, /time/end=T (a "
                         "later end time); the rest of its case is fixed");
      const std::string value = set.substr(key.size());
      char* stop = nullptr;
      const double t = std::strtod(value.c_str(), &stop);
      if (value.empty() || *stop != '\0' || !std::isfinite(t))
        throw InputError("fluidbed run --resume: --set " + set + ": expected a number of seconds");
      new_end = t;
    }
    return run::resume_run(*args.value("--resume"), threads, command_line, {}, {}, new_end).stopped() ? 3 : 0;
  }
  if (args.positional().size() != 1) throw InputError("fluidbed run: expected a case file; usage: " + spec.usage);
  run::RunOptions options;
  options.case_file = args.positional()[0];
  for (const auto& f : args.values("--overlay")) options.overlays.emplace_back(f);
  options.overrides = args.values("--set");
  if (auto out = args.value("--out")) options.out = *out;
  options.threads = threads;
  options.command_line = command_line;
  return run::run_case(options).stopped() ? 3 : 0;
}

}  // namespace fluidbed::cli
