#include "analysis/observables.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "common/errors.hpp"

namespace fluidbed::analysis {
namespace {

void same_length(std::span<const double> time, std::span<const double> value, const char* what) {
  if (time.size() != value.size())
    throw InputError(std::string(what) + ": " + std::to_string(time.size()) + " times but " +
                     std::to_string(value.size()) + " values");
}

}  // namespace

WindowStatistics window_statistics(std::span<const double> time, std::span<const double> value, double from,
                                   double to) {
  same_length(time, value, "window statistics");
  WindowStatistics s;
  double sum = 0.0;
  for (std::size_t k = 0; k < time.size(); ++k)
    if (time[k] >= from && time[k] <= to && std::isfinite(value[k])) {
      sum += value[k];
      ++s.samples;
    }
  if (s.samples == 0) return s;
  const double mean = sum / static_cast<double>(s.samples);
  s.mean = mean;
  if (s.samples < 2) return s;
  double squares = 0.0;  // two passes: no cancellation for a large mean with small fluctuations
  for (std::size_t k = 0; k < time.size(); ++k)
    if (time[k] >= from && time[k] <= to && std::isfinite(value[k])) squares += (value[k] - mean) * (value[k] - mean);
  s.stddev = std::sqrt(squares / static_cast<double>(s.samples - 1));
  return s;
}

std::optional<double> dominant_frequency(std::span<const double> time, std::span<const double> value, double from,
                                         double to, double min_window) {
  same_length(time, value, "dominant frequency");
  std::vector<double> t, y;
  for (std::size_t k = 0; k < time.size(); ++k)
    if (time[k] >= from && time[k] <= to && std::isfinite(value[k]) && (t.empty() || time[k] > t.back())) {
      t.push_back(time[k]);
      y.push_back(value[k]);
    }
  if (t.size() < 16 || t.back() - t.front() < min_window) return std::nullopt;
  std::vector<double> gaps(t.size() - 1);
  for (std::size_t k = 0; k + 1 < t.size(); ++k) gaps[k] = t[k + 1] - t[k];
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<std::ptrdiff_t>(gaps.size() / 2), gaps.end());
  const double dt = gaps[gaps.size() / 2];
  const auto n = static_cast<std::size_t>(std::floor((t.back() - t.front()) / dt)) + 1;

  // Uniform resampling (linear), then the least-squares line removed: a slow drift of the bed
  // would otherwise put its power in the lowest bins.
  std::vector<double> u(n);
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = t.front() + static_cast<double>(k) * dt;
    while (j + 2 < t.size() && t[j + 1] < tk) ++j;
    const double w = std::clamp((tk - t[j]) / (t[j + 1] - t[j]), 0.0, 1.0);
    u[k] = (1.0 - w) * y[j] + w * y[j + 1];
  }
  double sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = static_cast<double>(k);
    sx += x;
    sy += u[k];
    sxx += x * x;
    sxy += x * u[k];
  }
  const double nn = static_cast<double>(n);
  const double slope = (nn * sxy - sx * sy) / (nn * sxx - sx * sx);
  const double intercept = (sy - slope * sx) / nn;
  for (std::size_t k = 0; k < n; ++k) {
    const double hann = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * static_cast<double>(k) / (nn - 1.0));
    u[k] = (u[k] - intercept - slope * static_cast<double>(k)) * hann;
  }

  // Direct DFT: a few thousand samples at most (0.01 s series over seconds), so O(n^2) is milliseconds.
  const std::size_t bins = n / 2;
  std::vector<double> power(bins + 1, 0.0);
  for (std::size_t m = 1; m <= bins; ++m) {
    std::complex<double> sum = 0.0;
    const double w = -2.0 * std::numbers::pi * static_cast<double>(m) / nn;
    for (std::size_t k = 0; k < n; ++k) sum += u[k] * std::polar(1.0, w * static_cast<double>(k));
    power[m] = std::norm(sum);
  }
  // Bin 1 is the lowest frequency a window of n dt resolves; bin 0 (the mean) was removed.
  std::size_t peak = 1;
  for (std::size_t m = 2; m <= bins; ++m)
    if (power[m] > power[peak]) peak = m;
  if (!(power[peak] > 0.0)) return std::nullopt;
  double offset = 0.0;
  if (peak > 1 && peak < bins && power[peak - 1] > 0.0 && power[peak + 1] > 0.0) {
    const double a = std::log(power[peak - 1]), b = std::log(power[peak]), c = std::log(power[peak + 1]);
    const double d = a - 2.0 * b + c;
    if (d < 0.0) offset = std::clamp(0.5 * (a - c) / d, -0.5, 0.5);
  }
  return (static_cast<double>(peak) + offset) / (nn * dt);
}

std::vector<double> unit_histogram(std::span<const double> values, double bin_width) {
  if (!(bin_width > 0.0 && bin_width <= 1.0))
    throw InputError("histogram: bin width must be in (0, 1], got " + std::to_string(bin_width));
  const auto bins = static_cast<std::size_t>(std::ceil(1.0 / bin_width - 1e-9));
  std::vector<double> h(bins, 0.0);
  std::size_t count = 0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    const double k = std::floor(std::clamp(v, 0.0, 1.0) / bin_width);
    h[std::min(bins - 1, static_cast<std::size_t>(k))] += 1.0;
    ++count;
  }
  if (count == 0) return {};
  for (double& f : h) f /= static_cast<double>(count);
  return h;
}

double l1_distance(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size())
    throw InputError("L1 distance: histograms of " + std::to_string(a.size()) + " and " + std::to_string(b.size()) +
                     " bins");
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d += std::fabs(a[k] - b[k]);
  return d;
}

std::optional<double> curve_at(const Curve& c, double t) {
  if (c.time.empty() || c.time.size() != c.value.size() || t < c.time.front() || t > c.time.back()) return std::nullopt;
  const auto it = std::lower_bound(c.time.begin(), c.time.end(), t);
  const auto k = static_cast<std::size_t>(it - c.time.begin());
  if (c.time[k] == t || k == 0) return c.value[k];
  const double w = (t - c.time[k - 1]) / (c.time[k] - c.time[k - 1]);
  return (1.0 - w) * c.value[k - 1] + w * c.value[k];
}

Curve mean_curve(const std::vector<Curve>& curves) {
  Curve mean;
  if (curves.empty()) return mean;
  for (double t : curves.front().time) {
    double sum = 0.0;
    bool all = true;
    for (const Curve& c : curves) {
      const auto v = curve_at(c, t);
      if (!v || !std::isfinite(*v)) {
        all = false;
        break;
      }
      sum += *v;
    }
    if (!all) continue;
    mean.time.push_back(t);
    mean.value.push_back(sum / static_cast<double>(curves.size()));
  }
  return mean;
}

std::optional<double> largest_difference(const Curve& a, const Curve& b) {
  std::optional<double> largest;
  for (std::size_t k = 0; k < a.time.size() && k < a.value.size(); ++k) {
    const auto v = curve_at(b, a.time[k]);
    if (!v || !std::isfinite(a.value[k])) continue;
    const double d = std::fabs(a.value[k] - *v);
    if (!largest || d > *largest) largest = d;
  }
  return largest;
}

}  // namespace fluidbed::analysis
