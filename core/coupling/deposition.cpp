#include "coupling/deposition.hpp"

#include <omp.h>

#include <algorithm>
#include <iterator>
#include <cmath>
#include <numbers>
#include <type_traits>

#include "common/errors.hpp"

namespace fluidbed::coupling {
namespace {

// Per-cell sums, in this order: w, w beta, w beta v (3), then w v (3) if the solids flux is
// wanted, then w F_L (3) if lift is deposited. Record length 5, 8 or 11.
constexpr int record_length(bool flux, bool lift) { return 5 + (flux ? 3 : 0) + (lift ? 3 : 0); }
constexpr int lift_offset(bool flux) { return flux ? 8 : 5; }

// ---------------------------------------------------------------------------------------------
// Divided scheme (docs/numerics.md §2): 29 equal parts. Shell radii = volume centroids of the shells
// between (1/29)^(1/3) R, (15/29)^(1/3) R and R: r_c = 3/4 (rb^4 - ra^4)/(rb^3 - ra^3).
double shell_centroid(double ra, double rb) {
  return 0.75 * (std::pow(rb, 4) - std::pow(ra, 4)) / (std::pow(rb, 3) - std::pow(ra, 3));
}

//! The two shell radii: 0.6276 R and 0.9085 R.
std::array<double, 2> divided_radii(double R) {
  const double r0 = std::cbrt(1.0 / 29.0), r1 = std::cbrt(15.0 / 29.0);
  return {shell_centroid(r0, r1) * R, shell_centroid(r1, 1.0) * R};
}

std::vector<std::pair<Vec3, double>> divided_points(double R) {
  const auto radii = divided_radii(R);
  std::vector<std::pair<Vec3, double>> pts;
  const double w = 1.0 / 29.0;
  pts.push_back({{0.0, 0.0, 0.0}, w});
  for (double r : radii) {
    // 8 directions at polar angle 45 and 135 degrees, azimuth 45 + k 90 degrees (CFDEM):
    // (+-r/2, +-r/2, +-r/sqrt2)
    for (int sz : {-1, 1})
      for (int sy : {-1, 1})
        for (int sx : {-1, 1}) pts.push_back({{sx * 0.5 * r, sy * 0.5 * r, sz * r * std::numbers::sqrt2 / 2.0}, w});
    // 6 axis directions
    for (int a = 0; a < 3; ++a)
      for (int s : {-1, 1}) {
        Vec3 o;
        o[a] = s * r;
        pts.push_back({o, w});
      }
  }
  return pts;
}

// Satellite scheme (docs/numerics.md §2): n equal-length slices of the axis s in [-L/2, L/2] of a
// spherocylinder (radius R, cylinder length h); each slice weighted by its exact volume
// int A(s) ds / V and placed at its volume centroid int s A ds / int A ds, with
// A = pi R^2 on the cylinder and pi (R^2 - (|s| - h/2)^2) on the caps.
struct Moments {
  double volume = 0.0, first = 0.0;  // int A ds, int s A ds
};

//! Moments over [a, b] with a, b in [0, L/2] (the upper half; the lower follows by symmetry).
Moments upper_moments(double a, double b, double R, double h) {
  Moments m;
  const double hc = 0.5 * h;
  // cylinder part [a, min(b, h/2)]
  const double c0 = std::min(a, hc), c1 = std::min(b, hc);
  if (c1 > c0) {
    m.volume += std::numbers::pi * R * R * (c1 - c0);
    m.first += std::numbers::pi * R * R * 0.5 * (c1 * c1 - c0 * c0);
  }
  // cap part, u = s - h/2 in [u0, u1]
  const double u0 = std::max(a, hc) - hc, u1 = std::max(b, hc) - hc;
  if (u1 > u0) {
    auto FV = [&](double u) { return std::numbers::pi * (R * R * u - u * u * u / 3.0); };
    auto FM = [&](double u) { return std::numbers::pi * (R * R * u * u / 2.0 - u * u * u * u / 4.0) + hc * FV(u); };
    m.volume += FV(u1) - FV(u0);
    m.first += FM(u1) - FM(u0);
  }
  return m;
}

Moments slice_moments(double a, double b, double R, double h) {
  Moments m;
  if (b > 0.0) {
    const Moments up = upper_moments(std::max(a, 0.0), b, R, h);
    m.volume += up.volume;
    m.first += up.first;
  }
  if (a < 0.0) {  // mirror: int_a^min(b,0) A ds = int_{-min(b,0)}^{-a} A ds, first moment changes sign
    const Moments lo = upper_moments(-std::min(b, 0.0), -a, R, h);
    m.volume += lo.volume;
    m.first -= lo.first;
  }
  return m;
}

std::vector<std::pair<Vec3, double>> satellite_points(const Shape& shape, int n) {
  const double R = shape.radius(), L = shape.length, h = shape.length - shape.diameter;
  std::vector<Moments> slices(n);
  double total = 0.0;
  for (int k = 0; k < n; ++k) {
    const double a = -0.5 * L + L * k / n, b = -0.5 * L + L * (k + 1) / n;
    slices[k] = slice_moments(a, b, R, h);
    total += slices[k].volume;
  }
  std::vector<std::pair<Vec3, double>> pts;
  for (const Moments& m : slices) pts.push_back({{0.0, 0.0, m.first / m.volume}, m.volume / total});
  return pts;
}

// ---------------------------------------------------------------------------------------------
// Fast stencils: every point of a particle lies within 2 cells per axis, so a particle's weights
// form a 2 x 2 x 2 block whose lower corner per axis is f = floor_index(x - extent). A point is in
// the upper cell of that axis when x + o >= (f + 1) h (the same test as Grid::cell_index, so the
// fast and the per-point paths agree exactly). Cells are folded into the domain when the block is
// scattered; span[a] = 1 when no weight lies on the upper side of axis a.

using Block = Deposition::StencilBlock;  // bin = bx + 2 by + 4 bz

// 4-wide double vectors (GCC/Clang vector extensions: AVX2 where the target has it, SSE2 pairs
// otherwise). Comparisons give 0 / -1 per lane.
typedef double v4d __attribute__((vector_size(32), aligned(8)));
typedef long long v4l __attribute__((vector_size(32), aligned(8)));

//! Number of lanes with x + o[l] >= face over n values of o (padding lanes NaN: never counted).
inline int count_upper(double x, const double* o, int chunks, double face) {
  v4l c = {0, 0, 0, 0};
  for (int q = 0; q < chunks; ++q) c += (x + reinterpret_cast<const v4d*>(o)[q]) >= face;
  return int(-(c[0] + c[1] + c[2] + c[3]));
}

struct CentroidKernel {
  const fluid::Grid* g;
  int layer(const ParticleStore& s, std::size_t p) const { return g->floor_index(2, s.position[p].z); }
  void block(const ParticleStore& s, std::size_t p, Block& b) const {
    for (int a = 0; a < 3; ++a) b.f[a] = g->floor_index(a, s.position[p][a]), b.span[a] = 1;
    b.w[0] = 1.0;
  }
};

//! Divided scheme. Per axis the 29 points use 9 distinct offsets; sorted ascending, x + o is
//! non-decreasing in o, so the number c of offsets on the upper side fixes which ones they are
//! (the c largest). Tables indexed by c give, per axis, how many points of each group lie on
//! the upper side: centre e (0/1), diagonal points of shell 0 and 1 D0, D1 (0..2, a tensor product
//! over the axes), axis points of both shells A (0..4, along this axis only). Then
//!   29 W[bx,by,bz] = ex ey ez + D0x D0y D0z + D1x D1y D1z + (Ax ey + ex Ay) ez + ex ey Az.
struct DividedKernel {
  const fluid::Grid* g;
  double r1;                        // outer shell radius (the extent)
  alignas(32) double offset[2][8];  // per axis type (x/y, z): the 8 non-zero offsets, sorted
  double up[2][4][10];              // [type][e, D0, D1, A][c]: points on the upper side

  void setup(const std::array<double, 2>& r) {
    r1 = r[1];
    for (int t = 0; t < 2; ++t) {
      const double scale = t == 0 ? 0.5 : std::numbers::sqrt2 / 2.0;  // diagonal offset / r
      // (value, group): group 1 = D0, 2 = D1, 3 = A; the centre (0, group 0) is handled apart.
      std::vector<std::pair<double, int>> o{{-scale * r[0], 1}, {scale * r[0], 1}, {-scale * r[1], 2},
                                            {scale * r[1], 2},  {-r[0], 3},        {r[0], 3},
                                            {-r[1], 3},         {r[1], 3},         {0.0, 0}};
      std::sort(o.begin(), o.end());
      int q = 0;
      for (const auto& e : o)
        if (e.second != 0) offset[t][q++] = e.first;
      for (int c = 0; c <= 9; ++c) {
        for (int gr = 0; gr < 4; ++gr) up[t][gr][c] = 0.0;
        for (int m = 9 - c; m < 9; ++m) up[t][o[m].second][c] += 1.0;  // the c largest
      }
    }
  }
  int layer(const ParticleStore& s, std::size_t p) const { return g->floor_index(2, s.position[p].z - r1); }
  void block(const ParticleStore& s, std::size_t p, Block& b) const {
    const Vec3 x = s.position[p];
    double e[3][2], D0[3][2], D1[3][2], A[3][2];
    for (int a = 0; a < 3; ++a) {
      const int t = a == 2 ? 1 : 0;
      const int f = g->floor_index(a, x[a] - r1);
      const double face = (f + 1) * g->spacing(a);
      const int c = count_upper(x[a], offset[t], 2, face) + int(x[a] >= face);  // + the centre offset 0
      b.f[a] = f;
      b.span[a] = c > 0 ? 2 : 1;
      e[a][1] = up[t][0][c], e[a][0] = 1.0 - e[a][1];
      D0[a][1] = up[t][1][c], D0[a][0] = 2.0 - D0[a][1];
      D1[a][1] = up[t][2][c], D1[a][0] = 2.0 - D1[a][1];
      A[a][1] = up[t][3][c], A[a][0] = 4.0 - A[a][1];
    }
    // The 8 bins as two 4-lane halves (bz = 0, 1); lane = bx + 2 by.
    auto px = [](const double(&v)[3][2]) { return v4d{v[0][0], v[0][1], v[0][0], v[0][1]}; };
    auto py = [](const double(&v)[3][2]) { return v4d{v[1][0], v[1][0], v[1][1], v[1][1]}; };
    const v4d Ex = px(e), Ey = py(e);
    const v4d exy = Ex * Ey, d0xy = px(D0) * py(D0), d1xy = px(D1) * py(D1), axy = px(A) * Ey + Ex * py(A);
    for (int k = 0; k < 2; ++k) {
      const v4d w = (exy * (e[2][k] + A[2][k]) + d0xy * D0[2][k] + d1xy * D1[2][k] + axy * e[2][k]) * (1.0 / 29.0);
      for (int l = 0; l < 4; ++l) b.w[4 * k + l] = w[l];
    }
  }
};

//! Satellite scheme. The points x + s_k u are collinear and s_k ascending, so along each axis the
//! points on the upper side form a suffix (u_a >= 0) or a prefix (u_a < 0) of the list: the axis
//! changes side once along the rod. The (at most 4) runs between those switches each fall in one
//! bin and carry the difference of the cumulative weights.
struct SatelliteKernel {
  const fluid::Grid* g;
  int n = 0, chunks = 0;
  double extent = 0.0;      // largest |s_k|
  std::vector<double> s;    // s_k, padded with NaN to whole chunks of 4
  std::vector<double> cum;  // cumulative weights, cum[0] = 0, cum[n] = 1

  void setup(const std::vector<std::pair<Vec3, double>>& pts) {
    n = int(pts.size());
    chunks = (n + 3) / 4;
    s.assign(std::size_t(chunks) * 4, std::nan(""));
    cum.assign(n + 1, 0.0);
    for (int k = 0; k < n; ++k) {
      s[k] = pts[k].first.z;
      cum[k + 1] = cum[k] + pts[k].second;
      extent = std::max(extent, std::abs(s[k]));
    }
  }
  int layer(const ParticleStore& st, std::size_t p) const {
    return g->floor_index(2, st.position[p].z - extent * std::abs(st.axis[p].z));
  }
  void block(const ParticleStore& st, std::size_t p, Block& b) const {
    const Vec3 x = st.position[p], u = st.axis[p];
    int cut[3];      // index where the side changes
    bool rising[3];  // u_a >= 0: points from cut on are upper; else points before cut
    for (int a = 0; a < 3; ++a) {
      b.f[a] = g->floor_index(a, x[a] - extent * std::abs(u[a]));
      const double face = (b.f[a] + 1) * g->spacing(a);
      // count of k with x_a + s_k u_a >= face (NaN padding never counts)
      v4l c = {0, 0, 0, 0};
      for (int q = 0; q < chunks; ++q) c += (x[a] + reinterpret_cast<const v4d*>(s.data())[q] * u[a]) >= face;
      const int upper = int(-(c[0] + c[1] + c[2] + c[3]));
      rising[a] = u[a] >= 0.0;
      cut[a] = rising[a] ? n - upper : upper;
      b.span[a] = upper > 0 ? 2 : 1;
    }
    for (double& w : b.w) w = 0.0;
    // Runs between the sorted cuts.
    int bp[5] = {0, cut[0], cut[1], cut[2], n};
    if (bp[1] > bp[2]) std::swap(bp[1], bp[2]);
    if (bp[2] > bp[3]) std::swap(bp[2], bp[3]);
    if (bp[1] > bp[2]) std::swap(bp[1], bp[2]);
    for (int r = 0; r < 4; ++r) {
      const int k0 = bp[r], k1 = bp[r + 1];
      if (k1 <= k0) continue;
      int bin = 0;
      for (int a = 0; a < 3; ++a) bin |= int(rising[a] ? k0 >= cut[a] : k0 < cut[a]) << a;
      b.w[bin] += cum[k1] - cum[k0];
    }
  }
};

inline int clamp_index(int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); }

}  // namespace

std::string to_string(VoidFractionScheme s) {
  switch (s) {
    case VoidFractionScheme::divided:
      return "divided";
    case VoidFractionScheme::satellite:
      return "satellite";
    case VoidFractionScheme::centroid:
      return "centroid";
  }
  return "?";
}

DepositionConfig DepositionConfig::from_case(const Case& c, const Shape& shape) {
  DepositionConfig d;
  const std::string scheme = c.string("/fluid/void_fraction/scheme");
  d.eps_min = c.number("/fluid/void_fraction/minimum");
  d.satellites = static_cast<int>(c.integer("/fluid/void_fraction/satellites"));
  // The schema's cross-key rules refuse a scheme that does not fit the shape.
  if (scheme == "auto")
    d.scheme = shape.is_rod() ? VoidFractionScheme::satellite : VoidFractionScheme::divided;
  else if (scheme == "divided")
    d.scheme = VoidFractionScheme::divided;
  else if (scheme == "satellite")
    d.scheme = VoidFractionScheme::satellite;
  else
    d.scheme = VoidFractionScheme::centroid;
  return d;
}

Deposition::Deposition(const fluid::Grid& grid, const Shape& shape, const DepositionConfig& config)
    : grid_(grid), shape_(shape), config_(config) {
  const double hmin = std::min({grid.dx(), grid.dy(), grid.dz()});
  switch (config.scheme) {
    case VoidFractionScheme::divided:
      if (shape.is_rod()) throw InputError("void fraction: scheme 'divided' is for spheres; use satellite or centroid");
      points_ = divided_points(shape.radius());
      fast_ = 2.0 * divided_radii(shape.radius())[1] < hmin;
      break;
    case VoidFractionScheme::satellite: {
      if (!shape.is_rod())
        throw InputError("void fraction: scheme 'satellite' needs a rod axis; use divided or centroid");
      if (config.satellites < 1) throw InputError("void fraction: satellites must be >= 1");
      points_ = satellite_points(shape, config.satellites);
      double ext = 0.0;
      for (const auto& p : points_) ext = std::max(ext, std::abs(p.first.z));
      fast_ = 2.0 * ext < hmin;
      break;
    }
    case VoidFractionScheme::centroid:
      points_ = {{{0.0, 0.0, 0.0}, 1.0}};
      fast_ = true;
      break;
  }
  sums_.assign(grid.cells() * record_length(true, true), 0.0);
  bucket_start_.assign(grid.nz() + 1, 0);
}

ParticleStencil Deposition::stencil(const ParticleStore& store, std::size_t p) const {
  ParticleStencil st;
  if (above_top(store, p)) return st;
  const Vec3 x = store.position[p];
  const bool rod = config_.scheme == VoidFractionScheme::satellite;
  for (const auto& [o, w] : points_) {
    const Vec3 q = rod ? x + o.z * store.axis[p] : x + o;
    const std::size_t c = grid_.cell(grid_.cell_index(0, q.x), grid_.cell_index(1, q.y), grid_.cell_index(2, q.z));
    auto it = std::find_if(st.cells.begin(), st.cells.end(), [&](const auto& e) { return e.first == c; });
    if (it == st.cells.end())
      st.cells.push_back({c, w});
    else
      it->second += w;
  }
  return st;
}

template <class Kernel, bool Lift, bool Flux>
void Deposition::scatter(const ParticleStore& store, std::span<const Vec3> lift) {
  const fluid::Grid& g = grid_;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const std::size_t n = store.size();
  Kernel kernel{};
  kernel.g = &g;
  if constexpr (std::is_same_v<Kernel, DividedKernel>)
    kernel.setup(divided_radii(shape_.radius()));
  else if constexpr (std::is_same_v<Kernel, SatelliteKernel>)
    kernel.setup(points_);
  const bool drag = store.drag_beta.size() == n;

  // Bucket the particles by the z-layer of their block (clamped), stable in particle order.
  bucket_of_.resize(n);
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < n; ++p) bucket_of_[p] = clamp_index(kernel.layer(store, p), nz);
  std::fill(bucket_start_.begin(), bucket_start_.end(), 0u);
  for (std::size_t p = 0; p < n; ++p) ++bucket_start_[bucket_of_[p] + 1];
  for (int k = 0; k < nz; ++k) bucket_start_[k + 1] += bucket_start_[k];
  bucket_items_.resize(n);
  {
    std::vector<std::uint32_t> next(bucket_start_.begin(), bucket_start_.end() - 1);
    for (std::size_t p = 0; p < n; ++p) bucket_items_[next[bucket_of_[p]]++] = std::uint32_t(p);
  }

  constexpr int R = record_length(Flux, Lift), LF = lift_offset(Flux);
  std::fill(sums_.begin(), sums_.begin() + std::ptrdiff_t(R * g.cells()), 0.0);
  blocks_.resize(n);  // kept for gather_deposited
  double* sums = sums_.data();
  // A bucket writes cell layers k and k+1 only: even buckets never touch each other's cells,
  // nor do odd ones. Each cell therefore adds its contributions in a fixed order.
  for (int parity = 0; parity < 2; ++parity) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int k = parity; k < nz; k += 2) {
      for (std::uint32_t item = bucket_start_[k]; item < bucket_start_[k + 1]; ++item) {
        const std::size_t p = bucket_items_[item];
        Block& b = blocks_[p];
        kernel.block(store, p, b);
        if (above_top(store, p)) std::fill(std::begin(b.w), std::end(b.w), 0.0);
        const double beta = drag ? store.drag_beta[p] : 0.0;
        const Vec3 v = store.velocity[p];
        Vec3 fl;
        if constexpr (Lift) fl = lift[p];
        // Lower cell and the step to the upper one per axis (0 where the block is folded).
        const int ix = clamp_index(b.f[0], nx), iy = clamp_index(b.f[1], ny), iz = clamp_index(b.f[2], nz);
        const std::size_t c0 = g.cell(ix, iy, iz);
        const std::size_t step[3] = {std::size_t(clamp_index(b.f[0] + 1, nx) - ix),
                                     std::size_t(clamp_index(b.f[1] + 1, ny) - iy) * nx,
                                     std::size_t(clamp_index(b.f[2] + 1, nz) - iz) * nx * ny};
        for (int bz = 0; bz < b.span[2]; ++bz)
          for (int by = 0; by < b.span[1]; ++by)
            for (int bx = 0; bx < b.span[0]; ++bx) {
              const double w = b.w[bx + 2 * by + 4 * bz];
              double* rec = sums + R * (c0 + bx * step[0] + by * step[1] + bz * step[2]);
              const double wb = w * beta;
              rec[0] += w;
              rec[1] += wb;
              rec[2] += wb * v.x;
              rec[3] += wb * v.y;
              rec[4] += wb * v.z;
              if constexpr (Flux) {
                rec[5] += w * v.x;
                rec[6] += w * v.y;
                rec[7] += w * v.z;
              }
              if constexpr (Lift) {
                rec[LF] += w * fl.x;
                rec[LF + 1] += w * fl.y;
                rec[LF + 2] += w * fl.z;
              }
            }
      }
    }
  }
}

template <class Kernel>
void Deposition::gather_fast(const ParticleStore& store, std::span<const Vec3> values, std::span<Vec3> out) const {
  Kernel kernel{};
  kernel.g = &grid_;
  if constexpr (std::is_same_v<Kernel, DividedKernel>)
    kernel.setup(divided_radii(shape_.radius()));
  else if constexpr (std::is_same_v<Kernel, SatelliteKernel>)
    kernel.setup(points_);
#pragma omp parallel for schedule(static)
  for (std::size_t p = 0; p < store.size(); ++p) {
    Block b;
    kernel.block(store, p, b);
    if (above_top(store, p)) std::fill(std::begin(b.w), std::end(b.w), 0.0);
    gather_blocks({&b, 1}, values, {&out[p], 1});
  }
}

void Deposition::gather_blocks(std::span<const StencilBlock> blocks, std::span<const Vec3> values,
                               std::span<Vec3> out) const {
  const fluid::Grid& g = grid_;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  for (std::size_t p = 0; p < blocks.size(); ++p) {
    const Block& b = blocks[p];
    const int ix = clamp_index(b.f[0], nx), iy = clamp_index(b.f[1], ny), iz = clamp_index(b.f[2], nz);
    const std::size_t c0 = g.cell(ix, iy, iz);
    const std::size_t step[3] = {std::size_t(clamp_index(b.f[0] + 1, nx) - ix),
                                 std::size_t(clamp_index(b.f[1] + 1, ny) - iy) * nx,
                                 std::size_t(clamp_index(b.f[2] + 1, nz) - iz) * nx * ny};
    Vec3 sum;
    for (int bz = 0; bz < b.span[2]; ++bz)
      for (int by = 0; by < b.span[1]; ++by)
        for (int bx = 0; bx < b.span[0]; ++bx)
          sum += b.w[bx + 2 * by + 4 * bz] * values[c0 + bx * step[0] + by * step[1] + bz * step[2]];
    out[p] = sum;
  }
}

void Deposition::gather_deposited(const ParticleStore& store, std::span<const Vec3> values, std::span<Vec3> out) const {
  if (!blocks_valid_ || blocks_.size() != store.size()) return gather(store, values, out);  // general path
  if (values.size() != grid_.cells() || out.size() != store.size())
    throw std::invalid_argument("coupling::Deposition::gather_deposited: array sizes do not match");
  const std::size_t n = store.size(), chunk = 1024;
#pragma omp parallel for schedule(static)
  for (std::size_t begin = 0; begin < n; begin += chunk) {
    const std::size_t count = std::min(chunk, n - begin);
    gather_blocks(std::span<const StencilBlock>(blocks_).subspan(begin, count), values, out.subspan(begin, count));
  }
}

void Deposition::gather(const ParticleStore& store, std::span<const Vec3> values, std::span<Vec3> out) const {
  if (values.size() != grid_.cells() || out.size() != store.size())
    throw std::invalid_argument("coupling::Deposition::gather: " + std::to_string(values.size()) + " cell values for " +
                                std::to_string(grid_.cells()) + " cells, " + std::to_string(out.size()) +
                                " outputs for " + std::to_string(store.size()) + " particles");
  if (!fast_) {
    for (std::size_t p = 0; p < store.size(); ++p) {
      Vec3 sum;
      for (const auto& [c, w] : stencil(store, p).cells) sum += w * values[c];
      out[p] = sum;
    }
  } else if (config_.scheme == VoidFractionScheme::divided) {
    gather_fast<DividedKernel>(store, values, out);
  } else if (config_.scheme == VoidFractionScheme::satellite) {
    gather_fast<SatelliteKernel>(store, values, out);
  } else {
    gather_fast<CentroidKernel>(store, values, out);
  }
}

template <class Kernel>
void Deposition::dispatch(const ParticleStore& store, const Request& r) {
  const bool lift = !r.lift.empty();
  if (lift && r.solids_flux)
    scatter<Kernel, true, true>(store, r.lift);
  else if (lift)
    scatter<Kernel, true, false>(store, r.lift);
  else if (r.solids_flux)
    scatter<Kernel, false, true>(store, r.lift);
  else
    scatter<Kernel, false, false>(store, r.lift);
}

void Deposition::scatter_general(const ParticleStore& store, std::span<const Vec3> lift) {
  // Serial reference: every point on its own, particles in index order; the full record.
  constexpr int R = record_length(true, true);
  std::fill(sums_.begin(), sums_.end(), 0.0);
  const bool drag = store.drag_beta.size() == store.size();
  for (std::size_t p = 0; p < store.size(); ++p) {
    const ParticleStencil st = stencil(store, p);
    const double beta = drag ? store.drag_beta[p] : 0.0;
    const Vec3 v = store.velocity[p];
    const Vec3 fl = lift.empty() ? Vec3{} : lift[p];
    for (const auto& [c, w] : st.cells) {
      double* rec = sums_.data() + R * c;
      const double wb = w * beta;
      rec[0] += w;
      rec[1] += wb;
      rec[2] += wb * v.x;
      rec[3] += wb * v.y;
      rec[4] += wb * v.z;
      rec[5] += w * v.x;
      rec[6] += w * v.y;
      rec[7] += w * v.z;
      rec[8] += w * fl.x;
      rec[9] += w * fl.y;
      rec[10] += w * fl.z;
    }
  }
}

DepositionStats Deposition::deposit(const ParticleStore& store, fluid::Exchange& out, const Request& request) {
  const std::size_t n = store.size();
  const bool lift = !request.lift.empty();
  if (lift && request.lift.size() != n)
    throw std::invalid_argument("coupling::Deposition: lift has " + std::to_string(request.lift.size()) +
                                " forces for " + std::to_string(n) + " particles");
  if (config_.scheme == VoidFractionScheme::satellite && store.axis.size() != n)
    throw std::invalid_argument("coupling::Deposition: the satellite scheme needs the rod axes");

  DepositionStats stats;
  // Finite positions (a NaN would be folded silently), and centres outside the domain.
  {
    std::size_t bad = n, outside = 0, above = 0;
    const Vec3 L = grid_.size();
#pragma omp parallel for schedule(static) reduction(min : bad) reduction(+ : outside, above)
    for (std::size_t p = 0; p < n; ++p) {
      const Vec3 x = store.position[p];
      if (!isfinite(x))
        bad = std::min(bad, p);
      else if (x.x < 0.0 || x.x > L.x || x.y < 0.0 || x.y > L.y || x.z < 0.0 || x.z > L.z)
        ++outside;
      if (x.z > L.z) ++above;
    }
    if (bad < n)
      throw RunError("void fraction deposition: particle id " + std::to_string(store.id[bad]) +
                     " has a non-finite position; the DEM state is broken");
    stats.centres_outside = outside;
    stats.above_top = above;
  }

  blocks_valid_ = fast_;
  if (!fast_)
    scatter_general(store, request.lift);
  else if (config_.scheme == VoidFractionScheme::divided)
    dispatch<DividedKernel>(store, request);
  else if (config_.scheme == VoidFractionScheme::satellite)
    dispatch<SatelliteKernel>(store, request);
  else
    dispatch<CentroidKernel>(store, request);

  // Cell values, clipping and statistics (per layer, combined in layer order).
  const fluid::Grid& g = grid_;
  const std::size_t nc = g.cells();
  out.reset(nc, lift, request.solids_flux);
  const double Vc = g.cell_volume(), inv_V = 1.0 / Vc, Vp = store.volume, eps_min = config_.eps_min;
  const int nz = g.nz();
  const std::size_t layer = std::size_t(g.nx()) * g.ny();
  std::vector<double> l_clip(nz, 0.0), l_min(nz, 1.0);
  std::vector<int> l_count(nz, 0);
  const double* sums = sums_.data();
  // Layout of the records the scatter wrote (the general path writes them all).
  const bool flux_rec = !fast_ || request.solids_flux, lift_rec = !fast_ || lift;
  const int R = record_length(flux_rec, lift_rec), LF = lift_offset(flux_rec);
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    double clip = 0.0, mn = 1.0;
    int count = 0;
    for (std::size_t c = k * layer; c < (k + 1) * layer; ++c) {
      const double* rec = sums + R * c;
      const double raw = 1.0 - rec[0] * Vp * inv_V;  // Eq. for eps: 1 - sum w V_p / V_c
      mn = std::min(mn, raw);
      double eps = raw;
      if (raw < eps_min) {
        clip += (eps_min - raw) * Vc;
        ++count;
        eps = eps_min;
      }
      out.eps[c] = std::min(eps, 1.0);
      out.K[c] = rec[1] * inv_V;
      out.S[c] = {rec[2] * inv_V, rec[3] * inv_V, rec[4] * inv_V};
      if (lift) out.f_explicit[c] = {-rec[LF] * inv_V, -rec[LF + 1] * inv_V, -rec[LF + 2] * inv_V};
      if (request.solids_flux) out.solids_flux[c] = {rec[5] * Vp * inv_V, rec[6] * Vp * inv_V, rec[7] * Vp * inv_V};
    }
    l_clip[k] = clip;
    l_min[k] = mn;
    l_count[k] = count;
  }
  for (int k = 0; k < nz; ++k) {
    stats.clipped_volume += l_clip[k];
    stats.clipped_cells += l_count[k];
    stats.min_raw_fluid_fraction = std::min(stats.min_raw_fluid_fraction, l_min[k]);
  }
  stats.particle_volume = double(n - stats.above_top) * Vp;
  total_clipped_ += stats.clipped_volume;
  return stats;
}

}  // namespace fluidbed::coupling
