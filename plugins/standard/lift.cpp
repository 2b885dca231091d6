// SPDX-License-Identifier: MIT
//
// fluidbed_standard_lift: shape-induced lift of the AR-4 spherocylinder (docs/closures.md §4-§6, §9).
//   zastawny             F_L = 1/2 C_L(Re, phi) rho_f (pi/4) d_v^2 |w|^2 e_L, Table 3 coefficients
//   sanjeevi_padding_mp  F_L = 3 pi mu_f d_v (Fbar_D,90 - Fbar_D,0) sin phi cos phi s |w| e_L
#include "standard_models.hpp"

namespace fluidbed::standard {
namespace {

class ZastawnyLift {
 public:
  ZastawnyLift(const nlohmann::json& params, const fluidbed_shape& shape)
      : kernel_(make_zastawny_lift(params, shape)) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    evaluate_vector(kernel_, {true, true}, "force", b, r);
  }

 private:
  cl::ZastawnyModel kernel_;
};

const fluidbed_param_desc kZastawnyParams[] = {
    reynolds_desc("\"interstitial\""),
    {"coefficients", "object", "{}", "", -HUGE_VAL, HUGE_VAL, nullptr,
     "overrides of the Table 3 lift coefficients: {\"b1\": .., ..., \"b10\": ..}"},
    allow_any_shape_desc(),
};

const fluidbed_model_desc kZastawny = sdk::describe<ZastawnyLift>({
    "lift",
    "zastawny",
    "1.0.0",
    "isolated-particle shape-induced lift, Zastawny form with the AR-4 Table 3 coefficients; F_L = 1/2 C_L rho_f "
    "(pi/4) d_v^2 |w|^2 e_L",
    "M. Zastawny et al., Int. J. Multiphase Flow 39 (2012) 227-239 (form); Mema & Padding 2020, Eqs. 22-24, Table 3",
    "0.1 <= Re <= 2000, AR-4 spherocylinder",
    kZastawnyParams,
    std::size(kZastawnyParams),
    FLUIDBED_NEEDS_AXIS | FLUIDBED_NEEDS_FLUID_FRACTION,
});

class SanjeeviPaddingMpLift {
 public:
  SanjeeviPaddingMpLift(const nlohmann::json& params, const fluidbed_shape& shape)
      : kernel_(make_sanjeevi_padding_mp_lift(params, shape)) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    evaluate_vector(kernel_, {true, true}, "force", b, r);
  }

 private:
  cl::SanjeeviMultiParticleLift kernel_;
};

const fluidbed_param_desc kSanjeeviMpParams[] = {
    reynolds_desc("\"superficial\""),
    {"coefficients", "object", "{}", "", -HUGE_VAL, HUGE_VAL, nullptr,
     "overrides of Table 2, as for the sanjeevi_padding_mp drag (give both models the same)"},
    allow_any_shape_desc(),
};

const fluidbed_model_desc kSanjeeviMp = sdk::describe<SanjeeviPaddingMpLift>({
    "lift",
    "sanjeevi_padding_mp",
    "1.0.0",
    "multi-particle AR-4 lift from the drag difference, Fbar_L = (Fbar_D,90 - Fbar_D,0) sin phi cos phi; F_L = "
    "3 pi mu_f d_v Fbar_L s |w| e_L",
    "S.K.P. Sanjeevi, J.T. Padding, AIChE J. 66(6) (2020) e16951; Mema & Padding 2020, Eqs. 23, 25-26",
    "0.1 <= Re <= 1000, 0.1 <= eps_s <= 0.5, AR-4 spherocylinder",
    kSanjeeviMpParams,
    std::size(kSanjeeviMpParams),
    FLUIDBED_NEEDS_AXIS | FLUIDBED_NEEDS_FLUID_FRACTION,
});

}  // namespace
}  // namespace fluidbed::standard

FLUIDBED_PLUGIN_MODELS(&fluidbed::standard::kZastawny, &fluidbed::standard::kSanjeeviMp)
