// `fluidbed bench dem --shape sphere|ar4 --state dense|agitated [--threads N] [--steps K] [--json]`
// (docs/design.md §4): times the DEM on the paper's bed with the LIGGGHTS anchor's parameters.
#include <cstdio>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "dem/benchmark.hpp"

namespace fluidbed::cli {

int cmd_bench_dem(const Tokens& tokens) {
  const ArgSpec spec{
      "bench dem",
      {{"--shape", "sphere|ar4", "spheres, or spherocylinders of aspect ratio 4 (required)"},
       {"--state", "dense|agitated", "the settled bed, or the bed with random velocities (required)"},
       {"--threads", "N", "OpenMP threads (default OMP_NUM_THREADS, else the cores)"},
       {"--steps", "K", "DEM steps timed (default 10000)"},
       {"--cache", "DIR", "folder of the settled beds (made once, then reused)"},
       {"--json", "", "one JSON object on stdout (us_per_particle_step, steps, threads, ...)"}},
      0,
      0,
      "fluidbed bench dem --shape sphere|ar4 --state dense|agitated [--threads N] [--steps K] [--cache DIR] [--json]",
      "Times the DEM on the paper's bed of 32,500 particles with the LIGGGHTS anchor's contact parameters\n"
      "(docs/dem.md).",
      "",
      "fluidbed bench dem --shape sphere --state dense --threads 2 --steps 2000"};
  const Args args(spec, tokens);
  dem::BenchmarkOptions o;
  o.shape = args.required("--shape");
  o.state = args.required("--state");
  o.threads = static_cast<int>(args.integer("--threads", 0));
  o.steps = args.integer("--steps", 10000);
  if (auto dir = args.value("--cache")) o.cache_dir = *dir;
  const nlohmann::json result = dem::run_benchmark(o);
  if (args.flag("--json")) {
    std::cout << result.dump() << "\n";
  } else {
    std::printf(
        "bench dem %s %s: %.4f us/particle-step, %lld steps on %d threads (%.1f steps/s), %.2f contacts per particle, "
        "%lld rebuilds\n",
        o.shape.c_str(), o.state.c_str(), result["us_per_particle_step"].get<double>(),
        static_cast<long long>(result["steps"].get<std::int64_t>()), result["threads"].get<int>(),
        result["steps_per_second"].get<double>(), result["contacts_per_particle"].get<double>(),
        static_cast<long long>(result["rebuilds"].get<std::int64_t>()));
  }
  return 0;
}

}  // namespace fluidbed::cli
