#pragma once
// Time-averaged fields on the fluid grid (/output/averaging; docs/outputs.md, "Time averages"):
// running means, from t = start on and sampled every `interval`, of the fluid fraction, the gas
// velocity, the particle velocity and the solids flux per cell, the way CFDEMcoupling users get
// them from OpenFOAM's fieldAverage. The fluid stage owns one (stages.cpp) and samples it after its
// fluid step; the means go out with every fluid snapshot and the sums into the checkpoint, so that a
// resumed run continues them bit-identically.
//
// The particle fields bin each particle into the cell of its centre (particles whose centre is
// outside the grid are not counted), summed in id order: they are reproducible from the particle
// snapshots alone, by any script, whatever the void fraction scheme (tests/coupled_runs).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "common/vec3.hpp"
#include "fluid/grid.hpp"
#include "io/hdf5.hpp"
#include "io/results.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::coupling {

class IdRanks;

struct AveragingConfig {
  double start = 0.0;                               //!< first sample time [s]
  double interval = 0.0;                            //!< between samples [s]
  std::int64_t start_step = 0, interval_steps = 1;  //!< in coupling steps
  //! /output/averaging of a case (none when null). InputError where start or interval is not a
  //! whole multiple of /time/cfd_step.
  static std::optional<AveragingConfig> from_case(const Case& c);
};

class FieldAverages {
 public:
  FieldAverages(const AveragingConfig& config, const fluid::Grid& grid, double cfd_step, double particle_volume);

  const AveragingConfig& config() const noexcept { return config_; }
  //! True if the coupling step that ends at t is a sample time.
  bool due(double t) const;
  //! Adds one sample: the gas fields of the fluid step just done and the particles at the same time.
  void sample(double t, const std::vector<double>& fluid_fraction, const std::vector<Vec3>& gas_velocity,
              const ParticleStore& particles, const IdRanks& ranks);
  //! The means so far (NaN everywhere before the first sample; particle_velocity NaN in cells no
  //! particle centre has visited at a sample).
  io::FluidAverages means() const;

  void save(h5::Group& group) const;
  void load(const h5::Group& group);
  nlohmann::json summary() const;
  std::string describe() const;

 private:
  AveragingConfig config_;
  std::array<int, 3> n_;
  Vec3 h_;
  double cfd_step_, particle_volume_, cell_volume_;
  std::vector<std::size_t> order_;  //!< scratch: store index by id rank
  // accumulated (checkpointed)
  std::int64_t samples_ = 0;
  double first_ = 0.0, last_ = 0.0;  //!< first and last sample time [s]
  std::vector<double> sum_fluid_fraction_;
  std::vector<Vec3> sum_gas_velocity_;
  std::vector<Vec3> sum_particle_velocity_;   //!< sum over samples and particles in the cell of v_p
  std::vector<std::int64_t> particle_count_;  //!< sum over samples of the particles in the cell
};

}  // namespace fluidbed::coupling
