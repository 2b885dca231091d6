// Case loading: JSON with line/column errors, extends chains, --set, schema validation and defaults.
#include "case/case.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <functional>
#include <cmath>
#include <numbers>
#include <limits>
#include <set>
#include <sstream>

#include "common/files.hpp"
#include "common/text.hpp"
#include "registry/drag_model.hpp"
#include "registry/registry.hpp"

namespace fluidbed {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

const char* case_schema_text();  // generated: schema_embed.cpp

namespace {

const std::string kDefaultSource = "default";
const std::string kSetSource = "--set";

// --- small helpers -------------------------------------------------------------------------------

bool is_ancestor_or_self(const std::string& ancestor, const std::string& pointer) {
  if (ancestor.empty()) return true;
  return pointer == ancestor || (pointer.size() > ancestor.size() &&
                                 pointer.compare(0, ancestor.size(), ancestor) == 0 && pointer[ancestor.size()] == '/');
}

using Provenance = std::map<std::string, std::string>;

void erase_below(Provenance& prov, const std::string& pointer) {
  for (auto it = prov.lower_bound(pointer); it != prov.end() && is_ancestor_or_self(pointer, it->first);)
    it = prov.erase(it);
}

std::string child(const std::string& pointer, const std::string& key) {
  return (json::json_pointer(pointer) / key).to_string();
}
std::string child(const std::string& pointer, std::size_t index) {
  return (json::json_pointer(pointer) / index).to_string();
}

//! RFC 7386 merge that records, for every value the patch sets, which source set it.
void merge_tracked(json& target, const json& patch, const std::string& pointer, const std::string& source,
                   Provenance& prov) {
  if (!patch.is_object()) {
    target = patch;
    erase_below(prov, pointer);
    prov[pointer] = source;
    return;
  }
  if (!target.is_object()) {
    target = json::object();
    erase_below(prov, pointer);
    prov[pointer] = source;
  }
  for (const auto& [key, value] : patch.items()) {
    const std::string at = child(pointer, key);
    if (value.is_null()) {
      target.erase(key);
      erase_below(prov, at);
    } else {
      merge_tracked(target[key], value, at, source, prov);
    }
  }
}

// --- JSON parsing with locations -----------------------------------------------------------------

struct Frame {
  bool is_array = false;
  std::size_t index = 0;
  std::string key;
  std::set<std::string> keys;
};

std::string frames_pointer(const std::vector<Frame>& frames) {
  json::json_pointer p;
  for (const auto& f : frames) {
    if (f.is_array)
      p /= f.index;
    else if (!f.key.empty() || !f.keys.empty())
      p /= f.key;
  }
  return p.to_string();
}

}  // namespace

json parse_json_text(const std::string& text, const std::string& name) {
  std::vector<Frame> frames;
  std::vector<std::string> duplicates;
  auto callback = [&](int /*depth*/, json::parse_event_t event, json& parsed) {
    switch (event) {
      case json::parse_event_t::object_start:
        frames.push_back(Frame{false, 0, {}, {}});
        break;
      case json::parse_event_t::array_start:
        frames.push_back(Frame{true, 0, {}, {}});
        break;
      case json::parse_event_t::key: {
        Frame& f = frames.back();
        const std::string key = parsed.get<std::string>();
        f.key = key;
        if (!f.keys.insert(key).second)
          duplicates.push_back(name + ": " + frames_pointer(frames) + ": duplicate key '" + key + "'");
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        frames.pop_back();
        if (!frames.empty() && frames.back().is_array) ++frames.back().index;
        break;
      case json::parse_event_t::value:
        if (!frames.empty() && frames.back().is_array) ++frames.back().index;
        break;
    }
    return true;
  };
  // "line L, column C" of a 0-based byte offset.
  const auto position = [&](std::size_t pos) {
    pos = std::min(pos, text.size());
    const std::size_t line =
        1 + static_cast<std::size_t>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
    const std::size_t last_newline = pos == 0 ? std::string::npos : text.rfind('\n', pos - 1);
    const std::size_t column = last_newline == std::string::npos ? pos + 1 : pos - last_newline;
    return "line " + std::to_string(line) + ", column " + std::to_string(column);
  };
  json doc;
  try {
    doc = json::parse(text, callback, /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const json::parse_error& e) {
    // e.byte is 1-based and points at the character that failed (one past the end for a truncated file).
    // nlohmann's text: "[json.exception.parse_error.101] parse error at line L, column C: <what>"; keep <what>.
    std::string what = e.what();
    if (const auto at = what.find("parse error"); at != std::string::npos) {
      if (const auto colon = what.find(": ", at); colon != std::string::npos) what = what.substr(colon + 2);
    }
    throw InputError(name + ": " + position(e.byte > 0 ? e.byte - 1 : 0) + ": " + what);
  } catch (const json::out_of_range& e) {
    // A number beyond a double ("1e999"): nlohmann names the literal but not where it is.
    std::string literal, what = e.what();
    if (const auto q = what.find('\''); q != std::string::npos)
      literal = what.substr(q + 1, what.find('\'', q + 1) - q - 1);
    const std::size_t at = literal.empty() ? std::string::npos : text.find(literal);
    throw InputError(name + ": " + (at == std::string::npos ? std::string("somewhere") : position(at)) +
                     ": the number " + (literal.empty() ? std::string("") : literal + " ") +
                     "is beyond the range of a double (about 1.8e308); infinite values are not allowed");
  }
  if (!duplicates.empty()) throw InputError(duplicates);
  return doc;
}

void merge_patch(json& target, const json& patch) {
  Provenance ignored;
  merge_tracked(target, patch, "", "", ignored);
}

std::pair<json::json_pointer, json> parse_override(const std::string& text) {
  const auto eq = text.find('=');
  const std::string hint = "; expected /json/pointer=value, e.g. /fluid/inlet/u_over_umf=2.3";
  if (eq == std::string::npos) throw InputError("--set '" + text + "': no '='" + hint);
  const std::string pointer = text.substr(0, eq);
  if (pointer.empty() || pointer[0] != '/')
    throw InputError("--set '" + text + "': '" + pointer + "' is not a JSON pointer" + hint);
  json::json_pointer p;
  try {
    p = json::json_pointer(pointer);
  } catch (const json::exception& e) {
    throw InputError("--set '" + text + "': '" + pointer + "' is not a valid JSON pointer" + hint);
  }
  return {p, parse_value_text(text.substr(eq + 1))};
}

// --- Case -------------------------------------------------------------------------------------

Case::Case(nlohmann::json merged, fs::path file, std::map<std::string, std::string> provenance,
           std::vector<fs::path> sources)
    : json_(std::move(merged)),
      file_(std::move(file)),
      provenance_(std::move(provenance)),
      sources_(std::move(sources)) {}

namespace {
nlohmann::json::json_pointer pointer_of(const std::string& pointer, const std::string& file) {
  try {
    return nlohmann::json::json_pointer(pointer);
  } catch (const nlohmann::json::exception&) {
    throw InputError(file + ": '" + pointer + "' is not a JSON pointer");
  }
}
}  // namespace

bool Case::has(const std::string& pointer) const {
  const auto p = pointer_of(pointer, file_.string());
  return json_.contains(p) && !json_.at(p).is_null();
}

const nlohmann::json& Case::at(const std::string& pointer) const {
  const auto p = pointer_of(pointer, file_.string());
  if (!json_.contains(p)) throw InputError(where(pointer) + ": missing");
  return json_.at(p);
}

double Case::number(const std::string& pointer) const {
  const nlohmann::json& v = at(pointer);
  if (!v.is_number())
    throw InputError(where(pointer) + ": expected a number, got " + json_value_description_with_length(v));
  return v.get<double>();
}

std::int64_t Case::integer(const std::string& pointer) const {
  const nlohmann::json& v = at(pointer);
  if (!v.is_number_integer())
    throw InputError(where(pointer) + ": expected an integer, got " + json_value_description_with_length(v));
  return v.get<std::int64_t>();
}

bool Case::flag(const std::string& pointer) const {
  const nlohmann::json& v = at(pointer);
  if (!v.is_boolean())
    throw InputError(where(pointer) + ": expected true or false, got " + json_value_description_with_length(v));
  return v.get<bool>();
}

std::string Case::string(const std::string& pointer) const {
  const nlohmann::json& v = at(pointer);
  if (!v.is_string())
    throw InputError(where(pointer) + ": expected a string, got " + json_value_description_with_length(v));
  return v.get<std::string>();
}

Vec3 Case::vec3(const std::string& pointer) const {
  const nlohmann::json& v = at(pointer);
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    throw InputError(where(pointer) + ": expected three numbers, got " + json_value_description_with_length(v));
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

std::string Case::source_of(const std::string& pointer) const {
  std::string p = pointer;
  while (true) {
    if (auto it = provenance_.find(p); it != provenance_.end()) return it->second;
    if (p.empty()) return kDefaultSource;
    p = p.substr(0, p.rfind('/'));
  }
}

std::string Case::where(const std::string& pointer) const {
  const std::string source = source_of(pointer);
  return (source == kDefaultSource ? file_.string() : source) + ": " + pointer;
}

fs::path Case::path_of(const std::string& pointer) const {
  const fs::path value = string(pointer);
  if (value.is_absolute()) return value.lexically_normal();
  const std::string source = source_of(pointer);
  fs::path base;
  if (source == kSetSource) {
    base = fs::current_path();
  } else {
    base = fs::path(source == kDefaultSource ? file_ : fs::path(source)).parent_path();
    if (base.is_relative()) base = fs::current_path() / base;
  }
  return (base / value).lexically_normal();
}

// --- schema ---------------------------------------------------------------------------------------

const ojson& case_schema() {
  static const ojson schema = ojson::parse(case_schema_text());
  return schema;
}

namespace {

std::vector<std::string> schema_types(const ojson& node) {
  if (!node.contains("type")) return {"any"};
  const ojson& t = node.at("type");
  if (t.is_string()) return {t.get<std::string>()};
  std::vector<std::string> out;
  for (const auto& x : t) out.push_back(x.get<std::string>());
  return out;
}

bool matches_type(const json& v, const std::string& type) {
  if (type == "any") return true;
  if (type == "number") return v.is_number();
  if (type == "integer")
    return v.is_number_integer() ||
           (v.is_number_float() && std::isfinite(v.get<double>()) && v.get<double>() == std::floor(v.get<double>()) &&
            std::fabs(v.get<double>()) <= 9.0e15);
  if (type == "boolean") return v.is_boolean();
  if (type == "string") return v.is_string();
  if (type == "array") return v.is_array();
  if (type == "object") return v.is_object();
  if (type == "null") return v.is_null();
  return false;
}

std::string types_text(const std::vector<std::string>& types) {
  std::vector<std::string> words;
  for (const auto& t : types) {
    if (t == "number")
      words.emplace_back("a number");
    else if (t == "integer")
      words.emplace_back("an integer");
    else if (t == "boolean")
      words.emplace_back("true or false");
    else if (t == "string")
      words.emplace_back("a string");
    else if (t == "array")
      words.emplace_back("an array");
    else if (t == "object")
      words.emplace_back("an object");
    else if (t == "null")
      words.emplace_back("null");
    else
      words.push_back(t);
  }
  return join(words, " or ");
}

json to_json(const ojson& o) { return json::parse(o.dump()); }

//! Validates `value` at `pointer` against `node`, filling defaults into objects.
class Validator {
 public:
  Validator(const Provenance& prov, const std::string& top_file, ErrorList& errors)
      : prov_(prov), top_(top_file), errors_(errors) {}

  std::string located(const std::string& source, const std::string& pointer) const {
    const std::string file = source.empty() ? top_ : source;
    return pointer.empty() ? file : file + ": " + pointer;
  }

  //! "<file that set it>: <pointer>" ("<file>" alone for the whole document).
  std::string where(const std::string& pointer) const {
    std::string p = pointer;
    while (true) {
      if (auto it = prov_.find(p); it != prov_.end()) return located(it->second, pointer);
      if (p.empty()) return located(top_, pointer);
      p = p.substr(0, p.rfind('/'));
    }
  }

  void validate(json& value, const ojson& node, const std::string& pointer) {
    const auto types = schema_types(node);
    bool ok = false;
    for (const auto& t : types) ok = ok || matches_type(value, t);
    if (!ok) {
      errors_.add(where(pointer) + ": expected " + types_text(types) + ", got " +
                  json_value_description_with_length(value));
      return;
    }
    if (value.is_null()) return;
    if (value.is_number()) {
      check_number(value, node, pointer,
                   std::find(types.begin(), types.end(), "integer") != types.end() &&
                       std::find(types.begin(), types.end(), "number") == types.end());
    } else if (value.is_string()) {
      check_string(value, node, pointer);
    } else if (value.is_array()) {
      check_array(value, node, pointer);
    } else if (value.is_object()) {
      check_object(value, node, pointer);
    }
  }

  //! Fills an absent key from its schema default; returns whether it did.
  bool fill_default(json& object, const std::string& key, const ojson& node, const std::string& pointer) {
    if (!node.contains("default")) return false;
    object[key] = to_json(node.at("default"));
    if (object[key].is_object()) check_object(object[key], node, pointer);  // its own defaults
    return true;
  }

 private:
  void check_number(json& value, const ojson& node, const std::string& pointer, bool integer) {
    const double v = value.get<double>();
    if (integer && !value.is_number_integer()) value = static_cast<std::int64_t>(v);
    const std::string units = node.contains("units") ? std::string(" ") + node.at("units").get<std::string>() : "";
    auto fail = [&](const std::string& rule) {
      errors_.add(where(pointer) + ": " + shortest_text(v) + units + " is out of range; must be " + rule);
    };
    if (node.contains("minimum") && v < node.at("minimum").get<double>())
      fail(">= " + shortest_text(node.at("minimum").get<double>()) + units);
    else if (node.contains("exclusive_minimum") && v <= node.at("exclusive_minimum").get<double>())
      fail("> " + shortest_text(node.at("exclusive_minimum").get<double>()) + units);
    else if (node.contains("maximum") && v > node.at("maximum").get<double>())
      fail("<= " + shortest_text(node.at("maximum").get<double>()) + units);
    else if (node.contains("exclusive_maximum") && v >= node.at("exclusive_maximum").get<double>())
      fail("< " + shortest_text(node.at("exclusive_maximum").get<double>()) + units);
  }

  void check_string(const json& value, const ojson& node, const std::string& pointer) {
    if (!node.contains("enum")) return;
    std::vector<std::string> choices;
    for (const auto& c : node.at("enum")) choices.push_back(c.get<std::string>());
    const std::string text = value.get<std::string>();
    if (std::find(choices.begin(), choices.end(), text) != choices.end()) return;
    const std::string guess = closest_match(text, choices);
    errors_.add(where(pointer) + ": '" + text + "' is not a valid choice" +
                (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; valid: " + join(choices));
  }

  void check_array(json& value, const ojson& node, const std::string& pointer) {
    if (node.contains("length") && value.size() != node.at("length").get<std::size_t>()) {
      errors_.add(where(pointer) + ": expected " + std::to_string(node.at("length").get<std::size_t>()) +
                  " values, got " + std::to_string(value.size()));
      return;
    }
    if (node.contains("min_length") && value.size() < node.at("min_length").get<std::size_t>()) {
      errors_.add(where(pointer) + ": expected at least " + std::to_string(node.at("min_length").get<std::size_t>()) +
                  " values, got " + std::to_string(value.size()));
      return;
    }
    if (node.contains("items"))
      for (std::size_t i = 0; i < value.size(); ++i) validate(value[i], node.at("items"), child(pointer, i));
  }

  void check_object(json& value, const ojson& node, const std::string& pointer) {
    const bool free = node.contains("additional_properties") && node.at("additional_properties").get<bool>();
    static const ojson kNoProperties = ojson::object();
    const ojson& props = node.contains("properties") ? node.at("properties") : kNoProperties;
    std::vector<std::string> known;
    for (const auto& [k, v] : props.items()) known.push_back(k);
    // Unknown keys and the values of known ones.
    for (auto& [key, v] : value.items()) {
      const std::string at = child(pointer, key);
      if (props.contains(key)) {
        validate(v, props.at(key), at);
      } else if (!free) {
        const std::string guess = closest_match(key, known);
        errors_.add(where(at) + ": unknown key '" + key + "'" +
                    (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                    "; valid: " + (known.empty() ? std::string("none") : join(known)));
      }
    }
    // Required keys and defaults.
    for (const auto& [key, sub] : props.items()) {
      if (value.contains(key)) continue;
      const std::string at = child(pointer, key);
      if (sub.contains("required") && sub.at("required").get<bool>()) {
        errors_.add(where(pointer) + ": missing required key '" + key + "'" +
                    (sub.contains("doc") ? " (" + sub.at("doc").get<std::string>() + ")" : ""));
        continue;
      }
      fill_default(value, key, sub, at);
    }
  }

  const Provenance& prov_;
  std::string top_;
  ErrorList& errors_;
};

//! Fills the keys whose default is another key's value (default_from), after everything else.
void fill_default_from(json& value, const ojson& node, json& root) {
  if (!value.is_object() || !node.contains("properties")) return;
  for (const auto& [key, sub] : node.at("properties").items()) {
    if (value.contains(key)) {
      fill_default_from(value[key], sub, root);
    } else if (sub.contains("default_from")) {
      const json::json_pointer from(sub.at("default_from").get<std::string>());
      if (root.contains(from)) value[key] = root.at(from);
    }
  }
}

//! Keys with a plain default that `value` lacks, filled in (below objects that exist); their pointers into `filled`.
//! A key whose absence meant other behaviour than its default (`absent_in_older_runs`, e.g. the open
//! top before /domain/top) gets that value instead.
void fill_absent_defaults(json& value, const ojson& node, const std::string& pointer,
                          std::vector<std::string>& filled) {
  if (!value.is_object() || !node.contains("properties")) return;
  for (const auto& [key, sub] : node.at("properties").items()) {
    const std::string at = pointer + "/" + key;
    if (value.contains(key)) {
      fill_absent_defaults(value[key], sub, at, filled);
    } else if (sub.contains("absent_in_older_runs")) {  // the behaviour of the builds before the key
      value[key] = json::parse(sub.at("absent_in_older_runs").dump());
      filled.push_back(at);
    } else if (sub.contains("default") && !sub.at("default").is_object()) {
      value[key] = json::parse(sub.at("default").dump());
      filled.push_back(at);
    }
  }
}

// --- loading the extends chain ----------------------------------------------------------------------

struct Layer {
  std::string name;  //!< file as displayed
  json document;     //!< without "extends"
};

void collect_layers(const fs::path& file, std::vector<Layer>& layers, std::vector<fs::path>& stack,
                    std::vector<fs::path>& sources) {
  const std::string name = file.string();
  const json doc = parse_json_text(read_text_file(file), name);
  if (!doc.is_object())
    throw InputError(name + ": expected a JSON object at the top level, got " +
                     json_value_description_with_length(doc));
  sources.push_back(file);
  stack.push_back(fs::weakly_canonical(file));
  if (doc.contains("extends")) {
    const json& ext = doc.at("extends");
    if (!ext.is_string())
      throw InputError(name + ": /extends: expected a string (the base case file), got " +
                       json_value_description_with_length(ext));
    const fs::path given = ext.get<std::string>();
    const fs::path base = given.is_absolute() ? given : (file.parent_path() / given).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(base, ec))
      throw InputError(name + ": /extends: cannot open '" + given.string() + "' (resolved to " + base.string() +
                       "): " + (fs::exists(base, ec) ? "not a regular file" : "no such file"));
    const fs::path canonical = fs::weakly_canonical(base);
    if (std::find(stack.begin(), stack.end(), canonical) != stack.end()) {
      std::vector<std::string> chain;
      for (const auto& s : sources) chain.push_back(s.string());
      chain.push_back(base.string());
      throw InputError(name + ": /extends: cycle: " + join(chain, " -> "));
    }
    collect_layers(base, layers, stack, sources);
  }
  json patch = doc;
  patch.erase("extends");
  layers.push_back({name, std::move(patch)});
  stack.pop_back();
}

// --- rules that span several keys ---------------------------------------------------------------

double mm(double metres) { return metres * 1e3; }

//! A bed file name with `{seed}` replaced by the seed (one bed file per seed).
fs::path with_seed(const fs::path& file, const json& seed) {
  std::string name = file.string();
  const std::string key = "{seed}", value = seed.is_number_integer() ? std::to_string(seed.get<std::int64_t>()) : "1";
  for (std::size_t at = name.find(key); at != std::string::npos; at = name.find(key, at + value.size()))
    name.replace(at, key.size(), value);
  return name;
}

void check_cross_fields(const json& c, const Validator& v, ErrorList& errors,
                        const std::function<fs::path(const std::string&)>& path_of) {
  auto num = [&](const char* pointer) -> std::optional<double> {
    const json::json_pointer p(pointer);
    if (!c.contains(p) || !c.at(p).is_number()) return std::nullopt;
    return c.at(p).get<double>();
  };
  // Time steps: the fluid step is a whole number of DEM steps.
  if (auto dem = num("/time/dem_step"), cfd = num("/time/cfd_step"); dem && cfd && *dem > 0 && *cfd > 0) {
    const double ratio = *cfd / *dem;
    const double n = std::round(ratio);
    if (n < 1 || std::fabs(ratio - n) > 1e-9 * ratio)
      errors.add(v.where("/time/cfd_step") + ": must be an integer multiple of /time/dem_step (" + shortest_text(*dem) +
                 " s); got " + shortest_text(*cfd) + " s = " + shortest_text(ratio) + " DEM steps");
    if (auto end = num("/time/end"); end && *end < *dem)
      errors.add(v.where("/time/end") + ": " + shortest_text(*end) + " s is shorter than one DEM step (" +
                 shortest_text(*dem) + " s)");
    for (const char* p : {"/output/snapshot_interval", "/output/series_interval", "/output/checkpoint_interval"})
      if (auto x = num(p); x && *x < *dem)
        errors.add(v.where(p) + ": " + shortest_text(*x) + " s is shorter than one DEM step (" + shortest_text(*dem) +
                   " s)");
  }
  // The explicit viscous stress (docs/numerics.md §1.2) is stable for plain diffusion of the worst
  // mode while nu dt [(4/3)/h_a^2 + sum_b!=a 1/h_b^2] <= 1/2 (von Neumann; 4/3 from the normal
  // stress of the compressible form): beyond, the gas velocity grows each step and the CFL guard
  // only sees the symptom.
  if (auto mu = num("/fluid/viscosity"), rho = num("/fluid/density"), cfd = num("/time/cfd_step");
      mu && rho && cfd && *mu > 0 && *rho > 0 && *cfd > 0 && c.contains("fluid") && c["fluid"].contains("cells") &&
      c["fluid"]["cells"].is_array() && c["fluid"]["cells"].size() == 3 && c.contains("domain") &&
      c["domain"].contains("size") && c["domain"]["size"].is_array() && c["domain"]["size"].size() == 3) {
    double inv_h2[3];
    bool ok = true;
    for (int a = 0; a < 3; ++a) {
      const auto& n = c["fluid"]["cells"][a];
      const auto& L = c["domain"]["size"][a];
      ok = ok && n.is_number_integer() && n.get<std::int64_t>() > 0 && L.is_number() && L.get<double>() > 0;
      if (ok) inv_h2[a] = std::pow(n.get<double>() / L.get<double>(), 2);
    }
    if (ok) {
      double worst = 0.0;
      for (int a = 0; a < 3; ++a)
        worst = std::max(worst, (4.0 / 3.0) * inv_h2[a] + inv_h2[(a + 1) % 3] + inv_h2[(a + 2) % 3]);
      const double number = *mu / *rho * *cfd * worst;
      if (number > 0.5)
        errors.add(v.where("/fluid/viscosity") +
                   ": the explicit viscous stress is unstable: viscous number nu dt "
                   "[(4/3)/h^2 + ...] = " +
                   printf_g(number, 3) + " > 1/2 (nu = " + printf_g(*mu / *rho, 3) +
                   " m^2/s, dt = " + shortest_text(*cfd) + " s); lower /fluid/viscosity or /time/cfd_step (below " +
                   printf_g(0.5 / (*mu / *rho * worst), 3) + " s), or use fewer /fluid/cells");
    }
  }
  // The inlet schedule: finite times from 0, strictly increasing; fractions of U0 >= 0.
  const json::json_pointer schedule_p("/fluid/inlet/schedule");
  if (c.contains(schedule_p) && c.at(schedule_p).is_array()) {
    const json& points = c.at(schedule_p);
    double previous = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const json& q = points[i];
      if (!q.is_array() || q.size() != 2 || !q[0].is_number() || !q[1].is_number()) continue;  // the schema said so
      const std::string at = v.where(schedule_p.to_string() + "/" + std::to_string(i));
      const double t = q[0].get<double>(), f = q[1].get<double>();
      if (!std::isfinite(t) || !std::isfinite(f))
        errors.add(at + ": [" + shortest_text(t) + ", " + shortest_text(f) +
                   "] is not finite; give [time_s, fraction of U0] as finite numbers");
      else if (i == 0 && t != 0.0)
        errors.add(at + ": the schedule starts at " + shortest_text(t) + " s; its first time must be 0 s");
      else if (i > 0 && !(t > previous))
        errors.add(at + ": time " + shortest_text(t) + " s does not follow " + shortest_text(previous) +
                   " s; times must increase strictly");
      else if (f < 0.0)
        errors.add(at + ": fraction " + shortest_text(f) + " of U0 is negative; must be >= 0 (1 = u_over_umf)");
      if (std::isfinite(t)) previous = t;
    }
  }
  // Shape.
  const json::json_pointer shape_p("/particles/shape");
  const std::string shape = c.contains(shape_p) && c.at(shape_p).is_string() ? c.at(shape_p).get<std::string>() : "";
  const auto d = num("/particles/diameter");
  const auto length = num("/particles/length");
  if (shape == "spherocylinder" && d) {
    if (!length)
      errors.add(v.where("/particles") +
                 ": missing required key 'length' (a spherocylinder needs its total tip-to-tip length, > diameter " +
                 shortest_text(mm(*d)) + " mm)");
    else if (*length <= *d)
      errors.add(v.where("/particles/length") + ": a spherocylinder needs length > diameter (" + shortest_text(mm(*d)) +
                 " mm); got " + shortest_text(mm(*length)) + " mm (for a sphere use shape \"sphere\")");
  }
  if (shape == "sphere" && d && length && *length != *d)
    errors.add(v.where("/particles/length") + ": a sphere's length is its diameter (" + shortest_text(mm(*d)) +
               " mm); got " + shortest_text(mm(*length)) + " mm; remove /particles/length");
  // The void-fraction scheme fits the shape.
  const json::json_pointer scheme_p("/fluid/void_fraction/scheme");
  if (c.contains(scheme_p) && c.at(scheme_p).is_string()) {
    const std::string scheme = c.at(scheme_p).get<std::string>();
    if (scheme == "divided" && shape == "spherocylinder")
      errors.add(v.where(scheme_p.to_string()) +
                 ": 'divided' is for spheres; valid for spherocylinders: auto, satellite, centroid");
    if (scheme == "satellite" && shape == "sphere")
      errors.add(v.where(scheme_p.to_string()) +
                 ": 'satellite' needs a rod axis; valid for spheres: auto, divided, centroid");
  }
  // The particle fits in the column.
  bool column_fits = true;
  if (d && c.contains("domain") && c["domain"].contains("size") && c["domain"]["size"].is_array() &&
      c["domain"]["size"].size() == 3) {
    const double extent = shape == "spherocylinder" && length ? *length : *d;
    for (int i = 0; i < 3; ++i) {
      const auto& s = c["domain"]["size"][i];
      if (s.is_number() && s.get<double>() <= extent) {
        errors.add(v.where("/domain/size") + ": the column (" + shortest_text(s.get<double>()) + " m in " + "xyz"[i] +
                   ") must be larger than a particle (" + shortest_text(extent) + " m)");
        column_fits = false;
        break;
      }
    }
  }
  // The cells hold particles: unresolved CFD-DEM averages over cells larger than a particle. A cell
  // narrower than the volume-equivalent diameter d_v holds less than one particle, so its deposited
  // void fraction swings between 1 and the clip as a particle crosses it and the drag and pressure
  // follow (the stress map's grid x 4: stopped much later by the CFL guard at 19 m/s). Only where the
  // column fits a particle at all (else the error above says so).
  if (d && column_fits && c.contains("fluid") && c["fluid"].is_object() && c["fluid"].contains("cells") &&
      c["fluid"]["cells"].is_array() && c["fluid"]["cells"].size() == 3 && c.contains("domain") &&
      c["domain"].contains("size") && c["domain"]["size"].is_array() && c["domain"]["size"].size() == 3) {
    const double rod = shape == "spherocylinder" && length ? *length - *d : 0.0;  // cylinder length
    const double volume = std::numbers::pi * (*d * *d * rod / 4.0 + *d * *d * *d / 6.0);
    const double d_v = std::cbrt(6.0 * volume / std::numbers::pi);
    for (int a = 0; a < 3; ++a) {
      const auto& n = c["fluid"]["cells"][a];
      const auto& L = c["domain"]["size"][a];
      if (!n.is_number_integer() || n.get<std::int64_t>() < 1 || !L.is_number() || !(L.get<double>() > 0)) continue;
      const double h = L.get<double>() / n.get<double>();
      if (h < d_v) {
        errors.add(v.where("/fluid/cells") + ": cells of " + printf_g(mm(h), 3) + " mm in " + "xyz"[a] +
                   " are narrower than a particle (volume-equivalent diameter " + printf_g(mm(d_v), 3) +
                   " mm): the void fraction of a cell that holds less than one particle swings between 1 and the "
                   "clip, and the drag closures average over several particles; use at most " +
                   std::to_string(static_cast<std::int64_t>(std::floor(L.get<double>() / d_v))) + " cells in " +
                   "xyz"[a]);
        break;
      }
    }
  }
  // Initial state.
  const auto count = num("/particles/count");
  const json::json_pointer init_p("/particles/initial");
  const json* init = c.contains(init_p) && c.at(init_p).is_object() ? &c.at(init_p) : nullptr;
  if (count && *count > 0 && !init)
    errors.add(v.where("/particles") + ": missing required key 'initial' (the initial state: file, generate or list)");
  if (init) {
    const bool has_file = init->contains("file"), has_generate = init->contains("generate"),
               has_list = init->contains("list");
    if (!has_file && !has_generate && !has_list)
      errors.add(v.where("/particles/initial") +
                 ": give one of file, generate (optionally with file as its cache) or list");
    if (has_list && (has_file || has_generate))
      errors.add(v.where("/particles/initial/list") + ": an explicit list excludes file and generate");
    if (has_list && count && init->at("list").is_array() && static_cast<double>(init->at("list").size()) != *count)
      errors.add(v.where("/particles/initial/list") + ": has " + std::to_string(init->at("list").size()) +
                 " particles, but /particles/count is " + shortest_text(*count));
    if (has_file && !has_generate && init->at("file").is_string()) {
      const fs::path f = with_seed(path_of("/particles/initial/file"), c.contains("seed") ? c["seed"] : json(1));
      std::error_code ec;
      if (!fs::exists(f, ec))
        errors.add(v.where("/particles/initial/file") + ": '" + init->at("file").get<std::string>() +
                   "' does not exist (resolved to " + f.string() +
                   "); add a generate block to create it on the first run");
    }
    if (has_generate && init->at("generate").is_object()) {
      const json& g = init->at("generate");
      if (g.contains("region_min") && g.contains("region_max") && g["region_min"].is_array() &&
          g["region_max"].is_array() && g["region_min"].size() == 3 && g["region_max"].size() == 3) {
        for (int i = 0; i < 3; ++i) {
          if (g["region_min"][i].is_number() && g["region_max"][i].is_number() &&
              g["region_min"][i].get<double>() >= g["region_max"][i].get<double>()) {
            errors.add(v.where("/particles/initial/generate/region_max") +
                       ": must exceed region_min in every component");
            break;
          }
        }
      }
    }
  }
}

std::string shape_label(const fluidbed_shape& s) {
  if (s.kind == FLUIDBED_SHAPE_SPHERE) return "sphere d = " + shortest_text(mm(s.diameter)) + " mm";
  return "spherocylinder d = " + shortest_text(mm(s.diameter)) + " mm, L = " + shortest_text(mm(s.length)) + " mm";
}

//! /hydrodynamics/* against the registry: names, parameters (completed in place), creation for the shape.
void check_models(json& c, const Validator& v, const ModelRegistry& registry, ErrorList& errors) {
  if (!c.contains("hydrodynamics") || !c["hydrodynamics"].is_object()) return;
  json& h = c["hydrodynamics"];
  std::optional<fluidbed_shape> shape;
  const json& p = c.contains("particles") ? c["particles"] : json();
  if (p.is_object() && p.contains("shape") && p.contains("diameter") && p["diameter"].is_number() &&
      p["shape"].is_string()) {
    const double d = p["diameter"].get<double>();
    const double L = p.contains("length") && p["length"].is_number() ? p["length"].get<double>() : d;
    if (p["shape"] == "sphere") shape = fluidbed_shape{FLUIDBED_SHAPE_SPHERE, d, d};
    if (p["shape"] == "spherocylinder" && L > d) shape = fluidbed_shape{FLUIDBED_SHAPE_SPHEROCYLINDER, d, L};
  }
  for (const Family family : {Family::drag, Family::lift, Family::torque}) {
    const std::string key = to_string(family);
    if (!h.contains(key) || !h[key].is_object() || !h[key].contains("model") || !h[key]["model"].is_string()) continue;
    json& entry = h[key];
    const std::string base = "/hydrodynamics/" + key;
    const ModelInfo* info = registry.find(family, entry["model"].get<std::string>());
    if (!info) {
      try {
        registry.require(family, entry["model"].get<std::string>(), v.where(base + "/model"));
      } catch (const InputError& e) {
        errors.add(e.lines().front());
      }
      continue;
    }
    ErrorList model_errors;
    const json given = entry.contains("params") ? entry["params"] : json::object();
    json resolved = registry.resolve_params(
        *info, given,
        [&](const std::string& k) { return v.where(k.empty() ? base + "/params" : base + "/params/" + k); },
        model_errors);
    for (const auto& line : model_errors.lines()) errors.add(line);
    if (!model_errors.empty()) continue;
    entry["params"] = resolved;
    if (!shape) continue;
    // Create the model once for the case's shape (a drag law with its voidage model, as a run
    // composes them), so that a model that refuses the shape is reported now.
    try {
      if (family == Family::drag)
        DragModel(registry, info->name, resolved, *shape, v.where(base));
      else
        registry.create(*info, resolved, *shape, v.where(base));
    } catch (const InputError& e) {
      for (const auto& line : e.lines()) errors.add(line + " (particles: " + shape_label(*shape) + ")");
    }
  }
  // docs/closures.md §9: the MP lift uses the MP drag's Table 2 coefficients; different overrides are suspicious.
  // (a model that is not a string was reported above: compare names only)
  const auto model_is = [&](const char* family, const char* name) {
    return h.contains(family) && h[family].is_object() && h[family].contains("model") &&
           h[family]["model"].is_string() && h[family]["model"] == name;
  };
  if (model_is("drag", "sanjeevi_padding_mp") && model_is("lift", "sanjeevi_padding_mp")) {
    const json dc =
        h["drag"].contains("params") ? h["drag"]["params"].value("coefficients", json::object()) : json::object();
    const json lc =
        h["lift"].contains("params") ? h["lift"]["params"].value("coefficients", json::object()) : json::object();
    if (dc != lc)
      spdlog::warn(
          "{}: the MP drag and the MP lift have different coefficient overrides; the MP lift is derived from the "
          "drag's Table 2 fit (docs/closures.md §9)",
          v.where("/hydrodynamics/lift/params/coefficients"));
  }
}

Case validated_case(json merged, const fs::path& file, Provenance prov, std::vector<fs::path> sources,
                    const ModelRegistry* registry);

}  // namespace

Case load_case(const fs::path& file, const std::vector<std::string>& overrides, const ModelRegistry* registry,
               const std::vector<fs::path>& overlays) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec))
    throw InputError(file.string() +
                     ": cannot open case file: " + (fs::exists(file, ec) ? "not a regular file" : "no such file"));

  std::vector<Layer> layers;
  std::vector<fs::path> stack, sources;
  collect_layers(file, layers, stack, sources);

  // Base first, each file a merge patch on what it extends, then the --set overrides.
  json merged = json::object();
  Provenance prov;
  for (const auto& layer : layers) merge_tracked(merged, layer.document, "", layer.name, prov);
  for (const auto& overlay : overlays) {
    const std::string name = overlay.string();
    if (!fs::is_regular_file(overlay, ec))
      throw InputError("--overlay " + name + ": cannot open the overlay file: " +
                       (fs::exists(overlay, ec) ? "not a regular file" : "no such file"));
    const json doc = parse_json_text(read_text_file(overlay), name);
    if (!doc.is_object())
      throw InputError("--overlay " + name + ": expected a JSON object (a merge patch on the case), got " +
                       json_value_description_with_length(doc));
    if (doc.contains("extends"))
      throw InputError("--overlay " + name +
                       ": /extends: an overlay is a merge patch on the case and extends nothing; remove the key");
    merge_tracked(merged, doc, "", name, prov);
    sources.push_back(overlay);
  }
  ErrorList errors;
  for (const auto& text : overrides) {
    try {
      const auto [pointer, value] = parse_override(text);
      const std::string p = pointer.to_string();
      if (value.is_null()) {
        // null removes the key, as in a merge patch; an array element cannot be removed that way.
        if (merged.contains(pointer)) {
          json& parent = merged.at(pointer.parent_pointer());
          if (!parent.is_object()) {
            errors.add("--set " + text + ": " + pointer.parent_pointer().to_string() +
                       " is an array; null removes object keys only, so give the whole array");
            continue;
          }
          parent.erase(pointer.back());
        }
        erase_below(prov, p);
      } else {
        // Intermediate objects are created; a scalar on the way is an error.
        json::json_pointer walk;
        json::json_pointer rest = pointer;
        std::vector<std::string> tokens;
        while (!rest.empty()) {
          tokens.insert(tokens.begin(), rest.back());
          rest.pop_back();
        }
        bool ok = true;
        for (std::size_t i = 0; i + 1 < tokens.size(); ++i) {
          walk /= tokens[i];
          if (merged.contains(walk) && !merged.at(walk).is_object() && !merged.at(walk).is_array()) {
            errors.add("--set " + text + ": " + walk.to_string() + " is " +
                       json_value_description_with_length(merged.at(walk)) + ", not an object, so it has no key '" +
                       tokens[i + 1] + "'");
            ok = false;
            break;
          }
        }
        if (ok) {
          try {
            merged[pointer] = value;
          } catch (const json::exception& e) {
            errors.add("--set " + text + ": cannot set " + p + ": " + e.what());
            continue;
          }
          erase_below(prov, p);
          prov[p] = kSetSource;
        }
      }
    } catch (const InputError& e) {
      errors.add(e.lines().front());
    }
  }
  errors.throw_if_any();
  return validated_case(std::move(merged), file, std::move(prov), std::move(sources), registry);
}

fs::path bed_file(const Case& c) { return with_seed(c.path_of("/particles/initial/file"), c.at("/seed")); }

Case case_from_json(nlohmann::json document, const fs::path& name, const ModelRegistry* registry) {
  if (document.is_object() && document.contains("extends"))
    throw InputError(name.string() +
                     ": /extends: a case given as JSON is the whole case; load a file to extend another");
  Provenance prov;
  json merged = json::object();
  merge_tracked(merged, document, "", name.string(), prov);
  return validated_case(std::move(merged), name, std::move(prov), {name}, registry);
}

namespace {

//! Validates a merged case against the schema and its cross-key rules, fills the defaults, checks
//! the hydrodynamic models: the one path by which every Case is made.
Case validated_case(json merged, const fs::path& file, Provenance prov, std::vector<fs::path> sources,
                    const ModelRegistry* registry) {
  ErrorList errors;
  Validator validator(prov, file.string(), errors);
  validator.validate(merged, case_schema(), "");
  if (merged.is_object()) {
    const Case provisional(merged, file, prov, sources);
    check_cross_fields(merged, validator, errors, [&](const std::string& p) { return provisional.path_of(p); });
    fill_default_from(merged, case_schema(), merged);
    if (registry) check_models(merged, validator, *registry, errors);
    const json::json_pointer drag_p("/hydrodynamics/drag"), count_p("/particles/count");
    if (merged.contains("fluid") && merged["fluid"].is_object() && merged.contains(count_p) &&
        merged.at(count_p).is_number() && merged.at(count_p).get<double>() > 0 &&
        (!merged.contains(drag_p) || merged.at(drag_p).is_null()))
      spdlog::warn("{}: /hydrodynamics/drag: no drag model: the particles feel the gas only through the pressure force",
                   file.string());
    if (!merged.contains("fluid") && merged.contains("hydrodynamics") && merged["hydrodynamics"].is_object()) {
      for (const char* f : {"drag", "lift", "torque"})
        if (merged["hydrodynamics"].contains(f) && !merged["hydrodynamics"][f].is_null()) {
          spdlog::warn("{}: a DEM-only case (no /fluid): the hydrodynamic models are ignored",
                       validator.where("/hydrodynamics"));
          break;
        }
    }
  }
  errors.throw_if_any();
  return Case(std::move(merged), file, std::move(prov), std::move(sources));
}

}  // namespace

std::vector<std::string> add_defaults_of_new_keys(json& merged) {
  std::vector<std::string> filled;
  fill_absent_defaults(merged, case_schema(), "", filled);
  return filled;
}

}  // namespace fluidbed
