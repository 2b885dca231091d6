#pragma once
// Inputs and outputs of the model-level closure kernels (docs/closures.md §9). A kernel is a small class
// holding its parameters and the per-shape constants, with
//     template <class T> Output<T> evaluate(const FluidProperties&, const ParticleState<T>&) const;
// instantiated for double and for SIMD blocks (numeric.hpp, simd.hpp).
#include "fluidbed/closures/numeric.hpp"

namespace fluidbed::closures {

struct FluidProperties {
  double density;    //!< rho_f [kg/m^3]
  double viscosity;  //!< mu_f [Pa s]
};

//! One particle (or one block of particles).
template <class T>
struct ParticleState {
  Vec3T<T> slip;     //!< w = v_f - v_p [m/s]
  Vec3T<T> axis;     //!< unit axis u [-] (ignored for spheres by the shape-independent models)
  T fluid_fraction;  //!< eps_f [-], in (0, 1]
};

//! Drag: F_D = beta w. For an isolated-particle law, beta is beta_isolated (the host multiplies by
//! the voidage factor); reynolds is the Re the law used (the voidage model's input).
template <class T>
struct DragOutput {
  T beta;                      //!< [kg/s]
  T reynolds;                  //!< [-]
  MaskOf<T> outside_validity;  //!< inputs outside the fit's range (evaluated anyway, never clamped)
};

//! Lift force [N] or torque [N m].
template <class T>
struct VectorOutput {
  Vec3T<T> value;
  T reynolds;
  MaskOf<T> outside_validity;
};

//! Voidage factor f [-] (beta_total = beta_isolated f).
template <class T>
struct FactorOutput {
  T factor;
  MaskOf<T> outside_validity;
};

}  // namespace fluidbed::closures
