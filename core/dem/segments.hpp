#pragma once
// Closest points of two line segments (the axes of two spherocylinders), docs/numerics.md §4.1 after
// Vega & Lago (1994), made robust: both candidate edges of the parameter rectangle are tried and
// the shorter kept (exact for the convex quadratic on a rectangle), and near-parallel axes
// (D = 1 - (u_i.u_j)^2 <= 1e-10) take the midpoint of the overlap of their projections, which is
// continuous, centred and torque-neutral. A sphere is a segment of half-length 0.
#include <algorithm>
#include <cmath>

#include "common/vec3.hpp"

namespace fluidbed::dem {

//! Segment i is r_i + s u_i, |s| <= a_i; segment j is r_j + t u_j, |t| <= a_j (u unit vectors).
struct SegmentParameters {
  double s = 0.0;  //!< on segment i [m]
  double t = 0.0;  //!< on segment j [m]
};

//! Below this value of D = 1 - c^2 the axes count as parallel.
inline constexpr double kParallelLimit = 1e-10;

namespace detail {
inline double clamp_to(double x, double a) { return std::clamp(x, -a, a); }
//! |r + t u_j - s u_i|^2, expanded, with r = r_j - r_i.
inline double distance2(double r2, double p, double q, double c, double s, double t) {
  return r2 + s * s + t * t - 2.0 * s * p + 2.0 * t * q - 2.0 * s * t * c;
}
}  // namespace detail

//! Closest points for r = r_j - r_i (both segments centred at r_i and r_j).
inline SegmentParameters closest_points(const Vec3& r, const Vec3& u_i, double a_i, const Vec3& u_j, double a_j) {
  using detail::clamp_to;
  const double c = dot(u_i, u_j), p = dot(r, u_i), q = dot(r, u_j);
  const double D = 1.0 - c * c;
  if (D > kParallelLimit) {
    const double s0 = (p - c * q) / D, t0 = (c * p - q) / D;
    if (std::abs(s0) <= a_i && std::abs(t0) <= a_j) return {s0, t0};
    // Edge 1: clamp s, project t, re-project s. Edge 2: clamp t, project s, re-project t.
    double s1 = clamp_to(s0, a_i);
    const double t1 = clamp_to(c * s1 - q, a_j);
    s1 = clamp_to(p + c * t1, a_i);
    double t2 = clamp_to(t0, a_j);
    const double s2 = clamp_to(p + c * t2, a_i);
    t2 = clamp_to(c * s2 - q, a_j);
    const double r2 = dot(r, r);
    if (detail::distance2(r2, p, q, c, s1, t1) <= detail::distance2(r2, p, q, c, s2, t2)) return {s1, t1};
    return {s2, t2};
  }
  // Parallel (or anti-parallel): segment j projects onto axis i as [p - a_j, p + a_j].
  const double lo = std::max(-a_i, p - a_j), hi = std::min(a_i, p + a_j);
  double s;
  if (lo <= hi)
    s = 0.5 * (lo + hi);
  else
    s = p > 0.0 ? a_i : -a_i;
  return {s, clamp_to(c * s - q, a_j)};
}

//! Parameter of the point of segment r_i + s u_i, |s| <= a, closest to x (sphere-rod contacts).
inline double closest_point_on_segment(const Vec3& x, const Vec3& r_i, const Vec3& u_i, double a) {
  return detail::clamp_to(dot(x - r_i, u_i), a);
}

//! Distance between the two segments.
inline double segment_distance(const Vec3& r_i, const Vec3& u_i, double a_i, const Vec3& r_j, const Vec3& u_j,
                               double a_j) {
  const Vec3 r = r_j - r_i;
  const auto cp = closest_points(r, u_i, a_i, u_j, a_j);
  return norm(r + cp.t * u_j - cp.s * u_i);
}

//! A unit vector normal to u (u unit): the fallback contact normal when two axes intersect.
inline Vec3 any_normal(const Vec3& u) {
  const Vec3 trial = std::abs(u.x) < 0.9 ? Vec3{1.0, 0.0, 0.0} : Vec3{0.0, 1.0, 0.0};
  const Vec3 n = cross(u, trial);
  return n / norm(n);
}

}  // namespace fluidbed::dem
