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
