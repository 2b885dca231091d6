// `fluidbed compare SWEEP.json [--out DIR] [--jobs J] [--threads T] [--dry-run | --report] [--no-plots]`
//                                                                                 (docs/design.md §4)
// Runs the runs of a sweep file (docs/study.md) as separate `fluidbed run` processes, J at a time,
// skipping finished ones and resuming unfinished ones; writes the table (OUT/table.{csv,md},
// OUT/compare.json) and the plots (OUT/plots/, tools/plots/plot_sweep.py with /usr/bin/python3),
// and prints the Markdown table on stdout. --report runs nothing: the table and plots of what the
// folders hold now (a sweep in progress, or one stopped to be resumed later). Exit status: 0 every run finished, 1 some did not (the
// table says which and why), 2 a bad sweep file or usage, 3 stopped by SIGINT, SIGTERM or SIGUSR1
// (passed on to the running runs, which checkpoint; the same command resumes them).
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
#include "sweep/runner.hpp"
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

}  // namespace

int cmd_compare(const Tokens& tokens) {
  const ArgSpec spec{
      "compare",
      {{"--out", "DIR", "the sweep's folder (default runs/<sweep name>)"},
       {"--jobs", "J", "runs at a time (default 1)"},
       {"--threads", "T", "threads per run (default the cores / J)"},
       {"--dry-run", "", "print what would be run, resumed or skipped, and check every case; run nothing"},
       {"--report", "", "the table and plots of what the folders hold now; run nothing"},
       {"--no-plots", "", "skip the figures (tools/plots/plot_sweep.py)"}},
      1,
      1,
      "fluidbed compare SWEEP.json [--out DIR] [--jobs J] [--threads T] [--dry-run | --report] [--no-plots]",
      "Runs the runs of a sweep file as separate `fluidbed run` processes, skipping finished ones and\n"
      "resuming stopped ones; writes the table and plots and prints the table (docs/study.md).\n"
      "SIGINT, SIGTERM and SIGUSR1 are passed on to the running runs, which checkpoint (exit 3).",
      "  SWEEP.json  the sweep file\n",
      "fluidbed compare cases/mema2020/sweep.json --jobs 2",
      "0 every run finished, 1 some did not (the table says which and why), 2 a bad sweep file or usage,\n"
      "3 stopped by a signal (the runs checkpointed; the same command resumes them)"};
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

  const sweep::Sweep s = sweep::load_sweep(args.positional()[0]);
  const fs::path out = args.value("--out") ? fs::path(*args.value("--out")) : fs::path("runs") / s.name;

  if (args.flag("--dry-run") && args.flag("--report"))
    throw InputError(
        "fluidbed compare: --dry-run and --report exclude each other (the plan, or the table of what ran)");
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

  const bool report = args.flag("--report");
  const auto outcomes =
      report ? std::vector<sweep::RunOutcome>(s.runs.size(), sweep::RunOutcome{"report", std::nullopt, ""})
             : sweep::run_sweep(s, options);
  const auto rows = sweep::table_rows(s, out, outcomes);
  sweep::write_tables(s, out, rows);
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
