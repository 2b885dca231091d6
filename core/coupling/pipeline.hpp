#pragma once
// Internal to core/coupling: the state the coupling stages (stages.hpp) share, one object per run.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "common/vec3.hpp"
#include "coupling/closure_evaluation.hpp"
#include "coupling/deposition.hpp"
#include "coupling/interpolation.hpp"
#include "fluid/config.hpp"
#include "fluid/solver.hpp"
#include "particles/particle_store.hpp"
#include "run/stage.hpp"

namespace fluidbed::coupling {

//! Rank of an id among all ids of the store (0..N-1); ids never change during a run, while the
//! DEM re-sorts the particles, so per-particle data kept across DEM steps is stored by rank.
class IdRanks {
 public:
  IdRanks() = default;
  explicit IdRanks(const std::vector<std::int64_t>& ids);
  std::size_t rank(std::int64_t id) const;  //!< id must be one of the ids given
  std::size_t size() const noexcept { return count_; }

 private:
  std::size_t count_ = 0;
  std::int64_t min_ = 0;
  std::vector<std::uint32_t> table_;  // dense: table_[id - min_] (ids compact)
  std::vector<std::int64_t> sorted_;  // sparse: binary search
};

//! Sums f(i) over i in [0, n) in fixed chunks, in parallel, combining the chunk sums in order:
//! the same bits for any thread count.
template <class T, class F>
T ordered_sum(std::size_t n, F&& f) {
  constexpr std::size_t chunk = 4096;
  const std::size_t chunks = (n + chunk - 1) / chunk;
  std::vector<T> partial(chunks, T{});
#pragma omp parallel for schedule(static)
  for (std::ptrdiff_t c = 0; c < static_cast<std::ptrdiff_t>(chunks); ++c) {
    T s{};
    const std::size_t end = std::min(n, (static_cast<std::size_t>(c) + 1) * chunk);
    for (std::size_t i = static_cast<std::size_t>(c) * chunk; i < end; ++i) s += f(i);
    partial[c] = s;
  }
  T total{};
  for (const T& s : partial) total += s;
  return total;
}

struct Pipeline {
  Pipeline(const Case& c, ParticleStore& particles, Hydrodynamics models);

  // --- settings
  fluid::FluidConfig fluid_config;
  double cfd_step = 0.0;  //!< /time/cfd_step [s]
  double end_time = 0.0;  //!< /time/end [s]
  bool pressure_force = true;
  Vec3 gravity;
  Shape shape;
  double particle_volume = 0.0;   //!< V_p [m^3]
  double total_mass = 0.0;        //!< M [kg]
  std::size_t particle_count = 0;

  // --- the parts
  fluid::Solver solver;
  Deposition deposition;
  Interpolation interpolation;
  ClosureEvaluation closures;
  IdRanks ranks;
  fluid::Exchange exchange;

  // --- per-particle work, store order unless said otherwise
  std::vector<Vec3> lift_by_rank;      //!< lift of the last evaluation, by id rank (checkpointed)
  std::vector<Vec3> lift_for_deposit;  //!< lift_by_rank gathered into the current store order
  std::vector<Vec3> lift_new;          //!< output of the closures
  std::vector<double> fluid_fraction;  //!< eps at the particles (only when a closure needs it)
  std::vector<Vec3> pressure_gradient; //!< G p' at the particles (only with the pressure force)
  std::vector<Vec3> cell_gradient;     //!< cell-centred G p' (stages.cpp: cell_pressure_gradient)

  // --- diagnostics of the current coupling step
  DepositionStats deposit_stats;
  Vec3 beta_uf_sum;      //!< sum_p beta_p u_f,p of the sub-cycle just done [N]
  Vec3 drag_leak;        //!< sum_p beta_p u_f,p - sum_c V K_c u_c^{n+1} (numerics.md §1.3) [N]
  //! drag_leak = lag + transfer: lag = sum_p beta_p (u_f^n - u_f^{n+1})(x_p), the gas velocity the
  //! particles used being one fluid step old; transfer = sum_p beta_p u_f^{n+1}(x_p) - sum_c V K_c
  //! u_c^{n+1}, trilinear interpolation from the face lattices not being the transpose of the
  //! deposition weights times the cell-centred velocity [N]
  Vec3 drag_leak_lag, drag_leak_transfer;
  Vec3 gas_drag_sum;     //!< sum_c V K_c u_c^{n+1}, the gas side of drag_leak [N]
  Vec3 drag_total, lift_total, pressure_force_total, torque_total;  //!< on the particles, for the next sub-cycle

  // --- accumulated over the run (checkpointed)
  double clipped_volume_total = 0.0;  //!< [m^3]
  std::int64_t deposits = 0;
  std::int64_t fluid_steps = 0;
  double pcg_iterations_sum = 0.0;
  std::int64_t pcg_iterations_max = 0;
  double max_abs_mass_balance = 0.0;  //!< [m^3/s]
  double max_cfl = 0.0;
  double inlet_pressure = 0.0;     //!< mean p' in the plenum below the inlet, last fluid step [Pa] (stages.cpp)
  double pressure_drop_sum = 0.0;  //!< inlet_pressure summed over the steps of the last half of the run
  std::int64_t pressure_drop_steps = 0;
  double pressure_drop_from = 0.0, pressure_drop_to = 0.0;  //!< first and last time averaged [s]
  std::vector<std::uint64_t> counts_before;  //!< evaluated / outside counts of earlier sessions, per model (2 each)

  bool has_lift() const noexcept { return closures.has_lift(); }
  //! M |g| / A [Pa]: the pressure drop that carries the bed.
  double bed_weight_pressure() const;
};

//! The verification stage of a case with /verification/measure (verification.cpp).
std::unique_ptr<run::CouplingStage> make_verification_stage(const Case& c, std::shared_ptr<Pipeline> pipeline,
                                                            const ModelRegistry& registry);

}  // namespace fluidbed::coupling
