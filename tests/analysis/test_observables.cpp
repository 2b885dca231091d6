// The observables of the error budget (analysis/observables.hpp) on synthetic series with known answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "analysis/observables.hpp"
#include "common/errors.hpp"

using namespace fluidbed;
using namespace fluidbed::analysis;

TEST_CASE("window statistics: mean and sample deviation of the samples in the window only") {
  const std::vector<double> t{0, 1, 2, 3, 4}, v{100, 1, 2, 3, NAN};
  const auto s = window_statistics(t, v, 1.0, 4.0);
  CHECK(s.samples == 3);
  CHECK(*s.mean == Approx(2.0));
  CHECK(*s.stddev == Approx(1.0));  // sample (n - 1) deviation of 1, 2, 3
  CHECK_FALSE(window_statistics(t, v, 5.0, 6.0).mean);
  CHECK_FALSE(window_statistics(t, v, 3.0, 4.0).stddev);  // one finite sample
  CHECK_THROWS_AS(window_statistics(t, std::vector<double>{1.0}, 0.0, 1.0), InputError);
}

TEST_CASE("dominant frequency: a bubbling-like 2.3 Hz signal on a drift with noise, sampled every 0.01 s") {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 40.0);
  std::vector<double> t, v;
  for (int k = 0; k <= 500; ++k) {  // 5 s
    const double tk = 0.01 * k;
    t.push_back(tk);
    v.push_back(1300.0 + 20.0 * tk + 150.0 * std::sin(2.0 * std::numbers::pi * 2.3 * tk) +
                50.0 * std::sin(2.0 * std::numbers::pi * 7.1 * tk) + noise(rng));
  }
  const auto f = dominant_frequency(t, v, 1.0, 5.0, 3.0);
  REQUIRE(f);
  CHECK(*f == Approx(2.3).margin(0.1));  // the window's resolution is 1/4 Hz; the parabola refines it
  // Too short a window resolves nothing: none, not a guess.
  CHECK_FALSE(dominant_frequency(t, v, 3.0, 5.0, 3.0));
  // Irregular sampling (a resumed run's series) is resampled first.
  std::vector<double> t2, v2;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (k % 7 != 3) {
      t2.push_back(t[k]);
      v2.push_back(v[k]);
    }
  CHECK(*dominant_frequency(t2, v2, 1.0, 5.0, 3.0) == Approx(2.3).margin(0.1));
}

TEST_CASE("unit histogram and L1 distance") {
  const std::vector<double> eps{0.36, 0.41, 0.44, 0.99, 1.0, 1.2, -0.1, NAN};
  const auto h = unit_histogram(eps, 0.05);
  REQUIRE(h.size() == 20);
  CHECK(h[7] == Approx(1.0 / 7));   // 0.36
  CHECK(h[8] == Approx(2.0 / 7));   // 0.41, 0.44
  CHECK(h[19] == Approx(3.0 / 7));  // 0.99, 1.0 and 1.2 (clamped)
  CHECK(h[0] == Approx(1.0 / 7));   // -0.1 (clamped)
  CHECK(unit_histogram(std::vector<double>{NAN}, 0.05).empty());
  std::vector<double> a(20, 0.0), b(20, 0.0);
  a[3] = 1.0;
  b[4] = 1.0;
  CHECK(l1_distance(a, b) == Approx(2.0));
  CHECK(l1_distance(a, a) == 0.0);
  CHECK_THROWS_AS(l1_distance(a, std::vector<double>(3, 0.0)), InputError);
  CHECK_THROWS_AS(unit_histogram(eps, 0.0), InputError);
}

TEST_CASE("curves: interpolation, the pointwise mean and the largest difference") {
  const Curve a{{0, 1, 2, 3}, {0.0, 0.5, 0.8, 0.9}}, b{{0, 1.5, 3}, {0.0, 0.6, 1.0}};
  CHECK(*curve_at(b, 0.75) == Approx(0.3));
  CHECK_FALSE(curve_at(b, 3.5));
  const Curve m = mean_curve({a, b});
  REQUIRE(m.time == a.time);
  CHECK(m.value[1] == Approx(0.5 * (0.5 + 0.4)));
  CHECK(m.value[3] == Approx(0.95));
  // |a - b| at a's times: 0, 0.1, |0.8 - 0.733|, 0.1 -> 0.1
  CHECK(*largest_difference(a, b) == Approx(0.1));
  CHECK_FALSE(largest_difference(a, Curve{}));
}
