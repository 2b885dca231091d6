// docs/case-reference.md, generated from the schema so that the docs and the validator share one source.
#include <sstream>

#include "case/case.hpp"

namespace fluidbed {

namespace {

using ojson = nlohmann::ordered_json;

std::string cell(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string type_text(const ojson& node) {
  if (!node.contains("type")) return "any";
  const ojson& t = node.at("type");
  std::string base;
  std::vector<std::string> names;
  if (t.is_string())
    names.push_back(t.get<std::string>());
  else
    for (const auto& x : t) names.push_back(x.get<std::string>());
  for (auto& n : names) {
    if (n == "array" && node.contains("items")) {
      const std::string item = type_text(node.at("items"));
      n = node.contains("length") ? "[" + std::to_string(node.at("length").get<int>()) + "] " + item
                                  : "array of " + item;
    }
  }
  return join(names, " or ");
}

std::string allowed_text(const ojson& node) {
  std::vector<std::string> parts;
  const ojson& n = node.contains("items") && !node.contains("minimum") && !node.contains("exclusive_minimum")
                       ? node.at("items")
                       : node;
  if (n.contains("exclusive_minimum")) parts.push_back("> " + n.at("exclusive_minimum").dump());
  if (n.contains("minimum")) parts.push_back(">= " + n.at("minimum").dump());
  if (n.contains("exclusive_maximum")) parts.push_back("< " + n.at("exclusive_maximum").dump());
  if (n.contains("maximum")) parts.push_back("<= " + n.at("maximum").dump());
  if (node.contains("enum")) {
    std::vector<std::string> choices;
    for (const auto& c : node.at("enum")) choices.push_back(std::string("`") + c.get<std::string>() + "`");
    parts.push_back(join(choices, ", "));
  }
  if (node.contains("format") && node.at("format") == "path")
    parts.push_back("path, relative to the file that sets it");
  if (node.contains("registry_family"))
    parts.push_back("a registered " + node.at("registry_family").get<std::string>() + " model");
  return join(parts, ", ");
}

std::string default_text(const ojson& node) {
  if (node.contains("required") && node.at("required").get<bool>()) return "**required**";
  if (node.contains("default_doc")) return node.at("default_doc").get<std::string>();
  if (node.contains("default")) return "`" + node.at("default").dump() + "`";
  return "—";
}

void rows(const ojson& node, const std::string& pointer, std::ostringstream& out) {
  if (!pointer.empty()) {
    const bool fixed = node.contains("fixed") && node.at("fixed").get<bool>();
    out << "| `" << pointer << "`" << (fixed ? " *fixed*" : "") << " | " << cell(type_text(node)) << " | "
        << cell(default_text(node)) << " | " << cell(node.value("units", "")) << " | " << cell(allowed_text(node))
        << " | " << cell(node.value("doc", "")) << " |\n";
  }
  if (node.contains("properties"))
    for (const auto& [key, sub] : node.at("properties").items()) rows(sub, pointer + "/" + key, out);
  if (node.contains("items") && node.at("items").contains("properties")) rows(node.at("items"), pointer + "/*", out);
}

}  // namespace

std::string case_reference_markdown() {
  const ojson& schema = case_schema();
  std::ostringstream out;
  out << "# Case reference\n\n"
      << "<!-- Generated from core/case/schema.json by `fluidbed check --print-reference`; do not edit by hand. -->\n\n"
      << schema.value("doc", "") << "\n\n"
      << "Every key of a case file, as the validator reads it: type, default, units, allowed values. Keys marked "
         "*fixed* are addressed by pointer from sweeps and scripts (docs/design.md §3) and never move. `/a/*/b` is key "
         "`b` "
         "of every element of the array `/a`. A default written `= /x/y` is the value of that key. Unknown keys are "
         "errors. `fluidbed check CASE.json --print-merged` prints a case with every default filled in.\n\n"
      << "| pointer | type | default | units | allowed | meaning |\n"
      << "|---|---|---|---|---|---|\n";
  rows(schema, "", out);
  out << "\nRules across keys (checked by `fluidbed check`): `/time/cfd_step` is an integer multiple of "
         "`/time/dem_step`; output intervals and `/time/end` are at least one DEM step; a spherocylinder needs "
         "`/particles/length` > `/particles/diameter`, a sphere has no other length; a particle is smaller than the "
         "column; a case with particles has `/particles/initial` with `file`, `generate` (with `file` as its cache) or "
         "`list` (as many as `/particles/count`, and without `file`/`generate`); a `file` without `generate` must "
         "exist; "
         "`region_min` < `region_max`; `/hydrodynamics/*/model` is a registered model of its family, its `params` "
         "follow the model's schema (`fluidbed models --family F`), and the model accepts the particle shape.\n";
  return out.str();
}

}  // namespace fluidbed
