// `fluidbed stress CASE.json [--out DIR] [--knobs K,...] [--time T] [--max-particles N] [--jobs J]
//                  [--threads T] [--timeout S] [--blow-up-speed V] [--set ...] [--overlay ...] [--dry-run]
//                  [--no-plots]`   (docs/stability.md, "The stability map")
// Runs short variants of a case, one knob at a time, on a small derived case, and classifies each
// as stable, guarded (with the guard's message) or unstable (no guard caught it): OUT/stability.json,
// OUT/stability.md, OUT/plots/stability_map.png. The variants are a sweep (OUT/stress_sweep.json):
// the same command skips finished variants and resumes stopped ones.
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "common/errors.hpp"
#include "common/log.hpp"
#include "common/text.hpp"
#include "sweep/stress.hpp"
#include "sweep/table.hpp"

namespace fluidbed::cli {

namespace fs = std::filesystem;

int cmd_stress(const Tokens& tokens) {
  const ArgSpec spec{
      "stress",
      {{"--out", "DIR", "the map's folder (default runs/stress/<case name>)"},
       {"--knobs", "K,...", "only these knobs (default every knob that applies): " + join(sweep::stress_knobs())},
       {"--time", "T", "simulated seconds of each variant (default 0.2)"},
       {"--max-particles", "N", "particles of the derived case (default 3000; the case's own if fewer)"},
       {"--jobs", "J", "variants at a time (default 1)"},
       {"--threads", "T", "threads per variant (default 1)"},
       {"--timeout", "S", "wall seconds after which a variant counts as hung and is killed (default 600)"},
       {"--blow-up-speed", "V", "a particle faster than this [m/s] makes a finished variant unstable (default 50)"},
       {"--set", "/json/pointer=value", "override a key of the case before the derivation (repeatable)"},
       {"--overlay", "FILE", "a JSON merge patch on the case (repeatable)"},
       {"--dry-run", "", "write the derived case and the variants' sweep file, run nothing"},
       {"--no-plots", "", "skip the map's plot"}},
      1,
      1,
      "fluidbed stress CASE.json [--out DIR] [--knobs K,...] [--time T] [--max-particles N] [--jobs J] "
      "[--threads T] [--timeout S] [--blow-up-speed V] [--set ...] [--overlay ...] [--dry-run] [--no-plots]",
      "Runs short variants of a case over a grid of knobs (DEM step, stiffness, damping, fluid step,\n"
      "viscosity, inlet velocity up to pneumatic transport, ramp, void-fraction clip, density,\n"
      "gravity, grid, rod aspect ratio) on a small derived case and classifies each run: stable,\n"
      "guarded (stopped by a guard, with its message) or unstable (a crash, a hang, a NaN, a blow-up,\n"
      "particles outside a closed column). Writes OUT/stability.json, OUT/stability.md and the map.",
      "  CASE.json  the case\n",
      "fluidbed stress cases/demo/demo.json --knobs dem_step,restitution,cfd_step --jobs 2",
      "0 no variant unstable, 1 some variant unstable (stability.md says which), 2 bad input, 3 stopped by a\n"
      "signal (the same command resumes)"};
  const Args args(spec, tokens);
  sweep::StressOptions o;
  o.case_file = args.positional().at(0);
  o.overrides = args.values("--set");
  for (const auto& v : args.values("--overlay")) o.overlays.push_back(v);
  o.out = args.value("--out").value_or((fs::path("runs") / "stress" / o.case_file.stem()).string());
  o.duration_s = args.number_or("--time").value_or(0.2);
  if (!(o.duration_s > 0.0) || !(o.duration_s <= 1e4))
    throw InputError("fluidbed stress --time: expected a positive number of seconds, got " +
                     shortest_text(o.duration_s));
  o.max_particles = args.integer("--max-particles", 3000);
  if (o.max_particles < 1)
    throw InputError("fluidbed stress --max-particles: expected at least 1, got " + std::to_string(o.max_particles));
  o.blow_up_speed = args.number_or("--blow-up-speed").value_or(50.0);
  if (!(o.blow_up_speed > 0.0)) throw InputError("fluidbed stress --blow-up-speed: expected a positive speed in m/s");
  if (auto k = args.value("--knobs")) o.knobs = split(*k, ',');
  sweep::RunnerOptions r;
  r.out = o.out;
  r.executable = fluidbed_executable();
  r.jobs = static_cast<int>(args.integer("--jobs", 1));
  r.threads = static_cast<int>(args.integer("--threads", 1));
  r.timeout_s = args.number_or("--timeout").value_or(600.0);
  if (r.jobs < 1 || r.jobs > 1024) throw InputError("fluidbed stress --jobs: expected 1 to 1024");
  if (r.threads < 1 || r.threads > 4096) throw InputError("fluidbed stress --threads: expected 1 to 4096");
  if (!(r.timeout_s > 0.0)) throw InputError("fluidbed stress --timeout: expected a positive number of seconds");

  const sweep::Sweep s = sweep::plan_stress(o);
  spdlog::info("stress: {} variants of {} ({} s each) in {}", s.runs.size(), o.case_file.string(),
               shortest_text(o.duration_s), o.out.string());
  if (args.flag("--dry-run")) {
    for (const auto& run : s.runs) std::cout << run.name << "  " << join(run.overrides, " ") << "\n";
    return 0;
  }
  const auto outcomes = sweep::run_sweep(s, r);
  sweep::write_tables(s, o.out, sweep::table_rows(s, o.out, outcomes));
  const auto map = sweep::write_stability_map(s, o, outcomes);
  spdlog::info("stress: {}; map: {}", map["counts"].dump(), (o.out / "stability.md").string());
  if (!args.flag("--no-plots") && !sweep::interrupted()) sweep_plots(o.out);
  if (sweep::interrupted()) return 3;
  return map["counts"].contains("unstable") ? 1 : 0;
}

}  // namespace fluidbed::cli
