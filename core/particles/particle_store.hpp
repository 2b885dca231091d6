#pragma once
// The particle store: structure of arrays, one array per field, all of length size(). Vector
// fields are std::vector<Vec3>, i.e. interleaved x,y,z, which the plugin ABI reads with stride 3.
// One shape per store (the study is monodisperse); mass and inertia are derived from it exactly
// (closures/geometry.hpp). Rod-only arrays (axis, angular_momentum) are empty for spheres, so a
// sphere scene carries no orientation state at all.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/vec3.hpp"

namespace fluidbed {

enum class ShapeKind : std::int32_t { sphere = 0, spherocylinder = 1 };

struct Shape {
  ShapeKind kind = ShapeKind::sphere;
  double diameter = 0.0;  //!< sphere diameter, or cylinder diameter of a spherocylinder [m]
  double length = 0.0;    //!< total tip-to-tip length [m]; equals diameter for a sphere

  bool is_rod() const noexcept { return kind == ShapeKind::spherocylinder; }
  double radius() const noexcept { return 0.5 * diameter; }
  //! Half-length of the axis segment between the two cap centres, (L - d)/2 [m]; 0 for spheres.
  double half_segment() const noexcept { return is_rod() ? 0.5 * (length - diameter) : 0.0; }
  //! Radius of the bounding sphere, L/2 [m].
  double bounding_radius() const noexcept { return 0.5 * length; }
  std::string describe() const;  //!< "sphere d=5.3 mm" / "spherocylinder d=3 mm L=12 mm"
};

struct ParticleStore {
  // --- uniform properties
  Shape shape;
  double density = 0.0;             //!< rho_p [kg/m^3]
  double mass = 0.0;                //!< [kg]
  double volume = 0.0;              //!< [m^3]
  double inertia_axial = 0.0;       //!< [kg m^2] (spheres: the scalar moment m d^2/10)
  double inertia_transverse = 0.0;  //!< [kg m^2]

  // --- per-particle state
  std::vector<std::int64_t> id;        //!< stable identity; output is sorted by it
  std::vector<std::uint8_t> colour;    //!< 0 or 1 (mixing analysis)
  std::vector<Vec3> position;          //!< centre [m]
  std::vector<Vec3> velocity;          //!< [m/s]
  std::vector<Vec3> omega;             //!< angular velocity, space frame [rad/s]
  std::vector<Vec3> axis;              //!< unit axis (rods only)
  std::vector<Vec3> angular_momentum;  //!< space frame [kg m^2/s] (rods only)

  // --- per-step accumulators (contacts + body forces). The DEM engine keeps here the contact
  // forces plus gravity, and the contact torques, of the last force evaluation (time level of the
  // current state); the hydrodynamic terms below are applied from their own arrays.
  std::vector<Vec3> force;   //!< [N]
  std::vector<Vec3> torque;  //!< [N m]

  // --- hydrodynamic terms, set by the coupling once per fluid step and held over the DEM sub-cycle
  std::vector<double> drag_beta;     //!< beta [kg/s]: F_D = beta (u_f - v), re-applied every DEM step
  std::vector<Vec3> fluid_velocity;  //!< u_f at the particle [m/s]
  std::vector<Vec3> hydro_force;     //!< frozen explicit force: lift + pressure gradient + buoyancy [N]
  std::vector<Vec3> hydro_torque;    //!< frozen hydrodynamic torque [N m]

  std::size_t size() const noexcept { return id.size(); }
  bool has_hydrodynamics() const noexcept { return !drag_beta.empty(); }
};

//! Sets shape, density and the exact derived mass, volume and inertia (closures/geometry.hpp).
//! Throws InputError if the shape or the density is not physical.
void set_material(ParticleStore& store, const Shape& shape, double density);

//! A store of `count` particles of one shape: ids 0..count-1, colour 0, every state vector zero,
//! rod axes (1,0,0). No hydrodynamic arrays (see enable_hydrodynamics).
ParticleStore make_store(const Shape& shape, double density, std::size_t count);

//! Resizes every per-particle array consistently (rod arrays only for rods, hydrodynamic arrays
//! only if present). New particles get zero state, axis (1,0,0) and the next free ids.
void resize(ParticleStore& store, std::size_t count);

//! Adds the hydrodynamic arrays (zero beta, fluid velocity, force and torque) if absent.
void enable_hydrodynamics(ParticleStore& store);

//! Reorders every per-particle array: afterwards particle k is the one that was at order[k].
//! `order` must be a permutation of 0..size()-1 (checked; std::invalid_argument otherwise).
void permute(ParticleStore& store, std::span<const std::uint32_t> order);

//! Buffers for repeated permutations without allocation (one per field; swapped with the field).
struct PermuteScratch {
  std::vector<std::int64_t> id;
  std::vector<std::uint8_t> colour;
  std::vector<Vec3> position, velocity, omega, axis, angular_momentum, force, torque;
  std::vector<double> drag_beta;
  std::vector<Vec3> fluid_velocity, hydro_force, hydro_torque;
};
//! As permute(store, order), reusing `scratch` (after the first call no memory is allocated).
//! `order` must be a permutation of 0..size()-1; it is not checked here.
void permute(ParticleStore& store, std::span<const std::uint32_t> order, PermuteScratch& scratch);

//! The permutation that sorts the store by id (for output, which is always in id order).
std::vector<std::uint32_t> order_by_id(const ParticleStore& store);

}  // namespace fluidbed
