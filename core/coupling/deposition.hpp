#pragma once
// Particle -> grid: the void fraction and the momentum-exchange terms of one fluid step
// (docs/numerics.md §1.3, §2, §3; paper Eq. 8), all with the SAME per-particle cell weights w_pc:
//   eps_c  = 1 - sum_p w_pc V_p / V_c                clipped at eps_min (clipped volume reported)
//   K_c    = sum_p w_pc beta_p / V_c                 [kg m^-3 s^-1]  implicit drag
//   S_c    = sum_p w_pc beta_p v_p / V_c             [N m^-3]        explicit drag part
//   f_c    = -sum_p w_pc F_L,p / V_c                 [N m^-3]        lift (explicit)
//   J_c    = sum_p w_pc V_p v_p / V_c                [m/s]           solids volume flux (1-eps) u_s
// so that sum_c V_c (S_c - K_c u_c + f_c) = -sum_p (F_D,p + F_L,p) exactly when the particle sees
// the weight-averaged cell velocity (Newton's third law; the drag leak of docs/numerics.md §1.3 is the
// difference to the interpolated velocity).
// Weights (docs/numerics.md §2):
//   divided    spheres: 29 equal parts, the centre and 2 shells x 14 directions at the volume
//              centroids r = 0.6276 R and 0.9085 R of the shells (CFDEM dividedVoidFraction)
//   satellite  spherocylinders: n_s equal-length slices of the tip-to-tip axis, each weighted by
//              its exact volume and placed at its volume centroid
//   centroid   the whole particle in the cell of its centre (reference option)
// A point outside the domain is folded into the adjacent interior cell, so that
// sum eps V + sum V_p = V_domain exactly before clipping.
// Deterministic with OpenMP and independent of the thread count: particles are bucketed by the
// z-layer of their stencil and deposited in two passes (even, then odd buckets), each cell
// summing its contributions in a fixed order; no floating-point atomics.
#include <array>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "case/case.hpp"
#include "common/vec3.hpp"
#include "fluid/grid.hpp"
#include "fluid/solver.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::coupling {

enum class VoidFractionScheme { divided, satellite, centroid };
std::string to_string(VoidFractionScheme s);

struct DepositionConfig {
  VoidFractionScheme scheme = VoidFractionScheme::divided;
  double eps_min = 0.3;  //!< /fluid/void_fraction/minimum
  int satellites = 8;    //!< /fluid/void_fraction/satellites (rods)

  //! /fluid/void_fraction/{scheme, minimum, satellites} of a validated case; "auto" is divided for
  //! spheres and satellite for spherocylinders (the case refuses a scheme that does not fit).
  static DepositionConfig from_case(const Case& c, const Shape& shape);
};

//! The cells a particle deposits into, with weights summing to 1 (folded, before clipping).
struct ParticleStencil {
  std::vector<std::pair<std::size_t, double>> cells;  //!< (cell index, weight), distinct cells
};

struct DepositionStats {
  double particle_volume = 0.0;  //!< sum V_p [m^3]
  double clipped_volume = 0.0;   //!< sum over clipped cells of (eps_min - eps_raw) V_c [m^3]
  int clipped_cells = 0;
  double min_raw_fluid_fraction = 1.0;  //!< smallest eps before clipping
  std::size_t centres_outside = 0;      //!< particles whose centre is outside the domain (folded)
  std::size_t above_top = 0;            //!< of those, above the outlet: not deposited at all
};

class Deposition {
 public:
  //! Throws InputError if the scheme does not fit the shape.
  Deposition(const fluid::Grid& grid, const Shape& shape, const DepositionConfig& config);

  const DepositionConfig& config() const noexcept { return config_; }

  //! What to deposit besides eps. K and S come from store.drag_beta (zero if the store has no
  //! hydrodynamic arrays); f_explicit from `lift` (N forces in particle order) if not empty;
  //! solids_flux if asked (the solids_continuity option).
  struct Request {
    std::span<const Vec3> lift = {};
    bool solids_flux = false;
  };

  //! Deposits the store onto `out` (resized to the grid). Positions must be finite (RunError
  //! naming the particle id otherwise).
  DepositionStats deposit(const ParticleStore& store, fluid::Exchange& out, const Request& request);
  DepositionStats deposit(const ParticleStore& store, fluid::Exchange& out) { return deposit(store, out, Request{}); }

  //! The transpose of the deposition: out[p] = sum_c w_pc values[c] with the same weights w_pc
  //! (values: one per cell). Used for the pressure-gradient force, so that the particles get
  //! exactly the discrete (1 - eps) G p' the gas momentum leaves them (stages.cpp). Each output
  //! depends only on its particle: the same bits for any thread count.
  void gather(const ParticleStore& store, std::span<const Vec3> values, std::span<Vec3> out) const;
  //! gather() with the weights of the last deposit(), kept from it (no stencil work): the caller
  //! guarantees that the particles have neither moved nor been reordered since (the coupling
  //! step: deposition -> fluid -> interpolation). Same result as gather(), bit for bit.
  void gather_deposited(const ParticleStore& store, std::span<const Vec3> values, std::span<Vec3> out) const;

  //! A particle's weights in the fast path: the 2 x 2 x 2 block of cells from the lower corner f
  //! (per axis, before folding), span 1 or 2 per axis, weights by bin bx + 2 by + 4 bz.
  struct StencilBlock {
    int f[3];
    int span[3];
    double w[8];
  };

  //! The stencil of particle p, by the general per-point algorithm (tests, diagnostics); empty
  //! for a particle above the top.
  ParticleStencil stencil(const ParticleStore& store, std::size_t p) const;

  //! Whether the centre of particle p is above the column's top (the gas outlet). Such a particle
  //! has left the column: it puts no volume, drag or lift into the cells and feels no gas (the
  //! closure stage gives it no force). Folding it into the top cells instead would fill them, and
  //! the gas squeezed through them would carry it, and the next ones, further out.
  bool above_top(const ParticleStore& store, std::size_t p) const noexcept {
    return store.position[p].z > grid_.size().z;
  }

  //! Points of the particle's volume split: offsets from the centre in the particle frame and
  //! weights (sum 1). Spheres: 3-D offsets; rods: offsets along the axis in .z.
  const std::vector<std::pair<Vec3, double>>& points() const noexcept { return points_; }

  //! Volume removed by clipping, summed over every deposit so far [m^3].
  double total_clipped_volume() const noexcept { return total_clipped_; }

 private:
  template <class Kernel>
  void dispatch(const ParticleStore& store, const Request& request);
  template <class Kernel>
  void gather_fast(const ParticleStore& store, std::span<const Vec3> values, std::span<Vec3> out) const;
  void gather_blocks(std::span<const StencilBlock> blocks, std::span<const Vec3> values, std::span<Vec3> out) const;
  template <class Kernel, bool Lift, bool Flux>
  void scatter(const ParticleStore& store, std::span<const Vec3> lift);
  void scatter_general(const ParticleStore& store, std::span<const Vec3> lift);

  fluid::Grid grid_;
  Shape shape_;
  DepositionConfig config_;
  std::vector<std::pair<Vec3, double>> points_;
  bool fast_ = true;  // every stencil fits in 2 cells per axis
  double total_clipped_ = 0.0;
  // Work: per-cell sums (12 doubles per cell), buckets of particles by stencil layer.
  std::vector<double> sums_;
  std::vector<int> bucket_of_;
  std::vector<std::uint32_t> bucket_start_, bucket_items_;
  std::vector<StencilBlock> blocks_;  // per particle, of the last fast deposit (gather_deposited)
  bool blocks_valid_ = false;
};

}  // namespace fluidbed::coupling
