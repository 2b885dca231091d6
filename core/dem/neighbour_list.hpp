#pragma once
// The engine's neighbour list (private to core/dem; docs/dem.md "Neighbours", docs/numerics.md §5):
// linked cells over the column, the particles re-sorted by (cell, id) at every rebuild, a half
// list of pairs in CSR form (each pair once, partner j > i, rows ascending) and the wall
// candidates of every particle (rods: per cap). The contact histories stored per list entry are
// in contact_history.hpp; the rebuild carries them over.
#include <cstdint>
#include <vector>

#include "common/vec3.hpp"
#include "dem/engine.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::dem::detail {

//! A wall plane n.x = offset with inward unit normal n.
struct Plane {
  Vec3 normal;
  double offset;
};
//! x = 0, x = Lx, y = 0, y = Ly, z = 0, and with a closed top the lid z = Lz (wall index kLid).
constexpr int kMaxWalls = 6;
constexpr int kLid = 5;

//! Linked cells over the column; coordinates outside it are clamped into the boundary cells, which
//! keeps neighbouring cells neighbours (clamping is monotone), so nothing is missed.
struct Grid {
  int n[3] = {1, 1, 1};
  double inv_width[3] = {1, 1, 1};
  double width[3] = {1, 1, 1};

  int index1(double x, int axis) const {
    const double q = x * inv_width[axis];
    if (!(q >= 0.0)) return 0;  // also NaN
    return q < n[axis] ? static_cast<int>(q) : n[axis] - 1;
  }
  int cell(const Vec3& x) const { return (index1(x.z, 2) * n[1] + index1(x.y, 1)) * n[0] + index1(x.x, 0); }
  int cells() const { return n[0] * n[1] * n[2]; }
};

//! What the list is built for, fixed at construction: the shape, the cutoffs and the walls.
struct Scene {
  bool rod = false;
  bool hydro = false;  //!< the store carries hydrodynamic terms
  double radius = 0, half_segment = 0;
  double pair_cutoff = 0;    //!< axis distance below which a pair enters the list, 2R + skin [m]
  double centre_cutoff = 0;  //!< centre distance bound of listed pairs, 2R + 2a + skin [m]
  double wall_cutoff = 0;    //!< centre (cap) distance to a wall below which it is listed, R + skin [m]
  int walls = 5;             //!< planes in use: 5 (open top) or 6 (with the lid)
  Plane planes[kMaxWalls];
};

//! The lists proper, in CSR form over the particles (in the store's current order).
struct HalfList {
  std::vector<std::int32_t> pair_start;  //!< N + 1
  std::vector<std::int32_t> partner;     //!< j > i for pairs within pair_cutoff at the last rebuild
  std::vector<std::int32_t> wall_start;  //!< N + 1
  std::vector<std::uint8_t> wall_code;   //!< wall * 2 + cap
  void swap(HalfList& o) noexcept {
    pair_start.swap(o.pair_start);
    partner.swap(o.partner);
    wall_start.swap(o.wall_start);
    wall_code.swap(o.wall_code);
  }
};

//! The neighbour list as of the last rebuild.
struct NeighbourList {
  Grid grid;
  std::vector<std::int32_t> cell_start;  //!< cells + 1: the particles of cell c are [cell_start[c], cell_start[c + 1])
  HalfList lists;
  std::vector<Vec3> ref_position, ref_axis;  //!< at the last rebuild (the skin criterion)
};

//! Buffers of the rebuild, kept so that a rebuild allocates nothing once sizes have settled.
struct RebuildScratch {
  std::vector<std::int32_t> cell_of;  //!< per particle
  std::vector<std::uint32_t> order;   //!< new index -> old index
  std::vector<std::int32_t> new_index, cell_fill;
  PermuteScratch permute;
  std::vector<std::vector<std::int32_t>> part_partner, part_count;  //!< per thread range
};

//! The thread ranges: one contiguous particle range per thread.
struct Threads {
  int used = 1;                     //!< threads used
  int requested = 1;                //!< asked for (Parameters::threads, 0 resolved)
  std::vector<std::int32_t> chunk;  //!< used + 1 particle range boundaries
};

//! Re-sorts the store by (cell, id), rebuilds the lists, carries the histories of touching pairs
//! and wall contacts over, resets the skin reference and the thread ranges. Depends only on the
//! state, never on earlier rebuilds.
void rebuild(Engine::Impl& e);

//! Thread ranges of equal estimated work (one unit per particle, per pair entry, per wall entry).
void set_chunks(Engine::Impl& e);

}  // namespace fluidbed::dem::detail
