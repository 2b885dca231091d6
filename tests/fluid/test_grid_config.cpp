// Grid index helpers and reading the /fluid block of a case.
#include <catch2/catch.hpp>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "common/errors.hpp"
#include "fluid/config.hpp"
#include "fluid/grid.hpp"

using namespace fluidbed;
using fluid::Grid;

TEST_CASE("Grid spacing, lattices and cell index folding", "[fluid][grid]") {
  const Grid g({10, 10, 70}, {0.15, 0.15, 1.05});
  CHECK(g.dx() == Approx(0.015).epsilon(1e-15));
  CHECK(g.dz() == Approx(0.015).epsilon(1e-15));
  CHECK(g.cells() == 7000);
  CHECK(g.faces(0) == 11 * 10 * 70);
  CHECK(g.faces(2) == 10 * 10 * 71);
  CHECK(g.cell(3, 4, 5) == 3 + 10 * (4 + 10 * 5));
  CHECK(g.zface(3, 4, 5) == g.cell(3, 4, 5));  // same layout below the top face
  // docs/numerics.md §9: a point on a face belongs to the upper cell, x = Lx to the last cell,
  // points outside fold into the adjacent interior cell.
  CHECK(g.cell_index(0, 0.0) == 0);
  CHECK(g.cell_index(0, 0.015) == 1);
  CHECK(g.cell_index(0, 0.15) == 9);
  CHECK(g.cell_index(0, 0.2) == 9);
  CHECK(g.cell_index(0, -0.01) == 0);
  CHECK(g.cell_index(2, 1.05) == 69);
  CHECK(g.cell_index(2, std::nan("")) == 0);
  CHECK_THROWS_AS(Grid({10, 0, 70}, {0.15, 0.15, 1.05}), std::invalid_argument);
}

namespace {
// A whole case (an empty column) around the given /fluid block.
nlohmann::json column_with(const nlohmann::json& fluid) {
  nlohmann::json c = nlohmann::json::parse(R"({
    "time": {"end": 1.0},
    "domain": {"size": [0.15, 0.15, 1.05]},
    "particles": {"count": 0, "shape": "sphere", "diameter": 0.005, "density": 1442}
  })");
  c["fluid"] = fluid;
  return c;
}
}  // namespace

TEST_CASE("FluidConfig reads the case keys with their defaults", "[fluid][config]") {
  const auto root = column_with(nlohmann::json::parse(R"(
    {"inlet": {"u_mf": 1.58, "u_over_umf": 2.0, "ramp_time": 0.2},
     "walls": "no_slip", "convection": "minmod",
     "void_fraction": {"minimum": 0.35, "time_derivative": "solids_continuity"},
     "pressure": {"tolerance": 1e-9, "max_iterations": 50}, "max_cfl": 0.4}
  )"));
  const auto c = fluid::FluidConfig::from_case(case_from_json(root));
  CHECK(c.cells == std::array<int, 3>{10, 10, 70});
  CHECK(c.density == 1.2);
  CHECK(c.viscosity == 1.568e-5);
  CHECK(c.inlet_superficial_velocity() == Approx(3.16).epsilon(1e-15));
  CHECK(c.inlet_velocity(0.1) == Approx(1.58).epsilon(1e-15));
  CHECK(c.inlet_velocity(0.5) == Approx(3.16).epsilon(1e-15));
  CHECK(c.walls == fluid::Walls::no_slip);
  CHECK(c.convection == fluid::Convection::minmod);
  CHECK(c.eps_min == 0.35);
  CHECK(c.eps_time_derivative == fluid::EpsTimeDerivative::solids_continuity);
  CHECK(c.pressure_tolerance == 1e-9);
  CHECK(c.pressure_max_iterations == 50);
  CHECK(c.max_cfl == 0.4);
}

TEST_CASE("FluidConfig's keys: every bad one reported at once, with where and the choices", "[fluid][config]") {
  const auto root = column_with(nlohmann::json::parse(R"(
    {"cells": [10, 0, 70], "walls": "noslip", "density": -1, "inlet": {"u_over_umf": 2.0}}
  )"));
  try {
    (void)case_from_json(root);
    FAIL("no InputError");
  } catch (const InputError& e) {
    std::string all;
    for (const auto& line : e.lines()) all += line + "\n";
    INFO(all);
    const auto& lines = e.lines();
    REQUIRE(lines.size() == 4);
    auto has = [&](const std::string& start) {
      return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.rfind(start, 0) == 0; });
    };
    CHECK(has("case.json: /fluid/cells/1"));
    CHECK(has("case.json: /fluid/density"));
    CHECK(has("case.json: /fluid/inlet"));
    CHECK(all.find("u_mf") != std::string::npos);
    CHECK(all.find("case.json: /fluid/walls: ") != std::string::npos);
    CHECK(all.find("did you mean 'no_slip'?") != std::string::npos);
    CHECK(all.find("free_slip, no_slip") != std::string::npos);
  }
  CHECK_THROWS_WITH(fluid::FluidConfig::from_case(case_from_json(column_with(nullptr))),
                    Catch::Contains("/fluid: absent or null"));
}

TEST_CASE("the inlet ramp is the two-point schedule, bit for bit", "[fluid][config][inlet]") {
  // The ramp before schedules existed: u0 * clamp(t / ramp_time, 0, 1), u0 without a ramp.
  for (double ramp : {0.1, 0.5, 0.03, 0.0}) {
    fluid::FluidConfig c;
    c.u_mf = 1.58;
    c.u_over_umf = 2.9;
    c.ramp_time = ramp;
    fluid::FluidConfig s = c;
    s.schedule = {{0.0, 0.0}, {ramp, 1.0}};
    const double u0 = c.inlet_superficial_velocity();
    for (int k = 0; k <= 20000; ++k) {
      const double t = k * 1e-4 + (k % 7) * 1.234e-7;
      const double old = ramp > 0.0 ? u0 * std::clamp(t / ramp, 0.0, 1.0) : u0;
      INFO("ramp " << ramp << " t " << t);
      CHECK(c.inlet_velocity(t) == old);
      if (ramp > 0.0) CHECK(s.inlet_velocity(t) == old);  // the explicit two-point schedule too
    }
  }
}

TEST_CASE("inlet schedules: linear between points, constant after the last, a hold, the errors",
          "[fluid][config][inlet]") {
  auto config = [](const nlohmann::json& inlet) {
    nlohmann::json fluid = {{"inlet", {{"u_mf", 1.58}, {"u_over_umf", 2.9}}}};
    fluid["inlet"].update(inlet);
    return fluid::FluidConfig::from_case(case_from_json(column_with(fluid)));
  };
  const double u0 = 1.58 * 2.9;
  SECTION("schedule") {
    const auto c = config({{"schedule", {{0, 0.2}, {0.2, 0.2}, {0.6, 1.0}, {0.8, 0.5}}}});
    REQUIRE(c.schedule.size() == 4);
    CHECK(c.inlet_velocity(0.0) == Approx(0.2 * u0).epsilon(1e-15));
    CHECK(c.inlet_velocity(0.1) == Approx(0.2 * u0).epsilon(1e-15));
    CHECK(c.inlet_velocity(0.4) == Approx(0.6 * u0).epsilon(1e-14));
    CHECK(c.inlet_velocity(0.7) == Approx(0.75 * u0).epsilon(1e-14));
    CHECK(c.inlet_velocity(0.8) == Approx(0.5 * u0).epsilon(1e-15));
    CHECK(c.inlet_velocity(5.0) == Approx(0.5 * u0).epsilon(1e-15));
    CHECK(c.describe_inlet().find("schedule (s, U/U0): 0 0.2, 0.2 0.2, 0.6 1, 0.8 0.5;") == 0);
    // one point: constant
    CHECK(config({{"schedule", {{0, 0.5}}}}).inlet_velocity(0.3) == Approx(0.5 * u0).epsilon(1e-15));
  }
  SECTION("a sweep over u_over_umf scales the schedule") {
    nlohmann::json fluid = {{"inlet", {{"u_mf", 1.58}, {"u_over_umf", 2.0}, {"schedule", {{0, 0}, {1, 1}}}}}};
    const auto c = fluid::FluidConfig::from_case(case_from_json(column_with(fluid)));
    CHECK(c.inlet_velocity(0.5) == Approx(0.5 * 3.16).epsilon(1e-15));
    CHECK(c.inlet_velocity(2.0) == Approx(3.16).epsilon(1e-15));
  }
  SECTION("a hold on the way up keeps the ramp's rate") {
    // ramp 0.1 s to 2.9 u_mf, a hold at 1.0 u_mf for 0.3 s: 1.0 u_mf at 0.1/2.9 s, until 0.3 s later,
    // then on at the same rate to U0 at 0.4 s
    const auto c = config({{"ramp_time", 0.1}, {"hold", {{"u_over_umf", 1.0}, {"duration", 0.3}}}});
    REQUIRE(c.schedule.size() == 4);
    CHECK(c.schedule[1].time == Approx(0.1 / 2.9).epsilon(1e-15));
    CHECK(c.inlet_velocity(0.5 * 0.1 / 2.9) == Approx(0.5 * 1.58).epsilon(1e-14));
    CHECK(c.inlet_velocity(0.2) == Approx(1.58).epsilon(1e-14));
    CHECK(c.inlet_velocity(0.4) == Approx(u0).epsilon(1e-15));
    CHECK(c.inlet_velocity(0.4 - 0.05) == Approx(u0 - 0.5 * u0).epsilon(1e-12));  // rate u0 / 0.1 s
    // no ramp: a step to the hold, then a step to U0
    const auto step = config({{"ramp_time", 0.0}, {"hold", {{"u_over_umf", 1.0}, {"duration", 0.3}}}});
    CHECK(step.inlet_velocity(1e-4) == Approx(1.58).epsilon(1e-14));
    CHECK(step.inlet_velocity(0.2999) == Approx(1.58).epsilon(1e-14));
    CHECK(step.inlet_velocity(0.3) == Approx(u0).epsilon(1e-15));
    // a hold at or above the target does nothing
    CHECK(config({{"hold", {{"u_over_umf", 3.0}, {"duration", 0.3}}}}).schedule.empty());
  }
  SECTION("bad schedules: one line each, naming the point") {
    const auto root = column_with(
        {{"inlet", {{"u_mf", 1.58}, {"u_over_umf", 2.9}, {"schedule", {{0.1, 0}, {0.05, 1}, {0.2, -1}, {0.3}}}}}});
    try {
      (void)case_from_json(root);
      FAIL("no InputError");
    } catch (const InputError& e) {
      std::string all;
      for (const auto& line : e.lines()) all += line + "\n";
      INFO(all);
      REQUIRE(e.lines().size() == 4);
      CHECK(all.find("case.json: /fluid/inlet/schedule/0: the schedule starts at 0.1 s; its first time must be 0 s") !=
            std::string::npos);
      CHECK(all.find("case.json: /fluid/inlet/schedule/1: time 0.05 s does not follow 0.1 s; times must increase "
                     "strictly") != std::string::npos);
      CHECK(all.find("case.json: /fluid/inlet/schedule/2: fraction -1 of U0 is negative; must be >= 0") !=
            std::string::npos);
      CHECK(all.find("case.json: /fluid/inlet/schedule/3: expected 2 values, got 1") != std::string::npos);
    }
    CHECK_THROWS_WITH(case_from_json(column_with(
                          {{"inlet", {{"u_mf", 1.58}, {"u_over_umf", 2.9}, {"schedule", nlohmann::json::array()}}}})),
                      Catch::Contains("/fluid/inlet/schedule: expected at least 1 values, got 0"));
    CHECK_THROWS_WITH(case_from_json(column_with(
                          {{"inlet", {{"u_mf", 1.58}, {"u_over_umf", 2.9}, {"hold", {{"u_over_umf", 1.0}}}}}})),
                      Catch::Contains("/fluid/inlet/hold: missing required key 'duration'"));
  }
}
