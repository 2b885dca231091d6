#pragma once
// Mixing of a bed of two colours on a coarse grid of sampling cells (Mema & Padding 2020, §4):
//
//   S(i,j,k) = -x1 ln x1 - x2 ln x2            (Eq. 34; 0 ln 0 := 0; x1, x2 number fractions in the cell)
//   S_tot    = (1/S0) sum_ijk S(i,j,k) N_ijk/N  (Eq. 35; S0 = ln 2, docs/numerics.md §8)
//
// with the paper's 5 x 5 x 35 grid over the full column by default. A particle belongs to the
// cell of its centroid, index = min(floor(x/dx), n-1) per axis (docs/numerics.md §9); a centroid
// outside the column (e.g. above the open top) is put in the nearest cell and counted in
// `outside`. Empty cells weigh 0. The Lacey index uses the same cells (see lacey below).
//
// Every result depends only on the integer counts per cell, summed in cell order, so it does not
// depend on the order of the particles: the online analysis of a run and the offline one from
// results.h5 agree exactly.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "common/vec3.hpp"

namespace fluidbed::analysis {

struct MixingGrid {
  std::array<int, 3> cells{5, 5, 35};  //!< nx, ny, nz
  Vec3 size{0.15, 0.15, 1.05};         //!< the box [0, Lx] x [0, Ly] x [0, Lz] it covers [m]

  std::size_t cell_count() const noexcept {
    return static_cast<std::size_t>(cells[0]) * static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(cells[2]);
  }
  //! Flat index (i + nx (j + ny k)) of the cell holding `p`; `outside` is set if p lies outside the box.
  std::size_t cell_of(const Vec3& p, bool& outside) const noexcept;
};

//! Particles of colour 0 and 1 per cell (flat index i + nx (j + ny k)).
struct CellCounts {
  std::vector<std::int64_t> colour0, colour1;
  std::int64_t outside = 0;  //!< centroids outside the grid's box, put in the nearest cell
};

//! Counts the particles per cell. Throws InputError if the arrays differ in length or a colour is not 0 or 1.
CellCounts count_cells(std::span<const Vec3> position, std::span<const std::uint8_t> colour, const MixingGrid& grid);

struct MixingResult {
  double entropy = 0.0;         //!< S_tot of Eq. 35, in [0, 1]
  std::optional<double> lacey;  //!< Lacey index; none when it is undefined (one colour, or one particle per cell)
  std::int64_t particles = 0;   //!< N
  std::int64_t occupied_cells = 0;
  std::int64_t outside = 0;       //!< centroids outside the grid's box
  double fraction_colour1 = 0.0;  //!< global number fraction of colour 1
  //! Expected S_tot of a random mixture with these cell occupancies (random_mixture_entropy): the
  //! finite-sample ceiling that a perfectly mixed bed reaches on this grid.
  double random_mixture_entropy = 0.0;
};

//! Mixing entropy (Eqs. 34-35) and Lacey index from cell counts.
//! Lacey index M = (s0^2 - s^2) / (s0^2 - sr^2) with the particle-weighted variance of the cell
//! compositions s^2 = sum_c (N_c/N)(x_c - p)^2 (p the global fraction of colour 1), the segregated
//! variance s0^2 = p(1-p) and the random-mixture variance sr^2 = p(1-p) N_occupied/N (the
//! binomial expectation of s^2 with the same weights, cell by cell p(1-p)/N_c).
MixingResult mixing_from_counts(const CellCounts& counts);

//! count_cells + mixing_from_counts.
MixingResult mixing(std::span<const Vec3> position, std::span<const std::uint8_t> colour, const MixingGrid& grid);

//! Local entropy of Eq. 34 of a cell with n1 of n particles of colour 1 [nats]; 0 for an empty or pure cell.
double cell_entropy(std::int64_t n1, std::int64_t n);

//! Expected S(n)/ln 2 of a cell of n particles, each of colour 1 independently with probability p
//! (binomial sum; exact, evaluated in log space so that n of many thousands is fine).
double expected_cell_entropy(std::int64_t n, double p = 0.5);

//! Expected S_tot of a random mixture with the given occupancies: sum_c (N_c/N) E[S(N_c)]/ln 2, with
//! each particle independently of colour 1 with probability p. Below 1 by about (occupied cells)/(2 N ln 2).
double random_mixture_entropy(std::span<const std::int64_t> occupancy, double p = 0.5);

//! Standard deviation of S_tot of such a random mixture (cells independent).
double random_mixture_entropy_stddev(std::span<const std::int64_t> occupancy, double p = 0.5);

//! The first crossing of a threshold by a sampled series (t95: threshold 0.95 on S_tot).
struct ThresholdCrossing {
  std::optional<double> first;  //!< first sample time with value >= threshold (t95)
  std::optional<double>
      last_up_crossing;      //!< last sample time with value >= threshold after one below it (or the first sample)
  bool stays_above = false;  //!< every sample from `first` on is >= threshold
};

//! Sample times, not interpolated: t95 is the time of the first sample at or above the threshold
//! (docs/numerics.md §8; the paper samples every 0.01 s). Throws InputError if the spans differ in length.
ThresholdCrossing threshold_crossing(std::span<const double> time, std::span<const double> value, double threshold);

}  // namespace fluidbed::analysis
