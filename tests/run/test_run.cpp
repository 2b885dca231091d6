// `fluidbed run` and `fluidbed mixing` end to end on tiny DEM-only cases (a few hundred particles,
// about a second each): the results folder and its layout, resume after kill -9 at a random moment
// (bit-identical to an uninterrupted run), offline mixing equal to the online series, bad input
// (exit 2) and run-time failures (exit 1).
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <thread>

#include "analysis/mixing.hpp"
#include "common/errors.hpp"
#include "common/files.hpp"
#include "io/hdf5.hpp"
#include "io/results.hpp"
#include "io/state_file.hpp"
#include "run/initial_bed.hpp"
#include "../io/scratch.hpp"
#include "../same_results.hpp"
#include "spawn.hpp"
#include "tiny_case.hpp"

using namespace fluidbed;
using fluidbed::test::scratch;
using fluidbed::test::check_same_results;
using fluidbed::test::collect_datasets;
using fluidbed::test::spawn;
using fluidbed::test::tiny_case;
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

struct Cli {
  int status = -1;
  std::string out, err;
};

Cli cli(const std::vector<std::string>& args, const fs::path& cwd) {
  const fs::path out = cwd / "cli.out", err = cwd / "cli.err";
  const pid_t pid = spawn(args, cwd, out, err);
  int status = 0;
  ::waitpid(pid, &status, 0);
  Cli r;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_text_file(out);
  r.err = read_text_file(err);
  return r;
}

// 96 rods (d = 3 mm, L = 12 mm) lying along x on a 4 x 12 x 2 lattice, slightly tilted.
fs::path rod_case(const fs::path& dir) {
  fs::create_directories(dir);
  ParticleStore s;
  set_material(s, Shape{ShapeKind::spherocylinder, 3e-3, 12e-3}, 1000.0);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> tilt(-0.05, 0.05);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 12; ++j)
      for (int i = 0; i < 4; ++i) {
        s.id.push_back(static_cast<std::int64_t>(s.id.size()));
        s.colour.push_back(k == 0 ? 0 : 1);
        s.position.push_back({0.0065 + 0.013 * i, 0.0025 + 0.0042 * j, 0.002 + 0.0045 * k});
        s.velocity.push_back({});
        s.omega.push_back({});
        Vec3 a{1.0, tilt(rng), tilt(rng)};
        s.axis.push_back(a / norm(a));
        s.angular_momentum.push_back({});
      }
  io::write_particle_state(dir / "rods.h5", s);
  const Json c = {
      {"seed", 1},
      {"domain", {{"size", {0.052, 0.052, 0.2}}}},
      {"time", {{"end", 0.01}, {"dem_step", 1e-5}}},
      {"particles",
       {{"count", 96},
        {"shape", "spherocylinder"},
        {"diameter", 3e-3},
        {"length", 12e-3},
        {"density", 1000.0},
        {"initial", {{"file", "rods.h5"}}}}},
      {"output", {{"snapshot_interval", 0.005}, {"series_interval", 0.001}, {"checkpoint_interval", 0.005}}}};
  write_file_atomically(dir / "rods.json", c.dump(2));
  return dir / "rods.json";
}

Json read_json(const fs::path& p) { return Json::parse(read_text_file(p)); }

bool has_tmp(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().extension() == ".tmp") return true;
  return false;
}

bool python_h5py_available() {
  return fs::exists("/usr/bin/python3") && std::system("/usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null") == 0;
}

}  // namespace

TEST_CASE("run: a tiny DEM-only case writes the documented results folder") {
  const fs::path dir = scratch("run_layout");
  const fs::path case_file = tiny_case(dir);
  const Cli r = cli({"run", case_file.string(), "--out", "out", "--threads", "1"}, dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.out.empty());  // stdout carries only what was asked for
  const fs::path out = dir / "out";
  for (const char* f :
       {"case.json", "manifest.json", "run.log", "summary.json", "results.h5", "particles.xdmf", "checkpoint.h5"})
    CHECK(fs::exists(out / f));
  CHECK_FALSE(fs::exists(out / "fluid.xdmf"));
  CHECK_FALSE(has_tmp(out));
  for (int t = 0; t <= 6; ++t)
    CHECK(fs::exists(out / io::ResultsFolder::particle_snapshot_name(static_cast<std::size_t>(t))));

  const Json s = read_json(out / "summary.json");
  for (const char* key : {"simulated_time_s", "wall_time_s", "threads", "particle_count", "total_particle_mass_kg",
                          "domain_size_m", "mean_pressure_drop_pa", "bed_height_m", "mixing_entropy_final", "t95_s",
                          "particles_outside", "stage_wall_time_s"})
    CHECK(s.contains(key));
  CHECK(s["status"] == "finished");
  CHECK(s["simulated_time_s"].get<double>() == Approx(0.06).epsilon(1e-12));
  CHECK(s["steps"] == 6000);
  CHECK(s["threads"] == 1);
  CHECK(s["particle_count"] == 320);
  const double mass = 2500.0 * 3.141592653589793 / 6.0 * std::pow(5.3e-3, 3);
  CHECK(s["total_particle_mass_kg"].get<double>() == Approx(320 * mass).epsilon(1e-12));
  CHECK(s["domain_size_m"] == Json({0.052, 0.052, 0.3}));
  CHECK(s["mean_pressure_drop_pa"].is_null());
  CHECK(s["particles_outside"] == 0);
  for (const char* stage :
       {"dem", "dem_neighbour", "dem_forces", "dem_integration", "analysis", "output", "checkpoint"})
    CHECK(s["stage_wall_time_s"].contains(stage));
  CHECK(s["bed_height_m"].get<double>() > 0.0);
  CHECK(s["bed_height_m"].get<double>() < 0.04);

  const Json m = read_json(out / "manifest.json");
  for (const char* key : {"fluidbed_version", "git_commit", "compiler", "build_type", "plugins", "threads", "seed",
                          "host", "start_time", "command_line", "bed"})
    CHECK(m.contains(key));
  CHECK(m["seed"] == 3);
  CHECK(m["bed"]["source"] == "file");
  CHECK(m["bed"]["sha256"].get<std::string>().size() == 64);
  CHECK(read_json(out / "case.json")["particles"]["initial"]["file"] == (dir / "bed.h5").string());

  h5::File f = h5::File::open(out / "results.h5");
  CHECK(f.read_dataset<double>("particles/time").size() == 7);
  CHECK(f.open_dataset("particles/position").shape() == h5::Dims{7, 320, 3});
  CHECK(f.read_dataset<double>("series/time").size() == 31);
  CHECK(f.contains("series/mixing_entropy"));
  CHECK(f.contains("series/pressure_drop"));
  CHECK(f.contains("series/bed_height"));
  CHECK(f.open_dataset("series/pressure_drop").string_attribute("note") == "no fluid in this case");
  CHECK_FALSE(f.contains("fluid"));
  std::vector<std::string> datasets;
  collect_datasets(f, "", datasets);
  for (const auto& name : datasets) {
    INFO(name);
    CHECK(f.open_dataset(name).has_attribute("units"));
  }
  // Energy decays in a closed box of damped contacts (series of the kinetic energy, ordered in time).
  const auto ke = f.read_dataset<double>("series/kinetic_energy");
  CHECK(ke.back() < ke.front());

  const std::string log = read_text_file(out / "run.log");
  CHECK(log.find("pipeline: DEM-only case (no fluid step") != std::string::npos);
  CHECK(log.find("mixing entropy and Lacey index on 2 x 2 x 10") != std::string::npos);

  if (python_h5py_available()) {
    const std::string cmd = "/usr/bin/python3 " + std::string(FLUIDBED_SOURCE_DIR) +
                            "/tests/io/check_results_h5py.py " + out.string() + " 2>&1";
    CHECK(std::system(cmd.c_str()) == 0);
  } else {
    WARN("/usr/bin/python3 with h5py not found: the h5py layout check did not run");
  }

  // A finished run is never overwritten, and there is nothing to resume.
  const Cli again = cli({"run", case_file.string(), "--out", "out"}, dir);
  CHECK(again.status == 2);
  CHECK(again.err.find("holds a finished run") != std::string::npos);
  const Cli resume = cli({"run", "--resume", "out"}, dir);
  CHECK(resume.status == 2);
  CHECK(resume.err.find("the run is finished; nothing to resume") != std::string::npos);
}

TEST_CASE("run: resume after kill -9 at a random moment is bit-identical to an uninterrupted run") {
  const fs::path dir = scratch("run_resume");
  const fs::path case_file = tiny_case(dir);
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(cli({"run", case_file.string(), "--out", "whole", "--threads", "1"}, dir).status == 0);
  const double whole_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Kill the second run at a random moment after its first checkpoint, before it ends.
  std::mt19937 rng(static_cast<unsigned>(std::random_device{}()));
  bool killed = false;
  for (int attempt = 0; attempt < 6 && !killed; ++attempt) {
    fs::remove_all(dir / "killed");
    const pid_t pid =
        spawn({"run", case_file.string(), "--out", "killed", "--threads", "1"}, dir, dir / "k.out", dir / "k.err");
    while (!fs::exists(dir / "killed" / "checkpoint.h5")) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    const double delay = std::uniform_real_distribution<double>(0.05, 0.8)(rng) * whole_wall / (1 + attempt);
    std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    // A kill that lands after the run wrote its final summary, before it exited, is too late: try again.
    killed = WIFSIGNALED(status) && read_json(dir / "killed" / "summary.json")["status"] == "running";
  }
  REQUIRE(killed);
  // The killed run left a consistent folder: its results.h5 opens and matches its snapshot files.
  const Json before = read_json(dir / "killed" / "summary.json");
  CHECK(before["status"] == "running");
  {
    h5::File f = h5::File::open(dir / "killed" / "results.h5");
    const auto times = f.read_dataset<double>("particles/time");
    CHECK(std::isfinite(f.open_dataset("particles/position").read_rows<double>(times.size() - 1, 1)[0]));
  }
  INFO("killed at t = " << before["simulated_time_s"]);
  // The log of the killed run holds what it said before the kill (flushed per line, not lost in a buffer).
  CHECK(read_text_file(dir / "killed" / "run.log").find("pipeline:") != std::string::npos);

  const Cli resumed = cli({"run", "--resume", "killed"}, dir);
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK_FALSE(has_tmp(dir / "killed"));

  // Every dataset of results.h5 identical, bit for bit, except the wall-time series.
  CHECK(check_same_results(dir / "whole" / "results.h5", dir / "killed" / "results.h5").size() >= 15);
  const Json sa = read_json(dir / "whole" / "summary.json"), sb = read_json(dir / "killed" / "summary.json");
  for (const char* key :
       {"simulated_time_s", "steps", "bed_height_m", "mixing_entropy_final", "lacey_index_final", "t95_s",
        "kinetic_energy_j", "contacts_per_particle", "particles_outside", "snapshots", "status"})
    CHECK(sa[key] == sb[key]);
  CHECK(sb["resumes"] == 1);
  CHECK(read_json(dir / "killed" / "manifest.json")["resumes"].size() == 1);
}

TEST_CASE("run: a finished run runs on to a later end (--resume --set /time/end) bit-identical to one long run") {
  const fs::path dir = scratch("run_extend");
  const fs::path long_case = tiny_case(dir / "long", 0.06), short_case = tiny_case(dir / "short", 0.04);
  REQUIRE(cli({"run", long_case.string(), "--out", "whole", "--threads", "1"}, dir / "long").status == 0);
  REQUIRE(cli({"run", short_case.string(), "--out", "run", "--threads", "1"}, dir / "short").status == 0);
  const fs::path run = dir / "short" / "run";

  // Refused with the reason, and nothing changed: an earlier end, another override, a non-number.
  for (const char* bad : {"/time/end=0.03", "/time/dem_step=2e-5", "/time/end=soon"}) {
    const Cli r = cli({"run", "--resume", "run", "--set", bad}, dir / "short");
    INFO(bad << ": " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find("--set " + std::string(bad)) != std::string::npos);
  }
  CHECK(read_json(run / "case.json")["time"]["end"] == 0.04);
  CHECK(cli({"run", "--resume", "run"}, dir / "short").err.find("--set /time/end=T") != std::string::npos);

  const Cli on = cli({"run", "--resume", "run", "--set", "/time/end=0.06"}, dir / "short");
  INFO(on.err);
  REQUIRE(on.status == 0);
  CHECK(read_json(run / "case.json")["time"]["end"] == 0.06);
  const Json manifest = read_json(run / "manifest.json");
  REQUIRE(manifest["resumes"].size() == 1);
  CHECK(manifest["resumes"][0]["end_s"]["from"] == 0.04);
  CHECK(manifest["resumes"][0]["from_time_s"].get<double>() == Approx(0.04));  // the checkpoint at the old end

  // 0.04 s is a multiple of the checkpoint interval (0.02 s): the same steps as the long run.
  CHECK(check_same_results(dir / "long" / "whole" / "results.h5", run / "results.h5").size() >= 15);
  const Json sa = read_json(dir / "long" / "whole" / "summary.json"), sb = read_json(run / "summary.json");
  for (const char* key : {"simulated_time_s", "steps", "bed_height_m", "mixing_entropy_final", "t95_s", "status"})
    CHECK(sa[key] == sb[key]);
}

TEST_CASE("mixing: the offline analysis equals the online series exactly, on any grid, with CSV") {
  const fs::path dir = scratch("mixing_offline");
  const fs::path case_file = tiny_case(dir, 0.04);
  REQUIRE(cli({"run", case_file.string(), "--out", "out", "--threads", "1"}, dir).status == 0);

  const Cli r = cli({"mixing", "out", "--csv", "mixing.csv"}, dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Json j = Json::parse(r.out);
  CHECK(j["grid"] == Json({2, 2, 10}));  // the run's grid by default
  CHECK(j["snapshots"] == 5);
  h5::File f = h5::File::open(dir / "out" / "results.h5");
  const auto series_t = f.read_dataset<double>("series/time");
  const auto series_s = f.read_dataset<double>("series/mixing_entropy");
  const auto series_l = f.read_dataset<double>("series/lacey_index");
  int matched = 0;
  for (std::size_t t = 0; t < j["time_s"].size(); ++t) {
    const double time = j["time_s"][t];
    for (std::size_t k = 0; k < series_t.size(); ++k) {
      if (series_t[k] != time) continue;
      CHECK(j["mixing_entropy"][t].get<double>() == series_s[k]);  // exact
      CHECK(j["lacey_index"][t].get<double>() == series_l[k]);
      ++matched;
    }
  }
  CHECK(matched == 5);
  CHECK(j["mixing_entropy_final"].get<double>() ==
        read_json(dir / "out" / "summary.json")["mixing_entropy_final"].get<double>());
  const std::string csv = read_text_file(dir / "mixing.csv");
  CHECK(csv.rfind("time_s,mixing_entropy,lacey_index,random_mixture_entropy,particles_outside,occupied_cells\n", 0) ==
        0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 6);

  // Another grid, against the analysis library applied to the stored snapshots.
  const Cli other = cli({"mixing", "out/results.h5", "--grid", "3,1,25"}, dir);
  REQUIRE(other.status == 0);
  const Json o = Json::parse(other.out);
  analysis::MixingGrid grid;
  grid.cells = {3, 1, 25};
  grid.size = {0.052, 0.052, 0.3};
  const auto last = f.open_dataset("particles/position").read_rows<double>(4, 1);
  const auto colour = f.open_dataset("particles/colour").read_rows<std::uint8_t>(4, 1);
  const auto m = analysis::mixing(h5::to_vec3(last, "position"), colour, grid);
  CHECK(o["mixing_entropy"][4].get<double>() == m.entropy);
  CHECK(o["grid"] == Json({3, 1, 25}));

  const Cli bad = cli({"mixing", "out", "--grid", "3,0,25"}, dir);
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--grid: expected three whole numbers") != std::string::npos);
  const Cli missing = cli({"mixing", "nowhere"}, dir);
  CHECK(missing.status == 2);
  CHECK(missing.err.find("nowhere: no such file") != std::string::npos);
}

TEST_CASE("run: bad input fails with exit 2 and a one-line message, before any work") {
  const fs::path dir = scratch("run_bad");
  const fs::path case_file = tiny_case(dir);
  struct Bad {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Bad> cases{
      {{"--set", "/time/end=abc"}, "/time/end"},
      {{"--set", "/time/endd=1"}, "/time/endd"},
      {{"--set", "/particles/count=100"}, "holds 320 particles, /particles/count is 100"},
      {{"--set", "/output/series_interval=0.0000123"},
       "/output/series_interval: 1.23e-05 s is not a positive whole multiple"},
      {{"--set", R"(/fluid={"inlet": {"u_over_umf": 2}})"}, "/fluid/inlet: missing required key 'u_mf'"},
      {{"--set", "/particles/initial/file=missing.h5"}, "missing.h5"},
      {{"--threads", "0"}, "--threads: expected 1 to 4096"},
      {{"--bogus", "1"}, "unknown option '--bogus'"},
  };
  for (const auto& b : cases) {
    std::vector<std::string> args{"run", case_file.string(), "--out", "bad"};
    args.insert(args.end(), b.args.begin(), b.args.end());
    const Cli r = cli(args, dir);
    INFO(b.args.back() << " -> " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(b.message) != std::string::npos);
    CHECK(r.err.find("error: ") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "bad" / "summary.json"));
  }
  CHECK(cli({"run", "--resume", "nowhere"}, dir).status == 2);
  CHECK(cli({"run", "--resume", "x", case_file.string()}, dir).status == 2);
  // the bed reaches z = 0.035 m, above a lid at 0.02 m (checked once the bed is loaded)
  const Cli lid =
      cli({"run", case_file.string(), "--out", "bad_lid", "--set", "/domain/size=[0.052, 0.052, 0.02]"}, dir);
  CHECK(lid.status == 2);
  const auto at = lid.err.find("error: ");
  REQUIRE(at != std::string::npos);
  const std::string line = lid.err.substr(at, lid.err.find('\n', at) - at);  // one line, the last
  CHECK(lid.err.find('\n', at) == lid.err.size() - 1);
  CHECK(line.find("tiny.json: /domain/top: \"wall\" closes the column at z = Lz = 0.02 m, but particle ") !=
        std::string::npos);
  CHECK(line.find("set /domain/top to \"open\"") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "bad_lid" / "summary.json"));
  // a bed made for a wider column (once ran, with the gas at 890 m/s, until the CFL guard stopped it)
  const Cli narrow =
      cli({"run", case_file.string(), "--out", "bad_narrow", "--set", "/domain/size=[0.03, 0.052, 0.2]"}, dir);
  INFO(narrow.err);
  CHECK(narrow.status == 2);
  CHECK(narrow.err.find("--set: /domain/size: the column is [0, 0.03] x [0, 0.052] m above z = 0, but particle ") !=
        std::string::npos);
  CHECK(narrow.err.find("the initial particles were made for another column") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "bad_narrow" / "summary.json"));
}

TEST_CASE("run: the lid contacts go to the series and summary.json, an open top keeps the earlier layout") {
  // four spheres thrown up at 2 m/s in a 0.1 m column: each meets the lid once (at about 1.8 m/s)
  const fs::path dir = scratch("run_lid");
  fs::create_directories(dir);
  Json list = Json::array();
  for (int k = 0; k < 4; ++k)
    list.push_back({{"position", {0.012 + 0.025 * (k % 2), 0.012 + 0.025 * (k / 2), 0.05}}, {"velocity", {0, 0, 2.0}}});
  const Json c = {
      {"domain", {{"size", {0.05, 0.05, 0.1}}}},
      {"time", {{"end", 0.1}}},
      {"particles",
       {{"count", 4}, {"shape", "sphere"}, {"diameter", 5.3e-3}, {"density", 1442.0}, {"initial", {{"list", list}}}}},
      {"output", {{"snapshot_interval", 0.05}, {"series_interval", 0.01}, {"checkpoint_interval", 0.05}}}};
  write_file_atomically(dir / "lid.json", c.dump(2));
  const Cli r = cli({"run", "lid.json", "--out", "wall", "--threads", "1"}, dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const Json s = read_json(dir / "wall" / "summary.json");
  CHECK(s["particles_outside"] == 0);
  REQUIRE(s.contains("lid"));
  const Json& lid = s["lid"];
  CHECK(lid["contact_starts"] == 4);
  CHECK(lid["contacts_final"] == 0);
  CHECK(lid["contact_starts_per_s"].get<double>() == Approx(40.0).epsilon(1e-9));
  // each sphere hits at v = sqrt(2^2 - 2 g 0.045) and leaves at about 0.44 v: m (1 + e) v in all
  const double m = 1442.0 * 3.141592653589793 / 6.0 * std::pow(5.3e-3, 3), v = std::sqrt(4.0 - 2 * 9.81 * 0.04735);
  CHECK(lid["impulse_n_s"].get<double>() == Approx(4 * m * 1.44 * v).epsilon(0.03));
  CHECK(lid["mean_force_n"].get<double>() == Approx(lid["impulse_n_s"].get<double>() / 0.1).epsilon(1e-9));
  CHECK(lid["peak_force_n"].get<double>() > 0.0);
  CHECK(lid["contact_starts_per_s_last_half"] == 0.0);  // all before 0.05 s
  CHECK(lid["last_half_from_s"].get<double>() == Approx(0.05).epsilon(1e-12));
  {
    h5::File f = h5::File::open(dir / "wall" / "results.h5");
    for (const char* col :
         {"series/lid_contacts", "series/lid_force", "series/lid_contact_starts", "series/lid_impulse"})
      CHECK(f.contains(col));
    CHECK(f.read_dataset<double>("series/lid_contact_starts").back() == 4.0);
    CHECK(f.open_dataset("series/lid_impulse").string_attribute("units") == "N s");
  }
  CHECK(read_text_file(dir / "wall" / "run.log").find("the lid at z = Lz (closed top)") != std::string::npos);
  // resumed from the checkpoint at 0.05 s, bit for bit
  {
    const Cli again = cli({"run", "lid.json", "--out", "wall2", "--threads", "1", "--set", "/time/end=0.05"}, dir);
    REQUIRE(again.status == 0);
    const Cli on = cli({"run", "--resume", "wall2", "--set", "/time/end=0.1"}, dir);
    INFO(on.err);
    REQUIRE(on.status == 0);
    check_same_results(dir / "wall" / "results.h5", dir / "wall2" / "results.h5");
    CHECK(read_json(dir / "wall2" / "summary.json")["lid"]["impulse_n_s"] == lid["impulse_n_s"]);
  }
  // open: the spheres fly out, no lid columns, no lid in the summary
  const Cli o = cli({"run", "lid.json", "--out", "open", "--threads", "1", "--set", "/domain/top=open"}, dir);
  REQUIRE(o.status == 0);
  const Json so = read_json(dir / "open" / "summary.json");
  CHECK(so["particles_outside"] == 4);
  CHECK_FALSE(so.contains("lid"));
  h5::File f = h5::File::open(dir / "open" / "results.h5");
  CHECK_FALSE(f.contains("series/lid_contacts"));
  CHECK(read_text_file(dir / "open" / "run.log").find("5 walls (open top)") != std::string::npos);
  // a bad choice names the key and the choices
  const Cli bad = cli({"run", "lid.json", "--out", "bad", "--set", "/domain/top=lid"}, dir);
  CHECK(bad.status == 2);
  CHECK(bad.err.find("/domain/top: 'lid' is not a valid choice") != std::string::npos);
  CHECK(bad.err.find("valid: wall, open") != std::string::npos);
}

TEST_CASE("run: a failure while running exits 1 and leaves summary.json saying why") {
  const fs::path dir = scratch("run_fail");
  const fs::path case_file = tiny_case(dir);
  // One particle so fast that its kinetic energy overflows: the guard must stop the run.
  io::ParticleState state = io::read_particle_state(dir / "bed.h5");
  state.particles.velocity[7] = {1e200, 0.0, 0.0};
  io::write_particle_state(dir / "bed.h5", state.particles);
  const Cli r = cli({"run", case_file.string(), "--out", "out", "--threads", "1"}, dir);
  CHECK(r.status == 1);
  CHECK(r.err.find("error: ") != std::string::npos);
  const Json s = read_json(dir / "out" / "summary.json");
  CHECK(s["status"] == "failed");
  CHECK(s["error"].get<std::string>().find("not finite") != std::string::npos);
}

TEST_CASE("run: rods write their axes and orientation series") {
  const fs::path dir = scratch("run_rods");
  const fs::path case_file = rod_case(dir);
  const Cli r = cli({"run", case_file.string(), "--out", "out", "--threads", "1"}, dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  h5::File f = h5::File::open(dir / "out" / "results.h5");
  CHECK(f.open_dataset("particles/axis").shape() == h5::Dims{3, 96, 3});
  CHECK(f.contains("series/mean_abs_cos_vertical"));
  const auto v = f.read_dataset<double>("series/vertical_order");
  CHECK(v.front() == Approx(-0.5).margin(0.01));  // lying flat
  const Json s = read_json(dir / "out" / "summary.json");
  CHECK(s["orientation"]["angle_histogram"].size() == 18);
  CHECK(read_text_file(dir / "out" / "particles.xdmf").find(":/axis") != std::string::npos);
  if (python_h5py_available()) {
    const std::string cmd = "/usr/bin/python3 " + std::string(FLUIDBED_SOURCE_DIR) +
                            "/tests/io/check_results_h5py.py " + (dir / "out").string() + " 2>&1";
    CHECK(std::system(cmd.c_str()) == 0);
  }
}

TEST_CASE("run: a generated bed is cached in its file, and the cached bed continues identically") {
  const fs::path dir = scratch("run_generate");
  fs::create_directories(dir);
  const Json c = {
      {"seed", 9},
      {"domain", {{"size", {0.052, 0.052, 0.3}}}},
      {"time", {{"end", 0.005}, {"dem_step", 1e-5}}},
      {"particles",
       {{"count", 100},
        {"shape", "sphere"},
        {"diameter", 5.3e-3},
        {"density", 2500.0},
        {"initial", {{"file", "beds/generated.h5"}, {"generate", {{"region_max", {0.052, 0.052, 0.1}}}}}}}},
      {"output", {{"snapshot_interval", 0.005}, {"series_interval", 0.001}, {"checkpoint_interval", 0.005}}}};
  write_file_atomically(dir / "gen.json", c.dump(2));
  REQUIRE(cli({"run", "gen.json", "--out", "first", "--threads", "1"}, dir).status == 0);
  REQUIRE(fs::exists(dir / "beds" / "generated.h5"));
  CHECK(read_json(dir / "first" / "manifest.json")["bed"]["source"] == "generated");
  const io::ParticleState bed = io::read_particle_state(dir / "beds" / "generated.h5");
  CHECK(bed.particles.size() == 100);
  CHECK(bed.info.contains("bed"));
  CHECK(h5::File::open(dir / "beds" / "generated.h5").has_group("dem"));  // the settled contact histories

  const Cli second = cli({"run", "gen.json", "--out", "second", "--threads", "1"}, dir);
  REQUIRE(second.status == 0);
  CHECK(second.err.find("with contact histories") != std::string::npos);
  const Json m = read_json(dir / "second" / "manifest.json");
  CHECK(m["bed"]["source"] == "file");
  CHECK(m["bed"]["contact_histories"] == true);
  h5::File a = h5::File::open(dir / "first" / "results.h5"), b = h5::File::open(dir / "second" / "results.h5");
  CHECK(a.read_dataset<double>("particles/position") == b.read_dataset<double>("particles/position"));
  CHECK(a.read_dataset<double>("series/kinetic_energy") == b.read_dataset<double>("series/kinetic_energy"));
}

TEST_CASE(
    "run: a bed file knows how it was made: another specification is generated again or refused, one file per seed") {
  const fs::path dir = scratch("run_bed_specification");
  fs::create_directories(dir);
  Json c = {{"seed", 9},
            {"domain", {{"size", {0.052, 0.052, 0.3}}}},
            {"time", {{"end", 0.002}, {"dem_step", 1e-5}}},
            {"particles",
             {{"count", 100},
              {"shape", "sphere"},
              {"diameter", 5.3e-3},
              {"density", 2500.0},
              {"initial", {{"file", "beds/bed.h5"}, {"generate", {{"region_max", {0.052, 0.052, 0.1}}}}}}}},
            {"output", {{"snapshot_interval", 0.002}, {"series_interval", 0.001}, {"checkpoint_interval", 0.002}}}};
  write_file_atomically(dir / "gen.json", c.dump(2));
  REQUIRE(cli({"run", "gen.json", "--out", "first", "--threads", "1"}, dir).status == 0);
  const io::ParticleState first = io::read_particle_state(dir / "beds" / "bed.h5");
  REQUIRE(first.info.contains("specification"));
  const Json& spec = first.info["specification"];
  CHECK(spec["/seed"] == 9);
  CHECK(spec["/contact/friction"] == 0.46);
  CHECK(spec["/particles/initial/generate/settle_friction"] == 0.46);
  CHECK(spec["/particles/initial/generate/settle_rolling_friction"] == 0.46);
  CHECK_FALSE(spec.contains("/contact/skin"));
  CHECK(spec["/contact/rolling_lever_arm"] == "reduced");
  // A file written before a key existed counts as that key's default: the same bed for a case at
  // the default, another one for a case that sets the key.
  Json before_the_key = spec;
  before_the_key.erase("/contact/rolling_lever_arm");
  CHECK(run::specification_differences(before_the_key, spec).empty());
  Json radius = spec;
  radius["/contact/rolling_lever_arm"] = "radius";
  CHECK(run::specification_differences(before_the_key, radius) ==
        std::vector<std::string>{"/contact/rolling_lever_arm (bed file: \"reduced\", case: \"radius\")"});
  Json foreign = spec;  // a key that is no JSON pointer, or no object at all: compared, never thrown
  foreign["no pointer"] = 1;
  CHECK(run::specification_differences(foreign, spec).empty());
  CHECK_FALSE(run::specification_differences(Json("damaged"), spec).empty());
  Json without_count = spec;
  without_count.erase("/particles/count");  // a key without a default: still a difference
  CHECK(run::specification_differences(without_count, spec) ==
        std::vector<std::string>{"/particles/count (bed file: \"(absent)\", case: 100)"});

  // The same case loads the cached bed; another settle law makes its own, beside it, without
  // histories, and leaves the first file as it was.
  const Cli same = cli({"run", "gen.json", "--out", "same", "--threads", "1"}, dir);
  REQUIRE(same.status == 0);
  CHECK(read_json(dir / "same" / "manifest.json")["bed"]["source"] == "file");
  const Cli other = cli({"run", "gen.json", "--out", "other", "--threads", "1", "--set",
                         "/particles/initial/generate/settle_friction=0.1", "--set",
                         "/particles/initial/generate/settle_rolling_friction=0.05"},
                        dir);
  INFO(other.err);
  REQUIRE(other.status == 0);
  CHECK(other.err.find("was made for another case") != std::string::npos);
  CHECK(other.err.find("/particles/initial/generate/settle_friction (bed file: 0.46, case: 0.1)") != std::string::npos);
  CHECK(other.err.find("contact histories cleared") != std::string::npos);
  const Json other_bed = read_json(dir / "other" / "manifest.json")["bed"];
  CHECK(other_bed["source"] == "generated");
  const fs::path variant = other_bed["file"].get<std::string>();
  CHECK(variant.parent_path() == fs::absolute(dir / "beds"));
  CHECK(variant.filename().string().rfind("bed.spec-", 0) == 0);
  CHECK(variant.filename().string().size() == std::string("bed.spec-12345678.h5").size());
  CHECK(other.err.find("this case's bed is " + variant.filename().string()) != std::string::npos);
  CHECK_FALSE(h5::File::open(variant).has_group("dem"));
  const io::ParticleState remade = io::read_particle_state(variant);
  CHECK(remade.info["bed"]["settle_friction"] == 0.1);
  CHECK(remade.info["bed"]["settle_rolling_friction"] == 0.05);
  CHECK(io::read_particle_state(dir / "beds" / "bed.h5").info["bed"]["settle_friction"] == 0.46);
  // Each specification then loads its own file: the first case, and the other one again.
  const Cli again = cli({"run", "gen.json", "--out", "again", "--threads", "1"}, dir);
  REQUIRE(again.status == 0);
  CHECK(read_json(dir / "again" / "manifest.json")["bed"]["source"] == "file");
  const Cli other_again = cli({"run", "gen.json", "--out", "other_again", "--threads", "1", "--set",
                               "/particles/initial/generate/settle_friction=0.1", "--set",
                               "/particles/initial/generate/settle_rolling_friction=0.05"},
                              dir);
  REQUIRE(other_again.status == 0);
  const Json other_again_bed = read_json(dir / "other_again" / "manifest.json")["bed"];
  CHECK(other_again_bed["source"] == "file");
  CHECK(other_again_bed["file"] == variant.string());

  // A bed file named with {seed}: one file per seed, each from its own jitter.
  c["particles"]["initial"]["file"] = "beds/bed.seed{seed}.h5";
  write_file_atomically(dir / "seeded.json", c.dump(2));
  REQUIRE(cli({"run", "seeded.json", "--out", "s9", "--threads", "1"}, dir).status == 0);
  REQUIRE(cli({"run", "seeded.json", "--out", "s10", "--threads", "1", "--set", "/seed=10"}, dir).status == 0);
  REQUIRE(fs::exists(dir / "beds" / "bed.seed9.h5"));
  REQUIRE(fs::exists(dir / "beds" / "bed.seed10.h5"));
  CHECK(io::read_particle_state(dir / "beds" / "bed.seed9.h5").particles.position !=
        io::read_particle_state(dir / "beds" / "bed.seed10.h5").particles.position);

  // Without a generate block, a bed file made for another contact law is an input error naming the key.
  Json explicit_file = c;
  explicit_file["particles"]["initial"] = {{"file", "beds/bed.seed9.h5"}};
  explicit_file["contact"] = {{"friction", 0.3}};
  write_file_atomically(dir / "explicit.json", explicit_file.dump(2));
  const Cli refused = cli({"run", "explicit.json", "--out", "refused", "--threads", "1"}, dir);
  INFO(refused.err);
  CHECK(refused.status == 2);
  CHECK(refused.err.find("/contact/friction (bed file: 0.46, case: 0.3)") != std::string::npos);
  CHECK(refused.err.find("error: ") != std::string::npos);
  explicit_file.erase("contact");
  write_file_atomically(dir / "explicit.json", explicit_file.dump(2));
  CHECK(cli({"run", "explicit.json", "--out", "accepted", "--threads", "1"}, dir).status == 0);
}

TEST_CASE("run: the overlap monitor reports the deepest contact and stops soft contacts naming the cause") {
  const fs::path dir = scratch("run_overlap");
  const fs::path case_file = tiny_case(dir);
  const Cli ok = cli({"run", case_file.string(), "--out", "ok", "--threads", "1"}, dir);
  REQUIRE(ok.status == 0);
  const Json s = read_json(dir / "ok" / "summary.json");
  const double session = s["max_overlap_over_d_this_session"].get<double>();
  CHECK(session > 0.0);
  CHECK(session < 0.25);
  CHECK(s["max_overlap_this_session_particle"].is_number_integer());
  const h5::File f = h5::File::open(dir / "ok" / "results.h5");
  const auto series = f.open_dataset("series/max_overlap_over_d").read<double>();
  REQUIRE_FALSE(series.empty());
  for (double v : series) CHECK((v >= 0.0 && v <= session));  // the series samples single steps of the session

  // A limit below what the run reaches stops it at that step, as a run error with the cause.
  const Cli low = cli({"run", case_file.string(), "--out", "low", "--threads", "1", "--set",
                       "/contact/max_overlap=" + std::to_string(0.5 * session)},
                      dir);
  INFO(low.err);
  CHECK(low.status == 1);
  CHECK(low.err.find("error: largest overlap ") != std::string::npos);
  CHECK(low.err.find("contacts too soft for these impacts; raise /contact/normal_stiffness") != std::string::npos);
  CHECK(read_json(dir / "low" / "summary.json")["status"] == "failed");

  // The issue's hostile variant: k_n = 5 N/m once ran to the end with overlaps beyond the radius.
  const Cli soft = cli({"run", case_file.string(), "--out", "soft", "--threads", "1", "--set",
                        "/contact/normal_stiffness=5", "--set", "/time/end=0.2"},
                       dir);
  INFO(soft.err);
  CHECK(soft.status == 1);
  CHECK(soft.err.find("% of d at t = ") != std::string::npos);
  CHECK(soft.err.find("the limit is /contact/max_overlap = 0.25") != std::string::npos);

  // The same contacts cannot settle a bed either: the generator stops with the cause, not with a
  // bed sunk through the floor that the run would refuse as outside the column.
  const Cli gen = cli({"run", case_file.string(), "--out", "gen", "--threads", "1", "--set",
                       "/contact/normal_stiffness=5", "--set", "/particles/initial/file=soft_bed.h5", "--set",
                       R"(/particles/initial/generate={"method": "lattice", "max_time": 1.0})"},
                      dir);
  INFO(gen.err);
  CHECK(gen.status == 1);
  CHECK(gen.err.find("bed: settling: largest overlap ") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "soft_bed.h5"));
}

TEST_CASE("run: a case that cannot fit in memory and an unstable explicit viscous stress are refused before any work") {
  const fs::path dir = scratch("run_refused");
  const fs::path case_file = tiny_case(dir);
  const Cli big = cli({"run", case_file.string(), "--out", "big", "--set", "/particles/count=100000000"}, dir);
  INFO(big.err);
  CHECK(big.status == 2);
  CHECK(big.err.find("/particles/count: the run needs about 334 GiB (1e+08 particles") != std::string::npos);
  CHECK_FALSE(fs::exists(dir / "big" / "summary.json"));
  const Cli viscous = cli({"run", case_file.string(), "--out", "viscous", "--set",
                           R"(/fluid={"inlet": {"u_mf": 1, "u_over_umf": 2}, "viscosity": 100, "cells": [4, 4, 20]})"},
                          dir);
  INFO(viscous.err);
  CHECK(viscous.status == 2);
  CHECK(viscous.err.find("/fluid/viscosity: the explicit viscous stress is unstable: viscous number") !=
        std::string::npos);
  CHECK(viscous.err.find("lower /fluid/viscosity or /time/cfd_step") != std::string::npos);
  // Air on the same grid is five orders of magnitude below the limit.
  const Cli air = cli(
      {"check", case_file.string(), "--set", R"(/fluid={"inlet": {"u_mf": 1, "u_over_umf": 2}, "cells": [4, 4, 20]})"},
      dir);
  INFO(air.err);
  CHECK(air.status == 0);
}

TEST_CASE("run: cells narrower than a particle are refused, naming the largest grid that holds one") {
  const fs::path dir = scratch("run_cells");
  const fs::path case_file = tiny_case(dir);
  const auto with_cells = [&](const std::string& cells) {
    return cli({"check", case_file.string(), "--set",
                R"(/fluid={"inlet": {"u_mf": 1, "u_over_umf": 2}, "cells": )" + cells + "}"},
               dir);
  };
  const Cli fine = with_cells("[4, 4, 60]");  // 5 mm cells in z, the spheres 5.3 mm
  INFO(fine.err);
  CHECK(fine.status == 2);
  CHECK(fine.err.find("/fluid/cells: cells of 5 mm in z are narrower than a particle (volume-equivalent diameter "
                      "5.3 mm)") != std::string::npos);
  CHECK(fine.err.find("use at most 56 cells in z") != std::string::npos);
  CHECK(with_cells("[4, 4, 56]").status == 0);
}

TEST_CASE("run: the DEM energy and speed monitors stop a DEM-only run whose particles gain energy or fly") {
  const fs::path dir = scratch("run_energy");
  const fs::path case_file = tiny_case(dir);
  // The tiny case with `count` explicit particles (a JSON list) in zero gravity, into folder `out`.
  const auto run_list = [&](const char* out, int count, const std::string& list) {
    return cli({"run", case_file.string(), "--out", out, "--threads", "1", "--set", "/gravity=[0,0,0]", "--set",
                "/particles/count=" + std::to_string(count), "--set", R"(/particles/initial={"list": )" + list + "}"},
               dir);
  };
  // Two spheres at rest overlapping by 20 % of d (below the overlap monitor's 25 %) in zero
  // gravity, and one drifting: the released spring energy is 30 times the initial kinetic energy.
  const std::string list = R"([{"position": [0.026, 0.026, 0.1]}, {"position": [0.03024, 0.026, 0.1]},
                               {"position": [0.01, 0.01, 0.2], "velocity": [0.05, 0, 0], "colour": 1}])";
  const Cli burst = run_list("burst", 3, list);
  INFO(burst.err);
  CHECK(burst.status == 1);
  CHECK(burst.err.find("the particles' energy (kinetic + potential) is ") != std::string::npos);
  CHECK(burst.err.find("above its value at t = 0 s") != std::string::npos);
  CHECK(burst.err.find("initial overlaps up to 20 % of d") != std::string::npos);
  // A sphere thrown at 200 m/s: 38 % of d per 1e-5 s step, beyond the overlap limit of 25 %.
  const std::string thrown = R"([{"position": [0.016, 0.026, 0.1], "velocity": [0, 0, 200]},
                               {"position": [0.01, 0.01, 0.2], "colour": 1}])";
  const Cli fast = run_list("fast", 2, thrown);
  INFO(fast.err);
  CHECK(fast.status == 1);
  CHECK(fast.err.find("t = 0 s: particle 0 moves at 200 m/s, 37.7 % of d in one DEM step") != std::string::npos);
  CHECK(fast.err.find("(at most 132 m/s); lower /time/dem_step or the initial velocities") != std::string::npos);
  // The same spheres apart: the run ends normally.
  const std::string apart = R"([{"position": [0.016, 0.026, 0.1]}, {"position": [0.036, 0.026, 0.1]},
                               {"position": [0.01, 0.01, 0.2], "velocity": [0.05, 0, 0], "colour": 1}])";
  const Cli calm = run_list("calm", 3, apart);
  INFO(calm.err);
  CHECK(calm.status == 0);
}

TEST_CASE("run: a run started by a build without a newer case key or series column resumes, NaN before") {
  const fs::path dir = scratch("run_older");
  const fs::path case_file = tiny_case(dir, 0.04);
  REQUIRE(cli({"run", case_file.string(), "--out", "out", "--threads", "1"}, dir).status == 0);
  // Make the folder look as an earlier build left it: no /contact/max_overlap, no overlap column.
  Json c = read_json(dir / "out" / "case.json");
  c["contact"].erase("max_overlap");
  write_file_atomically(dir / "out" / "case.json", c.dump(2));
  {
    const hid_t f = H5Fopen((dir / "out" / "checkpoint.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(f >= 0);
    CHECK(H5Ldelete(f, "series/max_overlap_over_d", H5P_DEFAULT) >= 0);
    H5Fclose(f);
  }
  const Cli r = cli({"run", "--resume", (dir / "out").string(), "--set", "/time/end=0.06", "--threads", "1"}, dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(r.err.find("predates /contact/max_overlap; taking the default") != std::string::npos);
  CHECK(r.err.find("predates the series column max_overlap_over_d") != std::string::npos);
  const h5::File f = h5::File::open(dir / "out" / "results.h5");
  const auto t = f.open_dataset("series/time").read<double>();
  const auto v = f.open_dataset("series/max_overlap_over_d").read<double>();
  REQUIRE(t.size() == v.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    INFO("t = " << t[k]);
    CHECK(std::isnan(v[k]) == (t[k] <= 0.04 + 1e-12));
  }
  CHECK(read_json(dir / "out" / "case.json")["time"]["end"] == 0.06);

  // A resume refused while setting up records nothing: the end stays, so the same command works later.
  Json bad = read_json(dir / "out" / "case.json");
  bad["contact"]["max_overlap"] = "deep";
  write_file_atomically(dir / "out" / "case.json", bad.dump(2));
  const Cli refused = cli({"run", "--resume", (dir / "out").string(), "--set", "/time/end=0.08"}, dir);
  CHECK(refused.status == 2);
  CHECK(refused.err.find("case.json: /contact/max_overlap: expected a number, got string \"deep\"") !=
        std::string::npos);
  CHECK(read_json(dir / "out" / "case.json")["time"]["end"] == 0.06);
}

TEST_CASE("run: the walls' forces on a bed at rest carry its weight (the momentum balance's wall terms)") {
  const fs::path dir = scratch("run_wall_forces");
  const fs::path case_file = tiny_case(dir, 0.01);
  const Cli r = cli({"run", case_file.string(), "--out", "out", "--threads", "1", "--set",
                     "/particles/initial/file=gen.h5", "--set", R"(/particles/initial/generate={"method": "lattice"})"},
                    dir);
  INFO(r.err);
  REQUIRE(r.status == 0);
  const h5::File f = h5::File::open(dir / "out" / "results.h5");
  const auto floor = f.open_dataset("series/floor_force").read<double>();  // rows x 3
  const auto side = f.open_dataset("series/side_wall_force").read<double>();
  REQUIRE(floor.size() == side.size());
  REQUIRE(floor.size() >= 6);
  const double weight = 320 * 2500.0 * (std::numbers::pi / 6.0) * std::pow(5.3e-3, 3) * 9.81;  // M g [N]
  const std::size_t last = floor.size() - 3;                                                   // z of the last sample
  CHECK(floor[last + 2] + side[last + 2] == Approx(weight).epsilon(0.005));
  CHECK(floor[last + 2] > 0.9 * weight);  // the floor carries most of it, the walls the rest by friction
  CHECK(std::fabs(floor[last] + side[last]) <
        0.005 * weight);  // no net horizontal force: the walls balance the floor's friction
  CHECK(std::fabs(floor[last + 1] + side[last + 1]) < 0.005 * weight);
}

TEST_CASE("run: a particle that leaves a closed column through a wall stops the run, naming it") {
  const fs::path dir = scratch("run_through_wall");
  const fs::path case_file = tiny_case(dir);
  // Contacts far too soft, and the overlap monitor switched off: the bed sinks through the floor.
  const Cli r = cli({"run", case_file.string(), "--out", "out", "--threads", "1", "--set",
                     "/contact/normal_stiffness=5", "--set", "/contact/max_overlap=1", "--set", "/time/end=0.5"},
                    dir);
  INFO(r.err);
  CHECK(r.status == 1);
  CHECK(r.err.find("particle(s) left the closed column through a wall (particle ") != std::string::npos);
  CHECK(read_json(dir / "out" / "summary.json")["status"] == "failed");
}

TEST_CASE("run: a pressure solve too loose to keep the gas mass balance stops the run before the CFL guard") {
  const fs::path dir = scratch("run_mass_balance");
  const fs::path case_file = tiny_case(dir, 0.01);
  const std::string fluid = R"(/fluid={"inlet": {"u_mf": 1, "u_over_umf": 2, "ramp_time": 0.001}, "cells": [4, 4, 20],
                                       "pressure": {"tolerance": 0.1}})";
  const Cli loose = cli({"run", case_file.string(), "--out", "loose", "--threads", "1", "--set", fluid}, dir);
  INFO(loose.err);
  CHECK(loose.status == 1);
  CHECK(loose.err.find("the gas mass balance is off by") != std::string::npos);
  CHECK(loose.err.find("tighten /fluid/pressure/tolerance (now 0.1)") != std::string::npos);
  CHECK(loose.err.find("CFL") == std::string::npos);
  // The default tolerance keeps it at round-off: the same case runs.
  std::string tight = fluid;
  tight.replace(tight.find("0.1}}"), 3, "1e-8");
  const Cli ok = cli({"run", case_file.string(), "--out", "tight", "--threads", "1", "--set", tight}, dir);
  INFO(ok.err);
  CHECK(ok.status == 0);
}
