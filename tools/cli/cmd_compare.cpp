// `fluidbed compare SWEEP.json [--out DIR] [--jobs J] [--threads T] [--dry-run | --report] [--no-plots]
//                   [--run NAME]... [--beds] [--backend local|slurm ...]`   (docs/design.md §4)
// Runs the runs of a sweep file (docs/study.md) as separate `fluidbed run` processes, J at a time,
// skipping finished ones and resuming unfinished ones; writes the table (OUT/table.{csv,md},
// OUT/compare.json), the error budget where the sweep has a reference group (OUT/accuracy.{json,md},
// sweep/accuracy.hpp), and the plots (OUT/plots/, tools/plots/plot_sweep.py with /usr/bin/python3),
// and prints the Markdown table on stdout. --report runs nothing: the table and plots of what the
// folders hold now (a sweep in progress, or one stopped to be resumed later). Exit status: 0 every run finished, 1 some did not (the
// table says which and why), 2 a bad sweep file or usage, 3 stopped by SIGINT, SIGTERM or SIGUSR1
// (passed on to the running runs, which checkpoint; the same command resumes them). With
// --backend slurm the runs become a Slurm job array instead (sweep/slurm.hpp, docs/cluster.md).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "common/build_info.hpp"
#include "common/errors.hpp"
#include "common/log.hpp"
#include "sweep/accuracy.hpp"
#include "sweep/runner.hpp"
#include "sweep/slurm.hpp"
#include "sweep/sweep.hpp"
#include "sweep/table.hpp"

extern char** environ;

namespace fluidbed::cli {
namespace {

namespace fs = std::filesystem;

fs::path this_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw RunError("fluidbed compare: cannot find its own executable (/proc/self/exe): " + ec.message());
  return self;
}

bool is_executable(const fs::path& p) { return ::access(p.c_str(), X_OK) == 0; }

// The Python for the plots: $FLUIDBED_PYTHON, else /usr/bin/python3 (the system one, with the
// Debian numpy, h5py and matplotlib that tools/setup.sh installs), else python3 on PATH.
std::string plot_python() {
  if (const char* p = std::getenv("FLUIDBED_PYTHON"); p && *p) return p;
  if (is_executable("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

// tools/plots/plot_sweep.py: $FLUIDBED_PLOTS_DIR, the installed copy (<prefix>/share/fluidbed/plots),
// or the source tree this executable was built from.
fs::path plot_script(const fs::path& exe) {
  std::error_code ec;
  if (const char* d = std::getenv("FLUIDBED_PLOTS_DIR"); d && *d) return fs::path(d) / "plot_sweep.py";
  const fs::path installed = exe.parent_path().parent_path() / "share" / "fluidbed" / "plots" / "plot_sweep.py";
  if (fs::is_regular_file(installed, ec)) return installed;
  return fs::path(build_info::source_dir) / "tools" / "plots" / "plot_sweep.py";
}

// Runs the plot script on the sweep folder; its output goes to stderr. 0 plots made, 1 failed,
// 3 skipped because the Python lacks numpy, h5py or matplotlib.
int make_plots(const fs::path& exe, const fs::path& out) {
  const fs::path script = plot_script(exe);
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) {
    spdlog::warn("compare: plots skipped: no plot script at {} (set FLUIDBED_PLOTS_DIR to the tools/plots folder)",
                 script.string());
    return 3;
  }
  std::vector<std::string> argv{plot_python(), script.string(), out.string()};
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, 2, 1);  // stdout carries the table only
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    spdlog::warn("compare: plots skipped: cannot start {}: {}", argv[0], std::strerror(rc));
    return 3;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return 0;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3) return 3;
  return 1;
}

// `--backend slurm`: the plan, then the scripts (--dry-run) or their submission.
int compare_on_slurm(const sweep::Sweep& s, const fs::path& out, const Args& args, int cpus, long jobs) {
  sweep::SlurmOptions o;
  o.out = out;
  o.executable = this_executable();
  o.cpus_per_task = cpus;
  if (args.has("--jobs")) o.max_running = static_cast<int>(jobs);
  if (auto p = args.value("--partition")) {
    sweep::check_slurm_partition(*p);
    o.partition = *p;
  }
  if (auto t = args.value("--time")) {
    sweep::check_slurm_time(*t);
    o.time = *t;
  }
  for (const auto& e : args.values("--sbatch")) {
    sweep::check_sbatch_option(e);
    o.extra.push_back(e);
  }
  bool invalid = false;
  for (const auto& l : sweep::dry_run(s, out))
    if (l.action == "invalid") {
      spdlog::error("compare: {}: invalid case: {}", l.run, l.error);
      invalid = true;
    }
  const sweep::SlurmPlan plan = sweep::plan_slurm(s, o);
  for (const auto& r : plan.refused) spdlog::error("compare: refused: {}", r);
  spdlog::info("compare: {} runs in {}: {} to submit, {} finished, {} still queued{}{}", s.runs.size(), out.string(),
               plan.tasks.size(), plan.skipped.size(), plan.queued.size(), plan.queued.empty() ? "" : ": ",
               join(plan.queued));
  if (args.flag("--dry-run")) {
    if (!plan.beds_script.empty())
      std::cout << "# ---- " << (out / "slurm" / "beds.sbatch").string() << "\n" << plan.beds_script;
    if (!plan.runs_script.empty())
      std::cout << "# ---- " << (out / "slurm" / "runs.sbatch").string() << "\n" << plan.runs_script;
    if (plan.tasks.empty()) std::cout << "# nothing to submit\n";
    return invalid ? 2 : 0;
  }
  if (invalid)
    throw InputError("fluidbed compare: some cases of " + s.file.string() +
                     " are invalid (above); nothing was submitted");
  if (plan.tasks.empty()) {
    std::cout << "nothing to submit: " << plan.skipped.size() << " finished, " << plan.queued.size()
              << " still queued; the table: fluidbed compare " << s.file.string() << " --out " << out.string()
              << " --report\n";
    return plan.refused.empty() ? 0 : 1;
  }
  for (const auto& line : sweep::submit_slurm(s, o, plan)) std::cout << "submitted " << line << "\n";
  std::cout << "follow with: squeue --me; the table as the runs end: fluidbed compare " << s.file.string() << " --out "
            << out.string() << " --report\n";
  return plan.refused.empty() ? 0 : 1;
}

// `--run NAME ...` (each task of a Slurm array runs one): start, resume or skip those runs; the
// sweep's table is --report's.
int compare_runs(const sweep::Sweep& s, const sweep::RunnerOptions& options) {
  const auto outcomes = sweep::run_sweep(s, options);
  bool all_finished = true;
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    const auto state = sweep::folder_state(sweep::run_dir(options.out, s.runs[i].name));
    all_finished = all_finished && state == sweep::FolderState::finished;
    std::cout << s.runs[i].name << ": " << outcomes[i].action << ", " << sweep::to_string(state)
              << (outcomes[i].error.empty() ? "" : " (" + outcomes[i].error + ")") << "\n";
  }
  if (sweep::interrupted()) return 3;
  for (const auto& o : outcomes)
    if (o.exit_code == 3) return 3;  // stopped by a signal sent to the run itself
  return all_finished ? 0 : 1;
}

}  // namespace

fs::path fluidbed_executable() { return this_executable(); }
int sweep_plots(const fs::path& out) { return make_plots(this_executable(), out); }

int cmd_compare(const Tokens& tokens) {
  const ArgSpec spec{
      "compare",
      {{"--out", "DIR", "the sweep's folder (default runs/<sweep name>)"},
       {"--jobs", "J", "runs at a time (default 1; with slurm: array tasks at a time, default as the cluster allows)"},
       {"--threads", "T", "threads per run (default the cores / J)"},
       {"--dry-run", "",
        "print what would be run, resumed or skipped, and check every case (slurm: print the scripts)"},
       {"--report", "", "the table and plots of what the folders hold now; run nothing"},
       {"--no-plots", "", "skip the figures (tools/plots/plot_sweep.py)"},
       {"--run", "NAME", "only this run of the sweep (repeatable); no table (that is --report's)"},
       {"--beds", "", "make the bed files that the runs starting afresh generate, then stop"},
       {"--backend", "local|slurm", "local: run here (default); slurm: submit a job array (docs/cluster.md)"},
       {"--partition", "P", "slurm: sbatch --partition"},
       {"--time", "T", "slurm: sbatch --time per run (e.g. 12:00:00); the run checkpoints before it"},
       {"--cpus-per-task", "C", "slurm: CPUs and threads per run (default --threads, else 1)"},
       {"--sbatch", "OPTION", "slurm: one more sbatch option, e.g. --sbatch=--account=abc (repeatable)"}},
      1,
      1,
      "fluidbed compare SWEEP.json [--out DIR] [--jobs J] [--threads T] [--dry-run | --report] [--no-plots] "
      "[--run NAME]... | fluidbed compare SWEEP.json --backend slurm [--partition P] [--time T] "
      "[--cpus-per-task C] [--sbatch OPTION]... [--dry-run | --report]",
      "Runs the runs of a sweep file as separate `fluidbed run` processes, skipping finished ones and\n"
      "resuming stopped ones; writes the table and plots and prints the table (docs/study.md).\n"
      "SIGINT, SIGTERM and SIGUSR1 are passed on to the running runs, which checkpoint (exit 3).\n"
      "--backend slurm writes a bed job and a job array (one task per run still to do) into OUT/slurm\n"
      "and submits them with sbatch; the same command resubmits what is not finished (docs/cluster.md).",
      "  SWEEP.json  the sweep file\n",
      "fluidbed compare cases/mema2020/sweep.json --jobs 2",
      "0 every run finished (slurm: submitted), 1 some did not (the table says which and why), 2 a bad sweep\n"
      "file or usage, 3 stopped by a signal (the runs checkpointed; the same command resumes them)"};
  const Args args(spec, tokens);
  const long jobs = args.integer("--jobs", 1);
  if (jobs < 1 || jobs > 1024)
    throw InputError("fluidbed compare --jobs: expected 1 to 1024, got " + std::to_string(jobs));
  std::optional<int> requested_threads;
  if (args.has("--threads")) {
    const long t = args.integer("--threads", 1);
    if (t < 1 || t > 4096) throw InputError("fluidbed compare --threads: expected 1 to 4096, got " + std::to_string(t));
    requested_threads = static_cast<int>(t);
  }
  const std::string backend = args.value("--backend").value_or("local");
  if (backend != "local" && backend != "slurm")
    throw InputError("fluidbed compare --backend: unknown backend '" + backend + "'; valid: local, slurm");
  if (backend == "local")
    for (const char* o : {"--partition", "--time", "--cpus-per-task", "--sbatch"})
      if (args.has(o)) throw InputError(std::string("fluidbed compare ") + o + ": only with --backend slurm");
  const bool only = args.has("--run"), beds = args.flag("--beds");
  if ((only || beds) && (backend == "slurm" || args.flag("--dry-run") || args.flag("--report")))
    throw InputError(std::string("fluidbed compare ") + (beds ? "--beds" : "--run") +
                     ": runs here, without --backend slurm, --dry-run or --report");
  if (only && beds) throw InputError("fluidbed compare: --run and --beds exclude each other");

  const sweep::Sweep s = sweep::load_sweep(args.positional()[0]);
  const fs::path out = args.value("--out") ? fs::path(*args.value("--out")) : fs::path("runs") / s.name;

  if (args.flag("--dry-run") && args.flag("--report"))
    throw InputError(
        "fluidbed compare: --dry-run and --report exclude each other (the plan, or the table of what ran)");
  if (backend == "slurm" && !args.flag("--report")) {
    long cpus = requested_threads.value_or(1);
    if (args.has("--cpus-per-task")) cpus = args.integer("--cpus-per-task", 1);
    if (cpus < 1 || cpus > 4096)
      throw InputError("fluidbed compare --cpus-per-task: expected 1 to 4096, got " + std::to_string(cpus));
    return compare_on_slurm(s, out, args, static_cast<int>(cpus), jobs);
  }
  if (beds) {
    sweep::make_beds(s, out, sweep::threads_per_run(1, requested_threads));
    return 0;
  }
  if (args.flag("--dry-run")) {
    const auto lines = sweep::dry_run(s, out);
    bool invalid = false;
    std::cout << "# " << s.name << ": " << s.runs.size() << " runs into " << out.string() << "\n";
    for (const auto& l : lines) {
      std::cout << l.run << "  case " << l.case_name << "  U/U_mf "
                << (l.u_over_umf.is_null() ? "-" : l.u_over_umf.dump()) << "  " << l.action
                << (l.error.empty() ? "" : ": " + l.error) << "\n";
      invalid = invalid || l.action == "invalid";
    }
    return invalid ? 2 : 0;
  }

  sweep::RunnerOptions options;
  options.out = out;
  options.executable = this_executable();
  options.jobs = static_cast<int>(jobs);
  options.threads = sweep::threads_per_run(options.jobs, requested_threads);
  const int cores = sweep::available_cores();
  if (options.jobs * options.threads > cores)
    spdlog::warn("compare: {} jobs x {} threads = {} exceeds the {} cores available; the runs will compete for them",
                 options.jobs, options.threads, options.jobs * options.threads, cores);

  if (only) return compare_runs(sweep::only_runs(s, args.values("--run")), options);

  const bool report = args.flag("--report");
  if (std::error_code ec; report && !fs::is_directory(out, ec))
    throw InputError("fluidbed compare --report: " + out.string() +
                     ": no such sweep folder (nothing of this sweep has run there; run it, or give --out)");
  const auto outcomes =
      report ? std::vector<sweep::RunOutcome>(s.runs.size(), sweep::RunOutcome{"report", std::nullopt, ""})
             : sweep::run_sweep(s, options);
  const auto rows = sweep::table_rows(s, out, outcomes);
  sweep::write_tables(s, out, rows);
  if (s.has_reference()) {
    sweep::write_accuracy(s, out, rows);
    spdlog::info("compare: error budget: {}", (out / "accuracy.md").string());
  }
  std::size_t finished = 0;
  for (const auto& row : rows) finished += row["status"] == "finished";
  spdlog::info("compare: {} of {} runs finished; table: {}", finished, rows.size(), (out / "table.md").string());

  int rc = sweep::all_finished(rows) ? 0 : 1;
  if (!args.flag("--no-plots") && !sweep::interrupted()) {
    const int plots = make_plots(options.executable, out);
    if (plots == 0)
      spdlog::info("compare: plots: {}", (out / "plots").string());
    else if (plots == 1) {
      spdlog::error("compare: the plot script failed (its messages are above); the table is complete");
      rc = 1;
    }
  }
  std::cout << sweep::table_markdown(s, out, rows);
  if (sweep::interrupted()) {
    spdlog::warn("compare: stopped by a signal; run the same command again to continue the sweep");
    return 3;
  }
  return rc;
}

}  // namespace fluidbed::cli
