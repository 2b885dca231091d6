// Mixing entropy (paper Eqs. 34-35), Lacey index and t95 on synthetic states.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "analysis/mixing.hpp"
#include "common/errors.hpp"

using namespace fluidbed;
using namespace fluidbed::analysis;

namespace {
// Centre of cell (i, j, k) of the grid.
Vec3 cell_centre(const MixingGrid& g, int i, int j, int k) {
  return {(i + 0.5) * g.size.x / g.cells[0], (j + 0.5) * g.size.y / g.cells[1], (k + 0.5) * g.size.z / g.cells[2]};
}
}  // namespace

TEST_CASE("mixing: a fully segregated bed has entropy 0 and Lacey index 0") {
  const MixingGrid grid;  // the paper's 5 x 5 x 35 over 0.15 x 0.15 x 1.05 m
  std::vector<Vec3> pos;
  std::vector<std::uint8_t> colour;
  // 10 layers of cells, 8 particles per cell; the lower 5 layers colour 1, the upper colour 0.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jitter(-0.014, 0.014);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i)
        for (int m = 0; m < 8; ++m) {
          pos.push_back(cell_centre(grid, i, j, k) + Vec3{jitter(rng), jitter(rng), jitter(rng)});
          colour.push_back(k < 5 ? 1 : 0);
        }
  const MixingResult r = mixing(pos, colour, grid);
  CHECK(r.entropy == 0.0);
  REQUIRE(r.lacey.has_value());
  CHECK(*r.lacey == Approx(0.0).margin(1e-15));
  CHECK(r.particles == 2000);
  CHECK(r.occupied_cells == 250);
  CHECK(r.outside == 0);
  CHECK(r.fraction_colour1 == 0.5);
}

TEST_CASE("mixing: one colour only gives entropy 0 and no Lacey index") {
  const MixingGrid grid;
  std::vector<Vec3> pos{{0.01, 0.01, 0.01}, {0.1, 0.1, 0.3}, {0.05, 0.12, 0.2}};
  for (std::uint8_t c : {std::uint8_t{0}, std::uint8_t{1}}) {
    const std::vector<std::uint8_t> colour(pos.size(), c);
    const MixingResult r = mixing(pos, colour, grid);
    CHECK(r.entropy == 0.0);
    CHECK_FALSE(r.lacey.has_value());
  }
}

TEST_CASE("mixing: two cells computed by hand") {
  // Cell A holds 3 of colour 1 and 1 of colour 0, cell B 2 and 2.
  MixingGrid grid;
  grid.cells = {2, 1, 1};
  grid.size = {1.0, 1.0, 1.0};
  const std::vector<Vec3> pos{{0.1, 0.5, 0.5}, {0.2, 0.5, 0.5}, {0.3, 0.5, 0.5}, {0.4, 0.5, 0.5},
                              {0.6, 0.5, 0.5}, {0.7, 0.5, 0.5}, {0.8, 0.5, 0.5}, {0.9, 0.5, 0.5}};
  const std::vector<std::uint8_t> colour{1, 1, 1, 0, 1, 1, 0, 0};
  const MixingResult r = mixing(pos, colour, grid);
  const double s_a = -0.75 * std::log(0.75) - 0.25 * std::log(0.25);
  CHECK(r.entropy == Approx((0.5 * s_a + 0.5 * std::numbers::ln2) / std::numbers::ln2).epsilon(1e-15));
  CHECK(r.entropy == Approx(0.905639062229566).epsilon(1e-14));
  // Lacey: p = 5/8, s0^2 = 15/64, s^2 = 1/64, sr^2 = 15/64 * 2/8.
  REQUIRE(r.lacey.has_value());
  CHECK(*r.lacey == Approx((15.0 / 64 - 1.0 / 64) / (15.0 / 64 - 15.0 / 256)).epsilon(1e-14));
}

TEST_CASE("mixing: empty cells weigh 0") {
  MixingGrid small;
  small.cells = {2, 2, 4};
  small.size = {0.2, 0.2, 0.4};
  MixingGrid tall = small;  // same cell size, twice as many layers, the upper half empty
  tall.cells[2] = 8;
  tall.size.z = 0.8;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(0.0, 0.2), uz(0.0, 0.4);
  std::bernoulli_distribution coin(0.3);
  std::vector<Vec3> pos;
  std::vector<std::uint8_t> colour;
  for (int n = 0; n < 500; ++n) {
    pos.push_back({ux(rng), ux(rng), uz(rng)});
    colour.push_back(coin(rng) ? 1 : 0);
  }
  const MixingResult a = mixing(pos, colour, small), b = mixing(pos, colour, tall);
  CHECK(a.entropy == b.entropy);
  CHECK(a.lacey == b.lacey);
  CHECK(a.occupied_cells == b.occupied_cells);
}

TEST_CASE("mixing: cell assignment at faces and outside the box") {
  const MixingGrid grid;
  bool outside = true;
  CHECK(grid.cell_of({0.0, 0.0, 0.0}, outside) == 0);
  CHECK_FALSE(outside);
  // x = Lx belongs to the last cell (index = min(floor(x/dx), n-1)).
  CHECK(grid.cell_of({0.15, 0.15, 1.05}, outside) == grid.cell_count() - 1);
  CHECK_FALSE(outside);
  // On an inner face the particle goes to the upper cell.
  CHECK(grid.cell_of({0.03, 0.0, 0.0}, outside) == 1);
  // Above the open top: the top cell, counted as outside.
  CHECK(grid.cell_of({0.01, 0.01, 1.2}, outside) == 5 * 5 * 34);
  CHECK(outside);
  CHECK(grid.cell_of({-1e-9, 0.01, 0.01}, outside) == 0);
  CHECK(outside);
  const std::vector<Vec3> pos{{0.01, 0.01, 1.2}, {0.01, 0.01, 0.01}};
  CHECK(mixing(pos, std::vector<std::uint8_t>{0, 1}, grid).outside == 1);
  CHECK_THROWS_AS(mixing(pos, std::vector<std::uint8_t>{0, 2}, grid), InputError);
  CHECK_THROWS_AS(mixing(pos, std::vector<std::uint8_t>{0}, grid), InputError);
}

TEST_CASE("mixing: the result does not depend on the particle order") {
  const MixingGrid grid;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(0.0, 0.15), uz(0.0, 0.4);
  std::vector<Vec3> pos;
  std::vector<std::uint8_t> colour;
  for (int n = 0; n < 5000; ++n) {
    pos.push_back({ux(rng), ux(rng), uz(rng)});
    colour.push_back(pos.back().z + 0.5 * uz(rng) < 0.4 ? 1 : 0);  // partly mixed
  }
  const MixingResult a = mixing(pos, colour, grid);
  std::vector<std::size_t> order(pos.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<Vec3> pos2;
  std::vector<std::uint8_t> colour2;
  for (std::size_t i : order) {
    pos2.push_back(pos[i]);
    colour2.push_back(colour[i]);
  }
  const MixingResult b = mixing(pos2, colour2, grid);
  CHECK(a.entropy == b.entropy);  // bit for bit
  CHECK(a.lacey == b.lacey);
  CHECK(a.entropy > 0.3);
  CHECK(a.entropy < 0.9);
}

TEST_CASE("mixing: binomial expectation of the cell entropy against its asymptotic form and Monte Carlo") {
  // E[S(n)]/ln 2 = 1 - 1/(2 n ln 2) - 1/(4 n^2 ln 2) + O(n^-3) for p = 1/2: the Taylor series of the
  // binary entropy about 1/2, 1 - (2 d^2 + 4/3 d^4 + ...)/ln 2, with the binomial central moments
  // E[d^2] = 1/(4n), E[d^4] = 3/(16 n^2) - 1/(8 n^3).
  for (std::int64_t n : {130, 200, 1000}) {
    const double nd = static_cast<double>(n);
    CHECK(expected_cell_entropy(n) ==
          Approx(1.0 - 1.0 / (2.0 * nd * std::numbers::ln2) - 1.0 / (4.0 * nd * nd * std::numbers::ln2))
              .epsilon(0)
              .margin(1.0 / (nd * nd * nd)));
  }
  CHECK(expected_cell_entropy(1) == 0.0);
  CHECK(expected_cell_entropy(2) == Approx(0.5).epsilon(1e-15));  // half the pairs are mixed, S = ln 2
  // Monte Carlo over random colourings of a fixed occupancy.
  const std::vector<std::int64_t> occupancy{1, 3, 7, 20, 37, 37, 50};
  std::mt19937_64 rng(11);
  std::bernoulli_distribution coin(0.5);
  const int trials = 20000;
  double sum = 0.0;
  std::int64_t N = 0;
  for (auto n : occupancy) N += n;
  for (int t = 0; t < trials; ++t) {
    double s = 0.0;
    for (auto n : occupancy) {
      std::int64_t n1 = 0;
      for (std::int64_t m = 0; m < n; ++m) n1 += coin(rng) ? 1 : 0;
      s += cell_entropy(n1, n) * static_cast<double>(n) / static_cast<double>(N);
    }
    sum += s / std::numbers::ln2;
  }
  const double expected = random_mixture_entropy(occupancy);
  const double sigma_mean = random_mixture_entropy_stddev(occupancy) / std::sqrt(trials);
  CHECK(std::fabs(sum / trials - expected) < 4.0 * sigma_mean);
}

TEST_CASE("mixing: a random 50/50 mixture reaches the finite-sample ceiling, not 1") {
  // 32,500 particles over the lower 0.3 m of the paper's column and grid: 250 occupied cells of
  // about 130 particles, so the random-mixture entropy is about 1 - 250/(2 N ln 2) = 0.9945.
  const MixingGrid grid;
  std::mt19937_64 rng(2020);
  std::uniform_real_distribution<double> ux(0.0, 0.15), uz(0.0, 0.3);
  std::bernoulli_distribution coin(0.5);
  std::vector<Vec3> pos;
  std::vector<std::uint8_t> colour;
  for (int n = 0; n < 32500; ++n) {
    pos.push_back({ux(rng), ux(rng), uz(rng)});
    colour.push_back(coin(rng) ? 1 : 0);
  }
  const CellCounts counts = count_cells(pos, colour, grid);
  std::vector<std::int64_t> occupancy;
  for (std::size_t c = 0; c < counts.colour0.size(); ++c)
    if (counts.colour0[c] + counts.colour1[c] > 0) occupancy.push_back(counts.colour0[c] + counts.colour1[c]);
  const MixingResult r = mixing_from_counts(counts);
  const double expected = random_mixture_entropy(occupancy);
  const double sigma = random_mixture_entropy_stddev(occupancy);
  INFO("S_tot " << r.entropy << ", expected " << expected << " +- " << sigma);
  CHECK(r.occupied_cells == 250);
  double asymptotic = 1.0, margin = 0.0;
  for (auto n : occupancy) {
    const double nd = static_cast<double>(n), w = nd / 32500.0;
    asymptotic -= w * (1.0 / (2.0 * nd * std::numbers::ln2) + 1.0 / (4.0 * nd * nd * std::numbers::ln2));
    margin += w / (nd * nd * nd);
  }
  CHECK(expected == Approx(asymptotic).epsilon(0).margin(margin));
  CHECK(expected == Approx(1.0 - 250.0 / (2.0 * 32500 * std::numbers::ln2)).epsilon(0).margin(1e-4));
  CHECK(r.random_mixture_entropy == expected);
  CHECK(std::fabs(r.entropy - expected) < 4.0 * sigma);
  CHECK(r.entropy < 1.0);
  // Lacey index of a random mixture: 1 within its scatter (s^2 / sr^2 ~ chi^2 / dof with 250 dof).
  REQUIRE(r.lacey.has_value());
  CHECK(*r.lacey ==
        Approx(1.0).epsilon(0).margin(4.0 * std::sqrt(2.0 / 250.0) * 250.0 / 32500 / (1.0 - 250.0 / 32500)));
}

TEST_CASE("t95: first crossing, last up-crossing and whether the series stays above") {
  const std::vector<double> t{0.0, 0.01, 0.02, 0.03, 0.04, 0.05};
  SECTION("dips below after the first crossing") {
    const auto c = threshold_crossing(t, std::vector<double>{0.1, 0.5, 0.96, 0.94, 0.97, 0.99}, 0.95);
    CHECK(c.first == 0.02);
    CHECK(c.last_up_crossing == 0.04);
    CHECK_FALSE(c.stays_above);
  }
  SECTION("monotone") {
    const auto c = threshold_crossing(t, std::vector<double>{0.1, 0.5, 0.9, 0.95, 0.97, 0.99}, 0.95);
    CHECK(c.first == 0.03);  // >= counts: a sample exactly at the threshold crosses it
    CHECK(c.last_up_crossing == 0.03);
    CHECK(c.stays_above);
  }
  SECTION("never reached") {
    const auto c = threshold_crossing(t, std::vector<double>{0.1, 0.5, 0.9, 0.94, 0.93, 0.949}, 0.95);
    CHECK_FALSE(c.first.has_value());
    CHECK_FALSE(c.last_up_crossing.has_value());
    CHECK_FALSE(c.stays_above);
  }
  SECTION("above from the start, ending below") {
    const auto c = threshold_crossing(t, std::vector<double>{0.99, 0.97, 0.9, 0.96, 0.97, 0.5}, 0.95);
    CHECK(c.first == 0.0);
    CHECK(c.last_up_crossing == 0.03);
    CHECK_FALSE(c.stays_above);
  }
  CHECK_THROWS_AS(threshold_crossing(t, std::vector<double>{1.0}, 0.95), InputError);
}
