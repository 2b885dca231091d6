#pragma once
// Drag x voidage composition (docs/closures.md §9) and the set of hydrodynamic models of a case.
//
// An isolated-particle drag law (FLUIDBED_NEEDS_VOIDAGE_MODEL, e.g. hoelzer_sommerfeld) returns
// beta_isolated [kg/s] and the Reynolds number it used; the voidage model named by its "voidage"
// parameter (e.g. di_felice) is evaluated on the same batch with that Re and the fluid fraction,
// and beta = beta_isolated * f. A drag law without that need (e.g. sanjeevi_padding_mp) is used as
// it is. `fluidbed closure eval`, `closure bench` and the coupling all go through DragModel, so
// the composition exists exactly once.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include <fluidbed/plugin_sdk.hpp>

#include "registry/registry.hpp"

namespace fluidbed {

class DragModel {
 public:
  //! Resolves `params` against the drag model's schema (InputError with every problem, located by
  //! `where`, e.g. "case.json: /hydrodynamics/drag"), creates it for `shape`, and, when it needs
  //! one, the voidage model its "voidage" parameter names (with that model's default parameters).
  DragModel(const ModelRegistry& registry, const std::string& name, const nlohmann::json& params,
            const fluidbed_shape& shape, const std::string& where = "drag");

  const ModelInstance& drag() const noexcept { return *drag_; }
  //! The composed voidage model, or nullptr when the drag law accounts for crowding itself.
  const ModelInstance* voidage() const noexcept { return voidage_.get(); }
  //! The drag parameters after defaults were filled.
  const nlohmann::json& params() const noexcept { return params_; }
  //! What the batch must carry (FLUIDBED_NEEDS_AXIS / _FLUID_FRACTION) for both models together.
  std::uint32_t needs() const noexcept { return needs_; }
  //! "hoelzer_sommerfeld x di_felice" or "sanjeevi_padding_mp".
  std::string describe() const;

  //! beta [kg/s] for every particle of `batch` (F_D = beta w), written to beta[i * beta_stride];
  //! the Reynolds number the drag law used goes to reynolds[i * reynolds_stride] when reynolds is
  //! not null. Throws RunError with the plugin's message on failure. Thread-safe on disjoint batches.
  void evaluate(const fluidbed_batch& batch, double* beta, std::size_t beta_stride, double* reynolds = nullptr,
                std::size_t reynolds_stride = 1) const;

 private:
  std::unique_ptr<ModelInstance> drag_;
  std::unique_ptr<ModelInstance> voidage_;
  nlohmann::json params_;
  std::uint32_t needs_ = 0;
};

//! The hydrodynamic models of one case (its /hydrodynamics block): drag (composed), lift, torque;
//! each may be absent (null).
struct Hydrodynamics {
  std::optional<DragModel> drag;
  std::unique_ptr<ModelInstance> lift;
  std::unique_ptr<ModelInstance> torque;

  //! Builds the models of a /hydrodynamics block ({"drag": {"model": .., "params": {..}} or null,
  //! "lift": .., "torque": ..}) for `shape`. `where` prefixes the messages ("case.json: /hydrodynamics").
  static Hydrodynamics from_json(const ModelRegistry& registry, const nlohmann::json& block,
                                 const fluidbed_shape& shape, const std::string& where = "/hydrodynamics");
  //! Union of what the batch must carry for every present model.
  std::uint32_t needs() const noexcept;
  bool empty() const noexcept { return !drag && !lift && !torque; }
};

//! The volume-equivalent diameter d_v = (6 V / pi)^(1/3) of a shape [m] (docs/closures.md §0): the SDK's,
//! which the plugins use too.
using sdk::volume_equivalent_diameter;

//! Angle between axis u and slip w folded into [0, 90] degrees, atan2(|u x w|, |u . w|) (docs/closures.md §0).
double incidence_angle_deg(const double* axis, const double* slip) noexcept;

}  // namespace fluidbed
