// Particle-state files: exact round trips for spheres and rods, validation of what is read, and
// atomic replacement (a writer killed at a random moment leaves the old file readable).
#include <catch2/catch.hpp>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <random>
#include <thread>

#include "common/errors.hpp"
#include "scratch.hpp"
#include "io/state_file.hpp"

using namespace fluidbed;
using fluidbed::test::scratch;
namespace fs = std::filesystem;

namespace {

ParticleStore make_store(ShapeKind kind, std::size_t n, unsigned seed) {
  ParticleStore s;
  s.shape.kind = kind;
  s.shape.diameter = kind == ShapeKind::sphere ? 5.3e-3 : 3e-3;
  s.shape.length = kind == ShapeKind::sphere ? 5.3e-3 : 12e-3;
  s.density = 2500.0;
  s.mass = 1.1e-4;
  s.volume = 4.4e-8;
  s.inertia_axial = 1.0e-10;
  s.inertia_transverse = 2.0e-10;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&] { return Vec3{u(rng), u(rng), u(rng)}; };
  for (std::size_t i = 0; i < n; ++i) {
    s.id.push_back(static_cast<std::int64_t>(3 * n - 2 * i));  // not sorted: order must be kept
    s.colour.push_back(static_cast<std::uint8_t>(i % 2));
    s.position.push_back(vec());
    s.velocity.push_back(vec());
    s.omega.push_back(vec());
    s.force.push_back(vec());
    s.torque.push_back(vec());
    if (kind == ShapeKind::spherocylinder) {
      Vec3 a = vec();
      s.axis.push_back(a / norm(a));
      s.angular_momentum.push_back(vec());
    }
  }
  return s;
}

void check_equal(const ParticleStore& a, const ParticleStore& b) {
  CHECK(a.shape.kind == b.shape.kind);
  CHECK(a.shape.diameter == b.shape.diameter);
  CHECK(a.shape.length == b.shape.length);
  CHECK(a.density == b.density);
  CHECK(a.mass == b.mass);
  CHECK(a.volume == b.volume);
  CHECK(a.inertia_axial == b.inertia_axial);
  CHECK(a.inertia_transverse == b.inertia_transverse);
  CHECK(a.id == b.id);
  CHECK(a.colour == b.colour);
  CHECK(a.position == b.position);
  CHECK(a.velocity == b.velocity);
  CHECK(a.omega == b.omega);
  CHECK(a.axis == b.axis);
  CHECK(a.angular_momentum == b.angular_momentum);
  CHECK(a.force == b.force);
  CHECK(a.torque == b.torque);
  CHECK(a.drag_beta == b.drag_beta);
  CHECK(a.fluid_velocity == b.fluid_velocity);
  CHECK(a.hydro_force == b.hydro_force);
  CHECK(a.hydro_torque == b.hydro_torque);
}
}  // namespace

TEST_CASE("state file: spheres round trip exactly, with the provenance object") {
  const fs::path path = scratch("spheres.h5");
  const ParticleStore s = make_store(ShapeKind::sphere, 257, 1);
  const nlohmann::json info = {{"seed", 7}, {"solid_fraction", 0.6123456789012345}, {"method", "lattice"}};
  io::write_particle_state(path, s, info);
  CHECK_FALSE(fs::exists(path.string() + ".tmp"));
  const io::ParticleState r = io::read_particle_state(path);
  check_equal(s, r.particles);
  CHECK(r.particles.axis.empty());
  CHECK(r.info == info);
  CHECK(io::read_particle_state_info(path) == info);
  fs::remove(path);
}

TEST_CASE("state file: rods round trip exactly, including hydrodynamic terms") {
  const fs::path path = scratch("rods.h5");
  ParticleStore s = make_store(ShapeKind::spherocylinder, 100, 2);
  s.drag_beta.assign(100, 1.5e-3);
  s.fluid_velocity.assign(100, Vec3{0, 0, 1.6});
  s.hydro_force.assign(100, Vec3{1e-5, 0, 0});
  s.hydro_torque.assign(100, Vec3{0, 1e-9, 0});
  io::write_particle_state(path, s);
  const io::ParticleState r = io::read_particle_state(path);
  check_equal(s, r.particles);
  CHECK(r.info == nlohmann::json::object());
  // The layout h5py users read.
  h5::File f = h5::File::open(path);
  CHECK(f.string_attribute("format") == "fluidbed particle state");
  CHECK(f.open_group("particles").string_attribute("shape") == "spherocylinder");
  CHECK(f.open_dataset("particles/axis").shape() == h5::Dims{100, 3});
  CHECK(f.open_dataset("particles/angular_momentum").units() == "kg m^2/s");
  fs::remove(path);
}

TEST_CASE("state file: minimal files get zero velocities and derived mass") {
  const fs::path path = scratch("minimal.h5");
  {
    h5::File f = h5::File::create(path);
    f.set_attribute("format", io::particle_state_format);
    f.set_attribute("format_version", std::int64_t{1});
    h5::Group g = f.create_group("particles");
    g.set_attribute("shape", "sphere");
    g.set_attribute("diameter", 0.01);
    g.set_attribute("length", 0.01);
    g.set_attribute("density", 1000.0);
    g.write_dataset<std::int64_t>("id", {2}, std::vector<std::int64_t>{0, 1}, "1");
    g.write_dataset<std::uint8_t>("colour", {2}, std::vector<std::uint8_t>{0, 1}, "1");
    g.write_dataset<double>("position", {2, 3}, std::vector<double>{0.1, 0.1, 0.1, 0.2, 0.2, 0.2}, "m");
  }
  const auto r = io::read_particle_state(path).particles;
  CHECK(r.velocity == std::vector<Vec3>(2));
  CHECK(r.omega == std::vector<Vec3>(2));
  CHECK(r.mass == Approx(1000.0 * 3.141592653589793 * 1e-6 / 6.0).epsilon(1e-14));
  CHECK(r.force.empty());
  fs::remove(path);
}

TEST_CASE("state file: invalid content is an InputError naming the file and field") {
  const fs::path path = scratch("bad.h5");
  ParticleStore s = make_store(ShapeKind::sphere, 10, 3);
  SECTION("duplicate id") {
    s.id[3] = s.id[7];
    io::write_particle_state(path, s);
    CHECK_THROWS_WITH(io::read_particle_state(path), Catch::Contains("bad.h5:/particles/id: duplicate particle id"));
  }
  SECTION("colour other than 0 or 1") {
    s.colour[2] = 2;
    io::write_particle_state(path, s);
    CHECK_THROWS_WITH(io::read_particle_state(path), Catch::Contains("has colour 2; valid: 0, 1"));
  }
  SECTION("non-finite position") {
    s.position[4].y = std::nan("");
    io::write_particle_state(path, s);
    CHECK_THROWS_WITH(io::read_particle_state(path),
                      Catch::Contains("/particles/position: not finite for particle id"));
  }
  SECTION("not a particle-state file") {
    h5::write_atomically(path, [](h5::File& f) { f.create_group("particles"); });
    CHECK_THROWS_WITH(io::read_particle_state(path), Catch::Contains("not a fluidbed particle-state file"));
  }
  SECTION("missing file") { CHECK_THROWS_AS(io::read_particle_state(scratch("missing.h5")), InputError); }
  fs::remove(path);
}

// A child rewrites the same state file over and over, alternating between two versions; the parent
// kills it at random moments. Whatever is on disk must be one complete version, and the final
// temporary (if any) must never be mistaken for the file.
TEST_CASE("state file: a writer killed at a random moment leaves the old file intact") {
  const fs::path path = scratch("atomic_state.h5");
  const ParticleStore a = make_store(ShapeKind::sphere, 20000, 4);
  const ParticleStore b = make_store(ShapeKind::sphere, 20000, 5);
  io::write_particle_state(path, a, {{"version", "a"}});
  std::mt19937 rng(99);
  for (int trial = 0; trial < 5; ++trial) {
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
      try {
        for (int k = 0;; ++k) io::write_particle_state(path, k % 2 ? a : b, {{"version", k % 2 ? "a" : "b"}});
      } catch (...) {
        ::_exit(2);
      }
    }
    std::this_thread::sleep_for(std::chrono::microseconds(std::uniform_int_distribution<int>(1000, 80000)(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    CHECK(WIFSIGNALED(status));
    const io::ParticleState r = io::read_particle_state(path);
    const std::string version = r.info.at("version");
    INFO("trial " << trial << ": version on disk " << version);
    REQUIRE((version == "a" || version == "b"));
    check_equal(version == "a" ? a : b, r.particles);
  }
  fs::remove(path);
  fs::remove(path.string() + ".tmp");
}
