#include "dem/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "common/errors.hpp"
#include "dem/contact_kernels.hpp"
#include "dem/segments.hpp"

namespace fluidbed::dem {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
std::string format_g(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

//! A wall plane n.x = offset with inward unit normal n.
struct Plane {
  Vec3 normal;
  double offset;
};
constexpr int kWalls = 5;

//! A force and torque owed to a particle of a later thread range, applied after the pair loop.
struct Deferred {
  std::int32_t j;
  Vec3 force, torque;
};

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

inline bool outside(const Vec3& x, const Vec3& L) {
  return !(x.x >= 0.0 && x.x <= L.x && x.y >= 0.0 && x.y <= L.y && x.z >= 0.0 && x.z <= L.z);
}

//! Rotates unit vector u by the rotation vector phi (Rodrigues), with series for the small
//! angles of one DEM step (|phi| < 0.01: truncation below 1e-17) and renormalises.
inline Vec3 rotate(const Vec3& u, const Vec3& phi) {
  const double t2 = norm2(phi);
  double sinc, one_minus_cos_over_t2;
  if (t2 < 1e-4) {
    sinc = 1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0));
    one_minus_cos_over_t2 = 0.5 - t2 / 24.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0));
  } else {
    const double t = std::sqrt(t2);
    sinc = std::sin(t) / t;
    one_minus_cos_over_t2 = (1.0 - std::cos(t)) / t2;
  }
  const double cos_t = 1.0 - t2 * one_minus_cos_over_t2;
  const Vec3 r = cos_t * u + sinc * cross(phi, u) + (one_minus_cos_over_t2 * dot(phi, u)) * phi;
  return r / norm(r);
}

//! Three components stored as three blocks (structure of arrays) for the SIMD contact loop.
struct Soa3 {
  std::vector<double> data;
  double *x = nullptr, *y = nullptr, *z = nullptr;
  void resize(int capacity) {
    data.assign(3 * static_cast<std::size_t>(capacity), 0.0);
    x = data.data();
    y = x + capacity;
    z = y + capacity;
  }
  Vec3 get(int c) const { return {x[c], y[c], z[c]}; }
  void put(int c, const Vec3& a) {
    x[c] = a.x;
    y[c] = a.y;
    z[c] = a.z;
  }
};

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

//! The touching pairs of a few rows, gathered for one vectorised pass over the contact law.
//! Spheres: a = x_j - x_i, v = v_i - v_j, w = omega_i + omega_j. Rods: a = the unit normal,
//! delta the overlap, v = the relative contact velocity, arm_i/arm_j from the centres.
struct ContactBatch {
  int capacity = 0;  //!< list entries per batch; rows are added while they fit
  // contacts (touching pairs)
  std::vector<std::int32_t> k, i, j;
  std::vector<double> delta;
  Soa3 a, v, w, dw, shear, roll, arm_i, arm_j, force, torque_i, torque_j;
  ContactBatch() { reserve(384); }
  void reserve(int n) {
    if (n <= capacity) return;
    capacity = n;
    for (auto* v32 : {&k, &i, &j}) v32->resize(n);
    delta.resize(n);
    for (Soa3* f : {&a, &v, &w, &dw, &shear, &roll, &arm_i, &arm_j, &force, &torque_i, &torque_j}) f->resize(n);
  }
};

}  // namespace

struct Engine::Impl {
  Parameters params;
  ParticleStore& store;
  ContactLaws laws;
  std::vector<ContactTime> times;
  bool rod = false;
  bool hydro = false;
  int threads = 1;            //!< used
  int threads_requested = 1;  //!< asked for (Parameters::threads, 0 resolved)
  double radius = 0, half_segment = 0;
  double pair_cutoff = 0;   //!< axis distance below which a pair enters the list, 2R + skin [m]
  double centre_cutoff = 0; //!< centre distance bound of listed pairs, 2R + 2a + skin [m]
  double wall_cutoff = 0;   //!< centre (cap) distance to a wall below which it is listed, R + skin [m]
  Plane planes[kWalls];

  Grid grid;
  // scratch of the rebuild, kept so that a rebuild allocates nothing once sizes have settled
  std::vector<std::int32_t> cell_of;      // per particle
  std::vector<std::uint32_t> order;       // new index -> old index
  std::vector<std::int32_t> new_index, cell_fill;
  PermuteScratch permute_scratch;
  std::vector<std::vector<std::int32_t>> part_partner, part_count;
  std::vector<std::int32_t> cell_start;   // cells + 1
  // half list (CSR): partner j > i for pairs within pair_cutoff at the last rebuild
  std::vector<std::int32_t> pair_start, partner;
  std::vector<std::uint8_t> touching;     // the pair touched at the last evaluation (history may be non-zero)
  std::vector<Vec3> shear, roll;          // roll only for EPSD2
  // wall candidates (CSR): code = wall * 2 + cap
  std::vector<std::int32_t> wall_start;
  std::vector<std::uint8_t> wall_code, wall_touching;
  std::vector<Vec3> wall_shear, wall_roll;
  std::vector<Vec3> ref_position, ref_axis;  // at the last rebuild
  // the lists before the last rebuild (old indices), for carrying histories over; storage reused
  std::vector<std::int32_t> old_pair_start, old_partner, old_wall_start;
  std::vector<std::uint8_t> old_touching, old_wall_code, old_wall_touching;
  std::vector<Vec3> old_shear, old_roll, old_wall_shear, old_wall_roll;

  std::vector<std::int32_t> chunk;        // threads + 1 particle range boundaries
  std::vector<std::vector<Deferred>> deferred;
  std::vector<ContactBatch> batches;      // one per thread range
  std::vector<std::int64_t> chunk_contacts, chunk_wall_contacts, chunk_large, chunk_outside;
  std::vector<std::uint8_t> chunk_rebuild;
  std::vector<double> chunk_check;

  Statistics stats;
  std::int64_t step = 0;

  void (*step_fn)(Impl&) = nullptr;
  void (*force_fn)(Impl&, bool update) = nullptr;

  Impl(const Parameters& p, ParticleStore& s) : params(p), store(s) {}

  std::size_t size() const { return store.size(); }
  void rebuild();
  void set_chunks();
  void check_finite(std::int64_t at_step) const;
  [[noreturn]] void report_non_finite(std::int64_t at_step) const;
};

// ------------------------------------------------------------------------------------------------
// Neighbour list

namespace {

//! Rows first..last of the half list. Particles are sorted by cell and cells numbered x fastest,
//! so the forward neighbours of cell (x, y, z) form five contiguous index ranges: the rest of its
//! own cell with cell x+1, cells x-1..x+1 of row y+1, and of rows y-1, y, y+1 in layer z+1. Every
//! row comes out ascending (the history look-up relies on it).
template <bool Rod>
void build_rows(const Engine::Impl& e, const Vec3* x, const Vec3* u, double a, std::size_t first, std::size_t last,
                std::vector<std::int32_t>& out, std::vector<std::int32_t>& count) {
  const double cut2 = e.pair_cutoff * e.pair_cutoff, centre2 = e.centre_cutoff * e.centre_cutoff;
  const int nx = e.grid.n[0], ny = e.grid.n[1], nz = e.grid.n[2];
  const std::int32_t* cs = e.cell_start.data();
  out.clear();
  count.assign(last - first, 0);
  for (std::size_t i = first; i < last; ++i) {
    const Vec3 xi = x[i];
    const int c = e.grid.cell(xi);
    const int cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
    const int x0 = cx > 0 ? cx - 1 : 0, x1 = cx + 1 < nx ? cx + 1 : nx - 1;
    // [begin, end) index ranges
    std::int32_t ranges[5][2];
    int nr = 0;
    ranges[nr][0] = static_cast<std::int32_t>(i) + 1;
    ranges[nr++][1] = cs[(cz * ny + cy) * nx + x1 + 1];
    auto row = [&](int y, int z) {
      if (y < 0 || y >= ny || z >= nz) return;
      const int base = (z * ny + y) * nx;
      ranges[nr][0] = cs[base + x0];
      ranges[nr++][1] = cs[base + x1 + 1];
    };
    row(cy + 1, cz);
    for (int y = cy - 1; y <= cy + 1; ++y) row(y, cz + 1);
    const std::size_t before = out.size();
    for (int r = 0; r < nr; ++r) {
      for (std::int32_t j = ranges[r][0]; j < ranges[r][1]; ++j) {
        const Vec3 d = x[j] - xi;
        const double r2 = norm2(d);
        if constexpr (!Rod) {
          if (r2 < cut2) out.push_back(j);
        } else if (r2 < centre2) {
          const auto cp = closest_points(d, u[i], a, u[j], a);
          if (norm2(d + cp.t * u[j] - cp.s * u[i]) < cut2) out.push_back(j);
        }
      }
    }
    count[i - first] = static_cast<std::int32_t>(out.size() - before);
  }
}

}  // namespace

void Engine::Impl::rebuild() {
  const auto t0 = Clock::now();
  const std::size_t N = size();
  const int ncells = grid.cells();

  // 1. Order by (cell, id): counting sort by cell, then each (small) cell by id.
  cell_of.resize(N);
  for (std::size_t i = 0; i < N; ++i) cell_of[i] = grid.cell(store.position[i]);
  cell_start.assign(static_cast<std::size_t>(ncells) + 1, 0);
  for (std::size_t i = 0; i < N; ++i) ++cell_start[static_cast<std::size_t>(cell_of[i]) + 1];
  for (int c = 0; c < ncells; ++c) cell_start[c + 1] += cell_start[c];
  order.resize(N);
  cell_fill.assign(cell_start.begin(), cell_start.end() - 1);
  for (std::size_t i = 0; i < N; ++i) order[cell_fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  for (int c = 0; c < ncells; ++c) {
    const auto b = order.begin() + cell_start[c], e = order.begin() + cell_start[c + 1];
    if (e - b > 1) std::sort(b, e, [&](std::uint32_t x, std::uint32_t y) { return store.id[x] < store.id[y]; });
  }
  new_index.resize(N);
  for (std::size_t k = 0; k < N; ++k) new_index[order[k]] = static_cast<std::int32_t>(k);

  // 2. Keep the old lists and histories (in old indices) for the carry-over; their storage is
  //    reused by the new lists.
  const bool has_roll = params.contact.rolling_model == RollingModel::epsd2;
  const bool carry = !pair_start.empty();
  old_pair_start.swap(pair_start);
  old_partner.swap(partner);
  old_touching.swap(touching);
  old_shear.swap(shear);
  old_roll.swap(roll);
  old_wall_start.swap(wall_start);
  old_wall_code.swap(wall_code);
  old_wall_touching.swap(wall_touching);
  old_wall_shear.swap(wall_shear);
  old_wall_roll.swap(wall_roll);

  // 3. Sort the store.
  permute(store, order, permute_scratch);

  // 4. Pair list (half): the particles after i in its own and the 13 forward cells.
  const Vec3* x = store.position.data();
  const Vec3* u = rod ? store.axis.data() : nullptr;
  const double a = half_segment;
  const int T = threads;
  part_partner.resize(T);
  part_count.resize(T);
  std::vector<std::size_t> range(T + 1);
  for (int t = 0; t <= T; ++t) range[t] = N * static_cast<std::size_t>(t) / static_cast<std::size_t>(T);
#pragma omp parallel for schedule(static, 1) num_threads(T)
  for (int t = 0; t < T; ++t) {
    if (rod)
      build_rows<true>(*this, x, u, a, range[t], range[t + 1], part_partner[t], part_count[t]);
    else
      build_rows<false>(*this, x, u, a, range[t], range[t + 1], part_partner[t], part_count[t]);
  }
  pair_start.assign(N + 1, 0);
  for (int t = 0; t < T; ++t)
    for (std::size_t i = range[t]; i < range[t + 1]; ++i) pair_start[i + 1] = pair_start[i] + part_count[t][i - range[t]];
  const std::size_t M = static_cast<std::size_t>(pair_start[N]);
  partner.resize(M);
  for (int t = 0; t < T; ++t)
    std::copy(part_partner[t].begin(), part_partner[t].end(), partner.begin() + pair_start[range[t]]);
  touching.assign(M, 0);
  shear.assign(M, Vec3{});
  if (has_roll) roll.assign(M, Vec3{});
  int longest = 0;
  for (std::size_t i = 0; i < N; ++i) longest = std::max(longest, pair_start[i + 1] - pair_start[i]);
  for (auto& b : batches) b.reserve(longest);

  // 5. Wall candidates.
  wall_start.assign(N + 1, 0);
  wall_code.clear();
  for (std::size_t i = 0; i < N; ++i) {
    for (int w = 0; w < kWalls; ++w) {
      const Plane& p = planes[w];
      if (!rod) {
        if (dot(p.normal, x[i]) - p.offset < wall_cutoff) wall_code.push_back(static_cast<std::uint8_t>(2 * w));
      } else {
        for (int cap = 0; cap < 2; ++cap) {
          const Vec3 c = x[i] + (cap ? a : -a) * u[i];
          if (dot(p.normal, c) - p.offset < wall_cutoff) wall_code.push_back(static_cast<std::uint8_t>(2 * w + cap));
        }
      }
    }
    wall_start[i + 1] = static_cast<std::int32_t>(wall_code.size());
  }
  wall_touching.assign(wall_code.size(), 0);
  wall_shear.assign(wall_code.size(), Vec3{});
  if (has_roll) wall_roll.assign(wall_code.size(), Vec3{});

  // 6. Histories carried over (a touching pair is always within the cutoff, so it is found).
  if (carry) {
    for (std::size_t io = 0; io < N; ++io) {
      for (std::int32_t ko = old_pair_start[io]; ko < old_pair_start[io + 1]; ++ko) {
        if (!old_touching[ko]) continue;
        std::int32_t i = new_index[io], j = new_index[old_partner[ko]];
        Vec3 sh = old_shear[ko], ro = has_roll ? old_roll[ko] : Vec3{};
        if (i > j) {  // the pair changed order: the histories are seen from the other particle
          std::swap(i, j);
          sh = -sh;
          ro = -ro;
        }
        const auto b = partner.begin() + pair_start[i], e = partner.begin() + pair_start[i + 1];
        const auto it = std::lower_bound(b, e, j);
        if (it == e || *it != j) continue;
        const auto k = it - partner.begin();
        touching[k] = 1;
        shear[k] = sh;
        if (has_roll) roll[k] = ro;
      }
      const std::int32_t i = new_index[io];
      for (std::int32_t ko = old_wall_start[io]; ko < old_wall_start[io + 1]; ++ko) {
        if (!old_wall_touching[ko]) continue;
        for (std::int32_t k = wall_start[i]; k < wall_start[i + 1]; ++k) {
          if (wall_code[k] != old_wall_code[ko]) continue;
          wall_touching[k] = 1;
          wall_shear[k] = old_wall_shear[ko];
          if (has_roll) wall_roll[k] = old_wall_roll[ko];
        }
      }
    }
  }

  ref_position = store.position;
  if (rod) ref_axis = store.axis;
  set_chunks();
  ++stats.rebuilds;
  stats.neighbour_pairs = static_cast<std::int64_t>(M);
  stats.time.neighbour += seconds_since(t0);
}

//! Thread ranges of equal estimated work (one unit per particle, per pair entry, per wall entry).
void Engine::Impl::set_chunks() {
  const std::size_t N = size();
  chunk.assign(threads + 1, 0);
  const double total = static_cast<double>(N) + pair_start[N] + wall_start[N];
  std::size_t i = 0;
  for (int t = 1; t < threads; ++t) {
    const double target = total * t / threads;
    while (i < N && static_cast<double>(i) + pair_start[i] + wall_start[i] < target) ++i;
    chunk[t] = static_cast<std::int32_t>(i);
  }
  chunk[threads] = static_cast<std::int32_t>(N);
}

// ------------------------------------------------------------------------------------------------
// Forces

namespace {

//! The contact law over a batch, one SIMD lane per contact (branch-free contact_response). The
//! arrays are taken into local restrict pointers so that GCC sees a plain SoA loop.
template <bool Rod, RollingModel Rolling, bool Update>
void respond_batch(ContactBatch& b, int n, const ContactLaw& law, double dt, bool limit, double R) {
  const double tiny = 1e-12 * R;
  const double *__restrict ax = b.a.x, *__restrict ay = b.a.y, *__restrict az = b.a.z;
  const double *__restrict vx = b.v.x, *__restrict vy = b.v.y, *__restrict vz = b.v.z;
  const double *__restrict wx = b.w.x, *__restrict wy = b.w.y, *__restrict wz = b.w.z;
  const double *__restrict dwx = b.dw.x, *__restrict dwy = b.dw.y, *__restrict dwz = b.dw.z;
  const double *__restrict aix = b.arm_i.x, *__restrict aiy = b.arm_i.y, *__restrict aiz = b.arm_i.z;
  const double *__restrict ajx = b.arm_j.x, *__restrict ajy = b.arm_j.y, *__restrict ajz = b.arm_j.z;
  const double* __restrict dl = b.delta.data();
  double *__restrict sx = b.shear.x, *__restrict sy = b.shear.y, *__restrict sz = b.shear.z;
  double *__restrict rx = b.roll.x, *__restrict ry = b.roll.y, *__restrict rz = b.roll.z;
  double *__restrict fx = b.force.x, *__restrict fy = b.force.y, *__restrict fz = b.force.z;
  double *__restrict tix = b.torque_i.x, *__restrict tiy = b.torque_i.y, *__restrict tiz = b.torque_i.z;
  double *__restrict tjx = b.torque_j.x, *__restrict tjy = b.torque_j.y, *__restrict tjz = b.torque_j.z;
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
      contact_response<Rolling, Update>(L, dt, limit, nn, dl[c], Vec3{vx[c], vy[c], vz[c]}, Vec3{dwx[c], dwy[c], dwz[c]},
                                        shear, roll, f, m);
      const Vec3 ti = cross(arm_i, f) + m, tj = -cross(arm_j, f) - m;
      fx[c] = f.x, fy[c] = f.y, fz[c] = f.z;
      sx[c] = shear.x, sy[c] = shear.y, sz[c] = shear.z;
      rx[c] = roll.x, ry[c] = roll.y, rz[c] = roll.z;
      tix[c] = ti.x, tiy[c] = ti.y, tiz[c] = ti.z;
      tjx[c] = tj.x, tjy[c] = tj.y, tjz[c] = tj.z;
    }
  }
}

template <RollingModel Rolling>
inline void forget(std::uint8_t& touching, Vec3& shear, Vec3* roll) {
  if (touching) {
    touching = 0;
    shear = Vec3{};
    if constexpr (Rolling == RollingModel::epsd2) *roll = Vec3{};
  }
}

//! Pair and wall contacts of the rows of one thread range, in batches: gather the touching pairs,
//! one vectorised pass over the contact law, scatter in list order (deterministic).
template <bool Rod, RollingModel Rolling, bool Update>
void forces_of_range(Engine::Impl& e, int c, std::int64_t& contacts, std::int64_t& wall_contacts, std::int64_t& large) {
  ParticleStore& s = e.store;
  const Vec3* x = s.position.data();
  const Vec3* v = s.velocity.data();
  const Vec3* w = s.omega.data();
  const Vec3* u = Rod ? s.axis.data() : nullptr;
  Vec3* F = s.force.data();
  Vec3* T = s.torque.data();
  const double R = e.radius, a = e.half_segment, dt = e.params.dt;
  const double contact2 = 4.0 * R * R, large2 = R * R, centre2 = (2.0 * R + 2.0 * a) * (2.0 * R + 2.0 * a);
  const double tiny = 1e-12 * R;
  const bool limit = e.params.contact.limit_normal_force;
  const ContactLaw& pl = e.laws.pair;
  const ContactLaw& wl = e.laws.wall;
  const Vec3 weight = s.mass * e.params.gravity;
  const std::int32_t* start = e.pair_start.data();
  const std::int32_t* partner = e.partner.data();
  std::uint8_t* touching = e.touching.data();
  Vec3* shear = e.shear.data();
  Vec3* roll = Rolling == RollingModel::epsd2 ? e.roll.data() : nullptr;
  const std::int32_t begin = e.chunk[c], end = e.chunk[c + 1];
  auto& deferred = e.deferred[c];
  deferred.clear();
  ContactBatch& batch = e.batches[c];
  const int capacity = batch.capacity;
  const Soa3Ref ba(batch.a), bv(batch.v), bw(batch.w), bdw(batch.dw), bshear(batch.shear), broll(batch.roll),
      barm_i(batch.arm_i), barm_j(batch.arm_j), bforce(batch.force), btorque_i(batch.torque_i), btorque_j(batch.torque_j);
  std::int32_t* __restrict bk = batch.k.data();
  std::int32_t* __restrict bi = batch.i.data();
  std::int32_t* __restrict bj = batch.j.data();
  double* __restrict bdelta = batch.delta.data();
  Vec3 no_roll;

  for (std::int32_t i = begin; i < end; ++i) {
    F[i] = weight;
    T[i] = Vec3{};
  }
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
    for (int q = 0; q < n; ++q) {
      const std::int32_t k = bk[q], i = bi[q], j = bj[q];
      touching[k] = 1;
      if constexpr (Update) {
        shear[k] = bshear.get(q);
        if constexpr (Rolling == RollingModel::epsd2) roll[k] = broll.get(q);
      }
      const Vec3 f = bforce.get(q);
      F[i] += f;
      T[i] += btorque_i.get(q);
      if (j < end) {
        F[j] -= f;
        T[j] += btorque_j.get(q);
      } else {
        deferred.push_back({j, -f, btorque_j.get(q)});
      }
    }
    contacts += n;

    // 4. walls of these rows (few contacts: scalar)
    const std::int32_t* wstart = e.wall_start.data();
    const std::uint8_t* wcode = e.wall_code.data();
    std::uint8_t* wtouching = e.wall_touching.data();
    Vec3* wshear = e.wall_shear.data();
    Vec3* wroll = Rolling == RollingModel::epsd2 ? e.wall_roll.data() : nullptr;
    for (std::int32_t i = first_row; i < row; ++i) {
      for (std::int32_t k = wstart[i]; k < wstart[i + 1]; ++k) {
        const int code = wcode[k];
        const Plane& p = e.planes[code >> 1];
        Vec3 offset{};
        if constexpr (Rod) offset = (code & 1 ? a : -a) * u[i];
        const double dist = dot(p.normal, x[i] + offset) - p.offset;
        const double delta = R - dist;
        if (delta <= 0.0) {
          forget<Rolling>(wtouching[k], wshear[k], wroll + k);
          continue;
        }
        wtouching[k] = 1;
        ++wall_contacts;
        large += delta > R;
        const Vec3 nn = -p.normal;
        const Vec3 arm = offset + dist * nn;  // to the contact point on the wall plane
        const Vec3 vrel = v[i] + cross(w[i], arm);
        Vec3 f, m;
        contact_response<Rolling, Update>(wl, dt, limit, nn, delta, vrel, w[i], wshear[k],
                                          Rolling == RollingModel::epsd2 ? wroll[k] : no_roll, f, m);
        F[i] += f;
        T[i] += cross(arm, f) + m;
      }
    }
  }
}

template <bool Rod, RollingModel Rolling, bool Update>
void compute_forces(Engine::Impl& e) {
  const auto t0 = Clock::now();
  const int threads = e.threads;
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int c = 0; c < threads; ++c) {
    std::int64_t contacts = 0, wall_contacts = 0, large = 0;
    forces_of_range<Rod, Rolling, Update>(e, c, contacts, wall_contacts, large);
    e.chunk_contacts[c] = contacts;
    e.chunk_wall_contacts[c] = wall_contacts;
    e.chunk_large[c] = large;
  }
  // Contributions to later ranges, in a fixed order (range of origin, then loop order).
  if (threads > 1) {
    Vec3* F = e.store.force.data();
    Vec3* T = e.store.torque.data();
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int c = 1; c < threads; ++c) {
      const std::int32_t begin = e.chunk[c], end = e.chunk[c + 1];
      for (int o = 0; o < c; ++o)
        for (const auto& d : e.deferred[o])
          if (d.j >= begin && d.j < end) {
            F[d.j] += d.force;
            T[d.j] += d.torque;
          }
    }
  }
  std::int64_t contacts = 0, wall_contacts = 0;
  for (int c = 0; c < threads; ++c) {
    contacts += e.chunk_contacts[c];
    wall_contacts += e.chunk_wall_contacts[c];
    e.stats.large_overlaps += e.chunk_large[c];
  }
  e.stats.pair_contacts = contacts;
  e.stats.wall_contacts = wall_contacts;
  e.stats.contacts_per_particle = e.size() ? 2.0 * static_cast<double>(contacts) / static_cast<double>(e.size()) : 0.0;
  e.stats.time.forces += seconds_since(t0);
}

template <bool Rod, RollingModel Rolling>
void compute_forces_dispatch(Engine::Impl& e, bool update) {
  if (update)
    compute_forces<Rod, Rolling, true>(e);
  else
    compute_forces<Rod, Rolling, false>(e);
}

// ------------------------------------------------------------------------------------------------
// Integration (velocity Verlet; rods: space-frame angular momentum and axis, numerics.md §4.6)

//! Half kick of the translational velocity: v += h/m (F + F_hydro) with the drag
//! beta (u_f - v) in Crank-Nicolson form (LIGGGHTS fix cfd/coupling/force/implicit):
//! v' = (v + h/m (F + F_h) + k (u_f - v/2)) / (1 + k/2), k = beta h / m.
template <bool Hydro>
inline Vec3 kick_velocity(const ParticleStore& s, std::size_t i, const Vec3& v, double h_over_m) {
  if constexpr (Hydro) {
    const double k = s.drag_beta[i] * h_over_m;
    return (v + h_over_m * (s.force[i] + s.hydro_force[i]) + k * (s.fluid_velocity[i] - 0.5 * v)) / (1.0 + 0.5 * k);
  } else {
    return v + h_over_m * s.force[i];
  }
}

template <bool Hydro>
inline Vec3 torque_of(const ParticleStore& s, std::size_t i) {
  if constexpr (Hydro)
    return s.torque[i] + s.hydro_torque[i];
  else
    return s.torque[i];
}

//! omega = I^-1 L for the axisymmetric top: L/I_t + (1/I_a - 1/I_t)(L.u)u.
inline Vec3 rod_omega(const Vec3& L, const Vec3& u, double inv_it, double inv_ia) {
  return inv_it * L + ((inv_ia - inv_it) * dot(L, u)) * u;
}

//! First half kick and drift; flags the ranges in which some particle left its skin.
template <bool Rod, bool Hydro>
void kick_drift(Engine::Impl& e) {
  ParticleStore& s = e.store;
  const double dt = e.params.dt, h = 0.5 * dt, h_over_m = h / s.mass;
  const double inv_i = 1.0 / s.inertia_transverse, inv_ia = 1.0 / s.inertia_axial;
  const double half_skin = 0.5 * e.params.contact.skin, half_skin2 = half_skin * half_skin;
  const double a = e.half_segment;
  const Vec3 L = e.params.domain;
#pragma omp parallel for schedule(static, 1) num_threads(e.threads)
  for (int c = 0; c < e.threads; ++c) {
    bool rebuild = false;
    std::int64_t out = 0;
    double check = 0.0;
    for (std::int32_t i = e.chunk[c]; i < e.chunk[c + 1]; ++i) {
      const Vec3 v = kick_velocity<Hydro>(s, i, s.velocity[i], h_over_m);
      s.velocity[i] = v;
      const Vec3 x = s.position[i] + dt * v;
      s.position[i] = x;
      out += outside(x, L);
      check += x.x + x.y + x.z;
      if constexpr (!Rod) {
        s.omega[i] += (h * inv_i) * torque_of<Hydro>(s, i);
        rebuild |= norm2(x - e.ref_position[i]) > half_skin2;
      } else {
        const Vec3 Lm = s.angular_momentum[i] + h * torque_of<Hydro>(s, i);
        s.angular_momentum[i] = Lm;
        const Vec3 u = rotate(s.axis[i], (dt * inv_i) * Lm);
        s.axis[i] = u;
        s.omega[i] = rod_omega(Lm, u, inv_i, inv_ia);
        rebuild |= norm(x - e.ref_position[i]) + a * norm(u - e.ref_axis[i]) > half_skin;
      }
    }
    e.chunk_rebuild[c] = rebuild;
    e.chunk_outside[c] = out;
    e.chunk_check[c] = check;
  }
}

//! Second half kick; sums the state per range for the cheap finiteness check.
template <bool Rod, bool Hydro>
void final_kick(Engine::Impl& e) {
  ParticleStore& s = e.store;
  const double h = 0.5 * e.params.dt, h_over_m = h / s.mass;
  const double inv_i = 1.0 / s.inertia_transverse, inv_ia = 1.0 / s.inertia_axial;
#pragma omp parallel for schedule(static, 1) num_threads(e.threads)
  for (int c = 0; c < e.threads; ++c) {
    double check = 0.0;
    for (std::int32_t i = e.chunk[c]; i < e.chunk[c + 1]; ++i) {
      const Vec3 v = kick_velocity<Hydro>(s, i, s.velocity[i], h_over_m);
      s.velocity[i] = v;
      Vec3 w;
      if constexpr (!Rod) {
        w = s.omega[i] + (h * inv_i) * torque_of<Hydro>(s, i);
      } else {
        const Vec3 Lm = s.angular_momentum[i] + h * torque_of<Hydro>(s, i);
        s.angular_momentum[i] = Lm;
        w = rod_omega(Lm, s.axis[i], inv_i, inv_ia);
      }
      s.omega[i] = w;
      const Vec3 x = s.position[i];
      check += (x.x + x.y + x.z) + (v.x + v.y + v.z) + (w.x + w.y + w.z);
    }
    e.chunk_check[c] = check;
  }
}

template <bool Rod, RollingModel Rolling, bool Hydro>
void step_once(Engine::Impl& e) {
  auto t0 = Clock::now();
  kick_drift<Rod, Hydro>(e);
  bool rebuild = false;
  std::int64_t out = 0;
  for (int c = 0; c < e.threads; ++c) {
    rebuild |= e.chunk_rebuild[c] != 0;
    out += e.chunk_outside[c];
  }
  e.stats.particles_outside = out;
  // a bad state is caught here, before the contacts spread it to the neighbours
  e.check_finite(e.step + 1);
  e.stats.time.integration += seconds_since(t0);
  if (rebuild) e.rebuild();
  compute_forces<Rod, Rolling, true>(e);
  t0 = Clock::now();
  final_kick<Rod, Hydro>(e);
  ++e.step;
  ++e.stats.steps;
  e.check_finite(e.step);
  e.stats.time.integration += seconds_since(t0);
}

template <bool Rod, RollingModel Rolling>
void (*select_step(bool hydro))(Engine::Impl&) {
  return hydro ? &step_once<Rod, Rolling, true> : &step_once<Rod, Rolling, false>;
}

template <bool Rod>
void select_kernels(Engine::Impl& e) {
  switch (e.params.contact.rolling_model) {
    case RollingModel::none:
      e.step_fn = select_step<Rod, RollingModel::none>(e.hydro);
      e.force_fn = &compute_forces_dispatch<Rod, RollingModel::none>;
      break;
    case RollingModel::epsd2:
      e.step_fn = select_step<Rod, RollingModel::epsd2>(e.hydro);
      e.force_fn = &compute_forces_dispatch<Rod, RollingModel::epsd2>;
      break;
    case RollingModel::cdt:
      e.step_fn = select_step<Rod, RollingModel::cdt>(e.hydro);
      e.force_fn = &compute_forces_dispatch<Rod, RollingModel::cdt>;
      break;
  }
}

}  // namespace

void Engine::Impl::check_finite(std::int64_t at_step) const {
  double sum = 0.0;
  for (int c = 0; c < threads; ++c) sum += chunk_check[c];
  if (!std::isfinite(sum)) report_non_finite(at_step);
}

void Engine::Impl::report_non_finite(std::int64_t at_step) const {
  const std::size_t N = size();
  std::size_t worst = N;
  for (std::size_t i = 0; i < N; ++i) {
    bool bad = !isfinite(store.position[i]) || !isfinite(store.velocity[i]) || !isfinite(store.omega[i]);
    if (rod) bad = bad || !isfinite(store.axis[i]) || !isfinite(store.angular_momentum[i]);
    if (bad && (worst == N || store.id[i] < store.id[worst])) worst = i;
  }
  char text[400];
  if (worst == N) {
    std::snprintf(text, sizeof text, "dem: the particle state overflowed at step %lld (t = %.6g s)",
                  static_cast<long long>(at_step), static_cast<double>(at_step) * params.dt);
  } else {
    const Vec3 x = store.position[worst], v = store.velocity[worst];
    std::snprintf(text, sizeof text,
                  "dem: non-finite particle state at step %lld (t = %.6g s): first offending particle id %lld, position "
                  "(%g, %g, %g) m, velocity (%g, %g, %g) m/s; check the time step, the stiffness and the hydrodynamic terms",
                  static_cast<long long>(at_step), static_cast<double>(at_step) * params.dt,
                  static_cast<long long>(store.id[worst]), x.x, x.y, x.z, v.x, v.y, v.z);
  }
  throw RunError(text);
}

// ------------------------------------------------------------------------------------------------
// Engine

Engine::Engine(const Parameters& params, ParticleStore& store) : impl_(std::make_unique<Impl>(params, store)) {
  Impl& e = *impl_;
  const std::size_t N = store.size();
  ErrorList errors;
  if (N == 0) errors.add("dem: the particle store is empty");
  if (N > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 4))
    errors.add("dem: " + std::to_string(N) + " particles are more than this engine indexes (int32 lists)");
  if (!(store.mass > 0.0) || !(store.shape.diameter > 0.0)) errors.add("dem: the particle store has no material (set_material)");
  if (!(params.dt > 0.0)) errors.add("/time/dem_step: must be > 0 s");
  if (!(params.contact.skin > 0.0)) errors.add("/contact/skin: must be > 0 m");
  errors.throw_if_any();
  if (store.position.size() != N || store.velocity.size() != N || store.omega.size() != N ||
      (store.shape.is_rod() && (store.axis.size() != N || store.angular_momentum.size() != N)))
    throw InputError("dem: the particle store's arrays have inconsistent lengths (use particles/resize)");
  // accumulators: a store read from a file may come without them
  if (store.force.size() != N) store.force.assign(N, Vec3{});
  if (store.torque.size() != N) store.torque.assign(N, Vec3{});

  e.rod = store.shape.is_rod();
  e.hydro = store.has_hydrodynamics();
  e.radius = store.shape.radius();
  e.half_segment = store.shape.half_segment();
  e.laws = make_contact_laws(params.contact, store);
  e.times = params.frozen ? dem::contact_times(params, store) : check_time_step(params, store);
  e.threads_requested = params.threads > 0 ? params.threads : std::max(1, omp_get_max_threads());
  e.threads = e.threads_requested;
  if (params.min_particles_per_thread > 0)  // small cases run on fewer threads (see Parameters)
    e.threads = static_cast<int>(std::clamp<std::size_t>(N / static_cast<std::size_t>(params.min_particles_per_thread), 1,
                                                         static_cast<std::size_t>(e.threads)));
  if (params.frozen) return;

  const Vec3 L = params.domain;
  e.planes[0] = {{1, 0, 0}, 0.0};
  e.planes[1] = {{-1, 0, 0}, -L.x};
  e.planes[2] = {{0, 1, 0}, 0.0};
  e.planes[3] = {{0, -1, 0}, -L.y};
  e.planes[4] = {{0, 0, 1}, 0.0};
  const double skin = params.contact.skin;
  e.pair_cutoff = 2.0 * e.radius + skin;
  e.centre_cutoff = e.pair_cutoff + 2.0 * e.half_segment;
  e.wall_cutoff = e.radius + skin;
  for (int k = 0; k < 3; ++k) {
    const double extent = L[k];
    e.grid.n[k] = std::max(1, static_cast<int>(std::min(extent / e.centre_cutoff, 4096.0)));
    e.grid.width[k] = extent / e.grid.n[k];
    e.grid.inv_width[k] = 1.0 / e.grid.width[k];
  }
  e.deferred.resize(e.threads);
  e.batches.resize(e.threads);
  e.chunk_contacts.assign(e.threads, 0);
  e.chunk_wall_contacts.assign(e.threads, 0);
  e.chunk_large.assign(e.threads, 0);
  e.chunk_outside.assign(e.threads, 0);
  e.chunk_rebuild.assign(e.threads, 0);
  e.chunk_check.assign(e.threads, 0.0);
  if (e.rod) {
    for (auto& u : store.axis) {
      const double l = norm(u);
      if (!(l > 0.0) || !std::isfinite(l)) throw InputError("dem: a rod axis is zero or not finite");
      if (std::abs(l - 1.0) > 1e-12) u /= l;  // leave unit axes untouched: a resumed run must not change bits
    }
    select_kernels<true>(e);
  } else {
    select_kernels<false>(e);
  }
  e.rebuild();
  e.force_fn(e, false);
}

Engine::~Engine() = default;

void Engine::step(std::int64_t count) {
  Impl& e = *impl_;
  if (e.store.size() != e.ref_position.size() && !e.params.frozen)
    throw RunError("dem: the particle store changed size under the engine");
  for (std::int64_t k = 0; k < count; ++k) {
    if (e.params.frozen) {
      ++e.step;
      ++e.stats.steps;
      continue;
    }
    e.step_fn(e);
  }
}

void Engine::force_rebuild() {
  if (impl_->params.frozen) return;
  impl_->rebuild();
}

const Statistics& Engine::statistics() const noexcept { return impl_->stats; }
const Parameters& Engine::parameters() const noexcept { return impl_->params; }
const ContactLaws& Engine::laws() const noexcept { return impl_->laws; }
const std::vector<ContactTime>& Engine::contact_times() const noexcept { return impl_->times; }
std::int64_t Engine::step_count() const noexcept { return impl_->step; }
double Engine::time() const noexcept { return static_cast<double>(impl_->step) * impl_->params.dt; }
ParticleStore& Engine::store() noexcept { return impl_->store; }

double Engine::kinetic_energy() const {
  const ParticleStore& s = impl_->store;
  double translation = 0.0, rotation = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    translation += norm2(s.velocity[i]);
    if (s.shape.is_rod()) {
      const Vec3 L = s.angular_momentum[i], u = s.axis[i];
      const double la = dot(L, u);
      rotation += la * la / s.inertia_axial + (norm2(L) - la * la) / s.inertia_transverse;
    } else {
      rotation += s.inertia_axial * norm2(s.omega[i]);
    }
  }
  return 0.5 * s.mass * translation + 0.5 * rotation;
}

double Engine::max_speed() const {
  double v2 = 0.0;
  for (const auto& v : impl_->store.velocity) v2 = std::max(v2, norm2(v));
  return std::sqrt(v2);
}

std::string Engine::describe() const {
  const Impl& e = *impl_;
  const auto& c = e.params.contact;
  char text[1200];
  if (e.params.frozen) {
    std::snprintf(text, sizeof text, "dem: %zu x %s, frozen (fixed bed): no DEM stages", e.size(),
                  e.store.shape.describe().c_str());
    return text;
  }
  std::string threads = std::to_string(e.threads);
  if (e.threads < e.threads_requested)
    threads += " (of " + std::to_string(e.threads_requested) + " asked: fewer than " +
               std::to_string(e.params.min_particles_per_thread) + " particles per thread)";
  const ContactTime* shortest = &e.times.front();
  for (const auto& t : e.times)
    if (t.steps < shortest->steps) shortest = &t;
  std::snprintf(
      text, sizeof text,
      "dem: %zu x %s; dt %g s (shortest contact %s: %.1f steps); integration: velocity Verlet, %s; neighbours: "
      "linked cells %dx%dx%d of %.3g mm, skin %g mm, half list, cell sort at rebuild; contacts: %s + 5 walls, "
      "k_n %g N/m, k_t/k_n %.4g, e %g (wall %g), gamma_t/gamma_n %g, mu %g (wall %g)%s; rolling: %s; "
      "hydrodynamics: %s; threads %s",
      e.size(), e.store.shape.describe().c_str(), e.params.dt, shortest->kind.c_str(), shortest->steps,
      e.rod ? "rods as axisymmetric tops (angular momentum + axis)" : "scalar rotation", e.grid.n[0], e.grid.n[1],
      e.grid.n[2], e.grid.width[0] * 1e3, c.skin * 1e3, e.rod ? "rod-rod (segment closest points), caps on walls" : "sphere-sphere",
      c.normal_stiffness, c.tangential_stiffness_ratio, c.restitution, c.wall_restitution, c.tangential_damping_ratio,
      c.friction, c.wall_friction, c.limit_normal_force ? ", F_n >= 0" : "",
      c.rolling_model == RollingModel::none
          ? "none"
          : (to_string(c.rolling_model) + " mu_r " + format_g(c.rolling_friction) + " (wall " +
             format_g(c.wall_rolling_friction) + ")")
                .c_str(),
      e.hydro ? "drag (Crank-Nicolson) + frozen force and torque" : "none", threads.c_str());
  return text;
}

ContactState Engine::export_state() const {
  const Impl& e = *impl_;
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
  const bool has_roll = e.params.contact.rolling_model == RollingModel::epsd2;
  for (std::size_t i = 0; i < N; ++i) {
    for (std::int32_t k = e.pair_start[i]; k < e.pair_start[i + 1]; ++k) {
      if (!e.touching[k]) continue;
      ContactState::Pair p{s.id[i], s.id[e.partner[k]], e.shear[k], has_roll ? e.roll[k] : Vec3{}};
      if (p.id_a > p.id_b) {
        std::swap(p.id_a, p.id_b);
        p.shear = -p.shear;
        p.roll = -p.roll;
      }
      st.pairs.push_back(p);
    }
    for (std::int32_t k = e.wall_start[i]; k < e.wall_start[i + 1]; ++k) {
      if (!e.wall_touching[k]) continue;
      st.walls.push_back({s.id[i], e.wall_code[k] >> 1, e.wall_code[k] & 1, e.wall_shear[k], has_roll ? e.wall_roll[k] : Vec3{}});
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

void Engine::import_state(const ContactState& st) {
  Impl& e = *impl_;
  ParticleStore& s = e.store;
  const std::size_t N = s.size();
  if (st.ids.size() != N || st.force.size() != N || st.torque.size() != N)
    throw InputError("dem checkpoint: holds " + std::to_string(st.ids.size()) + " particles, the store " + std::to_string(N));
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
  std::fill(e.touching.begin(), e.touching.end(), 0);
  std::fill(e.wall_touching.begin(), e.wall_touching.end(), 0);
  e.rebuild();
  const auto map = index_of();
  const bool has_roll = e.params.contact.rolling_model == RollingModel::epsd2;
  for (const auto& p : st.pairs) {
    std::int32_t i = find(map, p.id_a), j = find(map, p.id_b);
    Vec3 sh = p.shear, ro = p.roll;
    if (i > j) {
      std::swap(i, j);
      sh = -sh;
      ro = -ro;
    }
    const auto b = e.partner.begin() + e.pair_start[i], en = e.partner.begin() + e.pair_start[i + 1];
    const auto it = std::lower_bound(b, en, j);
    if (it == en || *it != j)
      throw InputError("dem checkpoint: the contact of particles " + std::to_string(p.id_a) + " and " +
                       std::to_string(p.id_b) + " is farther apart than the neighbour cutoff");
    const auto k = it - e.partner.begin();
    e.touching[k] = 1;
    e.shear[k] = sh;
    if (has_roll) e.roll[k] = ro;
  }
  for (const auto& w : st.walls) {
    const std::int32_t i = find(map, w.id);
    bool found = false;
    for (std::int32_t k = e.wall_start[i]; k < e.wall_start[i + 1]; ++k) {
      if (e.wall_code[k] != 2 * w.wall + w.cap) continue;
      e.wall_touching[k] = 1;
      e.wall_shear[k] = w.shear;
      if (has_roll) e.wall_roll[k] = w.roll;
      found = true;
    }
    if (!found)
      throw InputError("dem checkpoint: wall contact of particle " + std::to_string(w.id) + " with wall " +
                       std::to_string(w.wall) + " is farther than the neighbour cutoff");
  }
}

}  // namespace fluidbed::dem
