#pragma once
// Di Felice (1994) voidage function (docs/closures.md §2; paper Eqs. 9-10).
// Source: R. Di Felice, Int. J. Multiphase Flow 20 (1994) 153-159.
//
//   chi(Re) = 3.7 - 0.65 exp[-(1.5 - log10 Re)^2 / 2]
//   f       = eps_f^(2 - chi)         (beta_total = beta_isolated f; F_D = 1/2 C_D rho_f f (pi/4) d_v^2 |w| w)
//
// Decadic log [V: CFDEMcoupling DiFeliceDrag.C, MFiX SuperDEM]. Re is the drag law's own Re (its
// Reynolds basis, reynolds.hpp). chi lies between 3.05 (at Re = 10^1.5 = 31.6) and 3.7 (its limit as
// Re -> 0 and Re -> inf); Re = 0 uses the limit 3.7. f = 1 at eps_f = 1 for every Re.
// Validity [D]: Di Felice's data span about 1e-2 <= Re <= 1e4; Re = 0 (no slip, no drag) is not counted.
#include <cmath>
#include <numbers>

#include "fluidbed/closures/numeric.hpp"
#include "fluidbed/closures/state.hpp"

namespace fluidbed::closures {

inline constexpr double kDiFeliceMinRe = 1e-2;
inline constexpr double kDiFeliceMaxRe = 1e4;

//! chi(Re) [-], Re >= 0.
template <class T>
T di_felice_chi(const T& re) {
  using M = Ops<T>;
  const T log10_re = M::log(M::select(re > 0.0, re, 1.0)) * (1.0 / std::numbers::ln10);
  const T x = 1.5 - log10_re;
  const T chi = 3.7 - 0.65 * M::exp(-0.5 * x * x);
  return M::select(re > 0.0, chi, 3.7);
}

//! f = eps_f^(2 - chi(Re)) [-], eps_f in (0, 1].
template <class T>
T di_felice_factor(const T& re, const T& fluid_fraction) {
  using M = Ops<T>;
  return M::exp((2.0 - di_felice_chi(re)) * M::log(fluid_fraction));
}

//! voidage / di_felice.
struct DiFeliceVoidage {
  template <class T>
  FactorOutput<T> evaluate(const T& re, const T& fluid_fraction) const {
    return {di_felice_factor(re, fluid_fraction), (re > 0.0) && ((re < kDiFeliceMinRe) || (re > kDiFeliceMaxRe))};
  }
};

//! voidage / none: f = 1.
struct NoVoidage {
  template <class T>
  FactorOutput<T> evaluate(const T&, const T&) const {
    return {Ops<T>::splat(1.0), Ops<T>::no_lanes()};
  }
};

}  // namespace fluidbed::closures
