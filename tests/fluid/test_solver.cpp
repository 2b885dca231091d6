// Verification of the gas solver against analytic results (docs/numerics.md §1, §9; docs/design.md §6 rung 3).
// Each check states its reference value and tolerance. "Round-off" checks run the PCG to a
// relative residual of 1e-13 and allow 1e-10 relative on velocities and 1e-9 on pressures: the
// PCG may accept a warm start without iterating, so tolerance-level errors persist over steps
// (bounded by the PCG tolerance, docs/fluid.md).
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "common/errors.hpp"
#include "fluid/solver.hpp"

using namespace fluidbed;
using fluid::Exchange;
using fluid::FluidConfig;
using fluid::Grid;
using fluid::Solver;

namespace {

FluidConfig column(double U0, double ramp_time) {
  FluidConfig c;  // the paper's column: 0.15 x 0.15 x 1.05 m, 10 x 10 x 70 cells, air
  c.u_mf = U0;
  c.u_over_umf = 1.0;
  c.ramp_time = ramp_time;
  return c;
}

//! A fixed bed at solver level: eps and K uniform in the lowest `rows` cell rows, empty above;
//! particles at rest (S = 0).
Exchange fixed_bed(const Grid& g, int rows, double eps, double K) {
  Exchange ex;
  ex.reset(g.cells(), false, false);
  for (int k = 0; k < std::min(rows, g.nz()); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        ex.eps[g.cell(i, j, k)] = eps;
        ex.K[g.cell(i, j, k)] = K;
      }
  return ex;
}

double max_abs(const std::vector<double>& a) {
  double m = 0.0;
  for (double x : a) m = std::max(m, std::abs(x));
  return m;
}

//! Mean p' of cell row k.
double row_pressure(const Solver& s, int k) {
  const Grid& g = s.grid();
  double sum = 0.0;
  for (int j = 0; j < g.ny(); ++j)
    for (int i = 0; i < g.nx(); ++i) sum += s.pressure()[g.cell(i, j, k)];
  return sum / (g.nx() * g.ny());
}

void run(Solver& s, double dt, int steps, double& t) {
  for (int n = 0; n < steps; ++n, t += dt) s.step(dt, t);
}

}  // namespace

TEST_CASE("An empty column keeps a uniform inlet flow uniform, and the ramp gives p' = rho a (Lz - z)",
          "[fluid][verification]") {
  // Free-slip walls, no particles: uniform plug flow is an exact solution. During the linear
  // ramp (acceleration a = U0/ramp) the momentum balance rho a = -dp'/dz gives a linear p'
  // that vanishes at the outlet; after the ramp p' = 0.
  FluidConfig c = column(2.5, 0.02);
  c.pressure_tolerance = 1e-13;
  Solver s(c);
  const Grid& g = s.grid();
  const double dt = 1e-4;
  double t = 0.0;
  run(s, dt, 100, t);  // t = 0.01 s, mid-ramp
  const double a = 2.5 / 0.02;
  for (int k : {0, 10, 69}) {
    const double z = (k + 0.5) * g.dz();
    // Reference rho a (Lz - z); tolerance 1e-9 relative (round-off).
    CHECK(row_pressure(s, k) == Approx(1.2 * a * (1.05 - z)).epsilon(1e-9));
  }
  for (double w : s.w()) CHECK(w == Approx(1.25).epsilon(1e-10));  // U(t) = a t, round-off
  CHECK(max_abs(s.u()) < 1e-12);
  CHECK(max_abs(s.v()) < 1e-12);
  run(s, dt, 200, t);  // t = 0.03 s, ramp over
  for (double w : s.w()) CHECK(w == Approx(2.5).epsilon(1e-10));
  CHECK(max_abs(s.u()) < 1e-12);
  CHECK(max_abs(s.v()) < 1e-12);
  CHECK(max_abs(s.pressure()) < 1e-7);  // reference 0 Pa; round-off of the 156 Pa of the ramp
  CHECK(s.diagnostics().pressure_drop == Approx(0.0).margin(1e-7));
  CHECK(s.diagnostics().mass_balance_error == Approx(0.0).margin(1e-12 * 2.5 * 0.0225));
}

TEST_CASE("Fluid at rest stays at rest to round-off over a static bed (hydrostatics removed)",
          "[fluid][verification]") {
  // Zero inlet, a non-uniform static eps and K field with particles at rest (S = 0): on the MAC
  // grid with p' = p - rho_f g.x nothing drives a flow, so u = 0 and p' = 0 exactly.
  FluidConfig c = column(0.0, 0.0);
  Solver s(c);
  const Grid& g = s.grid();
  Exchange ex = fixed_bed(g, 25, 0.42, 2.0e3);
  for (std::size_t cidx = 0; cidx < g.cells(); ++cidx) ex.eps[cidx] *= (cidx % 7 == 0) ? 0.9 : 1.0;  // irregular
  s.set_exchange(ex);
  double t = 0.0;
  run(s, 1e-4, 50, t);
  CHECK(max_abs(s.u()) == 0.0);
  CHECK(max_abs(s.v()) == 0.0);
  CHECK(max_abs(s.w()) == 0.0);
  CHECK(max_abs(s.pressure()) == 0.0);
  CHECK(s.diagnostics().pcg_iterations == 0);
}

TEST_CASE("A fixed bed filling the column gives -dp'/dz = K U / eps^2 exactly", "[fluid][verification]") {
  // Model A, steady, uniform: rho eps (u.grad)u = 0 and the momentum balance (7) reads
  //   -eps dp'/dz = K w,  w = U/eps (interstitial)   =>   -dp'/dz = K U / eps^2.
  // Between the centre of the bottom cell row (z = dz/2) and the outlet (z = Lz, p' = 0):
  //   Delta p = K U / eps^2 (Lz - dz/2).
  FluidConfig c = column(1.0, 0.0);
  c.pressure_tolerance = 1e-13;
  Solver s(c);
  const Grid& g = s.grid();
  const double eps = 0.4, K = 2.2e3, U = 1.0;
  s.set_exchange(fixed_bed(g, g.nz(), eps, K));
  double t = 0.0;
  run(s, 1e-4, 20, t);
  const double expected = K * U / (eps * eps) * (1.05 - 0.5 * g.dz());
  CHECK(s.diagnostics().pressure_drop == Approx(expected).epsilon(1e-9));  // round-off
  for (int k = 0; k <= g.nz(); ++k) CHECK(s.w()[g.zface(4, 5, k)] == Approx(U / eps).epsilon(1e-10));
  // The momentum control volumes of the z-faces cover (dz/2, Lz]: the exchange force on the gas is
  // -K w times that volume (the bottom half cell acts on the inlet face, which has no equation).
  CHECK(s.diagnostics().exchange_force.z == Approx(-K * (U / eps) * 0.0225 * (1.05 - 0.5 * g.dz())).epsilon(1e-10));
}

TEST_CASE("A fixed bed with the Ergun coefficient gives the Ergun pressure drop", "[fluid][verification]") {
  // docs/closures.md §10: with eps < 0.8 the Gidaspow/Ergun cell coefficient is
  //   K = beta_cell = 150 eps_s^2 mu / (eps d^2) + 1.75 eps_s rho |w| / d,   w interstitial slip,
  // and model A then gives the Ergun pressure gradient
  //   -dp/dz = 150 mu U eps_s^2 / (eps^3 d^2) + 1.75 rho U^2 eps_s / (eps^3 d),   U = eps |w|.
  // The test evaluates K from the solver's own interstitial velocity each step, as the coupling
  // does, for an AR-1 bed (d = 5.3 mm) of eps = 0.4 and 0.30 m height at U = 1 m/s < U_mf.
  FluidConfig c = column(1.0, 0.0);
  c.pressure_tolerance = 1e-13;
  Solver s(c);
  const Grid& g = s.grid();
  const double d = 5.3e-3, eps = 0.4, es = 1.0 - eps, mu = c.viscosity, rho = c.density, U = 1.0;
  const int rows = 20;  // 0.30 m
  Exchange ex = fixed_bed(g, rows, eps, 0.0);
  double t = 0.0;
  for (int n = 0; n < 40; ++n, t += 1e-4) {
    for (int k = 0; k < rows; ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) {
          const std::size_t cell = g.cell(i, j, k);
          const double w = 0.5 * (s.w()[g.zface(i, j, k)] + s.w()[g.zface(i, j, k + 1)]);
          const double slip = n == 0 ? U / eps : std::abs(w);
          ex.K[cell] = 150.0 * es * es * mu / (eps * d * d) + 1.75 * es * rho * slip / d;
        }
    s.set_exchange(ex);
    s.step(1e-4, t);
  }
  const double ergun =
      150.0 * mu * U * es * es / (eps * eps * eps * d * d) + 1.75 * rho * U * U * es / (eps * eps * eps * d);
  // Inside the bed (rows 2..17, away from the inlet and the bed surface) the gradient is uniform.
  for (int k = 2; k < 17; ++k) {
    const double grad = (row_pressure(s, k) - row_pressure(s, k + 1)) / g.dz();
    CHECK(grad == Approx(ergun).epsilon(1e-9));  // reference Ergun (about 4186 Pa/m), round-off
  }
  // Bed total, inlet row centre to outlet: 19.5 cell heights of bed plus the surface face (half
  // the bed's K at eps_f = 0.7) and the free-board acceleration of the gas leaving the bed. Its
  // departure from Ergun x 19.5 dz is a discretisation effect of the one surface face, so it is
  // bounded by that face's share: |Delta p - ergun 19.5 dz| < ergun dz.
  const double dp = s.diagnostics().pressure_drop;
  CHECK(std::abs(dp - ergun * 19.5 * g.dz()) < ergun * g.dz());
}

TEST_CASE("Mass is conserved every step while the void fraction changes", "[fluid][verification]") {
  // A bed whose void fraction changes each step (a Gaussian bubble, eps up to 0.9, rising at 2 m/s
  // through a bed of 0.45): the discrete continuity (eps^{n+1} - eps^n)/dt + D(eps_f u^{n+1}) = 0
  // must hold in every cell, and inflow - outflow = d/dt(gas volume), to the PCG tolerance.
  FluidConfig c = column(2.0, 0.0);
  Solver s(c);
  const Grid& g = s.grid();
  double t = 0.0;
  const double dt = 1e-4;
  for (int n = 0; n < 60; ++n, t += dt) {
    Exchange ex = fixed_bed(g, 30, 0.45, 1.5e3);
    const double zb = 0.05 + 2.0 * t;  // bubble centre rises at 2 m/s
    for (int k = 0; k < 30; ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) {
          const Vec3 x = g.cell_centre(i, j, k);
          const double r2 = (x.x - 0.075) * (x.x - 0.075) + (x.y - 0.075) * (x.y - 0.075) + (x.z - zb) * (x.z - zb);
          const double bubble = std::exp(-r2 / (0.03 * 0.03));
          ex.eps[g.cell(i, j, k)] = 0.45 + 0.45 * bubble;
          ex.K[g.cell(i, j, k)] = 1.5e3 * (1.0 - bubble);
        }
    s.set_exchange(ex);
    s.step(dt, t);
    const auto& d = s.diagnostics();
    // Reference 0; tolerance: the PCG stops when the 2-norm of the continuity residual is below
    // 1e-8 of the 2-norm of the per-cell flux scale (sum |F|/h + |d eps/dt|); the residual
    // recomputed from the corrected face fluxes must meet the same bound.
    CHECK(d.max_continuity_residual <= c.pressure_tolerance * d.flux_scale);
    CHECK(std::abs(d.mass_balance_error) <=
          c.pressure_tolerance * d.flux_scale * g.cell_volume() * std::sqrt(double(g.cells())));
    CHECK(d.pcg_residual <= c.pressure_tolerance);
  }
}

TEST_CASE("The solids-continuity source gives div(eps_f u) = -div((1-eps) u_s) in every cell",
          "[fluid][verification]") {
  // docs/numerics.md §1.2 step 3, option "a" of CFDEM: d(eps)/dt = div((1-eps) u_s) with the solids
  // volume flux J = (1-eps) u_s at cell centres, face values the mean of two cells and none
  // through the boundary. A slab of rising particles (J_z = 0.02 m/s in rows 5..14) gives sources
  // of -+J/(2 dz) at its lower and upper two rows; the gas flux must balance them.
  FluidConfig c = column(1.5, 0.0);
  c.eps_time_derivative = fluid::EpsTimeDerivative::solids_continuity;
  c.pressure_tolerance = 1e-12;
  Solver s(c);
  const Grid& g = s.grid();
  Exchange ex = fixed_bed(g, 20, 0.45, 1.5e3);
  CHECK_THROWS_AS(s.set_exchange(ex), std::invalid_argument);  // the option needs the solids flux
  ex.solids_flux.assign(g.cells(), Vec3{});
  for (int k = 5; k < 15; ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) ex.solids_flux[g.cell(i, j, k)] = {0.0, 0.0, 0.02};
  s.set_exchange(ex);
  double t = 0.0;
  run(s, 1e-4, 10, t);
  double worst = 0.0;
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        auto Jz = [&](int kk) { return (kk < 0 || kk >= g.nz()) ? 0.0 : ex.solids_flux[g.cell(i, j, kk)].z; };
        const double div_J =
            ((k < g.nz() - 1 ? 0.5 * (Jz(k) + Jz(k + 1)) : 0.0) - (k > 0 ? 0.5 * (Jz(k - 1) + Jz(k)) : 0.0)) / g.dz();
        const auto& F = s.face_flux(2);
        const double div_F = (F[g.zface(i, j, k + 1)] - F[g.zface(i, j, k)]) / g.dz() +
                             (s.face_flux(0)[g.xface(i + 1, j, k)] - s.face_flux(0)[g.xface(i, j, k)]) / g.dx() +
                             (s.face_flux(1)[g.yface(i, j + 1, k)] - s.face_flux(1)[g.yface(i, j, k)]) / g.dy();
        worst = std::max(worst, std::abs(div_F + div_J));
      }
  // Reference 0; tolerance: the PCG residual bound (1e-12 of the flux scale) per cell.
  CHECK(worst <= 1e-12 * s.diagnostics().flux_scale);
  // The sources sum to zero: as much gas leaves as enters, eps does not change.
  CHECK(s.diagnostics().outflow == Approx(s.diagnostics().inflow).epsilon(1e-10));
}

TEST_CASE("PCG needs few iterations in a bubbling-bed-like state", "[fluid][pressure]") {
  // A bed of eps = 0.42, K = 2.2e3 in the lowest 0.3 m with two rising Gaussian bubbles (eps up to
  // 0.95): the coefficient eps_f^2/A_f varies both with height and across the bed.
  FluidConfig c = column(2.5, 0.05);
  Solver s(c);
  const Grid& g = s.grid();
  double t = 0.0;
  int first = 0, max_later = 0, total_later = 0;
  const int steps = 200;
  for (int n = 0; n < steps; ++n, t += 1e-4) {
    Exchange ex = fixed_bed(g, 20, 0.42, 2.2e3);
    for (int k = 0; k < 20; ++k)
      for (int j = 0; j < g.ny(); ++j)
        for (int i = 0; i < g.nx(); ++i) {
          const Vec3 x = g.cell_centre(i, j, k);
          auto bubble = [&](double x0, double y0, double z0) {
            const double r2 = (x.x - x0) * (x.x - x0) + (x.y - y0) * (x.y - y0) + (x.z - z0) * (x.z - z0);
            return std::exp(-r2 / (0.025 * 0.025));
          };
          const double b = std::min(1.0, bubble(0.05, 0.05, 0.08 + 1.0 * t) + bubble(0.1, 0.09, 0.2 + 1.0 * t));
          ex.eps[g.cell(i, j, k)] = 0.42 + 0.53 * b;
          ex.K[g.cell(i, j, k)] = 2.2e3 * (1.0 - b);
        }
    s.set_exchange(ex);
    s.step(1e-4, t);
    const int it = s.diagnostics().pcg_iterations;
    if (n == 0)
      first = it;
    else
      max_later = std::max(max_later, it), total_later += it;
  }
  const double mean_later = double(total_later) / (steps - 1);
  // docs/numerics.md §1.5 expects 5-10 iterations to 1e-8 from a cold start and 2-4 warm-started.
  // Measured (docs/fluid.md): first 14, mean 5.0, max 13 during the inlet ramp. Bounds with margin:
  INFO("first step " << first << ", later steps mean " << mean_later << ", max " << max_later << " iterations");
  CHECK(first <= 20);
  CHECK(mean_later <= 8.0);
  CHECK(max_later <= 16);
}

TEST_CASE("The CFL guard fires with the face, the velocity and the limit", "[fluid][guard]") {
  FluidConfig c = column(100.0, 0.0);  // w dt/dz = 100 * 1e-4 / 0.015 = 0.67 > 0.5
  Solver s(c);
  try {
    s.step(1e-4, 0.0);
    FAIL("no RunError");
  } catch (const RunError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("CFL number 0.6667 exceeds /fluid/max_cfl = 0.5") != std::string::npos);
    CHECK(m.find("z-face (") != std::string::npos);
    CHECK(m.find("w = 100 m/s") != std::string::npos);
    CHECK(m.find('\n') == std::string::npos);
  }
  // Below the limit it runs.
  FluidConfig ok = column(70.0, 0.0);
  Solver s2(ok);
  CHECK_NOTHROW(s2.step(1e-4, 0.0));
}

TEST_CASE("Bad exchange fields are refused with the cell named", "[fluid][guard]") {
  Solver s(column(1.0, 0.0));
  const Grid& g = s.grid();
  Exchange ex = fixed_bed(g, 5, 0.4, 1e3);
  ex.K[g.cell(2, 3, 4)] = std::nan("");
  try {
    s.set_exchange(ex);
    FAIL("no RunError");
  } catch (const RunError& e) {
    CHECK(std::string(e.what()).find("cell (2, 3, 4)") != std::string::npos);
  }
  ex = fixed_bed(g, 5, 0.4, 1e3);
  ex.eps[7] = 0.0;
  CHECK_THROWS_AS(s.set_exchange(ex), RunError);
  ex.eps.resize(10);
  CHECK_THROWS_AS(s.set_exchange(ex), std::invalid_argument);
}

TEST_CASE("Export and import of the state resume bit-identically, and threads do not change the bits",
          "[fluid][state]") {
  FluidConfig c = column(2.5, 0.01);
  c.walls = fluid::Walls::no_slip;
  auto drive = [&](Solver& s, int n0, int n1) {
    const Grid& g = s.grid();
    for (int n = n0; n < n1; ++n) {
      Exchange ex = fixed_bed(g, 20, 0.45, 1.8e3);
      for (int k = 0; k < 20; ++k) ex.S[g.cell(n % 10, 3, k)] = {5.0, -2.0, 300.0};  // moving particles
      ex.eps[g.cell(4, 4, 2 + n % 5)] = 0.8;
      s.set_exchange(ex);
      s.step(1e-4, n * 1e-4);
    }
  };
  Solver a(c);
  drive(a, 0, 20);
  const fluid::FluidState mid = a.export_state();
  drive(a, 20, 40);
  Solver b(c);
  b.import_state(mid);
  drive(b, 20, 40);
  CHECK(a.u() == b.u());
  CHECK(a.v() == b.v());
  CHECK(a.w() == b.w());
  CHECK(a.pressure() == b.pressure());

  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  Solver one(c);
  drive(one, 0, 40);
  omp_set_num_threads(2);
  Solver two(c);
  drive(two, 0, 40);
  omp_set_num_threads(saved);
  CHECK(one.w() == two.w());
  CHECK(one.pressure() == two.pressure());
  CHECK(one.w() == a.w());

  // A state for another grid is refused.
  FluidConfig other = c;
  other.cells = {10, 10, 60};
  Solver wrong(other);
  CHECK_THROWS_AS(wrong.import_state(mid), InputError);
}
