#include "sweep/slurm.hpp"

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "case/case.hpp"
#include "common/errors.hpp"
#include "common/files.hpp"
#include "common/log.hpp"
#include "common/text.hpp"
#include "io/manifest.hpp"
#include "run/initial_bed.hpp"
#include "sweep/runner.hpp"

extern char** environ;

namespace fluidbed::sweep {
namespace fs = std::filesystem;

void check_slurm_time(const std::string& t) {
  // sbatch(1) --time: "minutes", "minutes:seconds", "hours:minutes:seconds", "days-hours",
  // "days-hours:minutes" and "days-hours:minutes:seconds".
  static const std::regex form(R"(\d+(:\d+){0,2}|\d+-\d+(:\d+){0,2})");
  if (!std::regex_match(t, form))
    throw InputError("fluidbed compare --time: '" + t +
                     "' is not a Slurm time; expected M, M:S, H:M:S, D-H, D-H:M or D-H:M:S (e.g. 90, 12:00:00, 1-00)");
}

void check_slurm_partition(const std::string& p) {
  static const std::regex form(R"([A-Za-z0-9_.-]+(,[A-Za-z0-9_.-]+)*)");
  if (!std::regex_match(p, form))
    throw InputError("fluidbed compare --partition: '" + p +
                     "' is not a partition name; expected letters, digits, '_', '.', '-', several separated by ','");
}

void check_sbatch_option(const std::string& o) {
  static const std::regex form(R"(--[a-z][a-z0-9-]*(=[^\n\r]+)?)");
  if (!std::regex_match(o, form))
    throw InputError("fluidbed compare --sbatch: '" + o +
                     "' is not one sbatch long option; expected --name or --name=value (e.g. --sbatch=--account=abc)");
  const std::string name = o.substr(0, o.find('='));
  for (const char* own : {"--array", "--output", "--error", "--job-name", "--cpus-per-task", "--dependency", "--ntasks",
                          "--open-mode", "--signal", "--partition", "--time"})
    if (name == own)
      throw InputError("fluidbed compare --sbatch: " + name +
                       " is written by compare itself (--partition, --time, --cpus-per-task and --jobs set the "
                       "ones that may be chosen)");
}

namespace {

struct Captured {
  int exit_code = -1;  // 127: could not start
  std::string out, err;
};

// Runs argv[0] (looked up on PATH) with stdin from /dev/null and returns what it wrote.
Captured capture(const std::vector<std::string>& argv) {
  Captured c;
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0) throw RunError("cannot make a pipe: " + std::string(std::strerror(errno)));
  if (pipe(err_pipe) != 0) {
    close(out_pipe[0]);
    close(out_pipe[1]);
    throw RunError("cannot make a pipe: " + std::string(std::strerror(errno)));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
  posix_spawn_file_actions_addclose(&actions, err_pipe[0]);
  std::vector<std::string> copy = argv;
  std::vector<char*> args;
  for (auto& a : copy) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (rc != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    c.exit_code = 127;
    c.err = std::strerror(rc);
    return c;
  }
  struct pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {&c.out, &c.err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int k = 0; k < 2; ++k) {
      if (fds[k].fd < 0 || !(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[k].fd, buf, sizeof buf);
      if (n > 0) {
        sinks[k]->append(buf, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[k].fd);
        fds[k].fd = -1;
        --open_fds;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return c;
}

std::string first_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) return line;
  return "";
}

fs::path slurm_dir(const fs::path& out) { return out / "slurm"; }
fs::path submitted_file(const fs::path& out) { return slurm_dir(out) / "submitted.json"; }

// The earlier submissions (OUT/slurm/submitted.json), newest last: job id -> its tasks (array
// index -> run name; empty for the bed job). A queued task is known by the run it was given, so a
// sweep edited between submissions never has a run submitted twice.
std::vector<std::pair<std::string, std::map<std::size_t, std::string>>> submitted_jobs(const fs::path& out) {
  std::error_code ec;
  if (!fs::is_regular_file(submitted_file(out), ec)) return {};
  std::vector<std::pair<std::string, std::map<std::size_t, std::string>>> jobs;
  try {
    const auto j = nlohmann::json::parse(read_text_file(submitted_file(out)));
    for (const auto& s : j.at("submissions")) {
      if (s.contains("beds_job")) jobs.push_back({s.at("beds_job").get<std::string>(), {}});
      if (!s.contains("runs_job")) continue;
      std::map<std::size_t, std::string> tasks;
      for (const auto& [index, name] : s.at("tasks").items()) tasks[std::stoul(index)] = name.get<std::string>();
      jobs.push_back({s.at("runs_job").get<std::string>(), tasks});
    }
  } catch (const std::exception& e) {
    throw RunError(submitted_file(out).string() + ": cannot read the earlier submissions (" + e.what() +
                   "); if none of its jobs is queued, delete the file");
  }
  return jobs;
}

// Run name -> "JOB_INDEX STATE" for every task of the earlier submissions still known to Slurm
// (pending, running, completing, requeued, suspended: squeue lists nothing else).
std::map<std::string, std::string> queued_runs(
    const std::vector<std::pair<std::string, std::map<std::size_t, std::string>>>& jobs, bool* beds_job_queued) {
  std::map<std::string, std::string> queued;
  for (const auto& [job, tasks] : jobs) {
    const Captured q = capture({"squeue", "--noheader", "--array", "--jobs=" + job, "--format=%F %K %T"});
    if (q.exit_code == 127)
      throw RunError("fluidbed compare --backend slurm: cannot run squeue (" + q.err +
                     "), so it cannot tell which runs are still queued; is this a Slurm login node?");
    if (q.exit_code != 0) {
      // A job that ended long ago is no longer known: "Invalid job id specified".
      if (q.err.find("Invalid job id") != std::string::npos) continue;
      throw RunError("fluidbed compare --backend slurm: squeue --jobs=" + job + " failed: " + first_line(q.err));
    }
    std::istringstream in(q.out);
    std::string array_job, index, state;
    while (in >> array_job >> index >> state) {
      if (index == "N/A") {  // not an array: the bed job
        if (beds_job_queued) *beds_job_queued = true;
        continue;
      }
      try {
        if (auto t = tasks.find(std::stoul(index)); t != tasks.end())
          queued[t->second] = array_job + "_" + index + " " + state;
      } catch (const std::exception&) {
      }
    }
  }
  return queued;
}

// The run list's file name: one per distinct list ("runs-<FNV-1a of the list>.txt"), so that a
// queued task of an earlier submission keeps reading the list it was submitted with.
std::string runs_list_name(const std::string& list) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : list) h = (h ^ c) * 1099511628211ull;
  char name[32];
  std::snprintf(name, sizeof name, "runs-%08llx.txt", static_cast<unsigned long long>(h & 0xffffffffull));
  return name;
}

// "0,2-4,7" from sorted indices.
std::string array_ranges(const std::vector<std::size_t>& idx) {
  std::string s;
  for (std::size_t k = 0; k < idx.size();) {
    std::size_t j = k;
    while (j + 1 < idx.size() && idx[j + 1] == idx[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(idx[k]);
    if (j > k) s += "-" + std::to_string(idx[j]);
    k = j + 1;
  }
  return s;
}

fs::path absolute_normal(const fs::path& p) { return fs::absolute(p).lexically_normal(); }

// The #SBATCH lines both scripts share.
std::string common_directives(const SlurmOptions& o) {
  std::string s = "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=" + std::to_string(o.cpus_per_task) + "\n";
  if (!o.partition.empty()) s += "#SBATCH --partition=" + o.partition + "\n";
  if (!o.time.empty()) s += "#SBATCH --time=" + o.time + "\n";
  for (const auto& e : o.extra) s += "#SBATCH " + e + "\n";
  return s;
}

// The job step: one task with the job's CPUs (Slurm 22.05's srun does not take --cpus-per-task
// from the job), so that `scancel --signal=TERM` and the time limit's SIGTERM reach fluidbed.
std::string step_command(const SlurmOptions& o, const Sweep& sweep, const fs::path& out, const std::string& what) {
  const std::string c = std::to_string(o.cpus_per_task);
  return "export OMP_NUM_THREADS=" + c + "\nexec srun --ntasks=1 --cpus-per-task=" + c + " " +
         shell_quoted(o.executable.string()) + " compare " + shell_quoted(absolute_normal(sweep.file).string()) +
         " --out " + shell_quoted(out.string()) + " " + what + " --threads " + c + "\n";
}

}  // namespace

SlurmPlan plan_slurm(const Sweep& sweep, const SlurmOptions& options) {
  const fs::path out = absolute_normal(options.out);
  if (out.string().find_first_of(" \t\n'\"\\$`%") != std::string::npos)
    throw InputError("fluidbed compare --backend slurm: the sweep folder " + out.string() +
                     " holds a space, quote, '$', '%' or backslash, which #SBATCH lines cannot carry; choose "
                     "another --out");
  bool beds_job_queued = false;
  const auto queued = queued_runs(submitted_jobs(out), &beds_job_queued);

  SlurmPlan plan;
  std::set<fs::path> beds;
  std::map<fs::path, std::pair<std::string, nlohmann::json>> bed_spec;  // file -> first run, its specification
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    const PlannedRun& run = sweep.runs[i];
    plan.runs_list += run.name + "\n";
    if (auto q = queued.find(run.name); q != queued.end()) {
      plan.queued.push_back(run.name + " (" + q->second + ")");
      continue;
    }
    const RunStatus status = run_status(run, out);
    if (!status.refused.empty()) {
      plan.refused.push_back(run.name + ": " + status.refused);
      continue;
    }
    if (status.skip()) {
      plan.skipped.push_back(run.name);
      continue;
    }
    plan.tasks.push_back(i);
    // A run that starts afresh (not resumed) and generates its bed.
    const fs::path bed =
        status.state == FolderState::resumable || status.state == FolderState::finished || !status.planned
            ? fs::path()
            : generated_bed(*status.planned);
    if (!bed.empty()) {
      const Case& planned = *status.planned;
      if (!run::bed_file_is_current(planned)) beds.insert(bed);
      // Runs that share a bed file but not its specification each make it again, at the same time.
      const nlohmann::json spec = run::bed_specification(planned);
      const auto [first, added] = bed_spec.emplace(bed, std::make_pair(run.name, spec));
      if (!added && first->second.second != spec)
        spdlog::warn(
            "compare: {} and {} share the bed file {} but not its specification: each of them makes it "
            "again when it starts; give them their own files (e.g. {{seed}} in /particles/initial/file)",
            first->second.first, run.name, bed.string());
    }
  }
  if (beds_job_queued && !beds.empty())
    throw RunError(
        "fluidbed compare --backend slurm: the bed job of the last submission is still queued; wait for "
        "it (squeue) before submitting again");
  plan.beds.assign(beds.begin(), beds.end());
  plan.runs_list_name = runs_list_name(plan.runs_list);

  const std::string stamp = io::utc_timestamp();
  const std::string header = "#!/bin/bash\n# Written by fluidbed compare --backend slurm, " + stamp +
                             ", for the sweep " + absolute_normal(sweep.file).string() + " (docs/cluster.md).\n";
  const std::string logs = (out / "logs").string();
  if (!plan.beds.empty()) {
    std::string s = header + "# Makes the bed files the runs generate, once, before the job array starts.\n";
    s += "#SBATCH --job-name=fluidbed-" + sweep.name + "-beds\n#SBATCH --output=" + logs + "/slurm-beds-%j.out\n";
    s += common_directives(options) + "set -eu\n" + step_command(options, sweep, out, "--beds");
    plan.beds_script = s;
  }
  if (!plan.tasks.empty()) {
    std::string array = array_ranges(plan.tasks);
    if (options.max_running > 0) array += "%" + std::to_string(options.max_running);
    std::string s = header + "# One array task per run: array index k is line k + 1 of " + plan.runs_list_name +
                    ". Each task starts its run,\n"
                    "# resumes it from its checkpoint, or skips it when finished; the run checkpoints and exits 3\n"
                    "# on the time limit's SIGTERM or on USR1 " +
                    std::to_string(options.signal_lead_s) + " s before it.\n";
    s += "#SBATCH --job-name=fluidbed-" + sweep.name + "\n";
    s += "#SBATCH --array=" + array + "\n";
    s += "#SBATCH --output=" + logs + "/slurm-%A_%a.out\n#SBATCH --open-mode=append\n";
    s += "#SBATCH --signal=USR1@" + std::to_string(options.signal_lead_s) + "\n#SBATCH --requeue\n";
    s += common_directives(options) + "set -eu\n";
    s += "run=$(sed -n \"$((SLURM_ARRAY_TASK_ID + 1))p\" " +
         shell_quoted((slurm_dir(out) / plan.runs_list_name).string()) + ")\n";
    s += step_command(options, sweep, out, "--run \"$run\"");
    plan.runs_script = s;
  }
  return plan;
}

std::vector<std::string> submit_slurm(const Sweep& sweep, const SlurmOptions& options, const SlurmPlan& plan) {
  const fs::path out = absolute_normal(options.out), dir = slurm_dir(out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!ec) fs::create_directories(out / "logs", ec);
  if (!ec) fs::create_directories(out / "runs", ec);
  if (ec) throw RunError(dir.string() + ": cannot create the sweep folder: " + ec.message());
  write_file_atomically(dir / plan.runs_list_name, plan.runs_list);

  auto sbatch = [&](std::vector<std::string> argv, const std::string& what) {
    argv.insert(argv.begin(), {"sbatch", "--parsable"});
    const Captured r = capture(argv);
    if (r.exit_code == 127)
      throw RunError("fluidbed compare --backend slurm: cannot run sbatch (" + r.err +
                     "); is this a Slurm login node? (--dry-run prints the scripts)");
    if (r.exit_code != 0)
      throw RunError("fluidbed compare --backend slurm: sbatch refused the " + what + ": " + first_line(r.err));
    const std::string id = first_line(r.out).substr(0, first_line(r.out).find(';'));  // "123" or "123;cluster"
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
      throw RunError("fluidbed compare --backend slurm: sbatch gave no job id for the " + what + " (stdout: '" +
                     first_line(r.out) + "')");
    return id;
  };

  std::vector<std::string> lines;
  nlohmann::json record{{"submitted_utc", io::utc_timestamp()}, {"sweep", absolute_normal(sweep.file).string()}};
  std::string beds_job;
  if (!plan.beds_script.empty()) {
    write_file_atomically(dir / "beds.sbatch", plan.beds_script);
    beds_job = sbatch({(dir / "beds.sbatch").string()}, "bed job");
    record["beds_job"] = beds_job;
    lines.push_back("bed job " + beds_job + ": " + std::to_string(plan.beds.size()) + " bed file" +
                    (plan.beds.size() == 1 ? "" : "s") + "; log " + (out / "logs").string() + "/slurm-beds-" +
                    beds_job + ".out");
  }
  if (!plan.runs_script.empty()) {
    write_file_atomically(dir / "runs.sbatch", plan.runs_script);
    std::vector<std::string> argv;
    if (!beds_job.empty()) argv.insert(argv.end(), {"--dependency=afterok:" + beds_job, "--kill-on-invalid-dep=yes"});
    argv.push_back((dir / "runs.sbatch").string());
    const std::string runs_job = sbatch(argv, "job array");
    record["runs_job"] = runs_job;
    nlohmann::json tasks = nlohmann::json::object();
    for (std::size_t i : plan.tasks) tasks[std::to_string(i)] = sweep.runs[i].name;
    record["tasks"] = tasks;
    lines.push_back("job array " + runs_job + ": " + std::to_string(plan.tasks.size()) + " run" +
                    (plan.tasks.size() == 1 ? "" : "s") + " (tasks " + array_ranges(plan.tasks) + ")" +
                    (beds_job.empty() ? "" : ", after bed job " + beds_job) + "; logs " + (out / "logs").string());
  }
  nlohmann::json all{{"submissions", nlohmann::json::array()}};
  try {
    if (fs::is_regular_file(submitted_file(out), ec)) all = nlohmann::json::parse(read_text_file(submitted_file(out)));
  } catch (const std::exception&) {
  }
  all["submissions"].push_back(record);
  write_file_atomically(submitted_file(out), all.dump(2) + "\n");
  return lines;
}

}  // namespace fluidbed::sweep
