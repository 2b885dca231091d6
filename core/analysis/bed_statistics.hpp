#pragma once
// Bed height and orientation statistics of a particle snapshot.
#include <cstdint>
#include <span>
#include <vector>

#include "common/vec3.hpp"

namespace fluidbed::analysis {

//! Bed height [m]: the height below which the fraction `fraction` of the particle centroids lie,
//! the nearest-rank quantile z_(k) of the sorted centroid heights with k = ceil(fraction N) (1-based).
//! With the default 0.99 a few particles thrown above the bed do not count. 0 for no particles.
//! Independent of the particle order.
double bed_height(std::span<const Vec3> position, double fraction = 0.99);

//! Orientation of rod axes relative to the vertical (z). The angle theta in [0, 90] degrees between
//! an axis and the vertical has cos theta = |a_z| / |a|.
struct OrientationStats {
  std::int64_t count = 0;
  double bin_width_deg = 0.0;
  std::vector<double> angle_histogram;  //!< fraction of rods per bin [k w, (k+1) w) of theta, the last bin closed at 90
  double mean_abs_cos = 0.0;            //!< <|cos theta|>: 1 all vertical, 0.5 isotropic, 0 all horizontal
  double vertical_order = 0.0;  //!< <P2(cos theta)> = <(3 cos^2 theta - 1)/2>: 1 vertical, 0 isotropic, -0.5 horizontal
  double nematic_order = 0.0;   //!< largest eigenvalue of Q = <(3 a a^T - I)/2>: 1 aligned, about 0 isotropic
  Vec3 director;                //!< its unit eigenvector (sign chosen with z >= 0)
};

//! Statistics of the axes (need not be normalised; zero vectors are an InputError). Sums run in the
//! order given: pass id-sorted axes for results that match between runs.
OrientationStats orientation(std::span<const Vec3> axis, int bins = 18);

}  // namespace fluidbed::analysis
