#pragma once
// Sanjeevi, Kuipers & Padding (2018) isolated-particle drag and Sanjeevi & Padding (2020)
// multi-particle drag, lift and torque of the AR-4 spherocylinder (docs/closures.md §3, §4; paper
// Eqs. 15-21, 25-26, 30-33, Tables 2 and 4).
// Sources: S.K.P. Sanjeevi, J.A.M. Kuipers, J.T. Padding, Int. J. Multiphase Flow 106 (2018)
// 325-337; S.K.P. Sanjeevi, J.T. Padding, AIChE J. 66(6) (2020) e16951 (arXiv:1903.08164).
//
// Isolated particle (Eq. 19, the minus sign of exp(-a4 Re) confirmed against the raw DNS [V]):
//   C_d,isol = (a1/Re + a2/Re^a3) exp(-a4 Re) + a5 [1 - exp(-a4 Re)],   F_d,isol = C_d,isol Re / 24
// Multi-particle, per orientation phi = 0 and 90 deg (Eqs. 17, 20, 21):
//   Fbar_D(Re, es) = F_d,isol (1 - es)^2 + a sqrt(es) (1 - es)^2 + b es / (1 - es)^2
//                    + Re^c es^d [e (1 - es) + f es^3 / (1 - es)] + g es (1 - es)^2 Re
//   Fbar_D,phi = Fbar_D,0 + (Fbar_D,90 - Fbar_D,0) sin^2 phi                     (Eq. 16)
//   drag:   F_D = 3 pi mu_f d_v Fbar_D,phi s w                        -> beta = 3 pi mu_f d_v Fbar_D,phi s
//   lift:   F_L = 3 pi mu_f d_v (Fbar_D,90 - Fbar_D,0) sin phi cos phi s |w| e_L   (Eqs. 25, 26)
//   torque: T   = 2 pi mu_f d_v^2 T_P,mag sin phi cos phi s |w| e_T               (Eqs. 30, 31)
//           T_P,mag = T_p,isol (1 - es)^2 + Re^a es^b [c (1 - es) + d es^3/(1 - es)] + e es (1 - es)^2 Re
//           T_p,isol(Re) = (Re/16) C_T^Zastawny(Re, 45 deg)   (decision [D] of docs/closures.md §4)
// es = eps_s = 1 - eps_f, s = the Reynolds basis factor (superficial eps_f by default, decision [D]).
// Units: the F-bar and T-bar are dimensionless, beta kg/s, F N, T N m.
// Validity: isolated 0.1 <= Re <= 2000 [D, the DNS range]; multi-particle 0.1 <= Re <= 1000 and
// 0.1 <= eps_s <= 0.5 (AIChE J. abstract); AR-4 only. At eps_s = 0 the multi-particle forms reduce
// exactly to the isolated ones (es^d is taken as its limit 0, not exp(d ln 0)).
// Open points (docs/closures.md §4 [?]): e_90 = f_90 = 11.12 as printed, possibly an OCR duplication;
// both are parameters.
#include <cmath>
#include <numbers>

#include "fluidbed/closures/geometry.hpp"
#include "fluidbed/closures/incidence.hpp"
#include "fluidbed/closures/numeric.hpp"
#include "fluidbed/closures/reynolds.hpp"
#include "fluidbed/closures/state.hpp"
#include "fluidbed/closures/zastawny.hpp"

namespace fluidbed::closures {

//! One orientation of Table 2: a..g of Eqs. 20-21 and a1..a5 of Eq. 19.
struct SanjeeviCoefficients {
  double a, b, c, d, e, f, g;
  double a1, a2, a3, a4, a5;
};

//! Table 2 as printed (e_90 = f_90 = 11.12 [?]).
struct SanjeeviDragTable {
  SanjeeviCoefficients phi0{2.0, 11.3, 0.69, 0.77, 0.42, 4.84, 0.0, 24.48, 3.965, 0.41, 0.0005, 0.15};
  SanjeeviCoefficients phi90{3.0, 17.2, 0.79, 3.0, 11.12, 11.12, 0.57, 31.89, 5.519, 0.229, 0.0032, 1.089};
};

//! Table 4 (Eq. 33).
struct SanjeeviTorqueCoefficients {
  double a = 0.82, b = 1.44, c = 1.07, d = 5.48, e = 0.223;
};

inline constexpr double kSanjeeviIsolatedMinRe = 0.1;
inline constexpr double kSanjeeviIsolatedMaxRe = 2000.0;
inline constexpr double kSanjeeviMultiMinRe = 0.1;
inline constexpr double kSanjeeviMultiMaxRe = 1000.0;
inline constexpr double kSanjeeviMinSolids = 0.1;
inline constexpr double kSanjeeviMaxSolids = 0.5;

//! C_d,isol (Eq. 19) [-], as printed, Re > 0.
inline double sanjeevi_isolated_drag_coefficient(double re, const SanjeeviCoefficients& k) {
  const double decay = std::exp(-k.a4 * re);
  return (k.a1 / re + k.a2 / std::pow(re, k.a3)) * decay + k.a5 * (1.0 - decay);
}

//! C_d,isol Re [-] from Re and ln Re: (a1 + a2 Re^(1 - a3)) exp(-a4 Re) + a5 Re (1 - exp(-a4 Re)),
//! finite as Re -> 0 (-> a1).
template <class T>
T sanjeevi_isolated_cd_re(const T& re, const T& ln_re, const SanjeeviCoefficients& k) {
  using M = Ops<T>;
  const T decay = M::exp(-k.a4 * re);
  return (k.a1 + k.a2 * M::exp((1.0 - k.a3) * ln_re)) * decay + k.a5 * re * (1.0 - decay);
}

//! The solids-fraction pieces shared by both orientations and by drag, lift and torque.
template <class T>
struct SolidsTerms {
  T es;            //!< eps_s = 1 - eps_f
  T ln_es;         //!< ln eps_s where eps_s > 0, else 0
  MaskOf<T> some;  //!< eps_s > 0
  T sqrt_es;
  T one_minus;  //!< 1 - eps_s = eps_f
  T one_minus_sq;
  T inv_one_minus;  //!< 1 / (1 - eps_s)

  explicit SolidsTerms(const T& fluid_fraction)
      : es(1.0 - fluid_fraction),
        ln_es(Ops<T>::log(Ops<T>::select(es > 0.0, es, 1.0))),
        some(es > 0.0),
        sqrt_es(Ops<T>::sqrt(Ops<T>::max(es, Ops<T>::splat(0.0)))),
        one_minus(fluid_fraction),
        one_minus_sq(fluid_fraction * fluid_fraction),
        inv_one_minus(1.0 / fluid_fraction) {}

  //! Re^p es^q from ln Re, with es^q at es = 0 as its limit (0 for q > 0, 1 for q = 0).
  T re_es_power(const T& ln_re, double p, double q) const {
    using M = Ops<T>;
    const double at_zero = q > 0 ? 0.0 : (q == 0 ? 1.0 : HUGE_VAL);
    return M::exp(p * ln_re + q * ln_es) * M::select(some, 1.0, at_zero);
  }
};

//! Fbar_D(Re, eps_s) (Eq. 17) [-] for one orientation, Re > 0.
template <class T>
T sanjeevi_normalised_drag(const T& re, const T& ln_re, const SolidsTerms<T>& st, const SanjeeviCoefficients& k) {
  const T f_isol = sanjeevi_isolated_cd_re(re, ln_re, k) * (1.0 / 24.0);
  const T f_es = k.a * st.sqrt_es * st.one_minus_sq + k.b * st.es * (st.inv_one_minus * st.inv_one_minus);
  const T f_re_es =
      st.re_es_power(ln_re, k.c, k.d) * (k.e * st.one_minus + k.f * st.es * st.es * st.es * st.inv_one_minus) +
      k.g * st.es * st.one_minus_sq * re;
  return f_isol * st.one_minus_sq + f_es + f_re_es;
}

//! Fbar_D(Re, eps_s) [-] for one orientation (double convenience).
inline double sanjeevi_normalised_drag(double re, double solids_fraction, const SanjeeviCoefficients& k) {
  return sanjeevi_normalised_drag(re, std::log(re), SolidsTerms<double>(1.0 - solids_fraction), k);
}

//! T_p,isol(Re) = (Re/16) C_T^Zastawny(Re, 45 deg) [-] with Table 3 (docs/closures.md §4 decision [D]).
template <class T>
T sanjeevi_isolated_torque(const T& re, const T& ln_re) {
  return re * (1.0 / 16.0) * zastawny_coefficient_45(ln_re, kZastawnyTorqueTable3);
}

//! T_P,mag(Re, eps_s) (Eqs. 32-33) [-].
template <class T>
T sanjeevi_torque_magnitude(const T& re, const T& ln_re, const SolidsTerms<T>& st,
                            const SanjeeviTorqueCoefficients& k) {
  const T t_re_es =
      st.re_es_power(ln_re, k.a, k.b) * (k.c * st.one_minus + k.d * st.es * st.es * st.es * st.inv_one_minus) +
      k.e * st.es * st.one_minus_sq * re;
  return sanjeevi_isolated_torque(re, ln_re) * st.one_minus_sq + t_re_es;
}

//! Shared set-up of the four Sanjeevi models: shape, basis, Re and ln Re.
class SanjeeviBase {
 public:
  SanjeeviBase(const ParticleShape& shape, ReynoldsBasis basis)
      : shape_(shape), basis_(basis), shape_outside_(!shape.is_ar4()) {}
  const ParticleShape& shape() const noexcept { return shape_; }

 protected:
  template <class T>
  struct Common {
    Incidence<T> inc;
    T s, re, ln_re;
  };
  template <class T>
  Common<T> common(const FluidProperties& fluid, const ParticleState<T>& p) const {
    using M = Ops<T>;
    Common<T> c{incidence(p.axis, p.slip), basis_factor(basis_, p.fluid_fraction), M::splat(0.0), M::splat(0.0)};
    c.re = reynolds_number(fluid.density, fluid.viscosity, shape_.equivalent_diameter, c.s, c.inc.slip_norm);
    c.ln_re = M::log(M::select(c.re > 0.0, c.re, 1.0));
    return c;
  }
  template <class T>
  MaskOf<T> outside(const T& slip_norm, const MaskOf<T>& range_outside) const {
    const MaskOf<T> o = shape_outside_ ? Ops<T>::all_lanes() : range_outside;
    return (slip_norm > 0.0) && o;
  }
  template <class T>
  MaskOf<T> outside_multi(const T& slip_norm, const T& re, const T& es) const {
    return outside<T>(slip_norm, (re < kSanjeeviMultiMinRe) || (re > kSanjeeviMultiMaxRe) ||
                                     (es < kSanjeeviMinSolids) || (es > kSanjeeviMaxSolids));
  }

  ParticleShape shape_;
  ReynoldsBasis basis_;
  bool shape_outside_;
};

//! drag / sanjeevi_padding_sp: beta_isolated = 1/2 C_D rho_f (pi/4) d_v^2 |w| with the sin^2
//! interpolation of C_d,isol between 0 and 90 deg, as (pi/8) mu_f d_v (C_D Re) / s.
class SanjeeviSingleParticleDrag : public SanjeeviBase {
 public:
  SanjeeviSingleParticleDrag(const ParticleShape& shape, ReynoldsBasis basis, const SanjeeviDragTable& table = {})
      : SanjeeviBase(shape, basis), table_(table) {}

  template <class T>
  DragOutput<T> evaluate(const FluidProperties& fluid, const ParticleState<T>& p) const {
    using M = Ops<T>;
    const Common<T> c = common(fluid, p);
    const T cd_re_0 = sanjeevi_isolated_cd_re(c.re, c.ln_re, table_.phi0);
    const T cd_re_90 = sanjeevi_isolated_cd_re(c.re, c.ln_re, table_.phi90);
    const T cd_re = cd_re_0 + (cd_re_90 - cd_re_0) * c.inc.sin2;
    const T beta = (std::numbers::pi / 8.0 * fluid.viscosity * shape_.equivalent_diameter) * cd_re / c.s;
    return {M::select(c.inc.slip_norm == 0.0, 0.0, beta), c.re,
            outside<T>(c.inc.slip_norm, (c.re < kSanjeeviIsolatedMinRe) || (c.re > kSanjeeviIsolatedMaxRe))};
  }

 private:
  SanjeeviDragTable table_;
};

//! drag / sanjeevi_padding_mp: beta = 3 pi mu_f d_v Fbar_D,phi s.
class SanjeeviMultiParticleDrag : public SanjeeviBase {
 public:
  SanjeeviMultiParticleDrag(const ParticleShape& shape, ReynoldsBasis basis, const SanjeeviDragTable& table = {})
      : SanjeeviBase(shape, basis), table_(table) {}

  template <class T>
  DragOutput<T> evaluate(const FluidProperties& fluid, const ParticleState<T>& p) const {
    using M = Ops<T>;
    const Common<T> c = common(fluid, p);
    const SolidsTerms<T> st(p.fluid_fraction);
    const T f0 = sanjeevi_normalised_drag(c.re, c.ln_re, st, table_.phi0);
    const T f90 = sanjeevi_normalised_drag(c.re, c.ln_re, st, table_.phi90);
    const T f_phi = f0 + (f90 - f0) * c.inc.sin2;
    const T beta = (3.0 * std::numbers::pi * fluid.viscosity * shape_.equivalent_diameter) * f_phi * c.s;
    return {M::select(c.inc.slip_norm == 0.0, 0.0, beta), c.re, outside_multi(c.inc.slip_norm, c.re, st.es)};
  }

 private:
  SanjeeviDragTable table_;
};

//! lift / sanjeevi_padding_mp: F_L = 3 pi mu_f d_v (Fbar_D,90 - Fbar_D,0) sin phi cos phi s |w| e_L.
class SanjeeviMultiParticleLift : public SanjeeviBase {
 public:
  SanjeeviMultiParticleLift(const ParticleShape& shape, ReynoldsBasis basis, const SanjeeviDragTable& table = {})
      : SanjeeviBase(shape, basis), table_(table) {}

  template <class T>
  VectorOutput<T> evaluate(const FluidProperties& fluid, const ParticleState<T>& p) const {
    const Common<T> c = common(fluid, p);
    const SolidsTerms<T> st(p.fluid_fraction);
    const T f0 = sanjeevi_normalised_drag(c.re, c.ln_re, st, table_.phi0);
    const T f90 = sanjeevi_normalised_drag(c.re, c.ln_re, st, table_.phi90);
    // F_L = 3 pi mu_f d_v (Fbar_D,90 - Fbar_D,0) s (|w| sin phi cos phi e_L)
    const T magnitude = (3.0 * std::numbers::pi * fluid.viscosity * shape_.equivalent_diameter) * (f90 - f0) * c.s;
    return {scaled(magnitude, lift_direction_sin_cos_slip(p.slip, c.inc)), c.re,
            outside_multi(c.inc.slip_norm, c.re, st.es)};
  }

 private:
  SanjeeviDragTable table_;
};

//! torque / sanjeevi_padding_mp: T = 2 pi mu_f d_v^2 T_P,mag sin phi cos phi s |w| e_T.
class SanjeeviMultiParticleTorque : public SanjeeviBase {
 public:
  SanjeeviMultiParticleTorque(const ParticleShape& shape, ReynoldsBasis basis, const SanjeeviTorqueCoefficients& k = {})
      : SanjeeviBase(shape, basis), k_(k) {}

  template <class T>
  VectorOutput<T> evaluate(const FluidProperties& fluid, const ParticleState<T>& p) const {
    const Common<T> c = common(fluid, p);
    const SolidsTerms<T> st(p.fluid_fraction);
    const double dv = shape_.equivalent_diameter;
    // T = 2 pi mu_f d_v^2 T_P,mag s |w| (sin phi cos phi e_T)
    const T magnitude = (2.0 * std::numbers::pi * fluid.viscosity * dv * dv) *
                        sanjeevi_torque_magnitude(c.re, c.ln_re, st, k_) * c.s * c.inc.slip_norm;
    return {scaled(magnitude, torque_direction_sin_cos(c.inc)), c.re, outside_multi(c.inc.slip_norm, c.re, st.es)};
  }

 private:
  SanjeeviTorqueCoefficients k_;
};

}  // namespace fluidbed::closures
