// SPDX-License-Identifier: MIT
//
// One construction point per standard model: the closures/ kernel a model's parameters and shape
// give, with the checks and messages of the plugin. The plugins (drag.cpp, lift.cpp, torque.cpp)
// build their kernels here, and so do the reference tests (tests/closures/closure_kernels.hpp), so
// that the tables check exactly the kernel a plugin runs. `params` as a case gives them or as the
// host resolves them (absent keys take the schema's defaults); throws std::runtime_error to refuse.
#pragma once

#include "standard_plugin.hpp"

namespace fluidbed::standard {

// --- drag ------------------------------------------------------------------------------------

inline cl::HoelzerSommerfeldDrag make_hoelzer_sommerfeld_drag(const nlohmann::json& params,
                                                              const fluidbed_shape& shape) {
  check_keys(params, {"voidage", "reynolds", "newton_term_log", "lengthwise_area"});
  string_param(params, "voidage", "di_felice", {});
  cl::HoelzerSommerfeldOptions options;
  options.newton_log = string_param(params, "newton_term_log", "decadic", {"decadic", "natural"}) == "decadic"
                           ? cl::NewtonLog::decadic
                           : cl::NewtonLog::natural;
  options.lengthwise_area = string_param(params, "lengthwise_area", "cosine", {"cosine", "exact_mean"}) == "cosine"
                                ? cl::LengthwiseArea::cosine
                                : cl::LengthwiseArea::exact_mean;
  return cl::HoelzerSommerfeldDrag(particle_shape(shape), reynolds_param(params, "superficial"), options);
}

inline cl::SanjeeviSingleParticleDrag make_sanjeevi_padding_sp_drag(const nlohmann::json& params,
                                                                    const fluidbed_shape& shape) {
  check_keys(params, {"voidage", "reynolds", "coefficients", "allow_any_shape"});
  string_param(params, "voidage", "di_felice", {});
  cl::SanjeeviDragTable table;
  const bool overridden = read_table2(params, false, table);
  return cl::SanjeeviSingleParticleDrag(ar4_shape(shape, bool_param(params, "allow_any_shape", false), overridden),
                                        reynolds_param(params, "superficial"), table);
}

inline cl::SanjeeviMultiParticleDrag make_sanjeevi_padding_mp_drag(const nlohmann::json& params,
                                                                   const fluidbed_shape& shape) {
  check_keys(params, {"reynolds", "coefficients", "allow_any_shape"});
  cl::SanjeeviDragTable table;
  const bool overridden = read_table2(params, true, table);
  return cl::SanjeeviMultiParticleDrag(ar4_shape(shape, bool_param(params, "allow_any_shape", false), overridden),
                                       reynolds_param(params, "superficial"), table);
}

inline cl::GidaspowDrag make_gidaspow_drag(const nlohmann::json& params, const fluidbed_shape& shape) {
  check_keys(params, {"switch_fluid_fraction"});
  return cl::GidaspowDrag(particle_shape(shape), number_param(params, "switch_fluid_fraction", 0.8, 0.0, 1.0));
}

// --- lift ------------------------------------------------------------------------------------

inline cl::ZastawnyModel make_zastawny_lift(const nlohmann::json& params, const fluidbed_shape& shape) {
  check_keys(params, {"reynolds", "coefficients", "allow_any_shape"});
  cl::ZastawnyCoefficients k = cl::kZastawnyLiftTable3;
  const bool overridden = read_table3(params, 'b', k);
  return cl::ZastawnyModel(cl::ZastawnyKind::lift,
                           ar4_shape(shape, bool_param(params, "allow_any_shape", false), overridden),
                           reynolds_param(params, "interstitial"), k);
}

inline cl::SanjeeviMultiParticleLift make_sanjeevi_padding_mp_lift(const nlohmann::json& params,
                                                                   const fluidbed_shape& shape) {
  check_keys(params, {"reynolds", "coefficients", "allow_any_shape"});
  cl::SanjeeviDragTable table;
  const bool overridden = read_table2(params, true, table);
  return cl::SanjeeviMultiParticleLift(ar4_shape(shape, bool_param(params, "allow_any_shape", false), overridden),
                                       reynolds_param(params, "superficial"), table);
}

// --- torque ----------------------------------------------------------------------------------

inline cl::ZastawnyModel make_zastawny_torque(const nlohmann::json& params, const fluidbed_shape& shape) {
  check_keys(params, {"reynolds", "coefficients", "allow_any_shape"});
  cl::ZastawnyCoefficients k = cl::kZastawnyTorqueTable3;
  const bool overridden = read_table3(params, 'c', k);
  return cl::ZastawnyModel(cl::ZastawnyKind::torque,
                           ar4_shape(shape, bool_param(params, "allow_any_shape", false), overridden),
                           reynolds_param(params, "interstitial"), k);
}

inline cl::SanjeeviMultiParticleTorque make_sanjeevi_padding_mp_torque(const nlohmann::json& params,
                                                                       const fluidbed_shape& shape) {
  check_keys(params, {"reynolds", "coefficients", "allow_any_shape"});
  cl::SanjeeviTorqueCoefficients k;
  const bool overridden = read_table4(params, k);
  return cl::SanjeeviMultiParticleTorque(ar4_shape(shape, bool_param(params, "allow_any_shape", false), overridden),
                                         reynolds_param(params, "superficial"), k);
}

// --- voidage ---------------------------------------------------------------------------------

//! di_felice: no parameters; the shape is only checked.
inline cl::DiFeliceVoidage make_di_felice_voidage(const nlohmann::json& params, const fluidbed_shape& shape) {
  check_keys(params, {});
  particle_shape(shape);
  return cl::DiFeliceVoidage{};
}

}  // namespace fluidbed::standard
