// Bed height and rod orientation statistics.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "analysis/bed_statistics.hpp"
#include "common/errors.hpp"

using namespace fluidbed;
using namespace fluidbed::analysis;

TEST_CASE("bed height: nearest-rank quantile of the centroid heights") {
  std::vector<Vec3> pos;
  for (int k = 1; k <= 100; ++k) pos.push_back({0.0, 0.0, 0.001 * k});
  std::shuffle(pos.begin(), pos.end(), std::mt19937(5));
  CHECK(bed_height(pos) == 0.001 * 99);        // k = ceil(0.99 * 100) = 99
  CHECK(bed_height(pos, 1.0) == 0.001 * 100);  // the highest
  CHECK(bed_height(pos, 0.5) == 0.001 * 50);
  CHECK(bed_height(pos, 0.001) == 0.001 * 1);
  pos.push_back({0.0, 0.0, 5.0});  // one particle thrown high does not move it
  CHECK(bed_height(pos) == 0.001 * 100);
  CHECK(bed_height(std::vector<Vec3>{}) == 0.0);
  CHECK_THROWS_AS(bed_height(pos, 0.0), InputError);
}

TEST_CASE("orientation: aligned sets") {
  const std::vector<Vec3> vertical(50, Vec3{0, 0, -2.0});  // sign and length do not matter
  auto v = orientation(vertical);
  CHECK(v.mean_abs_cos == 1.0);
  CHECK(v.vertical_order == Approx(1.0).epsilon(1e-15));
  CHECK(v.nematic_order == Approx(1.0).epsilon(1e-12));
  CHECK(v.director.z == Approx(1.0).epsilon(1e-12));
  CHECK(v.angle_histogram.front() == 1.0);

  const std::vector<Vec3> horizontal(50, Vec3{1, 0, 0});
  auto h = orientation(horizontal);
  CHECK(h.mean_abs_cos == 0.0);
  CHECK(h.vertical_order == -0.5);
  CHECK(h.nematic_order == Approx(1.0).epsilon(1e-12));
  CHECK(std::fabs(h.director.x) == Approx(1.0).epsilon(1e-12));
  CHECK(h.angle_histogram.back() == 1.0);  // 90 degrees falls in the last (closed) bin
  CHECK_THROWS_AS(orientation(std::vector<Vec3>{{0, 0, 0}}), InputError);
}

TEST_CASE("orientation: isotropic axes") {
  // Uniform on the sphere: |cos theta| is uniform on [0, 1], so <|cos|> = 1/2 (sd 1/sqrt(12 N)), P2 = 0,
  // and a bin [t1, t2) of theta holds cos t1 - cos t2 of the rods.
  const int n = 40000;
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g;
  std::vector<Vec3> axes;
  for (int i = 0; i < n; ++i) axes.push_back({g(rng), g(rng), g(rng)});
  const auto s = orientation(axes, 9);
  const double sd = 1.0 / std::sqrt(12.0 * n);
  CHECK(std::fabs(s.mean_abs_cos - 0.5) < 4.0 * sd);
  CHECK(std::fabs(s.vertical_order) < 4.0 * std::sqrt(0.2 / n));  // Var P2 = 1/5 for isotropic
  CHECK(s.nematic_order < 0.03);
  REQUIRE(s.angle_histogram.size() == 9);
  double total = 0.0;
  for (int k = 0; k < 9; ++k) {
    const double t1 = k * 10.0 * std::numbers::pi / 180.0, t2 = (k + 1) * 10.0 * std::numbers::pi / 180.0;
    const double p = std::cos(t1) - std::cos(t2);
    CHECK(std::fabs(s.angle_histogram[static_cast<std::size_t>(k)] - p) < 4.0 * std::sqrt(p * (1 - p) / n));
    total += s.angle_histogram[static_cast<std::size_t>(k)];
  }
  CHECK(total == Approx(1.0).epsilon(1e-12));
}
