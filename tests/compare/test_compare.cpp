// `fluidbed compare` end to end through the built executable, on tiny DEM-only runs: sweep-file
// expansion and its errors, a failing run among finished ones, skipping finished runs, resuming a
// stopped one (bit-identical to an uninterrupted run), refusing a folder of another case, a
// shared generated bed, --dry-run; and the plot scripts (tools/plots) on a compare folder and on a
// synthetic results folder with a fluid, whose void-fraction histogram is checked number by number.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "common/errors.hpp"
#include "common/files.hpp"
#include "io/hdf5.hpp"
#include "../same_results.hpp"
#include "io/results.hpp"
#include "sweep/runner.hpp"
#include "sweep/sweep.hpp"

extern char** environ;

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace fluidbed;

namespace {

const std::string kExe = std::string(FLUIDBED_BINARY_DIR) + "/fluidbed";
const std::string kPlots = std::string(FLUIDBED_SOURCE_DIR) + "/tools/plots";

struct TempCleanup {
  fs::path root = fs::temp_directory_path() / ("fluidbed_test_compare_" + std::to_string(getpid()));
  ~TempCleanup() {
    std::error_code ec;
    fs::remove_all(root, ec);
  }
} temp;

//! A fresh folder for one test.
fs::path folder(const std::string& name) {
  const fs::path dir = temp.root / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Result {
  int rc = -1;
  std::string out, err;
};

//! Runs a shell command in `cwd` (plugins from the build tree), capturing stdout and stderr.
Result shell(const std::string& command, const fs::path& cwd, const std::string& env = "") {
  static int counter = 0;
  const fs::path out = temp.root / ("out" + std::to_string(counter)),
                 err = temp.root / ("err" + std::to_string(counter++));
  const std::string cmd = "cd " + quote(cwd.string()) + " && FLUIDBED_PLUGIN_PATH=" + quote(FLUIDBED_PLUGIN_DIR) + " " +
                          env + " " + command + " >" + quote(out.string()) + " 2>" + quote(err.string());
  const int status = std::system(cmd.c_str());
  Result r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text_file(out);
  r.err = read_text_file(err);
  return r;
}

Result run_fluidbed(const std::vector<std::string>& args, const fs::path& cwd, const std::string& env = "") {
  std::string cmd = quote(kExe);
  for (const auto& a : args) cmd += " " + quote(a);
  return shell(cmd, cwd, env);
}

// The tiny DEM-only case: 120 spheres settled in a 40 x 40 x 120 mm column (bed generated on the
// first run into bed.h5 and shared by the others), mixing analysis on a 1 x 1 x 6 grid.
void write_tiny_case(const fs::path& dir, double end = 0.02) {
  const json c = {
      {"description", "tiny DEM-only case of the compare tests"},
      {"seed", 3},
      {"domain", {{"size", {0.04, 0.04, 0.12}}}},
      {"time", {{"end", end}, {"dem_step", 1e-5}}},
      {"particles",
       {{"count", 120},
        {"shape", "sphere"},
        {"diameter", 0.0053},
        {"density", 2500},
        {"initial",
         {{"file", "bed.h5"}, {"generate", {{"max_time", 2.0}, {"max_speed", 0.05}, {"max_kinetic_energy", 1e-6}}}}}}},
      {"output", {{"snapshot_interval", 0.01}, {"series_interval", 0.002}, {"checkpoint_interval", 0.01}}},
      {"analysis", {{"mixing", {{"grid", {1, 1, 6}}}}}}};
  write_file_atomically(dir / "tiny.json", c.dump(2));
}

void write(const fs::path& file, const std::string& text) { write_file_atomically(file, text); }

json read_json(const fs::path& file) { return json::parse(read_text_file(file)); }

//! The rows of OUT/compare.json by run name.
std::map<std::string, json> rows(const fs::path& out) {
  std::map<std::string, json> m;
  const json doc = read_json(out / "compare.json");
  for (const auto& row : doc.at("runs")) m[row.at("run").get<std::string>()] = row;
  return m;
}

std::vector<std::string> csv_lines(const fs::path& file) {
  std::vector<std::string> lines;
  std::stringstream ss(read_text_file(file));
  for (std::string l; std::getline(ss, l);) lines.push_back(l);
  return lines;
}

bool python_has_plot_packages() {
  return std::system("/usr/bin/python3 -c 'import numpy, h5py, matplotlib' >/dev/null 2>&1") == 0;
}

bool is_png(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec) || fs::file_size(file) < 1000) return false;
  const std::string head = read_text_file(file).substr(0, 8);
  return head == std::string("\x89PNG\r\n\x1a\n", 8);
}

const char* kSweep = R"({
  "name": "tiny",
  "description": "two restitutions and a case with a misspelt override",
  "groups": [
    {"cases": {"tiny": "tiny.json"}, "sweep": {"/contact/restitution": [0.5, 0.9]}},
    {"cases": {"bad": {"file": "tiny.json", "set": {"/contact/restitutio": 0.3}}}}
  ]
})";

}  // namespace

// ------------------------------------------------------------------------------ sweep files

TEST_CASE("sweep file: groups expand into named runs with their overrides in order") {
  const fs::path dir = folder("expand");
  write_tiny_case(dir);
  write(dir / "s.json", R"({
    "set": {"/time/end": 0.01},
    "groups": [
      {"set": {"/seed": 5},
       "cases": {"a": "tiny.json", "b": {"file": "tiny.json", "set": {"/contact/friction": 0.3}}},
       "sweep": {"/contact/restitution": [0.5, 0.9], "/output/fluid_snapshots": [false]}},
      {"cases": {"a": "tiny.json"}, "sets": {"slow": {"/time/dem_step": 5e-6}, "rough": {"/contact/friction": 0.9}}},
      {"cases": {"a": "tiny.json"}, "sweep": {"/contact/restitution": [0.5], "/output/fluid_snapshots": [false]},
       "set": {"/seed": 5}}
    ]
  })");
  const sweep::Sweep s = sweep::load_sweep(dir / "s.json");
  CHECK(s.name == "s");  // the file's stem without "name"
  std::vector<std::string> names;
  for (const auto& r : s.runs) names.push_back(r.name);
  // File order, the product of the swept values; the third group's run is the first one again.
  CHECK(names ==
        std::vector<std::string>{"a_0.5_false", "a_0.9_false", "b_0.5_false", "b_0.9_false", "a_slow", "a_rough"});
  CHECK(s.case_names == std::vector<std::string>{"a", "b"});
  // Sweep, group, case, swept value: later ones win when `fluidbed run` applies them in order.
  CHECK(s.runs[2].overrides == std::vector<std::string>{"/time/end=0.01", "/seed=5", "/contact/friction=0.3",
                                                        "/contact/restitution=0.5", "/output/fluid_snapshots=false"});
  CHECK(s.runs[4].overrides == std::vector<std::string>{"/time/end=0.01", "/time/dem_step=5e-06"});
  CHECK(s.runs[0].case_file == (fs::absolute(dir) / "tiny.json").lexically_normal());
  CHECK(s.runs[4].group == 1);
  CHECK(sweep::safe_name("[10, 10, 70]") == "10-10-70");
  CHECK(sweep::safe_name("../x") == "..-x");
  CHECK_FALSE(sweep::is_safe_name(".."));
}

TEST_CASE("sweep file: every error at once, with file, pointer and did-you-mean") {
  const fs::path dir = folder("errors");
  write_tiny_case(dir);
  write(dir / "bad.json", R"({
    "nmae": "x",
    "set": {"time/end": 1},
    "groups": [
      {"cases": {"a": "tiny.jsn", "b c": "tiny.json"}, "sweep": {"/seed": [1, 1]}, "sets": {}},
      {"cases": {"a": {"file": "tiny.json", "st": {}}}},
      {"cases": {}, "sweep": {"/seed": 3}},
      {"cases": {"d": "tiny.json"}, "sets": {"x": {"/seed": 1}}},
      {"cases": {"d": "tiny.json"}, "sets": {"x": {"/seed": 2}}}
    ],
    "figures": {"f": {"kind": "t59"}, "g": {"kind": "side_view", "cases": ["dd"], "y_slice": [0.1, 0.05], "times": [-1]}}
  })");
  std::vector<std::string> lines;
  try {
    sweep::load_sweep(dir / "bad.json");
    FAIL("no error");
  } catch (const InputError& e) {
    lines = e.lines();
  }
  const std::string all = join(lines, "\n");
  INFO(all);
  const std::string f = (dir / "bad.json").string() + ": ";
  CHECK_THAT(all, Catch::Contains(f + "/nmae: unknown key 'nmae' (did you mean 'name'?)"));
  CHECK_THAT(all, Catch::Contains(f + "/set: key 'time/end' is not a JSON pointer (it must start with '/')"));
  CHECK_THAT(all, Catch::Contains(f + "/groups/0/cases/a: case file 'tiny.jsn' does not exist"));
  CHECK_THAT(all, Catch::Contains("did you mean 'tiny.json'?"));
  CHECK_THAT(all, Catch::Contains(f + "/groups/0/cases/b c: case name 'b c' is not folder-safe"));
  CHECK_THAT(all, Catch::Contains(f + "/groups/0: give either 'sweep' (values to sweep) or 'sets'"));
  CHECK_THAT(all, Catch::Contains(f + "/groups/1/cases/a/st: unknown key 'st' (did you mean 'set'?)"));
  CHECK_THAT(all, Catch::Contains(f + "/groups/2/cases: expected a non-empty object"));
  CHECK_THAT(all, Catch::Contains(f + "/groups/2/sweep: '/seed': expected a non-empty array of values, got a number"));
  CHECK_THAT(all, Catch::Contains("run 'd_x' is also made by " + f + "/groups/3 with other overlays or overrides"));
  CHECK_THAT(all, Catch::Contains(f + "/figures/f/kind: 't59' is not a figure kind (did you mean 't95'?)"));
  CHECK_THAT(all, Catch::Contains(f + "/figures/g/cases/0: unknown case 'dd' (did you mean 'd'?)"));
  CHECK_THAT(all, Catch::Contains(f + "/figures/g/y_slice: expected [y_min, y_max]"));
  CHECK_THAT(all, Catch::Contains(f + "/figures/g/times/0: must be at least 0, got -1"));
  CHECK(lines.size() >= 13);

  // The command: exit 2, one "error:" line per problem on stderr, nothing on stdout.
  const Result r = run_fluidbed({"compare", "bad.json"}, dir);
  CHECK(r.rc == 2);
  CHECK(r.out.empty());
  CHECK_THAT(r.err, Catch::Contains("error: bad.json: /nmae: unknown key 'nmae'"));
  CHECK_FALSE(fs::exists(dir / "runs"));

  write(dir / "syntax.json", "{\"groups\": [\n  {\"cases\": {\"a\": \"tiny.json\"},}\n]}");
  const Result s = run_fluidbed({"compare", "syntax.json"}, dir);
  CHECK(s.rc == 2);
  CHECK_THAT(s.err, Catch::Contains("error: syntax.json: line 2, column"));
  const Result m = run_fluidbed({"compare", "missing.json"}, dir);
  CHECK(m.rc == 2);
  CHECK_THAT(m.err, Catch::Contains("error: missing.json: no such sweep file"));
  const Result j = run_fluidbed({"compare", "syntax.json", "--jobs", "0"}, dir);
  CHECK(j.rc == 2);
  CHECK_THAT(j.err, Catch::Contains("--jobs: expected 1 to 1024, got 0"));
}

// ------------------------------------------------------------------------------ running

TEST_CASE("compare: a run with a bad override fails with its message, the others finish, then they are skipped") {
  const fs::path dir = folder("bad_override");
  write_tiny_case(dir);
  write(dir / "sweep.json", kSweep);
  const Result r = run_fluidbed({"compare", "sweep.json", "--jobs", "2", "--threads", "1", "--no-plots"}, dir);
  INFO(r.err);
  CHECK(r.rc == 1);
  const fs::path out = dir / "runs" / "tiny";
  auto table = rows(out);
  REQUIRE(table.size() == 3);
  for (const char* name : {"tiny_0.5", "tiny_0.9"}) {
    CHECK(table[name]["status"] == "finished");
    CHECK(table[name]["action"] == "ran");
    CHECK(table[name]["exit_code"] == 0);
    CHECK(table[name]["mixing_entropy_final"].is_number());
    CHECK(table[name]["bed_expansion"].is_number());
    CHECK(table[name]["mean_pressure_drop_pa"].is_null());  // DEM-only
    CHECK(table[name]["u_over_umf"].is_null());
  }
  // M g / A of 120 spheres of 5.3 mm and 2500 kg/m^3 over 40 x 40 mm.
  const double mass = 120 * 2500.0 * M_PI / 6.0 * std::pow(0.0053, 3);
  CHECK(table["tiny_0.5"]["bed_weight_pa"].get<double>() == Approx(mass * 9.81 / (0.04 * 0.04)).epsilon(1e-9));
  CHECK(table["bad"]["status"] == "failed");
  CHECK(table["bad"]["exit_code"] == 2);
  CHECK_THAT(table["bad"]["error"].get<std::string>(),
             Catch::Contains("/contact/restitutio: unknown key 'restitutio' (did you mean 'restitution'?)"));
  // The two restitutions ran with their own values.
  CHECK(read_json(out / "runs" / "tiny_0.9" / "case.json")["contact"]["restitution"] == 0.9);
  // The restitution is part of the bed's specification: each run settles its own bed (the first
  // one's bed file is not loaded for the other restitution).
  const std::string a = read_json(out / "runs" / "tiny_0.5" / "manifest.json")["bed"]["source"];
  const std::string b = read_json(out / "runs" / "tiny_0.9" / "manifest.json")["bed"]["source"];
  CHECK(a == "generated");
  CHECK(b == "generated");

  // The table: CSV with a header and a row per run, Markdown with the failure and its message.
  const auto csv = csv_lines(out / "table.csv");
  REQUIRE(csv.size() == 4);
  CHECK_THAT(csv[0], Catch::StartsWith("run,case,group,u_over_umf,status,action,exit_code,error,"));
  CHECK_THAT(csv[3], Catch::StartsWith("bad,bad,1,,failed,ran,2,"));
  const std::string md = read_text_file(out / "table.md");
  CHECK_THAT(md, Catch::Contains("| bad | bad |"));
  CHECK_THAT(md, Catch::Contains("failed (exit 2)"));
  CHECK_THAT(md, Catch::Contains("unknown key 'restitutio'"));
  // stdout is the Markdown table.
  CHECK_THAT(r.out, Catch::StartsWith("# tiny: sweep results"));
  CHECK_THAT(r.out, Catch::Contains("| tiny | tiny_0.5 |"));
  CHECK_THAT(r.err, Catch::Contains("FAILED (exit 2)"));
  CHECK_THAT(read_text_file(out / "logs" / "bad.log"), Catch::Contains("error: --set: /contact/restitutio"));

  // Again: the finished runs are skipped (their files untouched), the bad one fails again.
  const auto stamp = fs::last_write_time(out / "runs" / "tiny_0.5" / "summary.json");
  const std::string summary = read_text_file(out / "runs" / "tiny_0.5" / "summary.json");
  const Result again = run_fluidbed({"compare", "sweep.json", "--threads", "1", "--no-plots"}, dir);
  CHECK(again.rc == 1);
  table = rows(out);
  CHECK(table["tiny_0.5"]["action"] == "skipped");
  CHECK(table["tiny_0.9"]["action"] == "skipped");
  CHECK(table["tiny_0.5"]["status"] == "finished");
  CHECK(table["bad"]["status"] == "failed");
  CHECK(fs::last_write_time(out / "runs" / "tiny_0.5" / "summary.json") == stamp);
  CHECK(read_text_file(out / "runs" / "tiny_0.5" / "summary.json") == summary);
  CHECK_THAT(read_text_file(out / "table.md"), Catch::Contains("finished (earlier)"));

  // Fixed: only the formerly bad run runs; exit 0.
  write(dir / "sweep.json", std::string(kSweep).replace(std::string(kSweep).find("restitutio\""), 11, "restitution\""));
  const Result fixed = run_fluidbed({"compare", "sweep.json", "--threads", "1", "--no-plots"}, dir);
  INFO(fixed.err);
  CHECK(fixed.rc == 0);
  table = rows(out);
  CHECK(table["bad"]["status"] == "finished");
  CHECK(table["bad"]["action"] == "ran");
  CHECK(table["tiny_0.5"]["action"] == "skipped");
}

namespace {

// Starts `fluidbed compare sweep.json --threads 1 --no-plots` in `dir` in the background, its
// stdout and stderr to `log`.out and `log`.err.
pid_t start_compare(const fs::path& dir, const fs::path& log) {
  std::vector<std::string> argv{kExe, "compare", "sweep.json", "--threads", "1", "--no-plots"};
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  const std::string out = log.string() + ".out", err = log.string() + ".err";
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, kExe.c_str(), &actions, nullptr, args.data(), environ);
  fs::current_path(cwd);
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE(rc == 0);
  return pid;
}

// Waits (30 s at most) until the run folder has a checkpoint and has simulated `t` seconds.
bool wait_for_checkpoint(const fs::path& run, double t) {
  for (int k = 0; k < 3000; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const json s = io::read_summary(run);
    if (s.is_object() && s.value("simulated_time_s", 0.0) >= t && fs::exists(run / "checkpoint.h5")) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("compare: a stopped run is resumed and ends bit-identical to an uninterrupted one") {
  const fs::path dir = folder("resume");
  write_tiny_case(dir, 0.15);
  write(dir / "sweep.json",
        R"({"groups": [{"cases": {"long": "tiny.json"}, "sets": {"e": {"/contact/restitution": 0.7}}}]})");
  const fs::path out = dir / "runs" / "sweep", run = out / "runs" / "long_e";

  // Start the sweep, stop it (SIGTERM, as a scheduler does) after the run's second checkpoint.
  const pid_t pid = start_compare(dir, temp.root / "bg");
  REQUIRE(wait_for_checkpoint(run, 0.02));
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
  INFO(read_text_file(temp.root / "bg.err"));
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 3);  // stopped by a signal, resumable
  auto table = rows(out);
  CHECK(table["long_e"]["status"] == "stopped");
  CHECK(table["long_e"]["action"] == "interrupted");
  CHECK(table["long_e"]["exit_code"] == 3);  // the signal was passed on: the run checkpointed and stopped
  CHECK(table["long_e"]["simulated_time_s"].get<double>() < 0.15);
  CHECK(read_json(run / "summary.json")["status"] == "stopped");
  CHECK(read_json(run / "summary.json")["stop_signal"] == "SIGTERM");
  CHECK_THAT(read_text_file(temp.root / "bg.err"), Catch::Contains("passing it on to 1 running run"));
  CHECK_THAT(read_text_file(temp.root / "bg.err"), Catch::Contains("the next compare resumes"));

  // --report: the table of what the folder holds now; nothing runs, nothing is resumed.
  const std::string summary_before = read_text_file(run / "summary.json");
  const Result rep = run_fluidbed({"compare", "sweep.json", "--report", "--no-plots"}, dir);
  INFO(rep.err);
  CHECK(rep.rc == 1);  // not every run finished
  table = rows(out);
  CHECK(table["long_e"]["status"] == "stopped");  // the folder says so (summary.json)
  CHECK(table["long_e"]["action"] == "report");
  CHECK_THAT(rep.out, Catch::Contains("stopped at t = "));
  CHECK(read_text_file(run / "summary.json") == summary_before);
  CHECK(run_fluidbed({"compare", "sweep.json", "--report", "--dry-run"}, dir).rc == 2);

  const Result r = run_fluidbed({"compare", "sweep.json", "--threads", "1", "--no-plots"}, dir);
  INFO(r.err);
  CHECK(r.rc == 0);
  table = rows(out);
  CHECK(table["long_e"]["status"] == "finished");
  CHECK(table["long_e"]["action"] == "resumed");
  CHECK(read_json(run / "manifest.json")["resumes"].size() == 1);
  CHECK_THAT(read_text_file(out / "logs" / "long_e.log"), Catch::Contains("--resume"));

  // The same run without interruption.
  const Result ref =
      run_fluidbed({"run", "tiny.json", "--out", "ref", "--set", "/contact/restitution=0.7", "--threads", "1"}, dir);
  REQUIRE(ref.rc == 0);
  const h5::File a = h5::File::open(run / "results.h5"), b = h5::File::open(dir / "ref" / "results.h5");
  for (const char* name : {"series/time", "series/mixing_entropy", "series/kinetic_energy", "series/bed_height",
                           "particles/time", "particles/position", "particles/velocity"})
    CHECK(a.read_dataset<double>(name) == b.read_dataset<double>(name));
}

TEST_CASE("compare: a run stopped by a signal of its own (exit 3) is resumable, not failed, and resumed next time") {
  const fs::path dir = folder("run_signal");
  write_tiny_case(dir, 0.15);
  write(dir / "sweep.json", R"({"groups": [{"cases": {"one": "tiny.json"}}]})");
  const fs::path out = dir / "runs" / "sweep", run = out / "runs" / "one";

  // Slurm's --signal reaches the run itself, not compare: SIGUSR1 to compare's child.
  const pid_t pid = start_compare(dir, temp.root / "sig");
  REQUIRE(wait_for_checkpoint(run, 0.01));
  pid_t child = -1;
  {
    std::ifstream children("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
    children >> child;
  }
  REQUIRE(child > 0);
  kill(child, SIGUSR1);
  int status = 0;
  waitpid(pid, &status, 0);
  const std::string err = read_text_file(temp.root / "sig.err");
  INFO(err);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 1);  // compare itself was not stopped; one run did not finish
  CHECK_THAT(err, Catch::Contains("stopped by SIGUSR1 at t = "));
  CHECK_THAT(err, Catch::Contains("resumable: the next compare resumes it"));
  CHECK_THAT(err, !Catch::Contains("FAILED"));
  auto table = rows(out);
  CHECK(table["one"]["status"] == "stopped");
  CHECK(table["one"]["action"] == "interrupted");
  CHECK(table["one"]["exit_code"] == 3);
  CHECK(read_json(run / "summary.json")["stop_signal"] == "SIGUSR1");

  const Result plan = run_fluidbed({"compare", "sweep.json", "--dry-run"}, dir);
  CHECK(plan.rc == 0);
  CHECK_THAT(plan.out, Catch::Contains("resume"));
  const Result r = run_fluidbed({"compare", "sweep.json", "--threads", "1", "--no-plots"}, dir);
  INFO(r.err);
  CHECK(r.rc == 0);
  table = rows(out);
  CHECK(table["one"]["status"] == "finished");
  CHECK(table["one"]["action"] == "resumed");

  const Result ref = run_fluidbed({"run", "tiny.json", "--out", "ref", "--threads", "1"}, dir);
  REQUIRE(ref.rc == 0);
  CHECK(fluidbed::test::check_same_results(run / "results.h5", dir / "ref" / "results.h5").size() >= 15);
}

TEST_CASE("compare: a sweep with a later /time/end runs its finished runs on, bit-identical to one long run") {
  const fs::path dir = folder("run_on");
  write_tiny_case(dir, 0.02);
  write(dir / "short.json", R"({"name": "s", "groups": [{"cases": {"t": "tiny.json"}}]})");
  write(dir / "long.json", R"({"name": "s", "set": {"/time/end": 0.04}, "groups": [{"cases": {"t": "tiny.json"}}]})");
  REQUIRE(run_fluidbed({"compare", "short.json", "--threads", "1", "--no-plots"}, dir).rc == 0);
  const fs::path run = dir / "runs" / "s" / "runs" / "t";

  CHECK_THAT(run_fluidbed({"compare", "long.json", "--dry-run"}, dir).out, Catch::Contains("run on to t = 0.04 s"));
  const Result on = run_fluidbed({"compare", "long.json", "--threads", "1", "--no-plots"}, dir);
  INFO(on.err);
  REQUIRE(on.rc == 0);
  CHECK(rows(dir / "runs" / "s").at("t").at("status") == "finished");
  CHECK(read_json(run / "summary.json")["simulated_time_s"].get<double>() == Approx(0.04));
  CHECK_THAT(read_text_file(dir / "runs" / "s" / "logs" / "t.log"), Catch::Contains("--set /time/end=0.04"));
  // An earlier end than the folder's is a different case, refused as such.
  const Result back = run_fluidbed({"compare", "short.json", "--threads", "1", "--no-plots"}, dir);
  CHECK(back.rc == 1);
  CHECK_THAT(rows(dir / "runs" / "s").at("t").at("error").get<std::string>(),
             Catch::Contains("differs at /time/end (folder: 0.04, sweep: 0.02)"));

  // The same run without a stop at 0.02 s (a multiple of the checkpoint interval, 0.01 s).
  const Result ref =
      run_fluidbed({"run", "tiny.json", "--out", "ref", "--set", "/time/end=0.04", "--threads", "1"}, dir);
  REQUIRE(ref.rc == 0);
  CHECK(fluidbed::test::check_same_results(run / "results.h5", dir / "ref" / "results.h5").size() >= 15);
}

TEST_CASE("compare: a folder of another case is refused, a run stopped before its first checkpoint starts again") {
  const fs::path dir = folder("refuse");
  write_tiny_case(dir, 0.01);
  write(dir / "sweep.json",
        R"({"name": "s", "groups": [{"cases": {"t": "tiny.json"}, "sweep": {"/contact/friction": [0.3, 0.4]}}]})");
  REQUIRE(run_fluidbed({"compare", "sweep.json", "--threads", "1", "--no-plots"}, dir).rc == 0);
  const fs::path out = dir / "runs" / "s";
  // The same run name now stands for another case: the finished folder is left alone.
  write(dir / "tiny.json", std::string(read_text_file(dir / "tiny.json"))
                               .replace(read_text_file(dir / "tiny.json").find("\"seed\": 3"), 9, "\"seed\": 4"));
  fs::remove_all(out / "runs" / "t_0.4");
  fs::create_directories(out / "runs" / "t_0.4");
  write(out / "runs" / "t_0.4" / "run.log", "killed while generating the bed\n");
  const auto before = read_text_file(out / "runs" / "t_0.3" / "summary.json");
  const Result r = run_fluidbed({"compare", "sweep.json", "--threads", "1", "--no-plots"}, dir);
  INFO(r.err);
  CHECK(r.rc == 1);
  const auto table = rows(out);
  CHECK(table.at("t_0.3").at("status") == "refused");
  CHECK_THAT(table.at("t_0.3").at("error").get<std::string>(),
             Catch::Contains("holds a run of another case (differs at /seed (folder: 3, sweep: 4))"));
  CHECK(read_text_file(out / "runs" / "t_0.3" / "summary.json") == before);
  CHECK(table.at("t_0.4").at("status") == "finished");
  CHECK(read_text_file(out / "runs" / "t_0.4.previous" / "run.log") == "killed while generating the bed\n");

  // --dry-run: what would happen, and the validity of each case; nothing runs.
  write(dir / "dry.json",
        R"({"name": "s", "groups": [{"cases": {"t": "tiny.json"}, "sweep": {"/contact/friction": [0.4, -1]}}]})");
  const Result d = run_fluidbed({"compare", "dry.json", "--dry-run"}, dir);
  CHECK(d.rc == 2);
  CHECK_THAT(d.out, Catch::Contains("t_0.4  case t  U/U_mf -  skip (finished)"));
  CHECK_THAT(d.out, Catch::Contains("t_-1  case t  U/U_mf -  invalid: --set: /contact/friction: "));
  CHECK_FALSE(fs::exists(out / "runs" / "t_-1"));

  // A folder that an earlier build wrote, without a key added since, is the same case where the
  // key's default is what that build did (as `fluidbed run --resume` completes it), and another
  // case where it is not: before /domain/top the column was open.
  json older = read_json(out / "runs" / "t_0.4" / "case.json");
  older["contact"].erase("max_overlap");
  write(out / "runs" / "t_0.4" / "case.json", older.dump(2));
  CHECK_THAT(run_fluidbed({"compare", "dry.json", "--dry-run"}, dir).out,
             Catch::Contains("t_0.4  case t  U/U_mf -  skip (finished)"));
  older["domain"].erase("top");
  write(out / "runs" / "t_0.4" / "case.json", older.dump(2));
  CHECK_THAT(run_fluidbed({"compare", "dry.json", "--dry-run"}, dir).out,
             Catch::Contains("differs at /domain/top (folder: \"open\", sweep: \"wall\")"));
}

// ------------------------------------------------------------------------------ plots

TEST_CASE("plots: compare makes its figures and the scripts read a results folder with a fluid") {
  if (!python_has_plot_packages()) {
    WARN("skipped: /usr/bin/python3 lacks numpy, h5py or matplotlib (tools/setup.sh installs them)");
    return;
  }
  const fs::path dir = folder("plots");
  write_tiny_case(dir);
  write(dir / "sweep.json", R"({
    "name": "p",
    "groups": [{"cases": {"tiny": "tiny.json"}, "sweep": {"/contact/restitution": [0.5, 0.9]}}],
    "figures": {
      "overlay": {"kind": "mixing_entropy", "cases": ["tiny"], "title": "both"},
      "views": {"kind": "side_view", "runs": ["tiny_0.5"], "times": [0, 0.01], "y_slice": [0.01, 0.03]},
      "mixing_times": {"kind": "t95", "cases": ["tiny"]},
      "eps": {"kind": "void_fraction", "cases": ["tiny"]}
    }
  })");
  const Result r = run_fluidbed({"compare", "sweep.json", "--threads", "1"}, dir);
  INFO(r.err);
  CHECK(r.rc == 0);
  const fs::path plots = dir / "runs" / "p" / "plots";
  for (const char* png : {"mixing_entropy.png", "t95.png", "side_views/tiny_0.5.png", "side_views/tiny_0.9.png",
                          "overlay.png", "views.png", "mixing_times.png"})
    CHECK(is_png(plots / png));
  CHECK_FALSE(fs::exists(plots / "void_fraction.png"));  // DEM-only: no fluid snapshots
  CHECK_FALSE(fs::exists(plots / "eps.png"));
  CHECK_THAT(r.err, Catch::Contains("no run has fluid snapshots"));

  // A Python without matplotlib: the table is made, the plots are skipped with a message, exit 0.
  write(dir / "no_mpl.sh",
        "#!/bin/sh\nexec /usr/bin/python3 -c \"import runpy, sys; sys.modules['matplotlib'] = None; "
        "sys.argv = sys.argv[1:]; runpy.run_path(sys.argv[0], run_name='__main__')\" \"$@\"\n");
  fs::permissions(dir / "no_mpl.sh", fs::perms::owner_all);
  const Result n = run_fluidbed({"compare", "sweep.json", "--threads", "1"}, dir,
                                "FLUIDBED_PYTHON=" + quote((dir / "no_mpl.sh").string()));
  CHECK(n.rc == 0);
  CHECK_THAT(n.err, Catch::Contains("plots skipped:"));
  CHECK_THAT(n.err, Catch::Contains("lacks matplotlib"));

  // A synthetic results folder with a fluid: 2 x 2 x 4 cells of 20 x 20 x 100 mm, four fluid
  // snapshots with known fluid fractions at the centres of the 0.05-wide bins.
  const fs::path res = dir / "fluid_run";
  io::ResultsFolder::prepare_new(res);
  io::ResultsHeader h;
  h.case_json = {{"fluid", {{"inlet", {{"u_over_umf", 2.0}}}}}};
  h.shape = {ShapeKind::sphere, 5e-3, 5e-3};
  h.density = 2500.0;
  h.particle_mass = 1e-4;
  h.particle_count = 40;
  h.domain = {0.04, 0.04, 0.4};
  h.fluid = io::FluidGrid{{2, 2, 4}, {0, 0, 0}, {0.02, 0.02, 0.1}};
  io::ResultsFolder folder(res, h);
  folder.series().add_column("mixing_entropy", "1");
  std::vector<int> expected(20, 0);  // bins of the cells below z = 0.3 m in the snapshots at t >= 0.15 s
  for (int t = 0; t < 4; ++t) {
    ParticleStore s;
    s.shape = h.shape;
    s.density = h.density;
    for (int i = 0; i < 40; ++i) {
      s.id.push_back(i);
      s.colour.push_back(i < 20 ? 0 : 1);
      s.position.push_back({0.005 + 0.01 * (i % 4), 0.02, 0.005 + 0.01 * (i / 4) + 0.01 * t});
      s.velocity.push_back({});
      s.omega.push_back({});
    }
    folder.write_particle_snapshot(0.1 * t, s);
    io::FluidSnapshot fl;
    fl.grid = *h.fluid;
    for (int c = 0; c < 16; ++c) {
      const int bin = 6 + (c * 3 + t * 5) % 14;  // bins 6..19: void fractions 0.325 .. 0.975
      fl.fluid_fraction.push_back(0.025 + 0.05 * bin);
      fl.pressure.push_back(0.0);
      fl.velocity.push_back({});
      if (t >= 2 && c < 12) ++expected[static_cast<std::size_t>(bin)];  // layers k = 0, 1, 2: centres below 0.3 m
    }
    folder.write_fluid_snapshot(0.1 * t, fl);
    folder.series().begin(0.1 * t);
    folder.series().set("mixing_entropy", 0.2 * t);
    folder.series().commit();
    folder.publish();
  }
  folder.write_json("summary.json", {{"status", "finished"}, {"end_time_s", 0.3}, {"t95_s", nullptr}});
  const Result p = shell("/usr/bin/python3 " + quote(kPlots + "/plot_run.py") + " fluid_run", dir);
  INFO(p.err);
  CHECK(p.rc == 0);
  for (const char* png : {"mixing_entropy.png", "side_view.png", "void_fraction.png"})
    CHECK(is_png(res / "plots" / png));
  CHECK_THAT(p.out, Catch::Contains("void_fraction.png"));

  // The histogram itself: cells below z = 0.3 m, snapshots of the last half, fractions per bin.
  const Result hist = shell(
      "/usr/bin/python3 -c " + quote("import sys, json; sys.path.insert(0, '" + kPlots +
                                     "'); import fluidbed_plots as fp; fp.require_packages(); "
                                     "e, f, cells, n = fp.void_fraction_histogram(fp.Run('fluid_run'), 0.3); "
                                     "print(json.dumps({'edges': list(e), 'f': list(f), 'cells': cells, 'n': n}))"),
      dir);
  INFO(hist.err);
  REQUIRE(hist.rc == 0);
  const json got = json::parse(hist.out);
  CHECK(got["cells"] == 12);
  CHECK(got["n"] == 2);
  REQUIRE(got["f"].size() == 20);
  for (std::size_t b = 0; b < 20; ++b) CHECK(got["f"][b].get<double>() == Approx(expected[b] / 24.0).margin(1e-15));
  const Result bad = shell("/usr/bin/python3 " + quote(kPlots + "/plot_run.py") + " nowhere", dir);
  CHECK(bad.rc == 1);
  CHECK_THAT(bad.err, Catch::Contains("error: nowhere: not a readable fluidbed results folder"));
}

TEST_CASE("compare: durations print in s, min and h, and a rate near zero gives no overflowed ETA") {
  CHECK(sweep::duration_text(56.8) == "56.8 s");
  CHECK(sweep::duration_text(3 * 60 + 7) == "3 min 07 s");
  CHECK(sweep::duration_text(2 * 3600 + 5 * 60) == "2 h 05 min");
  // 3600 x 3.5 s / 4e-12 s per hour: the ETA of a run whose first summary after a resume reported
  // a round-off rate (it printed "-2147483648 h -8 min").
  CHECK(sweep::duration_text(3600.0 * 3.5 / 4e-12) == "more than 100000 h");
  CHECK(sweep::duration_text(-1.0) == "?");
  CHECK(sweep::duration_text(std::numeric_limits<double>::infinity()) == "?");
}

// ------------------------------------------------------------------------------ --backend slurm
// Without a cluster: sbatch and squeue are small scripts that record their arguments and answer as
// Slurm does (the real Slurm is tests/cluster/test_slurm.sh, label slurm).

namespace {

//! Fake sbatch (prints job ids 1, 2, ... or, with FAKE_SBATCH_FAIL set, refuses) and squeue (prints
//! FAKE_QUEUE, "%F %K %T" lines) in DIR/bin; returns the environment assignment that puts them first.
std::string fake_slurm(const fs::path& dir) {
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  write(bin / "sbatch",
        "#!/bin/sh\n"
        "echo \"$@\" >> \"$(dirname \"$0\")/sbatch_calls\"\n"
        "if [ -n \"$FAKE_SBATCH_FAIL\" ]; then echo 'sbatch: error: invalid partition specified: nosuch' >&2; exit 1; "
        "fi\n"
        "n=$(cat \"$(dirname \"$0\")/next_id\" 2>/dev/null || echo 1)\n"
        "echo $((n + 1)) > \"$(dirname \"$0\")/next_id\"\n"
        "echo \"$n\"\n");
  write(bin / "squeue", "#!/bin/sh\nprintf '%b' \"$FAKE_QUEUE\"\n");
  fs::permissions(bin / "sbatch", fs::perms::owner_all);
  fs::permissions(bin / "squeue", fs::perms::owner_all);
  return "PATH=" + quote(bin.string()) + ":\"$PATH\"";
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

}  // namespace

TEST_CASE("compare --backend slurm: the scripts, the submission, never a run twice, and the tasks' own command") {
  const fs::path dir = folder("slurm");
  write_tiny_case(dir);
  // Two runs that share one bed (the series interval is not part of the bed's specification).
  write(
      dir / "sweep.json",
      R"({"name": "s", "groups": [{"cases": {"tiny": "tiny.json"}, "sweep": {"/output/series_interval": [0.002, 0.004]}}]})");
  const fs::path out = fs::canonical(dir) / "runs" / "s";
  const std::string env = fake_slurm(dir);

  // --dry-run: both scripts on stdout, nothing written, sbatch not called.
  const Result plan =
      run_fluidbed({"compare", "sweep.json", "--backend", "slurm", "--dry-run", "--partition", "short", "--time",
                    "1:00:00", "--cpus-per-task", "2", "--jobs", "1", "--sbatch=--account=abc"},
                   dir, env);
  INFO(plan.err);
  REQUIRE(plan.rc == 0);
  for (const char* line :
       {"#SBATCH --array=0-1%1", "#SBATCH --partition=short", "#SBATCH --time=1:00:00", "#SBATCH --cpus-per-task=2",
        "#SBATCH --account=abc", "#SBATCH --signal=USR1@120", "#SBATCH --requeue", "#SBATCH --job-name=fluidbed-s-beds",
        "exec srun --ntasks=1 --cpus-per-task=2 "})
    CHECK_THAT(plan.out, Catch::Contains(line));
  CHECK_THAT(plan.out, Catch::Contains(" --run \"$run\" --threads 2"));
  CHECK_THAT(plan.out, Catch::Contains(" --beds --threads 2"));
  CHECK_THAT(plan.out, Catch::Contains("#SBATCH --output=" + (out / "logs").string() + "/slurm-%A_%a.out"));
  CHECK(!fs::exists(out / "slurm"));
  CHECK(!fs::exists(dir / "bin" / "sbatch_calls"));

  // Submission: the bed job, then the array after it.
  const Result first = run_fluidbed({"compare", "sweep.json", "--backend", "slurm", "--time", "30"}, dir, env);
  INFO(first.err);
  REQUIRE(first.rc == 0);
  CHECK_THAT(first.out, Catch::Contains("submitted bed job 1: 1 bed file"));
  CHECK_THAT(first.out, Catch::Contains("submitted job array 2: 2 runs (tasks 0-1), after bed job 1"));
  const auto calls = lines_of(read_text_file(dir / "bin" / "sbatch_calls"));
  REQUIRE(calls.size() == 2);
  CHECK(calls[0] == "--parsable " + (out / "slurm" / "beds.sbatch").string());
  CHECK(calls[1] ==
        "--parsable --dependency=afterok:1 --kill-on-invalid-dep=yes " + (out / "slurm" / "runs.sbatch").string());
  std::vector<fs::path> lists;
  for (const auto& e : fs::directory_iterator(out / "slurm"))
    if (e.path().filename().string().rfind("runs-", 0) == 0) lists.push_back(e.path());
  REQUIRE(lists.size() == 1);
  CHECK(read_text_file(lists[0]) == "tiny_0.002\ntiny_0.004\n");
  CHECK_THAT(read_text_file(out / "slurm" / "runs.sbatch"), Catch::Contains(lists[0].string()));
  CHECK(read_json(out / "slurm" / "submitted.json")["submissions"][0]["runs_job"] == "2");
  CHECK_THAT(read_text_file(out / "slurm" / "runs.sbatch"), Catch::Contains("#SBATCH --time=30\n"));

  // Queued (squeue lists them): nothing is submitted again.
  const Result queued = run_fluidbed({"compare", "sweep.json", "--backend", "slurm"}, dir,
                                     env + " FAKE_QUEUE='2 0 RUNNING\\n2 1 PENDING\\n'");
  INFO(queued.err);
  CHECK(queued.rc == 0);
  CHECK_THAT(queued.out, Catch::StartsWith("nothing to submit: 0 finished, 2 still queued"));
  CHECK(lines_of(read_text_file(dir / "bin" / "sbatch_calls")).size() == 2);

  // What the bed job and task 0 run: the bed, then one run, here; no table (that is --report's).
  const Result beds = run_fluidbed({"compare", "sweep.json", "--beds", "--threads", "1"}, dir);
  INFO(beds.err);
  CHECK(beds.rc == 0);
  CHECK_THAT(beds.err, Catch::Contains("bed.h5: generated for tiny_0.002"));
  const Result task = run_fluidbed({"compare", "sweep.json", "--run", "tiny_0.002", "--threads", "1"}, dir);
  INFO(task.err);
  CHECK(task.rc == 0);
  CHECK(task.out == "tiny_0.002: ran, finished\n");
  CHECK(read_json(out / "runs" / "tiny_0.002" / "manifest.json")["bed"]["source"] == "file");
  CHECK(!fs::exists(out / "runs" / "tiny_0.004"));
  CHECK(!fs::exists(out / "table.md"));

  // The queue is empty again: only the unfinished run goes, without a bed job (its bed is made).
  const Result again = run_fluidbed({"compare", "sweep.json", "--backend", "slurm"}, dir, env);
  INFO(again.err);
  CHECK(again.rc == 0);
  CHECK_THAT(again.out, Catch::Contains("submitted job array 3: 1 run (tasks 1); logs"));
  CHECK_THAT(again.out, !Catch::Contains("bed job"));
  CHECK_THAT(read_text_file(out / "slurm" / "runs.sbatch"), Catch::Contains("#SBATCH --array=1\n"));
  CHECK(read_json(out / "slurm" / "submitted.json")["submissions"].size() == 2);

  // sbatch refuses: its message, exit 1.
  const Result refused = run_fluidbed({"compare", "sweep.json", "--backend", "slurm", "--partition", "nosuch"}, dir,
                                      env + " FAKE_SBATCH_FAIL=1");
  CHECK(refused.rc == 1);
  CHECK_THAT(refused.err,
             Catch::Contains("sbatch refused the job array: sbatch: error: invalid partition specified: nosuch"));
  // No sbatch on PATH.
  const fs::path empty = dir / "empty_bin";
  fs::create_directories(empty);
  const Result missing =
      run_fluidbed({"compare", "sweep.json", "--backend", "slurm"}, dir, "PATH=" + quote(empty.string()));
  CHECK(missing.rc == 1);
  CHECK_THAT(missing.err, Catch::Contains("cannot run squeue"));
}

TEST_CASE("compare --backend slurm: bad options are one line each, exit 2") {
  const fs::path dir = folder("slurm_bad");
  write_tiny_case(dir);
  write(dir / "sweep.json", R"({"name": "s", "groups": [{"cases": {"tiny": "tiny.json"}}]})");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--backend", "pbs"}, "--backend: unknown backend 'pbs'; valid: local, slurm"},
      {{"--partition", "short"}, "--partition: only with --backend slurm"},
      {{"--backend", "slurm", "--time", "1h"}, "--time: '1h' is not a Slurm time; expected M, M:S, H:M:S"},
      {{"--backend", "slurm", "--partition", "a b"}, "--partition: 'a b' is not a partition name"},
      {{"--backend", "slurm", "--sbatch=--array=0-3"}, "--sbatch: --array is written by compare itself"},
      {{"--backend", "slurm", "--sbatch=account"}, "--sbatch: 'account' is not one sbatch long option"},
      {{"--backend", "slurm", "--cpus-per-task", "0"}, "--cpus-per-task: expected 1 to 4096, got 0"},
      {{"--run", "tinny"}, "--run: sweep.json has no run 'tinny'; did you mean 'tiny'? (runs: tiny)"},
      {{"--run", "tiny", "--backend", "slurm"}, "--run: runs here, without --backend slurm, --dry-run or --report"},
      {{"--beds", "--report"}, "--beds: runs here, without --backend slurm, --dry-run or --report"},
  };
  for (const auto& [args, message] : cases) {
    std::vector<std::string> argv{"compare", "sweep.json"};
    argv.insert(argv.end(), args.begin(), args.end());
    const Result r = run_fluidbed(argv, dir);
    INFO(argv[2] << " " << (argv.size() > 3 ? argv[3] : "") << ": " << r.err);
    CHECK(r.rc == 2);
    CHECK_THAT(r.err, Catch::Contains(message));
    CHECK(lines_of(r.err).size() == 1);
  }
  CHECK(!fs::exists(dir / "runs" / "s" / "slurm"));
}

TEST_CASE("compare: overlays of the sweep, the group and the case apply in order, before the sets") {
  const fs::path dir = folder("overlays");
  write_tiny_case(dir);
  fs::create_directories(dir / "knobs");
  write(dir / "knobs" / "a.json", R"({"contact": {"restitution": 0.6, "friction": 0.3}, "time": {"end": 0.01}})");
  write(dir / "knobs" / "b.json", R"({"contact": {"restitution": 0.7}})");
  write(dir / "c.json", R"({"contact": {"friction": 0.2}})");
  write(dir / "sweep.json", R"({"name": "o", "overlays": ["knobs/a.json"],
    "groups": [{"overlays": ["knobs/b.json"], "cases": {"tiny": {"file": "tiny.json", "overlays": ["c.json"],
                "set": {"/contact/restitution": 0.8}}}}]})");
  const Result r = run_fluidbed({"compare", "sweep.json", "--threads", "1", "--no-plots"}, dir);
  INFO(r.err);
  REQUIRE(r.rc == 0);
  const fs::path run = dir / "runs" / "o" / "runs" / "tiny";
  const json c = read_json(run / "case.json");
  CHECK(c["contact"]["restitution"] == 0.8);  // the case's set over every overlay
  CHECK(c["contact"]["friction"] == 0.2);     // the case's overlay over the sweep's
  CHECK(c["time"]["end"] == 0.01);
  const json m = read_json(run / "manifest.json");
  REQUIRE(m["overlays"].size() == 3);
  CHECK(m["overlays"][0]["file"] == fs::canonical(dir / "knobs" / "a.json").string());
  CHECK(m["overlays"][2]["sha256"].get<std::string>().size() == 64);
  CHECK_THAT(m["command_line"].dump(), Catch::Contains("--overlay"));

  // A missing overlay is a sweep error naming its pointer; `run --resume` takes none.
  write(dir / "bad.json", R"({"groups": [{"cases": {"tiny": "tiny.json"}, "overlays": ["knobs/c.json"]}]})");
  const Result bad = run_fluidbed({"compare", "bad.json", "--dry-run"}, dir);
  CHECK(bad.rc == 2);
  CHECK_THAT(bad.err, Catch::Contains("bad.json: /groups/0/overlays/0: overlay file 'knobs/c.json' does not exist"));
  CHECK_THAT(bad.err, Catch::Contains("did you mean 'a.json'?"));
  const Result resume = run_fluidbed({"run", "--resume", run.string(), "--overlay", "c.json"}, dir);
  CHECK(resume.rc == 2);
  CHECK_THAT(resume.err, Catch::Contains("fluidbed run --resume: takes only the results folder"));
}

// ------------------------------------------------------------------------------ error budget

namespace {

// Mean of a series over [from, end], read here independently of sweep/accuracy.cpp.
double window_mean(const fs::path& run, const std::string& name, double from) {
  const h5::File f = h5::File::open(run / "results.h5");
  const auto t = f.open_dataset("series/time").read<double>();
  const auto v = f.open_dataset("series/" + name).read<double>();
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] >= from) {
      sum += v[k];
      ++n;
    }
  return sum / n;
}

}  // namespace

TEST_CASE("compare: a reference group of seeds gives the noise floor, and each other run its deviations") {
  const fs::path dir = folder("accuracy");
  write_tiny_case(dir, 0.03);
  // Each seed its own bed (as the study's beds/<shape>.seed<seed>.h5): /seed changes only the bed.
  write(dir / "sweep.json", R"({"name": "acc", "accuracy": {"window_from_s": 0.01},
    "set": {"/particles/initial/file": "bed{seed}.h5"},
    "groups": [
      {"name": "seeds", "reference": true, "cases": {"tiny": "tiny.json"},
       "sets": {"s1": {"/seed": 1}, "s2": {"/seed": 2}, "s3": {"/seed": 3}}},
      {"name": "knob", "cases": {"tiny": "tiny.json"}, "sweep": {"/contact/restitution": [0.9]}},
      {"name": "lonely", "cases": {"other": {"file": "tiny.json", "set": {"/contact/friction": 0.2}}}}
    ]})");
  const Result r = run_fluidbed({"compare", "sweep.json", "--jobs", "2", "--threads", "1", "--no-plots"}, dir);
  INFO(r.err);
  REQUIRE(r.rc == 0);
  const fs::path out = dir / "runs" / "acc";
  const json a = read_json(out / "accuracy.json");
  REQUIRE(a["references"].size() == 1);
  const json& ref = a["references"][0];
  CHECK(ref["group"] == "seeds");
  CHECK(ref["seeds"].size() == 3);

  // The noise floor of the mean bed height, from the three seeds' series.
  std::vector<double> h;
  for (const char* s : {"tiny_s1", "tiny_s2", "tiny_s3"})
    h.push_back(window_mean(out / "runs" / s, "bed_height", 0.01));
  const double mean = (h[0] + h[1] + h[2]) / 3.0;
  double ss = 0.0;
  for (double x : h) ss += (x - mean) * (x - mean);
  const double s = std::sqrt(ss / 2.0), noise = 2.0 * s * std::sqrt(1.0 + 1.0 / 3.0);
  const json& floor = ref["observables"]["bed_height_mean_m"];
  CHECK(floor["reference_mean"].get<double>() == Approx(mean).epsilon(1e-12));
  CHECK(floor["reference_std"].get<double>() == Approx(s).epsilon(1e-9));
  CHECK(floor["noise"].get<double>() == Approx(noise).epsilon(1e-9));
  CHECK(ref["observables"].contains("particle_speed_mean_m_s"));
  CHECK_FALSE(ref["observables"].contains("pressure_drop_mean_pa"));       // DEM-only: no fluid
  CHECK_FALSE(ref["observables"].contains("axis_vertical_abs_cos_mean"));  // spheres

  // The knob run: its knobs, its deviation in noise units, and within exactly when |dev| <= 1.
  REQUIRE(a["runs"].size() == 2);
  const json& knob = a["runs"][0];
  CHECK(knob["run"] == "tiny_0.9");
  CHECK(knob["reference"] == "seeds");
  CHECK(knob["knobs"] == json::array({"/contact/restitution=0.9"}));
  const double hk = window_mean(out / "runs" / "tiny_0.9", "bed_height", 0.01);
  const json& dev = knob["observables"]["bed_height_mean_m"];
  CHECK(dev["value"].get<double>() == Approx(hk).epsilon(1e-12));
  CHECK(dev["deviation"].get<double>() == Approx((hk - mean) / noise).epsilon(1e-9));
  CHECK(dev["within_noise"] == (std::fabs((hk - mean) / noise) <= 1.0));
  CHECK(knob["speed_up"].is_number());
  double worst = 0.0;
  for (const auto& [name, o] : knob["observables"].items())
    if (o["deviation"].is_number()) worst = std::max(worst, std::fabs(o["deviation"].get<double>()));
  CHECK(knob["worst_deviation"].get<double>() == Approx(worst));
  // Distances are judged against each seed's distance to the mean of the other two.
  CHECK(knob["observables"]["mixing_entropy_curve_largest_difference"]["reference_n"] == 3);

  // A case without seeds is listed, not compared.
  CHECK(a["runs"][1]["run"] == "other");
  CHECK(a["runs"][1]["reference"].is_null());
  const std::string md = read_text_file(out / "accuracy.md");
  CHECK_THAT(md, Catch::Contains("| tiny_0.9 | `/contact/restitution=0.9` | seeds |"));

  // --report on a folder where nothing ran is one line, not a failed write of table.csv.tmp.
  const Result none = run_fluidbed({"compare", "sweep.json", "--report", "--out", "nowhere"}, dir);
  CHECK(none.rc == 2);
  CHECK_THAT(none.err, Catch::Contains("nowhere: no such sweep folder"));

  // Bad input: a "compared_with" that names no reference group, a reference group without a name.
  write(dir / "bad.json", R"({"groups": [
      {"name": "seeds", "reference": true, "cases": {"tiny": "tiny.json"}, "sets": {"s1": {"/seed": 1}}},
      {"compared_with": "seed", "cases": {"tiny": "tiny.json"}, "sweep": {"/contact/restitution": [0.9]}}]})");
  const Result bad = run_fluidbed({"compare", "bad.json", "--dry-run"}, dir);
  CHECK(bad.rc == 2);
  CHECK_THAT(bad.err, Catch::Contains("bad.json: /groups/1/compared_with: 'seed' names no reference group "
                                      "(did you mean 'seeds'?); reference groups: seeds"));
  write(dir / "bad2.json", R"({"groups": [{"reference": true, "cases": {"tiny": "tiny.json"}},
      {"name": "x", "reference": "yes", "cases": {"tiny": "tiny.json"}}]})");
  const Result bad2 = run_fluidbed({"compare", "bad2.json", "--dry-run"}, dir);
  CHECK(bad2.rc == 2);
  CHECK_THAT(bad2.err, Catch::Contains("bad2.json: /groups/0: a reference group needs a 'name'"));
  CHECK_THAT(bad2.err, Catch::Contains("bad2.json: /groups/1/reference: expected true or false, got a string"));
}

TEST_CASE("compare: the archive keeps each finished run's observables, so that a run whose folder is gone counts") {
  const fs::path dir = folder("archive");
  write_tiny_case(dir, 0.03);
  const std::string groups = R"("set": {"/particles/initial/file": "bed{seed}.h5"},
    "groups": [
      {"name": "seeds", "reference": true, "cases": {"tiny": "tiny.json"},
       "sets": {"s1": {"/seed": 1}, "s2": {"/seed": 2}, "s3": {"/seed": 3}}},
      {"name": "knob", "cases": {"tiny": "tiny.json"}, "sweep": {"/contact/restitution": [0.9]}}]})";
  write(dir / "sweep.json",
        R"({"name": "acc", "accuracy": {"window_from_s": 0.01, "archive": "results/acc.json"}, )" + groups);
  const Result r = run_fluidbed({"compare", "sweep.json", "--jobs", "2", "--threads", "1", "--no-plots"}, dir);
  INFO(r.err);
  REQUIRE(r.rc == 0);
  const fs::path out = dir / "runs" / "acc", archive = dir / "results" / "acc.json";
  const json before = read_json(out / "accuracy.json");
  REQUIRE(fs::exists(archive));
  const std::string text = read_text_file(archive);
  const json a = read_json(archive);
  CHECK(a["sweep"] == "acc");
  REQUIRE(a["runs"].size() == 4);
  CHECK(std::count(text.begin(), text.end(), '\n') == 4 + 5);  // one line per run
  CHECK(a["runs"]["tiny_s1"]["case"]["seed"] == 1);
  CHECK(a["runs"]["tiny_s1"]["git_commit"].is_string());
  CHECK(before["runs"][0]["results"]["source"] == "folder");

  // A second report with nothing new leaves the archive as it was (its dates included).
  REQUIRE(run_fluidbed({"compare", "sweep.json", "--report", "--no-plots"}, dir).rc == 0);
  CHECK(read_text_file(archive) == text);

  // Two folders gone (another machine, a lost disk): the report takes their values from the archive,
  // also after the case's description was edited (documentation, not a difference).
  json tiny = read_json(dir / "tiny.json");
  tiny["description"] = "edited after the runs";
  write(dir / "tiny.json", tiny.dump(2));
  fs::remove_all(out / "runs" / "tiny_s1");
  fs::remove_all(out / "runs" / "tiny_0.9");
  const Result gone = run_fluidbed({"compare", "sweep.json", "--report", "--no-plots"}, dir);
  INFO(gone.err);
  CHECK(gone.rc == 1);  // the table still says which runs did not run here
  const json after = read_json(out / "accuracy.json");
  CHECK(after["references"][0]["seeds"].size() == 3);
  REQUIRE(after["references"][0]["seeds_from_archive"].size() == 1);
  CHECK(after["references"][0]["seeds_from_archive"]["tiny_s1"]["archived"] == a["runs"]["tiny_s1"]["archived"]);
  const json& knob = after["runs"][0];
  CHECK(knob["results"]["source"] == "archive");
  CHECK(knob["results"]["git_commit"] == a["runs"]["tiny_0.9"]["git_commit"]);
  for (const char* name : {"bed_height_mean_m", "particle_speed_mean_m_s"}) {
    INFO(name);
    const json &was = before["runs"][0]["observables"][name], &now = knob["observables"][name];
    CHECK(now["value"].get<double>() == was["value"].get<double>());
    CHECK(now["deviation"].get<double>() == Approx(was["deviation"].get<double>()).epsilon(1e-12));
  }
  CHECK(read_json(archive)["runs"].size() == 4);  // nothing dropped
  CHECK_THAT(read_text_file(out / "accuracy.md"), Catch::Contains("From the archive acc.json"));
  CHECK_THAT(read_text_file(out / "accuracy.md"), Catch::Contains("- tiny_s1: archived \"20"));

  // An archived run of another case is not used, and the report says why.
  write(dir / "other.json", R"({"name": "acc", "accuracy": {"window_from_s": 0.01, "archive": "results/acc.json"},
    "set": {"/particles/initial/file": "bed{seed}.h5"},
    "groups": [{"name": "seeds", "reference": true, "cases": {"tiny": "tiny.json"},
       "sets": {"s1": {"/seed": 1, "/contact/friction": 0.3}, "s2": {"/seed": 2}, "s3": {"/seed": 3}}}]})");
  REQUIRE(run_fluidbed({"compare", "other.json", "--report", "--no-plots", "--out", "runs/acc"}, dir).rc == 1);
  const json other = read_json(out / "accuracy.json");
  CHECK(other["references"][0]["seeds"].size() == 2);
  CHECK_THAT(other["references"][0]["archive_refused"]["tiny_s1"].get<std::string>(),
             Catch::Contains("archived for another case (/contact/friction"));
  // ... nor one archived with other accuracy settings.
  write(dir / "window.json",
        R"({"name": "acc", "accuracy": {"window_from_s": 0.02, "archive": "results/acc.json"}, )" + groups);
  REQUIRE(run_fluidbed({"compare", "window.json", "--report", "--no-plots", "--out", "runs/acc"}, dir).rc == 1);
  CHECK_THAT(read_json(out / "accuracy.json")["references"][0]["archive_refused"]["tiny_s1"].get<std::string>(),
             Catch::Contains("archived with other accuracy settings"));

  // Bad input: a damaged archive, an archive that is no .json path.
  write(archive, "{\"runs\": {");
  const Result damaged = run_fluidbed({"compare", "sweep.json", "--report", "--no-plots"}, dir);
  CHECK(damaged.rc == 2);
  CHECK_THAT(damaged.err, Catch::Contains("acc.json: not valid JSON"));
  write(archive, R"({"runs": {"tiny_s1": {"case": {}, "observables": {"bed_height_mean_m": "high"}}}})");
  const Result typed = run_fluidbed({"compare", "sweep.json", "--report", "--no-plots"}, dir);
  CHECK(typed.rc == 2);
  CHECK_THAT(typed.err, Catch::Contains("acc.json: /runs/tiny_s1/observables/bed_height_mean_m: expected a number"));
  write(dir / "bad.json", R"({"accuracy": {"archive": 5}, )" + groups);
  const Result bad = run_fluidbed({"compare", "bad.json", "--dry-run"}, dir);
  CHECK(bad.rc == 2);
  CHECK_THAT(bad.err, Catch::Contains("bad.json: /accuracy/archive: expected the path of a .json file"));
}

// ------------------------------------------------------------------------------ stability map

TEST_CASE("stress: the variants of a case are classified, and each guard names its cause") {
  const fs::path dir = folder("stress");
  write_tiny_case(dir, 0.01);
  const Result r =
      run_fluidbed({"stress", "tiny.json", "--out", "map", "--knobs", "dem_step,normal_stiffness,restitution", "--time",
                    "0.01", "--jobs", "2", "--no-plots"},
                   dir);
  INFO(r.err);
  REQUIRE(r.rc == 0);  // nothing unstable
  const json map = read_json(dir / "map" / "stability.json");
  std::map<std::string, json> by;
  for (const auto& row : map["runs"]) by[row["run"].get<std::string>()] = row;
  CHECK(by.at("base")["class"] == "stable");
  CHECK(by.at("base_dem_step_x4")["class"] == "guarded");  // 2.5 steps per contact
  CHECK_THAT(by.at("base_dem_step_x4")["message"].get<std::string>(), Catch::Contains("at least 10 are needed"));
  CHECK(by.at("base_normal_stiffness_x0.001")["class"] == "guarded");  // the overlap monitor, while settling
  CHECK_THAT(by.at("base_normal_stiffness_x0.001")["message"].get<std::string>(),
             Catch::Contains("contacts too soft to carry the bed"));
  CHECK(by.at("base_restitution_0.9")["value"] == "0.9");
  CHECK(by.at("base_restitution_0.9")["pointer"] == "/contact/restitution");
  CHECK(map["counts"]["stable"].get<int>() + map["counts"]["guarded"].get<int>() ==
        static_cast<int>(map["runs"].size()));
  // The variants that change what a bed depends on settle their own bed; the derived case has the short end.
  CHECK(fs::exists(dir / "map" / "beds" / "base.h5"));
  CHECK(fs::exists(dir / "map" / "beds" / "restitution_0.9.h5"));
  CHECK(read_json(dir / "map" / "base.json")["time"]["end"] == 0.01);
  CHECK_THAT(read_text_file(dir / "map" / "stability.md"),
             Catch::Contains("| restitution | `/contact/restitution` | 0.9 ("));

  // Bad input: an unknown knob names the valid ones.
  const Result bad = run_fluidbed({"stress", "tiny.json", "--knobs", "dem_stp"}, dir);
  CHECK(bad.rc == 2);
  CHECK_THAT(bad.err, Catch::Contains("--knobs: unknown knob 'dem_stp' (did you mean 'dem_step'?); valid: dem_step,"));
}
