// One source of truth for the case defaults: the schema (core/case/schema.json) fills them, the
// modules read the validated Case only. The modules' structs also have member initialisers (for
// programmatic use: benchmarks, tests); this checks that each equals the schema's default, so the
// two can never drift apart.
#include <catch2/catch.hpp>

#include "case/case.hpp"
#include "coupling/deposition.hpp"
#include "dem/bed_generator.hpp"
#include "dem/parameters.hpp"
#include "fluid/config.hpp"
#include "particles/case_reader.hpp"

using namespace fluidbed;

namespace {
// The smallest case that sets no key which has a default: every value read below is the schema's.
Case minimal_case(const std::string& shape) {
  nlohmann::json c = nlohmann::json::parse(R"({
    "time": {"end": 1.0},
    "particles": {"count": 10, "diameter": 0.003, "density": 1442,
                  "initial": {"generate": {}}},
    "fluid": {"inlet": {"u_mf": 1.7, "u_over_umf": 2.0}}
  })");
  c["particles"]["shape"] = shape;
  if (shape == "spherocylinder") c["particles"]["length"] = 0.012;
  return case_from_json(c, "minimal.json");
}
}  // namespace

TEST_CASE("the DEM parameters' member defaults are the schema's", "[case][defaults]") {
  const dem::Parameters d;
  const dem::Parameters s = dem::Parameters::from_case(minimal_case("sphere"));
  CHECK(s.dt == d.dt);
  CHECK(s.gravity == d.gravity);
  CHECK(s.domain == d.domain);
  CHECK(s.frozen == d.frozen);
  CHECK(s.closed_top == d.closed_top);  // /domain/top "wall"
  CHECK(s.closed_top);
  const auto& dc = d.contact;
  const auto& sc = s.contact;
  CHECK(sc.normal_stiffness == dc.normal_stiffness);
  CHECK(sc.tangential_stiffness_ratio == dc.tangential_stiffness_ratio);
  CHECK(sc.restitution == dc.restitution);
  CHECK(sc.tangential_damping_ratio == dc.tangential_damping_ratio);
  CHECK(sc.friction == dc.friction);
  CHECK(sc.rolling_model == dc.rolling_model);
  CHECK(sc.rolling_friction == dc.rolling_friction);
  CHECK(sc.skin == dc.skin);
  CHECK(sc.limit_normal_force == dc.limit_normal_force);
  CHECK(sc.wall_restitution == dc.wall_restitution);
  CHECK(sc.wall_friction == dc.wall_friction);
  CHECK(sc.wall_rolling_friction == dc.wall_rolling_friction);
}

TEST_CASE("the bed generator's member defaults are the schema's", "[case][defaults]") {
  const dem::BedSpec d;
  const Case c = minimal_case("sphere");
  const dem::BedSpec s = dem::BedSpec::from_case(c);
  CHECK(s.method == d.method);
  CHECK(s.region_min == d.region_min);  // null in the schema: the column
  CHECK(s.region_max == d.region_max);
  CHECK(s.spacing == d.spacing);  // null in the schema: from the particle size
  CHECK(s.jitter == d.jitter);
  CHECK(s.tilt_deg == d.tilt_deg);
  CHECK(s.batch_size == d.batch_size);
  CHECK(s.batch_interval == d.batch_interval);
  CHECK(s.initial_speed == d.initial_speed);
  // The members' -1 means "the contact's friction", which is what the schema fills in.
  CHECK(d.settle_friction < 0.0);
  CHECK(s.settle_friction == c.number("/contact/friction"));
  CHECK(d.settle_rolling_friction < 0.0);
  CHECK(s.settle_rolling_friction == c.number("/contact/rolling_friction"));
  CHECK(s.max_speed == d.max_speed);
  CHECK(s.max_kinetic_energy == d.max_kinetic_energy);
  CHECK(s.max_time == d.max_time);
  CHECK(s.colour_by_height == d.colour_by_height);
  CHECK(s.seed == d.seed);
}

TEST_CASE("the fluid and void-fraction member defaults are the schema's", "[case][defaults]") {
  const fluid::FluidConfig d;
  const Case c = minimal_case("sphere");
  const fluid::FluidConfig s = fluid::FluidConfig::from_case(c);
  CHECK(s.domain == d.domain);
  CHECK(s.cells == d.cells);
  CHECK(s.density == d.density);
  CHECK(s.viscosity == d.viscosity);
  CHECK(s.ramp_time == d.ramp_time);
  CHECK(s.schedule.empty());  // no /fluid/inlet/schedule or hold: the ramp
  CHECK(d.schedule.empty());
  CHECK(s.walls == d.walls);
  CHECK(s.convection == d.convection);
  CHECK(s.eps_min == d.eps_min);
  CHECK(s.eps_time_derivative == d.eps_time_derivative);
  CHECK(s.pressure_tolerance == d.pressure_tolerance);
  CHECK(s.pressure_max_iterations == d.pressure_max_iterations);
  CHECK(s.max_cfl == d.max_cfl);

  const coupling::DepositionConfig dd;
  const Shape sphere = read_particle_block(c).shape;
  const coupling::DepositionConfig sd = coupling::DepositionConfig::from_case(c, sphere);
  CHECK(sd.scheme == dd.scheme);  // "auto" is divided for spheres
  CHECK(sd.eps_min == dd.eps_min);
  CHECK(sd.satellites == dd.satellites);
  CHECK(sd.eps_min == s.eps_min);  // one key, two readers
}

TEST_CASE("the particle block is read from the validated case", "[case][defaults]") {
  const ParticleBlock sphere = read_particle_block(minimal_case("sphere"));
  CHECK(sphere.shape.length == sphere.shape.diameter);  // the schema defaults the length to d
  CHECK_FALSE(sphere.frozen);
  const ParticleBlock rod = read_particle_block(minimal_case("spherocylinder"));
  CHECK(rod.shape.is_rod());
  CHECK(rod.shape.length == 0.012);
  CHECK(rod.count == 10);
}
