#include "dem/neighbour_list.hpp"

#include <algorithm>

#include "dem/engine_impl.hpp"
#include "dem/segments.hpp"

namespace fluidbed::dem::detail {

namespace {

//! Step 1: the order by (cell, id): counting sort by cell, then each (small) cell by id. Fills
//! the cell ranges (in the new order), order (new -> old) and new_index (old -> new).
void sort_by_cell(Engine::Impl& e) {
  const std::size_t N = e.size();
  const int T = e.threads.used;
  const Grid& grid = e.list.grid;
  const int ncells = grid.cells();
  RebuildScratch& s = e.rebuild_scratch;
  std::vector<std::int32_t>& cell_start = e.list.cell_start;
  const ParticleStore& store = e.store;
  s.cell_of.resize(N);
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
  for (std::size_t i = 0; i < N; ++i) s.cell_of[i] = grid.cell(store.position[i]);
  cell_start.assign(static_cast<std::size_t>(ncells) + 1, 0);
  for (std::size_t i = 0; i < N; ++i) ++cell_start[static_cast<std::size_t>(s.cell_of[i]) + 1];
  for (int c = 0; c < ncells; ++c) cell_start[c + 1] += cell_start[c];
  s.order.resize(N);
  s.cell_fill.assign(cell_start.begin(), cell_start.end() - 1);
  for (std::size_t i = 0; i < N; ++i) s.order[s.cell_fill[s.cell_of[i]]++] = static_cast<std::uint32_t>(i);
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
  for (int c = 0; c < ncells; ++c) {  // cells are independent: the same order on any thread count
    const auto b = s.order.begin() + cell_start[c], en = s.order.begin() + cell_start[c + 1];
    if (en - b > 1) std::sort(b, en, [&](std::uint32_t x, std::uint32_t y) { return store.id[x] < store.id[y]; });
  }
  s.new_index.resize(N);
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
  for (std::size_t k = 0; k < N; ++k) s.new_index[s.order[k]] = static_cast<std::int32_t>(k);
}

//! Rows first..last of the half list. Particles are sorted by cell and cells numbered x fastest,
//! so the forward neighbours of cell (x, y, z) form five contiguous index ranges: the rest of its
//! own cell with cell x+1, cells x-1..x+1 of row y+1, and of rows y-1, y, y+1 in layer z+1. Every
//! row comes out ascending (the history look-up relies on it).
template <bool Rod>
void build_rows(const Engine::Impl& e, const Vec3* x, const Vec3* u, double a, std::size_t first, std::size_t last,
                std::vector<std::int32_t>& out, std::vector<std::int32_t>& count) {
  const double cut2 = e.scene.pair_cutoff * e.scene.pair_cutoff,
               centre2 = e.scene.centre_cutoff * e.scene.centre_cutoff;
  const Grid& grid = e.list.grid;
  const int nx = grid.n[0], ny = grid.n[1], nz = grid.n[2];
  const std::int32_t* cs = e.list.cell_start.data();
  out.clear();
  count.assign(last - first, 0);
  for (std::size_t i = first; i < last; ++i) {
    const Vec3 xi = x[i];
    const int c = grid.cell(xi);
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

//! Step 4: the pair list (half): the particles after i in its own and the 13 forward cells, rows
//! built per thread range and joined in range order. Returns the number of entries.
std::size_t build_pair_list(Engine::Impl& e) {
  const std::size_t N = e.size();
  const Vec3* x = e.store.position.data();
  const Vec3* u = e.scene.rod ? e.store.axis.data() : nullptr;
  const double a = e.scene.half_segment;
  const int T = e.threads.used;
  RebuildScratch& s = e.rebuild_scratch;
  HalfList& l = e.list.lists;
  s.part_partner.resize(T);
  s.part_count.resize(T);
  std::vector<std::size_t> range(T + 1);
  for (int t = 0; t <= T; ++t) range[t] = N * static_cast<std::size_t>(t) / static_cast<std::size_t>(T);
#pragma omp parallel for schedule(static, 1) num_threads(T)
  for (int t = 0; t < T; ++t) {
    if (e.scene.rod)
      build_rows<true>(e, x, u, a, range[t], range[t + 1], s.part_partner[t], s.part_count[t]);
    else
      build_rows<false>(e, x, u, a, range[t], range[t + 1], s.part_partner[t], s.part_count[t]);
  }
  l.pair_start.assign(N + 1, 0);
  for (int t = 0; t < T; ++t)
    for (std::size_t i = range[t]; i < range[t + 1]; ++i)
      l.pair_start[i + 1] = l.pair_start[i] + s.part_count[t][i - range[t]];
  const std::size_t M = static_cast<std::size_t>(l.pair_start[N]);
  l.partner.resize(M);
#pragma omp parallel for schedule(static, 1) num_threads(T)
  for (int t = 0; t < T; ++t)
    std::copy(s.part_partner[t].begin(), s.part_partner[t].end(), l.partner.begin() + l.pair_start[range[t]]);
  return M;
}

//! The batches of the force loop hold at least the longest row.
void fit_batches(Engine::Impl& e) {
  const std::size_t N = e.size();
  const std::vector<std::int32_t>& pair_start = e.list.lists.pair_start;
  int longest = 0;
  for (std::size_t i = 0; i < N; ++i) longest = std::max(longest, pair_start[i + 1] - pair_start[i]);
  for (auto& b : e.forces.batches) b.reserve(longest);
}

//! Step 5: the wall candidates: each wall within wall_cutoff of the centre (rods: of each cap).
//! Two parallel passes (count, then fill at the prefix sums), so the list is the same on any
//! thread count.
void build_wall_list(Engine::Impl& e) {
  const std::size_t N = e.size();
  const int T = e.threads.used;
  const Vec3* x = e.store.position.data();
  const Vec3* u = e.scene.rod ? e.store.axis.data() : nullptr;
  const double a = e.scene.half_segment, wall_cutoff = e.scene.wall_cutoff;
  const Scene& scene = e.scene;
  HalfList& l = e.list.lists;
  // calls emit(code) for each wall candidate of particle i, in wall and cap order
  auto candidates = [&](std::size_t i, auto&& emit) {
    for (int w = 0; w < scene.walls; ++w) {
      const Plane& p = scene.planes[w];
      if (!scene.rod) {
        if (dot(p.normal, x[i]) - p.offset < wall_cutoff) emit(static_cast<std::uint8_t>(2 * w));
      } else {
        for (int cap = 0; cap < 2; ++cap) {
          const Vec3 c = x[i] + (cap ? a : -a) * u[i];
          if (dot(p.normal, c) - p.offset < wall_cutoff) emit(static_cast<std::uint8_t>(2 * w + cap));
        }
      }
    }
  };
  l.wall_start.resize(N + 1);
  l.wall_start[0] = 0;
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
  for (std::size_t i = 0; i < N; ++i) {
    std::int32_t n = 0;
    candidates(i, [&](std::uint8_t) { ++n; });
    l.wall_start[i + 1] = n;
  }
  for (std::size_t i = 0; i < N; ++i) l.wall_start[i + 1] += l.wall_start[i];
  l.wall_code.resize(static_cast<std::size_t>(l.wall_start[N]));
#pragma omp parallel for schedule(static) num_threads(T) if (T > 1)
  for (std::size_t i = 0; i < N; ++i) {
    std::int32_t k = l.wall_start[i];
    candidates(i, [&](std::uint8_t code) { l.wall_code[k++] = code; });
  }
}

//! Empty histories for every entry of the new lists.
void clear_histories(const HalfList& l, bool has_roll, int threads, ContactHistory& h) {
  const std::size_t M = l.partner.size(), W = l.wall_code.size();
  h.touching.resize(M);
  h.shear.resize(M);
  if (has_roll) h.roll.resize(M);
#pragma omp parallel for schedule(static) num_threads(threads) if (threads > 1)
  for (std::size_t k = 0; k < M; ++k) {
    h.touching[k] = 0;
    h.shear[k] = Vec3{};
    if (has_roll) h.roll[k] = Vec3{};
  }
  h.wall_touching.assign(W, 0);
  h.wall_shear.assign(W, Vec3{});
  if (has_roll) h.wall_roll.assign(W, Vec3{});
}

}  // namespace

void rebuild(Engine::Impl& e) {
  const auto t0 = Clock::now();
  const bool has_roll = e.params.contact.rolling_model == RollingModel::epsd2;
  sort_by_cell(e);
  // 2. Keep the old lists and histories (in old indices) for the carry-over; their storage is
  //    reused by the new lists.
  const bool carry = !e.list.lists.pair_start.empty();
  e.previous.lists.swap(e.list.lists);
  e.previous.history.swap(e.history);
  // 3. Sort the store.
  permute(e.store, e.rebuild_scratch.order, e.rebuild_scratch.permute);
  const std::size_t M = build_pair_list(e);
  fit_batches(e);
  build_wall_list(e);
  clear_histories(e.list.lists, has_roll, e.threads.used, e.history);
  if (carry)
    carry_histories(e.previous, e.rebuild_scratch.new_index, has_roll, e.threads.used, e.list.lists, e.history);
  // the skin criterion's reference
  e.list.ref_position = e.store.position;
  if (e.scene.rod) e.list.ref_axis = e.store.axis;
  set_chunks(e);
  ++e.stats.rebuilds;
  e.stats.neighbour_pairs = static_cast<std::int64_t>(M);
  e.stats.time.neighbour += seconds_since(t0);
}

void set_chunks(Engine::Impl& e) {
  const std::size_t N = e.size();
  const int threads = e.threads.used;
  const std::vector<std::int32_t>& pair_start = e.list.lists.pair_start;
  const std::vector<std::int32_t>& wall_start = e.list.lists.wall_start;
  std::vector<std::int32_t>& chunk = e.threads.chunk;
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

}  // namespace fluidbed::dem::detail
