// Time-averaged fields (/output/averaging): the running means of results.h5 /averages against means
// computed here from the snapshots at the same times, and a crash followed by --resume continuing
// them bit for bit.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "../same_results.hpp"
#include "common/errors.hpp"
#include "common/log.hpp"
#include "coupled_cases.hpp"
#include "coupling/stages.hpp"
#include "io/hdf5.hpp"
#include "registry/registry.hpp"

using namespace fluidbed;
using namespace fluidbed::test;
namespace fs = std::filesystem;

namespace {

// Snapshots every 2 ms, averages sampled every 2 ms from t = 10 ms: every sample is a snapshot.
const std::vector<std::string> averaging = {"/output/snapshot_interval=0.002",
                                            "/output/averaging={\"start\": 0.01, \"interval\": 0.002}"};

bool close(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::fabs(a - b) <= 1e-12 * std::max({std::fabs(a), std::fabs(b), 1e-3});
}

}  // namespace

TEST_CASE("averaging: the running means equal means of the snapshots at the sample times") {
  log::init("warn");
  const fs::path dir = scratch("averaging_means");
  const fs::path case_file = small_bed_case(dir, 243, 0.03);
  const Json summary = run_coupled(case_file, dir / "out", averaging);
  REQUIRE(summary["status"] == "finished");
  CHECK(summary["averaging"]["samples"] == 11);  // 0.010, 0.012, ..., 0.030
  CHECK(summary["averaging"]["first_sample_s"].get<double>() == Approx(0.01));

  h5::File f = h5::File::open(dir / "out" / "results.h5");
  const h5::Group fl = f.open_group("fluid"), av = f.open_group("averages"), p = f.open_group("particles");
  const auto cells = fl.ints_attribute("cells");
  const auto h = fl.doubles_attribute("cell_size");
  const int nx = static_cast<int>(cells[0]), ny = static_cast<int>(cells[1]), nz = static_cast<int>(cells[2]);
  const std::size_t nc = static_cast<std::size_t>(nx) * ny * nz;
  const auto times = fl.read_dataset<double>("time");
  REQUIRE(av.read_dataset<double>("time") == times);
  REQUIRE(p.read_dataset<double>("time") == times);
  const auto samples = av.read_dataset<std::int64_t>("samples");
  const auto eps = fl.read_dataset<double>("fluid_fraction"), u = fl.read_dataset<double>("velocity");
  const auto x = p.read_dataset<double>("position"), v = p.read_dataset<double>("velocity");
  const auto mean_eps = av.read_dataset<double>("fluid_fraction"), mean_u = av.read_dataset<double>("gas_velocity");
  const auto mean_v = av.read_dataset<double>("particle_velocity"), mean_flux = av.read_dataset<double>("solids_flux");
  const std::size_t n = static_cast<std::size_t>(p.int_attribute("count"));
  const double vp = M_PI / 6.0 * std::pow(5.3e-3, 3), vc = h[0] * h[1] * h[2];
  CHECK(av.double_attribute("start") == 0.01);
  CHECK(av.double_attribute("interval") == 0.002);

  // Sums over the snapshots from t = 10 ms on, in snapshot order; particles in id order (rows).
  std::vector<double> s_eps(nc, 0.0), s_u(3 * nc, 0.0), s_v(3 * nc, 0.0);
  std::vector<std::int64_t> count(nc, 0);
  std::int64_t taken = 0;
  std::size_t checked = 0;
  for (std::size_t t = 0; t < times.size(); ++t) {
    if (times[t] < 0.01 - 1e-12) {
      CHECK(samples[t] == 0);
      CHECK(std::isnan(mean_eps[t * nc]));
      continue;
    }
    ++taken;
    for (std::size_t c = 0; c < nc; ++c) {
      s_eps[c] += eps[t * nc + c];
      for (int a = 0; a < 3; ++a) s_u[3 * c + a] += u[3 * (t * nc + c) + a];
    }
    for (std::size_t k = 0; k < n; ++k) {
      const double* xp = &x[3 * (t * n + k)];
      const double fi = std::floor(xp[0] / h[0]), fj = std::floor(xp[1] / h[1]), fk = std::floor(xp[2] / h[2]);
      if (!(fi >= 0 && fj >= 0 && fk >= 0 && fi < nx && fj < ny && fk < nz)) continue;
      const std::size_t c = static_cast<std::size_t>(fi + nx * (fj + ny * fk));
      for (int a = 0; a < 3; ++a) s_v[3 * c + a] += v[3 * (t * n + k) + a];
      ++count[c];
    }
    REQUIRE(samples[t] == taken);
    const double inv = 1.0 / static_cast<double>(taken);
    for (std::size_t c = 0; c < nc; ++c) {
      INFO("t = " << times[t] << ", cell " << c);
      REQUIRE(close(mean_eps[t * nc + c], s_eps[c] * inv));
      for (int a = 0; a < 3; ++a) {
        const std::size_t at = 3 * (t * nc + c) + a;
        REQUIRE(close(mean_u[at], s_u[3 * c + a] * inv));
        REQUIRE(close(mean_flux[at], vp / vc * inv * s_v[3 * c + a]));
        REQUIRE(close(mean_v[at], count[c] > 0 ? s_v[3 * c + a] / static_cast<double>(count[c])
                                               : std::numeric_limits<double>::quiet_NaN()));
      }
      ++checked;
    }
  }
  CHECK(taken == 11);
  CHECK(checked == 11 * nc);
  // Some cells hold particles, some never did (the freeboard).
  CHECK(std::count_if(count.begin(), count.end(), [](std::int64_t k) { return k > 0; }) > 0);
  CHECK(std::count(count.begin(), count.end(), 0) > 0);
}

TEST_CASE("averaging: a crash after a checkpoint, then --resume, continues the means bit for bit") {
  log::init("warn");
  const fs::path dir = scratch("averaging_resume");
  const fs::path case_file = small_bed_case(dir, 243, 0.04);
  run_coupled(case_file, dir / "whole", averaging, 1, coupling_with_crash(-1));
  // Checkpoints every 0.02 s = 200 coupling steps; the crash comes 70 steps after the first.
  CHECK_THROWS_WITH(run_coupled(case_file, dir / "crashed", averaging, 1, coupling_with_crash(270)),
                    Catch::Contains("simulated crash"));
  const run::RunResult r = run::resume_run(dir / "crashed", std::nullopt, {"test"}, false, coupling_with_crash(-1));
  REQUIRE(r.summary["status"] == "finished");
  const auto compared = check_same_results(dir / "whole" / "results.h5", dir / "crashed" / "results.h5");
  for (const char* name : {"averages/fluid_fraction", "averages/gas_velocity", "averages/particle_velocity",
                           "averages/solids_flux", "averages/samples"})
    CHECK(std::find(compared.begin(), compared.end(), name) != compared.end());
  const Json sa = Json::parse(read_text_file(dir / "whole" / "summary.json"));
  CHECK(r.summary["averaging"] == sa["averaging"]);
  CHECK(sa["averaging"]["samples"] == 16);
}

TEST_CASE("averaging: start and interval must fall on fluid steps, a DEM-only case has none") {
  log::init("warn");
  const fs::path dir = scratch("averaging_input");
  const fs::path case_file = small_bed_case(dir, 81, 0.002);
  CHECK_THROWS_AS(run_coupled(case_file, dir / "a", {"/output/averaging={\"interval\": 0.00015}"}), InputError);
  CHECK_THROWS_WITH(run_coupled(case_file, dir / "b", {"/output/averaging={\"start\": 0.00005}"}),
                    Catch::Contains("/output/averaging/start"));
  CHECK_THROWS_WITH(
      run_coupled(case_file, dir / "c", {"/fluid=null", "/hydrodynamics/drag=null", "/output/averaging={}"}),
      Catch::Contains("no /fluid"));
}
