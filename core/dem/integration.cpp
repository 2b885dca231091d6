#include "dem/integration.hpp"

#include <cmath>
#include <cstdio>

#include "common/errors.hpp"
#include "dem/contact_forces.hpp"
#include "dem/engine_impl.hpp"

namespace fluidbed::dem::detail {

namespace {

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
  const double a = e.scene.half_segment;
  const Vec3 L = e.params.domain;
  const int threads = e.threads.used;
  const std::vector<std::int32_t>& chunk = e.threads.chunk;
  const std::vector<Vec3>& ref_position = e.list.ref_position;
  const std::vector<Vec3>& ref_axis = e.list.ref_axis;
  IntegrationBuffers& out_of = e.integration;
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int c = 0; c < threads; ++c) {
    bool rebuild = false;
    std::int64_t out = 0;
    double check = 0.0;
    for (std::int32_t i = chunk[c]; i < chunk[c + 1]; ++i) {
      const Vec3 v = kick_velocity<Hydro>(s, i, s.velocity[i], h_over_m);
      s.velocity[i] = v;
      const Vec3 x = s.position[i] + dt * v;
      s.position[i] = x;
      out += outside(x, L);
      check += x.x + x.y + x.z;
      if constexpr (!Rod) {
        s.omega[i] += (h * inv_i) * torque_of<Hydro>(s, i);
        rebuild |= norm2(x - ref_position[i]) > half_skin2;
      } else {
        const Vec3 Lm = s.angular_momentum[i] + h * torque_of<Hydro>(s, i);
        s.angular_momentum[i] = Lm;
        const Vec3 u = rotate(s.axis[i], (dt * inv_i) * Lm);
        s.axis[i] = u;
        s.omega[i] = rod_omega(Lm, u, inv_i, inv_ia);
        rebuild |= norm(x - ref_position[i]) + a * norm(u - ref_axis[i]) > half_skin;
      }
    }
    out_of.rebuild[c] = rebuild;
    out_of.outside[c] = out;
    out_of.check[c] = check;
  }
}

//! Second half kick; sums the state per range for the cheap finiteness check.
template <bool Rod, bool Hydro>
void final_kick(Engine::Impl& e) {
  ParticleStore& s = e.store;
  const double h = 0.5 * e.params.dt, h_over_m = h / s.mass;
  const double inv_i = 1.0 / s.inertia_transverse, inv_ia = 1.0 / s.inertia_axial;
  const int threads = e.threads.used;
  const std::vector<std::int32_t>& chunk = e.threads.chunk;
  std::vector<double>& checks = e.integration.check;
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int c = 0; c < threads; ++c) {
    double check = 0.0;
    for (std::int32_t i = chunk[c]; i < chunk[c + 1]; ++i) {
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
    checks[c] = check;
  }
}

[[noreturn]] void report_non_finite(const Engine::Impl& e, std::int64_t at_step) {
  const ParticleStore& store = e.store;
  const std::size_t N = e.size();
  std::size_t worst = N;
  for (std::size_t i = 0; i < N; ++i) {
    bool bad = !isfinite(store.position[i]) || !isfinite(store.velocity[i]) || !isfinite(store.omega[i]);
    if (e.scene.rod) bad = bad || !isfinite(store.axis[i]) || !isfinite(store.angular_momentum[i]);
    if (bad && (worst == N || store.id[i] < store.id[worst])) worst = i;
  }
  char text[400];
  if (worst == N) {
    std::snprintf(text, sizeof text, "dem: the particle state overflowed at step %lld (t = %.6g s)",
                  static_cast<long long>(at_step), static_cast<double>(at_step) * e.params.dt);
  } else {
    const Vec3 x = store.position[worst], v = store.velocity[worst];
    std::snprintf(
        text, sizeof text,
        "dem: non-finite particle state at step %lld (t = %.6g s): first offending particle id %lld, position "
        "(%g, %g, %g) m, velocity (%g, %g, %g) m/s; check the time step, the stiffness and the hydrodynamic terms",
        static_cast<long long>(at_step), static_cast<double>(at_step) * e.params.dt,
        static_cast<long long>(store.id[worst]), x.x, x.y, x.z, v.x, v.y, v.z);
  }
  throw RunError(text);
}

//! The sum of the range sums of the last kick, in range order; RunError when it is not finite.
void check_finite(const Engine::Impl& e, std::int64_t at_step) {
  double sum = 0.0;
  for (int c = 0; c < e.threads.used; ++c) sum += e.integration.check[c];
  if (!std::isfinite(sum)) report_non_finite(e, at_step);
}

//! One step: half kick and drift, the neighbour check (rebuild when some range asks), forces,
//! half kick.
template <bool Rod, RollingModel Rolling, bool Hydro>
void step_once(Engine::Impl& e) {
  auto t0 = Clock::now();
  kick_drift<Rod, Hydro>(e);
  bool rebuild = false;
  std::int64_t out = 0;
  for (int c = 0; c < e.threads.used; ++c) {
    rebuild |= e.integration.rebuild[c] != 0;
    out += e.integration.outside[c];
  }
  e.stats.particles_outside = out;
  // a bad state is caught here, before the contacts spread it to the neighbours
  check_finite(e, e.step + 1);
  e.stats.time.integration += seconds_since(t0);
  if (rebuild) detail::rebuild(e);
  compute_forces<Rod, Rolling, true>(e);
  t0 = Clock::now();
  final_kick<Rod, Hydro>(e);
  ++e.step;
  ++e.stats.steps;
  check_finite(e, e.step);
  e.stats.time.integration += seconds_since(t0);
}

template <bool Rod, RollingModel Rolling>
void (*select_step(bool hydro))(Engine::Impl&) {
  return hydro ? &step_once<Rod, Rolling, true> : &step_once<Rod, Rolling, false>;
}

template <bool Rod>
void select_kernels_of(Engine::Impl& e) {
  switch (e.params.contact.rolling_model) {
    case RollingModel::none:
      e.kernels.step = select_step<Rod, RollingModel::none>(e.scene.hydro);
      e.kernels.forces = &compute_forces_dispatch<Rod, RollingModel::none>;
      break;
    case RollingModel::epsd2:
      e.kernels.step = select_step<Rod, RollingModel::epsd2>(e.scene.hydro);
      e.kernels.forces = &compute_forces_dispatch<Rod, RollingModel::epsd2>;
      break;
    case RollingModel::cdt:
      e.kernels.step = select_step<Rod, RollingModel::cdt>(e.scene.hydro);
      e.kernels.forces = &compute_forces_dispatch<Rod, RollingModel::cdt>;
      break;
  }
}

}  // namespace

void select_kernels(Engine::Impl& e) {
  if (e.scene.rod)
    select_kernels_of<true>(e);
  else
    select_kernels_of<false>(e);
}

}  // namespace fluidbed::dem::detail
