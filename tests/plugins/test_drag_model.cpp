// Drag x voidage composition as the host does it, checked against the test plugin's formulas by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>

#include "registry/drag_model.hpp"

using namespace fluidbed;

namespace {

const ModelRegistry& test_registry() {
  static ModelRegistry r;
  static bool loaded = false;
  if (!loaded) {
    r.load_library(std::string(FLUIDBED_TEST_PLUGIN_DIR) + "/test_good.so");
    loaded = true;
  }
  return r;
}

const fluidbed_shape kRod{FLUIDBED_SHAPE_SPHEROCYLINDER, 0.003, 0.012};

}  // namespace

TEST_CASE("volume-equivalent diameter and incidence angle") {
  CHECK(volume_equivalent_diameter(kRod) == Approx(5.2955e-3).epsilon(1e-4));  // docs/closures.md §0
  const fluidbed_shape sphere{FLUIDBED_SHAPE_SPHERE, 0.0053, 0.0053};
  CHECK(volume_equivalent_diameter(sphere) == 0.0053);
  const double u[3] = {0, 0, 1};
  const double w45[3] = {1, 0, 1}, w135[3] = {1, 0, -1}, w90[3] = {-2, 0, 0}, w0[3] = {0, 0, 0};
  CHECK(incidence_angle_deg(u, w45) == Approx(45.0));
  CHECK(incidence_angle_deg(u, w135) == Approx(45.0));  // folded: u and -u are the same axis
  CHECK(incidence_angle_deg(u, w90) == Approx(90.0));
  CHECK(incidence_angle_deg(u, w0) == 0.0);
}

TEST_CASE("an isolated drag law is multiplied by its voidage model evaluated with the drag's Re") {
  const auto& r = test_registry();
  DragModel drag(r, "test_stokes", {{"scale", 2.0}}, kRod, "case.json: /hydrodynamics/drag");
  REQUIRE(drag.voidage());
  CHECK(drag.voidage()->info().name == "test_power");
  CHECK(drag.describe() == "test_stokes x test_power");
  CHECK(drag.needs() == FLUIDBED_NEEDS_FLUID_FRACTION);
  CHECK(drag.params()["reynolds"] == "superficial");

  const double rho = 1.2, mu = 1.568e-5, dv = volume_equivalent_diameter(kRod);
  std::vector<double> slip{0.3, -0.4, 0.0, 0.0, 0.0, 2.0, 1e-3, 0, 0};
  std::vector<double> eps{0.4, 0.7, 1.0};
  std::vector<double> beta(6, -1.0), re(3);
  fluidbed_batch b{3, rho, mu, slip.data(), 3, nullptr, 0, eps.data(), 1, nullptr, 0};
  drag.evaluate(b, beta.data(), 2, re.data(), 1);
  const double speeds[3] = {0.5, 2.0, 1e-3};
  for (int i = 0; i < 3; ++i) {
    const double re_i = rho * dv * eps[i] * speeds[i] / mu;
    const double beta_isol = 2.0 * 3.0 * std::numbers::pi * mu * dv * eps[i];
    const double f = std::pow(eps[i], -2.0) * (1.0 + 0.01 * re_i);
    CHECK(re[i] == Approx(re_i).epsilon(1e-14));
    CHECK(beta[2 * i] == Approx(beta_isol * f).epsilon(1e-14));
    CHECK(beta[2 * i + 1] == -1.0);  // stride respected
  }
  // Without a Re buffer the composition uses its own scratch and gives the same beta.
  std::vector<double> beta2(3);
  drag.evaluate(b, beta2.data(), 1);
  for (int i = 0; i < 3; ++i) CHECK(beta2[i] == beta[2 * i]);
  CHECK(drag.voidage()->evaluated() == 6);
}

TEST_CASE("the voidage parameter selects the composed model") {
  const auto& r = test_registry();
  DragModel drag(r, "test_stokes", {{"voidage", "test_unity"}, {"reynolds", "interstitial"}}, kRod);
  std::vector<double> slip{0, 0, 1}, eps{0.5}, beta(1);
  fluidbed_batch b{1, 1.2, 1.568e-5, slip.data(), 3, nullptr, 0, eps.data(), 1, nullptr, 0};
  drag.evaluate(b, beta.data(), 1);
  CHECK(beta[0] == Approx(3.0 * std::numbers::pi * 1.568e-5 * volume_equivalent_diameter(kRod)).epsilon(1e-14));
}

TEST_CASE("a drag model without a voidage need is used as it is") {
  const auto& r = test_registry();
  const fluidbed_shape sphere{FLUIDBED_SHAPE_SPHERE, 0.005, 0.005};
  DragModel drag(r, "test_sphere_only", nullptr, sphere);
  CHECK(drag.voidage() == nullptr);
  CHECK(drag.describe() == "test_sphere_only");
}

TEST_CASE("DragModel reports every parameter problem at once") {
  const auto& r = test_registry();
  try {
    DragModel drag(r, "test_stokes", {{"scale", -1}, {"voidage", "nope"}}, kRod, "c.json: /hydrodynamics/drag");
    FAIL("no error");
  } catch (const InputError& e) {
    REQUIRE(e.lines().size() == 2);
    CHECK(e.lines()[0] == "c.json: /hydrodynamics/drag/params/scale: -1 is outside the allowed range [0, 100]");
    CHECK(e.lines()[1] ==
          "c.json: /hydrodynamics/drag/params/voidage: unknown voidage model 'nope'; valid: test_power, test_unity");
  }
  CHECK_THROWS_WITH(
      DragModel(r, "stokes", nullptr, kRod, "c.json: /hydrodynamics/drag"),
      "c.json: /hydrodynamics/drag/model: unknown drag model 'stokes'; valid: test_sphere_only, test_stokes");
}

TEST_CASE("Hydrodynamics builds the models of a case block and unites their needs") {
  const auto& r = test_registry();
  const nlohmann::json block = {{"drag", {{"model", "test_stokes"}}},
                                {"lift", {{"model", "test_lift"}, {"params", {{"coefficient", 2.0}}}}},
                                {"torque", nullptr}};
  Hydrodynamics h = Hydrodynamics::from_json(r, block, kRod);
  REQUIRE(h.drag);
  REQUIRE(h.lift);
  CHECK_FALSE(h.torque);
  CHECK(h.needs() == (FLUIDBED_NEEDS_FLUID_FRACTION | FLUIDBED_NEEDS_AXIS));
  CHECK(Hydrodynamics::from_json(r, nullptr, kRod).empty());
  CHECK_THROWS_WITH(
      Hydrodynamics::from_json(r, {{"lift", {{"model", "test_lift"}, {"params", {{"coeficient", 1}}}}}}, kRod),
      "/hydrodynamics/lift/params/coeficient: unknown parameter 'coeficient' of lift model 'test_lift' (did you mean "
      "'coefficient'?); valid: coefficient");
}
