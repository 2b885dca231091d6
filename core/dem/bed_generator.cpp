#include "dem/bed_generator.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <cstdio>
#include <numeric>
#include <random>

#include "common/errors.hpp"
#include "common/text.hpp"
#include "dem/engine.hpp"
#include "dem/segments.hpp"

namespace fluidbed::dem {

BedSpec BedSpec::from_case(const Case& c) {
  BedSpec s;
  const std::string g = "/particles/initial/generate";
  s.method = c.string(g + "/method");
  if (c.has(g + "/region_min")) s.region_min = c.vec3(g + "/region_min");  // null: the column
  if (c.has(g + "/region_max")) s.region_max = c.vec3(g + "/region_max");
  if (c.has(g + "/spacing")) s.spacing = c.number(g + "/spacing");  // null: from the particle size
  s.jitter = c.number(g + "/jitter");
  s.tilt_deg = c.number(g + "/tilt_deg");
  s.batch_size = static_cast<int>(c.integer(g + "/batch_size"));
  s.batch_interval = c.number(g + "/batch_interval");
  s.initial_speed = c.number(g + "/initial_speed");
  s.settle_friction = c.number(g + "/settle_friction");                  // the schema defaults it to /contact/friction
  s.settle_rolling_friction = c.number(g + "/settle_rolling_friction");  // ... and this to /contact/rolling_friction
  s.max_speed = c.number(g + "/max_speed");
  s.max_kinetic_energy = c.number(g + "/max_kinetic_energy");
  s.max_time = c.number(g + "/max_time");
  // The settling counts steps in int64 from doubles: beyond 2^53 steps neither is exact.
  if (s.max_time / c.number("/time/dem_step") > 9007199254740992.0)
    throw InputError(c.where(g + "/max_time") + ": " + printf_g(s.max_time) + " s is more than 2^53 steps of " +
                     "/time/dem_step; give a shorter limit");
  s.colour_by_height = c.string(g + "/colour_by") == "height";
  s.seed = static_cast<std::uint64_t>(c.integer("/seed"));
  return s;
}

nlohmann::json BedSpec::to_json() const {
  nlohmann::json j = {{"method", method},
                      {"region_min", {region_min.x, region_min.y, region_min.z}},
                      {"region_max", {region_max.x, region_max.y, region_max.z}},
                      {"jitter", jitter},
                      {"tilt_deg", tilt_deg},
                      {"batch_size", batch_size},
                      {"batch_interval", batch_interval},
                      {"initial_speed", initial_speed},
                      {"max_speed", max_speed},
                      {"max_kinetic_energy", max_kinetic_energy},
                      {"max_time", max_time},
                      {"colour_by", colour_by_height ? "height" : "none"},
                      {"seed", seed}};
  j["spacing"] = spacing > 0.0 ? nlohmann::json(spacing) : nlohmann::json(nullptr);
  j["settle_friction"] = settle_friction >= 0.0 ? nlohmann::json(settle_friction) : nlohmann::json(nullptr);
  j["settle_rolling_friction"] =
      settle_rolling_friction >= 0.0 ? nlohmann::json(settle_rolling_friction) : nlohmann::json(nullptr);
  return j;
}

nlohmann::json BedReport::to_json() const {
  return {{"method", method},
          {"settle_friction", settle_friction},
          {"settle_rolling_friction", settle_rolling_friction},
          {"settled", settled},
          {"settle_time_s", settle_time},
          {"settle_steps", steps},
          {"max_speed_m_s", max_speed},
          {"kinetic_energy_per_particle_J", kinetic_energy_per_particle},
          {"contacts_per_particle", contacts_per_particle},
          {"quenches", quenches},
          {"wall_time_s", wall_time},
          {"bed_height_m", geometry.height},
          {"solid_fraction_mean", geometry.solid_fraction_mean},
          {"solid_fraction_bulk", geometry.solid_fraction_bulk},
          {"centre_of_mass_z_m", geometry.centre_of_mass_z}};
}

namespace {

//! Highest point of a particle above its centre [m].
double top_extent(const ParticleStore& s, std::size_t i) {
  return s.shape.radius() + (s.shape.is_rod() ? s.shape.half_segment() * std::abs(s.axis[i].z) : 0.0);
}

struct Region {
  Vec3 lo, hi;
};

Region resolve_region(const BedSpec& spec, const Vec3& L) {
  Region r{spec.region_min, spec.region_max};
  for (int k = 0; k < 3; ++k) {
    if (r.hi[k] <= 0.0) r.hi[k] = L[k];
    r.lo[k] = std::clamp(r.lo[k], 0.0, L[k]);
    r.hi[k] = std::clamp(r.hi[k], 0.0, L[k]);
    if (!(r.hi[k] > r.lo[k]))
      throw InputError("/particles/initial/generate/region_max: the fill region is empty along axis " +
                       std::to_string(k));
  }
  return r;
}

Vec3 random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  for (;;) {
    const Vec3 v{g(rng), g(rng), g(rng)};
    const double l = norm(v);
    if (l > 1e-6) return v / l;
  }
}

//! Clearance between lattice neighbours when no spacing is given: a tenth of the diameter.
double default_clearance(const ParticleStore& s) { return 0.1 * s.shape.diameter; }

void lattice_spheres(ParticleStore& s, const BedSpec& spec, const Region& r, std::mt19937_64& rng) {
  const double d = s.shape.diameter;
  const double p = spec.spacing > 0.0 ? spec.spacing : d + default_clearance(s);
  if (!(p > d))
    throw InputError("/particles/initial/generate/spacing: " + std::to_string(p) + " m must exceed the diameter " +
                     std::to_string(d) + " m");
  const double amplitude = spec.jitter * 0.5 * (p - d);
  const int nx = static_cast<int>((r.hi.x - r.lo.x) / p), ny = static_cast<int>((r.hi.y - r.lo.y) / p);
  const int nz = static_cast<int>((r.hi.z - r.lo.z) / p);
  const std::size_t N = s.size();
  if (nx < 1 || ny < 1 || static_cast<std::size_t>(nx) * ny * nz < N)
    throw InputError("/particles/initial/generate: the insertion region holds " +
                     std::to_string(static_cast<long long>(std::max(nx, 0)) * std::max(ny, 0) * std::max(nz, 0)) +
                     " lattice sites at spacing " + std::to_string(p) + " m for " + std::to_string(N) +
                     " particles; raise region_max or lower spacing");
  std::uniform_real_distribution<double> jit(-amplitude, amplitude);
  for (std::size_t i = 0; i < N; ++i) {
    const std::size_t ix = i % nx, iy = (i / nx) % ny, iz = i / (static_cast<std::size_t>(nx) * ny);
    s.position[i] = Vec3{r.lo.x + (ix + 0.5) * p + jit(rng), r.lo.y + (iy + 0.5) * p + jit(rng),
                         r.lo.z + (iz + 0.5) * p + jit(rng)};
  }
}

//! Exact overlap test against already placed particles, on a grid of cells >= the centre cutoff.
class Placement {
 public:
  Placement(const ParticleStore& s, const Vec3& L, double gap) : s_(s), gap_(gap) {
    const double cut = s.shape.length + gap;
    for (int k = 0; k < 3; ++k) {
      n_[k] = std::max(1, static_cast<int>(L[k] / cut));
      w_[k] = L[k] / n_[k];
    }
    cells_.resize(static_cast<std::size_t>(n_[0]) * n_[1] * n_[2]);
  }
  int index(const Vec3& x, int k) const { return std::clamp(static_cast<int>(std::floor(x[k] / w_[k])), 0, n_[k] - 1); }
  bool free(const Vec3& x, const Vec3& u) const {
    const int cx = index(x, 0), cy = index(x, 1), cz = index(x, 2);
    const double a = s_.shape.half_segment(), min_d = s_.shape.diameter + gap_;
    for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, n_[2] - 1); ++z)
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, n_[1] - 1); ++y)
        for (int xx = std::max(cx - 1, 0); xx <= std::min(cx + 1, n_[0] - 1); ++xx)
          for (int j : cells_[(static_cast<std::size_t>(z) * n_[1] + y) * n_[0] + xx]) {
            const Vec3 uj = s_.shape.is_rod() ? s_.axis[j] : Vec3{1, 0, 0};
            if (segment_distance(x, u, a, s_.position[j], uj, a) < min_d) return false;
          }
    return true;
  }
  void add(int i) {
    const Vec3& x = s_.position[i];
    cells_[(static_cast<std::size_t>(index(x, 2)) * n_[1] + index(x, 1)) * n_[0] + index(x, 0)].push_back(i);
  }

 private:
  const ParticleStore& s_;
  double gap_;
  int n_[3];
  double w_[3];
  std::vector<std::vector<int>> cells_;
};

//! Whether both caps (or the sphere) keep `gap` from the walls and stay inside the region.
bool inside(const Vec3& x, const Vec3& u, double a, double R, double gap, const Region& r) {
  for (const double sgn : {-1.0, 1.0}) {
    const Vec3 c = x + (sgn * a) * u;
    for (int k = 0; k < 3; ++k)
      if (c[k] - R - gap < r.lo[k] || c[k] + R + gap > r.hi[k]) return false;
  }
  return true;
}

//! Nearly horizontal rods, layers alternating along x and y; each rod turned by up to +-tilt
//! about the vertical and about its horizontal normal. Pitch: L + c along the rods, and
//! d + 2 a sin(tilt) + c across and between layers (or the given spacing), c = 0.1 d.
void tilted_lattice_rods(ParticleStore& s, const BedSpec& spec, const Region& r, std::mt19937_64& rng) {
  const double d = s.shape.diameter, L = s.shape.length, a = s.shape.half_segment();
  const double c = default_clearance(s);
  const double tilt = spec.tilt_deg * std::numbers::pi / 180.0;
  const double along = L + c;
  const double across = spec.spacing > 0.0 ? spec.spacing : d + 2.0 * a * std::sin(tilt) + c;
  if (!(across > d))
    throw InputError("/particles/initial/generate/spacing: " + std::to_string(across) +
                     " m must exceed the rod diameter " + std::to_string(d) + " m");
  const double amplitude = spec.jitter * 0.5 * std::max(0.0, across - d - 2.0 * a * std::sin(tilt));
  std::uniform_real_distribution<double> turn(-tilt, tilt), jit(-amplitude, amplitude);
  const std::size_t N = s.size();
  std::size_t placed = 0;
  Placement grid(s, r.hi, 0.0);
  for (int layer = 0; placed < N; ++layer) {
    const double z = r.lo.z + (layer + 0.5) * across;
    if (z + 0.5 * across > r.hi.z)
      throw InputError("/particles/initial/generate: the insertion region holds " + std::to_string(placed) +
                       " nearly horizontal rods for " + std::to_string(N) + "; raise region_max z or lower tilt_deg");
    const bool along_x = layer % 2 == 0;
    const double ext_a = along_x ? r.hi.x - r.lo.x : r.hi.y - r.lo.y,
                 ext_c = along_x ? r.hi.y - r.lo.y : r.hi.x - r.lo.x;
    const int na = static_cast<int>(ext_a / along), nc = static_cast<int>(ext_c / across);
    if (na < 1 || nc < 1)
      throw InputError("/particles/initial/generate: the insertion region is narrower than one rod");
    for (int ic = 0; ic < nc && placed < N; ++ic)
      for (int ia = 0; ia < na && placed < N; ++ia) {
        const double pa = (along_x ? r.lo.x : r.lo.y) + (ia + 0.5) * along;
        const double pc = (along_x ? r.lo.y : r.lo.x) + (ic + 0.5) * across;
        const Vec3 site = along_x ? Vec3{pa, pc, z} : Vec3{pc, pa, z};
        Vec3 x = site, u = along_x ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
        // a few draws of tilt and jitter; the untilted rod on its site always fits
        for (int attempt = 0; attempt < 20; ++attempt) {
          const double yaw = turn(rng), pitch = turn(rng);
          const Vec3 h = along_x ? Vec3{std::cos(yaw), std::sin(yaw), 0.0} : Vec3{-std::sin(yaw), std::cos(yaw), 0.0};
          const Vec3 ut = std::cos(pitch) * h + Vec3{0.0, 0.0, std::sin(pitch)};
          const Vec3 xt = site + Vec3{jit(rng), jit(rng), jit(rng)};
          if (grid.free(xt, ut) && inside(xt, ut, a, 0.5 * d, 0.0, r)) {
            x = xt;
            u = ut;
            break;
          }
        }
        s.position[placed] = x;
        s.axis[placed] = u;
        grid.add(static_cast<int>(placed));
        ++placed;
      }
  }
}

struct SettleResult {
  bool settled = false;
  double time = 0.0;
  std::int64_t steps = 0;
  int quenches = 0;
  double max_speed = 0.0, ke_per_particle = 0.0, contacts_per_particle = 0.0;
};

SettleResult settle(const Parameters& params, const BedSpec& spec, ParticleStore& s, double duration, bool until_rest,
                    ContactState* contacts = nullptr) {
  Engine engine(params, s);
  const std::int64_t interval = std::max<std::int64_t>(1, std::llround(spec.check_interval / params.dt));
  const std::int64_t total = std::llround(duration / params.dt);
  SettleResult r;
  double next_log = 0.1;
  // At rest only if every particle stayed below max_speed during a whole check interval: a
  // rattler that rocks on two contacts (EPSD2 has no rolling damping) is not at rest by chance.
  while (r.steps < total) {
    const std::int64_t n = std::min(interval, total - r.steps);
    double interval_max = 0.0;
    for (std::int64_t k = 0; k < n; ++k) {
      engine.step();
      if (until_rest) interval_max = std::max(interval_max, engine.max_speed());
    }
    r.steps += n;
    r.time = static_cast<double>(r.steps) * params.dt;
    r.max_speed = until_rest ? interval_max : engine.max_speed();
    r.ke_per_particle = engine.kinetic_energy() / static_cast<double>(s.size());
    r.contacts_per_particle = engine.statistics().contacts_per_particle;
    // The overlap monitor (docs/stability.md): contacts this soft do not carry the bed; it would
    // sink through the floor and the run could only refuse its particles as outside the column.
    const double deepest = engine.statistics().deepest_overlap / s.shape.diameter;
    if (deepest > params.contact.max_overlap)
      throw RunError("bed: settling: largest overlap " + printf_g(100.0 * deepest, 3) + " % of d at t = " +
                     printf_g(r.time, 4) + " s (particle " + std::to_string(engine.statistics().deepest_overlap_id) +
                     "): contacts too soft to carry the bed; raise /contact/normal_stiffness (and lower "
                     "/time/dem_step to keep 10 steps per contact); the limit is /contact/max_overlap = " +
                     printf_g(params.contact.max_overlap));
    if (r.time >= next_log - 1e-12) {
      spdlog::info(
          "bed: settling t = {:.2f} s, max |v| = {:.3g} m/s, kinetic energy {:.3g} J per particle, {:.2f} contacts per "
          "particle",
          r.time, r.max_speed, r.ke_per_particle, r.contacts_per_particle);
      next_log += 0.1;
    }
    if (until_rest && r.max_speed < spec.max_speed && r.ke_per_particle < spec.max_kinetic_energy) {
      r.settled = true;
      break;
    }
    // At rest on average (rms speed below a tenth of the limit) but a few particles still fast:
    // rattlers rocking on two contacts, a mode
    // that EPSD2 (no rolling damping) and the dashpots (no slip at the contacts) hardly damp. Take
    // their kinetic energy (velocities and spins zeroed, contact histories kept) and go on; the
    // bed counts as settled only after a whole interval below the limits.
    const double rms_speed = std::sqrt(2.0 * r.ke_per_particle / s.mass);
    if (until_rest && r.ke_per_particle < spec.max_kinetic_energy && rms_speed < 0.1 * spec.max_speed) {
      std::fill(s.velocity.begin(), s.velocity.end(), Vec3{});
      std::fill(s.omega.begin(), s.omega.end(), Vec3{});
      if (s.shape.is_rod()) std::fill(s.angular_momentum.begin(), s.angular_momentum.end(), Vec3{});
      ++r.quenches;
    }
  }
  if (contacts) *contacts = engine.export_state();
  return r;
}

//! Random sequential addition in batches: each batch of spec.batch_size particles with random
//! orientations goes into a layer just above the highest particle, sized for a solid fraction of
//! kBatchFraction, with the exact overlap test; spec.batch_interval of settling between batches.
void random_batches(ParticleStore& s, const Parameters& settle_params, const BedSpec& spec, const Region& r,
                    std::mt19937_64& rng, SettleResult& batches) {
  constexpr double kBatchFraction = 0.2;
  const std::size_t N = s.size();
  const double R = s.shape.radius(), a = s.shape.half_segment(), Vp = s.volume, gap = default_clearance(s);
  const double area = (r.hi.x - r.lo.x) * (r.hi.y - r.lo.y);
  ParticleStore bed = s;
  resize(bed, 0);
  std::size_t placed = 0;
  for (int batch = 0; placed < N; ++batch) {
    double z_lo = r.lo.z;
    for (std::size_t i = 0; i < bed.size(); ++i) z_lo = std::max(z_lo, bed.position[i].z + top_extent(bed, i) + gap);
    const std::size_t want = std::min<std::size_t>(N - placed, static_cast<std::size_t>(spec.batch_size));
    const double height =
        std::max(static_cast<double>(want) * Vp / (area * kBatchFraction), s.shape.length + 2.0 * gap);
    const Region box{Vec3{r.lo.x, r.lo.y, z_lo}, Vec3{r.hi.x, r.hi.y, std::min(r.hi.z, z_lo + height)}};
    std::uniform_real_distribution<double> ux(box.lo.x, box.hi.x), uy(box.lo.y, box.hi.y), uz(box.lo.z, box.hi.z);
    Placement grid(bed, settle_params.domain, gap);
    for (std::size_t i = 0; i < bed.size(); ++i) grid.add(static_cast<int>(i));
    const std::size_t before = placed;
    int failures = 0;
    while (placed < before + want && failures < 20000) {
      const Vec3 x{ux(rng), uy(rng), uz(rng)};
      const Vec3 u = s.shape.is_rod() ? random_unit(rng) : Vec3{1, 0, 0};
      if (!inside(x, u, a, R, gap, box) || !grid.free(x, u)) {
        ++failures;
        continue;
      }
      failures = 0;
      resize(bed, placed + 1);
      bed.position[placed] = x;
      if (s.shape.is_rod()) bed.axis[placed] = u;
      bed.velocity[placed] = spec.initial_speed * random_unit(rng);
      grid.add(static_cast<int>(placed));
      ++placed;
    }
    spdlog::info("bed: batch {} inserted {} particles in z [{:.3f}, {:.3f}] m ({} of {})", batch + 1, placed - before,
                 box.lo.z, box.hi.z, placed, N);
    if (placed == before)
      throw InputError("/particles/initial/generate: no room for more particles above z = " + std::to_string(z_lo) +
                       " m after " + std::to_string(placed) + " of " + std::to_string(N) + "; raise region_max z");
    if (placed < N) {
      const SettleResult part = settle(settle_params, spec, bed, spec.batch_interval, false);
      batches.time += part.time;
      batches.steps += part.steps;
    }
  }
  s = std::move(bed);
}

}  // namespace

BedGeometry measure_bed(const ParticleStore& s, const Vec3& domain) {
  BedGeometry g;
  const std::size_t N = s.size();
  if (N == 0) return g;
  double zsum = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    g.height = std::max(g.height, s.position[i].z + top_extent(s, i));
    zsum += s.position[i].z;
  }
  g.centre_of_mass_z = zsum / static_cast<double>(N);
  const double area = domain.x * domain.y;
  g.solid_fraction_mean = static_cast<double>(N) * s.volume / (area * g.height);
  std::size_t in_slab = 0;
  for (std::size_t i = 0; i < N; ++i)
    if (s.position[i].z > 0.25 * g.height && s.position[i].z < 0.75 * g.height) ++in_slab;
  g.solid_fraction_bulk = static_cast<double>(in_slab) * s.volume / (area * 0.5 * g.height);
  return g;
}

BedReport generate_bed(const Parameters& params, const BedSpec& spec, ParticleStore& store, ContactState* contacts) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool rod = store.shape.is_rod();
  BedReport report;
  report.method = spec.method == "auto" ? (rod ? "tilted_lattice" : "lattice") : spec.method;
  if (report.method == "lattice" && rod)
    throw InputError(
        "/particles/initial/generate/method: 'lattice' is for spheres; rods: tilted_lattice, random_batches");
  if (report.method == "tilted_lattice" && !rod)
    throw InputError(
        "/particles/initial/generate/method: 'tilted_lattice' is for rods; spheres: lattice, random_batches");
  if (store.size() == 0) throw InputError("/particles/count: a bed needs at least one particle");

  Parameters p = params;
  p.frozen = false;
  // Beds settle in the open column, as before the lid existed: /domain/top is not part of the bed
  // specification, so one bed serves both tops (a run with the lid refuses a bed that reaches it).
  p.closed_top = false;
  if (spec.settle_friction >= 0.0) p.contact.friction = p.contact.wall_friction = spec.settle_friction;
  if (spec.settle_rolling_friction >= 0.0)
    p.contact.rolling_friction = p.contact.wall_rolling_friction = spec.settle_rolling_friction;
  report.settle_friction = p.contact.friction;
  report.settle_rolling_friction = p.contact.rolling_friction;
  const Region region = resolve_region(spec, params.domain);
  std::mt19937_64 rng(spec.seed);
  SettleResult batches;

  std::fill(store.velocity.begin(), store.velocity.end(), Vec3{});
  std::fill(store.omega.begin(), store.omega.end(), Vec3{});
  if (rod) std::fill(store.angular_momentum.begin(), store.angular_momentum.end(), Vec3{});
  if (report.method == "random_batches") {
    random_batches(store, p, spec, region, rng, batches);
  } else {
    if (report.method == "lattice")
      lattice_spheres(store, spec, region, rng);
    else
      tilted_lattice_rods(store, spec, region, rng);
    for (auto& v : store.velocity) v = spec.initial_speed * random_unit(rng);
  }
  spdlog::info("bed: {} x {} inserted ({}), settling with mu = {:g}, mu_r = {:g}", store.size(), store.shape.describe(),
               report.method, report.settle_friction, report.settle_rolling_friction);

  const SettleResult r = settle(p, spec, store, spec.max_time, true, contacts);
  report.settled = r.settled;
  report.settle_time = batches.time + r.time;
  report.steps = batches.steps + r.steps;
  report.max_speed = r.max_speed;
  report.kinetic_energy_per_particle = r.ke_per_particle;
  report.contacts_per_particle = r.contacts_per_particle;
  report.quenches = r.quenches;
  if (!r.settled) {
    char text[400];
    std::snprintf(text, sizeof text,
                  "bed: not at rest after %g s of settling (max |v| = %.3g m/s, limit %g; kinetic energy %.3g J per "
                  "particle, limit %g); raise /particles/initial/generate/max_time or relax the limits",
                  spec.max_time, r.max_speed, spec.max_speed, r.ke_per_particle, spec.max_kinetic_energy);
    throw RunError(text);
  }

  // at rest, sorted by id, coloured by height: the lower half (by centre, ties by id) is colour 0
  std::fill(store.velocity.begin(), store.velocity.end(), Vec3{});
  std::fill(store.omega.begin(), store.omega.end(), Vec3{});
  if (rod) std::fill(store.angular_momentum.begin(), store.angular_momentum.end(), Vec3{});
  std::fill(store.force.begin(), store.force.end(), Vec3{});
  std::fill(store.torque.begin(), store.torque.end(), Vec3{});
  permute(store, order_by_id(store));
  const std::size_t N = store.size();
  std::vector<std::uint32_t> by_height(N);
  std::iota(by_height.begin(), by_height.end(), 0u);
  std::sort(by_height.begin(), by_height.end(), [&](std::uint32_t x, std::uint32_t y) {
    return store.position[x].z != store.position[y].z ? store.position[x].z < store.position[y].z
                                                      : store.id[x] < store.id[y];
  });
  for (std::size_t k = 0; k < N; ++k) store.colour[by_height[k]] = spec.colour_by_height && k >= N / 2 ? 1 : 0;
  if (contacts) contacts->step = 0;

  report.geometry = measure_bed(store, params.domain);
  report.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  spdlog::info(
      "bed: settled to rest in {:.3g} s ({} steps, {:.0f} s wall): height {:.4f} m, solid fraction {:.4f} (bulk "
      "{:.4f})",
      report.settle_time, report.steps, report.wall_time, report.geometry.height, report.geometry.solid_fraction_mean,
      report.geometry.solid_fraction_bulk);
  return report;
}

}  // namespace fluidbed::dem
