#pragma once
// The stage interface of the run pipeline (the sequence of stages that run once per coupling
// step, after the DEM sub-cycle): the place of the fluid and coupling stages (docs/design.md §1:
// deposit void fraction and exchange terms -> fluid step -> interpolate -> closures, docs/numerics.md
// §6). The driver owns the time loop, the outputs and the
// checkpoints; a stage brings its work, its series columns, its fluid snapshots, its checkpoint
// state and its summary keys. A case whose factory makes no stage is DEM-only and runs no
// coupling step at all. This header sits below both core/run (which runs the stages) and
// core/coupling (which makes them), so that neither includes the other's headers.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "case/case.hpp"
#include "common/errors.hpp"
#include "io/hdf5.hpp"
#include "io/results.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::pipeline {

class CouplingStage {
 public:
  virtual ~CouplingStage() = default;

  //! snake_case name: its key in stage_wall_time_s, its series wall_time_<name> and its checkpoint
  //! group /stages/<name>.
  virtual std::string name() const = 0;
  //! One line for the pipeline log.
  virtual std::string describe() const = 0;

  //! Once at the start of a fresh run (not on resume), at time t = 0 before the first DEM step:
  //! e.g. the first closure evaluation, so that the first sub-cycle has hydrodynamic terms.
  virtual void initialise(ParticleStore& /*particles*/, double /*t*/) {}
  //! One coupling step at time t, after the DEM sub-cycle that ends at t. It may set the store's
  //! hydrodynamic arrays (drag_beta, fluid_velocity, hydro_force, hydro_torque) for the next one.
  virtual void step(ParticleStore& particles, double t) = 0;

  //! Series: columns declared once, values set at every sample (io::Series::set).
  virtual void declare_series(io::Series& /*series*/) const {}
  virtual void sample_series(io::Series& /*series*/) const {}

  //! The fluid grid of results.h5 (at most one stage has one) and its snapshot at the current time.
  virtual std::optional<io::FluidGrid> fluid_grid() const { return std::nullopt; }
  virtual io::FluidSnapshot fluid_snapshot() const { throw RunError("stage " + name() + ": has no fluid snapshot"); }

  //! Everything the stage needs to continue bit-identically after a resume.
  virtual void save(h5::Group& /*group*/) const {}
  virtual void load(const h5::Group& /*group*/) {}

  //! Wall time of the stage's parts [s], accumulated since the stage was made, in the order of the
  //! step (e.g. the fluid's predictor, pressure, corrector): `fluidbed bench coupled` reports them
  //! beside the stage's own time. Cheap timers only (a clock read per part and step, or per batch).
  virtual std::vector<std::pair<std::string, double>> part_times() const { return {}; }

  //! Keys merged into summary.json (e.g. mean_pressure_drop_pa), overriding the driver's.
  virtual nlohmann::json summary() const { return nlohmann::json::object(); }
};

//! Builds the coupling stages of a case, before the DEM engine exists (so that a stage can add the
//! hydrodynamic arrays to the store, enable_hydrodynamics). No stages: a DEM-only pipeline.
using StageFactory =
    std::function<std::vector<std::unique_ptr<CouplingStage>>(const Case& c, ParticleStore& particles)>;

}  // namespace fluidbed::pipeline
