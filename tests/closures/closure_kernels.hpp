#pragma once
// The closures/ kernels (double instantiation) for a model named as in the registry, with its
// params as a case gives them (docs/closures.md §9 names): the reference path that the reference tables
// check and that the plugins' SIMD batch path is compared with. The coefficient overrides are read
// here directly, independently of the plugins' own parser.
#include <cmath>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "fluidbed/closures/closures.hpp"

namespace fluidbed::test {

namespace cl = fluidbed::closures;
using nlohmann::json;

inline cl::ParticleShape shape_of(const json& s) {
  const double d = s.at("diameter").get<double>();
  return s.at("kind") == "sphere" ? cl::ParticleShape::make_sphere(d)
                                  : cl::ParticleShape::make_spherocylinder(d, s.at("length").get<double>());
}

inline cl::ReynoldsBasis basis_of(const json& params, const char* fallback) {
  return params.value("reynolds", std::string(fallback)) == "superficial" ? cl::ReynoldsBasis::superficial
                                                                         : cl::ReynoldsBasis::interstitial;
}

inline cl::SanjeeviDragTable table2_of(const json& params) {
  cl::SanjeeviDragTable t;
  const json c = params.value("coefficients", json::object());
  for (const char* side : {"phi0", "phi90"}) {
    if (!c.contains(side)) continue;
    cl::SanjeeviCoefficients& k = std::string(side) == "phi0" ? t.phi0 : t.phi90;
    const json& v = c.at(side);
    k.a = v.value("a", k.a), k.b = v.value("b", k.b), k.c = v.value("c", k.c), k.d = v.value("d", k.d);
    k.e = v.value("e", k.e), k.f = v.value("f", k.f), k.g = v.value("g", k.g);
    k.a1 = v.value("a1", k.a1), k.a2 = v.value("a2", k.a2), k.a3 = v.value("a3", k.a3), k.a4 = v.value("a4", k.a4);
    k.a5 = v.value("a5", k.a5);
  }
  return t;
}

inline cl::ZastawnyCoefficients table3_of(const json& params, char prefix, cl::ZastawnyCoefficients k) {
  const json c = params.value("coefficients", json::object());
  for (int i = 0; i < 10; ++i) k.c[i] = c.value(std::string(1, prefix) + std::to_string(i + 1), k.c[i]);
  return k;
}

inline cl::SanjeeviTorqueCoefficients table4_of(const json& params) {
  cl::SanjeeviTorqueCoefficients k;
  const json c = params.value("coefficients", json::object());
  k.a = c.value("a", k.a), k.b = c.value("b", k.b), k.c = c.value("c", k.c), k.d = c.value("d", k.d), k.e = c.value("e", k.e);
  return k;
}

//! What one particle gives on the reference path.
struct KernelResult {
  double beta = 0, beta_isolated = 0, factor = 1, re = 0;  // drag (beta = beta_isolated * factor); voidage: factor
  cl::Vec3T<double> vector{0, 0, 0};                      // lift force or torque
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
    if (model == "hoelzer_sommerfeld") {
      cl::HoelzerSommerfeldOptions o;
      o.newton_log = params.value("newton_term_log", std::string("decadic")) == "decadic" ? cl::NewtonLog::decadic
                                                                                           : cl::NewtonLog::natural;
      o.lengthwise_area = params.value("lengthwise_area", std::string("cosine")) == "cosine" ? cl::LengthwiseArea::cosine
                                                                                             : cl::LengthwiseArea::exact_mean;
      out = cl::HoelzerSommerfeldDrag(shape, basis_of(params, "superficial"), o).evaluate(fluid, s);
      r.composed = true;
    } else if (model == "sanjeevi_padding_sp") {
      out = cl::SanjeeviSingleParticleDrag(shape, basis_of(params, "superficial"), table2_of(params)).evaluate(fluid, s);
      r.composed = true;
    } else if (model == "sanjeevi_padding_mp") {
      out = cl::SanjeeviMultiParticleDrag(shape, basis_of(params, "superficial"), table2_of(params)).evaluate(fluid, s);
    } else if (model == "gidaspow") {
      out = cl::GidaspowDrag(shape, params.value("switch_fluid_fraction", 0.8)).evaluate(fluid, s);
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
  if (model == "zastawny") {
    const bool lift = family == "lift";
    const auto k = lift ? table3_of(params, 'b', cl::kZastawnyLiftTable3) : table3_of(params, 'c', cl::kZastawnyTorqueTable3);
    out = cl::ZastawnyModel(lift ? cl::ZastawnyKind::lift : cl::ZastawnyKind::torque, shape, basis_of(params, "interstitial"), k)
              .evaluate(fluid, s);
  } else if (model == "sanjeevi_padding_mp" && family == "lift") {
    out = cl::SanjeeviMultiParticleLift(shape, basis_of(params, "superficial"), table2_of(params)).evaluate(fluid, s);
  } else if (model == "sanjeevi_padding_mp" && family == "torque") {
    out = cl::SanjeeviMultiParticleTorque(shape, basis_of(params, "superficial"), table4_of(params)).evaluate(fluid, s);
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
  if (model == "di_felice") out = cl::DiFeliceVoidage{}.evaluate(re, fluid_fraction);
  else if (model == "none") out = cl::NoVoidage{}.evaluate(re, fluid_fraction);
  else throw std::runtime_error("no reference-path mapping for voidage model " + model);
  r.factor = out.factor;
  r.outside = out.outside_validity;
  return r;
}

}  // namespace fluidbed::test
