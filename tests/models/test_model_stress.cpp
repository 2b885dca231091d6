// Stress and bad input for every registered model, through the plugins (docs/closures.md §9,
// docs/numerics.md §9): Re 1e-12..1e7, eps_f 0.3..1, exactly parallel and perpendicular axes, tiny and
// huge slips give finite outputs, never NaN; NaN/inf inputs, a fluid fraction outside (0, 1] and a
// zero axis give an error that names the particle and the field; the AR-4 shape rule; parameter
// errors with the valid choices.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "models_harness.hpp"

using namespace fluidbed;
using namespace fluidbed::test;
using std::numbers::pi;

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

bool all_finite(const Outputs& o) {
  for (double v : o.value)
    if (!std::isfinite(v)) return false;
  for (double v : o.reynolds)
    if (!std::isfinite(v)) return false;
  return true;
}

bool is_ar4_fit(const ModelInfo& m) { return m.validity.find("AR-4") != std::string::npos; }

//! The model's error message for `p`, or "" when it evaluates.
std::string error_of(const ModelInfo& m, const Particles& p, const fluidbed_shape& shape,
                     const json& params = json::object()) {
  try {
    run(m, params, shape, p);
  } catch (const RunError& e) {
    return e.what();
  }
  return "";
}

Particles eleven_good() {
  Particles p;
  for (int i = 0; i < 11; ++i) p.add({0.5 + 0.1 * i, -0.2, 0.3}, {0.6, 0.8, 0.0}, 0.5 + 0.04 * i);
  for (int i = 0; i < 11; ++i) p.reynolds[i] = 10.0 * (i + 1);
  return p;
}

}  // namespace

TEST_CASE("models: stress states give finite outputs, never NaN", "[models][stress]") {
  for (const ModelInfo* m : standard_registry().models()) {
    SECTION(to_string(m->family) + "/" + m->name) {
      const fluidbed_shape shape = natural_shape(*m);
      const double dv = volume_equivalent_diameter(shape);
      Particles p;
      for (int e = -12; e <= 7; ++e) {  // Re 1e-12 .. 1e7 (interstitial)
        const double speed = std::pow(10.0, e) * p.mu / (p.rho * dv);
        for (double eps : {0.3, 0.45, 0.7, 1.0}) {
          p.add({speed, 0, 0}, {1, 0, 0}, eps);                          // exactly parallel
          p.add({speed, 0, 0}, {0, 1, 0}, eps);                          // exactly perpendicular
          p.add({speed, 0, 0}, {-1, 0, 0}, eps);                         // anti-parallel
          p.add({0, speed, 0}, {std::cos(0.4), std::sin(0.4), 0}, eps);  // generic
          p.add({speed * 0.6, 0, -speed * 0.8}, {0, 0, 1}, eps);         // generic, 3D
          p.reynolds.back() = std::pow(10.0, e);
        }
      }
      for (double speed : {1e-310, 1e-300, 1e-150, 1e-20, 1e3, 1e4}) {  // tiny (subnormal) and huge slips
        p.add({speed, speed, 0}, {0.6, 0.8, 0}, 0.5);
        p.add({0, 0, -speed}, {0, 0, 1}, 1.0);
      }
      const Outputs o = run(*m, json::object(), shape, p);
      CHECK(all_finite(o));
      for (std::size_t i = 0; i < o.value.size(); ++i) {
        if (m->family == Family::drag || m->family == Family::voidage) CHECK(o.value[i] >= 0.0);
      }
      // every Reynolds basis the model offers
      if (m->param("reynolds")) {
        for (const char* basis : {"superficial", "interstitial"})
          CHECK(all_finite(run(*m, {{"reynolds", basis}}, shape, p)));
      }
    }
  }
}

TEST_CASE("models: overflowing slips are reported, not returned as inf or NaN", "[models][stress]") {
  for (const ModelInfo* m : standard_registry().models()) {
    if (m->family == Family::voidage) continue;
    SECTION(to_string(m->family) + "/" + m->name) {
      Particles p = eleven_good();
      p.slip[3 * 7] = 1e200;
      const std::string e = error_of(*m, p, natural_shape(*m));
      if (e.empty()) {
        CHECK(all_finite(run(*m, json::object(), natural_shape(*m), p)));
      } else {
        INFO(e);
        CHECK(e.find("particle 7") != std::string::npos);
        CHECK(e.find("not finite") != std::string::npos);
      }
    }
  }
}

TEST_CASE("models: NaN and inf inputs give an error naming the particle and the field", "[models][stress]") {
  for (const ModelInfo* m : standard_registry().models()) {
    SECTION(to_string(m->family) + "/" + m->name) {
      const fluidbed_shape shape = natural_shape(*m);
      const bool voidage = m->family == Family::voidage;
      const bool uses_axis = !voidage && (m->needs & FLUIDBED_NEEDS_AXIS) && shape.kind != FLUIDBED_SHAPE_SPHERE;
      const bool uses_eps = (m->needs & FLUIDBED_NEEDS_FLUID_FRACTION) != 0;
      for (double bad : {kNaN, kInf, -kInf}) {
        if (!voidage) {
          for (int k = 0; k < 3; ++k) {
            Particles p = eleven_good();
            p.slip[3 * 5 + k] = bad;
            const std::string e = error_of(*m, p, shape);
            INFO(e);
            CHECK(e.find("particle 5") != std::string::npos);
            CHECK(e.find("slip") != std::string::npos);
          }
        }
        if (uses_axis) {
          Particles p = eleven_good();
          p.axis[3 * 5 + 1] = bad;
          const std::string e = error_of(*m, p, shape);
          INFO(e);
          CHECK(e.find("particle 5") != std::string::npos);
          CHECK(e.find("axis") != std::string::npos);
        }
        if (uses_eps) {
          Particles p = eleven_good();
          p.fluid_fraction[5] = bad;
          const std::string e = error_of(*m, p, shape);
          INFO(e);
          CHECK(e.find("particle 5") != std::string::npos);
          CHECK(e.find("fluid_fraction") != std::string::npos);
        }
        if (voidage && (m->needs & FLUIDBED_NEEDS_REYNOLDS)) {
          Particles p = eleven_good();
          p.reynolds[5] = bad;
          const std::string e = error_of(*m, p, shape);
          INFO(e);
          CHECK(e.find("particle 5") != std::string::npos);
          CHECK(e.find("reynolds") != std::string::npos);
        }
      }
      if (uses_eps) {
        for (double bad : {0.0, -0.1, 1.5}) {
          Particles p = eleven_good();
          p.fluid_fraction[9] = bad;
          const std::string e = error_of(*m, p, shape);
          INFO(e);
          CHECK(e.find("particle 9") != std::string::npos);
          CHECK(e.find("fluid_fraction") != std::string::npos);
          CHECK(e.find("(0, 1]") != std::string::npos);
        }
      }
      if (uses_axis) {
        Particles p = eleven_good();
        p.axis[3 * 2] = p.axis[3 * 2 + 1] = p.axis[3 * 2 + 2] = 0.0;
        const std::string e = error_of(*m, p, shape);
        INFO(e);
        CHECK(e.find("particle 2") != std::string::npos);
        CHECK(e.find("axis") != std::string::npos);
      }
      if (!voidage) {
        for (double bad : {0.0, -1.0, kNaN}) {
          Particles p = eleven_good();
          p.rho = bad;
          CHECK(error_of(*m, p, shape).find("fluid_density") != std::string::npos);
          p = eleven_good();
          p.mu = bad;
          CHECK(error_of(*m, p, shape).find("fluid_viscosity") != std::string::npos);
        }
        if (uses_axis) CHECK(error_of(*m, eleven_good(), shape).empty());
        // a rod without the axis it needs
        if (m->needs & FLUIDBED_NEEDS_AXIS) {
          std::string e;
          try {
            run(*m, json::object(), kAr4, eleven_good(), false);
          } catch (const std::exception& x) {
            e = x.what();
          }
          if (m->name != "gidaspow") CHECK(e.find("axis is NULL") != std::string::npos);
        }
      }
    }
  }
}

TEST_CASE("models: the AR-4 fits refuse other shapes unless asked", "[models][shape]") {
  const auto& r = standard_registry();
  int ar4_models = 0;
  for (const ModelInfo* m : r.models()) {
    if (!is_ar4_fit(*m)) continue;
    ++ar4_models;
    SECTION(to_string(m->family) + "/" + m->name) {
      const json p = resolve(*m, json::object());
      for (const fluidbed_shape& other : {kSphere, kAr2}) {
        try {
          r.create(*m, p, other, "case.json: /hydrodynamics/x");
          FAIL("accepted " << other.diameter << " " << other.length);
        } catch (const InputError& e) {
          const std::string text = e.what();
          INFO(text);
          CHECK(text.find("AR-4") != std::string::npos);
          CHECK(text.find("allow_any_shape") != std::string::npos);
          CHECK(text.find("case.json: /hydrodynamics/x") != std::string::npos);
        }
      }
      CHECK_NOTHROW(r.create(*m, p, kAr4Small, "x"));  // any size with L/D = 4
      CHECK_NOTHROW(r.create(*m, resolve(*m, {{"allow_any_shape", true}}), kAr2, "x"));
      CHECK_NOTHROW(r.create(*m, resolve(*m, {{"allow_any_shape", true}}), kSphere, "x"));
      json override;
      if (m->family == Family::torque && m->name == "sanjeevi_padding_mp")
        override = {{"a", 0.8}};
      else if (m->name == "zastawny")
        override = {{m->family == Family::lift ? "b1" : "c1", 1.0}};
      else
        override = {{"phi90", {{"a1", 30.0}}}};
      CHECK_NOTHROW(r.create(*m, resolve(*m, {{"coefficients", override}}), kAr2, "x"));
      // on another shape every particle counts as outside the fit's validity
      const Outputs o = run(*m, {{"allow_any_shape", true}}, kAr2, eleven_good());
      CHECK(o.outside_validity == 11u);
    }
  }
  CHECK(ar4_models == 6);
}

TEST_CASE("models: parameter errors say what is wrong and the valid choices", "[models][params]") {
  const auto& r = standard_registry();
  auto create_error = [&](Family f, const std::string& name, const json& params, const fluidbed_shape& shape) {
    const ModelInfo& m = model(f, name);
    ErrorList errors;
    const json resolved = r.resolve_params(m, params, "case.json: /hydrodynamics/drag/params", errors);
    if (!errors.empty()) return errors.lines().front();
    try {
      r.create(m, resolved, shape, "case.json: /hydrodynamics/drag");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string e = create_error(Family::drag, "sanjeevi_padding_mp", {{"reynolds", "superficail"}}, kAr4);
  CHECK(e.find("superficial") != std::string::npos);
  CHECK(e.find("interstitial") != std::string::npos);
  e = create_error(Family::drag, "sanjeevi_padding_mp", {{"coefficients", {{"phi0", {{"h", 1.0}}}}}}, kAr4);
  INFO(e);
  CHECK(e.find("'h'") != std::string::npos);
  CHECK(e.find("a1") != std::string::npos);
  e = create_error(Family::drag, "sanjeevi_padding_mp", {{"coefficients", {{"phi45", {{"a", 1.0}}}}}}, kAr4);
  CHECK(e.find("phi0, phi90") != std::string::npos);
  e = create_error(Family::drag, "sanjeevi_padding_sp", {{"coefficients", {{"phi0", {{"e", 1.0}}}}}}, kAr4);
  CHECK(e.find("a1, a2, a3, a4, a5") != std::string::npos);  // a..g belong to the multi-particle fit
  e = create_error(Family::drag, "sanjeevi_padding_mp", {{"coefficients", {{"phi90", {{"e", "big"}}}}}}, kAr4);
  CHECK(e.find("phi90/e") != std::string::npos);
  e = create_error(Family::lift, "zastawny", {{"coefficients", {{"c1", 1.0}}}}, kAr4);
  CHECK(e.find("b1 .. b10") != std::string::npos);
  e = create_error(Family::torque, "sanjeevi_padding_mp", {{"coefficients", {{"f", 1.0}}}}, kAr4);
  CHECK(e.find("a, b, c, d, e") != std::string::npos);
  e = create_error(Family::drag, "hoelzer_sommerfeld", {{"newton_term_log", "ln"}}, kAr4);
  CHECK(e.find("decadic") != std::string::npos);
  e = create_error(Family::drag, "hoelzer_sommerfeld", {{"voidage", "difelice"}}, kAr4);
  CHECK(e.find("di_felice") != std::string::npos);
  e = create_error(Family::drag, "gidaspow", {{"switch_fluid_fraction", 1.5}}, kSphere);
  CHECK_FALSE(e.empty());
  // overridden e_90 / f_90 (the [?] of docs/closures.md §4) change the drag
  const Particles p = eleven_good();
  const Outputs base = run(model(Family::drag, "sanjeevi_padding_mp"), json::object(), kAr4, p);
  const Outputs other = run(model(Family::drag, "sanjeevi_padding_mp"),
                            {{"coefficients", {{"phi90", {{"e", 1.5}, {"f", 8.0}}}}}}, kAr4, p);
  CHECK(other.at(0) < base.at(0));
}

TEST_CASE("models: any strides give the same results as the particle store's layout", "[models][stress]") {
  for (const ModelInfo* m : standard_registry().models()) {
    if (m->family == Family::voidage) continue;
    SECTION(to_string(m->family) + "/" + m->name) {
      const fluidbed_shape shape = natural_shape(*m);
      const Particles p = [] {
        Particles q;
        for (int i = 0; i < 13; ++i)
          q.add({0.3 + 0.2 * i, -0.1 * i, 0.05}, {std::cos(0.2 * i), std::sin(0.2 * i), 0.0}, 0.4 + 0.045 * i);
        return q;
      }();
      const Outputs packed = run(*m, json::object(), shape, p);
      // the same particles with strides 5 (vectors) and 2 (scalars), padding filled with NaN
      const std::size_t n = p.size();
      std::vector<double> slip(5 * n, kNaN), axis(5 * n, kNaN), eps(2 * n, kNaN);
      for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k) slip[5 * i + k] = p.slip[3 * i + k], axis[5 * i + k] = p.axis[3 * i + k];
        eps[2 * i] = p.fluid_fraction[i];
      }
      const fluidbed_batch b{n, p.rho, p.mu, slip.data(), 5, axis.data(), 5, eps.data(), 2, nullptr, 0};
      const int width = m->family == Family::drag ? 1 : 3;
      std::vector<double> value(4 * n, -7.0), re(3 * n, -7.0);
      if (m->family == Family::drag) {
        DragModel drag(standard_registry(), m->name, json::object(), shape, "test");
        drag.evaluate(b, value.data(), 4, re.data(), 3);
      } else {
        const auto inst = standard_registry().create(*m, resolve(*m, json::object()), shape, "test");
        fluidbed_result r{value.data(), 4, re.data(), 3, 0};
        inst->evaluate(b, r);
      }
      for (std::size_t i = 0; i < n; ++i) {
        for (int k = 0; k < width; ++k) CHECK(value[4 * i + k] == packed.value[width * i + k]);
        for (int k = width; k < 4; ++k) CHECK(value[4 * i + k] == -7.0);  // stride respected
        CHECK(re[3 * i] == packed.reynolds[i]);
      }
    }
  }
}

TEST_CASE("models: an empty batch is a no-op", "[models][stress]") {
  for (const ModelInfo* m : standard_registry().models()) {
    const auto inst = standard_registry().create(*m, resolve(*m, json::object()), natural_shape(*m), "test");
    const fluidbed_batch b{0, 0.0, 0.0, nullptr, 3, nullptr, 3, nullptr, 1, nullptr, 1};
    fluidbed_result r{nullptr, 1, nullptr, 1, 0};
    INFO(to_string(m->family) << "/" << m->name);
    CHECK_NOTHROW(inst->evaluate(b, r));
    CHECK(r.outside_validity == 0u);
  }
}
