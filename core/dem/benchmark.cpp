#include "dem/benchmark.hpp"

#include <omp.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "common/errors.hpp"
#include "dem/bed_generator.hpp"
#include "dem/engine.hpp"
#include "dem/state_io.hpp"
#include "io/state_file.hpp"

namespace fluidbed::dem {

namespace {

constexpr std::size_t kParticles = 32500;
constexpr const char* kCacheVersion = "bench-dem-v1";

//! The anchor's parameters (in.params): k_n 15,000 N/m, k_t = 2/7 k_n, e = 0.43 with
//! gamma_t = gamma_n, mu = mu_r = 0.46 (EPSD2), dt 1e-5 s, skin 1 mm, the paper's column.
Parameters anchor_parameters(int threads) {
  Parameters p;
  p.dt = 1e-5;
  p.gravity = Vec3{0.0, 0.0, -9.81};
  p.domain = Vec3{0.15, 0.15, 1.05};
  p.contact = ContactParameters{};  // the defaults are the anchor's values
  p.contact.normal_stiffness = 15000.0;
  p.contact.tangential_stiffness_ratio = 2.0 / 7.0;
  p.contact.restitution = p.contact.wall_restitution = 0.43;
  p.contact.tangential_damping_ratio = 1.0;
  p.contact.friction = p.contact.wall_friction = 0.46;
  p.contact.rolling_model = RollingModel::epsd2;
  p.contact.rolling_friction = p.contact.wall_rolling_friction = 0.46;
  p.contact.skin = 1e-3;
  p.threads = threads;
  return p;
}

Shape bench_shape(const std::string& name) {
  if (name == "sphere") return {ShapeKind::sphere, 5.3e-3, 5.3e-3};
  return {ShapeKind::spherocylinder, 3e-3, 12e-3};
}

//! The anchor's lattice (in.settle): spheres on a simple cubic lattice of 5.8 mm, moved by up to
//! 0.2 mm (0.8 of half the 0.5 mm clearance), random velocities; rods on the tilted lattice.
BedSpec bench_bed_spec(const std::string& shape) {
  BedSpec s;
  s.seed = 86477;
  if (shape == "sphere") {
    s.method = "lattice";
    s.spacing = 5.8e-3;
    s.jitter = 0.8;
    s.initial_speed = 0.16;  // the mean |v| of LIGGGHTS' N(0, 0.1 m/s) per component
  } else {
    s.method = "tilted_lattice";
  }
  // at rest below 5 mm/s, as the paper's cases (cases/mema2020): the last rattlers of a bed with
  // mu = mu_r = 0.46 creep for seconds before all are below 1 mm/s; LIGGGHTS settles for a fixed
  // 0.8 s and ends with v_rms 8.5e-5 m/s (docs/liggghts-reference.md)
  s.max_speed = 5e-3;
  s.max_time = 5.0;
  return s;
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

struct Bed {
  ParticleStore store;
  ContactState contacts;
  nlohmann::json info;
  std::filesystem::path file;
};

Bed cached_bed(const std::string& shape, const std::filesystem::path& dir, int threads) {
  const Parameters p = anchor_parameters(threads);
  const BedSpec spec = bench_bed_spec(shape);
  const Shape sh = bench_shape(shape);
  const std::string key = std::string(kCacheVersion) + " " + sh.describe() + " rho 1442 n " +
                          std::to_string(kParticles) + " " + spec.to_json().dump();
  char name[96];
  std::snprintf(name, sizeof name, "bench-dem-%s-%016llx.h5", shape.c_str(),
                static_cast<unsigned long long>(fnv1a(key)));
  Bed bed;
  bed.file = dir / name;
  std::error_code ec;
  if (std::filesystem::exists(bed.file, ec)) {
    io::ParticleState state = io::read_particle_state(bed.file);
    h5::File f = h5::File::open(bed.file);
    bed.contacts = read_contact_state(f.open_group("dem"));
    bed.store = std::move(state.particles);
    bed.info = std::move(state.info);
    spdlog::info("bench dem: settled bed from {}", bed.file.string());
    return bed;
  }
  spdlog::info("bench dem: settling the {} bed once (cached in {})", shape, bed.file.string());
  bed.store = make_store(sh, 1442.0, kParticles);
  const BedReport report = generate_bed(p, spec, bed.store, &bed.contacts);
  bed.info = {{"generator", "fluidbed bench dem"}, {"key", key}, {"bed", report.to_json()}, {"spec", spec.to_json()}};
  std::filesystem::create_directories(dir, ec);
  if (ec) throw RunError("bench dem: cannot create the cache folder " + dir.string() + ": " + ec.message());
  h5::write_atomically(bed.file, [&](h5::File& f) {
    f.set_attribute("format", io::particle_state_format);
    f.set_attribute("format_version", io::particle_state_version);
    f.set_attribute("info", bed.info.dump());
    h5::Group g = f.create_group("particles");
    io::write_particles(g, bed.store);
    h5::Group d = f.create_group("dem");
    write_contact_state(d, bed.contacts);
  });
  return bed;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::filesystem::path default_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return std::filesystem::path(xdg) / "fluidbed";
  if (const char* home = std::getenv("HOME"); home && *home) return std::filesystem::path(home) / ".cache" / "fluidbed";
  return std::filesystem::temp_directory_path() / "fluidbed-cache";
}

nlohmann::json run_benchmark(const BenchmarkOptions& o) {
  ErrorList errors;
  if (o.shape != "sphere" && o.shape != "ar4")
    errors.add("bench dem: --shape '" + o.shape + "' is not a shape; valid: sphere, ar4");
  if (o.state != "dense" && o.state != "agitated")
    errors.add("bench dem: --state '" + o.state + "' is not a state; valid: dense, agitated");
  if (o.threads < 0) errors.add("bench dem: --threads must be >= 1");
  if (o.steps < 1) errors.add("bench dem: --steps must be >= 1");
  if (o.state == "agitated" && o.steps % 100 != 0)
    errors.add("bench dem: --steps " + std::to_string(o.steps) +
               " must be a multiple of 100 for the agitated state (one kick per 100 steps)");
  errors.throw_if_any();
  const int threads = o.threads > 0 ? o.threads : std::max(1, omp_get_max_threads());
  omp_set_num_threads(threads);

  Bed bed = cached_bed(o.shape, o.cache_dir.empty() ? default_cache_dir() : o.cache_dir, threads);
  const Parameters p = anchor_parameters(threads);
  ParticleStore& s = bed.store;
  const bool agitated = o.state == "agitated";
  if (agitated) {
    enable_hydrodynamics(s);  // drag_beta = 0: only the frozen force acts, like LIGGGHTS fix addforce
    for (auto& f : s.hydro_force) f = Vec3{0.0, 0.0, 0.95 * s.mass * 9.81};
  }
  Engine engine(p, s);
  engine.import_state(bed.contacts);
  const Statistics before = engine.statistics();
  spdlog::info("{}", engine.describe());

  double wall = 0.0, contacts_sum = 0.0;
  std::int64_t samples = 0;
  if (!agitated) {
    const auto t0 = std::chrono::steady_clock::now();
    engine.step(o.steps);
    wall = seconds_since(t0);
    contacts_sum = engine.statistics().contacts_per_particle;
    samples = 1;
  } else {
    std::mt19937_64 rng(12347);
    std::normal_distribution<double> kick(0.0, 0.3);
    for (std::int64_t done = 0; done < o.steps; done += 100) {
      for (auto& v : s.velocity) v = Vec3{kick(rng), kick(rng), kick(rng)};  // not timed
      const auto t0 = std::chrono::steady_clock::now();
      engine.step(100);
      wall += seconds_since(t0);
      contacts_sum += engine.statistics().contacts_per_particle;  // 100 steps after the kick, as the anchor samples
      ++samples;
    }
  }
  const Statistics& st = engine.statistics();
  const double n = static_cast<double>(s.size());
  double zmax = 0.0;
  for (const auto& x : s.position) zmax = std::max(zmax, x.z);
  const double ke = engine.kinetic_energy();
  nlohmann::json out = {
      {"us_per_particle_step", wall / (static_cast<double>(o.steps) * n) * 1e6},
      {"steps", o.steps},
      {"threads", threads},
      {"contacts_per_particle", contacts_sum / static_cast<double>(samples)},
      {"shape", o.shape},
      {"state", o.state},
      {"particles", s.size()},
      {"wall_time_s", wall},
      {"steps_per_second", static_cast<double>(o.steps) / wall},
      {"rebuilds", st.rebuilds - before.rebuilds},
      {"neighbour_pairs_per_particle", static_cast<double>(st.neighbour_pairs) / n},
      {"wall_contacts", st.wall_contacts},
      {"vrms_m_s", std::sqrt(2.0 * ke / (n * s.mass))},
      {"zmax_m", zmax},
      {"particles_outside", st.particles_outside},
      {"stage_wall_time_s",
       {{"neighbour", st.time.neighbour - before.time.neighbour},
        {"forces", st.time.forces - before.time.forces},
        {"integration", st.time.integration - before.time.integration}}},
      {"bed", {{"file", bed.file.string()}, {"info", bed.info.contains("bed") ? bed.info["bed"] : nlohmann::json()}}},
      {"stages", engine.describe()},
      {"command", "fluidbed bench dem --shape " + o.shape + " --state " + o.state + " --threads " +
                      std::to_string(threads) + " --steps " + std::to_string(o.steps) + " --json"}};
  return out;
}

}  // namespace fluidbed::dem
