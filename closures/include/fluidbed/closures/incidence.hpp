#pragma once
// Incidence angle and the lift and torque direction vectors (docs/closures.md §0 and §6; paper Eqs. 23, 28).
//
// phi = atan2(|u x w|, |u . w|) in [0, pi/2] is the angle between the particle axis u and the slip
// w = v_f - v_p, folded so that u and -u (and theta, 180 deg - theta) give the same result. The
// formulas need only sin and cos of phi, which are those of the atan2 angle exactly:
//   sin^2 phi = |u x w|^2 / n^2,  cos^2 phi = (u . w)^2 / n^2,  n^2 = |u x w|^2 + (u . w)^2 = |u|^2 |w|^2
// (Lagrange's identity), all from the same u . w and u x w as the directions, so no sign can flip
// between magnitude and direction.
//
//   e_L = sign(u.w) ((u x w) x w) / |(u x w) x w| = sign(u.w) ((u x w) x w) / (|u x w| |w|)
//   e_T = sign(w.u) (w x u) / |w x u|              = -sign(u.w) (u x w) / |u x w|
//
// For the multi-particle forms, whose magnitudes carry sin phi cos phi, the products need no root:
//   |w| sin phi cos phi e_L = (u.w) ((u x w) x w) / n^2,   sin phi cos phi e_T = -(u.w) (u x w) / n^2.
// u x w and u . w are evaluated with error-free FMA transformations (numeric.hpp): near 0 and 90 deg
// they cancel, and the plain forms would carry relative errors of 1e-16 / sin(phi) or 1e-16 / cos(phi)
// into the magnitudes and directions (1e-8 at phi = 1e-8 rad). (u x w) x w is the double cross
// product of the accurate u x w, not w (u.w) - u |w|^2, which subtracts two nearly equal vectors at
// small phi.
//
// Degenerate cases (zero slip; u parallel to w, |u x w| <= tol n; u normal to w, |u . w| <= tol n;
// tol = 1e-12) have lift and torque magnitudes that vanish, so the vectors are zero there.
#include <cmath>

#include "fluidbed/closures/numeric.hpp"

namespace fluidbed::closures {

//! Relative tolerance of the degenerate directions (docs/closures.md §6).
inline constexpr double kDirectionTolerance = 1e-12;

template <class T>
struct Incidence {
  T slip_norm;               //!< |w| [m/s]
  T sin2;                    //!< sin^2 phi in [0, 1]
  T cos2;                    //!< cos^2 phi in [0, 1]
  T axis_dot_slip;           //!< u . w [m/s]
  T cross2;                  //!< |u x w|^2 [m^2/s^2]
  T inv_n2;                  //!< 1 / (|u|^2 |w|^2), 0 where that is 0 [s^2/m^2]
  Vec3T<T> axis_cross_slip;  //!< u x w [m/s]
  MaskOf<T> degenerate;      //!< zero slip, or u parallel or normal to w: lift and torque are zero
};

//! The pieces of the angle and the directions. A zero axis or zero slip gives phi = 0 (sin 0,
//! cos 1) and degenerate.
template <class T>
Incidence<T> incidence(const Vec3T<T>& axis, const Vec3T<T>& slip) {
  using M = Ops<T>;
  Incidence<T> r;
  const T w2 = squared_norm(slip);
  r.slip_norm = M::sqrt(w2);
  r.axis_cross_slip = accurate_cross(axis, slip);
  r.axis_dot_slip = accurate_dot(axis, slip);
  r.cross2 = squared_norm(r.axis_cross_slip);
  const T d2 = r.axis_dot_slip * r.axis_dot_slip;
  const T n2 = r.cross2 + d2;
  const MaskOf<T> zero = n2 == 0.0;
  r.inv_n2 = M::select(zero, 0.0, 1.0 / M::select(zero, 1.0, n2));
  r.sin2 = r.cross2 * r.inv_n2;
  r.cos2 = M::select(zero, 1.0, d2 * r.inv_n2);
  const T tol2 = (kDirectionTolerance * kDirectionTolerance) * n2;
  r.degenerate = zero || (w2 == 0.0) || (r.cross2 <= tol2) || (d2 <= tol2);
  return r;
}

//! sin phi and cos phi (for the forms that are linear in them).
template <class T>
T sin_phi(const Incidence<T>& inc) {
  return Ops<T>::sqrt(inc.sin2);
}
template <class T>
T cos_phi(const Incidence<T>& inc) {
  return Ops<T>::sqrt(inc.cos2);
}

//! Unit lift direction e_L (Eq. 23) where not degenerate; zero where degenerate.
template <class T>
Vec3T<T> lift_direction(const Vec3T<T>& slip, const Incidence<T>& inc) {
  using M = Ops<T>;
  const T denominator = M::select(inc.degenerate, 1.0, M::sqrt(inc.cross2) * inc.slip_norm);
  const T sign = M::select(inc.axis_dot_slip >= 0.0, 1.0, -1.0);
  const T s = M::select(inc.degenerate, 0.0, sign / denominator);
  return scaled(s, cross(inc.axis_cross_slip, slip));
}

//! Unit torque direction e_T (Eq. 28) where not degenerate; zero where degenerate.
template <class T>
Vec3T<T> torque_direction(const Incidence<T>& inc) {
  using M = Ops<T>;
  const T denominator = M::select(inc.degenerate, 1.0, M::sqrt(inc.cross2));
  const T sign = M::select(inc.axis_dot_slip >= 0.0, -1.0, 1.0);
  const T s = M::select(inc.degenerate, 0.0, sign / denominator);
  return scaled(s, inc.axis_cross_slip);
}

//! |w| sin phi cos phi e_L = (u.w) ((u x w) x w) / n^2 [m/s] (zero where degenerate).
template <class T>
Vec3T<T> lift_direction_sin_cos_slip(const Vec3T<T>& slip, const Incidence<T>& inc) {
  using M = Ops<T>;
  const T s = M::select(inc.degenerate, 0.0, inc.axis_dot_slip * inc.inv_n2);
  return scaled(s, cross(inc.axis_cross_slip, slip));
}

//! sin phi cos phi e_T [-] (zero where degenerate).
template <class T>
Vec3T<T> torque_direction_sin_cos(const Incidence<T>& inc) {
  using M = Ops<T>;
  const T s = M::select(inc.degenerate, 0.0, -inc.axis_dot_slip * inc.inv_n2);
  return scaled(s, inc.axis_cross_slip);
}

//! The incidence angle phi = atan2(|u x w|, |u . w|) [rad], in [0, pi/2] (reported by `closure eval`).
inline double incidence_angle(const Vec3T<double>& axis, const Vec3T<double>& slip) {
  return std::atan2(norm(accurate_cross(axis, slip)), std::fabs(accurate_dot(axis, slip)));
}

}  // namespace fluidbed::closures
