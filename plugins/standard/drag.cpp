// SPDX-License-Identifier: MIT
//
// fluidbed_standard_drag: the standard drag models (docs/closures.md §1-§4, §9, §10) as a plugin.
//   hoelzer_sommerfeld   isolated-particle law; the host multiplies beta by the voidage model
//   sanjeevi_padding_sp  isolated-particle law; the host multiplies beta by the voidage model
//   sanjeevi_padding_mp  multi-particle (AR-4), no voidage model
//   gidaspow             Ergun / Wen-Yu (spheres), no voidage model
// Each is a thin adapter from a closures/ kernel to the ABI.
#include "standard_models.hpp"

namespace fluidbed::standard {
namespace {

// --- hoelzer_sommerfeld -----------------------------------------------------------------------

class HoelzerSommerfeld {
 public:
  HoelzerSommerfeld(const nlohmann::json& params, const fluidbed_shape& shape)
      : kernel_(make_hoelzer_sommerfeld_drag(params, shape)), use_{!kernel_.shape().sphere, true} {}

  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const { evaluate_drag(kernel_, use_, b, r); }

 private:
  cl::HoelzerSommerfeldDrag kernel_;
  InputUse use_;
};

const fluidbed_param_desc kHoelzerSommerfeldParams[] = {
    voidage_desc(),
    reynolds_desc("\"superficial\""),
    {"newton_term_log", "string", "\"decadic\"", "", -HUGE_VAL, HUGE_VAL, "decadic|natural",
     "logarithm in the Newton term 0.42 10^(0.4 (-log Phi)^0.2): decadic (H&S, MFiX SuperDEM) or natural "
     "(11 % larger at Phi = 0.779); docs/closures.md §1"},
    {"lengthwise_area", "string", "\"cosine\"", "", -HUGE_VAL, HUGE_VAL, "cosine|exact_mean",
     "A_par(theta): pi d^2/4 + d L_rod |cos theta| (the paper) or the exact mean over viewing directions normal to "
     "the slip, pi d^2/4 + d L_rod (2/pi) E(sin theta); docs/closures.md §1"},
};

const fluidbed_model_desc kHoelzerSommerfeld = sdk::describe<HoelzerSommerfeld>({
    "drag",
    "hoelzer_sommerfeld",
    "1.0.0",
    "Hölzer-Sommerfeld C_D with sphericity, lengthwise and crosswise sphericity; beta_isolated = 1/2 C_D rho_f "
    "(pi/4) d_v^2 |w|, times the voidage factor",
    "A. Hölzer, M. Sommerfeld, Powder Technol. 184 (2008) 361-365; Mema & Padding, Chem. Eng. Sci. X 8 (2020) "
    "100079, Eqs. 9-14",
    "any sphere or spherocylinder, Stokes to Newton regime (no fitted range given)",
    kHoelzerSommerfeldParams,
    std::size(kHoelzerSommerfeldParams),
    FLUIDBED_NEEDS_AXIS | FLUIDBED_NEEDS_FLUID_FRACTION | FLUIDBED_NEEDS_VOIDAGE_MODEL,
});

// --- sanjeevi_padding_sp ----------------------------------------------------------------------

class SanjeeviPaddingSp {
 public:
  SanjeeviPaddingSp(const nlohmann::json& params, const fluidbed_shape& shape)
      : kernel_(make_sanjeevi_padding_sp_drag(params, shape)) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const { evaluate_drag(kernel_, {true, true}, b, r); }

 private:
  cl::SanjeeviSingleParticleDrag kernel_;
};

const fluidbed_param_desc kSanjeeviSpParams[] = {
    voidage_desc(),
    reynolds_desc("\"superficial\""),
    {"coefficients", "object", "{}", "", -HUGE_VAL, HUGE_VAL, nullptr,
     "overrides of the Sanjeevi et al. 2018 coefficients: {\"phi0\": {\"a1\": .., \"a5\": ..}, \"phi90\": {..}} "
     "(Table 2, C_d,isol)"},
    allow_any_shape_desc(),
};

const fluidbed_model_desc kSanjeeviSp = sdk::describe<SanjeeviPaddingSp>({
    "drag",
    "sanjeevi_padding_sp",
    "1.0.0",
    "isolated AR-4 spherocylinder drag C_d,isol(0/90 deg) with sin^2 interpolation; beta_isolated = 1/2 C_D rho_f "
    "(pi/4) d_v^2 |w|, times the voidage factor",
    "S.K.P. Sanjeevi, J.A.M. Kuipers, J.T. Padding, Int. J. Multiphase Flow 106 (2018) 325-337 (Eq. 19, Table 2 "
    "of Mema & Padding 2020)",
    "0.1 <= Re <= 2000, AR-4 spherocylinder",
    kSanjeeviSpParams,
    std::size(kSanjeeviSpParams),
    FLUIDBED_NEEDS_AXIS | FLUIDBED_NEEDS_FLUID_FRACTION | FLUIDBED_NEEDS_VOIDAGE_MODEL,
});

// --- sanjeevi_padding_mp ----------------------------------------------------------------------

class SanjeeviPaddingMp {
 public:
  SanjeeviPaddingMp(const nlohmann::json& params, const fluidbed_shape& shape)
      : kernel_(make_sanjeevi_padding_mp_drag(params, shape)) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const { evaluate_drag(kernel_, {true, true}, b, r); }

 private:
  cl::SanjeeviMultiParticleDrag kernel_;
};

const fluidbed_param_desc kSanjeeviMpParams[] = {
    reynolds_desc("\"superficial\""),
    {"coefficients", "object", "{}", "", -HUGE_VAL, HUGE_VAL, nullptr,
     "overrides of Table 2: {\"phi0\": {\"a\"..\"g\", \"a1\"..\"a5\"}, \"phi90\": {..}} (e_90 = f_90 = 11.12 as "
     "printed are uncertain, docs/closures.md §4)"},
    allow_any_shape_desc(),
};

const fluidbed_model_desc kSanjeeviMp = sdk::describe<SanjeeviPaddingMp>({
    "drag",
    "sanjeevi_padding_mp",
    "1.0.0",
    "multi-particle AR-4 drag Fbar_D(Re, eps_s) with sin^2 orientation interpolation; beta = 3 pi mu_f d_v "
    "Fbar_D,phi s",
    "S.K.P. Sanjeevi, J.T. Padding, AIChE J. 66(6) (2020) e16951; Mema & Padding 2020, Eqs. 15-21, Table 2",
    "0.1 <= Re <= 1000, 0.1 <= eps_s <= 0.5, AR-4 spherocylinder",
    kSanjeeviMpParams,
    std::size(kSanjeeviMpParams),
    FLUIDBED_NEEDS_AXIS | FLUIDBED_NEEDS_FLUID_FRACTION,
});

// --- gidaspow ---------------------------------------------------------------------------------

class Gidaspow {
 public:
  Gidaspow(const nlohmann::json& params, const fluidbed_shape& shape) : kernel_(make_gidaspow_drag(params, shape)) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const { evaluate_drag(kernel_, {false, true}, b, r); }

 private:
  cl::GidaspowDrag kernel_;
};

const fluidbed_param_desc kGidaspowParams[] = {
    {"switch_fluid_fraction", "number", "0.8", "", 0.0, 1.0, nullptr,
     "Ergun below this fluid fraction, Wen-Yu at and above it; docs/closures.md §10"},
};

const fluidbed_model_desc kGidaspow = sdk::describe<Gidaspow>({
    "drag",
    "gidaspow",
    "1.0.0",
    "Gidaspow (Ergun below eps_f = 0.8, Wen-Yu above); beta = beta_cell V_p / eps_s, the Ergun fixed-bed pressure "
    "drop with the model-A pressure force",
    "D. Gidaspow, Multiphase Flow and Fluidization, Academic Press (1994); Ergun (1952); Wen & Yu (1966)",
    "spheres (other shapes use d_v and are counted as outside validity)",
    kGidaspowParams,
    std::size(kGidaspowParams),
    FLUIDBED_NEEDS_FLUID_FRACTION,
});

}  // namespace
}  // namespace fluidbed::standard

FLUIDBED_PLUGIN_MODELS(&fluidbed::standard::kHoelzerSommerfeld, &fluidbed::standard::kSanjeeviSp,
                       &fluidbed::standard::kSanjeeviMp, &fluidbed::standard::kGidaspow)
