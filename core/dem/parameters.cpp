#include "dem/parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "common/errors.hpp"
#include "common/text.hpp"

namespace fluidbed::dem {

std::string to_string(RollingModel model) {
  switch (model) {
    case RollingModel::none:
      return "none";
    case RollingModel::epsd2:
      return "epsd2";
    case RollingModel::cdt:
      return "cdt";
  }
  return "?";
}

RollingModel rolling_model_of(const std::string& name) {
  if (name == "epsd2") return RollingModel::epsd2;
  if (name == "cdt") return RollingModel::cdt;
  if (name == "none") return RollingModel::none;
  throw InputError("/contact/rolling_model: unknown model '" + name + "'; valid: epsd2, cdt, none");
}

Parameters Parameters::from_case(const Case& c) {
  Parameters p;
  p.dt = c.number("/time/dem_step");
  p.gravity = c.vec3("/gravity");
  p.domain = c.vec3("/domain/size");
  // A validated case always has /domain/top; the merged case of a run folder made before the key
  // existed has not, and was run with the open top.
  p.closed_top = c.has("/domain/top") && c.string("/domain/top") == "wall";
  auto& k = p.contact;
  k.normal_stiffness = c.number("/contact/normal_stiffness");
  k.tangential_stiffness_ratio = c.number("/contact/tangential_stiffness_ratio");
  k.restitution = c.number("/contact/restitution");
  k.tangential_damping_ratio = c.number("/contact/tangential_damping_ratio");
  k.friction = c.number("/contact/friction");
  k.rolling_model = rolling_model_of(c.string("/contact/rolling_model"));
  k.rolling_friction = c.number("/contact/rolling_friction");
  k.rolling_arm_radius = c.string("/contact/rolling_lever_arm") == "radius";
  k.skin = c.number("/contact/skin");
  k.max_overlap = c.number("/contact/max_overlap");
  k.limit_normal_force = c.flag("/contact/limit_normal_force");
  k.wall_restitution = c.number("/contact/wall/restitution");  // the schema defaults the wall to the particle values
  k.wall_friction = c.number("/contact/wall/friction");
  k.wall_rolling_friction = c.number("/contact/wall/rolling_friction");
  p.frozen = c.flag("/particles/frozen");
  return p;
}

double damping_ratio(double restitution) {
  const double ln_e = std::log(restitution);
  return -ln_e / std::sqrt(std::numbers::pi * std::numbers::pi + ln_e * ln_e);
}

namespace {
ContactLaw make_law(const ContactParameters& c, double restitution, double mu, double mu_r, double m_eff, double r_eff,
                    double inertia_eff) {
  ContactLaw law;
  law.kn = c.normal_stiffness;
  law.kt = c.tangential_stiffness_ratio * c.normal_stiffness;
  law.m_eff = m_eff;
  law.gamma_n = 2.0 * damping_ratio(restitution) * std::sqrt(m_eff * law.kn);
  law.gamma_t = c.tangential_damping_ratio * law.gamma_n;
  law.mu = mu;
  law.mu_r = c.rolling_model == RollingModel::none ? 0.0 : mu_r;
  law.r_eff = r_eff;
  law.k_roll = law.kt * r_eff * r_eff;
  law.roll_cap = law.mu_r * r_eff;
  law.cdt_torque = law.mu_r * law.kn * r_eff;
  law.inertia_eff = inertia_eff;
  return law;
}
}  // namespace

ContactLaws make_contact_laws(const ContactParameters& c, const ParticleStore& store) {
  const double m = store.mass, R = store.shape.radius();
  const double inertia = store.inertia_transverse;             // rolling of a rod is about a transverse axis
  const double pair_arm = c.rolling_arm_radius ? R : 0.5 * R;  // R* of a pair: reduced radius R/2, or R
  return {make_law(c, c.restitution, c.friction, c.rolling_friction, 0.5 * m, pair_arm, 0.5 * inertia),
          make_law(c, c.wall_restitution, c.wall_friction, c.wall_rolling_friction, m, R, inertia)};
}

namespace {
//! The explicit spring-dashpot m x'' + gamma x' + k x = 0 as velocity Verlet steps it (the dashpot
//! sees the half-step velocity) has the amplification matrix [[1 - a^2, dt (1 - b)], [-a^2/dt, 1 - b]]
//! with a = omega dt, b = 2 zeta a; its Jury conditions hold while a < 2 (sqrt(1 + zeta^2) - zeta)
//! (docs/stability.md). The damping number is a over that limit: above 1 the contact's oscillation
//! grows, whatever the steps per contact (the limit is 0.29 at zeta = 3.4, where t_c / dt > 40).
double damping_number(double k, double gamma, double m, double dt) {
  const double omega = std::sqrt(k / m), zeta = gamma / (2.0 * std::sqrt(k * m));
  return omega * dt / (2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta));
}

//! One contact kind: the normal spring (effective mass m_eff) and the sticking tangential spring,
//! whose effective mass m_t also counts the spin the tangential force drives
//! (1/m_t = 1/m_eff + sum R^2/I over the two bodies; a sphere pair: m_t = m/7).
ContactTime contact_time(std::string kind, const ContactLaw& law, double m_eff, double m_t, double dt) {
  const double omega2 = law.kn / m_eff - std::pow(law.gamma_n / (2.0 * m_eff), 2);
  const double tc = omega2 > 0 ? std::numbers::pi / std::sqrt(omega2) : std::numeric_limits<double>::infinity();
  const double normal = damping_number(law.kn, law.gamma_n, m_eff, dt);
  const double tangential = law.kt > 0.0 ? damping_number(law.kt, law.gamma_t, m_t, dt) : 0.0;
  return {
      std::move(kind), m_eff, tc, tc / dt, std::max(normal, tangential), tangential > normal ? "tangential" : "normal"};
}
}  // namespace

std::vector<ContactTime> contact_times(const Parameters& params, const ParticleStore& store) {
  const ContactLaws laws = make_contact_laws(params.contact, store);
  const double m = store.mass, R = store.shape.radius(), dt = params.dt;
  // the tangential compliance a body adds by spinning under a force at lever arm R
  const double spin = R * R / store.inertia_axial;
  // A particle of a packed bed spins against all its sticking contacts at once: with neighbours
  // spinning the same way, each contact slips by 2 R omega and each dashpot brakes both spins, so
  // one contact's spring-dashpot sees the mass 1 / (2 z R^2 / I_a), z contacts per particle (a
  // sphere pair alone: m/7; here m/(5 z)). Packed beds stop coming to rest just above this mode's
  // limit (docs/stability.md, Strong damping).
  const int z = store.shape.is_rod() ? kPackedRodContacts : kPackedSphereContacts;
  const double packed_mass = 1.0 / (2.0 * z * spin);
  std::vector<ContactTime> times;
  if (!store.shape.is_rod()) {
    times.push_back(contact_time("sphere-sphere", laws.pair, laws.pair.m_eff, 1.0 / (2.0 / m + 2.0 * spin), dt));
    times.push_back(contact_time("sphere-wall", laws.wall, laws.wall.m_eff, 1.0 / (1.0 / m + spin), dt));
    times.push_back(contact_time(kPackedSphereKind, laws.pair, laws.pair.m_eff, packed_mass, dt));
    return times;
  }
  // Rods: a normal force at a tip (lever arm a normal to the axis) also turns the rod, so the mass
  // the spring sees is 1/m* = 1/m + a^2/I_t. A rod lying flat on a wall rests on two cap contacts.
  // Tangentially, the slip across the axis spins the rod about it (R^2/I_a) and, at a tip, also
  // turns it (a^2/I_t).
  const double a = store.shape.half_segment(), turn = a * a / store.inertia_transverse;
  const double m_tip = 1.0 / (1.0 / m + turn);
  const double side_t = 1.0 / m + spin, tip_t = 1.0 / m + spin + turn;
  times.push_back(contact_time("rod side-side", laws.pair, laws.pair.m_eff, 0.5 / side_t, dt));
  times.push_back(contact_time("rod tip-tip", laws.pair, 0.5 * m_tip, 0.5 / tip_t, dt));
  times.push_back(contact_time("rod tip-wall", laws.wall, m_tip, 1.0 / tip_t, dt));
  times.push_back(contact_time("rod flat on wall (two caps)", laws.wall, 0.5 * m, 0.5 / side_t, dt));
  times.push_back(contact_time(kPackedRodKind, laws.pair, laws.pair.m_eff, packed_mass, dt));
  return times;
}

const ContactTime& most_damped(const std::vector<ContactTime>& times) {
  return *std::max_element(times.begin(), times.end(), [](const ContactTime& a, const ContactTime& b) {
    return a.damping_number < b.damping_number;
  });
}

std::vector<ContactTime> check_time_step(const Parameters& params, const ParticleStore& store, double min_steps) {
  auto times = contact_times(params, store);
  const ContactTime* worst = &times.front();
  for (const auto& t : times)
    if (t.steps < worst->steps) worst = &t;
  if (worst->steps < min_steps) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "/time/dem_step: %g s resolves a %s contact (t_c = %.4g s, effective mass %.4g kg, k_n = %g N/m) in "
                  "%.3g steps; at least %g are needed: use a step <= %.3g s or a softer /contact/normal_stiffness",
                  params.dt, worst->kind.c_str(), worst->duration, worst->m_eff, params.contact.normal_stiffness,
                  worst->steps, min_steps, worst->duration / min_steps);
    throw InputError(std::string(text));
  }
  const ContactTime* damped = &most_damped(times);
  if (damped->damping_number > 1.0) {
    const bool tangential = damped->damping_mode == "tangential";
    const bool packed = damped->kind == kPackedSphereKind || damped->kind == kPackedRodKind;
    throw InputError(
        "/contact/restitution: the " + damped->damping_mode + " dashpot of a " + damped->kind + " contact" +
        (packed ? std::string(" (each particle's spin held by ") +
                      std::to_string(damped->kind == kPackedRodKind ? kPackedRodContacts : kPackedSphereContacts) +
                      " sticking contacts, docs/stability.md)"
                : std::string()) +
        " is too strong for the explicit DEM step: damping number omega dt / (2 (sqrt(1 + zeta^2) - zeta)) = " +
        printf_g(damped->damping_number, 3) + " > 1 at /time/dem_step = " + printf_g(params.dt) + " s (restitution " +
        printf_g(params.contact.restitution) +
        (tangential ? ", tangential damping " + printf_g(params.contact.tangential_damping_ratio) + " x the normal"
                    : std::string()) +
        "), so its oscillation grows; raise /contact/restitution" +
        (tangential ? std::string(" or lower /contact/tangential_damping_ratio") : std::string()) +
        ", or use a step <= " + printf_g(params.dt / damped->damping_number, 3) + " s");
  }
  return times;
}

}  // namespace fluidbed::dem
