#pragma once
// `fluidbed bench coupled` (docs/performance.md): the wall time of N coupling steps of a case (each
// a DEM sub-cycle and the coupling stages deposition -> fluid -> interpolation -> closures), from a
// developed state, per stage and per stage part.
//
// The state: the last checkpoint of a results folder of `fluidbed run` (--from), or else one the
// benchmark prepares once by running the case from its initial bed for develop_s simulated
// seconds into a cache folder (run_case: the run's own machinery) and reuses while the case is
// the same. The steps are the time loop's own coupling steps (run::time_coupling_steps), from the
// restored state, with nothing written; warmup_steps untimed ones come first, so that the first
// neighbour build, the first PCG solves and the allocations are not counted.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace fluidbed::run {

struct CoupledBenchmarkOptions {
  std::filesystem::path case_file;
  std::vector<std::filesystem::path> overlays;  //!< --overlay files, in order
  std::vector<std::string> overrides;           //!< "/json/pointer=value" (--set)
  std::optional<std::filesystem::path> from;    //!< a results folder with checkpoint.h5; none: the cache
  std::filesystem::path cache_dir;              //!< empty: default_coupled_cache_dir()
  double develop_s = 0.5;                       //!< simulated time of the cached state [s]
  std::int64_t steps = 200;                     //!< coupling steps timed
  std::int64_t warmup_steps = 5;                //!< untimed coupling steps before them
  std::optional<int> threads;                   //!< default: OpenMP's
  std::vector<std::string> command_line;        //!< for the cached run's manifest
};

//! ${XDG_CACHE_HOME:-$HOME/.cache}/fluidbed/bench-coupled.
std::filesystem::path default_coupled_cache_dir();

//! Runs the benchmark. Returns, in this order, {"case", "from", "steps", "threads", "particles",
//! "us_per_coupling_step", "us_per_particle_step", "simulated_s_per_wall_hour", "stages" (name ->
//! us per coupling step, in the order of the step), "parts" (stage -> part -> us per coupling step), "load_average_start",
//! "load_average_end", ...}. Throws InputError for bad options, a missing folder or checkpoint, or
//! a checkpoint of another case, before any step.
nlohmann::ordered_json run_coupled_benchmark(const CoupledBenchmarkOptions& options);

}  // namespace fluidbed::run
