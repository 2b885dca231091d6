// `fluidbed bench coupled CASE.json [--from RUN_DIR] [--overlay FILE ...] [--set /ptr=value ...]
//  [--steps N] [--threads T] [--cache DIR] [--develop T] [--json]` (docs/design.md §4,
// docs/performance.md): the wall time of coupling steps from a developed state, per stage.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "common/errors.hpp"
#include "run/benchmark.hpp"

namespace fluidbed::cli {

namespace {

std::string load_text(const nlohmann::ordered_json& load) {
  if (!load.is_array() || load.size() != 3) return "?";
  char text[64];
  std::snprintf(text, sizeof text, "%.2f %.2f %.2f", load[0].get<double>(), load[1].get<double>(),
                load[2].get<double>());
  return text;
}

//! The short table of the human-readable output: per stage and part, us per coupling step, us per
//! particle-step and the share of the step.
void print_table(const nlohmann::ordered_json& r) {
  const double total = r["us_per_coupling_step"].get<double>();
  const double per_particle = total > 0.0 ? r["us_per_particle_step"].get<double>() / total : 0.0;
  const int threads = r["threads"].get<int>();
  std::printf(
      "bench coupled %s from %s (t = %.4g s): %lld coupling steps of %lld DEM steps, %lld particles, "
      "%d thread%s\n",
      r["case"].get<std::string>().c_str(), r["from"].get<std::string>().c_str(), r["state_time_s"].get<double>(),
      static_cast<long long>(r["steps"].get<std::int64_t>()),
      static_cast<long long>(r["dem_steps_per_coupling_step"].get<std::int64_t>()),
      static_cast<long long>(r["particles"].get<std::int64_t>()), threads, threads == 1 ? "" : "s");
  std::printf("  %-22s %14s %16s %7s\n", "stage", "us/coupling", "us/particle-step", "share");
  auto row = [&](const std::string& name, double value) {
    std::printf("  %-22s %14.1f %16.4f %6.1f%%\n", name.c_str(), value, value * per_particle,
                total > 0.0 ? 100.0 * value / total : 0.0);
  };
  for (const auto& [name, value] : r["stages"].items()) {
    row(name, value.get<double>());
    if (r["parts"].contains(name))
      for (const auto& [part, us] : r["parts"][name].items()) row("  " + part, us.get<double>());
  }
  row("(between stages)", r["unstaged_us_per_coupling_step"].get<double>());
  row("total", total);
  std::printf("  %.4g simulated s per wall hour; load average %s at the start, %s at the end\n",
              r["simulated_s_per_wall_hour"].get<double>(), load_text(r["load_average_start"]).c_str(),
              load_text(r["load_average_end"]).c_str());
}

}  // namespace

int cmd_bench_coupled(const Tokens& tokens) {
  const ArgSpec spec{
      "bench coupled",
      {{"--from", "RUN_DIR", "start from the last checkpoint of this results folder of fluidbed run"},
       {"--overlay", "FILE", "a JSON merge patch on the case, after its extends chain, before --set (repeatable)"},
       {"--set", "/json/pointer=value", "override one case key (repeatable)"},
       {"--steps", "N", "coupling steps timed (default 200), after 5 untimed warm-up steps"},
       {"--threads", "T", "OpenMP threads (default OMP_NUM_THREADS, else the cores)"},
       {"--cache", "DIR", "folder of the developed states (default ~/.cache/fluidbed/bench-coupled)"},
       {"--develop", "T", "without --from: simulated seconds of the developed state (default 0.5)"},
       {"--json", "", "one JSON object on stdout (us_per_coupling_step, stages, simulated_s_per_wall_hour, ...)"}},
      1,
      1,
      "fluidbed bench coupled CASE.json [--from RUN_DIR] [--overlay FILE ...] [--set /json/pointer=value ...] "
      "[--steps N] [--threads T] [--cache DIR] [--develop T] [--json]",
      "Times N coupling steps of a case (each a DEM sub-cycle, deposition, fluid step, interpolation and\n"
      "closures) from a developed state: the last checkpoint of RUN_DIR, or else a state developed once by\n"
      "running the case from its initial bed for --develop seconds, cached and reused while the case is the\n"
      "same. 5 untimed coupling steps come first (the first neighbour build, solves and allocations are not\n"
      "counted). Prints the wall time per coupling step and per particle-step (one particle, one DEM step)\n"
      "for every stage and its parts, and simulated seconds per wall hour; nothing is written to RUN_DIR\n"
      "(docs/performance.md).",
      "  CASE.json  the case file (docs/case-reference.md), with the particles of RUN_DIR's checkpoint\n",
      "fluidbed bench coupled cases/mema2020/ar1.json --set /fluid/inlet/u_over_umf=2.9 --steps 200 --threads 2"};
  const Args args(spec, tokens);
  run::CoupledBenchmarkOptions o;
  o.case_file = args.positional()[0];
  for (const auto& f : args.values("--overlay")) o.overlays.emplace_back(f);
  o.overrides = args.values("--set");
  o.steps = args.integer("--steps", 200);
  if (o.steps < 1)
    throw InputError("fluidbed bench coupled --steps: expected a positive integer, got '" + *args.value("--steps") +
                     "'");
  if (args.has("--threads")) {
    const long n = args.integer("--threads", 0);
    if (n < 1 || n > 4096)
      throw InputError("fluidbed bench coupled --threads: expected 1 to 4096, got '" + *args.value("--threads") + "'");
    o.threads = static_cast<int>(n);
  }
  if (auto from = args.value("--from")) {
    if (args.has("--cache") || args.has("--develop"))
      throw InputError(
          "fluidbed bench coupled: --cache and --develop make the developed state, which --from gives; use one or "
          "the other");
    o.from = *from;
  }
  if (auto dir = args.value("--cache")) o.cache_dir = *dir;
  if (args.has("--develop")) {
    o.develop_s = args.number("--develop");
    if (!(o.develop_s > 0.0) || !std::isfinite(o.develop_s))
      throw InputError("fluidbed bench coupled --develop: expected a positive number of seconds, got '" +
                       *args.value("--develop") + "'");
  }
  o.command_line = {"fluidbed", "bench", "coupled"};
  o.command_line.insert(o.command_line.end(), tokens.begin(), tokens.end());
  const nlohmann::ordered_json result = run::run_coupled_benchmark(o);
  if (args.flag("--json"))
    std::cout << result.dump() << "\n";
  else
    print_table(result);
  return 0;
}

}  // namespace fluidbed::cli
