#pragma once
// The statistics by which two runs of a chaotic bed are compared (docs/accuracy.md): never the
// trajectories, only time means over a window after the start-up, distributions and curves.
// Pure functions on sampled data; core/sweep/accuracy.cpp reads them from a run's folder.
#include <optional>
#include <span>
#include <vector>

namespace fluidbed::analysis {

//! Mean and sample standard deviation of the samples with from <= t <= to; none without samples
//! (the deviation needs two). Non-finite values are skipped. Throws InputError if the spans differ in length.
struct WindowStatistics {
  std::optional<double> mean, stddev;
  std::size_t samples = 0;
};
WindowStatistics window_statistics(std::span<const double> time, std::span<const double> value, double from, double to);

//! The frequency [Hz] of the largest peak of the periodogram of the samples in [from, to], after
//! removing their mean and linear trend: the series is resampled onto a uniform grid at its median
//! sample interval (linear interpolation), tapered with a Hann window, and its discrete Fourier
//! transform searched from the lowest resolvable frequency 1/(to - from) up to Nyquist; the peak
//! is refined by a parabola through the three log-power values around it. None when the window is
//! shorter than `min_window` [s] or holds fewer than 16 samples (a bubbling bed's 1-5 Hz needs
//! seconds to resolve, hence the 3 s of docs/accuracy.md).
std::optional<double> dominant_frequency(std::span<const double> time, std::span<const double> value, double from,
                                         double to, double min_window);

//! Fractions of the values in bins [k w, (k + 1) w) over [0, 1] (the last bin holds 1.0), summing to 1;
//! empty when no value is finite. Values outside [0, 1] go to the nearest bin.
std::vector<double> unit_histogram(std::span<const double> values, double bin_width);

//! Sum of |a_k - b_k| (0 for equal distributions, 2 for disjoint ones). Throws InputError if the sizes differ.
double l1_distance(std::span<const double> a, std::span<const double> b);

//! A sampled curve y(t).
struct Curve {
  std::vector<double> time, value;
};

//! The value of `c` at `t` by linear interpolation; none outside its time range or if it is empty.
std::optional<double> curve_at(const Curve& c, double t);

//! The pointwise mean of curves, on the sample times of the first, where every curve is defined.
Curve mean_curve(const std::vector<Curve>& curves);

//! The largest |a(t) - b(t)| over the sample times of `a` inside b's time range; none without any.
std::optional<double> largest_difference(const Curve& a, const Curve& b);

}  // namespace fluidbed::analysis
