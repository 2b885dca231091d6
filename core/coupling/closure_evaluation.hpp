#pragma once
// The closures of a case evaluated once per fluid step for every particle (docs/design.md §1, §2;
// docs/numerics.md §6 step 4; docs/closures.md §9): one batched call per family and chunk of particles,
// never one call per particle across the plugin boundary.
//
//   drag    beta_p [kg/s] through DragModel (an isolated-particle law times its voidage model),
//           F_D = beta_p (u_f - v_p), re-applied by the DEM at every sub-step
//   lift    F_L [N]
//   torque  T_P [N m] (acts on the particle only; not coupled back to the gas, as in the paper)
//
// Inputs per particle: slip w = u_f(x_p) - v_p, the unit axis (only when a model needs it; a
// sphere gets a fixed axis of stride 0, which its laws ignore), the fluid fraction at the
// particle (only when a model needs it). Families that the case does not select are not
// evaluated at all.
//
// Chunks have a fixed size, independent of the thread count, and each particle's outputs depend
// only on its own inputs, so the results are bit-identical for any number of threads.
// Inputs outside a model's fitted range are counted by the plugins (docs/closures.md §9); the counts
// are kept per model instance (registry.hpp) and reported by the coupling at the end of a run.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/vec3.hpp"
#include "particles/particle_store.hpp"
#include "registry/drag_model.hpp"

namespace fluidbed::coupling {

//! The plugin ABI's view of a shape.
fluidbed_shape to_abi_shape(const Shape& shape) noexcept;

class ClosureEvaluation {
 public:
  //! Particles per batch: large enough to amortise the call, small enough that the slip scratch
  //! of a thread stays in L1/L2.
  static constexpr std::size_t chunk_size = 512;

  //! `models` as built by Hydrodynamics::from_json for `shape`; fluid density [kg/m^3] and
  //! viscosity [Pa s].
  ClosureEvaluation(Hydrodynamics models, const Shape& shape, double fluid_density, double fluid_viscosity);

  bool has_drag() const noexcept { return models_.drag.has_value(); }
  bool has_lift() const noexcept { return models_.lift != nullptr; }
  bool has_torque() const noexcept { return models_.torque != nullptr; }
  bool needs_fluid_fraction() const noexcept { return needs_fluid_fraction_; }
  //! Some model needs the axis (for spheres it is a constant of stride 0).
  bool needs_axis() const noexcept { return needs_axis_; }
  const Hydrodynamics& models() const noexcept { return models_; }

  //! Evaluates every selected family for all particles of `store` at once. Inputs in store order:
  //! fluid_velocity (u_f at the centres) and fluid_fraction (may be empty unless
  //! needs_fluid_fraction()). Outputs in store order, written only for the families present:
  //! beta (size N), lift and torque (size N). Throws RunError naming the model and the particle id
  //! when a plugin fails or returns a non-finite value (or a negative beta).
  void evaluate(const ParticleStore& store, std::span<const Vec3> fluid_velocity,
                std::span<const double> fluid_fraction, std::span<double> beta, std::span<Vec3> lift,
                std::span<Vec3> torque) const;

  //! Validity counts of one model instance since it was created.
  struct ModelCount {
    std::string family;  //!< drag, voidage, lift, torque
    std::string name;
    std::uint64_t evaluated = 0;
    std::uint64_t outside_validity = 0;
  };
  //! Every model in use, in the order drag, voidage, lift, torque.
  std::vector<ModelCount> counts() const;

  //! Wall time of evaluate() per family [s], accumulated since construction (fluidbed bench
  //! coupled): per thread two clock reads per family and batch of chunk_size particles, summed over
  //! the threads and divided by their count (equal chunks, static schedule: about the wall time).
  struct FamilyTimes {
    double slip = 0.0;    //!< gathering the slip of the batch
    double drag = 0.0;    //!< drag with its voidage model, and the check of beta
    double lift = 0.0;    //!< lift and its check
    double torque = 0.0;  //!< torque and its check
  };
  const FamilyTimes& family_times() const noexcept { return times_; }

  //! One line: "drag hoelzer_sommerfeld x di_felice (inputs: slip, fluid fraction); lift ...".
  std::string describe() const;

 private:
  Hydrodynamics models_;
  Shape shape_;
  double rho_f_, mu_f_;
  bool needs_fluid_fraction_ = false, needs_axis_ = false;
  mutable FamilyTimes times_;  // timers only, not results: evaluate() stays const
};

}  // namespace fluidbed::coupling
