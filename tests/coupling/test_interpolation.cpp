// Interpolation of the MAC fields to particle centres (docs/numerics.md §3).
#include <catch2/catch.hpp>
#include <random>
#include <vector>

#include "coupling/interpolation.hpp"
#include "fluid/solver.hpp"

using namespace fluidbed;
using coupling::Interpolation;
using fluid::Grid;

namespace {

//! Values of f at the nodes of face lattice `axis` (or of the cells for axis < 0).
template <class F>
std::vector<double> sample(const Grid& g, int axis, F f) {
  const auto d = axis >= 0 ? g.face_counts(axis) : g.counts();
  std::vector<double> out(static_cast<std::size_t>(d[0]) * d[1] * d[2]);
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        Vec3 x{(i + 0.5) * g.dx(), (j + 0.5) * g.dy(), (k + 0.5) * g.dz()};
        if (axis >= 0) x[axis] -= 0.5 * g.spacing(axis);
        out[std::size_t(i) + std::size_t(d[0]) * (j + std::size_t(d[1]) * k)] = f(x);
      }
  return out;
}

const Grid kGrid({10, 10, 70}, {0.15, 0.15, 1.05});

auto lin(double a, Vec3 b) {
  return [=](const Vec3& x) { return a + dot(b, x); };
}

}  // namespace

TEST_CASE("Interpolation reproduces linear fields exactly", "[coupling][interpolation]") {
  const auto fu = lin(0.3, {1.0, -2.0, 0.5}), fv = lin(-0.1, {0.2, 3.0, -0.4}), fw = lin(2.0, {-1.5, 0.7, 1.1});
  const auto fe = lin(0.5, {0.8, 0.6, -0.2}), gx = lin(10.0, {5.0, -7.0, 3.0}), gy = lin(-4.0, {2.0, 1.0, 9.0}),
             gz = lin(-2000.0, {30.0, 40.0, 50.0});
  for (auto walls : {fluid::Walls::free_slip, fluid::Walls::no_slip}) {
    Interpolation in(kGrid, walls, 0.0);
    in.update(sample(kGrid, 0, fu), sample(kGrid, 1, fv), sample(kGrid, 2, fw), sample(kGrid, -1, fe),
              sample(kGrid, 0, gx), sample(kGrid, 1, gy), sample(kGrid, 2, gz));
    std::mt19937_64 rng(1);
    // Interior: every lattice has real nodes around the point (centre nodes from h/2 to L - h/2;
    // the pressure gradient's wall faces are replaced, so one more cell away from the walls).
    const double h = 0.015;
    std::uniform_real_distribution<double> x(h, 0.15 - h), z(h, 1.05 - h);
    for (int n = 0; n < 2000; ++n) {
      const Vec3 p{x(rng), x(rng), z(rng)};
      const auto s = in.at(p);
      // Reference: the linear function itself; tolerance 1e-12 relative (round-off).
      CHECK(s.velocity.x == Approx(fu(p)).epsilon(1e-12));
      CHECK(s.velocity.y == Approx(fv(p)).epsilon(1e-12));
      CHECK(s.velocity.z == Approx(fw(p)).epsilon(1e-12));
      CHECK(s.fluid_fraction == Approx(fe(p)).epsilon(1e-12));
      CHECK(s.pressure_gradient.x == Approx(gx(p)).epsilon(1e-12));
      CHECK(s.pressure_gradient.y == Approx(gy(p)).epsilon(1e-12));
      CHECK(s.pressure_gradient.z == Approx(gz(p)).epsilon(1e-12));
    }
    // The normal velocity is linear up to the walls (its own nodes are on them).
    for (double xw : {0.0, 0.002, 0.15})
      CHECK(in.at({xw, 0.07, 0.5}).velocity.x == Approx(fu({xw, 0.07, 0.5})).epsilon(1e-12));
  }
}

TEST_CASE("Near walls free-slip extrapolates, no-slip and the inlet give zero tangential velocity",
          "[coupling][interpolation]") {
  const std::vector<double> u(kGrid.faces(0), 1.0), v(kGrid.faces(1), 2.0), w(kGrid.faces(2), 3.0),
      eps(kGrid.cells(), 0.5), zero_x(kGrid.faces(0), 0.0), zero_y(kGrid.faces(1), 0.0), zero_z(kGrid.faces(2), 0.0);
  // Wall faces of the normal velocity are 0 in the solver; here the lattices are uniform, which
  // isolates the tangential ghost rule.
  Interpolation fs(kGrid, fluid::Walls::free_slip, 0.3), ns(kGrid, fluid::Walls::no_slip, 0.3);
  fs.update(u, v, w, eps, zero_x, zero_y, zero_z);
  ns.update(u, v, w, eps, zero_x, zero_y, zero_z);
  // w is tangential to the x- and y-walls.
  CHECK(fs.at({0.0, 0.07, 0.5}).velocity.z == Approx(3.0).epsilon(1e-15));
  CHECK(ns.at({0.0, 0.07, 0.5}).velocity.z == Approx(0.0).margin(1e-15));
  CHECK(ns.at({0.0025, 0.07, 0.5}).velocity.z == Approx(1.0).epsilon(1e-12));  // linear to the wall: x/(h/2) * 3
  // u is tangential to the inlet plane: zero there for both wall kinds.
  CHECK(fs.at({0.07, 0.07, 0.0}).velocity.x == Approx(0.0).margin(1e-15));
  CHECK(ns.at({0.07, 0.07, 0.0}).velocity.x == Approx(0.0).margin(1e-15));
  // Outlet: zero gradient.
  CHECK(fs.at({0.07, 0.07, 1.05}).velocity.x == Approx(1.0).epsilon(1e-15));
  // eps clamped to [eps_min, 1].
  Interpolation clamp(kGrid, fluid::Walls::free_slip, 0.6);
  clamp.update(u, v, w, eps, zero_x, zero_y, zero_z);
  CHECK(clamp.at({0.07, 0.07, 0.5}).fluid_fraction == 0.6);
  // Outside the domain: clamped onto it.
  CHECK(fs.at({-1.0, 0.07, 0.5}).velocity.z == fs.at({0.0, 0.07, 0.5}).velocity.z);
}

TEST_CASE("Interpolation from the solver sees uniform plug flow everywhere", "[coupling][interpolation]") {
  fluid::FluidConfig c;
  c.u_mf = 2.0;
  c.u_over_umf = 1.0;
  c.ramp_time = 0.0;
  fluid::Solver s(c);
  for (int n = 0; n < 5; ++n) s.step(1e-4, n * 1e-4);
  Interpolation in(s.grid(), c.walls, c.eps_min);
  in.update(s);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> x(0.0, 0.15), z(0.0, 1.05);
  std::vector<Vec3> pos(1000);
  for (auto& p : pos) p = {x(rng), x(rng), z(rng)};
  std::vector<Vec3> u(pos.size()), gp(pos.size());
  std::vector<double> e(pos.size());
  in.interpolate(pos, u, e, gp);
  for (std::size_t p = 0; p < pos.size(); ++p) {
    CHECK(u[p].z == Approx(2.0).epsilon(1e-10));
    CHECK(std::abs(u[p].x) < 1e-12);
    CHECK(e[p] == Approx(1.0).epsilon(1e-15));  // trilinear weights sum to 1 up to round-off
    CHECK(std::abs(gp[p].z) < 1e-6);            // steady plug flow: no pressure gradient (Pa/m)
  }
}
