// `fluidbed run CASE.json [--out DIR] [--set /json/pointer=value ...] [--threads N]`
// `fluidbed run --resume DIR [--threads N] [--set /time/end=T]`               (docs/design.md §4)
#include <cmath>
#include <cstdlib>

#include "args.hpp"
#include "commands.hpp"
#include "common/errors.hpp"
#include "run/driver.hpp"

namespace fluidbed::cli {

int cmd_run(const Tokens& tokens) {
  const ArgSpec spec{"run",
                     {"--out", "--set", "--threads", "--resume"},
                     {},
                     0,
                     1,
                     "fluidbed run CASE.json [--out DIR] [--set /json/pointer=value ...] [--threads N] | "
                     "fluidbed run --resume DIR [--threads N] [--set /time/end=T]"};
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
    if (!args.positional().empty() || args.has("--out"))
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
    run::resume_run(*args.value("--resume"), threads, command_line, {}, {}, new_end);
    return 0;
  }
  if (args.positional().size() != 1) throw InputError("fluidbed run: expected a case file; usage: " + spec.usage);
  run::RunOptions options;
  options.case_file = args.positional()[0];
  options.overrides = args.values("--set");
  if (auto out = args.value("--out")) options.out = *out;
  options.threads = threads;
  options.command_line = command_line;
  run::run_case(options);
  return 0;
}

}  // namespace fluidbed::cli
