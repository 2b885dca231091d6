#pragma once
// Zastawny et al. (2012) functional form for the shape-induced lift and the pitching torque of an
// isolated non-spherical particle, with the AR-4 spherocylinder coefficients of Mema & Padding
// (2020) Table 3 (docs/closures.md §5, §6; paper Eqs. 22-24, 27-29).
// Sources: M. Zastawny, G. Mallouppas, F. Zhao, B. van Wachem, IJMF 39 (2012) 227-239 (form);
// Table 3 fitted to the DNS of Sanjeevi & Padding (2017) and Sanjeevi et al. (2018).
//
//   C(Re, a) = (c1/Re^c2 + c3/Re^c4) sin(a)^(c5 + c6 Re^c7) cos(a)^(c8 + c9 Re^c10)
//   F_L = 1/2 C_L rho_f (pi/4) d_v^2 |w|^2 e_L        T = 1/2 C_T rho_f (pi/8) d_v^3 |w|^2 e_T
//
// a = phi, the incidence angle in [0, 90 deg] (incidence.hpp); F_L [N], T [N m]. The sin and cos
// exponents stay positive for Re >= 1e-10 with Table 3, so both vanish at 0 and 90 deg; the
// direction vectors are zero there (docs/closures.md §6). Validity [D]: the DNS behind Table 3 span
// 0.1 <= Re <= 2000 (the raw data of SKPsanjeevi/lb3d reach Re 2000), AR-4 only.
// Fit-quality caveats of docs/closures.md §5 (as printed): the torque is about 1.4x above the raw DNS at
// Re 300-1000, the lift 15-30 % above it, and the lift does not approach the Stokes-regime value.
#include <array>
#include <cmath>
#include <numbers>

#include "fluidbed/closures/geometry.hpp"
#include "fluidbed/closures/incidence.hpp"
#include "fluidbed/closures/numeric.hpp"
#include "fluidbed/closures/reynolds.hpp"
#include "fluidbed/closures/state.hpp"

namespace fluidbed::closures {

//! The ten coefficients c1..c10 (b1..b10 for lift) of the Zastawny form; c[0] is c1.
struct ZastawnyCoefficients {
  std::array<double, 10> c;
};

//! Table 3, lift (b1..b10), AR-4 spherocylinder.
inline constexpr ZastawnyCoefficients kZastawnyLiftTable3{
    {1.884, 0.1324, 0.001668, -0.8159, 0.8562, 0.003624, 0.6598, -0.2621, 0.8021, 0.04384}};
//! Table 3, torque (c1..c10), AR-4 spherocylinder.
inline constexpr ZastawnyCoefficients kZastawnyTorqueTable3{
    {-2.283, -0.01145, 4.09, -0.01395, 0.3406, 0.3609, 0.1355, 0.2356, 0.3612, 0.1358}};

inline constexpr double kZastawnyMinRe = 0.1;
inline constexpr double kZastawnyMaxRe = 2000.0;

//! C(Re, a) [-] from ln Re and ln sin a, ln cos a (log-domain powers; Re > 0, 0 < a < 90 deg).
template <class T>
T zastawny_coefficient_from_logs(const T& ln_re, const T& ln_sin, const T& ln_cos, const ZastawnyCoefficients& k) {
  using M = Ops<T>;
  const auto& c = k.c;
  const T amplitude = c[0] * M::exp(-c[1] * ln_re) + c[2] * M::exp(-c[3] * ln_re);
  const T sin_exponent = c[4] + c[5] * M::exp(c[6] * ln_re);
  const T cos_exponent = c[7] + c[8] * M::exp(c[9] * ln_re);
  return amplitude * M::exp(sin_exponent * ln_sin + cos_exponent * ln_cos);
}

//! C(Re, a) [-] (Eq. 24 / 29) for Re > 0 and a in [0, pi/2] [rad], as printed (double only).
inline double zastawny_coefficient(double re, double alpha, const ZastawnyCoefficients& k) {
  const auto& c = k.c;
  return (c[0] / std::pow(re, c[1]) + c[2] / std::pow(re, c[3])) *
         std::pow(std::sin(alpha), c[4] + c[5] * std::pow(re, c[6])) *
         std::pow(std::cos(alpha), c[7] + c[8] * std::pow(re, c[9]));
}

//! C(Re, 45 deg) [-] from ln Re: sin = cos = 1/sqrt(2), so sin^p cos^q = exp(-(p + q) ln(2) / 2).
template <class T>
T zastawny_coefficient_45(const T& ln_re, const ZastawnyCoefficients& k) {
  using M = Ops<T>;
  const auto& c = k.c;
  const T amplitude = c[0] * M::exp(-c[1] * ln_re) + c[2] * M::exp(-c[3] * ln_re);
  const T exponent = (c[4] + c[7]) + c[5] * M::exp(c[6] * ln_re) + c[8] * M::exp(c[9] * ln_re);
  return amplitude * M::exp((-0.5 * std::numbers::ln2) * exponent);
}

enum class ZastawnyKind { lift, torque };

//! lift / zastawny and torque / zastawny.
class ZastawnyModel {
 public:
  ZastawnyModel(ZastawnyKind kind, const ParticleShape& shape, ReynoldsBasis basis, const ZastawnyCoefficients& k)
      : kind_(kind), shape_(shape), basis_(basis), k_(k), shape_outside_(!shape.is_ar4()) {}

  template <class T>
  VectorOutput<T> evaluate(const FluidProperties& fluid, const ParticleState<T>& p) const {
    using M = Ops<T>;
    const Incidence<T> inc = incidence(p.axis, p.slip);
    const T s = basis_factor(basis_, p.fluid_fraction);
    const T re = reynolds_number(fluid.density, fluid.viscosity, shape_.equivalent_diameter, s, inc.slip_norm);
    const T positive_re = M::select(re > 0.0, re, 1.0);
    // ln sin = ln(sin^2) / 2, ln cos = ln(cos^2) / 2; any positive value where degenerate (output 0)
    const T ln_sin = 0.5 * M::log(M::select(inc.degenerate, 0.5, inc.sin2));
    const T ln_cos = 0.5 * M::log(M::select(inc.degenerate, 0.5, inc.cos2));
    const T coefficient = zastawny_coefficient_from_logs(M::log(positive_re), ln_sin, ln_cos, k_);
    const double dv = shape_.equivalent_diameter;
    const double reference = kind_ == ZastawnyKind::lift ? 0.5 * fluid.density * std::numbers::pi / 4.0 * dv * dv
                                                         : 0.5 * fluid.density * std::numbers::pi / 8.0 * dv * dv * dv;
    const T magnitude = reference * coefficient * inc.slip_norm * inc.slip_norm;
    const Vec3T<T> e = kind_ == ZastawnyKind::lift ? lift_direction(p.slip, inc) : torque_direction(inc);
    const MaskOf<T> re_outside = (re < kZastawnyMinRe) || (re > kZastawnyMaxRe);
    const MaskOf<T> outside = shape_outside_ ? M::all_lanes() : re_outside;
    return {scaled(magnitude, e), re, (inc.slip_norm > 0.0) && outside};
  }

 private:
  ZastawnyKind kind_;
  ParticleShape shape_;
  ReynoldsBasis basis_;
  ZastawnyCoefficients k_;
  bool shape_outside_;
};

}  // namespace fluidbed::closures
