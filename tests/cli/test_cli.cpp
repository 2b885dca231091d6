// The `fluidbed` command as users and scripts see it: exit codes, one clear line on stderr per
// error, nothing on stdout but what was asked for (valid JSON for --json and closure eval).
// It runs the built executable with FLUIDBED_PLUGIN_PATH set to the test plugins.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "common/build_info.hpp"
#include "common/files.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

const std::string kExe = std::string(FLUIDBED_BINARY_DIR) + "/fluidbed";
const std::string kPlugins = std::string(FLUIDBED_TEST_PLUGIN_DIR);
const std::string kGood = kPlugins + "/test_good.so";

struct Result {
  int rc = -1;
  std::string out, err;
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::stringstream ss(err);
    for (std::string l; std::getline(ss, l);) lines.push_back(l);
    return lines;
  }
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

//! Removes this process's temporary folders at exit.
struct TempCleanup {
  ~TempCleanup() {
    std::error_code ec;
    fs::remove_all(fs::temp_directory_path() / ("fluidbed_test_cli_" + std::to_string(getpid())), ec);
    fs::remove_all(fs::temp_directory_path() / ("fluidbed_test_cli_cases_" + std::to_string(getpid())), ec);
  }
} temp_cleanup;

//! Runs fluidbed with `args`; the plugin path is the good test plugin unless given.
Result run(const std::vector<std::string>& args, const std::string& plugin_path = kGood) {
  static int counter = 0;
  // Per process: test cases run as separate processes, possibly at the same time.
  const fs::path dir = fs::temp_directory_path() / ("fluidbed_test_cli_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / ("out" + std::to_string(counter));
  const fs::path err = dir / ("err" + std::to_string(counter++));
  std::string cmd = "FLUIDBED_PLUGIN_PATH_ONLY=1 FLUIDBED_PLUGIN_PATH=" + quote(plugin_path) + " " + quote(kExe);
  for (const auto& a : args) {
    cmd += ' ';
    cmd += quote(a);
  }
  cmd += " >";
  cmd += quote(out.string());
  cmd += " 2>";
  cmd += quote(err.string());
  const int status = std::system(cmd.c_str());
  Result r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = fluidbed::read_text_file(out);
  r.err = fluidbed::read_text_file(err);
  fs::remove(out);
  fs::remove(err);
  return r;
}

//! Bad input: exit 2, nothing on stdout, exactly one line on stderr: "error: <where>: <what>".
std::string bad_input(const std::vector<std::string>& args, const std::string& plugin_path = kGood) {
  const Result r = run(args, plugin_path);
  INFO("fluidbed " <<
       [&] {
         std::string s;
         for (const auto& a : args) s += a + " ";
         return s;
       }()
                   << "\nstderr: " << r.err);
  CHECK(r.rc == 2);
  CHECK(r.out.empty());
  const auto lines = r.err_lines();
  REQUIRE(lines.size() == 1);
  CHECK_THAT(lines[0], Catch::StartsWith("error: "));
  return lines[0];
}

std::string write_case(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / ("fluidbed_test_cli_cases_" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / name) << text;
  return (dir / name).string();
}

const char* kCase = R"({
  "time": {"end": 0.01},
  "particles": {"count": 10, "shape": "spherocylinder", "diameter": 0.003, "length": 0.012, "density": 1442,
                "initial": {"generate": {}}},
  "fluid": {"inlet": {"u_mf": 1.7, "u_over_umf": 2.0}},
  "hydrodynamics": {"drag": {"model": "test_stokes"}, "lift": {"model": "test_lift"}}
})";

const std::vector<std::string> kState = {"--shape",          "spherocylinder:0.003:0.012",
                                         "--rho-f",          "1.2",
                                         "--mu-f",           "1.568e-5",
                                         "--slip",           "-1e-3,0,2.5e-3",
                                         "--axis",           "0,0,-2",
                                         "--fluid-fraction", "0.5"};

std::vector<std::string> eval_args(const std::string& family, const std::string& model,
                                   std::vector<std::string> extra = {}) {
  std::vector<std::string> a{"closure", "eval", "--family", family, "--model", model};
  a.insert(a.end(), kState.begin(), kState.end());
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

}  // namespace

TEST_CASE("version and usage") {
  const Result v = run({"--version"});
  CHECK(v.rc == 0);
  CHECK(v.out == "fluidbed " + std::string(fluidbed::build_info::version) + "\n");
  CHECK(v.err.empty());
  CHECK(bad_input({"modles"}) ==
        "error: fluidbed: unknown command 'modles' (did you mean 'models'?); valid commands: "
        "--version, models, check, run, closure, bench, mixing, compare, stress");
  CHECK(bad_input({"closure", "evl"}) == "error: fluidbed closure: unknown subcommand 'evl'; valid: eval, bench");
}

TEST_CASE("every subcommand that fluidbed --help lists takes --help and -h: usage, options, example, exit 0") {
  const Result top = run({"--help"});
  REQUIRE(top.rc == 0);
  CHECK(top.err.empty());
  // The subcommands: the leading lower-case words of the usage's indented lines ("  closure eval --family ...").
  std::vector<std::vector<std::string>> commands;
  std::stringstream lines(top.out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  ", 0) != 0) continue;
    std::stringstream words(line);
    std::vector<std::string> command;
    for (std::string w; words >> w;) {
      if (w.empty() || !std::all_of(w.begin(), w.end(), [](char c) { return c >= 'a' && c <= 'z'; })) break;
      command.push_back(w);
    }
    if (!command.empty()) commands.push_back(command);
  }
  std::vector<std::string> names;
  for (const auto& c : commands) {
    std::string n;
    for (const auto& w : c) n += (n.empty() ? "" : " ") + w;
    names.push_back(n);
  }
  CHECK(names == std::vector<std::string>{"models", "check", "run", "closure eval", "closure bench", "bench dem",
                                          "bench coupled", "mixing", "compare", "stress"});
  for (const auto& command : commands) {
    for (const char* flag : {"--help", "-h"}) {
      std::vector<std::string> args = command;
      args.push_back(flag);
      const Result r = run(args);
      INFO(names[&command - commands.data()] << " " << flag << "\nstdout: " << r.out << "\nstderr: " << r.err);
      CHECK(r.rc == 0);
      CHECK(r.err.empty());
      CHECK_THAT(r.out, Catch::StartsWith("usage: fluidbed " + names[&command - commands.data()]));
      CHECK_THAT(r.out, Catch::Contains("\noptions:\n"));
      CHECK_THAT(r.out, Catch::Contains("  -h, --help"));
      CHECK_THAT(r.out, Catch::Contains("\nexample:\n  fluidbed " + names[&command - commands.data()]));
    }
  }
  // --help wins over everything else on the line, and the help lists exactly the options the parser takes.
  const Result help = run({"run", "nowhere.json", "--threads", "0", "--help"});
  CHECK(help.rc == 0);
  CHECK_THAT(help.out, Catch::Contains("  --resume DIR "));
  CHECK_THAT(help.out, Catch::Contains("3 stopped by a signal"));
  CHECK_THAT(bad_input({"run", "x.json", "--hlep"}), Catch::Contains("(did you mean '--help'?)"));
  CHECK(run({"closure", "--help"}).rc == 0);
}

TEST_CASE("models --json: an array of model objects on stdout, nothing on stderr") {
  const Result r = run({"models", "--json"});
  REQUIRE(r.rc == 0);
  CHECK(r.err.empty());
  const json models = json::parse(r.out);
  REQUIRE(models.is_array());
  REQUIRE(models.size() >= 6);
  bool found = false;
  for (const auto& m : models) {
    for (const char* key :
         {"family", "name", "origin", "version", "summary", "parameters", "citation", "validity", "needs"})
      CHECK(m.contains(key));
    if (m["name"] == "test_stokes") {
      found = true;
      CHECK(m["family"] == "drag");
      CHECK(m["origin"] == kGood);
      CHECK(m["version"] == "1.2.3");
      CHECK(m["parameters"][2] == json{{"name", "scale"},
                                       {"type", "number"},
                                       {"default", 1.0},
                                       {"units", ""},
                                       {"minimum", 0.0},
                                       {"maximum", 100.0},
                                       {"choices", json::array()},
                                       {"doc", "multiplier of the Stokes coefficient"}});
    }
  }
  CHECK(found);
  const json lifts = json::parse(run({"models", "--family", "lift", "--json"}).out);
  for (const auto& m : lifts) CHECK(m["family"] == "lift");
  const Result text = run({"models", "--family", "drag"});
  CHECK(text.rc == 0);
  CHECK_THAT(text.out, Catch::Contains("drag test_stokes 1.2.3: Stokes drag for tests"));
  CHECK(bad_input({"models", "--family", "dragg"}) ==
        "error: fluidbed models --family: unknown family 'dragg' (did you mean 'drag'?); valid: drag, lift, torque, "
        "voidage");
  CHECK(bad_input({"models", "--jsn"}) ==
        "error: fluidbed models: unknown option '--jsn' (did you mean '--json'?); valid options: --family, --json");
}

TEST_CASE("plugin load failures: exit 2, one line each, all of them") {
  const std::string path = kGood + ":" + kPlugins + "/test_nothing.so:" + kPlugins + "/test_abi_major.so:/no/such/dir";
  const Result r = run({"models", "--json"}, path);
  CHECK(r.rc == 2);
  CHECK(r.out.empty());
  const auto lines = r.err_lines();
  REQUIRE(lines.size() == 3);
  CHECK(lines[0] == "error: " + kPlugins + "/test_nothing.so: the plugin registered no models");
  CHECK_THAT(lines[1], Catch::StartsWith("error: " + kPlugins +
                                         "/test_abi_major.so: plugin built for fluidbed plugin ABI 2.3, but"));
  CHECK(lines[2] == "error: /no/such/dir: plugin search path entry does not exist");
}

TEST_CASE("check: silent on success, every error on stderr, the merged case on request") {
  const std::string ok = write_case("ok.json", kCase);
  const Result r = run({"check", ok});
  CHECK(r.rc == 0);
  CHECK(r.out.empty());
  CHECK(r.err.empty());
  const Result merged = run({"check", ok, "--print-merged", "--set", "/fluid/inlet/u_over_umf=2.9"});
  REQUIRE(merged.rc == 0);
  const json m = json::parse(merged.out);
  CHECK(m["fluid"]["inlet"]["u_over_umf"] == 2.9);
  CHECK(m["contact"]["normal_stiffness"] == 15000);
  CHECK(m["hydrodynamics"]["drag"]["params"]["voidage"] == "test_power");  // model defaults filled
  CHECK(m["hydrodynamics"]["torque"].is_null());

  json bad = json::parse(kCase);
  bad["time"]["edn"] = 1;
  bad["hydrodynamics"]["drag"]["model"] = "test_stoke";
  bad["contact"] = {{"restitution", 2}};
  const std::string b = write_case("bad.json", bad.dump());
  const Result e = run({"check", b});
  CHECK(e.rc == 2);
  CHECK(e.out.empty());
  CHECK(e.err_lines() ==
        std::vector<std::string>{
            "error: " + b + ": /contact/restitution: 2 is out of range; must be <= 1",
            "error: " + b + ": /time/edn: unknown key 'edn' (did you mean 'end'?); valid: end, dem_step, cfd_step",
            "error: " + b +
                ": /hydrodynamics/drag/model: unknown drag model 'test_stoke' (did you mean "
                "'test_stokes'?); valid: test_sphere_only, test_stokes"});
  const std::string malformed = write_case("malformed.json", "{\n  \"time\": {\"end\": 1,}\n}");
  CHECK(bad_input({"check", malformed}) ==
        "error: " + malformed +
            ": line 2, column 21: syntax error while parsing object key - unexpected '}'; expected string literal");
  CHECK(bad_input({"check", "/no/such/case.json"}) == "error: /no/such/case.json: cannot open case file: no such file");
  CHECK(bad_input({"check"}) ==
        "error: fluidbed check: expected the case file; usage: fluidbed check CASE.json [--overlay FILE ...] [--set "
        "/json/pointer=value ...] [--print-merged] | fluidbed check --print-reference | --print-schema | "
        "--print-json-schema");
  CHECK(bad_input({"check", ok, "--set", "/time/end=soon"}) ==
        "error: --set: /time/end: expected a number, got string \"soon\"");
}

TEST_CASE("check --print-reference is the committed docs/case-reference.md") {
  const Result r = run({"check", "--print-reference"});
  CHECK(r.rc == 0);
  CHECK(r.out == fluidbed::read_text_file(std::string(FLUIDBED_SOURCE_DIR) + "/docs/case-reference.md"));
  const Result s = run({"check", "--print-schema"});
  CHECK(json::parse(s.out)["type"] == "object");
}

TEST_CASE("closure eval: one JSON object, drag composed with its voidage model, negative vector components") {
  const Result r = run(eval_args("drag", "test_stokes", {"--param", "scale=2"}));
  INFO(r.err);
  REQUIRE(r.rc == 0);
  CHECK(r.err.empty());
  const json j = json::parse(r.out);
  for (const char* key : {"family", "model", "re", "angle_deg", "beta", "force"}) CHECK(j.contains(key));
  // By hand: the test plugin's Stokes law times its power-law voidage factor, evaluated with the drag's Re.
  const double mu = 1.568e-5, rho = 1.2, eps = 0.5;
  const double d = 0.003, L = 0.012;
  const double dv =
      std::cbrt(6.0 / std::numbers::pi * (std::numbers::pi * d * d / 4 * (L - d) + std::numbers::pi * d * d * d / 6));
  const double speed = std::hypot(1e-3, 2.5e-3);
  const double re = rho * dv * eps * speed / mu;
  const double beta = 2.0 * 3.0 * std::numbers::pi * mu * dv * eps * std::pow(eps, -2.0) * (1.0 + 0.01 * re);
  CHECK(j["family"] == "drag");
  CHECK(j["model"] == "test_stokes");
  CHECK(j["re"].get<double>() == Approx(re).epsilon(1e-14));
  CHECK(j["beta"].get<double>() == Approx(beta).epsilon(1e-14));
  CHECK(j["force"][0].get<double>() == Approx(-1e-3 * beta).epsilon(1e-14));
  CHECK(j["force"][1].get<double>() == 0.0);
  CHECK(j["force"][2].get<double>() == Approx(2.5e-3 * beta).epsilon(1e-14));
  CHECK(j["angle_deg"].get<double>() == Approx(std::atan2(1e-3, 2.5e-3) * 180 / std::numbers::pi).epsilon(1e-14));
  CHECK(j["voidage"] == "test_power");
  // Doubles round-trip: the printed beta reads back to exactly the double the command computed.
  CHECK(json::parse(j.dump()) == j);
}

TEST_CASE("closure eval: lift, torque and voidage") {
  const json lift = json::parse(run(eval_args("lift", "test_lift")).out);
  CHECK(lift["force"].size() == 3);
  CHECK_FALSE(lift.contains("torque"));
  const json torque = json::parse(run(eval_args("torque", "test_torque")).out);
  CHECK(torque["torque"].size() == 3);
  const json voidage = json::parse(run(eval_args("voidage", "test_power", {"--re", "100"})).out);
  CHECK(voidage["re"] == 100.0);
  CHECK(voidage["factor"].get<double>() == Approx(std::pow(0.5, -2.0) * 2.0).epsilon(1e-14));
}

TEST_CASE("closure eval: every bad input is one clear line and exit 2") {
  CHECK(bad_input({"closure", "eval", "--model", "test_stokes"}) ==
        "error: fluidbed closure eval: option --family is required");
  CHECK(bad_input(eval_args("drag", "test_stoke")) ==
        "error: fluidbed closure eval --model: unknown drag model 'test_stoke' (did "
        "you mean 'test_stokes'?); valid: test_sphere_only, test_stokes");
  CHECK(bad_input(eval_args("frag", "x")) ==
        "error: fluidbed closure eval --family: unknown family 'frag' (did you mean 'drag'?); valid: drag, lift, "
        "torque, voidage");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--param", "reynolds=superficia"})) ==
        "error: fluidbed closure eval --param reynolds: 'superficia' is not a valid choice (did you mean "
        "'superficial'?); "
        "valid: superficial, interstitial");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--param", "scale"})) ==
        "error: fluidbed closure eval --param: expected key=value, got 'scale'");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--shape", "rod:1"})) ==
        "error: fluidbed closure eval --shape: unknown shape 'rod'; expected sphere:D or spherocylinder:D:L (diameter "
        "D and "
        "total length L in metres), got 'rod:1'");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--shape", "spherocylinder:0.003:0.002"})) ==
        "error: fluidbed closure eval --shape: the total length L must exceed the diameter D (0.003 m), got 0.002; for "
        "L = D "
        "use sphere:D");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--slip", "1,2"})) ==
        "error: fluidbed closure eval --slip: expected three comma-separated numbers X,Y,Z, got '1,2'");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--slip", "1,x,2"})) ==
        "error: fluidbed closure eval --slip: expected a number, got 'x'");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--axis", "0,0,0"})) ==
        "error: fluidbed closure eval --axis: must be a finite non-zero vector, got 0,0,0");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--fluid-fraction", "1.5"})) ==
        "error: fluidbed closure eval --fluid-fraction: must be in (0, 1], got 1.5");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--mu-f", "-1"})) ==
        "error: fluidbed closure eval --mu-f: must be a finite number > 0 Pa s, got -1");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--re", "5"})) ==
        "error: fluidbed closure eval --re: only for --family voidage (other families compute Re themselves)");
  CHECK(bad_input(eval_args("drag", "test_sphere_only")) ==
        "error: fluidbed closure eval: drag model 'test_sphere_only' refused: handles spheres only, got a "
        "spherocylinder");
  CHECK(bad_input(eval_args("drag", "test_stokes", {"--slpi", "1"})) ==
        "error: fluidbed closure eval: unknown option '--slpi' (did you mean '--slip'?); valid options: --axis, "
        "--family, --fluid-fraction, --model, --mu-f, --param, --re, --rho-f, --shape, --slip");
}

TEST_CASE("closure bench --json prints its timings") {
  const Result r = run(
      {"closure", "bench", "--model", "test_stokes", "--n", "200", "--threads", "1", "--seconds", "0.001", "--json"});
  INFO(r.err);
  REQUIRE(r.rc == 0);
  const json j = json::parse(r.out);
  REQUIRE(j["results"].size() == 1);
  CHECK(j["results"][0]["label"] == "test_stokes x test_power");
  CHECK(j["results"][0]["timings"][0]["n"] == 200);
  CHECK(j["results"][0]["timings"][0]["ns_per_particle"].get<double>() > 0);
  CHECK(bad_input({"closure", "bench", "--model", "nothing"}) ==
        "error: fluidbed closure bench: nothing to run for --model nothing; valid models: test_lift, test_power, "
        "test_sphere_only, test_stokes, test_torque, test_unity, mp_set, sp_set");
  CHECK(bad_input({"closure", "bench", "--n", "0"}) ==
        "error: fluidbed closure bench --n: must be an integer in [1, 1e8], got 0");
}

// `bench coupled` on the demo case (docs/performance.md), with the standard plugins: from a short
// run's checkpoint and from a developed state of its own cache; only the report's form is checked,
// never a timing. The bed is a small one of the demo's column (generated in a second or two).
TEST_CASE("bench coupled --json: stage times per coupling step from a run folder and from the cache") {
  const std::string plugins = FLUIDBED_PLUGIN_DIR;
  const fs::path dir = fs::temp_directory_path() / ("fluidbed_test_cli_" + std::to_string(getpid())) / "bench";
  fs::create_directories(dir);
  const std::string demo = std::string(FLUIDBED_SOURCE_DIR) + "/cases/demo/demo.json";
  const std::vector<std::string> small{"--set", "/particles/count=300", "--set",
                                       "/particles/initial/file=" + (dir / "bed.h5").string()};
  auto with = [&](std::vector<std::string> a, const std::vector<std::string>& more) {
    a.insert(a.end(), more.begin(), more.end());
    return a;
  };
  // a run of 20 coupling steps, its checkpoint at the end
  const Result run_result = run(with({"run", demo, "--out", (dir / "run").string(), "--threads", "1", "--set",
                                      "/time/end=0.002", "--log-level", "warn"},
                                     small),
                                plugins);
  INFO(run_result.err);
  REQUIRE(run_result.rc == 0);

  auto check_report = [&](const Result& r, int steps) {
    INFO("stderr: " << r.err);
    REQUIRE(r.rc == 0);
    const json j = json::parse(r.out);
    for (const char* key : {"simulated_s_per_wall_hour", "us_per_coupling_step", "stages", "us_per_particle_step",
                            "threads", "steps", "particles", "case", "from", "load_average_start", "load_average_end"})
      CHECK(j.contains(key));
    CHECK(j["steps"] == steps);
    CHECK(j["threads"] == 1);
    CHECK(j["particles"] == 300);
    const double total = j["us_per_coupling_step"].get<double>();
    CHECK(std::isfinite(total));
    CHECK(total > 0.0);
    CHECK(j["simulated_s_per_wall_hour"].get<double>() > 0.0);
    double sum = 0.0;
    for (const char* stage : {"dem", "deposition", "fluid", "interpolation", "closures"}) {
      INFO(stage);
      REQUIRE(j["stages"].contains(stage));
      const double us = j["stages"][stage].get<double>();
      CHECK(std::isfinite(us));
      CHECK(us > 0.0);
      sum += us;
    }
    CHECK(sum <= 1.05 * total + 1.0);  // the stages lie inside the step (slack: the clock reads)
    for (const char* part : {"neighbour", "forces", "integration"}) CHECK(j["parts"]["dem"].contains(part));
    for (const char* part : {"predictor", "pressure", "corrector"}) CHECK(j["parts"]["fluid"].contains(part));
    CHECK(j["parts"]["closures"].contains("drag"));
    for (const auto& [stage, parts] : j["parts"].items()) {
      double part_sum = 0.0;
      for (const auto& [name, us] : parts.items()) part_sum += us.get<double>();
      INFO(stage);
      CHECK(part_sum <= 1.05 * j["stages"][stage].get<double>() + 1.0);
    }
    CHECK(j["load_average_start"].size() == 3);
    return j;
  };
  // every file of the run folder with its size and time of last write
  auto listing = [&] {
    std::map<std::string, std::pair<std::uintmax_t, fs::file_time_type>> files;
    for (const auto& e : fs::recursive_directory_iterator(dir / "run"))
      files[e.path().string()] = {e.is_regular_file() ? e.file_size() : 0, e.last_write_time()};
    return files;
  };
  const auto before = listing();
  const json from = check_report(
      run(with({"bench", "coupled", demo, "--from", (dir / "run").string(), "--steps", "4", "--threads", "1", "--json"},
               small),
          plugins),
      4);
  CHECK(from["from"] == (dir / "run").string());
  CHECK(from["state_time_s"].get<double>() == Approx(0.002));
  CHECK(listing() == before);  // nothing written into the run folder

  // the cache: developed once, then reused
  const std::vector<std::string> cached{"bench",     "coupled", demo,      "--cache", (dir / "cache").string(),
                                        "--develop", "0.001",   "--steps", "3",       "--threads",
                                        "1",         "--json"};
  const json first = check_report(run(with(cached, small), plugins), 3);
  CHECK(first["state"] == "cache");
  CHECK(first["state_time_s"].get<double>() == Approx(0.001));
  const Result again = run(with(cached, small), plugins);
  CHECK_THAT(again.err, Catch::Contains("the developed state of"));
  CHECK(check_report(again, 3)["from"] == first["from"]);

  // the human-readable table
  const Result table =
      run(with({"bench", "coupled", demo, "--from", (dir / "run").string(), "--steps", "2", "--threads", "1"}, small),
          plugins);
  REQUIRE(table.rc == 0);
  CHECK_THAT(table.out, Catch::Contains("us/coupling"));
  CHECK_THAT(table.out, Catch::Contains("simulated s per wall hour"));

  // bad input: one line, exit 2, before any step
  fs::create_directories(dir / "empty");
  CHECK_THAT(bad_input(with({"bench", "coupled", demo, "--from", (dir / "nowhere").string()}, small), plugins),
             Catch::Contains("--from " + (dir / "nowhere").string() + ": no such results folder"));
  CHECK_THAT(bad_input(with({"bench", "coupled", demo, "--from", (dir / "empty").string()}, small), plugins),
             Catch::Contains("no checkpoint.h5"));
  CHECK_THAT(bad_input({"bench", "coupled", demo, "--from", (dir / "run").string(), "--set", "/particles/count=200",
                        "--set", "/particles/initial/file=" + (dir / "bed.h5").string()},
                       plugins),
             Catch::Contains("the checkpoint belongs to another case"));
  CHECK_THAT(bad_input({"bench", "coupled", demo, "--from", (dir / "run").string(), "--set", "/fluid/cells=[4,1,30]",
                        "--set", "/particles/count=300"},
                       plugins),
             Catch::Contains("does not match the case's /fluid/cells"));
  for (const char* steps : {"0", "-3", "abc", "1.5"})
    CHECK_THAT(bad_input(with({"bench", "coupled", demo, "--steps", steps}, small), plugins),
               Catch::StartsWith("error: fluidbed bench coupled --steps: expected"));
  CHECK_THAT(bad_input({"bench", "coupled", demo, "--stpes", "3"}, plugins),
             Catch::Contains("unknown option '--stpes' (did you mean '--steps'?)"));
  CHECK_THAT(bad_input({"bench", "coupled"}, plugins), Catch::Contains("bench coupled"));
  CHECK_THAT(bad_input(with({"bench", "coupled", demo, "--cache", (dir / "cache2").string(), "--develop", "0.00015",
                             "--log-level", "error"},
                            small),
                       plugins),
             Catch::Contains("--develop: 0.00015 s is not a positive whole multiple of /time/cfd_step (0.0001 s)"));
  CHECK(!fs::exists(dir / "cache2"));
  CHECK_THAT(bad_input({"bench", "coupled", demo, "--from", (dir / "run").string(), "--develop", "1"}, plugins),
             Catch::Contains("--cache and --develop"));
}
