// Verification of the closures/ functions (double instantiation, the reference path) against the
// independent tables of tools/closure_reference.py, row by row, with each file's stored tolerance.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <string>

#include "closure_kernels.hpp"
#include "reference_data.hpp"

namespace cl = fluidbed::closures;
using fluidbed::test::close;
using fluidbed::test::close_vector;
using nlohmann::json;

namespace {

cl::ParticleState<double> state_of(const json& row) {
  cl::ParticleState<double> p{};
  const json& w = row.at("slip");
  p.slip = {w[0].get<double>(), w[1].get<double>(), w[2].get<double>()};
  p.axis = {1.0, 0.0, 0.0};
  if (!row.at("axis").is_null()) {
    const json& u = row.at("axis");
    p.axis = {u[0].get<double>(), u[1].get<double>(), u[2].get<double>()};
  }
  p.fluid_fraction = row.at("fluid_fraction").get<double>();
  return p;
}

struct Checker {
  const fluidbed::test::ReferenceTable& table;
  std::size_t index = 0;
  void scalar(const char* what, double actual, const json& expected) const {
    INFO(table.path.filename().string() << " row " << index << " " << what << ": actual " << actual << " expected "
                                        << expected.dump());
    CHECK(close(actual, expected.get<double>(), table.rtol, table.atol));
  }
  void vector(const char* what, const cl::Vec3T<double>& v, const json& expected) const {
    const double a[3] = {v.x, v.y, v.z};
    INFO(table.path.filename().string() << " row " << index << " " << what << ": actual "
                                        << fluidbed::test::vector_string(a) << " expected " << expected.dump());
    CHECK(close_vector(a, expected, table.rtol, table.atol));
  }
  void flag(bool actual, const json& expected) const {
    if (expected.is_null()) return;  // within 1e-9 of a range bound: round-off decides
    INFO(table.path.filename().string() << " row " << index << " outside_validity");
    CHECK(actual == expected.get<bool>());
  }
};

void check_row(const fluidbed::test::ReferenceTable& table, const json& row, const Checker& c) {
  const json& e = row.at("expected");
  if (table.family == "voidage") {
    const double re = row.at("re").get<double>(), eps = row.at("fluid_fraction").get<double>();
    const auto r = fluidbed::test::voidage_kernel(table.model, re, eps);
    if (table.model == "di_felice") c.scalar("chi", cl::di_felice_chi(re), e.at("chi"));
    c.scalar("factor", r.factor, e.at("factor"));
    c.flag(r.outside, e.at("outside_validity"));
    return;
  }
  const cl::ParticleState<double> s = state_of(row);
  const auto r = fluidbed::test::model_kernel(table.family, table.model, row.at("params"),
                                              fluidbed::test::shape_of(row.at("shape")),
                                              {row.at("rho_f").get<double>(), row.at("mu_f").get<double>()}, s);
  c.scalar("re", r.re, e.at("re"));
  if (e.contains("angle_deg"))
    c.scalar("angle_deg", cl::incidence_angle(s.axis, s.slip) * 180.0 / std::numbers::pi, e.at("angle_deg"));
  c.flag(r.outside, e.at("outside_validity"));
  if (table.family == "drag") {
    if (e.contains("beta_isolated")) {
      REQUIRE(r.composed);
      c.scalar("beta_isolated", r.beta_isolated, e.at("beta_isolated"));
      c.scalar("voidage_factor", r.factor, e.at("voidage_factor"));
    }
    c.scalar("beta", r.beta, e.at("beta"));
    c.vector("force", scaled(r.beta, s.slip), e.at("force"));
  } else {
    c.vector(table.family == "lift" ? "force" : "torque", r.vector, e.at(table.family == "lift" ? "force" : "torque"));
  }
}

}  // namespace

TEST_CASE("closures: every reference table, row by row (double path)", "[closures][reference]") {
  const auto files = fluidbed::test::reference_files();
  REQUIRE(files.size() >= 10);
  for (const auto& path : files) {
    const fluidbed::test::ReferenceTable table = fluidbed::test::load_reference_table(path);
    SECTION(path.filename().string()) {
      REQUIRE(table.rows.size() > 100);
      REQUIRE(table.rtol <= 1e-10);
      Checker c{table};
      for (const json& row : table.rows) {
        check_row(table, row, c);
        ++c.index;
      }
    }
  }
}
