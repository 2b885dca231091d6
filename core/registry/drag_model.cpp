#include "registry/drag_model.hpp"

#include <cmath>
#include <numbers>

namespace fluidbed {

DragModel::DragModel(const ModelRegistry& registry, const std::string& name, const nlohmann::json& params,
                     const fluidbed_shape& shape, const std::string& where) {
  const ModelInfo& info = registry.require(Family::drag, name, where + "/model");
  ErrorList errors;
  params_ = registry.resolve_params(info, params, where + "/params", errors);
  errors.throw_if_any();
  drag_ = registry.create(info, params_, shape, where);
  needs_ = info.needs;
  if (info.needs_voidage_model()) {
    const std::string voidage_name = params_.at("voidage").get<std::string>();
    const ModelInfo& v = registry.require(Family::voidage, voidage_name, where + "/params/voidage");
    ErrorList verrors;
    const nlohmann::json vparams =
        registry.resolve_params(v, nlohmann::json::object(), where + "/params/voidage", verrors);
    verrors.throw_if_any();
    voidage_ = registry.create(v, vparams, shape, where + "/params/voidage");
    needs_ |= v.needs;
  }
  // What the host fills in the batch; Re and the voidage model are handled here.
  needs_ &= ~(static_cast<std::uint32_t>(FLUIDBED_NEEDS_VOIDAGE_MODEL) | FLUIDBED_NEEDS_REYNOLDS);
}

std::string DragModel::describe() const {
  std::string text = drag_->info().name;
  if (voidage_) text += " x " + voidage_->info().name;
  return text;
}

void DragModel::evaluate(const fluidbed_batch& batch, double* beta, std::size_t beta_stride, double* reynolds,
                         std::size_t reynolds_stride) const {
  if (!voidage_) {
    fluidbed_result r{beta, beta_stride, reynolds, reynolds_stride, 0};
    drag_->evaluate(batch, r);
    return;
  }
  // The voidage model needs the drag's Re: use the caller's buffer, or a scratch one.
  std::vector<double> re_scratch;
  if (!reynolds) {
    re_scratch.resize(batch.count);
    reynolds = re_scratch.data();
    reynolds_stride = 1;
  }
  fluidbed_result r{beta, beta_stride, reynolds, reynolds_stride, 0};
  drag_->evaluate(batch, r);

  std::vector<double> factor(batch.count);
  fluidbed_batch vb = batch;
  vb.reynolds = reynolds;
  vb.reynolds_stride = reynolds_stride;
  fluidbed_result vr{factor.data(), 1, nullptr, 0, 0};
  voidage_->evaluate(vb, vr);
  for (std::size_t i = 0; i < batch.count; ++i) beta[i * beta_stride] *= factor[i];
}

Hydrodynamics Hydrodynamics::from_json(const ModelRegistry& registry, const nlohmann::json& block,
                                       const fluidbed_shape& shape, const std::string& where) {
  Hydrodynamics h;
  if (block.is_null()) return h;
  if (!block.is_object()) throw InputError(where + ": expected an object with drag, lift and torque");
  auto entry = [&](const char* family) -> const nlohmann::json* {
    if (!block.contains(family) || block.at(family).is_null()) return nullptr;
    const nlohmann::json& e = block.at(family);
    if (!e.is_object() || !e.contains("model") || !e.at("model").is_string())
      throw InputError(where + "/" + family + ": expected {\"model\": name, \"params\": {...}} or null");
    return &e;
  };
  auto params_of = [](const nlohmann::json& e) {
    return e.contains("params") ? e.at("params") : nlohmann::json::object();
  };
  if (const auto* e = entry("drag"))
    h.drag.emplace(registry, e->at("model").get<std::string>(), params_of(*e), shape, where + "/drag");
  for (auto [family, slot] : {std::pair{Family::lift, &h.lift}, std::pair{Family::torque, &h.torque}}) {
    const std::string key = to_string(family);
    if (const auto* e = entry(key.c_str())) {
      const std::string at = where + "/" + key;
      const ModelInfo& info = registry.require(family, e->at("model").get<std::string>(), at + "/model");
      ErrorList errors;
      const nlohmann::json p = registry.resolve_params(info, params_of(*e), at + "/params", errors);
      errors.throw_if_any();
      *slot = registry.create(info, p, shape, at);
    }
  }
  return h;
}

std::uint32_t Hydrodynamics::needs() const noexcept {
  std::uint32_t n = drag ? drag->needs() : 0u;
  if (lift) n |= lift->info().needs;
  if (torque) n |= torque->info().needs;
  return n & ~(static_cast<std::uint32_t>(FLUIDBED_NEEDS_VOIDAGE_MODEL) | FLUIDBED_NEEDS_REYNOLDS);
}

double incidence_angle_deg(const double* u, const double* w) noexcept {
  const double cx = u[1] * w[2] - u[2] * w[1];
  const double cy = u[2] * w[0] - u[0] * w[2];
  const double cz = u[0] * w[1] - u[1] * w[0];
  const double along = std::fabs(u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), along) * 180.0 / std::numbers::pi;
}

}  // namespace fluidbed
