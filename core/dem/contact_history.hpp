#pragma once
// Contact histories (private to core/dem): the tangential spring and the EPSD2 rolling torque of
// every touching pair and wall contact, stored per entry of the neighbour list
// (neighbour_list.hpp); carried over a rebuild, exported keyed by ids and imported again
// (Engine::export_state / import_state, a bit-identical resume).
//
// A pair's histories are those of its first particle against the second; seen from the other
// particle both change sign. Every place that moves a pair's histories between two orders (the
// rebuild's new indices, ids on export and import) goes through orient_pair, and every place that
// stores them into the list through put_pair_history.
#include <cstdint>
#include <utility>
#include <vector>

#include "common/vec3.hpp"
#include "dem/engine.hpp"
#include "dem/neighbour_list.hpp"

namespace fluidbed::dem::detail {

//! Per entry of the half list (pairs) and of the wall candidates.
struct ContactHistory {
  std::vector<std::uint8_t> touching;  //!< the pair touched at the last evaluation (history may be non-zero)
  std::vector<Vec3> shear, roll;       //!< roll only for EPSD2
  std::vector<std::uint8_t> wall_touching;
  std::vector<Vec3> wall_shear, wall_roll;
  void swap(ContactHistory& o) noexcept {
    touching.swap(o.touching);
    shear.swap(o.shear);
    roll.swap(o.roll);
    wall_touching.swap(o.wall_touching);
    wall_shear.swap(o.wall_shear);
    wall_roll.swap(o.wall_roll);
  }
};

//! The lists and histories before the last rebuild (old indices), for the carry-over; their
//! storage is reused by the next lists.
struct PreviousLists {
  HalfList lists;
  ContactHistory history;
};

//! Orders a pair (a, b) so that a < b (indices or ids); when they change places the histories
//! are seen from the other particle and change sign.
template <class Key>
inline void orient_pair(Key& a, Key& b, Vec3& shear, Vec3& roll) {
  if (a > b) {
    std::swap(a, b);
    shear = -shear;
    roll = -roll;
  }
}

//! Stores the histories of the pair (i, j), seen from i, into its entry of the half list and marks
//! it touching (roll only when has_roll). False when the pair is not in the list.
bool put_pair_history(const HalfList& list, ContactHistory& h, bool has_roll, std::int32_t i, std::int32_t j,
                      Vec3 shear, Vec3 roll);

//! Stores the histories of the wall contact `code` (wall * 2 + cap) of particle i. False when the
//! contact is not among i's wall candidates.
bool put_wall_history(const HalfList& list, ContactHistory& h, bool has_roll, std::int32_t i, int code,
                      const Vec3& shear, const Vec3& roll);

//! Carries the histories of the touching pairs and wall contacts of `old` (in old indices) into
//! the new lists; new_index maps an old index to the new one. A touching pair is always within
//! the cutoff, so it is found. Parallel over old particles on `threads` threads.
void carry_histories(const PreviousLists& old, const std::vector<std::int32_t>& new_index, bool has_roll, int threads,
                     const HalfList& list, ContactHistory& h);

//! Engine::export_state and Engine::import_state.
ContactState export_contact_state(const Engine::Impl& e);
void import_contact_state(Engine::Impl& e, const ContactState& state);

}  // namespace fluidbed::dem::detail
