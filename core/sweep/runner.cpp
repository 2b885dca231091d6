#include "sweep/runner.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>
#include <thread>

#include "case/case.hpp"
#include "common/errors.hpp"
#include "common/files.hpp"
#include "common/log.hpp"
#include "io/manifest.hpp"
#include "io/results.hpp"
#include "registry/registry.hpp"
#include "run/initial_bed.hpp"

extern char** environ;

namespace fluidbed::sweep {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

fs::path run_dir(const fs::path& out, const std::string& run) { return out / "runs" / run; }
fs::path log_file(const fs::path& out, const std::string& run) { return out / "logs" / (run + ".log"); }

const char* to_string(FolderState s) {
  switch (s) {
    case FolderState::empty:
      return "new";
    case FolderState::finished:
      return "finished";
    case FolderState::resumable:
      return "resumable";
    case FolderState::stale:
      return "stale";
  }
  return "?";
}

FolderState folder_state(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return FolderState::empty;
  const nlohmann::json summary = io::read_summary(dir);
  if (summary.is_object() && summary.value("status", "") == "finished") return FolderState::finished;
  if (fs::exists(dir / io::names::checkpoint, ec)) return FolderState::resumable;
  // Empty, or nothing but an empty snapshots/ folder: `fluidbed run` takes it as it is.
  bool empty = true;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    empty = empty && entry.path().filename() == io::names::snapshots && fs::is_directory(entry.path(), ec) &&
            fs::is_empty(entry.path(), ec);
  return empty ? FolderState::empty : FolderState::stale;
}

Case planned_case(const PlannedRun& plan) {
  return load_case(plan.case_file, plan.overrides, &plugin_registry(), plan.overlays);
}

std::vector<std::string> case_differences(const fs::path& dir, const nlohmann::json& planned,
                                          std::optional<double>* run_on_to) {
  std::error_code ec;
  const fs::path file = dir / io::names::case_json;
  if (!fs::is_regular_file(file, ec)) return {};
  nlohmann::json stored;
  try {
    stored = nlohmann::json::parse(read_text_file(file));
  } catch (const std::exception&) {
    return {file.string() + " is not valid JSON"};
  }
  return case_differences(stored, planned, run_on_to);
}

std::vector<std::string> case_differences(const nlohmann::json& stored, const nlohmann::json& planned,
                                          std::optional<double>* run_on_to) {
  const std::string bed = "/particles/initial/file";
  nlohmann::json a = stored, b = planned;
  add_defaults_of_new_keys(a);  // as `fluidbed run --resume` completes a case from an earlier build
  const nlohmann::json::json_pointer bed_ptr(bed);
  if (a.contains(bed_ptr) && b.contains(bed_ptr)) b[bed_ptr] = a[bed_ptr];
  // Checkpointing by wall time does not change the results (the driver checkpoints only where a
  // run stays bit-identical): a resumed run may take another interval, or none.
  // Nor does a description (documentation: an overlay's replaces the case's in the merged case).
  for (nlohmann::json* j : {&a, &b}) {
    if (j->contains("output") && (*j)["output"].is_object()) (*j)["output"].erase("checkpoint_wall_interval");
    if (j->is_object()) j->erase("description");
  }
  const nlohmann::json::json_pointer end_ptr("/time/end");
  if (a.contains(end_ptr) && b.contains(end_ptr) && a[end_ptr].is_number() && b[end_ptr].is_number() &&
      b[end_ptr].get<double>() > a[end_ptr].get<double>()) {
    if (run_on_to) *run_on_to = b[end_ptr].get<double>();
    b[end_ptr] = a[end_ptr];
  }
  std::vector<std::string> out;
  for (const auto& op : nlohmann::json::diff(a, b)) {
    const std::string path = op.at("path").get<std::string>();
    const nlohmann::json::json_pointer p(path);
    const std::string was = a.contains(p) ? a.at(p).dump() : "absent";
    const std::string now = b.contains(p) ? b.at(p).dump() : "absent";
    out.push_back(path + " (folder: " + was + ", sweep: " + now + ")");
  }
  return out;
}

fs::path generated_bed(const Case& c) {
  if (!c.has("/particles/initial/generate") || !c.has("/particles/initial/file")) return {};
  return fs::absolute(run::bed_location(c)).lexically_normal();
}

RunStatus run_status(const PlannedRun& plan, const fs::path& out) {
  RunStatus r;
  const fs::path dir = run_dir(out, plan.name);
  // A case that does not load is run all the same, so that its own `fluidbed run` reports the error.
  try {
    r.planned = planned_case(plan);
  } catch (const InputError&) {
  }
  r.state = folder_state(dir);
  if (r.planned && r.state != FolderState::empty && r.state != FolderState::stale) {
    const auto diff = case_differences(dir, r.planned->json(), &r.run_on_to);
    if (!diff.empty())
      r.refused = dir.string() + " holds a run of another case (differs at " +
                  join(std::vector<std::string>(diff.begin(), diff.begin() + std::min<long>(3, diff.size()))) +
                  (diff.size() > 3 ? ", and " + std::to_string(diff.size() - 3) + " more" : std::string()) +
                  "); move the folder away or give this run another name";
  }
  return r;
}

int available_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

int threads_per_run(int jobs, std::optional<int> requested) {
  if (requested) return *requested;
  return std::max(1, available_cores() / std::max(1, jobs));
}

namespace {

volatile std::sig_atomic_t g_stop = 0;  // the stop signal received, 0 none
bool g_interrupted = false;

extern "C" void on_stop_signal(int sig) {
  if (g_stop == 0) g_stop = sig;
}

// Installs the SIGINT/SIGTERM/SIGUSR1 handlers for the lifetime of the object (no SA_RESTART, so
// that a sleep returns early).
struct StopSignals {
  struct sigaction old_int {
  }, old_term{}, old_usr1{};
  StopSignals() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    sigaction(SIGUSR1, &sa, &old_usr1);
  }
  ~StopSignals() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    sigaction(SIGUSR1, &old_usr1, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;
};

// The last "error: ..." line the process wrote after `offset`, else its last non-empty line.
std::string last_error_line(const fs::path& log, std::uintmax_t offset) {
  std::ifstream in(log);
  if (!in) return "";
  in.seekg(static_cast<std::streamoff>(offset));
  std::string line, last_error, last;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.rfind("error: ", 0) == 0) last_error = line.substr(7);
  }
  return last_error.empty() ? last : last_error;
}

struct Task {
  std::size_t index = 0;  // into sweep.runs
  bool resume = false;
  std::optional<double> run_on_to;  // a later /time/end than the folder's run: resumed and run on
  fs::path bed;                     // generated by this run when missing ("" if none)
  std::optional<int> recorded_threads;
};

struct Running {
  Task task;
  pid_t pid = -1;
  Clock::time_point started;
  std::uintmax_t log_offset = 0;
  bool timed_out = false;  // killed after RunnerOptions::timeout_s
};

std::string run_label(const Sweep& s, std::size_t index) {
  return "[" + std::to_string(index + 1) + "/" + std::to_string(s.runs.size()) + "] " + s.runs[index].name;
}

std::string progress_text(const fs::path& dir, double elapsed) {
  const nlohmann::json summary = io::read_summary(dir);
  if (!summary.is_object() || !summary.contains("simulated_time_s"))
    return "setting up (bed, first checkpoint) for " + duration_text(elapsed);
  const double t = summary.value("simulated_time_s", 0.0), end = summary.value("end_time_s", 0.0);
  const double rate = summary.value("simulated_seconds_per_wall_hour", 0.0);
  char buf[160];
  std::snprintf(buf, sizeof buf, "t = %.4g of %.4g s (%.0f %%), %.3g simulated s per wall hour, ETA %s", t, end,
                end > 0 ? 100.0 * t / end : 0.0, rate,
                rate > 0 ? duration_text(3600.0 * (end - t) / rate).c_str() : "?");
  return buf;
}

}  // namespace

bool interrupted() { return g_interrupted; }

std::vector<RunOutcome> run_sweep(const Sweep& sweep, const RunnerOptions& options) {
  g_interrupted = false;
  std::error_code ec;
  fs::create_directories(options.out / "runs", ec);
  if (!ec) fs::create_directories(options.out / "logs", ec);
  if (ec) throw RunError(options.out.string() + ": cannot create the sweep folder: " + ec.message());

  std::vector<RunOutcome> outcomes(sweep.runs.size());
  std::vector<Task> queue;
  int skipped = 0, to_resume = 0;
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    const PlannedRun& plan = sweep.runs[i];
    const fs::path dir = run_dir(options.out, plan.name);
    Task task;
    task.index = i;
    const RunStatus status = run_status(plan, options.out);
    const FolderState state = status.state;
    task.run_on_to = status.run_on_to;
    if (!status.refused.empty()) {
      outcomes[i].action = "refused";
      outcomes[i].error = status.refused;
      spdlog::error("compare: {}: refused: {}", run_label(sweep, i), outcomes[i].error);
      continue;
    }
    if (status.skip()) {
      outcomes[i].action = "skipped";
      ++skipped;
      continue;
    }
    if (state == FolderState::stale) {
      const fs::path aside = dir.string() + ".previous";
      fs::remove_all(aside, ec);
      fs::rename(dir, aside, ec);
      if (ec)
        throw RunError(dir.string() + ": cannot move the stopped run aside to " + aside.string() + ": " + ec.message());
      spdlog::warn("compare: {}: stopped before its first checkpoint; moved to {} and started again",
                   run_label(sweep, i), aside.string());
    }
    if (state == FolderState::resumable || (state == FolderState::finished && task.run_on_to)) {
      task.resume = true;
      ++to_resume;
      try {
        const auto manifest = nlohmann::json::parse(read_text_file(dir / io::names::manifest));
        if (manifest.value("threads", 0) > 0) task.recorded_threads = manifest.value("threads", 0);
      } catch (const std::exception&) {
      }
    }
    if (status.planned) task.bed = generated_bed(*status.planned);
    outcomes[i].action = "not run";
    queue.push_back(task);
  }
  spdlog::info("compare: {} runs in {}: {} finished earlier, {} to resume, {} to start; {} at a time, {} thread{} each",
               sweep.runs.size(), options.out.string(), skipped, to_resume, queue.size() - to_resume, options.jobs,
               options.threads, options.threads == 1 ? "" : "s");

  StopSignals signals;
  std::vector<Running> running;
  auto last_status = Clock::now();

  auto start = [&](const Task& task) {
    const PlannedRun& plan = sweep.runs[task.index];
    const fs::path dir = run_dir(options.out, plan.name), log = log_file(options.out, plan.name);
    // Resume on the run's own thread count when it fits (bit-identical continuation).
    int threads = options.threads;
    if (task.resume && task.recorded_threads && *task.recorded_threads <= options.threads)
      threads = *task.recorded_threads;
    std::vector<std::string> argv{options.executable.string(), "run"};
    if (task.resume) {
      argv.insert(argv.end(), {"--resume", dir.string()});
      if (task.run_on_to) argv.insert(argv.end(), {"--set", "/time/end=" + nlohmann::json(*task.run_on_to).dump()});
    } else {
      argv.insert(argv.end(), {plan.case_file.string(), "--out", dir.string()});
      for (const auto& o : plan.overlays) argv.insert(argv.end(), {"--overlay", o.string()});
      for (const auto& o : plan.overrides) argv.insert(argv.end(), {"--set", o});
    }
    argv.insert(argv.end(), {"--threads", std::to_string(threads)});
    std::string command;
    for (const auto& a : argv) command += (command.empty() ? "" : " ") + shell_quoted(a);
    {
      std::ofstream header(log, std::ios::app);
      header << "==== fluidbed compare, " << io::utc_timestamp() << ": " << command << "\n";
    }
    Running r;
    r.task = task;
    r.log_offset = fs::file_size(log, ec);
    if (ec) r.log_offset = 0;

    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const int rc = posix_spawn(&r.pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    RunOutcome& outcome = outcomes[task.index];
    if (rc != 0) {
      outcome.action = task.resume ? "resumed" : "ran";
      outcome.exit_code = 127;
      outcome.error = "cannot start " + argv[0] + ": " + std::strerror(rc);
      spdlog::error("compare: {}: {}", run_label(sweep, task.index), outcome.error);
      return;
    }
    r.started = Clock::now();
    spdlog::info("compare: {}: {} ({} thread{}) -> {}", run_label(sweep, task.index),
                 task.resume ? "resuming" : "started", threads, threads == 1 ? "" : "s", dir.string());
    running.push_back(r);
  };

  auto finish = [&](const Running& r, int status) {
    const PlannedRun& plan = sweep.runs[r.task.index];
    RunOutcome& outcome = outcomes[r.task.index];
    outcome.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    const bool stopped = *outcome.exit_code == 3;  // stopped by a signal: checkpoint written, resumable
    outcome.action =
        stopped || (g_stop && *outcome.exit_code != 0) ? "interrupted" : (r.task.resume ? "resumed" : "ran");
    const double wall = std::chrono::duration<double>(Clock::now() - r.started).count();
    const fs::path log = log_file(options.out, plan.name);
    if (stopped) {
      const nlohmann::json summary = io::read_summary(run_dir(options.out, plan.name));
      const std::string by = summary.is_object() ? summary.value("stop_signal", std::string("a signal")) : "a signal";
      char at[64] = "";
      if (summary.is_object() && summary.contains("simulated_time_s") && summary.at("simulated_time_s").is_number())
        std::snprintf(at, sizeof at, " at t = %.6g s", summary.at("simulated_time_s").get<double>());
      outcome.error = "stopped by " + by + at + ", checkpoint written (exit 3)";
      spdlog::warn("compare: {}: {}; resumable: the next compare resumes it", run_label(sweep, r.task.index),
                   outcome.error);
      return;
    }
    if (*outcome.exit_code == 0) {
      const nlohmann::json summary = io::read_summary(run_dir(options.out, plan.name));
      std::string t95 = "t95 not reached";
      if (summary.is_object() && summary.contains("t95_s") && summary.at("t95_s").is_number()) {
        char buf[48];  // %.6g: the series times are step counts x dt ("3.5300000000000002")
        std::snprintf(buf, sizeof buf, "t95 = %.6g s", summary.at("t95_s").get<double>());
        t95 = buf;
      } else if (summary.is_object() && summary.contains("mixing_entropy_final") &&
                 summary.at("mixing_entropy_final").is_null())
        t95 = "no mixing analysis";
      spdlog::info("compare: {}: finished in {} ({})", run_label(sweep, r.task.index), duration_text(wall), t95);
      return;
    }
    if (r.timed_out) {
      outcome.error = "no result within the time limit of " + duration_text(options.timeout_s) +
                      ": killed (a hang, or far slower than the limit allows)";
    } else if (WIFSIGNALED(status)) {
      outcome.error = std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
                      strsignal(WTERMSIG(status)) + ")";
    } else {
      outcome.error = last_error_line(log, r.log_offset);
      if (outcome.error.empty()) outcome.error = "no error message (see the log)";
    }
    if (g_stop)
      spdlog::warn("compare: {}: stopped ({}); the next compare resumes it", run_label(sweep, r.task.index),
                   outcome.error);
    else
      spdlog::error("compare: {}: FAILED (exit {}): {}; log: {}", run_label(sweep, r.task.index), *outcome.exit_code,
                    outcome.error, log.string());
  };

  // A run that generates a bed file waits while another run generates the same file, then uses it.
  auto startable = [&](const Task& task) {
    if (task.resume || task.bed.empty() || fs::exists(task.bed, ec)) return true;
    for (const auto& r : running)
      if (!r.task.resume && r.task.bed == task.bed) return false;
    return true;
  };

  while ((!queue.empty() || !running.empty())) {
    if (g_stop && !g_interrupted) {
      g_interrupted = true;
      const int sig = g_stop;
      spdlog::warn(
          "compare: {}: passing it on to {} running run{}, which checkpoint and stop (the next compare resumes "
          "them); no more are started",
          sig == SIGINT ? "SIGINT" : (sig == SIGUSR1 ? "SIGUSR1" : "SIGTERM"), running.size(),
          running.size() == 1 ? "" : "s");
      for (const auto& r : running) kill(r.pid, sig);
      queue.clear();
    }
    while (!g_stop && static_cast<int>(running.size()) < options.jobs) {
      auto it = std::find_if(queue.begin(), queue.end(), startable);
      if (it == queue.end()) break;
      const Task task = *it;
      queue.erase(it);
      start(task);
    }
    for (std::size_t k = 0; k < running.size();) {
      int status = 0;
      const pid_t done = waitpid(running[k].pid, &status, WNOHANG);
      if (done == running[k].pid) {
        finish(running[k], status);
        running.erase(running.begin() + static_cast<long>(k));
      } else {
        ++k;
      }
    }
    const auto now = Clock::now();
    if (options.timeout_s > 0.0)
      for (auto& r : running)
        if (!r.timed_out && std::chrono::duration<double>(now - r.started).count() > options.timeout_s) {
          r.timed_out = true;
          kill(r.pid, SIGKILL);
        }
    if (!running.empty() && std::chrono::duration<double>(now - last_status).count() >= options.status_interval_s) {
      last_status = now;
      for (const auto& r : running)
        spdlog::info("compare: {}: {}", run_label(sweep, r.task.index),
                     progress_text(run_dir(options.out, sweep.runs[r.task.index].name),
                                   std::chrono::duration<double>(now - r.started).count()));
    }
    if (!queue.empty() || !running.empty()) {
      const struct timespec pause { 0, 200'000'000 };
      nanosleep(&pause, nullptr);
    }
  }
  return outcomes;
}

void make_beds(const Sweep& sweep, const fs::path& out, int threads) {
  std::map<fs::path, const PlannedRun*> beds;  // each file once, made by the first run that uses it
  for (const auto& plan : sweep.runs) {
    const FolderState state = folder_state(run_dir(out, plan.name));
    if (state == FolderState::finished || state == FolderState::resumable) continue;
    const fs::path bed = generated_bed(planned_case(plan));
    if (!bed.empty()) beds.emplace(bed, &plan);
  }
  if (beds.empty()) spdlog::info("compare --beds: no run that starts afresh generates a bed file");
  for (const auto& [file, plan] : beds) {
    const auto started = Clock::now();
    const run::InitialBed bed = run::initial_bed(planned_case(*plan), threads);
    const double wall = std::chrono::duration<double>(Clock::now() - started).count();
    if (bed.provenance.value("source", "") == "generated")
      spdlog::info("compare --beds: {}: generated for {} in {}", file.string(), plan->name, duration_text(wall));
    else
      spdlog::info("compare --beds: {}: present and made from the specification of {}", file.string(), plan->name);
  }
}

Sweep only_runs(const Sweep& sweep, const std::vector<std::string>& names) {
  std::vector<std::string> all;
  for (const auto& r : sweep.runs) all.push_back(r.name);
  Sweep out = sweep;
  out.runs.clear();
  for (const auto& r : sweep.runs)
    if (std::find(names.begin(), names.end(), r.name) != names.end()) out.runs.push_back(r);
  for (const auto& n : names)
    if (std::find(all.begin(), all.end(), n) == all.end()) {
      const std::string near = closest_match(n, all);
      throw InputError("fluidbed compare --run: " + sweep.file.string() + " has no run '" + n + "'" +
                       (near.empty() ? "" : "; did you mean '" + near + "'?") + " (runs: " + join(all) + ")");
    }
  return out;
}

std::vector<PlanLine> dry_run(const Sweep& sweep, const fs::path& out) {
  std::vector<PlanLine> lines;
  for (const auto& plan : sweep.runs) {
    PlanLine line;
    line.run = plan.name;
    line.case_name = plan.case_name;
    const fs::path dir = run_dir(out, plan.name);
    const FolderState state = folder_state(dir);
    try {
      const nlohmann::json merged = planned_case(plan).json();
      const nlohmann::json::json_pointer u("/fluid/inlet/u_over_umf");
      if (merged.contains(u)) line.u_over_umf = merged.at(u);
      std::optional<double> run_on_to;
      const auto diff = state == FolderState::empty || state == FolderState::stale
                            ? std::vector<std::string>{}
                            : case_differences(dir, merged, &run_on_to);
      if (diff.empty() && run_on_to) line.action = "run on to t = " + nlohmann::json(*run_on_to).dump() + " s";
      if (!diff.empty()) {
        line.action = "refuse";
        line.error = dir.string() + " holds a run of another case (differs at " + diff.front() + ")";
      }
    } catch (const InputError& e) {
      line.action = "invalid";
      line.error = join(e.lines(), " | ");
    }
    if (line.action.empty()) {
      switch (state) {
        case FolderState::empty:
          line.action = "run";
          break;
        case FolderState::finished:
          line.action = "skip (finished)";
          break;
        case FolderState::resumable:
          line.action = "resume";
          break;
        case FolderState::stale:
          line.action = "run again (stopped before its first checkpoint)";
          break;
      }
    }
    lines.push_back(line);
  }
  return lines;
}

}  // namespace fluidbed::sweep
