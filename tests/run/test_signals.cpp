// `fluidbed run` stopped by a signal (docs/design.md §4, exit status 3) and checkpointing by wall
// time (/output/checkpoint_wall_interval), end to end through the executable on the tiny DEM-only
// case: the stopped run leaves a checkpoint and summary.json with status "stopped", and `run
// --resume` ends bit-identical to an uninterrupted run; wall-time checkpoints fall between the
// simulated ones and change nothing.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "../io/scratch.hpp"
#include "../same_results.hpp"
#include "common/files.hpp"
#include "io/results.hpp"
#include "run/checkpoint.hpp"
#include "spawn.hpp"
#include "tiny_case.hpp"

using namespace fluidbed;
using fluidbed::test::check_same_results;
using fluidbed::test::scratch;
using fluidbed::test::spawn;
using fluidbed::test::tiny_case;
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

int exit_status(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run_cli(const std::vector<std::string>& args, const fs::path& cwd) {
  return exit_status(spawn(args, cwd, cwd / "cli.out", cwd / "cli.err"));
}

//! Waits (polling, up to 120 s) until `ready` or the process has exited; true if `ready`.
template <class Ready>
bool wait_for(pid_t pid, Ready ready) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    if (ready()) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

Json read_json(const fs::path& p) { return Json::parse(read_text_file(p)); }

bool has_tmp(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".tmp") return true;
  return false;
}

std::string read_or_empty(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec) ? read_text_file(p) : std::string();
}

bool python_h5py_available() {
  return fs::exists("/usr/bin/python3") && std::system("/usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null") == 0;
}

//! tools/same_results.py --resumed A B: everything bit for bit but the session's own records.
void check_same_results_py(const fs::path& a, const fs::path& b) {
  if (!python_h5py_available()) {
    WARN("/usr/bin/python3 with h5py not found: tools/same_results.py did not run");
    return;
  }
  const std::string cmd = "/usr/bin/python3 " + std::string(FLUIDBED_SOURCE_DIR) + "/tools/same_results.py --resumed " +
                          a.string() + " " + b.string() + " 2>&1";
  CHECK(std::system(cmd.c_str()) == 0);
}

}  // namespace

TEST_CASE("run: SIGTERM, SIGINT or SIGUSR1 writes a checkpoint, exits 3, and --resume ends bit-identical") {
  const fs::path dir = scratch("run_signals");
  const fs::path case_file = tiny_case(dir, 0.1);
  // One simulated checkpoint (at the end): a stop must find a step of its own where the
  // checkpoint keeps the run bit-identical.
  const std::vector<std::string> common{"--threads", "1", "--set", "/output/checkpoint_interval=0.1"};
  std::vector<std::string> whole{"run", case_file.string(), "--out", "whole"};
  whole.insert(whole.end(), common.begin(), common.end());
  if (!fs::exists(dir / "whole" / "summary.json")) REQUIRE(run_cli(whole, dir) == 0);  // once for the three signals

  const int sig = GENERATE(SIGTERM, SIGINT, SIGUSR1);
  const std::string name = sig == SIGTERM ? "SIGTERM" : (sig == SIGINT ? "SIGINT" : "SIGUSR1");
  const std::string folder = "stopped_" + name;
  const fs::path run = dir / folder;
  std::vector<std::string> args{"run", case_file.string(), "--out", folder};
  args.insert(args.end(), common.begin(), common.end());
  const pid_t pid = spawn(args, dir, dir / (folder + ".out"), dir / (folder + ".err"));
  // Stepping has begun once the second snapshot (t = 0.01 s) is written.
  const fs::path snapshot = run / io::ResultsFolder::particle_snapshot_name(1);
  REQUIRE(wait_for(pid, [&] { return fs::exists(snapshot); }));
  ::kill(pid, sig);
  const int status = exit_status(pid);
  INFO(name << ": " << read_text_file(dir / (folder + ".err")));
  REQUIRE(status == 3);
  CHECK(read_text_file(dir / (folder + ".out")).empty());

  // The stopped run: summary "stopped" with the signal, a checkpoint at its time, a clean folder,
  // and run.log says which signal and when.
  const Json s = read_json(run / "summary.json");
  CHECK(s["status"] == "stopped");
  CHECK(s["stop_signal"] == name);
  const double t = s["simulated_time_s"].get<double>();
  INFO("stopped at t = " << t);
  CHECK(t >= 0.01);
  CHECK(t < 0.1);
  const run::Checkpoint cp = run::read_checkpoint(run / "checkpoint.h5");
  CHECK(cp.time == t);
  CHECK(cp.step == s["steps"].get<std::int64_t>());
  CHECK_FALSE(has_tmp(run));
  const std::string log = read_text_file(run / "run.log");
  CHECK(log.find("received " + name + " at t = ") != std::string::npos);
  CHECK(log.find("stopped by " + name + " at t = ") != std::string::npos);
  CHECK(log.find("anyway") == std::string::npos);  // it found a bit-identical step in time

  const int resumed = run_cli({"run", "--resume", folder}, dir);
  INFO(read_text_file(dir / "cli.err"));
  REQUIRE(resumed == 0);
  CHECK(check_same_results(dir / "whole" / "results.h5", run / "results.h5").size() >= 15);
  const Json sa = read_json(dir / "whole" / "summary.json"), sb = read_json(run / "summary.json");
  for (const char* key : {"simulated_time_s", "steps", "bed_height_m", "mixing_entropy_final", "lacey_index_final",
                          "kinetic_energy_j", "contacts_per_particle", "snapshots", "status"})
    CHECK(sa[key] == sb[key]);
  CHECK_FALSE(sb.contains("stop_signal"));
  CHECK(sb["resumes"] == 1);
  check_same_results_py(dir / "whole", run);
}

TEST_CASE("run: /output/checkpoint_wall_interval checkpoints between the simulated ones and changes no result") {
  const fs::path dir = scratch("run_wall_checkpoints");
  const fs::path case_file = tiny_case(dir, 0.1);
  REQUIRE(run_cli({"run", case_file.string(), "--out", "whole", "--threads", "1", "--set",
                   "/output/checkpoint_interval=0.1"},
                  dir) == 0);
  CHECK(read_json(dir / "whole" / "case.json")["output"]["checkpoint_wall_interval"].is_null());  // off by default

  // A tiny wall interval: checkpoints long before the simulated one at 0.1 s. Kill -9 after one.
  const pid_t pid = spawn({"run", case_file.string(), "--out", "wall", "--threads", "1", "--set",
                           "/output/checkpoint_interval=0.1", "--set", "/output/checkpoint_wall_interval=0.001"},
                          dir, dir / "wall.out", dir / "wall.err");
  REQUIRE(wait_for(pid, [&] {
    return read_or_empty(dir / "wall" / "run.log").find("checkpoint by wall time") != std::string::npos;
  }));
  ::kill(pid, SIGKILL);
  CHECK(exit_status(pid) == 128 + SIGKILL);
  const run::Checkpoint cp = run::read_checkpoint(dir / "wall" / "checkpoint.h5");
  INFO("checkpoint at t = " << cp.time);
  CHECK(cp.time > 0.0);
  CHECK(cp.time < 0.1);

  // Resumed (with wall-time checkpoints again): the results of the run without them, bit for bit.
  REQUIRE(run_cli({"run", "--resume", "wall"}, dir) == 0);
  CHECK(check_same_results(dir / "whole" / "results.h5", dir / "wall" / "results.h5").size() >= 15);
  CHECK(read_json(dir / "wall" / "summary.json")["status"] == "finished");
  CHECK(read_text_file(dir / "wall" / "run.log").find("checkpoint by wall time (every 0.001 s of wall time) at t = ") !=
        std::string::npos);

  // The schema's range: a wall interval must be > 0.
  CHECK(run_cli({"run", case_file.string(), "--out", "bad", "--set", "/output/checkpoint_wall_interval=0"}, dir) == 2);
}
