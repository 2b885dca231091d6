#include "analysis/mixing.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "common/errors.hpp"

namespace fluidbed::analysis {

std::size_t MixingGrid::cell_of(const Vec3& p, bool& outside) const noexcept {
  std::size_t index[3];
  outside = false;
  for (int a = 0; a < 3; ++a) {
    const int n = cells[static_cast<std::size_t>(a)];
    const double dx = size[a] / n;
    const double x = p[a];
    if (!(x >= 0.0)) {  // also NaN
      outside = true;
      index[a] = 0;
      continue;
    }
    if (x > size[a]) outside = true;
    const double f = std::floor(x / dx);
    index[a] = f >= n - 1 ? static_cast<std::size_t>(n - 1) : static_cast<std::size_t>(f);
  }
  return index[0] + static_cast<std::size_t>(cells[0]) * (index[1] + static_cast<std::size_t>(cells[1]) * index[2]);
}

CellCounts count_cells(std::span<const Vec3> position, std::span<const std::uint8_t> colour, const MixingGrid& grid) {
  if (position.size() != colour.size())
    throw InputError("mixing: " + std::to_string(position.size()) + " positions but " + std::to_string(colour.size()) +
                     " colours");
  for (int a = 0; a < 3; ++a)
    if (grid.cells[static_cast<std::size_t>(a)] < 1 || !(grid.size[a] > 0.0))
      throw InputError("mixing: the grid needs at least one cell per axis and a positive box size");
  CellCounts counts;
  counts.colour0.assign(grid.cell_count(), 0);
  counts.colour1.assign(grid.cell_count(), 0);
  for (std::size_t i = 0; i < position.size(); ++i) {
    if (colour[i] > 1)
      throw InputError("mixing: particle " + std::to_string(i) + " has colour " + std::to_string(colour[i]) +
                       "; valid: 0, 1");
    if (!isfinite(position[i])) throw RunError("mixing: particle " + std::to_string(i) + " has a non-finite position");
    bool outside = false;
    const std::size_t c = grid.cell_of(position[i], outside);
    counts.outside += outside ? 1 : 0;
    (colour[i] ? counts.colour1 : counts.colour0)[c] += 1;
  }
  return counts;
}

double cell_entropy(std::int64_t n1, std::int64_t n) {
  if (n <= 0 || n1 <= 0 || n1 >= n) return 0.0;  // 0 ln 0 := 0
  const double x1 = static_cast<double>(n1) / static_cast<double>(n);
  const double x2 = static_cast<double>(n - n1) / static_cast<double>(n);
  return -x1 * std::log(x1) - x2 * std::log(x2);
}

MixingResult mixing_from_counts(const CellCounts& counts) {
  MixingResult r;
  r.outside = counts.outside;
  std::int64_t n1_total = 0;
  std::vector<std::int64_t> occupancy;
  for (std::size_t c = 0; c < counts.colour0.size(); ++c) {
    const std::int64_t n = counts.colour0[c] + counts.colour1[c];
    r.particles += n;
    n1_total += counts.colour1[c];
    if (n > 0) {
      ++r.occupied_cells;
      occupancy.push_back(n);
    }
  }
  if (r.particles == 0) return r;
  const double N = static_cast<double>(r.particles);
  const double p = static_cast<double>(n1_total) / N;
  r.fraction_colour1 = p;

  double weighted_entropy = 0.0, variance = 0.0;
  for (std::size_t c = 0; c < counts.colour0.size(); ++c) {
    const std::int64_t n = counts.colour0[c] + counts.colour1[c];
    if (n == 0) continue;  // empty cells weigh 0
    const double w = static_cast<double>(n) / N;
    weighted_entropy += cell_entropy(counts.colour1[c], n) * w;
    const double x = static_cast<double>(counts.colour1[c]) / static_cast<double>(n);
    variance += w * (x - p) * (x - p);
  }
  r.entropy = weighted_entropy / std::numbers::ln2;

  const double s0 = p * (1.0 - p);
  const double sr = s0 * static_cast<double>(r.occupied_cells) / N;
  if (s0 > 0.0 && s0 - sr > 0.0) r.lacey = (s0 - variance) / (s0 - sr);
  r.random_mixture_entropy = random_mixture_entropy(occupancy, 0.5);
  return r;
}

MixingResult mixing(std::span<const Vec3> position, std::span<const std::uint8_t> colour, const MixingGrid& grid) {
  return mixing_from_counts(count_cells(position, colour, grid));
}

namespace {
// E[h] and E[h^2] of h = S(k/n)/ln 2 for k ~ Binomial(n, p).
std::pair<double, double> binomial_entropy_moments(std::int64_t n, double p) {
  if (n <= 1 || p <= 0.0 || p >= 1.0) return {0.0, 0.0};
  const double lp = std::log(p), lq = std::log1p(-p);
  const double lgn = std::lgamma(static_cast<double>(n) + 1.0);
  double m1 = 0.0, m2 = 0.0;
  for (std::int64_t k = 1; k < n; ++k) {
    const double kd = static_cast<double>(k), nd = static_cast<double>(n);
    const double log_prob = lgn - std::lgamma(kd + 1.0) - std::lgamma(nd - kd + 1.0) + kd * lp + (nd - kd) * lq;
    const double h = cell_entropy(k, n) / std::numbers::ln2;
    const double w = std::exp(log_prob);
    m1 += w * h;
    m2 += w * h * h;
  }
  return {m1, m2};
}
}  // namespace

double expected_cell_entropy(std::int64_t n, double p) { return binomial_entropy_moments(n, p).first; }

double random_mixture_entropy(std::span<const std::int64_t> occupancy, double p) {
  std::map<std::int64_t, double> cache;
  double N = 0.0, sum = 0.0;
  for (std::int64_t n : occupancy) N += static_cast<double>(n);
  if (N == 0.0) return 0.0;
  for (std::int64_t n : occupancy) {
    auto it = cache.find(n);
    if (it == cache.end()) it = cache.emplace(n, expected_cell_entropy(n, p)).first;
    sum += static_cast<double>(n) / N * it->second;
  }
  return sum;
}

double random_mixture_entropy_stddev(std::span<const std::int64_t> occupancy, double p) {
  double N = 0.0, var = 0.0;
  for (std::int64_t n : occupancy) N += static_cast<double>(n);
  if (N == 0.0) return 0.0;
  std::map<std::int64_t, double> cache;
  for (std::int64_t n : occupancy) {
    auto it = cache.find(n);
    if (it == cache.end()) {
      const auto [m1, m2] = binomial_entropy_moments(n, p);
      it = cache.emplace(n, m2 - m1 * m1).first;
    }
    const double w = static_cast<double>(n) / N;
    var += w * w * it->second;
  }
  return std::sqrt(var);
}

ThresholdCrossing threshold_crossing(std::span<const double> time, std::span<const double> value, double threshold) {
  if (time.size() != value.size())
    throw InputError("threshold crossing: " + std::to_string(time.size()) + " times but " +
                     std::to_string(value.size()) + " values");
  ThresholdCrossing r;
  std::size_t first = value.size();
  for (std::size_t i = 0; i < value.size(); ++i) {
    const bool above = value[i] >= threshold;
    if (above && first == value.size()) first = i;
    if (above && (i == 0 || !(value[i - 1] >= threshold))) r.last_up_crossing = time[i];
  }
  if (first == value.size()) return r;
  r.first = time[first];
  r.stays_above = true;
  for (std::size_t i = first; i < value.size(); ++i) r.stays_above = r.stays_above && value[i] >= threshold;
  return r;
}

}  // namespace fluidbed::analysis
