// The model tables, parameter resolution and model instances (the loader is in loader.cpp).
#include "registry/registry.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>

#include "common/text.hpp"

namespace fluidbed {

std::string to_string(Family family) {
  switch (family) {
    case Family::drag:
      return "drag";
    case Family::lift:
      return "lift";
    case Family::torque:
      return "torque";
    case Family::voidage:
      return "voidage";
  }
  return "unknown";
}

std::optional<Family> family_from_string(std::string_view text) {
  if (text == "drag") return Family::drag;
  if (text == "lift") return Family::lift;
  if (text == "torque") return Family::torque;
  if (text == "voidage") return Family::voidage;
  return std::nullopt;
}

const std::vector<std::string>& family_names() {
  static const std::vector<std::string> names{"drag", "lift", "torque", "voidage"};
  return names;
}

namespace {

nlohmann::json bound_json(double v) {
  if (std::isinf(v)) return nullptr;
  return v;
}

std::vector<std::string> needs_names(std::uint32_t needs) {
  std::vector<std::string> out;
  if (needs & FLUIDBED_NEEDS_AXIS) out.emplace_back("axis");
  if (needs & FLUIDBED_NEEDS_FLUID_FRACTION) out.emplace_back("fluid_fraction");
  if (needs & FLUIDBED_NEEDS_REYNOLDS) out.emplace_back("reynolds");
  if (needs & FLUIDBED_NEEDS_VOIDAGE_MODEL) out.emplace_back("voidage_model");
  return out;
}

std::string format_range(double lo, double hi) {
  const std::string a = std::isinf(lo) ? "-inf" : shortest_text(lo);
  const std::string b = std::isinf(hi) ? "inf" : shortest_text(hi);
  return "[" + a + ", " + b + "]";
}

}  // namespace

nlohmann::json ParamSchema::to_json() const {
  nlohmann::json j{{"name", name},
                   {"type", type},
                   {"default", default_value},
                   {"units", units},
                   {"minimum", bound_json(minimum)},
                   {"maximum", bound_json(maximum)},
                   {"choices", choices},
                   {"doc", doc}};
  return j;
}

const ParamSchema* ModelInfo::param(const std::string& key) const {
  for (const auto& p : params)
    if (p.name == key) return &p;
  return nullptr;
}

std::string ModelInfo::label() const { return to_string(family) + " model '" + name + "'"; }

nlohmann::json ModelInfo::to_json() const {
  nlohmann::json parameters = nlohmann::json::array();
  for (const auto& p : params) parameters.push_back(p.to_json());
  return {{"family", to_string(family)}, {"name", name},         {"origin", origin},     {"version", version},
          {"summary", summary},          {"citation", citation}, {"validity", validity}, {"needs", needs_names(needs)},
          {"parameters", parameters}};
}

// --- ModelInstance ---------------------------------------------------------------------------

ModelInstance::~ModelInstance() {
  if (handle_ && info_->desc && info_->desc->destroy) info_->desc->destroy(handle_);
}

void ModelInstance::evaluate(const fluidbed_batch& batch, fluidbed_result& result) const {
  fluidbed_error error{};
  const std::uint64_t before = result.outside_validity;
  const int status = info_->desc->evaluate(handle_, &batch, &result, &error);
  if (status != FLUIDBED_OK) {
    error.message[sizeof(error.message) - 1] = '\0';
    throw RunError(info_->label() + " (" + info_->origin + "): " +
                   (error.message[0] ? std::string(error.message)
                                     : "evaluate failed without a message (status " + std::to_string(status) + ")"));
  }
  if (result.outside_validity >= before)
    outside_validity_.fetch_add(result.outside_validity - before, std::memory_order_relaxed);
  evaluated_.fetch_add(batch.count, std::memory_order_relaxed);
}

// --- ModelRegistry: tables -------------------------------------------------------------------

void ModelRegistry::add_model(std::shared_ptr<ModelInfo> model) { models_.push_back(std::move(model)); }

const ModelInfo* ModelRegistry::find(Family family, const std::string& name) const {
  for (const auto& m : models_)
    if (m->family == family && m->name == name) return m.get();
  return nullptr;
}

std::vector<std::string> ModelRegistry::names(Family family) const {
  std::vector<std::string> out;
  for (const auto& m : models_)
    if (m->family == family) out.push_back(m->name);
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<const ModelInfo*> ModelRegistry::models() const {
  std::vector<const ModelInfo*> out;
  for (const auto& m : models_) out.push_back(m.get());
  std::sort(out.begin(), out.end(), [](const ModelInfo* a, const ModelInfo* b) {
    if (a->family != b->family) return a->family < b->family;
    return a->name < b->name;
  });
  return out;
}

namespace {
std::string unknown_name_message(const std::string& what, const std::string& name,
                                 const std::vector<std::string>& valid) {
  const std::string guess = closest_match(name, valid);
  return "unknown " + what + " '" + name + "'" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
         "; valid: " + (valid.empty() ? std::string("none registered") : join(valid));
}
}  // namespace

const ModelInfo& ModelRegistry::require(Family family, const std::string& name, const std::string& where) const {
  if (const ModelInfo* m = find(family, name)) return *m;
  const std::string prefix = where.empty() ? "" : where + ": ";
  throw InputError(prefix + unknown_name_message(to_string(family) + " model", name, names(family)));
}

nlohmann::json ModelRegistry::describe(const ModelInfo& model) const {
  nlohmann::json j = model.to_json();
  if (model.needs_voidage_model()) {
    for (auto& p : j["parameters"])
      if (p["name"] == "voidage") p["choices"] = names(Family::voidage);
  }
  return j;
}

// --- parameter resolution --------------------------------------------------------------------

nlohmann::json ModelRegistry::resolve_params(const ModelInfo& model, const nlohmann::json& params,
                                             const std::string& where, ErrorList& errors) const {
  return resolve_params(
      model, params, [&](const std::string& key) { return key.empty() ? where : where + "/" + key; }, errors);
}

nlohmann::json ModelRegistry::resolve_params(const ModelInfo& model, const nlohmann::json& params,
                                             const ParamLocator& locate, ErrorList& errors) const {
  nlohmann::json out = nlohmann::json::object();
  if (!params.is_null() && !params.is_object()) {
    errors.add(locate("") + ": expected an object of parameters of " + model.label() + ", got " +
               json_value_description(params));
    return out;
  }
  std::vector<std::string> known;
  for (const auto& p : model.params) known.push_back(p.name);

  if (params.is_object()) {
    for (const auto& [key, value] : params.items()) {
      const ParamSchema* schema = model.param(key);
      if (!schema) {
        const std::string guess = closest_match(key, known);
        errors.add(locate(key) + ": unknown parameter '" + key + "' of " + model.label() +
                   (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                   "; valid: " + (known.empty() ? std::string("none (the model has no parameters)") : join(known)));
        continue;
      }
      const std::string at = locate(key);
      const std::string& type = schema->type;
      if (type == "number" || type == "integer") {
        if (!value.is_number()) {
          errors.add(at + ": expected " + (type == "number" ? "a number" : "an integer") + ", got " +
                     json_value_description(value));
          continue;
        }
        const double v = value.get<double>();
        if (type == "integer" && (v != std::floor(v) || std::fabs(v) > 9.0e15)) {
          errors.add(at + ": expected an integer, got " + json_value_description(value));
          continue;
        }
        if (v < schema->minimum || v > schema->maximum) {
          errors.add(at + ": " + shortest_text(v) + " is outside the allowed range " +
                     format_range(schema->minimum, schema->maximum) +
                     (schema->units.empty() ? "" : " " + schema->units));
          continue;
        }
        if (type == "integer")
          out[key] = static_cast<std::int64_t>(v);
        else
          out[key] = v;
      } else if (type == "boolean") {
        if (!value.is_boolean()) {
          errors.add(at + ": expected true or false, got " + json_value_description(value));
          continue;
        }
        out[key] = value;
      } else if (type == "string") {
        if (!value.is_string()) {
          errors.add(at + ": expected a string, got " + json_value_description(value));
          continue;
        }
        const std::string text = value.get<std::string>();
        if (key == "voidage" && model.needs_voidage_model()) {
          if (!find(Family::voidage, text)) {
            errors.add(at + ": " + unknown_name_message("voidage model", text, names(Family::voidage)));
            continue;
          }
        } else if (!schema->choices.empty() &&
                   std::find(schema->choices.begin(), schema->choices.end(), text) == schema->choices.end()) {
          const std::string guess = closest_match(text, schema->choices);
          errors.add(at + ": '" + text + "' is not a valid choice" +
                     (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; valid: " + join(schema->choices));
          continue;
        }
        out[key] = value;
      } else if (type == "object") {
        if (!value.is_object()) {
          errors.add(at + ": expected an object, got " + json_value_description(value));
          continue;
        }
        out[key] = value;  // its inner keys are the plugin's to check (at create)
      }
    }
  }
  // Defaults for everything not given.
  for (const auto& p : model.params) {
    if (out.contains(p.name) || (params.is_object() && params.contains(p.name))) continue;
    out[p.name] = p.default_value;
    if (p.name == "voidage" && model.needs_voidage_model() && p.default_value.is_string() &&
        !find(Family::voidage, p.default_value.get<std::string>())) {
      errors.add(locate("voidage") + ": the default voidage model '" + p.default_value.get<std::string>() + "' of " +
                 model.label() + " is not registered; give one of: " +
                 (names(Family::voidage).empty() ? std::string("none registered") : join(names(Family::voidage))));
    }
  }
  return out;
}

std::unique_ptr<ModelInstance> ModelRegistry::create(const ModelInfo& model, const nlohmann::json& resolved_params,
                                                     const fluidbed_shape& shape, const std::string& where) const {
  std::shared_ptr<const ModelInfo> info;
  for (const auto& m : models_)
    if (m.get() == &model) info = m;
  if (!info) throw InputError(model.label() + " does not belong to this registry");
  fluidbed_error error{};
  void* handle = nullptr;
  const std::string text = resolved_params.is_null() ? std::string("{}") : resolved_params.dump();
  const int status = model.desc->create(text.c_str(), &shape, &handle, &error);
  if (status != FLUIDBED_OK || !handle) {
    error.message[sizeof(error.message) - 1] = '\0';
    if (status == FLUIDBED_OK && handle == nullptr)
      std::snprintf(error.message, sizeof(error.message), "%s", "create returned no instance");
    if (status != FLUIDBED_OK && handle && model.desc->destroy) model.desc->destroy(handle);
    const std::string prefix = where.empty() ? "" : where + ": ";
    throw InputError(prefix + model.label() + " refused: " +
                     (error.message[0] ? std::string(error.message) : "create failed without a message"));
  }
  return std::make_unique<ModelInstance>(std::move(info), handle);
}

// --- process-wide registry -------------------------------------------------------------------

const ModelRegistry& plugin_registry() {
  static ModelRegistry registry;
  static std::vector<std::string> failures;
  static std::once_flag once;
  std::call_once(once, [] {
    failures = registry.load_all(ModelRegistry::default_search_path());
    if (registry.models().empty() && failures.empty()) {
      std::vector<std::string> where;
      for (const auto& p : ModelRegistry::default_search_path()) where.push_back(p.string());
      spdlog::warn("no closure plugins found (searched: {}); set FLUIDBED_PLUGIN_PATH",
                   where.empty() ? std::string("nothing") : join(where));
    }
  });
  if (!failures.empty()) throw InputError(failures);
  return registry;
}

nlohmann::json parse_value_text(const std::string& text) {
  // Strict JSON only (no comments); anything else is the literal string.
  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) return text;
  return value;
}

}  // namespace fluidbed
