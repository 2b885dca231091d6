#pragma once
// The simulation driver behind `fluidbed run` (docs/design.md §1, §4, §5).
//
// It assembles the per-step pipeline from the case and logs it at start: the DEM engine (sphere
// or rod kernels, rolling model, threads); the coupling stages (pipeline/stage.hpp: deposition, fluid
// step, interpolation, closures) once per /time/cfd_step only when a stage factory makes them;
// the series analysis (mixing entropy
// and Lacey index only when /analysis/mixing is not null, orientation only for rods). It runs the
// time loop with series, snapshots and checkpoints at their intervals (integer multiples of the
// time step, so event times are exact step counts), shows progress, accumulates per-stage wall
// times and turns NaN/guard failures into RunError after writing what it has.
//
// Resume: a checkpoint holds the complete state (particles with forces and hydrodynamic terms,
// contact histories, the series, the snapshot index, the state of every coupling stage). Both the uninterrupted and the resumed run
// rebuild the neighbour list at every checkpoint, so that a resumed run is bit-identical to an
// uninterrupted one on the same thread count (all outputs except wall times).
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pipeline/stage.hpp"

namespace fluidbed::run {

struct RunOptions {
  std::filesystem::path case_file;
  std::vector<std::filesystem::path> overlays;  //!< --overlay files (JSON merge patches), in order
  std::vector<std::string> overrides;           //!< "--set /json/pointer=value" arguments (without --set)
  std::optional<std::filesystem::path> out;     //!< results folder; default_results_dir() if absent
  std::optional<int> threads;                   //!< default: OpenMP's (OMP_NUM_THREADS or the cores)
  std::vector<std::string> command_line;        //!< for the manifest
  std::optional<bool> progress_on_terminal;     //!< default: whether stderr is a terminal
  //! Builds the coupling stages. Empty: the standard coupling (coupling/stages.hpp), which makes
  //! none for a DEM-only case. A factory that makes no stage for a case with /fluid: refused.
  pipeline::StageFactory stages;
};

struct RunResult {
  std::filesystem::path dir;
  nlohmann::json summary;
  //! Stopped by SIGTERM, SIGINT or SIGUSR1 (summary status "stopped", `fluidbed run` exits 3).
  bool stopped() const { return summary.value("status", "") == "stopped"; }
};

//! `fluidbed run CASE`. Throws InputError for a bad case, a results folder in use or a bad bed
//! file (before any work), RunError for a failure while running (summary.json then says "failed").
//!
//! Signals: for the time loop (not the set-up before it: a bed being generated stops as before)
//! SIGTERM, SIGINT and SIGUSR1 stop the run (run/stop_signals.hpp): at the next end of a coupling
//! step where a checkpoint keeps the run bit-identical (a scheduled checkpoint, or a DEM step that
//! rebuilt the neighbour list; after 10 s of wall time at the next coupling step anyway), it writes
//! the checkpoint, summary.json with status "stopped" and stop_signal, and returns (stopped()).
//! `--resume` then continues bit-identically. /output/checkpoint_wall_interval checkpoints by wall
//! time at such steps too, so that it never changes the results.
RunResult run_case(const RunOptions& options);

//! `fluidbed run --resume DIR [--set /time/end=T]`: continues from DIR/checkpoint.h5. `threads`
//! defaults to the run's own thread count (a different count still runs, but is not bit-identical).
//! `new_end` runs an unfinished or finished run on to a later end time T (case.json is rewritten);
//! bit-identical to an uninterrupted run to T when the old end is a multiple of the checkpoint interval.
RunResult resume_run(const std::filesystem::path& dir, std::optional<int> threads,
                     const std::vector<std::string>& command_line, std::optional<bool> progress_on_terminal = {},
                     const pipeline::StageFactory& stages = {}, std::optional<double> new_end = {});

//! What `fluidbed bench coupled` measured (run/benchmark.hpp): wall times [s] over the timed
//! coupling steps.
struct StepTimings {
  std::int64_t steps = 0;                        //!< coupling steps timed
  std::int64_t warmup_steps = 0;                 //!< untimed coupling steps before them
  std::int64_t dem_steps_per_coupling_step = 0;  //!< /time/cfd_step / /time/dem_step
  double coupling_step_s = 0.0;                  //!< simulated time per coupling step [s]
  double state_time_s = 0.0;                     //!< simulated time of the checkpoint [s]
  double start_time_s = 0.0;                     //!< simulated time at the first timed step [s]
  double wall_s = 0.0;                           //!< wall time of the timed steps, end to end [s]
  std::size_t particles = 0;
  int threads = 0;
  std::int64_t rebuilds = 0;  //!< neighbour-list rebuilds during the timed steps
  //! A stage of the step with the wall time of its parts (pipeline::CouplingStage::part_times).
  struct Stage {
    std::string name;
    double seconds = 0.0;
    std::vector<std::pair<std::string, double>> parts;
  };
  //! In the order of the step: dem (parts neighbour, forces, integration), then every coupling stage.
  std::vector<Stage> stages;
};

//! `fluidbed bench coupled`: restores the state of `checkpoint` as `run --resume` does, for case
//! `c` (which may differ from the run's in anything that keeps the state valid, e.g. the inlet
//! velocity), runs `warmup` untimed and then `steps` timed coupling steps with the time loop's own
//! coupling step, and writes nothing (no series, snapshot, checkpoint or log file). Throws
//! InputError when the checkpoint does not belong to the case (particles, fluid grid, models) or
//! the case has no coupling stages (DEM-only).
StepTimings time_coupling_steps(const Case& c, const std::filesystem::path& checkpoint, std::optional<int> threads,
                                std::int64_t warmup, std::int64_t steps, const pipeline::StageFactory& stages = {});

//! The default results folder of a case: runs/<case file name without .json> in the working folder.
std::filesystem::path default_results_dir(const std::filesystem::path& case_file);

}  // namespace fluidbed::run
