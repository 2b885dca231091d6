// SPDX-License-Identifier: MIT
//
// example_plugin: a copyable fluidbed plugin with one drag model, `example_stokes`.
//
// Stokes drag on an isolated particle, F_D = 3 pi mu_f d_v w (Stokes 1851), i.e.
//   beta_isolated = scale * 3 pi mu_f d_v   [kg/s],   F_D = beta w,   w = v_f - v_p,
// with d_v the volume-equivalent diameter. It is an isolated-particle law
// (FLUIDBED_NEEDS_VOIDAGE_MODEL): fluidbed multiplies beta by the factor of the voidage model named
// in the "voidage" parameter, evaluated with the Reynolds number this model reports,
//   Re = rho_f d_v s |w| / mu_f,  s = eps_f ("superficial") or 1 ("interstitial").
// Valid for Re < 1; particles above are counted (never clamped) and reported after a run.
//
// What a model provides (fluidbed/plugin_sdk.hpp turns it into the C ABI and catches exceptions):
//   Model(const nlohmann::json& params, const fluidbed_shape& shape)   -- may throw to refuse
//   void evaluate(const fluidbed_batch& batch, fluidbed_result& result) const   -- a whole batch,
//        thread-safe (called concurrently on disjoint batches), may throw
// The host has already checked the parameters against the schema below and filled the defaults.
#include <fluidbed/plugin_sdk.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace {  // keep everything but the entry symbol private to this library

using fluidbed::sdk::at;

using fluidbed::sdk::volume_equivalent_diameter;  // d_v = (6 V / pi)^(1/3) [m] of the shape

class ExampleStokes {
 public:
  ExampleStokes(const nlohmann::json& params, const fluidbed_shape& shape)
      : dv_(volume_equivalent_diameter(shape)),
        scale_(params.at("scale").get<double>()),
        superficial_(params.at("reynolds").get<std::string>() == "superficial") {
    if (!(dv_ > 0.0)) throw std::invalid_argument("the particle diameter must be > 0");
    fluidbed::sdk::log(FLUIDBED_LOG_DEBUG, "example_stokes: d_v = " + std::to_string(dv_) + " m");
  }

  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    const double beta_stokes = scale_ * 3.0 * std::numbers::pi * b.fluid_viscosity * dv_;
    for (size_t i = 0; i < b.count; ++i) {
      const double* w = at(b.slip, b.slip_stride, i);
      const double eps = *at(b.fluid_fraction, b.fluid_fraction_stride, i);
      const double speed = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
      if (!std::isfinite(speed) || !std::isfinite(eps))
        throw std::invalid_argument("particle " + std::to_string(i) + ": non-finite slip or fluid fraction");
      const double re = b.fluid_density * dv_ * (superficial_ ? eps : 1.0) * speed / b.fluid_viscosity;
      *at(r.value, r.value_stride, i) = beta_stokes;
      if (r.reynolds) *at(r.reynolds, r.reynolds_stride, i) = re;
      if (re > 1.0) ++r.outside_validity;
    }
  }

 private:
  double dv_, scale_;
  bool superficial_;
};

// The parameter schema: name, type, default (JSON text), units, range, choices ('|'), doc.
const fluidbed_param_desc kParams[] = {
    {"voidage", "string", "\"none\"", "", 0, 0, nullptr,
     "voidage model whose factor fluidbed multiplies beta by (any registered voidage model, e.g. di_felice)"},
    {"reynolds", "string", "\"superficial\"", "", 0, 0, "superficial|interstitial",
     "Reynolds-number basis: Re = rho_f d_v s |w| / mu_f with s = eps_f (superficial) or 1 (interstitial)"},
    {"scale", "number", "1.0", "", 0.0, 1.0e3, nullptr, "multiplier of the Stokes coefficient"},
};

const fluidbed_model_desc kExampleStokes = fluidbed::sdk::describe<ExampleStokes>({
    "drag",                                                  // family: drag, lift, torque or voidage
    "example_stokes",                                        // name, snake_case, unique in its family
    "1.0.0",                                                 // the model's own version
    "Stokes drag beta = 3 pi mu_f d_v (template plugin)",    // one-line summary
    "G. G. Stokes, Trans. Camb. Phil. Soc. 9 (1851) 8-106",  // citation
    "Re < 1",                                                // validity
    kParams, sizeof(kParams) / sizeof(kParams[0]),
    FLUIDBED_NEEDS_FLUID_FRACTION | FLUIDBED_NEEDS_VOIDAGE_MODEL,  // what the batch must carry
});

}  // namespace

// The library's one exported symbol: the ABI handshake, then the registration of its models.
FLUIDBED_PLUGIN_MODELS(&kExampleStokes)
