#pragma once
// The closures/ kernels (double instantiation) for a model named as in the registry, with its
// params as a case gives them (docs/closures.md §9 names): the reference path that the reference tables
// check and that the plugins' SIMD batch path is compared with. Each kernel is built by the plugin's own
// construction function (plugins/standard/standard_models.hpp), so the tables check exactly the kernel,
// parameters and coefficient overrides the plugin runs; only the evaluation here is the scalar one.
#include <cmath>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "fluidbed/closures/closures.hpp"
#include "standard_models.hpp"

namespace fluidbed::test {

namespace cl = fluidbed::closures;
namespace standard = fluidbed::standard;
using nlohmann::json;

inline cl::ParticleShape shape_of(const json& s) {
  const double d = s.at("diameter").get<double>();
  return s.at("kind") == "sphere" ? cl::ParticleShape::make_sphere(d)
                                  : cl::ParticleShape::make_spherocylinder(d, s.at("length").get<double>());
}

//! The host's shape of a closures shape (what a plugin's create receives).
inline fluidbed_shape abi_shape_of(const cl::ParticleShape& s) {
  return {s.sphere ? FLUIDBED_SHAPE_SPHERE : FLUIDBED_SHAPE_SPHEROCYLINDER, s.diameter, s.length};
}

//! What one particle gives on the reference path.
struct KernelResult {
  double beta = 0, beta_isolated = 0, factor = 1, re = 0;  // drag (beta = beta_isolated * factor); voidage: factor
  cl::Vec3T<double> vector{0, 0, 0};                       // lift force or torque
  bool outside = false;
  bool composed = false;  // drag law composed with a voidage model
};

//! Drag, lift and torque models at one particle state (voidage: use voidage_kernel).
inline KernelResult model_kernel(const std::string& family, const std::string& model, const json& params,
                                 const cl::ParticleShape& shape, const cl::FluidProperties& fluid,
                                 const cl::ParticleState<double>& s) {
  KernelResult r;
  if (family == "drag") {
    cl::DragOutput<double> out{};
    const fluidbed_shape abi = abi_shape_of(shape);
    if (model == "hoelzer_sommerfeld") {
      out = standard::make_hoelzer_sommerfeld_drag(params, abi).evaluate(fluid, s);
      r.composed = true;
    } else if (model == "sanjeevi_padding_sp") {
      out = standard::make_sanjeevi_padding_sp_drag(params, abi).evaluate(fluid, s);
      r.composed = true;
    } else if (model == "sanjeevi_padding_mp") {
      out = standard::make_sanjeevi_padding_mp_drag(params, abi).evaluate(fluid, s);
    } else if (model == "gidaspow") {
      out = standard::make_gidaspow_drag(params, abi).evaluate(fluid, s);
    } else {
      throw std::runtime_error("no reference-path mapping for drag model " + model);
    }
    r.re = out.reynolds;
    r.beta_isolated = out.beta;
    r.outside = out.outside_validity;
    if (r.composed && params.value("voidage", std::string("di_felice")) == "di_felice")
      r.factor = cl::di_felice_factor(out.reynolds, s.fluid_fraction);
    r.beta = r.beta_isolated * r.factor;
    return r;
  }
  cl::VectorOutput<double> out{};
  const fluidbed_shape abi = abi_shape_of(shape);
  const bool lift = family == "lift";
  if (model == "zastawny") {
    out = lift ? standard::make_zastawny_lift(params, abi).evaluate(fluid, s)
               : standard::make_zastawny_torque(params, abi).evaluate(fluid, s);
  } else if (model == "sanjeevi_padding_mp" && lift) {
    out = standard::make_sanjeevi_padding_mp_lift(params, abi).evaluate(fluid, s);
  } else if (model == "sanjeevi_padding_mp" && family == "torque") {
    out = standard::make_sanjeevi_padding_mp_torque(params, abi).evaluate(fluid, s);
  } else {
    throw std::runtime_error("no reference-path mapping for " + family + " model " + model);
  }
  r.re = out.reynolds;
  r.vector = out.value;
  r.outside = out.outside_validity;
  return r;
}

inline KernelResult voidage_kernel(const std::string& model, double re, double fluid_fraction) {
  KernelResult r;
  cl::FactorOutput<double> out{};
  const fluidbed_shape sphere{FLUIDBED_SHAPE_SPHERE, 0.0053, 0.0053};  // checked, not used
  if (model == "di_felice")
    out = standard::make_di_felice_voidage(json::object(), sphere).evaluate(re, fluid_fraction);
  else if (model == "none")
    out = cl::NoVoidage{}.evaluate(re, fluid_fraction);
  else
    throw std::runtime_error("no reference-path mapping for voidage model " + model);
  r.factor = out.factor;
  r.outside = out.outside_validity;
  return r;
}

}  // namespace fluidbed::test
