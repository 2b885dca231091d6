// SPDX-License-Identifier: MIT
//
// fluidbed_standard_voidage: the voidage corrections an isolated-particle drag law composes with
// (docs/closures.md §2, §9). The host evaluates the voidage model named by the drag model's "voidage"
// parameter on the same batch (inputs: the drag model's Re and eps_f) and multiplies beta by f.
//   di_felice  f = eps_f^(2 - chi(Re))
//   none       f = 1
#include "standard_models.hpp"

namespace fluidbed::standard {
namespace {

class DiFelice {
 public:
  DiFelice(const nlohmann::json& params, const fluidbed_shape& shape)
      : kernel_(make_di_felice_voidage(params, shape)) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const { evaluate_voidage(kernel_, b, r); }

 private:
  cl::DiFeliceVoidage kernel_;
};

const fluidbed_model_desc kDiFelice = sdk::describe<DiFelice>({
    "voidage",
    "di_felice",
    "1.0.0",
    "Di Felice voidage factor f = eps_f^(2 - chi), chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)",
    "R. Di Felice, Int. J. Multiphase Flow 20 (1994) 153-159; Mema & Padding 2020, Eqs. 9-10",
    "1e-2 <= Re <= 1e4 (Di Felice's data)",
    nullptr,
    0,
    FLUIDBED_NEEDS_REYNOLDS | FLUIDBED_NEEDS_FLUID_FRACTION,
});

class NoVoidage {
 public:
  NoVoidage(const nlohmann::json& params, const fluidbed_shape& shape) {
    check_keys(params, {});
    particle_shape(shape);
  }
  void evaluate(const fluidbed_batch& b, fluidbed_result& r) const {
    if (b.count == 0) return;
    if (!r.value) fail("result: value (factor) is NULL");
    for (std::size_t i = 0; i < b.count; ++i) *sdk::at(r.value, r.value_stride, i) = 1.0;
  }
};

const fluidbed_model_desc kNoVoidage = sdk::describe<NoVoidage>({
    "voidage",
    "none",
    "1.0.0",
    "no voidage correction: f = 1 (the isolated-particle drag as it is)",
    "docs/closures.md §9",
    "any",
    nullptr,
    0,
    0,
});

}  // namespace
}  // namespace fluidbed::standard

FLUIDBED_PLUGIN_MODELS(&fluidbed::standard::kDiFelice, &fluidbed::standard::kNoVoidage)
