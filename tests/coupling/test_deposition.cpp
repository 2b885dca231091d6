// Void fraction and exchange deposition (docs/numerics.md §2, §3, §9). Tolerances are stated with
// each reference; "round-off" is 1e-12 relative or tighter for sums of a few thousand terms.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "common/errors.hpp"
#include "coupling/deposition.hpp"
#include "fluidbed/closures/geometry.hpp"

using namespace fluidbed;
using coupling::Deposition;
using coupling::DepositionConfig;
using coupling::VoidFractionScheme;
using fluid::Grid;

namespace {

const Grid kColumn({10, 10, 70}, {0.15, 0.15, 1.05});
const Shape kSphere{ShapeKind::sphere, 5.3e-3, 5.3e-3};
const Shape kRod{ShapeKind::spherocylinder, 3e-3, 12e-3};

DepositionConfig config(VoidFractionScheme s, double eps_min = 1e-6) {
  DepositionConfig c;
  c.scheme = s;
  c.eps_min = eps_min;  // effectively no clipping unless a test asks for it
  return c;
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Vec3 u{n(rng), n(rng), n(rng)};
  return u / norm(u);
}

//! Particles at random positions in the lowest `height` of the column, plus the awkward ones of
//! docs/numerics.md §9: on cell faces, at x = Lx, in corners, touching walls, slightly outside.
ParticleStore particles(const Shape& shape, std::size_t random_count, double height, unsigned seed) {
  ParticleStore s = make_store(shape, 1442.0, 0);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0, 0.15), uz(0.0, height), uv(-1.0, 1.0);
  std::vector<Vec3> pos;
  for (std::size_t p = 0; p < random_count; ++p) pos.push_back({ux(rng), ux(rng), uz(rng)});
  const double R = shape.radius();
  pos.insert(pos.end(), {{0.075, 0.075, 0.03},     // on an x-face and a y-face and a z-face
                         {0.15, 0.1, 0.2},         // at x = Lx
                         {0.0, 0.0, 0.0},          // corner, centre on three walls
                         {R, R, R},                // touching three walls
                         {0.15 - R, 0.15, 1.05},   // top corner at y = Ly, z = Lz
                         {-0.001, 0.05, 0.1},      // slightly outside (folded)
                         {0.045, 0.045, 0.045}});  // three faces at once
  resize(s, pos.size());
  enable_hydrodynamics(s);
  for (std::size_t p = 0; p < pos.size(); ++p) {
    s.position[p] = pos[p];
    s.velocity[p] = {uv(rng), uv(rng), uv(rng)};
    s.drag_beta[p] = 1e-4 * (1.5 + uv(rng));
    if (shape.is_rod()) s.axis[p] = (p % 5 == 0) ? Vec3{1.0, 0.0, 0.0} : random_unit(rng);
  }
  return s;
}

double total_solid_volume(const fluid::Exchange& ex, const Grid& g) {
  double v = 0.0;
  for (double e : ex.eps) v += (1.0 - e) * g.cell_volume();
  return v;
}

}  // namespace

TEST_CASE("Divided points are 29 equal parts on the shell centroids 0.6276 R and 0.9085 R", "[coupling][deposition]") {
  const Deposition d(kColumn, kSphere, config(VoidFractionScheme::divided));
  const auto& pts = d.points();
  REQUIRE(pts.size() == 29);
  const double R = kSphere.radius();
  double wsum = 0.0;
  Vec3 centroid;
  std::vector<double> radii;
  for (const auto& [o, w] : pts) {
    wsum += w;
    centroid += w * o;
    radii.push_back(norm(o) / R);
  }
  CHECK(wsum == Approx(1.0).epsilon(1e-15));
  CHECK(norm(centroid) < 1e-18);
  std::sort(radii.begin(), radii.end());
  CHECK(radii[0] == 0.0);
  // 3/4 (rb^4 - ra^4)/(rb^3 - ra^3) with ra, rb from the shells of volume 1/29, 14/29, 14/29
  // (earlier notes quoted 0.6277 R and 0.9085 R; the formula, docs/numerics.md §2, gives 0.62761 R and 0.90853 R).
  CHECK(radii[1] == Approx(0.627607).epsilon(1e-6));
  CHECK(radii[14] == Approx(0.627607).epsilon(1e-6));
  CHECK(radii[15] == Approx(0.908528).epsilon(1e-6));
  CHECK(radii[28] == Approx(0.908528).epsilon(1e-6));
}

TEST_CASE("Satellite slices carry the exact volumes of the spherocylinder", "[coupling][deposition]") {
  // AR-4: R = 1.5 mm, L = 12 mm, cylinder 9 mm; 8 slices of 1.5 mm: the end slices are exactly the
  // hemispherical caps (volume 2/3 pi R^3, centroid 3R/8 from the flat face), the 6 inner ones
  // cylinder slices of pi R^2 1.5 mm.
  DepositionConfig c = config(VoidFractionScheme::satellite);
  c.satellites = 8;
  const Deposition d(kColumn, kRod, c);
  const auto& pts = d.points();
  REQUIRE(pts.size() == 8);
  const double R = 1.5e-3, V = closures::spherocylinder_volume(3e-3, 12e-3);
  double wsum = 0.0;
  for (const auto& p : pts) wsum += p.second;
  CHECK(wsum == Approx(1.0).epsilon(1e-15));
  CHECK(pts[0].second == Approx(2.0 / 3.0 * std::numbers::pi * R * R * R / V).epsilon(1e-13));
  CHECK(pts[0].first.z == Approx(-(4.5e-3 + 3.0 / 8.0 * R)).epsilon(1e-13));
  CHECK(pts[7].first.z == Approx(4.5e-3 + 3.0 / 8.0 * R).epsilon(1e-13));
  for (int k = 1; k < 7; ++k) {
    CHECK(pts[k].second == Approx(std::numbers::pi * R * R * 1.5e-3 / V).epsilon(1e-13));
    CHECK(pts[k].first.z == Approx(-6e-3 + (k + 0.5) * 1.5e-3).epsilon(1e-12));
  }
  // Slices that cut a cap (n = 5: 2.4 mm) still sum to the exact volume.
  c.satellites = 5;
  const Deposition d5(kColumn, kRod, c);
  double w5 = 0.0, m5 = 0.0;
  for (const auto& p : d5.points()) w5 += p.second, m5 += p.second * p.first.z;
  CHECK(w5 == Approx(1.0).epsilon(1e-15));
  CHECK(std::abs(m5) < 1e-18);  // symmetric
}

TEST_CASE("Deposition conserves volume exactly (divided, satellite, centroid, at walls, corners and faces)",
          "[coupling][deposition]") {
  struct Case {
    Shape shape;
    VoidFractionScheme scheme;
  };
  for (const Case& cs : {Case{kSphere, VoidFractionScheme::divided}, Case{kSphere, VoidFractionScheme::centroid},
                         Case{kRod, VoidFractionScheme::satellite}, Case{kRod, VoidFractionScheme::centroid}}) {
    const ParticleStore s = particles(cs.shape, 3000, 0.3, 42);
    Deposition d(kColumn, cs.shape, config(cs.scheme));
    fluid::Exchange ex;
    const auto stats = d.deposit(s, ex);
    REQUIRE(stats.clipped_cells == 0);
    // Reference: sum eps V + sum V_p = V_domain; tolerance 1e-12 relative (round-off of 7000 terms).
    const double Vp = double(s.size()) * s.volume;
    INFO("scheme " << coupling::to_string(cs.scheme));
    CHECK(total_solid_volume(ex, kColumn) == Approx(Vp).epsilon(1e-12));
    CHECK(stats.particle_volume == Approx(Vp).epsilon(1e-15));
    CHECK(stats.centres_outside == 1);
    for (double e : ex.eps) CHECK((e > 0.0 && e <= 1.0));
  }
}

TEST_CASE("Cells smaller than a particle use the per-point path, which conserves volume too",
          "[coupling][deposition]") {
  // h = 2.5 mm < 2 x 0.9085 R = 4.8 mm (spheres) and < the 10.5 mm satellite span (rods): a
  // particle can reach 3 cells per axis, so the 2 x 2 x 2 fast block does not apply.
  const Grid small({8, 8, 8}, {0.02, 0.02, 0.02});
  for (const auto& [shape, scheme] :
       {std::pair{kSphere, VoidFractionScheme::divided}, std::pair{kRod, VoidFractionScheme::satellite}}) {
    ParticleStore s = make_store(shape, 1442.0, 40);
    enable_hydrodynamics(s);
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> x(0.0, 0.02);
    for (std::size_t p = 0; p < s.size(); ++p) {
      s.position[p] = {x(rng), x(rng), x(rng)};
      s.drag_beta[p] = 1e-4;
      if (shape.is_rod()) s.axis[p] = random_unit(rng);
    }
    Deposition d(small, shape, config(scheme));
    fluid::Exchange ex;
    const auto stats = d.deposit(s, ex);
    double solid = 0.0, K = 0.0;
    for (std::size_t c = 0; c < small.cells(); ++c) solid += (1.0 - ex.eps[c]) * small.cell_volume(), K += ex.K[c];
    INFO("scheme " << coupling::to_string(scheme));
    // A particle is 5 cell volumes here, so cells overfill and are clipped: the volume before
    // clipping is what the clipped cells show plus the clipped volume. Round-off.
    CHECK(solid + stats.clipped_volume == Approx(40.0 * s.volume).epsilon(1e-12));
    CHECK(K * small.cell_volume() == Approx(40.0 * 1e-4).epsilon(1e-12));
    // Some particle does reach 3 cells along an axis (otherwise this test would not test the path).
    int widest = 0;
    for (std::size_t p = 0; p < s.size(); ++p)
      for (int a = 0; a < 3; ++a) {
        int lo = 1 << 30, hi = -1;
        for (const auto& [c, w] : d.stencil(s, p).cells) {
          const int idx = a == 0 ? int(c % 8) : a == 1 ? int((c / 8) % 8) : int(c / 64);
          lo = std::min(lo, idx), hi = std::max(hi, idx);
        }
        widest = std::max(widest, hi - lo + 1);
      }
    CHECK(widest >= 3);
  }
}

TEST_CASE("A particle above the top deposits nothing, on the fast and the per-point path", "[coupling][deposition]") {
  // Above the outlet the particle has left the column (Deposition::above_top): no volume, K or S.
  const Grid small({8, 8, 8}, {0.02, 0.02, 0.02});  // cells smaller than the sphere: per-point path
  for (const Grid& grid : {kColumn, small}) {
    ParticleStore s = make_store(kSphere, 1442.0, 2);
    enable_hydrodynamics(s);
    const double top = grid.size().z;
    s.position[0] = {0.01, 0.01, 0.5 * top};
    s.position[1] = {0.01, 0.01, top + 1e-3};  // half of it below the top, its centre above
    s.drag_beta[0] = s.drag_beta[1] = 1e-4;
    Deposition d(grid, kSphere, config(VoidFractionScheme::divided));
    fluid::Exchange ex;
    const auto stats = d.deposit(s, ex);
    CHECK(stats.above_top == 1);
    CHECK(d.stencil(s, 1).cells.empty());
    double solid = 0.0, K = 0.0;
    for (std::size_t c = 0; c < grid.cells(); ++c) solid += (1.0 - ex.eps[c]) * grid.cell_volume(), K += ex.K[c];
    CHECK(solid + stats.clipped_volume == Approx(s.volume).epsilon(1e-12));  // the inside particle only
    CHECK(K * grid.cell_volume() == Approx(1e-4).epsilon(1e-12));
    std::vector<Vec3> field(grid.cells(), Vec3{1.0, 2.0, 3.0}), at(2);
    d.gather_deposited(s, field, at);
    CHECK(at[1] == Vec3{});
    CHECK(norm(at[0] - Vec3{1.0, 2.0, 3.0}) <= 1e-14);
  }
}

TEST_CASE("A corner particle folds entirely into the corner cell", "[coupling][deposition]") {
  ParticleStore s = make_store(kSphere, 1442.0, 1);
  s.position[0] = {0.0, 0.0, 0.0};
  Deposition d(kColumn, kSphere, config(VoidFractionScheme::divided));
  fluid::Exchange ex;
  d.deposit(s, ex);
  // Reference 1 - V_p/V_c in cell (0,0,0), 1 elsewhere; round-off.
  CHECK(ex.eps[0] == Approx(1.0 - s.volume / kColumn.cell_volume()).epsilon(1e-15));
  for (std::size_t c = 1; c < kColumn.cells(); ++c) CHECK(ex.eps[c] == 1.0);
}

TEST_CASE("The fast stencils equal the per-point reference", "[coupling][deposition]") {
  for (const auto& [shape, scheme] :
       {std::pair{kSphere, VoidFractionScheme::divided}, std::pair{kRod, VoidFractionScheme::satellite},
        std::pair{kSphere, VoidFractionScheme::centroid}}) {
    const ParticleStore s = particles(shape, 500, 1.05, 7);
    Deposition d(kColumn, shape, config(scheme));
    fluid::Exchange ex;
    d.deposit(s, ex);
    // Reference: every point located on its own (Deposition::stencil), summed per cell.
    std::vector<double> solid(kColumn.cells(), 0.0), K(kColumn.cells(), 0.0);
    for (std::size_t p = 0; p < s.size(); ++p)
      for (const auto& [c, w] : d.stencil(s, p).cells) {
        solid[c] += w * s.volume / kColumn.cell_volume();
        K[c] += w * s.drag_beta[p] / kColumn.cell_volume();
      }
    INFO("scheme " << coupling::to_string(scheme));
    for (std::size_t c = 0; c < kColumn.cells(); ++c) {
      CHECK(1.0 - ex.eps[c] == Approx(solid[c]).margin(1e-14));
      CHECK(ex.K[c] == Approx(K[c]).epsilon(1e-12).margin(1e-12));
    }
  }
}

TEST_CASE("Clipping at eps_min reports the removed volume", "[coupling][deposition]") {
  // 60 spheres (sum V_p = 4.68e-6 m^3 > V_c = 3.375e-6 m^3) at the centre of one cell.
  ParticleStore s = make_store(kSphere, 1442.0, 60);
  for (std::size_t p = 0; p < s.size(); ++p) s.position[p] = {0.0725 + 1e-6 * p, 0.0725, 0.0825};
  Deposition d(kColumn, kSphere, config(VoidFractionScheme::divided, 0.3));
  fluid::Exchange ex;
  const auto stats = d.deposit(s, ex);
  const std::size_t c = kColumn.cell(4, 4, 5);
  CHECK(ex.eps[c] == 0.3);
  CHECK(stats.clipped_cells == 1);
  // Reference: (eps_min - eps_raw) V_c with eps_raw = 1 - 60 V_p / V_c; round-off.
  const double raw = 1.0 - 60.0 * s.volume / kColumn.cell_volume();
  CHECK(stats.min_raw_fluid_fraction == Approx(raw).epsilon(1e-14));
  CHECK(stats.clipped_volume == Approx((0.3 - raw) * kColumn.cell_volume()).epsilon(1e-13));
  CHECK(d.total_clipped_volume() == stats.clipped_volume);
  d.deposit(s, ex);
  CHECK(d.total_clipped_volume() == Approx(2.0 * stats.clipped_volume).epsilon(1e-15));
}

TEST_CASE("Deposition and back-distribution satisfy Newton's third law to round-off", "[coupling][deposition]") {
  for (const auto& [shape, scheme] :
       {std::pair{kSphere, VoidFractionScheme::divided}, std::pair{kRod, VoidFractionScheme::satellite}}) {
    const ParticleStore s = particles(shape, 4000, 0.3, 3);
    std::vector<Vec3> lift(s.size());
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> f(-1e-4, 1e-4);
    for (auto& l : lift) l = {f(rng), f(rng), f(rng)};
    Deposition d(kColumn, shape, config(scheme));
    fluid::Exchange ex;
    d.deposit(s, ex, {lift, true});
    const double Vc = kColumn.cell_volume();
    // Totals: sum V K = sum beta, sum V S = sum beta v, sum V f = -sum F_L, sum V J = sum V_p v.
    double sumK = 0.0, beta = 0.0;
    Vec3 sumS, bv, sumf, FL, sumJ, vp;
    for (std::size_t c = 0; c < kColumn.cells(); ++c) {
      sumK += Vc * ex.K[c];
      sumS += Vc * ex.S[c];
      sumf += Vc * ex.f_explicit[c];
      sumJ += Vc * ex.solids_flux[c];
    }
    for (std::size_t p = 0; p < s.size(); ++p) {
      beta += s.drag_beta[p];
      bv += s.drag_beta[p] * s.velocity[p];
      FL += lift[p];
      vp += s.volume * s.velocity[p];
    }
    CHECK(sumK == Approx(beta).epsilon(1e-12));
    for (int a = 0; a < 3; ++a) {
      CHECK(sumS[a] == Approx(bv[a]).margin(1e-12 * beta));
      CHECK(sumf[a] == Approx(-FL[a]).margin(1e-12 * 1e-4 * s.size()));
      CHECK(sumJ[a] == Approx(vp[a]).margin(1e-12 * s.volume * s.size()));
    }
    // Back-distribution: with a gas velocity u_c per cell and the particle seeing the
    // weight-averaged u_p = sum_c w_pc u_c, the gas force sum_c V_c (S_c - K_c u_c + f_c) equals
    // -sum_p (beta_p (u_p - v_p) + F_L,p): Eq. 8, exactly up to round-off.
    std::vector<Vec3> u(kColumn.cells());
    for (auto& x : u) x = {f(rng) * 1e4, f(rng) * 1e4, 2.0 + f(rng) * 1e4};
    Vec3 on_gas, on_particles;
    for (std::size_t c = 0; c < kColumn.cells(); ++c) on_gas += Vc * (ex.S[c] - ex.K[c] * u[c] + ex.f_explicit[c]);
    for (std::size_t p = 0; p < s.size(); ++p) {
      Vec3 up;
      for (const auto& [c, w] : d.stencil(s, p).cells) up += w * u[c];
      on_particles += s.drag_beta[p] * (up - s.velocity[p]) + lift[p];
    }
    const double scale = beta * 2.0;  // |beta u| summed
    for (int a = 0; a < 3; ++a) CHECK(on_gas[a] == Approx(-on_particles[a]).margin(1e-12 * scale));
  }
}

TEST_CASE("A rod lying across a cell face splits its volume by its slices", "[coupling][deposition]") {
  // Rod along x; the x-face at 0.075 m separates cells 4 and 5. The satellite weights split the
  // rod exactly where the face falls on a slice boundary (slices of L/8 = 1.5 mm).
  DepositionConfig c = config(VoidFractionScheme::satellite);
  Deposition d(kColumn, kRod, c);
  ParticleStore s = make_store(kRod, 1442.0, 1);
  s.axis[0] = {1.0, 0.0, 0.0};
  const double R = 1.5e-3, V = closures::spherocylinder_volume(3e-3, 12e-3), Vc = kColumn.cell_volume();
  const std::size_t lower = kColumn.cell(4, 3, 6), upper = kColumn.cell(5, 3, 6);
  auto split = [&](double centre_x) {
    s.position[0] = {centre_x, 0.05, 0.1};
    fluid::Exchange ex;
    d.deposit(s, ex);
    return std::pair{(1.0 - ex.eps[lower]) * Vc / V, (1.0 - ex.eps[upper]) * Vc / V};
  };
  // Centred on the face: half and half (reference 0.5, round-off).
  auto [lo, hi] = split(0.075);
  CHECK(lo == Approx(0.5).epsilon(1e-12));
  CHECK(hi == Approx(0.5).epsilon(1e-12));
  // Centre 1.5 mm above the face: the cap and two cylinder slices below, i.e.
  // (2/3 pi R^3 + 2 pi R^2 1.5 mm) / V exactly.
  std::tie(lo, hi) = split(0.075 + 1.5e-3);
  const double below = (2.0 / 3.0 * std::numbers::pi * R * R * R + 2.0 * std::numbers::pi * R * R * 1.5e-3) / V;
  CHECK(lo == Approx(below).epsilon(1e-12));
  CHECK(hi == Approx(1.0 - below).epsilon(1e-12));
  // Anywhere else the split differs from the exact plane cut by less than one slice weight.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> off(-5.9e-3, 5.9e-3);
  for (int n = 0; n < 200; ++n) {
    const double o = off(rng);  // face position relative to the rod centre is -o
    std::tie(lo, hi) = split(0.075 + o);
    // exact volume below the plane s = -o: integral of A(s) from -L/2 to -o
    const double h = 9e-3, sp = -o;
    auto vol_to = [&](double x) {                                                             // int_{-L/2}^{x} A(s) ds
      auto cap = [&](double u) { return std::numbers::pi * (R * R * u - u * u * u / 3.0); };  // u from the flat face
      if (x <= -h / 2) return cap(R) - cap(-h / 2 - x);
      if (x <= h / 2) return cap(R) + std::numbers::pi * R * R * (x + h / 2);
      return cap(R) + std::numbers::pi * R * R * h + cap(x - h / 2);
    };
    const double exact = vol_to(sp) / V;
    CHECK(std::abs(lo - exact) <= 0.141);  // the largest slice weight, pi R^2 1.5 mm / V = 0.1364
    CHECK(lo + hi == Approx(1.0).epsilon(1e-12));
  }
}

TEST_CASE("Deposition is bit-identical for 1 and 2 threads", "[coupling][deposition]") {
  const ParticleStore s = particles(kSphere, 20000, 0.3, 17);
  Deposition d(kColumn, kSphere, config(VoidFractionScheme::divided));
  fluid::Exchange a, b;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  d.deposit(s, a, {{}, true});
  omp_set_num_threads(2);
  d.deposit(s, b, {{}, true});
  omp_set_num_threads(saved);
  CHECK(a.eps == b.eps);
  CHECK(a.K == b.K);
  for (std::size_t c = 0; c < kColumn.cells(); ++c) {
    CHECK(a.S[c] == b.S[c]);
    CHECK(a.solids_flux[c] == b.solids_flux[c]);
  }
}

TEST_CASE("A non-finite position is a RunError naming the particle", "[coupling][deposition]") {
  ParticleStore s = particles(kSphere, 10, 0.3, 1);
  s.position[4].y = std::nan("");
  Deposition d(kColumn, kSphere, config(VoidFractionScheme::divided));
  fluid::Exchange ex;
  try {
    d.deposit(s, ex);
    FAIL("no RunError");
  } catch (const RunError& e) {
    CHECK(std::string(e.what()).find("particle id " + std::to_string(s.id[4])) != std::string::npos);
  }
}

namespace {
// A whole case of `shape` particles with the given /fluid/void_fraction block.
nlohmann::json case_with_void_fraction(const std::string& shape, const nlohmann::json& void_fraction) {
  nlohmann::json c = nlohmann::json::parse(R"({
    "time": {"end": 1.0},
    "particles": {"count": 0, "diameter": 0.003, "density": 1442},
    "fluid": {"inlet": {"u_mf": 1.7, "u_over_umf": 2.0}}
  })");
  c["particles"]["shape"] = shape;
  if (shape == "spherocylinder") c["particles"]["length"] = 0.012;
  c["fluid"]["void_fraction"] = void_fraction;
  return c;
}
}  // namespace

TEST_CASE("The void-fraction scheme is read from the case and checked against the shape", "[coupling][config]") {
  const auto given = nlohmann::json::parse(R"({"minimum": 0.35, "satellites": 6})");
  const auto s = DepositionConfig::from_case(case_from_json(case_with_void_fraction("sphere", given)), kSphere);
  CHECK(s.scheme == VoidFractionScheme::divided);
  CHECK(s.eps_min == 0.35);
  const auto r = DepositionConfig::from_case(case_from_json(case_with_void_fraction("spherocylinder", given)), kRod);
  CHECK(r.scheme == VoidFractionScheme::satellite);
  CHECK(r.satellites == 6);
  const auto bad = case_with_void_fraction("spherocylinder", nlohmann::json::parse(R"({"scheme": "divided"})"));
  CHECK_THROWS_WITH(case_from_json(bad, "ar4.json"),
                    Catch::Contains("ar4.json: /fluid/void_fraction/scheme: 'divided' is for spheres"));
  const auto typo = case_with_void_fraction("spherocylinder", nlohmann::json::parse(R"({"scheme": "satelite"})"));
  CHECK_THROWS_WITH(case_from_json(typo, "ar4.json"), Catch::Contains("did you mean 'satellite'?"));
}
