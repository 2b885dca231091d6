#pragma once
// The response of one contact (docs/numerics.md §4.3-4.5), shared by the pair and wall loops of the
// engine and by tests. Header-only so that it inlines into the templated loops.
//   F_n = k_n delta + gamma_n v_n (v_n > 0 approaching), optionally clamped at >= 0;
//   tangential spring: the old displacement is turned into the current tangent plane keeping
//   its length (§4.4 step 1), v_t dt is added, F_t = -k_t delta_t - gamma_t v_t while sticking;
//   when |k_t delta_t| > mu |F_n| the force is mu |F_n| along the trial direction and
//   delta_t = -F_t / k_t (LIGGGHTS tangential_model_history: no damping while sliding);
//   EPSD2 (LIGGGHTS rolling_model_epsd2): M += k_r dt omega_rel,t, |M| <= mu_r R* |F_n|, no damping;
//   CDT (LIGGGHTS rolling_model_cdt): |M| = mu_r k_n delta R* against omega_rel,t, limited to
//   I_eff |omega_rel,t| / dt so that it cannot reverse the relative spin within one step.
#include <cmath>

#include "common/vec3.hpp"
#include "dem/parameters.hpp"

namespace fluidbed::dem {

//! Component-wise choice, written so that it compiles to a blend inside SIMD loops.
inline Vec3 select(bool c, const Vec3& a, const Vec3& b) { return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z}; }

//! n: unit normal from i to j (for walls: from the particle to the wall); delta > 0 the overlap;
//! vrel: velocity of i relative to j at the contact point; wrel = omega_i - omega_j.
//! Writes the force on i (j gets -force_i) and the rolling torque on i (j gets -roll_torque_i).
//! With Update = false (the initial evaluation) the histories are read but not advanced.
//! Branch-free (every quotient and root guarded, choices by select) so that loops over contacts
//! vectorise; for a single contact it gives the same numbers as the obvious branching code.
template <RollingModel Rolling, bool Update>
inline void contact_response(const ContactLaw& law, double dt, bool limit_normal_force, const Vec3& n, double delta,
                             const Vec3& vrel, const Vec3& wrel, Vec3& shear, Vec3& roll, Vec3& force_i,
                             Vec3& roll_torque_i) {
  constexpr double kTiny = 1e-300;  // guards 0/0; the guarded value is never selected
  const double vn = dot(vrel, n);
  double fn = law.kn * delta + law.gamma_n * vn;
  fn = limit_normal_force && fn < 0.0 ? 0.0 : fn;
  const Vec3 vt = vrel - vn * n;

  Vec3 s = shear;
  if constexpr (Update) {
    // turn the old displacement into the tangent plane, keeping its length
    const Vec3 p = s - dot(s, n) * n;
    const double p2 = norm2(p);
    const double scale = std::sqrt(norm2(s) / (p2 > 0.0 ? p2 : kTiny));
    s = select(p2 > 0.0, p * scale, Vec3{}) + dt * vt;
  }
  const Vec3 trial = -law.kt * s;
  const double ft2 = norm2(trial), cap = law.mu * std::abs(fn);
  const bool slip = ft2 > cap * cap;
  const double ratio = cap / std::sqrt(ft2 > 0.0 ? ft2 : kTiny);
  const Vec3 ft = select(slip, ratio * trial, trial - law.gamma_t * vt);
  if constexpr (Update) shear = select(slip, ratio * s, s);
  force_i = ft - fn * n;

  if constexpr (Rolling == RollingModel::epsd2) {
    const Vec3 wt = wrel - dot(wrel, n) * n;
    Vec3 m = roll;
    if constexpr (Update) m += (law.k_roll * dt) * wt;
    const double mcap = law.roll_cap * std::abs(fn), m2 = norm2(m);
    const double mratio = mcap / std::sqrt(m2 > 0.0 ? m2 : kTiny);
    m = select(m2 > mcap * mcap, mratio * m, m);
    if constexpr (Update) roll = m;
    roll_torque_i = -m;
  } else if constexpr (Rolling == RollingModel::cdt) {
    const Vec3 wt = wrel - dot(wrel, n) * n;
    const double w2 = norm2(wt);
    const double w = std::sqrt(w2);
    const double elastic = law.cdt_torque * delta, stabilised = law.inertia_eff * w / dt;
    const double magnitude = elastic < stabilised ? elastic : stabilised;
    roll_torque_i = select(w2 > 0.0, (-magnitude / (w2 > 0.0 ? w : 1.0)) * wt, Vec3{});
  } else {
    roll_torque_i = Vec3{};
  }
}

}  // namespace fluidbed::dem
