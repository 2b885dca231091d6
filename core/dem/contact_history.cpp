#include "dem/contact_history.hpp"

#include <algorithm>
#include <string>
#include <unordered_map>

#include "common/errors.hpp"
#include "dem/engine_impl.hpp"

namespace fluidbed::dem::detail {

bool put_pair_history(const HalfList& list, ContactHistory& h, bool has_roll, std::int32_t i, std::int32_t j,
                      Vec3 shear, Vec3 roll) {
  orient_pair(i, j, shear, roll);
  const auto b = list.partner.begin() + list.pair_start[i], e = list.partner.begin() + list.pair_start[i + 1];
  const auto it = std::lower_bound(b, e, j);  // rows are ascending
  if (it == e || *it != j) return false;
  const auto k = it - list.partner.begin();
  h.touching[k] = 1;
  h.shear[k] = shear;
  if (has_roll) h.roll[k] = roll;
  return true;
}

bool put_wall_history(const HalfList& list, ContactHistory& h, bool has_roll, std::int32_t i, int code,
                      const Vec3& shear, const Vec3& roll) {
  bool found = false;
  for (std::int32_t k = list.wall_start[i]; k < list.wall_start[i + 1]; ++k) {
    if (list.wall_code[k] != code) continue;
    h.wall_touching[k] = 1;
    h.wall_shear[k] = shear;
    if (has_roll) h.wall_roll[k] = roll;
    found = true;
  }
  return found;
}

void carry_histories(const PreviousLists& old, const std::vector<std::int32_t>& new_index, bool has_roll, int threads,
                     const HalfList& list, ContactHistory& h) {
  const HalfList& ol = old.lists;
  const ContactHistory& oh = old.history;
  const std::size_t N = new_index.size();
  // every old entry has its own new entry (a pair is listed once), so the writes never collide
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t io = 0; io < N; ++io) {
    for (std::int32_t ko = ol.pair_start[io]; ko < ol.pair_start[io + 1]; ++ko) {
      if (!oh.touching[ko]) continue;
      put_pair_history(list, h, has_roll, new_index[io], new_index[ol.partner[ko]], oh.shear[ko],
                       has_roll ? oh.roll[ko] : Vec3{});
    }
    const std::int32_t i = new_index[io];
    for (std::int32_t ko = ol.wall_start[io]; ko < ol.wall_start[io + 1]; ++ko) {
      if (!oh.wall_touching[ko]) continue;
      put_wall_history(list, h, has_roll, i, ol.wall_code[ko], oh.wall_shear[ko], has_roll ? oh.wall_roll[ko] : Vec3{});
    }
  }
}

ContactState export_contact_state(const Engine::Impl& e) {
  const ParticleStore& s = e.store;
  ContactState st;
  st.step = e.step;
  const std::size_t N = s.size();
  const auto order = order_by_id(s);
  st.ids.reserve(N);
  st.force.reserve(N);
  st.torque.reserve(N);
  for (auto k : order) {
    st.ids.push_back(s.id[k]);
    st.force.push_back(s.force[k]);
    st.torque.push_back(s.torque[k]);
  }
  if (e.params.frozen) return st;
  if (e.params.closed_top) st.lid = {true, e.stats.lid_contact_starts, e.stats.lid_impulse, e.stats.lid_peak_force};
  const bool has_roll = e.params.contact.rolling_model == RollingModel::epsd2;
  const HalfList& l = e.list.lists;
  const ContactHistory& h = e.history;
  for (std::size_t i = 0; i < N; ++i) {
    for (std::int32_t k = l.pair_start[i]; k < l.pair_start[i + 1]; ++k) {
      if (!h.touching[k]) continue;
      ContactState::Pair p{s.id[i], s.id[l.partner[k]], h.shear[k], has_roll ? h.roll[k] : Vec3{}};
      orient_pair(p.id_a, p.id_b, p.shear, p.roll);
      st.pairs.push_back(p);
    }
    for (std::int32_t k = l.wall_start[i]; k < l.wall_start[i + 1]; ++k) {
      if (!h.wall_touching[k]) continue;
      st.walls.push_back(
          {s.id[i], l.wall_code[k] >> 1, l.wall_code[k] & 1, h.wall_shear[k], has_roll ? h.wall_roll[k] : Vec3{}});
    }
  }
  std::sort(st.pairs.begin(), st.pairs.end(),
            [](const auto& p, const auto& q) { return p.id_a != q.id_a ? p.id_a < q.id_a : p.id_b < q.id_b; });
  std::sort(st.walls.begin(), st.walls.end(), [](const auto& p, const auto& q) {
    if (p.id != q.id) return p.id < q.id;
    return p.wall != q.wall ? p.wall < q.wall : p.cap < q.cap;
  });
  return st;
}

void import_contact_state(Engine::Impl& e, const ContactState& st) {
  ParticleStore& s = e.store;
  const std::size_t N = s.size();
  if (st.ids.size() != N || st.force.size() != N || st.torque.size() != N)
    throw InputError("dem checkpoint: holds " + std::to_string(st.ids.size()) + " particles, the store " +
                     std::to_string(N));
  auto index_of = [&]() {
    std::unordered_map<std::int64_t, std::int32_t> map;
    map.reserve(N);
    for (std::size_t i = 0; i < N; ++i) map.emplace(s.id[i], static_cast<std::int32_t>(i));
    return map;
  };
  auto find = [](const std::unordered_map<std::int64_t, std::int32_t>& map, std::int64_t id) {
    const auto it = map.find(id);
    if (it == map.end()) throw InputError("dem checkpoint: particle id " + std::to_string(id) + " is not in the store");
    return it->second;
  };
  {
    const auto map = index_of();
    for (std::size_t k = 0; k < N; ++k) {
      const auto i = find(map, st.ids[k]);
      s.force[i] = st.force[k];
      s.torque[i] = st.torque[k];
    }
  }
  e.step = st.step;
  if (e.params.frozen) return;
  // the lid's totals continue (a state without them, such as a settled bed's, starts them at 0)
  e.stats.lid_contact_starts = st.lid.contact_starts;
  e.stats.lid_impulse = st.lid.impulse;
  e.stats.lid_peak_force = st.lid.peak_force;
  // nothing to carry over: the rebuild lists the checkpointed state, the histories come from st
  std::fill(e.history.touching.begin(), e.history.touching.end(), 0);
  std::fill(e.history.wall_touching.begin(), e.history.wall_touching.end(), 0);
  rebuild(e);
  const auto map = index_of();
  const bool has_roll = e.params.contact.rolling_model == RollingModel::epsd2;
  for (const auto& p : st.pairs) {
    const std::int32_t i = find(map, p.id_a), j = find(map, p.id_b);
    if (!put_pair_history(e.list.lists, e.history, has_roll, i, j, p.shear, p.roll))
      throw InputError("dem checkpoint: the contact of particles " + std::to_string(p.id_a) + " and " +
                       std::to_string(p.id_b) + " is farther apart than the neighbour cutoff");
  }
  for (const auto& w : st.walls) {
    if (!put_wall_history(e.list.lists, e.history, has_roll, find(map, w.id), 2 * w.wall + w.cap, w.shear, w.roll))
      throw InputError("dem checkpoint: wall contact of particle " + std::to_string(w.id) + " with wall " +
                       std::to_string(w.wall) + " is farther than the neighbour cutoff");
  }
}

}  // namespace fluidbed::dem::detail
