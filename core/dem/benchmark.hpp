#pragma once
// `fluidbed bench dem` (docs/design.md §4): the DEM on the paper's bed of 32,500 particles with exactly
// the LIGGGHTS anchor's contact parameters and skin (tools/bench/liggghts/in.params,
// docs/liggghts-reference.md), settled once from a lattice and cached as a particle-state file
// with its contact histories (so that the dense run continues the settled state as LIGGGHTS
// continues from its restart).
//   dense:    the settled bed at rest, gravity only;
//   agitated: 0.95 m g upward on every particle (through the hydrodynamic force hook) and all
//             velocities redrawn from N(0, 0.3 m/s) per component every 100 steps; the redraw is
//             not timed, as in LIGGGHTS (`run 100 pre no post no`).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace fluidbed::dem {

struct BenchmarkOptions {
  std::string shape = "sphere";     //!< sphere | ar4
  std::string state = "dense";      //!< dense | agitated
  int threads = 0;                  //!< 0: OpenMP default
  std::int64_t steps = 10000;       //!< timed steps (agitated: a multiple of 100)
  std::filesystem::path cache_dir;  //!< empty: ${XDG_CACHE_HOME:-$HOME/.cache}/fluidbed
};

//! The default cache folder.
std::filesystem::path default_cache_dir();

//! Runs the benchmark and returns {"us_per_particle_step", "steps", "threads",
//! "contacts_per_particle", ...}. Throws InputError on bad options.
nlohmann::json run_benchmark(const BenchmarkOptions& options);

}  // namespace fluidbed::dem
