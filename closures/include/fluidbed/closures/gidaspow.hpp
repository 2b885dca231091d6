#pragma once
// Gidaspow (1994) drag: Ergun below a switch fluid fraction (0.8), Wen & Yu above (docs/closures.md §10).
// Source: D. Gidaspow, Multiphase Flow and Fluidization, Academic Press (1994); S. Ergun, Chem.
// Eng. Prog. 48 (1952) 89; C.Y. Wen, Y.H. Yu, Chem. Eng. Prog. Symp. Ser. 62 (1966) 100.
//
//   eps_f <  switch:  beta_cell = 150 eps_s^2 mu_f / (eps_f d_v^2) + 1.75 eps_s rho_f |w| / d_v
//   eps_f >= switch:  beta_cell = 3/4 C_D eps_s eps_f rho_f |w| eps_f^-2.65 / d_v,
//                     C_D = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, else 0.44,  Re = eps_f rho_f d_v |w| / mu_f
//   beta = beta_cell V_p / eps_s  [kg/s],  F_D = beta w  (w the interstitial slip)
//
// Evaluated in divided form, finite as eps_s -> 0 and Re -> 0:
//   Ergun:  beta = V_p [150 eps_s mu_f / (eps_f d_v^2) + 1.75 rho_f |w| / d_v]
//   Wen-Yu: beta = V_p 3/4 (C_D Re) mu_f eps_f^-2.65 / d_v^2
// With the model-A pressure force this reproduces Ergun's fixed-bed pressure drop exactly
// (-dp/dz = beta_cell |w| / eps_f). The jump at the switch is the model's own.
// Validity: spheres (d_v is used for other shapes, and those particles are counted as outside).
#include <cmath>

#include "fluidbed/closures/geometry.hpp"
#include "fluidbed/closures/numeric.hpp"
#include "fluidbed/closures/state.hpp"

namespace fluidbed::closures {

class GidaspowDrag {
 public:
  explicit GidaspowDrag(const ParticleShape& shape, double switch_fluid_fraction = 0.8)
      : shape_(shape), switch_(switch_fluid_fraction) {}

  template <class T>
  DragOutput<T> evaluate(const FluidProperties& fluid, const ParticleState<T>& p) const {
    using M = Ops<T>;
    const double dv = shape_.equivalent_diameter;
    const double vp = shape_.volume;
    const T eps_f = p.fluid_fraction;
    const T es = 1.0 - eps_f;
    const T slip_norm = norm(p.slip);
    const T re = (fluid.density * dv / fluid.viscosity) * eps_f * slip_norm;
    const T ergun = vp * (150.0 * fluid.viscosity / (dv * dv) * es / eps_f + 1.75 * fluid.density / dv * slip_norm);
    const T ln_re = M::log(M::select(re > 0.0, re, 1.0));
    const T cd_re = M::select(re < 1000.0, 24.0 * (1.0 + 0.15 * M::exp(0.687 * ln_re)), 0.44 * re);
    const T wen_yu = (0.75 * vp * fluid.viscosity / (dv * dv)) * cd_re * M::exp(-2.65 * M::log(eps_f));
    const T beta = M::select(eps_f < switch_, ergun, wen_yu);
    return {M::select(slip_norm == 0.0, 0.0, beta), re, shape_.sphere ? M::no_lanes() : MaskOf<T>(slip_norm > 0.0)};
  }

  //! Ergun's fixed-bed pressure gradient -dp/dz [Pa/m] for superficial velocity U [m/s], fluid
  //! fraction eps_f and particle diameter d [m] (the reference of the fixed-bed verification).
  static double ergun_pressure_gradient(const FluidProperties& fluid, double superficial_velocity, double eps_f,
                                        double d) {
    const double es = 1.0 - eps_f, u = superficial_velocity;
    return 150.0 * fluid.viscosity * u * es * es / (eps_f * eps_f * eps_f * d * d) +
           1.75 * fluid.density * u * u * es / (eps_f * eps_f * eps_f * d);
  }

  double switch_fluid_fraction() const noexcept { return switch_; }

 private:
  ParticleShape shape_;
  double switch_;
};

}  // namespace fluidbed::closures
