#pragma once
// `fluidbed compare SWEEP --backend slurm` (docs/cluster.md): the sweep as Slurm batch jobs.
//
//   OUT/slurm/runs-<hash>.txt the sweep's run names, line k + 1 = array index k (every run, in file
//                            order; one file per distinct list, so queued tasks keep theirs)
//   OUT/slurm/beds.sbatch    one job that makes the bed files the runs generate (when some are missing
//                            or made for another case)
//   OUT/slurm/runs.sbatch    a job array, one task per run still to do, after the bed job
//   OUT/slurm/submitted.json the job ids of the last submission (compare refuses to submit a run twice)
//   OUT/logs/slurm-<job>_<task>.out   each task's own messages; the run's log is OUT/logs/<run>.log
//
// Each task runs `fluidbed compare SWEEP --out OUT --run NAME` in a job step (srun), so it starts
// the run, resumes it from its checkpoint, or skips it when finished: a requeued or resubmitted
// task continues where its run stopped. Slurm's time limit (SIGTERM) and `--signal=USR1@120`
// reach the run, which checkpoints and exits 3. Submitting the sweep again submits the runs that
// are not finished and not queued.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sweep/sweep.hpp"

namespace fluidbed::sweep {

struct SlurmOptions {
  std::filesystem::path out;         //!< the sweep's folder (made absolute in the scripts)
  std::filesystem::path executable;  //!< the `fluidbed` the jobs run
  std::string partition;             //!< sbatch --partition; "" = the cluster's default
  std::string time;                  //!< sbatch --time per task; "" = the partition's default
  int cpus_per_task = 1;             //!< threads per run
  std::vector<std::string> extra;    //!< more sbatch options, one per #SBATCH line ("--account=abc")
  int signal_lead_s = 120;           //!< USR1 this long before the time limit: checkpoint, exit 3
  int max_running = 0;               //!< tasks running at once (--array=...%N); 0 = as the cluster allows
};

//! Throws InputError unless `t` is a Slurm time: M, M:S, H:M:S, D-H, D-H:M or D-H:M:S.
void check_slurm_time(const std::string& t);
//! Throws InputError unless `p` is a partition name (letters, digits, "_.-", comma-separated).
void check_slurm_partition(const std::string& p);
//! Throws InputError unless `o` is one sbatch long option ("--name=value" or "--flag", no newline,
//! not one that compare writes itself: --array, --output, --job-name, --cpus-per-task, --dependency).
void check_sbatch_option(const std::string& o);

//! What one submission does.
struct SlurmPlan {
  std::vector<std::size_t> tasks;                   //!< sweep run indices to submit (= array indices)
  std::vector<std::filesystem::path> beds;          //!< bed files the runs generate: missing, or made for another case
  std::vector<std::string> skipped, queued;         //!< run names: finished; still in the queue (job id)
  std::vector<std::string> refused;                 //!< "run: why" (a folder of another case)
  std::string runs_list, beds_script, runs_script;  //!< file contents
  std::string runs_list_name;                       //!< "runs-<hash>.txt"
};

//! Classifies the runs (finished, queued under the last submission, to do) and writes the scripts'
//! text; reads OUT but writes nothing. Asks `squeue` which tasks of OUT/slurm/submitted.json are
//! still queued or running; throws RunError if it cannot tell (a run must never run twice at once).
SlurmPlan plan_slurm(const Sweep& sweep, const SlurmOptions& options);

//! Writes the scripts into OUT/slurm and submits them with sbatch (the array after the bed job,
//! cancelled if that fails), records OUT/slurm/submitted.json and returns the lines to print:
//! the job ids and what to run next. Throws RunError if sbatch is missing or refuses.
std::vector<std::string> submit_slurm(const Sweep& sweep, const SlurmOptions& options, const SlurmPlan& plan);

}  // namespace fluidbed::sweep
