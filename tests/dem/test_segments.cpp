// Closest points of two segments (dem/segments.hpp) against an independent brute-force search on
// 10^5 random pairs, with the degenerate families of docs/numerics.md §9: parallel, collinear,
// crossing, coincident, and the continuity of the distance across the parallel switch.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "dem/segments.hpp"

using namespace fluidbed;
using namespace fluidbed::dem;

namespace {

//! Exact distance from a point to a segment (projection and clamp).
double point_segment(const Vec3& p, const Vec3& c, const Vec3& u, double a) {
  const double t = std::clamp(dot(p - c, u), -a, a);
  return norm(p - (c + t * u));
}

//! Independent reference: f(s) = dist(r_i + s u_i, segment j) is convex in s, so sample it on a
//! grid and refine the best bracket by golden-section search.
double brute_force(const Vec3& ri, const Vec3& ui, double ai, const Vec3& rj, const Vec3& uj, double aj) {
  auto f = [&](double s) { return point_segment(ri + s * ui, rj, uj, aj); };
  if (ai == 0.0) return f(0.0);
  const int n = 400;
  int best = 0;
  double fbest = f(-ai);
  for (int k = 1; k <= n; ++k) {
    const double v = f(-ai + 2.0 * ai * k / n);
    if (v < fbest) fbest = v, best = k;
  }
  double lo = -ai + 2.0 * ai * std::max(best - 1, 0) / n, hi = -ai + 2.0 * ai * std::min(best + 1, n) / n;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (f(m1) < f(m2))
      hi = m2;
    else
      lo = m1;
  }
  return std::min(fbest, f(0.5 * (lo + hi)));
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Vec3 v{g(rng), g(rng), g(rng)};
  return v / norm(v);
}

struct Case {
  Vec3 ri, ui, rj, uj;
  double ai, aj;
};

void check_case(const Case& c, double tol, double& worst) {
  const Vec3 r = c.rj - c.ri;
  const auto cp = closest_points(r, c.ui, c.ai, c.uj, c.aj);
  REQUIRE(std::abs(cp.s) <= c.ai);
  REQUIRE(std::abs(cp.t) <= c.aj);
  const double d = norm(r + cp.t * c.uj - cp.s * c.ui);
  const double ref = brute_force(c.ri, c.ui, c.ai, c.rj, c.uj, c.aj);
  worst = std::max(worst, std::abs(d - ref));
  if (std::abs(d - ref) > tol) {
    INFO("ri " << c.ri.x << " " << c.ri.y << " " << c.ri.z << " ui " << c.ui.x << " " << c.ui.y << " " << c.ui.z
               << " ai " << c.ai << " rj " << c.rj.x << " " << c.rj.y << " " << c.rj.z << " uj " << c.uj.x << " "
               << c.uj.y << " " << c.uj.z << " aj " << c.aj << " d " << d << " ref " << ref);
    CHECK(std::abs(d - ref) <= tol);
  }
}

}  // namespace

TEST_CASE("segment distance matches brute force on 10^5 random and degenerate pairs", "[dem][segments]") {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> box(-8e-3, 8e-3), len(0.0, 6e-3), unit(-1.0, 1.0);
  const double tol = 1e-12;  // m; lengths are O(1e-2) m
  double worst = 0.0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) {
    Case c;
    c.ri = Vec3{box(rng), box(rng), box(rng)};
    c.ui = random_unit(rng);
    c.ai = len(rng);
    c.aj = len(rng);
    switch (k % 6) {
      case 0:  // general
      case 1:
        c.rj = Vec3{box(rng), box(rng), box(rng)};
        c.uj = random_unit(rng);
        break;
      case 2:  // parallel or anti-parallel, offset sideways and along
        c.uj = (k % 12 < 6 ? 1.0 : -1.0) * c.ui;
        c.rj = c.ri + box(rng) * c.ui + 0.5 * box(rng) * any_normal(c.ui);
        break;
      case 3:  // collinear (end to end, overlapping or apart)
        c.uj = (k % 12 < 6 ? 1.0 : -1.0) * c.ui;
        c.rj = c.ri + 2.0 * box(rng) * c.ui;
        break;
      case 4: {  // crossing: the lines meet at a point inside both segments (distance 0)
        c.uj = random_unit(rng);
        const double s = unit(rng) * c.ai, t = unit(rng) * c.aj;
        c.rj = c.ri + s * c.ui - t * c.uj;
        break;
      }
      case 5:  // coincident centres, any orientation (incl. equal axes every 4th)
        c.rj = c.ri;
        c.uj = (k % 4 == 1) ? c.ui : random_unit(rng);
        break;
    }
    check_case(c, tol, worst);
  }
  std::printf("[dem verification] segment distance, worst |exact - brute force| over %d pairs: %.3g m\n", n, worst);
}

TEST_CASE("segment distance of unequal lengths picks the right edge", "[dem][segments]") {
  // A long segment i and a short one j whose unconstrained optimum lies beyond both ends: the
  // one-pass clamp of Vega-Lago can choose the wrong edge here.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> box(-3e-2, 3e-2);
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    Case c{Vec3{}, random_unit(rng), Vec3{box(rng), box(rng), box(rng)}, random_unit(rng), 2e-2, 1e-3};
    if (k % 2) std::swap(c.ai, c.aj);
    check_case(c, 1e-12, worst);
  }
}

TEST_CASE("segment distance is continuous across the parallel switch", "[dem][segments]") {
  // Two overlapping segments at angle theta with D = sin^2(theta) just above and below 1e-10.
  const Vec3 ui{1, 0, 0};
  const double a = 4.5e-3;
  for (double D : {1e-9, 1e-10 * (1 + 1e-6), 1e-10 * (1 - 1e-6), 1e-11, 0.0}) {
    const double theta = std::asin(std::sqrt(D));
    const Vec3 uj{std::cos(theta), std::sin(theta), 0.0};
    const Vec3 rj{1e-3, 2.9e-3, 0.0};
    const double d = segment_distance(Vec3{}, ui, a, rj, uj, a);
    const double ref = brute_force(Vec3{}, ui, a, rj, uj, a);
    INFO("D = " << D << " distance " << d << " brute force " << ref);
    // the parallel branch replaces the tilted segment by its parallel projection: error <= 2 a theta
    CHECK(std::abs(d - ref) <= 2.0 * a * theta + 1e-15);
  }
  // exactly parallel: the midpoint of the overlap, so the contact is centred
  const auto cp = closest_points(Vec3{1e-3, 2.9e-3, 0.0}, ui, a, ui, a);
  CHECK(cp.s == Approx(0.5e-3).margin(1e-15));
  CHECK(cp.t == Approx(-0.5e-3).margin(1e-15));
}

TEST_CASE("point-segment closest point (sphere-rod) and the fallback normal", "[dem][segments]") {
  const Vec3 c{0, 0, 0}, u{0, 0, 1};
  CHECK(closest_point_on_segment(Vec3{1, 0, 0.5}, c, u, 1.0) == 0.5);
  CHECK(closest_point_on_segment(Vec3{1, 0, 3.0}, c, u, 1.0) == 1.0);
  CHECK(closest_point_on_segment(Vec3{0, 0, -3.0}, c, u, 1.0) == -1.0);
  // a sphere is a segment of half-length 0
  CHECK(segment_distance(Vec3{}, u, 0.0, Vec3{3, 4, 0}, Vec3{1, 0, 0}, 0.0) == Approx(5.0));
  for (const Vec3& v : {Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}, Vec3{0.6, 0.8, 0}}) {
    const Vec3 n = any_normal(v);
    CHECK(norm(n) == Approx(1.0));
    CHECK(std::abs(dot(n, v)) < 1e-15);
  }
}
