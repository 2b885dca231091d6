// The registry's lookups, schema-driven parameter resolution, instance creation and evaluation errors.
#include <catch2/catch.hpp>

#include "registry/registry.hpp"

using namespace fluidbed;

namespace {

std::string lib(const std::string& name) { return std::string(FLUIDBED_TEST_PLUGIN_DIR) + "/" + name + ".so"; }

const ModelRegistry& test_registry() {
  static ModelRegistry r;
  static bool loaded = false;
  if (!loaded) {
    r.load_library(lib("test_good"));
    r.load_library(lib("test_throwing"));
    loaded = true;
  }
  return r;
}

std::vector<std::string> resolve_errors(const std::string& model, const nlohmann::json& params,
                                        nlohmann::json* out = nullptr) {
  const auto& r = test_registry();
  ErrorList errors;
  auto resolved =
      r.resolve_params(r.require(Family::drag, model, "t"), params, "case.json: /hydrodynamics/drag/params", errors);
  if (out) *out = resolved;
  return errors.lines();
}

const fluidbed_shape kSphere{FLUIDBED_SHAPE_SPHERE, 0.002, 0.002};
const fluidbed_shape kRod{FLUIDBED_SHAPE_SPHEROCYLINDER, 0.003, 0.012};

}  // namespace

TEST_CASE("family names round-trip") {
  for (const auto& name : family_names()) CHECK(to_string(*family_from_string(name)) == name);
  CHECK_FALSE(family_from_string("Drag"));
}

TEST_CASE("an unknown model name lists the valid ones, with a did-you-mean") {
  const auto& r = test_registry();
  try {
    r.require(Family::drag, "test_stoke", "case.json: /hydrodynamics/drag/model");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) ==
          "case.json: /hydrodynamics/drag/model: unknown drag model 'test_stoke' (did you mean 'test_stokes'?); "
          "valid: test_sphere_only, test_stokes, test_throw_create, test_throw_int");
  }
  try {
    r.require(Family::torque, "zzz", "x");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "x: unknown torque model 'zzz'; valid: test_torque");
  }
}

TEST_CASE("resolve_params fills defaults and keeps given values") {
  nlohmann::json out;
  CHECK(resolve_errors("test_stokes", nullptr, &out).empty());
  CHECK(out == nlohmann::json{{"voidage", "test_power"},
                              {"reynolds", "superficial"},
                              {"scale", 1.0},
                              {"repeat", 1},
                              {"verbose", false},
                              {"coefficients", nlohmann::json::object()}});
  CHECK(resolve_errors("test_stokes", {{"scale", 2}, {"repeat", 3.0}, {"voidage", "test_unity"}}, &out).empty());
  CHECK(out["scale"] == 2.0);
  CHECK(out["repeat"].is_number_integer());
  CHECK(out["repeat"] == 3);
  CHECK(out["voidage"] == "test_unity");
  CHECK(resolve_errors("test_sphere_only", nlohmann::json::object(), &out).empty());
  CHECK(out == nlohmann::json::object());
}

TEST_CASE("resolve_params reports every problem at once with its JSON pointer") {
  const auto lines = resolve_errors("test_stokes", {{"reynold", "superficial"},
                                                    {"scale", 200},
                                                    {"repeat", 1.5},
                                                    {"verbose", "yes"},
                                                    {"voidage", "test_powr"},
                                                    {"coefficients", 3}});
  const std::string at = "case.json: /hydrodynamics/drag/params/";
  REQUIRE(lines.size() == 6);
  // nlohmann::json objects iterate in key order.
  CHECK(lines[0] == at + "coefficients: expected an object, got number 3");
  CHECK(lines[1] == at + "repeat: expected an integer, got number 1.5");
  CHECK(lines[2] == at + "reynold: unknown parameter 'reynold' of drag model 'test_stokes' (did you mean 'reynolds'?); "
                         "valid: voidage, reynolds, scale, repeat, verbose, coefficients");
  CHECK(lines[3] == at + "scale: 200 is outside the allowed range [0, 100]");
  CHECK(lines[4] == at + "verbose: expected true or false, got string \"yes\"");
  CHECK(lines[5] ==
        at + "voidage: unknown voidage model 'test_powr' (did you mean 'test_power'?); valid: test_power, test_unity");
}

TEST_CASE("invalid choices and non-object params") {
  const auto lines = resolve_errors("test_stokes", {{"reynolds", "superficia"}});
  REQUIRE(lines.size() == 1);
  CHECK(lines[0] ==
        "case.json: /hydrodynamics/drag/params/reynolds: 'superficia' is not a valid choice (did you mean "
        "'superficial'?); valid: superficial, interstitial");
  const auto not_object = resolve_errors("test_stokes", nlohmann::json::array({1}));
  REQUIRE(not_object.size() == 1);
  CHECK(not_object[0] ==
        "case.json: /hydrodynamics/drag/params: expected an object of parameters of drag model 'test_stokes', got an "
        "array");
  const auto none = resolve_errors("test_sphere_only", {{"x", 1}});
  REQUIRE(none.size() == 1);
  CHECK(none[0] ==
        "case.json: /hydrodynamics/drag/params/x: unknown parameter 'x' of drag model 'test_sphere_only'; "
        "valid: none (the model has no parameters)");
}

TEST_CASE("a locator places each key where it was set") {
  const auto& r = test_registry();
  ErrorList errors;
  r.resolve_params(
      r.require(Family::drag, "test_stokes", "t"), {{"scale", -1}},
      [](const std::string& key) { return "base.json: /p/" + key; }, errors);
  REQUIRE(errors.size() == 1);
  CHECK(errors.lines()[0] == "base.json: /p/scale: -1 is outside the allowed range [0, 100]");
}

TEST_CASE("describe lists the registered voidage models as the choices of 'voidage'") {
  const auto& r = test_registry();
  const auto j = r.describe(r.require(Family::drag, "test_stokes", "t"));
  CHECK(j["family"] == "drag");
  CHECK(j["name"] == "test_stokes");
  CHECK(j["origin"] == lib("test_good"));
  CHECK(j["needs"] == nlohmann::json::array({"fluid_fraction", "voidage_model"}));
  REQUIRE(j["parameters"].size() == 6);
  CHECK(j["parameters"][0]["name"] == "voidage");
  CHECK(j["parameters"][0]["choices"] == nlohmann::json::array({"test_power", "test_unity"}));
  CHECK(j["parameters"][2]["minimum"] == 0.0);
  CHECK(j["parameters"][2]["maximum"] == 100.0);
  const auto k = r.describe(r.require(Family::voidage, "test_power", "t"));
  CHECK(k["parameters"][1]["maximum"].is_null());  // open bound
}

TEST_CASE("create: a throwing constructor and a refused shape are InputErrors with the plugin's message") {
  const auto& r = test_registry();
  try {
    r.create(r.require(Family::drag, "test_throw_create", "t"), nlohmann::json::object(), kSphere,
             "case.json: /hydrodynamics/drag");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) ==
          "case.json: /hydrodynamics/drag: drag model 'test_throw_create' refused: cannot build: deliberately broken");
  }
  try {
    r.create(r.require(Family::drag, "test_throw_int", "t"), nlohmann::json::object(), kSphere);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) ==
          "drag model 'test_throw_int' refused: unknown exception (not derived from std::exception)");
  }
  try {
    r.create(r.require(Family::drag, "test_sphere_only", "t"), nlohmann::json::object(), kRod, "x");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) ==
          "x: drag model 'test_sphere_only' refused: handles spheres only, got a spherocylinder");
  }
  // The plugin's own check of an object parameter's inner keys.
  ErrorList errors;
  const ModelInfo& stokes = r.require(Family::drag, "test_stokes", "t");
  const auto p = r.resolve_params(stokes, {{"coefficients", {{"b", 1}}}}, "t", errors);
  REQUIRE(errors.empty());
  CHECK_THROWS_WITH(r.create(stokes, p, kSphere),
                    "drag model 'test_stokes' refused: coefficients: unknown key 'b'; valid: a");
}

TEST_CASE("a throwing evaluate is a RunError naming the model and its file") {
  const auto& r = test_registry();
  auto m = r.create(r.require(Family::lift, "test_throw_evaluate", "t"), nlohmann::json::object(), kRod);
  std::vector<double> slip(9, 1.0), axis(9, 0.0), out(9);
  fluidbed_batch b{3, 1.2, 1.8e-5, slip.data(), 3, axis.data(), 3, nullptr, 0, nullptr, 0};
  fluidbed_result res{out.data(), 3, nullptr, 0, 0};
  try {
    m->evaluate(b, res);
    FAIL("no error");
  } catch (const RunError& e) {
    CHECK(std::string(e.what()) ==
          "lift model 'test_throw_evaluate' (" + lib("test_throwing") + "): evaluate failed at particle 2");
  }
}

TEST_CASE("instances count evaluated particles and those outside validity") {
  const auto& r = test_registry();
  const ModelInfo& stokes = r.require(Family::drag, "test_stokes", "t");
  ErrorList errors;
  auto m = r.create(stokes, r.resolve_params(stokes, nullptr, "t", errors), kSphere);
  // Re = rho d |w| eps / mu: the first particle is in the Stokes range, the second is not.
  std::vector<double> slip{1e-4, 0, 0, 10, 0, 0}, eps{1.0, 1.0}, beta(2), re(2);
  fluidbed_batch b{2, 1.2, 1.8e-5, slip.data(), 3, nullptr, 0, eps.data(), 1, nullptr, 0};
  fluidbed_result res{beta.data(), 1, re.data(), 1, 0};
  m->evaluate(b, res);
  m->evaluate(b, res);
  CHECK(res.outside_validity == 2);
  CHECK(m->outside_validity() == 2);
  CHECK(m->evaluated() == 4);
}

TEST_CASE("parse_value_text: JSON when it parses, else the string") {
  CHECK(parse_value_text("2.5") == 2.5);
  CHECK(parse_value_text("-1e-3") == -1e-3);
  CHECK(parse_value_text("true") == true);
  CHECK(parse_value_text("null").is_null());
  CHECK(parse_value_text("{\"a\": [1, 2]}") == nlohmann::json{{"a", {1, 2}}});
  CHECK(parse_value_text("\"quoted\"") == "quoted");
  CHECK(parse_value_text("superficial") == "superficial");
  CHECK(parse_value_text("beds/ar1.h5") == "beds/ar1.h5");
  CHECK(parse_value_text("") == "");
  CHECK(parse_value_text("1,2") == "1,2");
}
