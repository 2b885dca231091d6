#pragma once
// Internal to core/coupling: what the coupling stages (stages.hpp) share, kept in two parts:
//   CouplingParts  the case's settings and the objects that several stages use: the gas solver,
//                  the deposition with its weights, the interpolation, the closures, the id ranks
//                  and the exchange fields; built once per run.
//   StepHandoff    the values one stage hands on to the later ones within a coupling step, in the
//                  order make_stages builds them (deposition -> fluid -> interpolation -> closures
//                  -> verification); each field is set by the one stage named beside it.
// Every accumulator, checkpoint field, series column and summary key belongs to the stage that
// makes it (stages.cpp, verification.cpp).
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "case/case.hpp"
#include "common/vec3.hpp"
#include "coupling/closure_evaluation.hpp"
#include "coupling/deposition.hpp"
#include "coupling/interpolation.hpp"
#include "fluid/config.hpp"
#include "fluid/solver.hpp"
#include "particles/particle_store.hpp"
#include "pipeline/stage.hpp"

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

//! Mean of the pressure drop over the fluid steps of the last half of the run (docs/design.md §5).
struct PressureDropMean {
  double sum = 0.0;  //!< [Pa]
  std::int64_t steps = 0;
  double from = 0.0, to = 0.0;  //!< first and last time averaged [s]
  void add(double t, double pressure_drop) {
    if (steps == 0) from = t;
    sum += pressure_drop;
    ++steps;
    to = t;
  }
  //! [Pa]; none before the run reaches its second half.
  std::optional<double> mean() const {
    if (steps == 0) return std::nullopt;
    return sum / static_cast<double>(steps);
  }
};

//! What the stages of one coupling step hand on, each field set by the stage named beside it.
struct StepHandoff {
  //! deposition: sum_p beta_p u_f,p over the particles, as the sub-cycle just done used them: the
  //! particles' side of the drag leak (docs/numerics.md §1.3) [N]
  Vec3 particle_drag_sum;
  //! fluid: sum_c V K_c u_c^{n+1}, the gas side of the drag leak [N]
  Vec3 gas_drag_sum;
  //! fluid: the pressure drop averaged over the last half of the run so far
  const PressureDropMean* pressure_drop = nullptr;
  //! interpolation: eps at the particles (empty unless a closure needs it) and G p' at the
  //! particles (empty without the pressure force), store order
  std::span<const double> fluid_fraction;
  std::span<const Vec3> pressure_gradient;
  //! closures: the lift of the last evaluation by id rank (empty without a lift model), which the
  //! next coupling step's deposition hands to the gas
  std::span<const Vec3> lift_by_rank;
};

struct CouplingParts {
  CouplingParts(const Case& c, ParticleStore& particles, Hydrodynamics models);

  // --- settings
  fluid::FluidConfig fluid_config;
  double cfd_step = 0.0;  //!< /time/cfd_step [s]
  double end_time = 0.0;  //!< /time/end [s]
  bool pressure_force = true;
  Vec3 gravity;
  Shape shape;
  double particle_volume = 0.0;  //!< V_p [m^3]
  double total_mass = 0.0;       //!< M [kg]
  std::size_t particle_count = 0;

  // --- the parts
  fluid::Solver solver;
  Deposition deposition;
  Interpolation interpolation;
  ClosureEvaluation closures;
  IdRanks ranks;
  fluid::Exchange exchange;  //!< set by the deposition, read by the gas

  StepHandoff handoff;

  bool has_lift() const noexcept { return closures.has_lift(); }
  //! M |g| / A [Pa]: the pressure drop that carries the bed.
  double bed_weight_pressure() const;
};

//! The verification stage of a case with /verification/measure (verification.cpp).
std::unique_ptr<pipeline::CouplingStage> make_verification_stage(const Case& c, std::shared_ptr<CouplingParts> parts,
                                                                 const ModelRegistry& registry);

}  // namespace fluidbed::coupling
