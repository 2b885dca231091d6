#pragma once
// Evaluating registered models through the real plugin path: the standard plugins loaded by
// fluidbed::ModelRegistry from the build's plugin folder, parameters resolved against each model's
// schema, drag composed with its voidage model by fluidbed::DragModel exactly as the host does.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "registry/drag_model.hpp"
#include "registry/registry.hpp"

namespace fluidbed::test {

using nlohmann::json;

//! The registry of the standard plugins (loaded once; a load failure fails every test).
inline const ModelRegistry& standard_registry() {
  static ModelRegistry registry;
  static const std::vector<std::string> failures = registry.load_all({FLUIDBED_PLUGIN_DIR});
  if (!failures.empty()) throw std::runtime_error("plugin load failure: " + failures.front());
  return registry;
}

inline const fluidbed_shape kAr4{FLUIDBED_SHAPE_SPHEROCYLINDER, 0.003, 0.012};
inline const fluidbed_shape kAr4Small{FLUIDBED_SHAPE_SPHEROCYLINDER, 0.001, 0.004};
inline const fluidbed_shape kAr2{FLUIDBED_SHAPE_SPHEROCYLINDER, 0.002, 0.004};
inline const fluidbed_shape kSphere{FLUIDBED_SHAPE_SPHERE, 0.0053, 0.0053};

inline fluidbed_shape shape_from_json(const json& s) {
  const double d = s.at("diameter").get<double>();
  if (s.at("kind") == "sphere") return {FLUIDBED_SHAPE_SPHERE, d, d};
  return {FLUIDBED_SHAPE_SPHEROCYLINDER, d, s.at("length").get<double>()};
}

//! A batch of particle inputs (structure of arrays, stride 3 for vectors).
struct Particles {
  double rho = 1.2, mu = 1.568e-5;
  std::vector<double> slip, axis, fluid_fraction, reynolds;

  void add(const double w[3], const double u[3], double eps, double re = 0.0) {
    slip.insert(slip.end(), w, w + 3);
    axis.insert(axis.end(), u, u + 3);
    fluid_fraction.push_back(eps);
    reynolds.push_back(re);
  }
  void add(std::initializer_list<double> w, std::initializer_list<double> u, double eps) {
    add(std::vector<double>(w).data(), std::vector<double>(u).data(), eps);
  }
  std::size_t size() const { return fluid_fraction.size(); }
  fluidbed_batch batch(bool with_axis = true) const {
    return {size(),          rho, mu, slip.data(), 3, with_axis ? axis.data() : nullptr, 3, fluid_fraction.data(), 1,
            reynolds.data(), 1};
  }
};

//! Outputs of one model on a batch: value has 1 (drag beta, voidage f) or 3 (lift, torque) per particle.
struct Outputs {
  std::vector<double> value;          //!< composed beta for drag
  std::vector<double> beta_isolated;  //!< drag: the drag plugin's own beta (= value without a voidage model)
  std::vector<double> reynolds;
  std::uint64_t outside_validity = 0;  //!< counted by the family's own model (the drag law for drag)
  int width = 1;
  double at(std::size_t i, int k = 0) const { return value[i * width + k]; }
  const double* vec(std::size_t i) const { return &value[i * 3]; }
};

inline json resolve(const ModelInfo& info, const json& params) {
  ErrorList errors;
  json p = standard_registry().resolve_params(info, params, "test", errors);
  errors.throw_if_any();
  return p;
}

//! Evaluates `info` on the particles; drag through DragModel (drag x voidage as the host composes it).
inline Outputs run(const ModelInfo& info, const json& params, const fluidbed_shape& shape, const Particles& p,
                   bool with_axis = true) {
  const ModelRegistry& r = standard_registry();
  Outputs o;
  const fluidbed_batch b = p.batch(with_axis);
  if (info.family == Family::drag) {
    DragModel drag(r, info.name, params, shape, "test");
    o.value.assign(p.size(), -1.0);
    o.reynolds.assign(p.size(), -1.0);
    drag.evaluate(b, o.value.data(), 1, o.reynolds.data(), 1);
    o.beta_isolated.assign(p.size(), -1.0);
    std::vector<double> re(p.size());
    fluidbed_result res{o.beta_isolated.data(), 1, re.data(), 1, 0};
    drag.drag().evaluate(b, res);
    o.outside_validity = res.outside_validity;
    return o;
  }
  const auto instance = r.create(info, resolve(info, params), shape, "test");
  o.width = info.family == Family::voidage ? 1 : 3;
  o.value.assign(p.size() * o.width, -1.0);
  o.reynolds.assign(p.size(), -1.0);
  fluidbed_result res{o.value.data(), static_cast<std::size_t>(o.width),
                      info.family == Family::voidage ? nullptr : o.reynolds.data(), 1, 0};
  instance->evaluate(b, res);
  o.outside_validity = res.outside_validity;
  return o;
}

inline const ModelInfo& model(Family family, const std::string& name) {
  return standard_registry().require(family, name, "test");
}

//! The shape a model is meant for: the sphere for gidaspow, the AR-4 rod otherwise.
inline fluidbed_shape natural_shape(const ModelInfo& m) { return m.name == "gidaspow" ? kSphere : kAr4; }

inline double dot3(const double* a, const double* b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm3(const double* a) { return std::sqrt(dot3(a, a)); }
inline void cross3(const double* a, const double* b, double* c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

}  // namespace fluidbed::test
