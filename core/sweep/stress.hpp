#pragma once
// `fluidbed stress CASE` (docs/stability.md, "The stability map"): short variants of a case over a
// grid of knobs, each classified as
//
//   stable     finished with finite results, no particle outside the column, no blow-up
//   guarded    stopped by a guard with its message (exit 1 or 2)
//   unstable   no guard caught it: a crash (signal), a hang (killed at the time limit), a NaN or
//              infinite number in summary.json, particles outside a closed column, or a particle
//              faster than the blow-up speed
//
// The variants run on a small derived case, so that a map takes minutes: at most `max_particles`
// particles in a column narrowed in x and y to keep the bed height and the cell size, each bed
// generated once per variant that changes what a bed depends on (and cached in OUT/beds/). The
// variants are a sweep file, OUT/stress_sweep.json, run by the sweep runner into OUT/runs/; the map
// is OUT/stability.json and OUT/stability.md (and OUT/plots/stability_map.png, tools/plots).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sweep/runner.hpp"

namespace fluidbed::sweep {

struct StressOptions {
  std::filesystem::path case_file;
  std::vector<std::string> overrides;           //!< --set on the case, before the derivation
  std::vector<std::filesystem::path> overlays;  //!< --overlay
  std::filesystem::path out;
  double duration_s = 0.2;            //!< simulated time of each variant [s]
  std::int64_t max_particles = 3000;  //!< the derived bed's size
  double blow_up_speed = 50.0;        //!< a particle faster than this is a blow-up [m/s]
  std::vector<std::string> knobs;     //!< empty: every knob that applies to the case
};

//! The knobs a stress map can vary, in map order.
const std::vector<std::string>& stress_knobs();

//! Writes the derived case (OUT/base.json) and the sweep of its variants (OUT/stress_sweep.json)
//! and loads that sweep. Throws InputError (a case that does not load, an unknown knob).
Sweep plan_stress(const StressOptions& options);

//! Classifies every run of the stress sweep and writes OUT/stability.json and OUT/stability.md;
//! returns the JSON.
nlohmann::ordered_json write_stability_map(const Sweep& sweep, const StressOptions& options,
                                           const std::vector<RunOutcome>& outcomes);

}  // namespace fluidbed::sweep
