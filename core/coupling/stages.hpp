#pragma once
// The two-way coupling of a case with a fluid, as the run driver's coupling stages (pipeline/stage.hpp;
// docs/design.md §1; docs/numerics.md §6). After each DEM sub-cycle of /time/cfd_step / /time/dem_step
// steps, at t^{n+1}:
//
//   deposition     eps^{n+1}, K = sum w beta / V, S = sum w beta v / V, f = -sum w F_L / V (lift
//                  only when a lift model is selected), J (solids_continuity only), with one set
//                  of weights (coupling/deposition.hpp); eps clipped at /fluid/void_fraction/minimum
//   fluid          one step of the gas (fluid/solver.hpp) from t^n to t^{n+1}
//   interpolation  u^{n+1}, eps^{n+1} (only when a closure needs it) and G p'^{n+1} (only with the
//                  pressure force) at the particle centres (coupling/interpolation.hpp)
//   closures       one batch per family (coupling/closure_evaluation.hpp); then, for the next
//                  sub-cycle: drag_beta, fluid_velocity, hydro_force = F_L - V_p G p' - rho_f V_p g
//                  (model A, docs/numerics.md §1.1, §3; /hydrodynamics/pressure_force) and hydro_torque
//   verification   only in verification cases (/verification/measure): the measured quantity and
//                  the expected one in summary.json (docs/coupling.md §5)
//
// Each is a stage of its own, so the driver times them separately (stage_wall_time_s). A fresh
// run makes the first deposition, interpolation and closure evaluation at t = 0 (the bed is there
// from the start), so the first sub-cycle has hydrodynamic terms. The checkpoint holds the gas
// state, the lift of the last evaluation and every accumulator, so a resumed run continues bit
// for bit. docs/coupling.md has the algorithm, the diagnostics and the verification.
#include <memory>
#include <vector>

#include "case/case.hpp"
#include "particles/particle_store.hpp"
#include "registry/registry.hpp"
#include "pipeline/stage.hpp"

namespace fluidbed::coupling {

//! The coupling stages of `c` (none for a DEM-only case, /fluid absent or null). Adds the
//! hydrodynamic arrays to `particles`. Throws InputError for a bad /fluid, /hydrodynamics or
//! /verification block (every problem at once where possible).
std::vector<std::unique_ptr<pipeline::CouplingStage>> make_stages(const Case& c, ParticleStore& particles,
                                                                  const ModelRegistry& registry);

//! make_stages with the process-wide plugin_registry(): the driver's default stage factory.
pipeline::StageFactory stage_factory();

}  // namespace fluidbed::coupling
