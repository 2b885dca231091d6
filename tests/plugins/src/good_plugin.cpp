// A correct test plugin with one model of every family, used by the registry, case and command
// tests so that they do not depend on the standard closures. The formulas are simple on purpose
// (the tests recompute them by hand), but they use every part of the ABI: parameters of every
// type, the needs bits, Re for the voidage model, shape refusal, logging, outside-validity counts.
#include <fluidbed/plugin_sdk.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace {

using fluidbed::sdk::at;

using fluidbed::sdk::volume_equivalent_diameter;

// drag test_stokes: beta = scale * 3 pi mu d_v s, Re = rho d_v s |w| / mu, s = eps_f (superficial) or 1.
// Outside validity: Re > 1 (the Stokes regime).
class TestStokes {
 public:
  TestStokes(const nlohmann::json& p, const fluidbed_shape& shape)
      : dv_(volume_equivalent_diameter(shape)),
        scale_(p.at("scale").get<double>()),
        superficial_(p.at("reynolds").get<std::string>() == "superficial") {
    for (const auto& [key, value] : p.at("coefficients").items())
      if (key != "a") throw std::invalid_argument("coefficients: unknown key '" + key + "'; valid: a");
    if (p.at("verbose").get<bool>())
      fluidbed::sdk::log(FLUIDBED_LOG_INFO, "test_stokes created with d_v = " + std::to_string(dv_));
  }
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    for (size_t i = 0; i < b.count; ++i) {
      const double* w = at(b.slip, b.slip_stride, i);
      const double s = superficial_ ? *at(b.fluid_fraction, b.fluid_fraction_stride, i) : 1.0;
      const double speed = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
      const double re = b.fluid_density * dv_ * s * speed / b.fluid_viscosity;
      *at(r.value, r.value_stride, i) = scale_ * 3.0 * std::numbers::pi * b.fluid_viscosity * dv_ * s;
      if (r.reynolds) *at(r.reynolds, r.reynolds_stride, i) = re;
      if (re > 1.0) ++r.outside_validity;
    }
  }

 private:
  double dv_, scale_;
  bool superficial_;
};

// voidage test_power: f = eps^(-exponent) * (1 + re_coefficient * Re).
class TestPower {
 public:
  TestPower(const nlohmann::json& p, const fluidbed_shape&)
      : exponent_(p.at("exponent").get<double>()), re_coefficient_(p.at("re_coefficient").get<double>()) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    for (size_t i = 0; i < b.count; ++i) {
      const double eps = *at(b.fluid_fraction, b.fluid_fraction_stride, i);
      const double re = *at(b.reynolds, b.reynolds_stride, i);
      *at(r.value, r.value_stride, i) = std::pow(eps, -exponent_) * (1.0 + re_coefficient_ * re);
    }
  }

 private:
  double exponent_, re_coefficient_;
};

// voidage test_unity: f = 1.
struct TestUnity {
  TestUnity(const nlohmann::json&, const fluidbed_shape&) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    for (size_t i = 0; i < b.count; ++i) *at(r.value, r.value_stride, i) = 1.0;
  }
};

// lift test_lift: F = c rho_f d_v^2 (w x u) x w   [N]
// torque test_torque: T = c rho_f d_v^3 (u . w) (u x w)   [N m]
template <bool kTorque>
class TestVector {
 public:
  TestVector(const nlohmann::json& p, const fluidbed_shape& shape)
      : dv_(volume_equivalent_diameter(shape)), c_(p.at("coefficient").get<double>()) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    for (size_t i = 0; i < b.count; ++i) {
      const double* w = at(b.slip, b.slip_stride, i);
      const double* u = at(b.axis, b.axis_stride, i);
      double* out = at(r.value, r.value_stride, i);
      if (kTorque) {
        const double uw = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
        const double k = c_ * b.fluid_density * dv_ * dv_ * dv_ * uw;
        out[0] = k * (u[1] * w[2] - u[2] * w[1]);
        out[1] = k * (u[2] * w[0] - u[0] * w[2]);
        out[2] = k * (u[0] * w[1] - u[1] * w[0]);
      } else {
        const double a[3] = {w[1] * u[2] - w[2] * u[1], w[2] * u[0] - w[0] * u[2], w[0] * u[1] - w[1] * u[0]};
        const double k = c_ * b.fluid_density * dv_ * dv_;
        out[0] = k * (a[1] * w[2] - a[2] * w[1]);
        out[1] = k * (a[2] * w[0] - a[0] * w[2]);
        out[2] = k * (a[0] * w[1] - a[1] * w[0]);
      }
    }
  }

 private:
  double dv_, c_;
};

// drag test_sphere_only: refuses any other shape at create.
struct TestSphereOnly {
  TestSphereOnly(const nlohmann::json&, const fluidbed_shape& shape) {
    if (shape.kind != FLUIDBED_SHAPE_SPHERE) throw std::invalid_argument("handles spheres only, got a spherocylinder");
  }
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    for (size_t i = 0; i < b.count; ++i) *at(r.value, r.value_stride, i) = 1.0;
  }
};

const fluidbed_param_desc kStokesParams[] = {
    {"voidage", "string", "\"test_power\"", "", 0, 0, nullptr, "voidage model composed with this drag"},
    {"reynolds", "string", "\"superficial\"", "", 0, 0, "superficial|interstitial", "Reynolds number basis"},
    {"scale", "number", "1.0", "", 0.0, 100.0, nullptr, "multiplier of the Stokes coefficient"},
    {"repeat", "integer", "1", "", 1, 10, nullptr, "an integer parameter (unused)"},
    {"verbose", "boolean", "false", "", 0, 0, nullptr, "log a line at create"},
    {"coefficients", "object", "{}", "", 0, 0, nullptr, "overrides: key a only"},
};
const fluidbed_param_desc kPowerParams[] = {
    {"exponent", "number", "2.0", "", 0.0, 10.0, nullptr, "f = eps^-exponent (1 + re_coefficient Re)"},
    {"re_coefficient", "number", "0.01", "", 0.0, HUGE_VAL, nullptr, "Re dependence of f"},
};
const fluidbed_param_desc kCoefficientParam[] = {
    {"coefficient", "number", "0.5", "", -HUGE_VAL, HUGE_VAL, nullptr, "scale of the test vector"},
};

const fluidbed_model_desc kStokes = fluidbed::sdk::describe<TestStokes>(
    {"drag", "test_stokes", "1.2.3", "Stokes drag for tests", "G. G. Stokes (1851)", "Re < 1", kStokesParams, 6,
     FLUIDBED_NEEDS_FLUID_FRACTION | FLUIDBED_NEEDS_VOIDAGE_MODEL});
const fluidbed_model_desc kPower =
    fluidbed::sdk::describe<TestPower>({"voidage", "test_power", "1.0.0", "power-law voidage for tests", "none", "any",
                                        kPowerParams, 2, FLUIDBED_NEEDS_FLUID_FRACTION | FLUIDBED_NEEDS_REYNOLDS});
const fluidbed_model_desc kUnity =
    fluidbed::sdk::describe<TestUnity>({"voidage", "test_unity", "1.0.0", "f = 1", "none", "any", nullptr, 0, 0});
const fluidbed_model_desc kLift = fluidbed::sdk::describe<TestVector<false>>(
    {"lift", "test_lift", "1.0.0", "lift for tests", "none", "any", kCoefficientParam, 1, FLUIDBED_NEEDS_AXIS});
const fluidbed_model_desc kTorque = fluidbed::sdk::describe<TestVector<true>>(
    {"torque", "test_torque", "1.0.0", "torque for tests", "none", "any", kCoefficientParam, 1, FLUIDBED_NEEDS_AXIS});
const fluidbed_model_desc kSphereOnly = fluidbed::sdk::describe<TestSphereOnly>(
    {"drag", "test_sphere_only", "1.0.0", "refuses rods", "none", "spheres", nullptr, 0, 0});

}  // namespace

FLUIDBED_PLUGIN_MODELS(&kStokes, &kPower, &kUnity, &kLift, &kTorque, &kSphereOnly)
