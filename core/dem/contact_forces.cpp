#include "dem/contact_forces.hpp"

#include <algorithm>
#include <cmath>

#include "dem/contact_kernels.hpp"
#include "dem/engine_impl.hpp"
#include "dem/segments.hpp"

// The steps of the pair loop must inline into it (they share its locals); GCC may otherwise keep
// them out of line once there are several instantiations.
#define FLUIDBED_HOT [[gnu::always_inline]] inline

namespace fluidbed::dem::detail {

namespace {

//! Raw pointers into a Soa3 for the hot loops (no reloads of the member pointers).
struct Soa3Ref {
  double* __restrict x;
  double* __restrict y;
  double* __restrict z;
  explicit Soa3Ref(Soa3& s) : x(s.x), y(s.y), z(s.z) {}
  Vec3 get(int c) const { return {x[c], y[c], z[c]}; }
  void put(int c, const Vec3& a) const {
    x[c] = a.x;
    y[c] = a.y;
    z[c] = a.z;
  }
};

//! The contact law over a batch, one SIMD lane per contact (branch-free contact_response). The
//! arrays are taken into local restrict pointers so that GCC sees a plain SoA loop.
template <bool Rod, RollingModel Rolling, bool Update>
void respond_batch(ContactBatch& b, int n, const ContactLaw& law, double dt, bool limit, double R) {
  const double tiny = 1e-12 * R;
  const double* __restrict ax = b.a.x, * __restrict ay = b.a.y, * __restrict az = b.a.z;
  const double* __restrict vx = b.v.x, * __restrict vy = b.v.y, * __restrict vz = b.v.z;
  const double* __restrict wx = b.w.x, * __restrict wy = b.w.y, * __restrict wz = b.w.z;
  const double* __restrict dwx = b.dw.x, * __restrict dwy = b.dw.y, * __restrict dwz = b.dw.z;
  const double* __restrict aix = b.arm_i.x, * __restrict aiy = b.arm_i.y, * __restrict aiz = b.arm_i.z;
  const double* __restrict ajx = b.arm_j.x, * __restrict ajy = b.arm_j.y, * __restrict ajz = b.arm_j.z;
  const double* __restrict dl = b.delta.data();
  double* __restrict sx = b.shear.x, * __restrict sy = b.shear.y, * __restrict sz = b.shear.z;
  double* __restrict rx = b.roll.x, * __restrict ry = b.roll.y, * __restrict rz = b.roll.z;
  double* __restrict fx = b.force.x, * __restrict fy = b.force.y, * __restrict fz = b.force.z;
  double* __restrict tix = b.torque_i.x, * __restrict tiy = b.torque_i.y, * __restrict tiz = b.torque_i.z;
  double* __restrict tjx = b.torque_j.x, * __restrict tjy = b.torque_j.y, * __restrict tjz = b.torque_j.z;
  const ContactLaw L = law;
  // straight-line code with initialised locals: GCC 12 does not vectorise struct assignments to
  // locals declared earlier in an omp simd loop
  if constexpr (!Rod) {
#pragma omp simd
    for (int c = 0; c < n; ++c) {
      const Vec3 r{ax[c], ay[c], az[c]};
      const double dist = std::sqrt(norm2(r));
      const bool apart = dist > tiny;  // coincident centres: any normal
      const Vec3 nn = select(apart, r * (1.0 / (apart ? dist : 1.0)), Vec3{0.0, 0.0, 1.0});
      const double delta = 2.0 * R - dist;
      const double arm = R - 0.5 * delta;  // both lever arms are (R - delta/2) along the normal
      const Vec3 vrel = Vec3{vx[c], vy[c], vz[c]} + arm * cross(Vec3{wx[c], wy[c], wz[c]}, nn);
      Vec3 shear{sx[c], sy[c], sz[c]}, roll{rx[c], ry[c], rz[c]}, f, m;
      contact_response<Rolling, Update>(L, dt, limit, nn, delta, vrel, Vec3{dwx[c], dwy[c], dwz[c]}, shear, roll, f, m);
      const Vec3 tt = arm * cross(nn, f);
      fx[c] = f.x, fy[c] = f.y, fz[c] = f.z;
      sx[c] = shear.x, sy[c] = shear.y, sz[c] = shear.z;
      rx[c] = roll.x, ry[c] = roll.y, rz[c] = roll.z;
      tix[c] = tt.x + m.x, tiy[c] = tt.y + m.y, tiz[c] = tt.z + m.z;
      tjx[c] = tt.x - m.x, tjy[c] = tt.y - m.y, tjz[c] = tt.z - m.z;
    }
  } else {
#pragma omp simd
    for (int c = 0; c < n; ++c) {
      const Vec3 nn{ax[c], ay[c], az[c]};
      const Vec3 arm_i{aix[c], aiy[c], aiz[c]}, arm_j{ajx[c], ajy[c], ajz[c]};
      Vec3 shear{sx[c], sy[c], sz[c]}, roll{rx[c], ry[c], rz[c]}, f, m;
      contact_response<Rolling, Update>(L, dt, limit, nn, dl[c], Vec3{vx[c], vy[c], vz[c]},
                                        Vec3{dwx[c], dwy[c], dwz[c]}, shear, roll, f, m);
      const Vec3 ti = cross(arm_i, f) + m, tj = -cross(arm_j, f) - m;
      fx[c] = f.x, fy[c] = f.y, fz[c] = f.z;
      sx[c] = shear.x, sy[c] = shear.y, sz[c] = shear.z;
      rx[c] = roll.x, ry[c] = roll.y, rz[c] = roll.z;
      tix[c] = ti.x, tiy[c] = ti.y, tiz[c] = ti.z;
      tjx[c] = tj.x, tjy[c] = tj.y, tjz[c] = tj.z;
    }
  }
}

//! A listed contact that does not touch (any more) forgets its histories.
template <RollingModel Rolling>
inline void forget(std::uint8_t& touching, Vec3& shear, Vec3* roll) {
  if (touching) {
    touching = 0;
    shear = Vec3{};
    if constexpr (Rolling == RollingModel::epsd2) *roll = Vec3{};
  }
}

//! Pointers into a ContactBatch for the hot loops.
struct BatchRefs {
  Soa3Ref a, v, w, dw, shear, roll, arm_i, arm_j, force, torque_i, torque_j;
  std::int32_t* __restrict k;
  std::int32_t* __restrict i;
  std::int32_t* __restrict j;
  double* __restrict delta;
  explicit BatchRefs(ContactBatch& b)
      : a(b.a),
        v(b.v),
        w(b.w),
        dw(b.dw),
        shear(b.shear),
        roll(b.roll),
        arm_i(b.arm_i),
        arm_j(b.arm_j),
        force(b.force),
        torque_i(b.torque_i),
        torque_j(b.torque_j),
        k(b.k.data()),
        i(b.i.data()),
        j(b.j.data()),
        delta(b.delta.data()) {}
};

//! The particle arrays the pair loop reads (u: rods only).
struct ParticleRefs {
  const Vec3* x;
  const Vec3* v;
  const Vec3* w;
  const Vec3* u;
};

//! The half list and its histories (roll: EPSD2 only).
struct PairRefs {
  const std::int32_t* start;
  const std::int32_t* partner;
  std::uint8_t* touching;
  Vec3* shear;
  Vec3* roll;
};

//! The contact radii of the pair loop.
struct PairGeometry {
  double R, a;      //!< radius, half segment [m]
  double contact2;  //!< (2R)^2: touching below
  double large2;    //!< R^2: spheres overlapping by more than R below
  double centre2;   //!< (2R + 2a)^2: rods whose centres are farther cannot touch
  double tiny;      //!< 1e-12 R: coincident points
};

//! Gravity on every particle of [begin, end), no torque.
FLUIDBED_HOT void reset_forces(Vec3* F, Vec3* T, const Vec3& weight, std::int32_t begin, std::int32_t end) {
  for (std::int32_t i = begin; i < end; ++i) {
    F[i] = weight;
    T[i] = Vec3{};
  }
}

//! Step 3: the batch's n forces and torques in list order (histories written back with Update);
//! contributions to particles at or after `end` (later ranges) are deferred.
template <RollingModel Rolling, bool Update>
FLUIDBED_HOT void scatter_batch(const BatchRefs& b, int n, const PairRefs& l, Vec3* F, Vec3* T, std::int32_t end,
                                std::vector<Deferred>& deferred) {
  for (int q = 0; q < n; ++q) {
    const std::int32_t k = b.k[q], i = b.i[q], j = b.j[q];
    l.touching[k] = 1;
    if constexpr (Update) {
      l.shear[k] = b.shear.get(q);
      if constexpr (Rolling == RollingModel::epsd2) l.roll[k] = b.roll.get(q);
    }
    const Vec3 f = b.force.get(q);
    F[i] += f;
    T[i] += b.torque_i.get(q);
    if (j < end) {
      F[j] -= f;
      T[j] += b.torque_j.get(q);
    } else {
      deferred.push_back({j, -f, b.torque_j.get(q)});
    }
  }
}

//! The lid's counts of one thread range.
struct LidTally {
  std::int64_t contacts = 0, starts = 0;
  double force = 0.0;  //!< upward, on the lid [N]
  Vec3 side_force;     //!< of the four side walls on the particles [N] (the momentum balance, docs/study.md)
  Vec3 floor_force;    //!< of the floor z = 0 on the particles [N]
};

//! Step 4: the wall contacts of rows [first_row, last_row) (few contacts: scalar); the lid's into `lid`.
template <bool Rod, RollingModel Rolling, bool Update>
FLUIDBED_HOT void wall_contacts_of_rows(Engine::Impl& e, std::int32_t first_row, std::int32_t last_row,
                                        const ParticleRefs& p, Vec3* F, Vec3* T, std::int64_t& wall_contacts,
                                        std::int64_t& large, LidTally& lid, DeepestContact& deepest) {
  const double R = e.scene.radius, a = e.scene.half_segment, dt = e.params.dt;
  const bool limit = e.params.contact.limit_normal_force;
  const ContactLaw& wl = e.laws.wall;
  const Vec3* x = p.x;
  const Vec3* v = p.v;
  const Vec3* w = p.w;
  const Vec3* u = p.u;
  Vec3 no_roll;
  const std::int32_t* wstart = e.list.lists.wall_start.data();
  const std::uint8_t* wcode = e.list.lists.wall_code.data();
  std::uint8_t* wtouching = e.history.wall_touching.data();
  Vec3* wshear = e.history.wall_shear.data();
  Vec3* wroll = Rolling == RollingModel::epsd2 ? e.history.wall_roll.data() : nullptr;
  for (std::int32_t i = first_row; i < last_row; ++i) {
    for (std::int32_t k = wstart[i]; k < wstart[i + 1]; ++k) {
      const int code = wcode[k];
      const Plane& pl = e.scene.planes[code >> 1];
      Vec3 offset{};
      if constexpr (Rod) offset = (code & 1 ? a : -a) * u[i];
      const double dist = dot(pl.normal, x[i] + offset) - pl.offset;
      const double delta = R - dist;
      if (delta <= 0.0) {
        forget<Rolling>(wtouching[k], wshear[k], wroll + k);
        continue;
      }
      const bool began = !wtouching[k];
      wtouching[k] = 1;
      ++wall_contacts;
      large += delta > R;
      deepest.offer(delta, i);
      const Vec3 nn = -pl.normal;
      const Vec3 arm = offset + dist * nn;  // to the contact point on the wall plane
      const Vec3 vrel = v[i] + cross(w[i], arm);
      Vec3 f, m;
      contact_response<Rolling, Update>(wl, dt, limit, nn, delta, vrel, w[i], wshear[k],
                                        Rolling == RollingModel::epsd2 ? wroll[k] : no_roll, f, m);
      F[i] += f;
      T[i] += cross(arm, f) + m;
      if ((code >> 1) < 4)
        lid.side_force += f;
      else if ((code >> 1) == 4)
        lid.floor_force += f;
      if ((code >> 1) == kLid) {
        ++lid.contacts;
        lid.starts += began;
        lid.force -= f.z;  // the particle pushes the lid with -f
      }
    }
  }
}

//! Pair and wall contacts of the rows of one thread range, in batches: gather the touching pairs
//! of as many whole rows as fit, one vectorised pass over the contact law, scatter in list order
//! (deterministic), then the walls of these rows.
template <bool Rod, RollingModel Rolling, bool Update>
void forces_of_range(Engine::Impl& e, int c, std::int64_t& contacts, std::int64_t& wall_contacts, std::int64_t& large,
                     LidTally& lid, DeepestContact& deepest) {
  ParticleStore& s = e.store;
  const ParticleRefs p{s.position.data(), s.velocity.data(), s.omega.data(), Rod ? s.axis.data() : nullptr};
  Vec3* F = s.force.data();
  Vec3* T = s.torque.data();
  const double R = e.scene.radius, a = e.scene.half_segment, dt = e.params.dt;
  const PairGeometry g{R, a, 4.0 * R * R, R * R, (2.0 * R + 2.0 * a) * (2.0 * R + 2.0 * a), 1e-12 * R};
  const bool limit = e.params.contact.limit_normal_force;
  const ContactLaw& pl = e.laws.pair;
  const Vec3 weight = s.mass * e.params.gravity;
  const PairRefs l{e.list.lists.pair_start.data(), e.list.lists.partner.data(), e.history.touching.data(),
                   e.history.shear.data(), Rolling == RollingModel::epsd2 ? e.history.roll.data() : nullptr};
  const std::int32_t begin = e.threads.chunk[c], end = e.threads.chunk[c + 1];
  auto& deferred = e.forces.deferred[c];
  deferred.clear();
  ContactBatch& batch = e.forces.batches[c];
  const int capacity = batch.capacity;
  const BatchRefs b(batch);
  // the gather (step 1) stays in this function: split out, GCC fuses some rod products
  // differently (other FMA contractions: not bit-identical to the kernel it replaced)
  const Vec3* x = p.x;
  const Vec3* v = p.v;
  const Vec3* w = p.w;
  const Vec3* u = p.u;
  const double contact2 = g.contact2, large2 = g.large2, centre2 = g.centre2, tiny = g.tiny;
  const std::int32_t* start = l.start;
  const std::int32_t* partner = l.partner;
  std::uint8_t* touching = l.touching;
  Vec3* shear = l.shear;
  Vec3* roll = l.roll;
  const Soa3Ref &ba = b.a, &bv = b.v, &bw = b.w, &bdw = b.dw, &bshear = b.shear, &broll = b.roll, &barm_i = b.arm_i,
                &barm_j = b.arm_j;
  std::int32_t* __restrict bk = b.k;
  std::int32_t* __restrict bi = b.i;
  std::int32_t* __restrict bj = b.j;
  double* __restrict bdelta = b.delta;
  Vec3 no_roll;

  reset_forces(F, T, weight, begin, end);
  double closest_r2 = contact2;  // spheres: the closest touching pair, its overlap taken once at the end
  std::int32_t closest_row = -1;
  std::int32_t row = begin;
  while (row < end) {
    // 1. gather the touching pairs of as many rows as fit
    int n = 0, m = 0;  // contacts, list entries
    const std::int32_t first_row = row;
    for (; row < end && m + (start[row + 1] - start[row]) <= capacity; ++row) {
      const std::int32_t i = row;
      const Vec3 xi = x[i];
      if constexpr (!Rod) {
        const Vec3 vi = v[i], wi = w[i];
        for (std::int32_t k = start[i]; k < start[i + 1]; ++k, ++m) {
          const std::int32_t j = partner[k];
          const Vec3 r = x[j] - xi;
          const double r2 = norm2(r);
          if (r2 >= contact2) {
            forget<Rolling>(touching[k], shear[k], roll + k);
            continue;
          }
          large += r2 < large2;
          if (r2 < closest_r2) closest_r2 = r2, closest_row = i;  // the deepest sphere pair: 2R - sqrt(r2)
          ba.put(n, r);
          bv.put(n, vi - v[j]);
          bw.put(n, wi + w[j]);
          bdw.put(n, wi - w[j]);
          bshear.put(n, shear[k]);
          broll.put(n, Rolling == RollingModel::epsd2 ? roll[k] : no_roll);
          bk[n] = k;
          bi[n] = i;
          bj[n] = j;
          ++n;
        }
      } else {
        // rods: the exact segment distance per entry (scalar, branching closest_points: cheaper
        // than a branch-free SIMD pass over every entry, see docs/dem.md)
        const Vec3 vi = v[i], wi = w[i], ui = u[i];
        for (std::int32_t k = start[i]; k < start[i + 1]; ++k, ++m) {
          const std::int32_t j = partner[k];
          const Vec3 r = x[j] - xi;
          const Vec3 uj = u[j];
          double d2 = contact2;
          SegmentParameters cp;
          Vec3 d;
          if (norm2(r) < centre2) {
            cp = closest_points(r, ui, a, uj, a);
            d = r + cp.t * uj - cp.s * ui;
            d2 = norm2(d);
          }
          if (d2 >= contact2) {
            forget<Rolling>(touching[k], shear[k], roll + k);
            continue;
          }
          const double dist = std::sqrt(d2);
          Vec3 nn;
          if (dist > tiny) {
            nn = d * (1.0 / dist);
          } else {  // axes intersect: normal to both axes, else along the centres, else any
            const Vec3 c2 = cross(ui, uj);
            const double lc = norm(c2), lr = norm(r);
            nn = lc > 1e-9 ? c2 / lc : (lr > tiny ? r / lr : any_normal(ui));
          }
          const double delta = 2.0 * R - dist;
          large += delta > R;
          deepest.offer(delta, i);
          const Vec3 arm_i = cp.s * ui + (R - 0.5 * delta) * nn, arm_j = arm_i - r;
          ba.put(n, nn);
          bdelta[n] = delta;
          bv.put(n, vi + cross(wi, arm_i) - v[j] - cross(w[j], arm_j));
          barm_i.put(n, arm_i);
          barm_j.put(n, arm_j);
          bdw.put(n, wi - w[j]);
          bshear.put(n, shear[k]);
          broll.put(n, Rolling == RollingModel::epsd2 ? roll[k] : no_roll);
          bk[n] = k;
          bi[n] = i;
          bj[n] = j;
          ++n;
        }
      }
    }
    // 2. the contact law, vectorised
    respond_batch<Rod, Rolling, Update>(batch, n, pl, dt, limit, R);
    // 3. scatter in list order
    scatter_batch<Rolling, Update>(b, n, l, F, T, end, deferred);
    contacts += n;
    // 4. walls of these rows
    wall_contacts_of_rows<Rod, Rolling, Update>(e, first_row, row, p, F, T, wall_contacts, large, lid, deepest);
  }
  if (closest_row >= 0) deepest.offer(2.0 * R - std::sqrt(closest_r2), closest_row);
}

//! Contributions to particles of later ranges, in a fixed order (range of origin, then loop order).
void apply_deferred(Engine::Impl& e) {
  const int threads = e.threads.used;
  Vec3* F = e.store.force.data();
  Vec3* T = e.store.torque.data();
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int c = 1; c < threads; ++c) {
    const std::int32_t begin = e.threads.chunk[c], end = e.threads.chunk[c + 1];
    for (int o = 0; o < c; ++o)
      for (const auto& d : e.forces.deferred[o])
        if (d.j >= begin && d.j < end) {
          F[d.j] += d.force;
          T[d.j] += d.torque;
        }
  }
}

//! The contact counts of the ranges into the statistics; `update`: a step (not the initial
//! evaluation), which adds to the lid's totals.
void count_contacts(Engine::Impl& e, bool update) {
  std::int64_t contacts = 0, wall_contacts = 0;
  Vec3 side, floor;
  for (int c = 0; c < e.threads.used; ++c) {
    contacts += e.forces.contacts[c];
    wall_contacts += e.forces.wall_contacts[c];
    side += e.forces.side_force[c];
    floor += e.forces.floor_force[c];
    e.stats.large_overlaps += e.forces.large[c];
    const DeepestContact& d = e.forces.deepest[c];
    if (d.row >= 0 && d.overlap > e.stats.deepest_overlap) {  // range order: deterministic for a thread count
      e.stats.deepest_overlap = d.overlap;
      e.stats.deepest_overlap_id = e.store.id[static_cast<std::size_t>(d.row)];
      e.stats.deepest_overlap_step = e.step;
    }
  }
  e.stats.pair_contacts = contacts;
  e.stats.wall_contacts = wall_contacts;
  e.stats.side_wall_force = side;
  e.stats.floor_force = floor;
  e.stats.contacts_per_particle = e.size() ? 2.0 * static_cast<double>(contacts) / static_cast<double>(e.size()) : 0.0;
  if (!e.params.closed_top) return;
  std::int64_t lid_contacts = 0, lid_starts = 0;
  double lid_force = 0.0;
  for (int c = 0; c < e.threads.used; ++c) {  // range order: deterministic for a thread count
    lid_contacts += e.forces.lid_contacts[c];
    lid_starts += e.forces.lid_starts[c];
    lid_force += e.forces.lid_force[c];
  }
  e.stats.lid_contacts = lid_contacts;
  e.stats.lid_force = lid_force;
  if (!update) return;
  e.stats.lid_contact_starts += lid_starts;
  e.stats.lid_impulse += lid_force * e.params.dt;
  e.stats.lid_peak_force = std::max(e.stats.lid_peak_force, lid_force);
}

}  // namespace

template <bool Rod, RollingModel Rolling, bool Update>
void compute_forces(Engine::Impl& e) {
  const auto t0 = Clock::now();
  const int threads = e.threads.used;
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int c = 0; c < threads; ++c) {
    std::int64_t contacts = 0, wall_contacts = 0, large = 0;
    LidTally lid;
    DeepestContact deepest;
    forces_of_range<Rod, Rolling, Update>(e, c, contacts, wall_contacts, large, lid, deepest);
    e.forces.deepest[c] = deepest;
    e.forces.contacts[c] = contacts;
    e.forces.wall_contacts[c] = wall_contacts;
    e.forces.large[c] = large;
    e.forces.lid_contacts[c] = lid.contacts;
    e.forces.lid_starts[c] = lid.starts;
    e.forces.lid_force[c] = lid.force;
    e.forces.side_force[c] = lid.side_force;
    e.forces.floor_force[c] = lid.floor_force;
  }
  if (threads > 1) apply_deferred(e);
  count_contacts(e, Update);
  e.stats.time.forces += seconds_since(t0);
}

template <bool Rod, RollingModel Rolling>
void compute_forces_dispatch(Engine::Impl& e, bool update) {
  if (update)
    compute_forces<Rod, Rolling, true>(e);
  else
    compute_forces<Rod, Rolling, false>(e);
}

#define FLUIDBED_DEM_FORCES(ROD, ROLLING)                                         \
  template void compute_forces<ROD, RollingModel::ROLLING, true>(Engine::Impl&);  \
  template void compute_forces<ROD, RollingModel::ROLLING, false>(Engine::Impl&); \
  template void compute_forces_dispatch<ROD, RollingModel::ROLLING>(Engine::Impl&, bool);
FLUIDBED_DEM_FOR_EACH_KERNEL(FLUIDBED_DEM_FORCES)
#undef FLUIDBED_DEM_FORCES

}  // namespace fluidbed::dem::detail
