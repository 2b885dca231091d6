#include "case/json_schema.hpp"

#include <string>

#include "case/case.hpp"

namespace fluidbed {
namespace {

using ojson = nlohmann::ordered_json;

// The description: the key's doc, its units, and what the JSON Schema cannot say.
std::string description(const ojson& node) {
  std::string d = node.value("doc", "");
  if (node.contains("units")) d += (d.empty() ? "" : " ") + std::string("[") + node["units"].get<std::string>() + "]";
  if (node.contains("default_from"))
    d += " Default: the value of " + node["default_from"].get<std::string>() + ".";
  else if (node.contains("default_doc"))
    d += " Default: " + node["default_doc"].get<std::string>() + ".";
  if (node.value("format", "") == "path") d += " A path relative to the file that sets it.";
  return d;
}

// A model's parameters (ModelRegistry::describe) as the properties of its params object.
ojson params_schema(const nlohmann::json& parameters) {
  ojson props = ojson::object();
  for (const auto& p : parameters) {
    ojson s = ojson::object();
    const std::string type = p.value("type", "");
    if (type == "number" || type == "integer" || type == "boolean" || type == "string" || type == "object")
      s["type"] = type;
    std::string d = p.value("doc", "");
    if (!p.value("units", "").empty()) d += " [" + p["units"].get<std::string>() + "]";
    s["description"] = d;
    if (!p["default"].is_null()) s["default"] = p["default"];
    if (p["minimum"].is_number()) s["minimum"] = p["minimum"];
    if (p["maximum"].is_number()) s["maximum"] = p["maximum"];
    if (!p["choices"].empty()) s["enum"] = p["choices"];
    props[p.value("name", "")] = s;
  }
  return props;
}

// One schema.json node as JSON Schema. `patch`: the form for a file with `extends` (no required
// keys; any value may be null, which removes the key).
ojson convert(const ojson& node, bool patch, const ModelRegistry* registry) {
  ojson s = ojson::object();
  const std::string d = description(node);
  if (!d.empty()) s["description"] = d;
  if (node.contains("type") && node["type"] != "any") s["type"] = node["type"];
  if (node.contains("default")) s["default"] = node["default"];
  for (const auto& [from, to] : {std::pair<const char*, const char*>{"minimum", "minimum"},
                                 {"maximum", "maximum"},
                                 {"exclusive_minimum", "exclusiveMinimum"},
                                 {"exclusive_maximum", "exclusiveMaximum"},
                                 {"enum", "enum"}})
    if (node.contains(from)) s[to] = node[from];
  if (node.contains("items")) s["items"] = convert(node["items"], false, registry);
  if (node.contains("length")) s["minItems"] = s["maxItems"] = node["length"];
  if (node.contains("min_length")) s["minItems"] = node["min_length"];
  if (node.contains("properties")) {
    ojson props = ojson::object();
    ojson required = ojson::array();
    for (const auto& [key, child] : node["properties"].items()) {
      props[key] = convert(child, patch, registry);
      if (child.value("required", false)) required.push_back(key);
    }
    s["properties"] = props;
    if (!patch && !required.empty()) s["required"] = required;
    s["additionalProperties"] = node.value("additional_properties", false);
  }
  if (registry && node.contains("registry_family")) {
    const auto family = family_from_string(node["registry_family"].get<std::string>());
    if (family && s.contains("properties")) {
      const auto names = registry->names(*family);
      s["properties"]["model"]["enum"] = names;
      ojson cases = ojson::array();
      for (const auto& name : names) {
        const ModelInfo* m = registry->find(*family, name);
        ojson then = ojson::object();
        then["properties"]["params"]["properties"] = params_schema(registry->describe(*m)["parameters"]);
        then["properties"]["params"]["additionalProperties"] = false;
        ojson rule = ojson::object();
        rule["if"]["properties"]["model"]["const"] = name;
        rule["if"]["required"] = ojson::array({"model"});
        rule["then"] = then;
        cases.push_back(rule);
      }
      if (!cases.empty()) s["allOf"] = cases;
    }
  }
  if (patch && s.contains("type") && s["type"] != "null") {
    // null removes the key (RFC 7386): allowed everywhere in a patch
    ojson types = s["type"].is_array() ? s["type"] : ojson::array({s["type"]});
    if (std::find(types.begin(), types.end(), "null") == types.end()) types.push_back("null");
    s["type"] = types;
    if (s.contains("enum") && std::find(s["enum"].begin(), s["enum"].end(), nullptr) == s["enum"].end())
      s["enum"].push_back(nullptr);
  }
  return s;
}

}  // namespace

nlohmann::ordered_json case_json_schema(const ModelRegistry* registry) {
  const ojson& root = case_schema();
  ojson complete = convert(root, false, registry);
  ojson patch = convert(root, true, registry);
  patch["type"] = "object";  // the file itself is an object, never null
  patch["required"] = ojson::array({"extends"});
  for (ojson* s : {&complete, &patch}) s->erase("description");

  ojson out = ojson::object();
  out["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  out["$id"] = "urn:fluidbed:case";
  out["title"] = "fluidbed case";
  out["description"] = description(root) +
                       " Generated by `fluidbed check --print-json-schema` from core/case/schema.json; rules that "
                       "span several keys are checked by `fluidbed check` only.";
  out["$defs"]["case"] = complete;
  out["$defs"]["patch"] = patch;
  out["if"]["required"] = ojson::array({"extends"});
  out["then"]["$ref"] = "#/$defs/patch";
  out["else"]["$ref"] = "#/$defs/case";
  return out;
}

}  // namespace fluidbed
