// Models whose create or evaluate throw: the SDK turns the exception into a status and message.
#include <stdexcept>

#include "common_model.hpp"

namespace {
struct ThrowsInCreate {
  ThrowsInCreate(const nlohmann::json&, const fluidbed_shape&) {
    throw std::runtime_error("cannot build: deliberately broken");
  }
  void evaluate(const fluidbed_batch&, fluidbed_result&) const {}
};
struct ThrowsSomethingOdd {
  ThrowsSomethingOdd(const nlohmann::json&, const fluidbed_shape&) { throw 42; }
  void evaluate(const fluidbed_batch&, fluidbed_result&) const {}
};
struct ThrowsInEvaluate {
  ThrowsInEvaluate(const nlohmann::json&, const fluidbed_shape&) {}
  void evaluate(const fluidbed_batch& b, fluidbed_result&) const {
    throw std::runtime_error("evaluate failed at particle " + std::to_string(b.count - 1));
  }
};
const fluidbed_model_desc kCreate = fluidbed::sdk::describe<ThrowsInCreate>(
    {"drag", "test_throw_create", "1.0.0", "throws in create", "none", "any", nullptr, 0, 0});
const fluidbed_model_desc kOdd = fluidbed::sdk::describe<ThrowsSomethingOdd>(
    {"drag", "test_throw_int", "1.0.0", "throws an int in create", "none", "any", nullptr, 0, 0});
const fluidbed_model_desc kEvaluate = fluidbed::sdk::describe<ThrowsInEvaluate>(
    {"lift", "test_throw_evaluate", "1.0.0", "throws in evaluate", "none", "any", nullptr, 0, 0});
}  // namespace

FLUIDBED_PLUGIN_MODELS(&kCreate, &kOdd, &kEvaluate)
