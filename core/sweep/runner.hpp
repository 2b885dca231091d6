#pragma once
// Running a sweep (`fluidbed compare`): each run is a separate `fluidbed run` process, `jobs` at a
// time, each with `threads` threads. The sweep's folder:
//
//   OUT/runs/<run>/      the results folder of each run (docs/outputs.md)
//   OUT/logs/<run>.log   the run's stdout and stderr, appended at each attempt
//   OUT/table.{csv,md,json}, OUT/plots/   (sweep/table.hpp, tools/plots/)
//
// A run whose folder holds a finished run is skipped; one with a checkpoint (stopped by a signal, killed, or failed
// after its first checkpoint) is continued with `fluidbed run --resume`; one that stopped before
// its first checkpoint (no state worth keeping) is moved aside to OUT/runs/<run>.previous and run
// again. A folder whose case differs from what the sweep now asks for is refused, not overwritten.
// A failed run is reported (exit code, last error line) and the others go on.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "common/text.hpp"
#include "sweep/sweep.hpp"

namespace fluidbed::sweep {

std::filesystem::path run_dir(const std::filesystem::path& out, const std::string& run);
std::filesystem::path log_file(const std::filesystem::path& out, const std::string& run);

//! What a run's results folder holds.
enum class FolderState {
  empty,      //!< absent, or empty: start the run
  finished,   //!< summary.json says "finished": skip it
  resumable,  //!< a checkpoint and not finished (killed, or failed): `fluidbed run --resume`
  stale,      //!< not finished, no checkpoint (stopped before its first one): start again
};
FolderState folder_state(const std::filesystem::path& dir);
const char* to_string(FolderState s);

//! The case a run of `plan` will have (load_case with the plugin registry, so that model
//! parameters are completed as `fluidbed run` completes them). Throws InputError.
Case planned_case(const PlannedRun& plan);

//! The differences between the case stored in a results folder (case.json) and `planned`, as
//! "<pointer> (folder: <value>, sweep: <value>)" items; the bed file's path (made absolute when
//! the run starts), the wall-time checkpoint interval and the top-level description are not
//! compared. Empty if they agree or the folder has no case.json. A later /time/end in `planned`
//! is not a difference either: the run is run on to it (`fluidbed run --resume DIR --set
//! /time/end=T`), and `run_on_to`, when given, receives that end.
std::vector<std::string> case_differences(const std::filesystem::path& dir, const nlohmann::json& planned,
                                          std::optional<double>* run_on_to = nullptr);
//! The same for a case held elsewhere (`stored`: a results folder's case.json, or an archived run's).
std::vector<std::string> case_differences(const nlohmann::json& stored, const nlohmann::json& planned,
                                          std::optional<double>* run_on_to = nullptr);

//! Where a planned run stands against its folder, as run_sweep and the Slurm backend see it.
struct RunStatus {
  FolderState state = FolderState::empty;
  std::optional<Case> planned;      //!< the run's case; absent if it does not load (its run reports why)
  std::optional<double> run_on_to;  //!< finished or stopped earlier and to be run on to this later end
  std::string refused;              //!< non-empty: the folder holds a run of another case (why)
  bool skip() const { return refused.empty() && state == FolderState::finished && !run_on_to; }
};
RunStatus run_status(const PlannedRun& plan, const std::filesystem::path& out);

//! The bed file a run generates when it is missing (/particles/initial/file with generate),
//! absolute; "" if none.
std::filesystem::path generated_bed(const Case& c);

//! Threads per run: `requested`, else max(1, cores / jobs), with cores the CPUs this process may
//! use (sched_getaffinity).
int threads_per_run(int jobs, std::optional<int> requested);

//! A wall time for people: "12.3 s", "4 min 05 s", "2 h 07 min" (common/text.hpp).
using fluidbed::duration_text;
int available_cores();

struct RunnerOptions {
  std::filesystem::path out;         //!< the sweep's folder
  std::filesystem::path executable;  //!< the `fluidbed` the runs use (normally this process's)
  int jobs = 1;
  int threads = 1;                  //!< per run
  double status_interval_s = 60.0;  //!< progress lines of the running runs
  double timeout_s = 0.0;           //!< > 0: a run still going after this wall time is killed (fluidbed stress)
};

//! What happened to one run in this invocation.
struct RunOutcome {
  std::string action;            //!< "skipped", "ran", "resumed", "refused", "interrupted", "not run",
                                 //!< "report" (compare --report: nothing was run)
  std::optional<int> exit_code;  //!< of the `fluidbed run` process (128 + signal if killed)
  std::string error;             //!< why it failed: its last error line, or why it was refused
};

//! Runs (or skips, or resumes) every run of the sweep. SIGINT, SIGTERM and SIGUSR1 are passed on to
//! the running runs, which checkpoint and exit 3 (resumed by running the sweep again), and no more
//! are started. A run that exits 3 (stopped by a signal, whoever sent it) is "interrupted", not
//! failed, and resumable. Throws RunError if the folders cannot be made.
std::vector<RunOutcome> run_sweep(const Sweep& sweep, const RunnerOptions& options);

//! True if the last run_sweep() was stopped by SIGINT, SIGTERM or SIGUSR1.
bool interrupted();

//! `compare --beds` (the bed job of --backend slurm): makes the bed file of every run that starts
//! afresh and generates one (/particles/initial/file with generate), one run per file, or checks
//! that it is present and made from its case's specification; one log line per file. Throws
//! InputError (a case that does not load) or RunError (a bed that does not come to rest).
void make_beds(const Sweep& sweep, const std::filesystem::path& out, int threads);

//! The sweep with only the named runs (`compare --run`). Throws InputError naming a run the sweep
//! does not have, with a did-you-mean and the run names.
Sweep only_runs(const Sweep& sweep, const std::vector<std::string>& names);

//! One line per run for `--dry-run`: what would happen and whether its case is valid.
struct PlanLine {
  std::string run, case_name, action, error;
  nlohmann::json u_over_umf;  //!< null without a fluid
};
std::vector<PlanLine> dry_run(const Sweep& sweep, const std::filesystem::path& out);

}  // namespace fluidbed::sweep
