// The fast verification cases through the full coupled driver (run::run_case with the standard
// coupling stages): gas at rest, uniform flow through an empty column, the terminal velocity of
// one sphere, the Ergun pressure drop of a fixed bed, a small fluidised bed carrying its weight.
// Each case writes its measured and expected quantity into summary.json; the tolerances live in
// the case files (cases/verification) or, for the cases made here, next to them.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "common/errors.hpp"
#include "common/log.hpp"
#include "coupled_cases.hpp"
#include "io/hdf5.hpp"

using namespace fluidbed;
using namespace fluidbed::test;
namespace fs = std::filesystem;

TEST_CASE("verification: gas at rest over a frozen irregular bed stays at rest, exactly") {
  log::init("warn");
  const Json s = run_coupled(verification_case("rest"), scratch("rest"));
  REQUIRE(s["status"] == "finished");
  CHECK(s["verification"]["passed"] == true);
  CHECK(s["rest_max_velocity_m_s"] == 0.0);
  CHECK(s["rest_max_pressure_error_pa"] == 0.0);
  CHECK(s["mean_pressure_drop_pa"] == 0.0);
  // The particles feel buoyancy only: rho_f V_p g per particle, upward.
  const double Vp = std::numbers::pi / 6.0 * std::pow(5.3e-3, 3);
  CHECK(s["hydrodynamic_totals_n"]["pressure"][2].get<double>() == Approx(60 * 1.2 * Vp * 9.81).epsilon(1e-12));
  CHECK(s["hydrodynamic_totals_n"]["drag"][2] == 0.0);
}

TEST_CASE("verification: an empty column keeps a uniform inlet flow uniform (paper grid, ramp then steady)") {
  log::init("warn");
  const Json s = run_coupled(verification_case("uniform_flow"), scratch("uniform"));
  REQUIRE(s["status"] == "finished");
  INFO(s.dump(1));
  CHECK(s["particle_count"] == 0);
  CHECK(s["verification"]["passed"] == true);
  CHECK(s["uniform_flow_max_relative_velocity_error"].get<double>() <= 1e-10);
  CHECK(s["uniform_flow_max_pressure_error_pa"].get<double>() <= 1e-6);
  CHECK(std::abs(s["mean_pressure_drop_pa"].get<double>()) < 1e-6);
  CHECK(s["bed_weight_pressure_pa"] == 0.0);
}

namespace {

// Terminal velocity of a sphere by Hoelzer-Sommerfeld for Phi = 1, C_D = 24/Re + 3/sqrt(Re) + 0.42
// (8/Re + 16/Re collapse to 24/Re; docs/closures.md section 1), with the weight less buoyancy:
// 1/2 C_D rho (pi/4) d^2 w^2 = (rho_p - rho) (pi/6) d^3 g. Written here, independently of the plugin.
double hoelzer_sommerfeld_terminal_velocity(double d, double rho_p, double rho, double mu, double g) {
  const double net = (rho_p - rho) * std::numbers::pi / 6.0 * d * d * d * g;
  auto force = [&](double w) {
    const double re = rho * d * w / mu;
    return 0.5 * (24.0 / re + 3.0 / std::sqrt(re) + 0.42) * rho * std::numbers::pi / 4.0 * d * d * w * w;
  };
  double lo = 0.0, hi = 100.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (force(mid) < net ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST_CASE("verification: one sphere settles at the terminal velocity of its drag law") {
  log::init("warn");
  // The case runs 2.5 s; 1.6 s (2.3 relaxation times of 0.70 s) leaves 0.2 % of the initial 2 %
  // offset, well inside the 1 % tolerance.
  const Json s = run_coupled(verification_case("terminal_velocity"), scratch("terminal"), {"/time/end=1.6"});
  REQUIRE(s["status"] == "finished");
  INFO(s.dump(1));
  const double expected = s["terminal_velocity_expected_m_s"].get<double>();
  // The coupling's reference (the plugin's drag law solved for the force balance) equals an
  // independent evaluation of the same law.
  CHECK(expected == Approx(hoelzer_sommerfeld_terminal_velocity(5.3e-3, 1442.0, 1.2, 1.568e-5, 9.81)).epsilon(1e-9));
  CHECK(expected == Approx(13.377).epsilon(1e-4));
  CHECK(s["verification"]["passed"] == true);
  CHECK(s["terminal_velocity_m_s"].get<double>() == Approx(expected).epsilon(0.01));
  // The sphere did settle: it falls against the 0.98 U_t upflow at about 0.02 U_t.
  CHECK(s["terminal_velocity_particle_velocity_m_s"].get<double>() < -0.2);
  // Its own disturbance of the gas is small on these coarse cells.
  CHECK(std::abs(s["terminal_velocity_slip_at_particle_m_s"].get<double>() / s["terminal_velocity_m_s"].get<double>() -
                 1.0) < 1e-3);
}

TEST_CASE("verification: a fixed jittered lattice bed with gidaspow drag gives the Ergun pressure drop") {
  log::init("warn");
  const fs::path dir = scratch("ergun");
  std::size_t count = 0;
  write_lattice_bed(dir / "bed.h5", 0.09, &count);  // 12,000 spheres of 3 mm, eps about 0.48
  const Json c = {
      {"description", "fixed bed, gidaspow (tests/coupled_runs)"},
      {"domain", {{"size", {0.06, 0.06, 0.24}}}},
      {"time", {{"end", 0.12}}},
      {"particles",
       {{"count", count},
        {"shape", "sphere"},
        {"diameter", 3e-3},
        {"density", 1442.0},
        {"frozen", true},
        {"initial", {{"file", "bed.h5"}}}}},
      {"fluid", {{"cells", {4, 4, 16}}, {"inlet", {{"u_mf", 1.0}, {"u_over_umf", 1.0}, {"ramp_time", 0.02}}}}},
      {"hydrodynamics", {{"drag", {{"model", "gidaspow"}}}}},
      {"output", {{"snapshot_interval", 0.06}, {"series_interval", 0.01}, {"checkpoint_interval", 0.06}}},
      // rows 1 to 4 of the 6 inside the bed (centres 22.5 to 67.5 mm); 3 % as for the settled bed
      {"verification", {{"measure", "ergun"}, {"zone", {0.02, 0.07}}, {"tolerance", 0.03}}}};
  write_file_atomically(dir / "ergun.json", c.dump(2));
  for (double u : {0.3, 1.5}) {
    const Json s = run_coupled(dir / "ergun.json", dir / ("out_" + std::to_string(u)),
                               {"/fluid/inlet/u_over_umf=" + std::to_string(u)});
    INFO(s.dump(1));
    REQUIRE(s["status"] == "finished");
    CHECK(s["verification"]["passed"] == true);
    CHECK(s["ergun_superficial_velocity_m_s"].get<double>() == Approx(u).epsilon(1e-12));
    CHECK(s["ergun_zone_fluid_fraction"].get<double>() == Approx(1.0 - std::numbers::pi / 6.0).epsilon(0.02));
    CHECK(s["ergun_ratio"].get<double>() == Approx(1.0).epsilon(0.03));
    // Newton's-third-law leak of the implicit drag (docs/numerics.md 1.3): leak = lag + transfer.
    // lag = sum beta_p (u^n - u^{n+1})(x_p) vanishes in a steady fixed bed. transfer = sum_p beta_p
    // I(w)(x_p) - sum_c V K_c w_c: the particles weight the gas velocity by their own beta, the gas
    // gets the cell sum of beta times the cell-mean velocity. In a row of uniform voidage the two
    // agree; in the top row of the bed the interpolated w falls linearly from U/eps_b (bed) to
    // U/eps_s on the surface face (eps_s = (eps_b + 1)/2), so a particle's w differs from the cell
    // mean by at most delta = (w_lo - w_hi)/(w_lo + w_hi) of it, and beta falls towards the surface
    // too (higher interpolated eps), so the covariance is positive. The top row, one of n_rows rows
    // of equal count with the smallest beta, carries at most 1/n_rows of the drag. Bound:
    // 0 < leak_z <= drag_z delta / n_rows (0.035 drag here; measured 2e-3 to 3e-3).
    const double drag = s["hydrodynamic_totals_n"]["drag"][2].get<double>();
    const double leak = s["drag_leak_n"][2].get<double>();
    const double lag = s["drag_leak_lag_n"][2].get<double>(), transfer = s["drag_leak_transfer_n"][2].get<double>();
    CHECK(std::abs(leak - (lag + transfer)) <= 1e-12 * drag);
    CHECK(std::abs(lag) <= 1e-9 * drag);
    const double eps_b = s["ergun_zone_fluid_fraction"].get<double>(), eps_s = 0.5 * (eps_b + 1.0);
    const double delta = (1.0 / eps_b - 1.0 / eps_s) / (1.0 / eps_b + 1.0 / eps_s);
    const double rows = 0.09 / 0.015;
    CHECK(leak > 0.0);
    CHECK(leak <= drag * delta / rows);
    for (int a = 0; a < 2; ++a)
      CHECK(std::abs(s["drag_leak_n"][a].get<double>()) <= 1e-4 * drag);  // no mean sideways flow
  }
}

namespace {

//! Mean over the samples of the last half of the run of series `name` (component `a` of a vector).
double series_mean(h5::File& f, const std::string& name, int a = -1) {
  const auto t = f.read_dataset<double>("series/time");
  const auto v = f.read_dataset<double>("series/" + name);
  const std::size_t width = v.size() / t.size();
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > 0.5 * t.back()) sum += v[i * width + (a < 0 ? 0 : a)], ++count;
  return sum / count;
}

}  // namespace

TEST_CASE("verification: the pressure drop of a small bed is the fluid force on its particles") {
  // Mixture momentum (docs/numerics.md 3): the gas takes from the pressure drop what it gives the
  // particles as drag, and the particles get the rest as the pressure force, so
  //   dp A = sum (F_drag + F_pressure - buoyancy) - leak
  // (leak: the drag the gas does not see, docs/numerics.md 1.3), with dp from the plenum below the inlet
  // to the outlet. At 2 x 1.58 m/s this loose bed of 1215 AR-1 spheres (eps 0.52 in a column 11
  // diameters wide) is below its own U_mf (about 3.3 m/s): it stays packed, the floor carries the
  // rest of its weight, and every term is steady.
  log::init("warn");
  const fs::path dir = scratch("packed_small");
  const fs::path case_file = small_bed_case(dir, 1215, 0.4);
  const Json s = run_coupled(case_file, dir / "out");
  INFO(s.dump(1));
  REQUIRE(s["status"] == "finished");
  const double mass = 1215 * 1442.0 * std::numbers::pi / 6.0 * std::pow(5.3e-3, 3), area = 0.06 * 0.06;
  const double weight = mass * 9.81 / area;
  CHECK_FALSE(s.contains("bed_weight_expected_pa"));  // not a verification case
  CHECK(s["bed_weight_pressure_pa"].get<double>() == Approx(weight).epsilon(1e-12));
  h5::File f = h5::File::open(dir / "out" / "results.h5");
  const double dp = series_mean(f, "pressure_drop");
  const double buoyancy = 1.2 * mass / 1442.0 * 9.81;
  const double fluid = series_mean(f, "drag_force", 2) + series_mean(f, "pressure_force", 2) - buoyancy;
  const double leak = series_mean(f, "drag_leak", 2);
  INFO("dp " << dp << " Pa, (fluid force - leak)/A " << (fluid - leak) / area << " Pa, weight " << weight << " Pa");
  CHECK(dp * area == Approx(fluid - leak).epsilon(0.005));
  // Packed: the gas carries 0.85 to 0.95 of the weight (0.91 measured), the particles are at rest.
  CHECK(fluid / (mass * 9.81) > 0.85);
  CHECK(fluid / (mass * 9.81) < 0.95);
  CHECK(s["kinetic_energy_j"].get<double>() < 1e-4);
  // Without the plenum term rho U (U/eps_0 - U) (about 9 Pa here) the inlet plane reads low.
  CHECK(series_mean(f, "pressure_drop_inlet_plane") < dp - 5.0);
  CHECK(s["particles_outside"] == 0);
}
