// Bed generation (docs/numerics.md §7) and rest: a small settled bed of each shape stays at rest for
// 0.1 s (every speed below 1e-3 m/s) with the paper's contact parameters; halves by height.
// The run continues from the contact histories at the end of settling (a bed file without them
// first re-loads its tangential and rolling springs: that restart transient is recorded too).
#include <catch2/catch.hpp>

#include <algorithm>

#include "dem/bed_generator.hpp"
#include "helpers.hpp"

using namespace fluidbed;
using namespace fluidbed::dem;
using namespace fluidbed::dem::testing;

namespace {

struct SmallBed {
  Parameters params;
  ParticleStore store;
  BedReport report;
  ContactState contacts;
};

SmallBed small_bed(const Shape& shape, std::size_t n, const std::string& method) {
  SmallBed b{Parameters{}, make_store(shape, kDensity, n), {}, {}};
  b.params.domain = Vec3{0.04, 0.04, 0.5};
  b.params.threads = 1;
  BedSpec spec;
  spec.method = method;
  spec.seed = 42;
  b.report = generate_bed(b.params, spec, b.store, &b.contacts);
  return b;
}

void check_rest_and_halves(SmallBed& b, double expected_min_fraction) {
  INFO(b.store.shape.describe() << " " << b.report.to_json().dump());
  CHECK(b.report.settled);
  // sanity bounds of a random packing (narrow box: wall effects): above the loosest, below close packing
  CHECK(b.report.geometry.solid_fraction_bulk > expected_min_fraction);
  CHECK(b.report.geometry.solid_fraction_bulk < 0.66);
  CHECK(b.report.geometry.solid_fraction_mean < b.report.geometry.solid_fraction_bulk);
  // colours: two equal halves, every colour-0 centre at or below every colour-1 centre
  const std::size_t n = b.store.size();
  double top0 = 0.0, bottom1 = 1e9;
  std::size_t zeros = 0;
  for (std::size_t i = 0; i < n; ++i) {
    CHECK(b.store.id[i] == static_cast<std::int64_t>(i));
    if (b.store.colour[i] == 0) {
      ++zeros;
      top0 = std::max(top0, b.store.position[i].z);
    } else {
      bottom1 = std::min(bottom1, b.store.position[i].z);
    }
  }
  CHECK(zeros == n / 2);
  CHECK(top0 <= bottom1);
  // restart without the histories: the springs re-load (recorded only)
  {
    ParticleStore copy = b.store;
    Engine bare(b.params, copy);
    double transient = 0.0;
    for (int k = 0; k < 100; ++k) {
      bare.step(100);
      transient = std::max(transient, bare.max_speed());
    }
    record((b.store.shape.describe() + ": max speed over 0.1 s, restart without histories").c_str(), transient, "m/s");
  }
  // continued from the settled contacts, the bed stays at rest with the paper's contact parameters
  const std::vector<Vec3> start = b.store.position;  // in id order (the engine re-sorts the store)
  Engine engine(b.params, b.store);
  engine.import_state(b.contacts);
  double worst = 0.0;
  for (int k = 0; k < 100; ++k) {
    engine.step(100);
    worst = std::max(worst, engine.max_speed());
  }
  record((b.store.shape.describe() + ": max speed over 0.1 s after settling").c_str(), worst, "limit 1e-3 m/s");
  CHECK(worst < 1e-3);
  double moved = 0.0;
  for (std::size_t i = 0; i < n; ++i) moved = std::max(moved, norm(b.store.position[i] - start[b.store.id[i]]));
  record((b.store.shape.describe() + ": largest displacement over 0.1 s").c_str(), moved, "m");
  CHECK(moved < 1e-4);
  CHECK(engine.statistics().particles_outside == 0);
}

}  // namespace

TEST_CASE("a small settled sphere bed stays at rest", "[dem][bed]") {
  auto b = small_bed(ar1(), 600, "auto");
  CHECK(b.report.method == "lattice");
  check_rest_and_halves(b, 0.40);
}

TEST_CASE("a small settled rod bed stays at rest (random insertion and tilted lattice)", "[dem][bed][rod]") {
  auto b = small_bed(ar4(), 400, "random_batches");
  check_rest_and_halves(b, 0.3);
  auto t = small_bed(ar4(), 300, "auto");
  CHECK(t.report.method == "tilted_lattice");
  check_rest_and_halves(t, 0.3);
}

TEST_CASE("bed generation refuses a region that cannot hold the particles", "[dem][bed]") {
  Parameters p;
  p.domain = Vec3{0.02, 0.02, 0.03};
  ParticleStore s = make_store(ar1(), kDensity, 1000);
  BedSpec spec;
  CHECK_THROWS_WITH(generate_bed(p, spec, s), Catch::Contains("lattice sites"));
  spec.spacing = 5e-3;
  CHECK_THROWS_WITH(generate_bed(p, spec, s), Catch::Contains("must exceed the diameter"));
  spec.spacing = 0.0;
  spec.method = "tilted_lattice";
  CHECK_THROWS_WITH(generate_bed(p, spec, s), Catch::Contains("for rods"));
}
