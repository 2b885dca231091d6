#pragma once
// Geometry of the two particle shapes of the study: spheres and spherocylinders (a cylinder of
// diameter d and cylindrical length L - d capped by two hemispheres; L is the total tip-to-tip
// length). docs/closures.md §0 and docs/numerics.md §0 / §4.6. All lengths in m, volumes in m^3, areas in
// m^2, masses in kg, moments of inertia in kg m^2.
#include <cmath>
#include <numbers>

namespace fluidbed::closures {

//! Length of the cylindrical part of a spherocylinder, L_rod = L - d [m] (docs/closures.md §0).
constexpr double cylinder_length(double d, double L) noexcept { return L - d; }

//! Volume V = pi d^2/4 L_rod + pi d^3/6 [m^3]; a sphere is L = d.
constexpr double spherocylinder_volume(double d, double L) noexcept {
  return std::numbers::pi * d * d / 4.0 * cylinder_length(d, L) + std::numbers::pi * d * d * d / 6.0;
}

//! Surface A = pi d L_rod + pi d^2 [m^2].
constexpr double spherocylinder_surface(double d, double L) noexcept {
  return std::numbers::pi * d * cylinder_length(d, L) + std::numbers::pi * d * d;
}

//! Volume-equivalent sphere diameter d_v = (6 V / pi)^(1/3) [m]; exactly d for a sphere.
inline double volume_equivalent_diameter(double d, double L) noexcept {
  if (L == d) return d;
  return std::cbrt(6.0 * spherocylinder_volume(d, L) / std::numbers::pi);
}

//! Sphericity Phi = pi^(1/3) (6V)^(2/3) / A [-] (Hölzer & Sommerfeld; docs/closures.md §1).
//! Exactly 1 for a sphere (the Phi = 1 round-off trap of docs/closures.md §1: never computed for spheres).
inline double sphericity(double d, double L) noexcept {
  if (L == d) return 1.0;
  const double V = spherocylinder_volume(d, L);
  return std::cbrt(std::numbers::pi) * std::pow(6.0 * V, 2.0 / 3.0) / spherocylinder_surface(d, L);
}

//! Mass m = rho_p V [kg].
constexpr double particle_mass(double rho_p, double d, double L) noexcept {
  return rho_p * spherocylinder_volume(d, L);
}

//! Principal moments of inertia of a homogeneous spherocylinder about its centre [kg m^2].
struct Inertia {
  double axial;       //!< about the symmetry axis
  double transverse;  //!< about any axis through the centre normal to the symmetry axis
};

//! docs/numerics.md §4.6: cylinder mass m_c = rho pi R^2 h, hemisphere mass m_h = rho 2/3 pi R^3 each;
//! I_axial = m_c R^2/2 + 2 (2/5) m_h R^2 ... written as 4/5 m_h R^2 for the two caps together,
//! I_trans = m_c (R^2/4 + h^2/12) + 2 m_h (2R^2/5 + h^2/4 + 3hR/8). A sphere gives m d^2/10 for both.
constexpr Inertia spherocylinder_inertia(double rho_p, double d, double L) noexcept {
  const double R = d / 2.0;
  const double h = cylinder_length(d, L);
  const double m_c = rho_p * std::numbers::pi * R * R * h;
  const double m_h = rho_p * 2.0 / 3.0 * std::numbers::pi * R * R * R;
  const double axial = m_c * R * R / 2.0 + 4.0 / 5.0 * m_h * R * R;
  const double transverse =
      m_c * (R * R / 4.0 + h * h / 12.0) + 2.0 * m_h * (2.0 * R * R / 5.0 + h * h / 4.0 + 3.0 * h * R / 8.0);
  return {axial, transverse};
}

//! Everything the closures need to know about a particle's shape, computed once per model instance.
//! A sphere carries Phi = 1 exactly and d_v = d exactly (the Phi = 1 trap of docs/closures.md §1).
struct ParticleShape {
  bool sphere = true;
  double diameter = 0.0;             //!< d: sphere or cylinder diameter [m]
  double length = 0.0;               //!< L: total tip-to-tip length [m] (= d for a sphere)
  double rod_length = 0.0;           //!< L_rod = L - d [m]
  double volume = 0.0;               //!< V [m^3]
  double surface = 0.0;              //!< A [m^2]
  double equivalent_diameter = 0.0;  //!< d_v [m]
  double sphericity = 1.0;           //!< Phi [-]

  static ParticleShape make_sphere(double d) noexcept { return make(true, d, d); }
  static ParticleShape make_spherocylinder(double d, double L) noexcept { return make(L == d, d, L); }
  //! L/D of a spherocylinder (1 for a sphere).
  double aspect_ratio() const noexcept { return length / diameter; }
  //! The AR-4 shape of the Sanjeevi / Table 3 fits: any spherocylinder with L/D = 4 (the fits are
  //! dimensionless, docs/closures.md §9), to a relative 1e-9.
  bool is_ar4() const noexcept { return !sphere && std::fabs(aspect_ratio() - 4.0) <= 4e-9; }

 private:
  static ParticleShape make(bool sphere, double d, double L) noexcept {
    ParticleShape s;
    s.sphere = sphere;
    s.diameter = d;
    s.length = sphere ? d : L;
    s.rod_length = sphere ? 0.0 : cylinder_length(d, L);
    s.volume = spherocylinder_volume(d, s.length);
    s.surface = spherocylinder_surface(d, s.length);
    s.equivalent_diameter = volume_equivalent_diameter(d, s.length);
    s.sphericity = closures::sphericity(d, s.length);
    return s;
  }
};

}  // namespace fluidbed::closures
