#include "dem/engine.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "common/errors.hpp"
#include "common/text.hpp"
#include "dem/engine_impl.hpp"

// The engine's parts (docs/dem.md): neighbour_list.cpp (cells, rebuild, thread ranges),
// contact_forces.cpp (pair and wall contacts), integration.cpp (kicks, drift, the step),
// contact_history.cpp (histories across rebuilds, export and import). This file: construction
// and the public interface.

namespace fluidbed::dem {

namespace {

//! The store's consistency (InputError naming every problem); adds missing force accumulators.
void check_store(const Parameters& params, ParticleStore& store) {
  const std::size_t N = store.size();
  ErrorList errors;
  if (N == 0) errors.add("dem: the particle store is empty");
  if (N > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max() / 4))
    errors.add("dem: " + std::to_string(N) + " particles are more than this engine indexes (int32 lists)");
  if (!(store.mass > 0.0) || !(store.shape.diameter > 0.0))
    errors.add("dem: the particle store has no material (set_material)");
  if (!(params.dt > 0.0)) errors.add("/time/dem_step: must be > 0 s");
  if (!(params.contact.skin > 0.0)) errors.add("/contact/skin: must be > 0 m");
  errors.throw_if_any();
  if (store.position.size() != N || store.velocity.size() != N || store.omega.size() != N ||
      (store.shape.is_rod() && (store.axis.size() != N || store.angular_momentum.size() != N)))
    throw InputError("dem: the particle store's arrays have inconsistent lengths (use particles/resize)");
  // accumulators: a store read from a file may come without them
  if (store.force.size() != N) store.force.assign(N, Vec3{});
  if (store.torque.size() != N) store.torque.assign(N, Vec3{});
}

//! The threads asked for (0: the OpenMP default) and those used: small cases run on fewer
//! threads (Parameters::min_particles_per_thread).
void set_thread_count(const Parameters& params, std::size_t N, detail::Threads& t) {
  t.requested = params.threads > 0 ? params.threads : std::max(1, omp_get_max_threads());
  t.used = t.requested;
  if (params.min_particles_per_thread > 0)
    t.used = static_cast<int>(std::clamp<std::size_t>(N / static_cast<std::size_t>(params.min_particles_per_thread), 1,
                                                      static_cast<std::size_t>(t.used)));
}

//! The walls, the cutoffs and the cell grid (cells of at least the centre cutoff).
void set_geometry(const Parameters& params, detail::Scene& scene, detail::Grid& grid) {
  const Vec3 L = params.domain;
  scene.planes[0] = {{1, 0, 0}, 0.0};
  scene.planes[1] = {{-1, 0, 0}, -L.x};
  scene.planes[2] = {{0, 1, 0}, 0.0};
  scene.planes[3] = {{0, -1, 0}, -L.y};
  scene.planes[4] = {{0, 0, 1}, 0.0};
  scene.walls = params.closed_top ? 6 : 5;
  if (params.closed_top) scene.planes[detail::kLid] = {{0, 0, -1}, -L.z};
  const double skin = params.contact.skin;
  scene.pair_cutoff = 2.0 * scene.radius + skin;
  scene.centre_cutoff = scene.pair_cutoff + 2.0 * scene.half_segment;
  scene.wall_cutoff = scene.radius + skin;
  for (int k = 0; k < 3; ++k) {
    const double extent = L[k];
    grid.n[k] = std::max(1, static_cast<int>(std::min(extent / scene.centre_cutoff, 4096.0)));
    grid.width[k] = extent / grid.n[k];
    grid.inv_width[k] = 1.0 / grid.width[k];
  }
}

//! Rod axes of unit length (InputError for a zero or non-finite one).
void normalise_axes(ParticleStore& store) {
  for (auto& u : store.axis) {
    const double l = norm(u);
    if (!(l > 0.0) || !std::isfinite(l)) throw InputError("dem: a rod axis is zero or not finite");
    if (std::abs(l - 1.0) > 1e-12) u /= l;  // leave unit axes untouched: a resumed run must not change bits
  }
}

}  // namespace

// ------------------------------------------------------------------------------------------------
// Engine

Engine::Engine(const Parameters& params, ParticleStore& store) : impl_(std::make_unique<Impl>(params, store)) {
  Impl& e = *impl_;
  check_store(params, store);
  e.scene.rod = store.shape.is_rod();
  e.scene.hydro = store.has_hydrodynamics();
  e.scene.radius = store.shape.radius();
  e.scene.half_segment = store.shape.half_segment();
  e.laws = make_contact_laws(params.contact, store);
  e.times = params.frozen ? dem::contact_times(params, store) : check_time_step(params, store);
  set_thread_count(params, store.size(), e.threads);
  if (params.frozen) return;

  set_geometry(params, e.scene, e.list.grid);
  e.forces.resize(e.threads.used);
  e.integration.resize(e.threads.used);
  if (e.scene.rod) normalise_axes(store);
  detail::select_kernels(e);
  detail::rebuild(e);
  e.kernels.forces(e, false);
}

Engine::~Engine() = default;

void Engine::step(std::int64_t count) {
  Impl& e = *impl_;
  if (e.store.size() != e.list.ref_position.size() && !e.params.frozen)
    throw RunError("dem: the particle store changed size under the engine");
  for (std::int64_t k = 0; k < count; ++k) {
    if (e.params.frozen) {
      ++e.step;
      ++e.stats.steps;
      continue;
    }
    e.kernels.step(e);
  }
}

void Engine::force_rebuild() {
  if (impl_->params.frozen) return;
  detail::rebuild(*impl_);
}

const Statistics& Engine::statistics() const noexcept { return impl_->stats; }
void Engine::reset_deepest_overlap() noexcept {
  impl_->stats.deepest_overlap = 0.0;
  impl_->stats.deepest_overlap_id = -1;
}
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
  std::string threads = std::to_string(e.threads.used);
  if (e.threads.used < e.threads.requested)
    threads += " (of " + std::to_string(e.threads.requested) + " asked: fewer than " +
               std::to_string(e.params.min_particles_per_thread) + " particles per thread)";
  const ContactTime* shortest = &e.times.front();
  for (const auto& t : e.times)
    if (t.steps < shortest->steps) shortest = &t;
  std::snprintf(
      text, sizeof text,
      "dem: %zu x %s; dt %g s (shortest contact %s: %.1f steps); integration: velocity Verlet, %s; neighbours: "
      "linked cells %dx%dx%d of %.3g mm, skin %g mm, half list, cell sort at rebuild; contacts: %s + 5 walls%s, "
      "k_n %g N/m, k_t/k_n %.4g, e %g (wall %g), gamma_t/gamma_n %g, mu %g (wall %g)%s; rolling: %s; "
      "hydrodynamics: %s; threads %s",
      e.size(), e.store.shape.describe().c_str(), e.params.dt, shortest->kind.c_str(), shortest->steps,
      e.scene.rod ? "rods as axisymmetric tops (angular momentum + axis)" : "scalar rotation", e.list.grid.n[0],
      e.list.grid.n[1], e.list.grid.n[2], e.list.grid.width[0] * 1e3, c.skin * 1e3,
      e.scene.rod ? "rod-rod (segment closest points), caps on walls" : "sphere-sphere",
      e.params.closed_top ? " + the lid at z = Lz (closed top)" : " (open top)", c.normal_stiffness,
      c.tangential_stiffness_ratio, c.restitution, c.wall_restitution, c.tangential_damping_ratio, c.friction,
      c.wall_friction, c.limit_normal_force ? ", F_n >= 0" : "",
      c.rolling_model == RollingModel::none
          ? "none"
          : (to_string(c.rolling_model) + " mu_r " + printf_g(c.rolling_friction) + " (wall " +
             printf_g(c.wall_rolling_friction) + ")" + (c.rolling_arm_radius ? ", lever arm R* = R" : ""))
                .c_str(),
      e.scene.hydro ? "drag (Crank-Nicolson) + frozen force and torque" : "none", threads.c_str());
  return text;
}

ContactState Engine::export_state() const { return detail::export_contact_state(*impl_); }

void Engine::import_state(const ContactState& st) { detail::import_contact_state(*impl_, st); }

}  // namespace fluidbed::dem
