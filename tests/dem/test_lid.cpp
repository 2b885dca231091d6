// The lid (/domain/top "wall", Parameters::closed_top): a particle wall at z = Lz with the wall
// contact law. A sphere and a rod thrown up against it bounce back with the wall restitution, as on
// the floor (test_collisions.cpp); the lid's counts and impulse; nothing leaves a closed column; an
// open top lets a particle out as before; the totals continue bit for bit across export/import.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include "helpers.hpp"

using namespace fluidbed;
using namespace fluidbed::dem;
using namespace fluidbed::dem::testing;

namespace {

struct Throw {
  double restitution = 0.0;  //!< -v_z after / v_z before
  Statistics stats;          //!< after the contact
  double z_top = 0.0;        //!< highest centre reached [m]
  double mass = 0.0;
};

//! One particle moving up onto the lid at 1 m/s from the given gap, no gravity.
Throw throw_up(const Shape& shape, const Vec3& axis, double dt, bool closed_top = true, double gap = 1e-5,
               double restitution = 0.43) {
  ParticleStore s = make_store(shape, kDensity, 1);
  Parameters p = quiet_parameters(dt);
  p.closed_top = closed_top;
  p.contact.wall_restitution = restitution;
  const Vec3 u = shape.is_rod() ? axis / norm(axis) : Vec3{1, 0, 0};
  const double extent = shape.radius() + shape.half_segment() * std::abs(u.z);
  s.position[0] = Vec3{0.075, 0.075, p.domain.z - extent - gap};
  s.velocity[0] = Vec3{0.0, 0.0, 1.0};
  if (shape.is_rod()) s.axis[0] = u;
  Engine engine(p, s);
  Throw t;
  t.mass = s.mass;
  // through the contact, or (open top) until the particle is well above Lz
  bool touched = false;
  for (long k = 0; k < 200000; ++k) {
    engine.step();
    t.z_top = std::max(t.z_top, engine.store().position[0].z);
    const bool now = engine.statistics().wall_contacts > 0;
    touched = touched || now;
    if (touched && !now) break;
    if (engine.store().position[0].z > p.domain.z + 0.01) break;
  }
  t.restitution = -engine.store().velocity[0].z / 1.0;
  t.stats = engine.statistics();
  return t;
}

}  // namespace

TEST_CASE("a sphere and a rod thrown up against the lid bounce back with the wall restitution", "[dem][lid]") {
  const double e = 0.43;
  Parameters p = quiet_parameters();
  SECTION("sphere") {
    ParticleStore s = make_store(ar1(), kDensity, 1);
    const double tc = contact_duration(p, s, "sphere-wall");
    record("e sphere-lid, dt = 1e-5 s", throw_up(ar1(), {}, 1e-5).restitution, "28.2 steps/contact");
    for (double gap : {0.25 * tc / 200.0, 0.5 * tc / 200.0, 0.75 * tc / 200.0}) {
      const Throw t = throw_up(ar1(), {}, tc / 200.0, true, gap);
      record("e sphere-lid, 200 steps/contact", t.restitution, "expected 0.43, as on the floor");
      CHECK(t.restitution == Approx(e).epsilon(0.01));
      CHECK(t.stats.lid_contact_starts == 1);
      CHECK(t.stats.lid_contacts == 0);  // over
      // the lid took the momentum change m (1 + e) v [N s]
      CHECK(t.stats.lid_impulse == Approx(t.mass * (1.0 + t.restitution)).epsilon(0.01));
      CHECK(t.stats.lid_peak_force > 0.0);
      CHECK(t.z_top + ar1().radius() < p.domain.z + 0.1 * ar1().radius());  // a shallow overlap only
    }
    // without damping the bounce is elastic
    CHECK(throw_up(ar1(), {}, tc / 200.0, true, 1e-5, 1.0).restitution == Approx(1.0).epsilon(1e-3));
  }
  SECTION("rod end-on (no lever arm)") {
    ParticleStore s = make_store(ar4(), kDensity, 1), sp = make_store(ar1(), kDensity, 1);
    const double tw_end = contact_duration(p, sp, "sphere-wall") * std::sqrt(s.mass / sp.mass);
    const Throw t = throw_up(ar4(), {0, 0, 1}, tw_end / 200.0);
    record("e rod end-on lid, 200 steps/contact", t.restitution, "expected 0.43");
    CHECK(t.restitution == Approx(e).epsilon(0.01));
    CHECK(t.stats.lid_contact_starts == 1);
  }
  SECTION("rod flat (two caps)") {
    ParticleStore s = make_store(ar4(), kDensity, 1);
    const double tc = contact_duration(p, s, "rod flat on wall (two caps)");
    const Throw t = throw_up(ar4(), {1, 0, 0}, tc / 400.0);
    // two caps: stiffness 2k, damping 2 gamma_w on mass m (test_collisions.cpp): e' = 0.2896
    record("e rod flat against the lid, 400 steps/contact", t.restitution, "two-spring analytic 0.2896");
    CHECK(t.restitution == Approx(0.2896).epsilon(0.01));
    CHECK(t.stats.lid_contact_starts == 2);  // per cap
    CHECK(t.stats.lid_impulse == Approx(t.mass * (1.0 + t.restitution)).epsilon(0.01));
  }
}

TEST_CASE("an open top lets the particle out and counts it, the lid statistics stay zero", "[dem][lid]") {
  for (const Shape& shape : {ar1(), ar4()}) {
    const Throw t = throw_up(shape, {0, 0, 1}, 1e-5, false);
    CHECK(t.z_top > quiet_parameters().domain.z + 0.009);
    CHECK(t.restitution == -1.0);  // still flying up at 1 m/s
    CHECK(t.stats.particles_outside == 1);
    CHECK(t.stats.lid_contact_starts == 0);
    CHECK(t.stats.lid_impulse == 0.0);
  }
}

TEST_CASE("nothing leaves a closed column, and the lid totals resume bit for bit", "[dem][lid][walls]") {
  // a hail of fast particles thrown up against the lid of a short column, on 1 and 2 threads
  for (const Shape& shape : {ar1(), ar4()}) {
    for (int threads : {1, 2}) {
      const int n = shape.is_rod() ? 160 : 400;  // 10 and 7 layers, up to 0.04 m
      Parameters p = quiet_parameters();
      p.domain = Vec3{0.05, 0.05, 0.06};
      p.gravity = Vec3{0, 0, -9.81};
      p.threads = threads;
      p.min_particles_per_thread = 50;  // really on 2 threads
      ParticleStore a = make_store(shape, kDensity, static_cast<std::size_t>(n));
      std::mt19937_64 rng(11);
      std::normal_distribution<double> g(0.0, 1.0);
      const double pitch = (shape.is_rod() ? shape.length : shape.diameter) + 0.5e-3, pitch_z = shape.diameter + 1e-3;
      const int per_row = static_cast<int>(p.domain.x / pitch);
      for (int i = 0; i < n; ++i) {
        const int ix = i % per_row, iy = (i / per_row) % per_row, iz = i / (per_row * per_row);
        a.position[i] = Vec3{(ix + 0.5) * pitch, (iy + 0.5) * pitch, (iz + 0.5) * pitch_z + 1e-3};
        a.velocity[i] = Vec3{g(rng), g(rng), 3.0 + std::abs(g(rng))};                     // up, 3-5 m/s
        if (shape.is_rod()) a.axis[i] = Vec3{std::cos(0.7 * i), std::sin(0.7 * i), 0.0};  // horizontal: no overlap
      }
      Engine ea(p, a);
      std::int64_t worst = 0;
      for (int k = 0; k < 1500; ++k) {
        ea.step();
        worst = std::max(worst, ea.statistics().particles_outside);
      }
      INFO(shape.describe() << " threads " << threads);
      CHECK(worst == 0);
      CHECK(ea.statistics().lid_contact_starts > n / 4);
      CHECK(ea.statistics().lid_impulse > 0.0);
      ea.force_rebuild();
      const ContactState state = ea.export_state();
      CHECK(state.lid.present);
      CHECK(state.lid.contact_starts == ea.statistics().lid_contact_starts);
      ParticleStore b = a;
      permute(b, order_by_id(b));
      Engine eb(p, b);
      eb.import_state(state);
      for (int k = 0; k < 1500; ++k) {
        ea.step();
        eb.step();
        worst = std::max(worst, ea.statistics().particles_outside);
      }
      CHECK(worst == 0);
      CHECK(ea.statistics().lid_contact_starts == eb.statistics().lid_contact_starts);
      CHECK(ea.statistics().lid_impulse == eb.statistics().lid_impulse);
      CHECK(ea.statistics().lid_peak_force == eb.statistics().lid_peak_force);
      CHECK(ea.statistics().lid_contacts == eb.statistics().lid_contacts);
      const double R = shape.radius(), half = shape.half_segment();
      for (std::size_t i = 0; i < a.size(); ++i) {
        const double top = a.position[i].z + R + half * std::abs(a.axis.empty() ? 0.0 : a.axis[i].z);
        CHECK(top < p.domain.z + 0.5 * R);  // below the lid, up to a contact's overlap
      }
    }
  }
}
