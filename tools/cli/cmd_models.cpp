// `fluidbed models [--family F] [--json]`: the registered closure models. Text for people; --json
// for scripts: an array of objects with family, name, origin, version, summary, citation,
// validity, needs and parameters (the schema: name, type, default, units, minimum, maximum,
// choices, doc).
#include <iostream>

#include "args.hpp"
#include "commands.hpp"
#include "registry/registry.hpp"

namespace fluidbed::cli {

namespace {

std::optional<Family> family_option(const Args& args, const std::string& command) {
  const auto text = args.value("--family");
  if (!text) return std::nullopt;
  if (auto f = family_from_string(*text)) return f;
  const std::string guess = closest_match(*text, family_names());
  throw InputError("fluidbed " + command + " --family: unknown family '" + *text + "'" +
                   (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; valid: " + join(family_names()));
}

std::string parameter_line(const nlohmann::json& p) {
  std::string line =
      "    " + p["name"].get<std::string>() + " (" + p["type"].get<std::string>() + ", default " + p["default"].dump();
  if (!p["units"].get<std::string>().empty()) line += std::string(" ") + p["units"].get<std::string>();
  if (!p["choices"].empty()) {
    std::vector<std::string> c;
    for (const auto& x : p["choices"]) c.push_back(x.get<std::string>());
    line += "; " + join(c, " | ");
  }
  if (!p["minimum"].is_null() || !p["maximum"].is_null()) {
    line += "; range [" + (p["minimum"].is_null() ? std::string("-inf") : p["minimum"].dump()) + ", " +
            (p["maximum"].is_null() ? std::string("inf") : p["maximum"].dump()) + "]";
  }
  return line + "): " + p["doc"].get<std::string>();
}

}  // namespace

int cmd_models(const Tokens& tokens) {
  const ArgSpec spec{"models",
                     {{"--family", "drag|lift|torque|voidage", "only the models of this family"},
                      {"--json", "", "an array of model objects (family, name, origin, ..., parameters) on stdout"}},
                     0,
                     0,
                     "fluidbed models [--family drag|lift|torque|voidage] [--json]",
                     "Lists the registered closure models and their parameters.",
                     "",
                     "fluidbed models --family drag --json",
                     "0 success, 2 bad input (or a plugin that does not load)"};
  const Args args(spec, tokens);
  const auto family = family_option(args, "models");
  const ModelRegistry& registry = plugin_registry();

  nlohmann::json out = nlohmann::json::array();
  for (const ModelInfo* m : registry.models())
    if (!family || m->family == *family) out.push_back(registry.describe(*m));

  if (args.flag("--json")) {
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  for (const auto& m : out) {
    std::cout << m["family"].get<std::string>() << " " << m["name"].get<std::string>() << " "
              << m["version"].get<std::string>() << ": " << m["summary"].get<std::string>() << "\n";
    std::cout << "    from " << m["origin"].get<std::string>() << "\n";
    if (!m["citation"].get<std::string>().empty())
      std::cout << "    source: " << m["citation"].get<std::string>() << "\n";
    if (!m["validity"].get<std::string>().empty())
      std::cout << "    validity: " << m["validity"].get<std::string>() << "\n";
    for (const auto& p : m["parameters"]) std::cout << parameter_line(p) << "\n";
  }
  return 0;
}

}  // namespace fluidbed::cli
