// SPDX-License-Identifier: MIT
//
// fluidbed_standard_torque: the pitching torque of the AR-4 spherocylinder (docs/closures.md §4-§6, §9).
//   zastawny             T = 1/2 C_T(Re, phi) rho_f (pi/8) d_v^3 |w|^2 e_T, Table 3 coefficients
//   sanjeevi_padding_mp  T = 2 pi mu_f d_v^2 T_P,mag sin phi cos phi s |w| e_T, Table 4, with
//                        T_p,isol = (Re/16) C_T^Zastawny(Re, 45 deg) (docs/closures.md §4 decision)
#include "standard_models.hpp"

namespace fluidbed::standard {
namespace {

class ZastawnyTorque {
 public:
  ZastawnyTorque(const nlohmann::json& params, const fluidbed_shape& shape)
      : kernel_(make_zastawny_torque(params, shape)) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    evaluate_vector(kernel_, {true, true}, "torque", b, r);
  }

 private:
  cl::ZastawnyModel kernel_;
};

const fluidbed_param_desc kZastawnyParams[] = {
    reynolds_desc("\"interstitial\""),
    {"coefficients", "object", "{}", "", -HUGE_VAL, HUGE_VAL, nullptr,
     "overrides of the Table 3 torque coefficients: {\"c1\": .., ..., \"c10\": ..} (as printed they give about "
     "1.4x the raw DNS torque, docs/closures.md §5)"},
    allow_any_shape_desc(),
};

const fluidbed_model_desc kZastawny = sdk::describe<ZastawnyTorque>({
    "torque",
    "zastawny",
    "1.0.0",
    "isolated-particle pitching torque, Zastawny form with the AR-4 Table 3 coefficients; T = 1/2 C_T rho_f (pi/8) "
    "d_v^3 |w|^2 e_T",
    "M. Zastawny et al., Int. J. Multiphase Flow 39 (2012) 227-239 (form); Mema & Padding 2020, Eqs. 27-29, Table 3",
    "0.1 <= Re <= 2000, AR-4 spherocylinder",
    kZastawnyParams,
    std::size(kZastawnyParams),
    FLUIDBED_NEEDS_AXIS | FLUIDBED_NEEDS_FLUID_FRACTION,
});

class SanjeeviPaddingMpTorque {
 public:
  SanjeeviPaddingMpTorque(const nlohmann::json& params, const fluidbed_shape& shape)
      : kernel_(make_sanjeevi_padding_mp_torque(params, shape)) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    evaluate_vector(kernel_, {true, true}, "torque", b, r);
  }

 private:
  cl::SanjeeviMultiParticleTorque kernel_;
};

const fluidbed_param_desc kSanjeeviMpParams[] = {
    reynolds_desc("\"superficial\""),
    {"coefficients", "object", "{}", "", -HUGE_VAL, HUGE_VAL, nullptr,
     "overrides of Table 4: {\"a\": .., \"b\": .., \"c\": .., \"d\": .., \"e\": ..}"},
    allow_any_shape_desc(),
};

const fluidbed_model_desc kSanjeeviMp = sdk::describe<SanjeeviPaddingMpTorque>({
    "torque",
    "sanjeevi_padding_mp",
    "1.0.0",
    "multi-particle AR-4 pitching torque T_P,mag(Re, eps_s) sin phi cos phi; T = 2 pi mu_f d_v^2 T_P,phi s |w| e_T, "
    "T_p,isol = (Re/16) C_T^Zastawny(Re, 45 deg)",
    "S.K.P. Sanjeevi, J.T. Padding, AIChE J. 66(6) (2020) e16951; Mema & Padding 2020, Eqs. 28, 30-33, Table 4",
    "0.1 <= Re <= 1000, 0.1 <= eps_s <= 0.5, AR-4 spherocylinder",
    kSanjeeviMpParams,
    std::size(kSanjeeviMpParams),
    FLUIDBED_NEEDS_AXIS | FLUIDBED_NEEDS_FLUID_FRACTION,
});

}  // namespace
}  // namespace fluidbed::standard

FLUIDBED_PLUGIN_MODELS(&fluidbed::standard::kZastawny, &fluidbed::standard::kSanjeeviMp)
