#pragma once
// Hölzer & Sommerfeld (2008) drag coefficient of non-spherical particles (docs/closures.md §1; paper
// Eqs. 11-14). Source: A. Hölzer, M. Sommerfeld, Powder Technol. 184 (2008) 361-365.
//
//   C_D = 8/(Re sqrt(Phi_par)) + 16/(Re sqrt(Phi)) + 3/(sqrt(Re) Phi^(3/4))
//         + 0.42 10^(0.4 (-log10 Phi)^0.2) / Phi_perp
//
//   Phi      = pi^(1/3) (6V)^(2/3) / A                      sphericity (geometry.hpp)
//   Phi_perp = A_e / A_perp(theta),  A_perp = pi d^2/4 + d L_rod |sin theta|      (Eq. 13, 1/4 restored)
//   Phi_par  = A_e / (A/2 - A_par(theta)),  A_par = pi d^2/4 + d L_rod |cos theta|  (Eq. 14, H&S definition)
//   A_e      = pi d_v^2 / 4
//
// Re is the particle Reynolds number with d_v (reynolds.hpp). Units: C_D and the sphericities are
// dimensionless; areas m^2. Validity: no fitted range is given by docs/closures.md (the correlation is
// shape-general and meant for Stokes to Newton regimes), so nothing is counted as outside.
// A sphere uses Phi = Phi_par = Phi_perp = 1 exactly (the Phi = 1 round-off trap: the Newton term
// has an infinite slope at Phi = 1), and any Phi >= 1 gives the Newton term 0.42 exactly.
// Variants (docs/closures.md §1): the natural log in the Newton term (a Basilisk utility; 11 % larger at
// Phi = 0.779) and the exact mean lengthwise projection A_par = pi d^2/4 + d L_rod (2/pi) E(sin theta).
//
// The drag force F_D = beta w with beta = 1/2 C_D rho_f (pi/4) d_v^2 |w| (Eq. 9 without the voidage
// factor, which the host multiplies in), evaluated as beta = (pi/8) mu_f d_v (C_D Re) / s so that it
// stays finite as Re -> 0 (s: the Reynolds basis factor).
#include <cmath>
#include <numbers>

#include "fluidbed/closures/geometry.hpp"
#include "fluidbed/closures/incidence.hpp"
#include "fluidbed/closures/numeric.hpp"
#include "fluidbed/closures/reynolds.hpp"
#include "fluidbed/closures/state.hpp"

namespace fluidbed::closures {

enum class NewtonLog { decadic, natural };
enum class LengthwiseArea { cosine, exact_mean };

//! Options of docs/closures.md §1; the defaults are the paper's and H&S's.
struct HoelzerSommerfeldOptions {
  NewtonLog newton_log = NewtonLog::decadic;
  LengthwiseArea lengthwise_area = LengthwiseArea::cosine;
};

//! Complete elliptic integral of the second kind E(k) = int_0^{pi/2} sqrt(1 - k^2 sin^2 t) dt, from
//! k and k' = sqrt(1 - k^2) (both given, so that k' needs no cancellation), by the arithmetic-
//! geometric mean: E = K (1 - sum_n 2^(n-1) c_n^2), K = pi / (2 AGM(1, k')). 16 steps converge for
//! every k' >= 1e-308; k' = 0 is E = 1 exactly.
template <class T>
T complete_elliptic_e(const T& k, const T& k_complement) {
  using M = Ops<T>;
  T a = M::splat(1.0);
  T b = k_complement;
  T sum = 0.5 * k * k;
  double weight = 0.5;
  for (int n = 1; n <= 16; ++n) {
    const T c = 0.5 * (a - b);
    const T a_next = 0.5 * (a + b);
    b = M::sqrt(a * b);
    a = a_next;
    weight *= 2.0;
    sum = sum + weight * c * c;
  }
  const T e = (std::numbers::pi / 2.0) / a * (1.0 - sum);
  return M::select(k_complement == 0.0, 1.0, e);
}

//! The Newton term 0.42 10^(0.4 (-log Phi)^0.2) [-]; exactly 0.42 for Phi >= 1.
inline double hoelzer_sommerfeld_newton_term(double phi, NewtonLog log = NewtonLog::decadic) noexcept {
  if (phi >= 1.0) return 0.42;
  const double lg = log == NewtonLog::decadic ? std::log10(phi) : std::log(phi);
  return 0.42 * std::pow(10.0, 0.4 * std::pow(-lg, 0.2));
}

//! Projected areas and sphericities of a shape at incidence theta (docs/closures.md §1).
struct HoelzerSommerfeldSphericities {
  double sphericity;  //!< Phi
  double lengthwise;  //!< Phi_par
  double crosswise;   //!< Phi_perp
};

inline HoelzerSommerfeldSphericities hoelzer_sommerfeld_sphericities(const ParticleShape& shape, double theta,
                                                                     LengthwiseArea area = LengthwiseArea::cosine) {
  if (shape.sphere) return {1.0, 1.0, 1.0};
  const double d = shape.diameter;
  const double end = std::numbers::pi * d * d / 4.0;
  const double a_e = std::numbers::pi * shape.equivalent_diameter * shape.equivalent_diameter / 4.0;
  const double s = std::fabs(std::sin(theta)), c = std::fabs(std::cos(theta));
  const double a_perp = end + d * shape.rod_length * s;
  const double mean = area == LengthwiseArea::cosine ? c : 2.0 / std::numbers::pi * complete_elliptic_e(s, c);
  const double a_par = end + d * shape.rod_length * mean;
  return {shape.sphericity, a_e / (shape.surface / 2.0 - a_par), a_e / a_perp};
}

//! C_D (Eq. 11) [-] at Re > 0 from the three sphericities.
inline double hoelzer_sommerfeld_drag_coefficient(double re, double phi, double phi_par, double phi_perp,
                                                  NewtonLog log = NewtonLog::decadic) noexcept {
  return 8.0 / (re * std::sqrt(phi_par)) + 16.0 / (re * std::sqrt(phi)) + 3.0 / (std::sqrt(re) * std::pow(phi, 0.75)) +
         hoelzer_sommerfeld_newton_term(phi, log) / phi_perp;
}

//! drag / hoelzer_sommerfeld: beta_isolated [kg/s] and its Re, for one shape.
class HoelzerSommerfeldDrag {
 public:
  HoelzerSommerfeldDrag(const ParticleShape& shape, ReynoldsBasis basis, HoelzerSommerfeldOptions options = {})
      : shape_(shape), basis_(basis), options_(options) {
    const double d = shape.diameter;
    const double a_e = std::numbers::pi * shape.equivalent_diameter * shape.equivalent_diameter / 4.0;
    inv_area_e_ = 1.0 / a_e;
    end_area_ = std::numbers::pi * d * d / 4.0;
    side_area_ = d * shape.rod_length;
    half_surface_ = shape.surface / 2.0;
    inv_sqrt_phi_ = 1.0 / std::sqrt(shape.sphericity);
    inv_phi_34_ = 1.0 / std::pow(shape.sphericity, 0.75);
    newton_ = hoelzer_sommerfeld_newton_term(shape.sphericity, options.newton_log);
    if (shape.sphere) inv_sqrt_phi_ = inv_phi_34_ = 1.0;
  }

  const ParticleShape& shape() const noexcept { return shape_; }
  ReynoldsBasis basis() const noexcept { return basis_; }

  template <class T>
  DragOutput<T> evaluate(const FluidProperties& fluid, const ParticleState<T>& p) const {
    using M = Ops<T>;
    const T slip_norm = norm(p.slip);
    const T s = basis_factor(basis_, p.fluid_fraction);
    const T re = reynolds_number(fluid.density, fluid.viscosity, shape_.equivalent_diameter, s, slip_norm);
    T inv_sqrt_phi_par = M::splat(1.0), inv_phi_perp = M::splat(1.0);
    if (!shape_.sphere) {
      const Incidence<T> inc = incidence(p.axis, p.slip);
      // 1/Phi_perp = A_perp / A_e and 1/sqrt(Phi_par) = sqrt((A/2 - A_par) / A_e)
      const T sin_theta = sin_phi(inc), cos_theta = cos_phi(inc);
      inv_phi_perp = (end_area_ + side_area_ * sin_theta) * inv_area_e_;
      const T mean = options_.lengthwise_area == LengthwiseArea::cosine
                         ? cos_theta
                         : T((2.0 / std::numbers::pi) * complete_elliptic_e(sin_theta, cos_theta));
      inv_sqrt_phi_par = M::sqrt((half_surface_ - end_area_ - side_area_ * mean) * inv_area_e_);
    }
    // C_D Re = 8/sqrt(Phi_par) + 16/sqrt(Phi) + 3 sqrt(Re)/Phi^(3/4) + N Re / Phi_perp
    const T cd_re =
        8.0 * inv_sqrt_phi_par + 16.0 * inv_sqrt_phi_ + (3.0 * inv_phi_34_) * M::sqrt(re) + newton_ * re * inv_phi_perp;
    const T beta = (std::numbers::pi / 8.0 * fluid.viscosity * shape_.equivalent_diameter) * cd_re / s;
    return {M::select(slip_norm == 0.0, 0.0, beta), re, M::no_lanes()};  // no fitted range: never outside
  }

 private:
  ParticleShape shape_;
  ReynoldsBasis basis_;
  HoelzerSommerfeldOptions options_;
  double inv_area_e_ = 0, end_area_ = 0, side_area_ = 0, half_surface_ = 0;
  double inv_sqrt_phi_ = 1, inv_phi_34_ = 1, newton_ = 0.42;
};

}  // namespace fluidbed::closures
