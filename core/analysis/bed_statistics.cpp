#include "analysis/bed_statistics.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/errors.hpp"

namespace fluidbed::analysis {

double bed_height(std::span<const Vec3> position, double fraction) {
  if (!(fraction > 0.0 && fraction <= 1.0))
    throw InputError("bed height: fraction must be in (0, 1], got " + std::to_string(fraction));
  if (position.empty()) return 0.0;
  std::vector<double> z(position.size());
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = position[i].z;
  const auto rank = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(z.size())));
  const std::size_t k = std::clamp<std::size_t>(rank, 1, z.size()) - 1;
  std::nth_element(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(k), z.end());
  return z[k];
}

OrientationStats orientation(std::span<const Vec3> axis, int bins) {
  if (bins < 1) throw InputError("orientation: need at least one histogram bin, got " + std::to_string(bins));
  OrientationStats s;
  s.count = static_cast<std::int64_t>(axis.size());
  s.bin_width_deg = 90.0 / bins;
  s.angle_histogram.assign(static_cast<std::size_t>(bins), 0.0);
  if (axis.empty()) return s;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  double sum_cos = 0.0, sum_p2 = 0.0;
  for (std::size_t i = 0; i < axis.size(); ++i) {
    const double len = norm(axis[i]);
    if (!(len > 0.0) || !std::isfinite(len))
      throw InputError("orientation: axis " + std::to_string(i) + " is zero or not finite");
    const Eigen::Vector3d a(axis[i].x / len, axis[i].y / len, axis[i].z / len);
    const double c = std::min(1.0, std::fabs(a.z()));
    sum_cos += c;
    sum_p2 += 1.5 * c * c - 0.5;
    q += 1.5 * a * a.transpose();
    const double theta = std::acos(c) * 180.0 / std::numbers::pi;
    const int bin = std::min(bins - 1, static_cast<int>(theta / s.bin_width_deg));
    s.angle_histogram[static_cast<std::size_t>(bin)] += 1.0;
  }
  const double n = static_cast<double>(axis.size());
  for (double& h : s.angle_histogram) h /= n;
  s.mean_abs_cos = sum_cos / n;
  s.vertical_order = sum_p2 / n;
  q = q / n - 0.5 * Eigen::Matrix3d::Identity();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(q);
  s.nematic_order = eig.eigenvalues()(2);
  Eigen::Vector3d d = eig.eigenvectors().col(2);
  if (d.z() < 0.0) d = -d;
  s.director = {d.x(), d.y(), d.z()};
  return s;
}

}  // namespace fluidbed::analysis
