#pragma once
// Particle Reynolds number and its basis (docs/closures.md §2, §4, §9).
//
//   Re = rho_f d_v s |w| / mu_f,   s = eps_f (superficial slip) or s = 1 (interstitial slip)
//
// superficial: Di Felice's derivation, CFDEMcoupling, MFiX, and (decision [D] of docs/closures.md §4) the
// PR-DNS behind the Sanjeevi & Padding fits; interstitial: the paper's text read literally. The two
// agree at eps_f = 1.
#include "fluidbed/closures/numeric.hpp"

namespace fluidbed::closures {

enum class ReynoldsBasis { superficial, interstitial };

inline const char* to_string(ReynoldsBasis b) noexcept {
  return b == ReynoldsBasis::superficial ? "superficial" : "interstitial";
}

//! The slip scale factor s of the basis: eps_f or 1 [-].
template <class T>
T basis_factor(ReynoldsBasis basis, const T& fluid_fraction) {
  return basis == ReynoldsBasis::superficial ? fluid_fraction : Ops<T>::splat(1.0);
}

//! Re = rho_f d_v s |w| / mu_f [-]; rho_f [kg/m^3], d_v [m], s [-], |w| [m/s], mu_f [Pa s].
template <class T>
T reynolds_number(double density, double viscosity, double equivalent_diameter, const T& s, const T& slip_norm) {
  return (density * equivalent_diameter / viscosity) * s * slip_norm;
}

}  // namespace fluidbed::closures
