// Engine behaviour: free rotation of a rod, rest on the floor, guards, NaN detection,
// determinism with 2 threads, bit-identical resume from an exported state, case reading.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>

#include "common/errors.hpp"
#include "dem/contact_kernels.hpp"
#include "dem/segments.hpp"
#include "helpers.hpp"
#include "particles/case_reader.hpp"

using namespace fluidbed;
using namespace fluidbed::dem;
using namespace fluidbed::dem::testing;

namespace {

//! A loose random cloud of n particles in a small box with random velocities: many contacts,
//! rebuilds and pairs across the thread ranges.
ParticleStore agitated_cloud(const Shape& shape, int n, Parameters& p, std::uint64_t seed) {
  ParticleStore s = make_store(shape, kDensity, static_cast<std::size_t>(n));
  p = quiet_parameters();
  p.gravity = Vec3{0, 0, -9.81};
  p.domain = Vec3{0.05, 0.05, 1.0};
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 0.5);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * std::numbers::pi);
  // rods lie horizontal on a lattice of pitch L + 0.5 mm in x, y and d + 1 mm in z: no overlap
  const double pitch = (shape.is_rod() ? shape.length : shape.diameter) + 0.5e-3;
  const double pitch_z = shape.diameter + 1e-3;
  const int per_row = static_cast<int>(p.domain.x / pitch);
  for (int i = 0; i < n; ++i) {
    const int ix = i % per_row, iy = (i / per_row) % per_row, iz = i / (per_row * per_row);
    s.position[i] = Vec3{(ix + 0.5) * pitch, (iy + 0.5) * pitch, (iz + 0.5) * pitch_z + 1e-3};
    s.velocity[i] = Vec3{g(rng), g(rng), g(rng)};
    if (shape.is_rod()) {
      const double phi = angle(rng);
      s.axis[i] = Vec3{std::cos(phi), std::sin(phi), 0.0};
    }
  }
  return s;
}

bool same_bits(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

bool identical(const ParticleStore& a, const ParticleStore& b) {
  return a.id == b.id && same_bits(a.position, b.position) && same_bits(a.velocity, b.velocity) &&
         same_bits(a.omega, b.omega) && same_bits(a.axis, b.axis) &&
         same_bits(a.angular_momentum, b.angular_momentum) && same_bits(a.force, b.force) &&
         same_bits(a.torque, b.torque);
}

}  // namespace

TEST_CASE("a torque-free rod keeps its angular momentum and kinetic energy", "[dem][rotation]") {
  ParticleStore s = make_store(ar4(), kDensity, 1);
  Parameters p = quiet_parameters();
  s.position[0] = Vec3{0.075, 0.075, 0.075};
  s.axis[0] = Vec3{0.0, 0.6, 0.8};
  const Vec3 w0{30.0, -80.0, 200.0};  // not about a principal axis: the axis precesses
  const Vec3 u0 = s.axis[0];
  const double wa = dot(w0, u0);
  s.angular_momentum[0] = s.inertia_transverse * (w0 - wa * u0) + s.inertia_axial * wa * u0;
  const Vec3 L0 = s.angular_momentum[0];
  Engine engine(p, s);
  const double ke0 = engine.kinetic_energy();
  const int steps = 20000;  // 0.2 s, about 4 precession turns
  engine.step(steps);
  const auto& st = engine.store();
  const double dL = norm(st.angular_momentum[0] - L0) / norm(L0);
  const double dke = std::abs(engine.kinetic_energy() - ke0) / ke0;
  // exact motion: the axis turns about L at the rate |L| / I_t
  const Vec3 k = L0 / norm(L0);
  const double phi = norm(L0) / s.inertia_transverse * steps * p.dt;
  const Vec3 u_exact = std::cos(phi) * u0 + std::sin(phi) * cross(k, u0) + (1 - std::cos(phi)) * dot(k, u0) * k;
  record("free rod: relative change of |L| over 2e4 steps", dL, "");
  record("free rod: relative change of kinetic energy", dke, "");
  record("free rod: |axis - exact precession|", norm(st.axis[0] - u_exact), "");
  CHECK(dL == 0.0);
  CHECK(dke < 1e-12);
  CHECK(norm(st.axis[0] - u_exact) < 1e-9);
  CHECK(std::abs(norm(st.axis[0]) - 1.0) < 1e-15);
}

TEST_CASE("a rod lying on the floor comes to rest and stays there", "[dem][rod][rest]") {
  ParticleStore s = make_store(ar4(), kDensity, 1);
  Parameters p = quiet_parameters();
  p.gravity = Vec3{0, 0, -9.81};
  s.position[0] = Vec3{0.075, 0.075, s.shape.radius() + 1e-4};
  s.axis[0] = Vec3{std::cos(0.3), std::sin(0.3), 0.0};
  const Vec3 x0 = s.position[0], u0 = s.axis[0];
  Engine engine(p, s);
  engine.step(20000);  // 0.2 s
  const auto& st = engine.store();
  record("rod on floor after 0.2 s: speed", norm(st.velocity[0]), "m/s");
  record("rod on floor: |omega|", norm(st.omega[0]), "rad/s");
  record("rod on floor: horizontal drift", std::hypot(st.position[0].x - x0.x, st.position[0].y - x0.y), "m");
  CHECK(engine.statistics().wall_contacts == 2);
  CHECK(norm(st.velocity[0]) < 1e-6);
  CHECK(norm(st.omega[0]) < 1e-4);
  CHECK(norm(st.axis[0] - u0) < 1e-9);
  CHECK(std::hypot(st.position[0].x - x0.x, st.position[0].y - x0.y) < 1e-9);
  // static overlap of each cap: m g / (2 k_n)
  CHECK(s.shape.radius() - st.position[0].z == Approx(st.mass * 9.81 / (2 * p.contact.normal_stiffness)).epsilon(1e-3));
}

TEST_CASE("the time-step guard refuses fewer than 10 steps per contact, with the numbers", "[dem][guard]") {
  ParticleStore s = make_store(ar4(), kDensity, 1);
  Parameters p = quiet_parameters(2e-5);
  try {
    Engine engine(p, s);
    FAIL("no InputError");
  } catch (const InputError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("/time/dem_step") != std::string::npos);
    CHECK(m.find("rod tip-tip") != std::string::npos);
    CHECK(m.find("steps") != std::string::npos);
    CHECK(m.find("t_c =") != std::string::npos);
  }
  // the production step passes: 12.6 steps for a rod tip-tip contact, 19.9 sphere-sphere
  p.dt = 1e-5;
  const auto times = check_time_step(p, s);
  for (const auto& t : times) CHECK(t.steps >= 10.0);
  ParticleStore sp = make_store(ar1(), kDensity, 1);
  CHECK(contact_times(p, sp)[0].steps == Approx(19.91).epsilon(1e-3));
  CHECK(contact_times(p, sp)[1].steps == Approx(28.16).epsilon(1e-3));
}

namespace {
//! A sphere resting on the floor at a fixed overlap, sticking, with a small tangential velocity:
//! its tangential spring-dashpot and spin stepped as the engine steps them (velocity Verlet, the
//! force from the half-step velocity, contact_response on the wall law). Returns the largest
//! contact-point slip speed of the last 100 of `steps` steps over the initial one.
double tangential_growth(const Parameters& p, const ParticleStore& s, int steps) {
  const ContactLaw law = make_contact_laws(p.contact, s).wall;
  const double m = s.mass, I = s.inertia_axial, R = s.shape.radius(), h = p.dt;
  const Vec3 n{0, 0, -1};  // particle to wall
  const double delta = 1e-4, v0 = 1e-5;
  double v = v0, w = 0.0, a = 0.0, alpha = 0.0, largest = 0.0;  // x velocity, y spin, their rates
  Vec3 shear{}, roll{};
  for (int k = 0; k < steps; ++k) {
    v += 0.5 * h * a;
    w += 0.5 * h * alpha;
    Vec3 f, torque_roll;
    contact_response<RollingModel::none, true>(law, h, false, n, delta, Vec3{v - R * w, 0, 0}, Vec3{0, w, 0}, shear,
                                               roll, f, torque_roll);
    a = f.x / m;
    alpha = -R * f.x / I;  // torque (-R z) x F
    v += 0.5 * h * a;
    w += 0.5 * h * alpha;
    if (k >= steps - 100) largest = std::max(largest, std::abs(v - R * w));
  }
  return largest / v0;
}

//! A sphere of a packed bed whose spin is held by kPackedSphereContacts sticking contacts, its
//! neighbours spinning the same way (each contact slips by 2 R omega and brakes both spins): one
//! contact's spring-dashpot (pair law) and the spin stepped as the engine steps them. Returns the
//! largest spin of the last 100 of `steps` steps over the initial one.
double packed_spin_growth(const Parameters& p, const ParticleStore& s, int steps) {
  const ContactLaw law = make_contact_laws(p.contact, s).pair;
  const double I = s.inertia_axial, R = s.shape.radius(), h = p.dt;
  const Vec3 n{0, 0, -1};
  const double delta = 1e-4, w0 = 1e-3;
  double w = w0, alpha = 0.0, largest = 0.0;
  Vec3 shear{}, roll{};
  for (int k = 0; k < steps; ++k) {
    w += 0.5 * h * alpha;
    Vec3 f, torque_roll;
    contact_response<RollingModel::none, true>(law, h, false, n, delta, Vec3{2.0 * R * w, 0, 0}, Vec3{}, shear, roll, f,
                                               torque_roll);
    alpha = kPackedSphereContacts * R * f.x / I;  // every contact's force, at lever arm R, brakes the spin
    w += 0.5 * h * alpha;
    if (k >= steps - 100) largest = std::max(largest, std::abs(w));
  }
  return largest / w0;
}

//! The restitution at which contact kind `kind` (index into contact_times) has the damping number
//! `target` (bisection; the number rises as e falls).
double restitution_for(Parameters p, const ParticleStore& s, double target, std::size_t kind) {
  double lo = 1e-12, hi = 0.999;
  for (int k = 0; k < 200; ++k) {
    const double e = std::sqrt(lo * hi);
    p.contact.restitution = p.contact.wall_restitution = e;
    (contact_times(p, s)[kind].damping_number > target ? lo : hi) = e;
  }
  return std::sqrt(lo * hi);
}
}  // namespace

TEST_CASE("the damping guard refuses a dashpot too strong for the explicit step, where it really grows",
          "[dem][guard]") {
  ParticleStore s = make_store(ar1(), kDensity, 1);
  Parameters p = quiet_parameters(5e-5);  // the demo's step and stiffness
  p.contact.normal_stiffness = 2000.0;
  p.contact.wall_friction = 100.0;  // the harness's contact sticks
  // The number by hand: a sphere pair's tangential mass m/7 (spin included), k_t = 2/7 k_n,
  // gamma_t = gamma_n = 2 zeta sqrt(k_n m/2), so zeta_t = 3.5 zeta and omega_t = omega_n.
  {
    const double m = s.mass, zeta = damping_ratio(0.43), kt = 2.0 / 7.0 * 2000.0, mt = m / 7.0;
    const double zeta_t = 2.0 * zeta * std::sqrt(2000.0 * 0.5 * m) / (2.0 * std::sqrt(kt * mt));
    CHECK(zeta_t == Approx(3.5 * zeta).epsilon(1e-12));
    const double expected = std::sqrt(kt / mt) * 5e-5 / (2.0 * (std::sqrt(1.0 + zeta_t * zeta_t) - zeta_t));
    const ContactTime pair = contact_times(p, s)[0];
    CHECK(pair.damping_mode == "tangential");
    CHECK(pair.damping_number == Approx(expected).epsilon(1e-12));
    record("damping number, demo sphere-sphere at e = 0.43", pair.damping_number, "tangential, limit 1");
  }
  // The limit is where the stepped contact turns unstable: below it the slip dies out, above it
  // grows (a step of 1e-4 s, where the sphere-wall number reaches 1.5 as e -> 0).
  for (const double target : {0.9, 1.1}) {
    Parameters q = p;
    q.dt = 1e-4;
    q.contact.restitution = q.contact.wall_restitution = restitution_for(q, s, target, 1);
    REQUIRE(contact_times(q, s)[1].damping_number == Approx(target).epsilon(1e-6));
    REQUIRE(contact_times(q, s)[1].damping_mode == "tangential");
    const double growth = tangential_growth(q, s, 2000);
    INFO("damping number " << target << ", restitution " << q.contact.restitution << ": slip x " << growth);
    if (target < 1.0)
      CHECK(growth < 0.1);
    else
      CHECK(growth > 1e3);
  }
  // The same for a sphere of a packed bed (mass m / (5 z) per contact): its limit is where the
  // stepped spin mode turns unstable.
  for (const double target : {0.9, 1.1}) {
    Parameters q = p;
    q.dt = 1e-4;
    q.contact.friction = 100.0;
    q.contact.restitution = q.contact.wall_restitution = restitution_for(q, s, target, 2);
    REQUIRE(contact_times(q, s)[2].kind == kPackedSphereKind);
    REQUIRE(contact_times(q, s)[2].damping_number == Approx(target).epsilon(1e-6));
    const double growth = packed_spin_growth(q, s, 2000);
    INFO("packed-bed damping number " << target << ", restitution " << q.contact.restitution << ": spin x " << growth);
    if (target < 1.0)
      CHECK(growth < 0.1);
    else
      CHECK(growth > 1e3);
  }
  // The demo's own restitution passes (0.85), e = 0.35 is refused (1.01): its beds stop coming to
  // rest there (docs/stability.md, Strong damping).
  {
    const ContactTime demo = contact_times(p, s)[2];
    record("packed-bed damping number, demo at e = 0.43", demo.damping_number, "tangential, limit 1");
    CHECK(demo.damping_number < 1.0);
    Parameters q = p;
    q.contact.restitution = q.contact.wall_restitution = 0.35;
    try {
      Engine engine(q, s);
      FAIL("no InputError");
    } catch (const InputError& e) {
      const std::string m = e.what();
      INFO(m);
      CHECK(m.find("/contact/restitution") == 0);
      CHECK(m.find("packed-bed sphere-sphere") != std::string::npos);
      CHECK(m.find("sticking contacts") != std::string::npos);
    }
  }
  // Rods (6 contacts): at the study's step restitution 0.2 passes (0.95; the AR-4 stress bed
  // settles in 0.55 s), 0.1 is refused (1.22; that bed never comes to rest).
  {
    const ParticleStore rods = make_store(ar4(), kDensity, 1);
    for (const double e : {0.2, 0.1}) {
      Parameters q = quiet_parameters(1e-5);
      q.contact.restitution = q.contact.wall_restitution = e;
      double packed = 0.0;
      for (const auto& c : contact_times(q, rods))
        if (c.kind == kPackedRodKind) packed = c.damping_number;
      INFO("restitution " << e << ": packed-bed rod damping number " << packed);
      CHECK(packed == Approx(e > 0.15 ? 0.95 : 1.22).margin(0.005));
      if (e > 0.15) {
        CHECK_NOTHROW(check_time_step(q, rods));
      } else {
        CHECK_THROWS_WITH(check_time_step(q, rods), Catch::Contains("packed-bed rod side-side"));
      }
    }
  }
  // The guard: restitution 1e-6 at the demo's step (the stress map's blow-up while settling).
  p.contact.restitution = p.contact.wall_restitution = 1e-6;
  try {
    Engine engine(p, s);
    FAIL("no InputError");
  } catch (const InputError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("/contact/restitution") == 0);
    CHECK(m.find("tangential dashpot") != std::string::npos);
    CHECK(m.find("damping number") != std::string::npos);
    CHECK(m.find("/contact/tangential_damping_ratio") != std::string::npos);
    CHECK(m.find("step <=") != std::string::npos);
  }
  // The study's settings are far from it (k_n 15000 N/m, 1e-5 s, e = 0.43), spheres and rods.
  for (const Shape& shape : {ar1(), ar4()}) {
    const ParticleStore t = make_store(shape, kDensity, 1);
    double worst = 0.0;
    double packed = 0.0;
    for (const auto& c : check_time_step(quiet_parameters(1e-5), t)) {
      double& largest = c.kind == kPackedSphereKind || c.kind == kPackedRodKind ? packed : worst;
      largest = std::max(largest, c.damping_number);
    }
    record(shape.is_rod() ? "largest damping number, AR-4 study" : "largest damping number, AR-1 study", worst,
           "limit 1");
    record(shape.is_rod() ? "packed-bed damping number, AR-4 study" : "packed-bed damping number, AR-1 study", packed,
           "limit 1");
    CHECK(worst < 0.5);
    CHECK(packed < 1.0);
  }
}

TEST_CASE("NaN in the state is reported with the step and the particle id", "[dem][guard]") {
  Parameters p;
  ParticleStore s = agitated_cloud(ar1(), 200, p, 3);
  Engine engine(p, s);
  engine.step(5);
  // poison the particle with id 137 wherever it is now
  for (std::size_t i = 0; i < s.size(); ++i)
    if (s.id[i] == 137) s.velocity[i].y = std::numeric_limits<double>::quiet_NaN();
  try {
    engine.step(3);
    FAIL("no RunError");
  } catch (const RunError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("step 6") != std::string::npos);
    CHECK(m.find("id 137") != std::string::npos);
  }
}

TEST_CASE("coincident particles give a finite force and count as a large overlap", "[dem][guard]") {
  for (const Shape& shape : {ar1(), ar4()}) {
    ParticleStore s = make_store(shape, kDensity, 2);
    Parameters p = quiet_parameters();
    s.position[0] = s.position[1] = Vec3{0.07, 0.07, 0.07};
    if (shape.is_rod()) s.axis[1] = Vec3{0, 1, 0};  // crossing axes at the same centre
    Engine engine(p, s);
    engine.step(1);
    CHECK(isfinite(s.force[0]));
    CHECK(isfinite(s.torque[0]));
    CHECK(norm(s.force[0]) > 0.0);
    CHECK(engine.statistics().large_overlaps >= 1);
  }
}

TEST_CASE("two runs on 2 threads give bit-identical particle data", "[dem][threads]") {
  for (const Shape& shape : {ar1(), ar4()}) {
    Parameters p;
    ParticleStore a = agitated_cloud(shape, shape.is_rod() ? 600 : 1500, p, 11);
    ParticleStore b = a;
    p.threads = 2;
    p.min_particles_per_thread = 100;  // a small case, but really on 2 threads
    Engine ea(p, a), eb(p, b);
    ea.step(1500);
    eb.step(1500);
    INFO(shape.describe());
    CHECK(ea.statistics().rebuilds > 5);
    CHECK(ea.statistics().pair_contacts > 0);
    CHECK(identical(a, b));
    CHECK(ea.statistics().particles_outside == 0);
  }
}

TEST_CASE("a small case runs on fewer threads: 2 asked give the 1-thread bits", "[dem][threads]") {
  Parameters p;
  ParticleStore a = agitated_cloud(ar1(), 320, p, 13);
  ParticleStore b = a, c = a;
  p.threads = 1;
  Engine ea(p, a);
  p.threads = 2;  // the default min_particles_per_thread (1000) leaves one thread for 320 particles
  Engine eb(p, b);
  p.min_particles_per_thread = 100;
  Engine ec(p, c);
  INFO(eb.describe());
  CHECK(eb.describe().find("threads 1 (of 2 asked") != std::string::npos);
  CHECK(ec.describe().find("threads 2") != std::string::npos);
  CHECK(ec.describe().find("asked") == std::string::npos);
  ea.step(500);
  eb.step(500);
  ec.step(500);
  CHECK(ea.statistics().pair_contacts > 0);
  CHECK(identical(a, b));
}

TEST_CASE("a resumed run is bit-identical to the continuous run", "[dem][checkpoint]") {
  for (const Shape& shape : {ar1(), ar4()}) {
    for (int threads : {1, 2}) {
      Parameters p;
      ParticleStore a = agitated_cloud(shape, shape.is_rod() ? 500 : 1200, p, 5);
      p.threads = threads;
      p.min_particles_per_thread = 100;  // really on 2 threads
      Engine ea(p, a);
      ea.step(700);
      ea.force_rebuild();  // at the checkpoint, in the continuous run too
      const ContactState state = ea.export_state();
      ParticleStore b = a;
      permute(b, order_by_id(b));  // a checkpoint file is written in any order
      ea.step(800);

      Engine eb(p, b);
      eb.import_state(state);
      CHECK(eb.step_count() == 700);
      eb.step(800);
      INFO(shape.describe() << " threads " << threads);
      CHECK(state.pairs.size() > 10);
      CHECK(identical(a, b));
    }
  }
}

TEST_CASE("no particle leaves the column", "[dem][walls]") {
  // a dense hail of fast particles onto the floor and into the corners
  for (const Shape& shape : {ar1(), ar4()}) {
    Parameters p;
    ParticleStore s = agitated_cloud(shape, 800, p, 17);
    for (auto& v : s.velocity) v *= 4.0;  // |v| ~ 3.5 m/s
    Engine engine(p, s);
    std::int64_t worst = 0;
    for (int k = 0; k < 4000; ++k) {
      engine.step();
      worst = std::max(worst, engine.statistics().particles_outside);
    }
    CHECK(worst == 0);
    for (const auto& x : s.position) {
      CHECK(x.x > 0.0);
      CHECK(x.x < p.domain.x);
      CHECK(x.y > 0.0);
      CHECK(x.y < p.domain.y);
      CHECK(x.z > 0.0);
    }
  }
}

TEST_CASE("parameters and particles are read from a case, with errors that name the key", "[dem][case]") {
  nlohmann::json c = {{"time", {{"end", 1.0}, {"dem_step", 2e-6}}},
                      {"gravity", {0, 0, -9.81}},
                      {"particles",
                       {{"count", 2},
                        {"shape", "spherocylinder"},
                        {"diameter", 3e-3},
                        {"length", 12e-3},
                        {"density", 1442},
                        {"initial",
                         {{"list",
                           {{{"position", {0.01, 0.01, 0.01}}, {"axis", {0, 0, 2}}},
                            {{"position", {0.05, 0.01, 0.01}}, {"velocity", {1, 0, 0}}}}}}}}},
                      {"contact", {{"rolling_model", "cdt"}, {"wall", {{"friction", 0.2}}}}}};
  const Case loaded = case_from_json(c);
  const Parameters p = Parameters::from_case(loaded);
  CHECK(p.dt == 2e-6);
  CHECK(p.contact.rolling_model == RollingModel::cdt);
  CHECK(p.contact.wall_friction == 0.2);
  CHECK(p.contact.wall_restitution == 0.43);
  CHECK(p.contact.normal_stiffness == 15000.0);
  const ParticleStore s = store_from_case(loaded);
  REQUIRE(s.size() == 2);
  CHECK(s.axis[0] == Vec3{0, 0, 1});
  CHECK(s.velocity[1] == Vec3{1, 0, 0});
  CHECK(s.mass == Approx(1.1212e-4).epsilon(1e-4));
  CHECK(s.inertia_transverse == Approx(1.205e-9).epsilon(1e-3));
  CHECK(s.inertia_axial == Approx(1.216e-10).epsilon(1e-3));

  // The case (its schema) reports every bad key at once, each line naming the file and the key.
  nlohmann::json bad = c;
  bad["contact"]["restitution"] = 1.5;
  bad["contact"]["rolling_model"] = "epsd";
  try {
    (void)case_from_json(bad);
    FAIL("no InputError");
  } catch (const InputError& e) {
    REQUIRE(e.lines().size() == 2);
    CHECK(e.lines()[0].find("case.json: /contact/restitution") == 0);
    CHECK(e.lines()[1].find("did you mean 'epsd2'") != std::string::npos);
  }
  bad = c;
  bad["particles"]["length"] = 2e-3;
  CHECK_THROWS_WITH(case_from_json(bad), Catch::Contains("/particles/length"));
  bad = c;
  bad["particles"]["initial"]["list"][0]["axis"] = {0, 0, 0};
  CHECK_THROWS_WITH(store_from_case(case_from_json(bad)),
                    Catch::Contains("/particles/initial/list/0/axis: must be a non-zero vector"));
}

TEST_CASE("the rolling lever arm R* of a pair is the reduced radius R/2 or R: the EPSD2 limit mu_r R* |F_n|",
          "[dem][rolling]") {
  const ParticleStore s = make_store(ar1(), kDensity, 1);
  Parameters p = quiet_parameters();
  p.contact.rolling_model = RollingModel::epsd2;
  const double R = s.shape.radius();
  // A pair pressed together (delta 1e-4 m) under a steady relative rolling spin: the EPSD2 spring
  // winds up until it slides at its limit; the limit over mu_r |F_n| is R*.
  auto lever_arm = [&](bool radius) {
    p.contact.rolling_arm_radius = radius;
    const ContactLaw law = make_contact_laws(p.contact, s).pair;
    Vec3 shear{}, roll{}, f, torque;
    for (int k = 0; k < 20000; ++k)
      contact_response<RollingModel::epsd2, true>(law, 1e-5, false, Vec3{0, 0, -1}, 1e-4, Vec3{}, Vec3{10, 0, 0}, shear,
                                                  roll, f, torque);
    return norm(torque) / (p.contact.rolling_friction * norm(f));
  };
  CHECK(lever_arm(false) == Approx(0.5 * R).epsilon(1e-12));
  CHECK(lever_arm(true) == Approx(R).epsilon(1e-12));
  CHECK(make_contact_laws(p.contact, s).wall.r_eff == R);  // a wall contact has R either way

  nlohmann::json c = {{"particles", {{"count", 0}, {"shape", "sphere"}, {"diameter", 5.3e-3}, {"density", 1000.0}}},
                      {"time", {{"end", 1.0}, {"dem_step", 1e-5}}},
                      {"contact", {{"rolling_lever_arm", "radius"}}}};
  CHECK(Parameters::from_case(case_from_json(c)).contact.rolling_arm_radius);
  c["contact"]["rolling_lever_arm"] = "R";
  CHECK_THROWS_WITH(Parameters::from_case(case_from_json(c)),
                    Catch::Contains("/contact/rolling_lever_arm") && Catch::Contains("reduced, radius"));
}
