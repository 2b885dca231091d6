#include "sweep/sweep.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

#include "case/case.hpp"
#include "common/errors.hpp"
#include "common/files.hpp"
#include "common/text.hpp"

namespace fluidbed::sweep {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

// RFC 6901 escaping of one reference token.
std::string escape_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}
std::string child(const std::string& pointer, const std::string& key) { return pointer + "/" + escape_token(key); }
std::string child(const std::string& pointer, std::size_t index) { return pointer + "/" + std::to_string(index); }

std::string type_name(const ojson& v) {
  if (v.is_null()) return "null";
  if (v.is_object() && v.empty()) return "an empty object";
  if (v.is_array() && v.empty()) return "an empty array";
  if (v.is_boolean()) return "a boolean";
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  return "an object";
}

// Text of a swept value inside a run name: numbers as JSON writes them (1.6, 2.0), strings as they are.
std::string value_text(const ojson& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

struct CaseEntry {
  fs::path file;
  std::vector<fs::path> overlays;
  std::vector<std::string> overrides;
  std::string where;
};

// Walks the document, collecting every problem.
class Reader {
 public:
  explicit Reader(fs::path file) : file_(std::move(file)), dir_(fs::absolute(file_).parent_path()) {}

  Sweep read(const ojson& doc) {
    Sweep s;
    s.file = file_;
    keys(doc, "", {"name", "description", "overlays", "set", "groups", "figures", "accuracy"});
    s.name = file_.stem().string();
    if (doc.contains("name")) {
      if (auto n = name_value(doc.at("name"), "/name")) s.name = *n;
    }
    if (doc.contains("description")) {
      if (doc.at("description").is_string())
        s.description = doc.at("description").get<std::string>();
      else
        error("/description", "expected a string, got " + type_name(doc.at("description")));
    }
    const std::vector<std::string> common =
        doc.contains("set") ? overrides(doc.at("set"), "/set") : std::vector<std::string>{};
    const std::vector<fs::path> common_overlays =
        doc.contains("overlays") ? overlays(doc.at("overlays"), "/overlays") : std::vector<fs::path>{};
    if (!doc.contains("groups")) {
      error("", "missing key 'groups' (a list of {\"cases\": {...}, \"sweep\": {...}} objects)");
    } else if (!doc.at("groups").is_array() || doc.at("groups").empty()) {
      error("/groups", "expected a non-empty array of groups, got " + type_name(doc.at("groups")));
    } else {
      for (std::size_t g = 0; g < doc.at("groups").size(); ++g)
        group(doc.at("groups")[g], child("/groups", g), g, common, common_overlays, s);
    }
    if (doc.contains("figures")) figures(doc.at("figures"), s);
    if (doc.contains("accuracy")) accuracy(doc.at("accuracy"), s.accuracy);
    references(s);
    errors_.throw_if_any();
    return s;
  }

 private:
  std::string where(const std::string& pointer) const {
    return file_.string() + ": " + (pointer.empty() ? "/" : pointer);
  }
  void error(const std::string& pointer, const std::string& what) { errors_.add(where(pointer) + ": " + what); }

  // An object whose keys must be among `allowed`; false (with an error) if it is not an object.
  bool keys(const ojson& v, const std::string& pointer, const std::vector<std::string>& allowed) {
    if (!v.is_object()) {
      error(pointer, "expected an object, got " + type_name(v));
      return false;
    }
    for (const auto& [key, value] : v.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      const std::string guess = closest_match(key, allowed);
      error(child(pointer, key), "unknown key '" + key + "'" +
                                     (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                                     "; valid: " + join(allowed));
    }
    return true;
  }

  std::optional<std::string> name_value(const ojson& v, const std::string& pointer) {
    if (!v.is_string()) {
      error(pointer, "expected a name (string), got " + type_name(v));
      return std::nullopt;
    }
    return checked_name(v.get<std::string>(), pointer, "name");
  }

  std::optional<std::string> checked_name(const std::string& name, const std::string& pointer,
                                          const std::string& what) {
    if (is_safe_name(name)) return name;
    const std::string safe = safe_name(name);
    error(pointer, what + " '" + name + "' is not folder-safe; use letters, digits, '.', '_' and '-'" +
                       (safe.empty() ? std::string() : " (e.g. '" + safe + "')"));
    return std::nullopt;
  }

  // A JSON pointer given as an object key (in "set" and "sweep").
  bool pointer_key(const std::string& key, const std::string& pointer) {
    const std::string hint = "; e.g. /fluid/inlet/u_over_umf";
    if (key.empty() || key[0] != '/') {
      error(pointer, "key '" + key + "' is not a JSON pointer (it must start with '/')" + hint);
      return false;
    }
    try {
      (void)nlohmann::json::json_pointer(key);
    } catch (const nlohmann::json::exception&) {
      error(pointer, "key '" + key + "' is not a valid JSON pointer ('~' must be followed by 0 or 1)" + hint);
      return false;
    }
    return true;
  }

  // {"/json/pointer": value, ...} -> "--set" arguments.
  std::vector<std::string> overrides(const ojson& v, const std::string& pointer) {
    std::vector<std::string> out;
    if (!v.is_object()) {
      error(pointer, "expected an object {\"/json/pointer\": value, ...}, got " + type_name(v));
      return out;
    }
    for (const auto& [key, value] : v.items())
      if (pointer_key(key, pointer)) out.push_back(key + "=" + value.dump());
    return out;
  }

  // ["fast.json", ...] -> the overlay files (JSON merge patches, `fluidbed run --overlay`).
  std::vector<fs::path> overlays(const ojson& v, const std::string& pointer) {
    std::vector<fs::path> out;
    if (!v.is_array()) {
      error(pointer, "expected an array of overlay file names [\"fast.json\", ...], got " + type_name(v));
      return out;
    }
    for (std::size_t i = 0; i < v.size(); ++i)
      if (auto f = existing_file(v[i], child(pointer, i), "overlay file")) out.push_back(*f);
    return out;
  }

  std::optional<fs::path> case_file(const ojson& v, const std::string& pointer) {
    return existing_file(v, pointer, "case file");
  }

  // A file name relative to the sweep file that must exist; `what` names it in messages.
  std::optional<fs::path> existing_file(const ojson& v, const std::string& pointer, const std::string& what) {
    if (!v.is_string() || v.get<std::string>().empty()) {
      error(pointer,
            "expected a" + std::string(what[0] == 'o' ? "n " : " ") + what + " name (string), got " + type_name(v));
      return std::nullopt;
    }
    const fs::path given = v.get<std::string>();
    const fs::path path = (given.is_absolute() ? given : dir_ / given).lexically_normal();
    std::error_code ec;
    if (fs::is_regular_file(path, ec)) return path;
    // Did-you-mean among the JSON files of that folder.
    std::vector<std::string> candidates;
    for (const auto& entry : fs::directory_iterator(path.parent_path(), ec))
      if (entry.path().extension() == ".json") candidates.push_back(entry.path().filename().string());
    std::sort(candidates.begin(), candidates.end());
    const std::string guess = closest_match(path.filename().string(), candidates);
    error(pointer, what + " '" + given.string() + "' does not exist (looked for " + path.string() + ")" +
                       (guess.empty() ? std::string() : "; did you mean '" + guess + "'?"));
    return std::nullopt;
  }

  void group(const ojson& g, const std::string& pointer, std::size_t index, const std::vector<std::string>& common,
             const std::vector<fs::path>& common_overlays, Sweep& s) {
    GroupInfo& info = s.groups.emplace_back();
    if (!keys(g, pointer,
              {"name", "description", "overlays", "set", "cases", "sweep", "sets", "reference", "compared_with"}))
      return;
    if (g.contains("name")) {
      if (auto n = name_value(g.at("name"), child(pointer, "name"))) info.name = *n;
    }
    if (g.contains("reference")) {
      if (g.at("reference").is_boolean())
        info.reference = g.at("reference").get<bool>();
      else
        error(child(pointer, "reference"), "expected true or false, got " + type_name(g.at("reference")));
      if (info.reference && info.name.empty())
        error(pointer, "a reference group needs a 'name' (other groups name it in 'compared_with')");
    }
    if (g.contains("compared_with")) {
      if (g.at("compared_with").is_string())
        info.compared_with = g.at("compared_with").get<std::string>();
      else
        error(child(pointer, "compared_with"),
              "expected a reference group's name, got " + type_name(g.at("compared_with")));
      if (info.reference) error(pointer, "a reference group is not compared with another; drop 'compared_with'");
    }
    if (g.contains("description") && !g.at("description").is_string())
      error(child(pointer, "description"), "expected a string, got " + type_name(g.at("description")));
    std::vector<std::string> base = common;
    std::vector<fs::path> base_overlays = common_overlays;
    if (g.contains("overlays")) {
      const auto more = overlays(g.at("overlays"), child(pointer, "overlays"));
      base_overlays.insert(base_overlays.end(), more.begin(), more.end());
    }
    if (g.contains("set")) {
      const auto more = overrides(g.at("set"), child(pointer, "set"));
      base.insert(base.end(), more.begin(), more.end());
    }

    // The cases of the group.
    std::vector<std::pair<std::string, CaseEntry>> cases;
    const std::string cases_ptr = child(pointer, "cases");
    if (!g.contains("cases")) {
      error(pointer, "missing key 'cases' (an object {\"name\": \"case.json\", ...})");
    } else if (!g.at("cases").is_object() || g.at("cases").empty()) {
      error(cases_ptr, "expected a non-empty object {\"name\": \"case.json\", ...}, got " + type_name(g.at("cases")));
    } else {
      for (const auto& [name, entry] : g.at("cases").items()) {
        const std::string at = child(cases_ptr, name);
        const bool ok_name = checked_name(name, at, "case name").has_value();
        CaseEntry c;
        c.where = where(at);
        std::optional<fs::path> file;
        if (entry.is_object()) {
          if (!keys(entry, at, {"file", "overlays", "set"})) continue;
          if (!entry.contains("file"))
            error(at, "missing key 'file' (the case file, relative to the sweep file)");
          else
            file = case_file(entry.at("file"), child(at, "file"));
          if (entry.contains("overlays")) c.overlays = overlays(entry.at("overlays"), child(at, "overlays"));
          if (entry.contains("set")) c.overrides = overrides(entry.at("set"), child(at, "set"));
        } else if (entry.is_string()) {
          file = case_file(entry, at);
        } else {
          error(at, "expected a case file name or {\"file\": ..., \"set\": {...}}, got " + type_name(entry));
        }
        if (!file || !ok_name) continue;
        c.file = *file;
        // One name, one case: a name used again in another group must mean the same thing.
        if (auto it = known_cases_.find(name); it != known_cases_.end()) {
          if (it->second.file != c.file || it->second.overlays != c.overlays || it->second.overrides != c.overrides)
            error(at, "case name '" + name + "' is already used for another case (" + it->second.where + ": " +
                          it->second.file.string() + "); give this one another name");
        } else {
          known_cases_.emplace(name, c);
          s.case_names.push_back(name);
        }
        cases.emplace_back(name, c);
      }
    }

    // The override sets: a product of swept values, named sets, or none (one run per case).
    std::vector<std::pair<std::string, std::vector<std::string>>> sets;  // name suffix, overrides
    if (g.contains("sweep") && g.contains("sets")) {
      error(pointer, "give either 'sweep' (values to sweep) or 'sets' (named override sets), not both");
    } else if (g.contains("sweep")) {
      sets = swept(g.at("sweep"), child(pointer, "sweep"));
    } else if (g.contains("sets")) {
      const std::string sets_ptr = child(pointer, "sets");
      if (!g.at("sets").is_object() || g.at("sets").empty()) {
        error(sets_ptr, "expected a non-empty object {\"name\": {\"/json/pointer\": value, ...}, ...}, got " +
                            type_name(g.at("sets")));
      } else {
        for (const auto& [name, set] : g.at("sets").items()) {
          const std::string at = child(sets_ptr, name);
          const bool ok = checked_name(name, at, "set name").has_value();
          auto o = overrides(set, at);
          if (ok) sets.emplace_back(name, std::move(o));
        }
      }
    } else {
      sets.emplace_back("", std::vector<std::string>{});
    }

    for (const auto& [case_name, c] : cases)
      for (const auto& [suffix, set] : sets) {
        PlannedRun r;
        r.name = suffix.empty() ? case_name : case_name + "_" + suffix;
        r.case_name = case_name;
        r.group = index;
        r.case_file = c.file;
        r.overlays = base_overlays;
        r.overlays.insert(r.overlays.end(), c.overlays.begin(), c.overlays.end());
        r.overrides = base;
        r.overrides.insert(r.overrides.end(), c.overrides.begin(), c.overrides.end());
        r.overrides.insert(r.overrides.end(), set.begin(), set.end());
        r.where = where(pointer);
        add_run(std::move(r), s);
      }
  }

  // {"/ptr": [v1, v2], "/other": [w1]} -> the Cartesian product, named "v1_w1", ...
  std::vector<std::pair<std::string, std::vector<std::string>>> swept(const ojson& v, const std::string& pointer) {
    std::vector<std::pair<std::string, std::vector<std::string>>> product{{"", {}}};
    if (!v.is_object() || v.empty()) {
      error(pointer, "expected a non-empty object {\"/json/pointer\": [value, ...], ...}, got " + type_name(v));
      return {};
    }
    bool ok = true;
    for (const auto& [key, values] : v.items()) {
      if (!pointer_key(key, pointer)) {
        ok = false;
        continue;
      }
      if (!values.is_array() || values.empty()) {
        error(pointer, "'" + key + "': expected a non-empty array of values, got " + type_name(values));
        ok = false;
        continue;
      }
      std::set<std::string> seen;
      std::vector<std::pair<std::string, std::vector<std::string>>> next;
      for (const auto& value : values) {
        const std::string text = safe_name(value_text(value));
        if (text.empty()) {
          error(pointer, "'" + key + "': value " + value.dump() + " gives an empty run name; use named 'sets' instead");
          ok = false;
          continue;
        }
        if (!seen.insert(text).second) {
          error(pointer, "'" + key + "': value " + value.dump() + " appears twice (run names would repeat)");
          ok = false;
          continue;
        }
        for (const auto& [name, overrides] : product) {
          auto o = overrides;
          o.push_back(key + "=" + value.dump());
          next.emplace_back(name.empty() ? text : name + "_" + text, std::move(o));
        }
      }
      product = std::move(next);
    }
    return ok ? product : std::vector<std::pair<std::string, std::vector<std::string>>>{};
  }

  // Every "compared_with" names a reference group, and every reference group has runs of its own.
  void references(const Sweep& s) {
    std::vector<std::string> reference_names;
    for (const GroupInfo& g : s.groups)
      if (g.reference) reference_names.push_back(g.name);
    for (std::size_t i = 0; i < s.groups.size(); ++i) {
      const GroupInfo& g = s.groups[i];
      if (g.reference) {
        const bool has_runs =
            std::any_of(s.runs.begin(), s.runs.end(), [&](const PlannedRun& r) { return r.group == i; });
        if (!has_runs)
          error(child("/groups", i), "reference group '" + g.name + "' has no run of its own (each of its runs " +
                                         "repeats a run of an earlier group); give it cases or seeds of its own");
      }
      if (g.compared_with.empty() || g.reference) continue;
      if (std::find(reference_names.begin(), reference_names.end(), g.compared_with) != reference_names.end()) continue;
      const std::string guess = closest_match(g.compared_with, reference_names);
      error(child(child("/groups", i), "compared_with"),
            "'" + g.compared_with + "' names no reference group" +
                (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; reference groups: " +
                (reference_names.empty() ? std::string("none (mark one with \"reference\": true)")
                                         : join(reference_names)));
    }
  }

  void accuracy(const ojson& v, AccuracySettings& a) {
    if (!keys(
            v, "/accuracy",
            {"window_from_s", "frequency_min_window_s", "void_fraction_z_max_m", "void_fraction_bin_width", "archive"}))
      return;
    const auto take = [&](const char* key, double& target, bool zero_allowed) {
      if (!v.contains(key)) return;
      const std::string at = child("/accuracy", key);
      const std::size_t before = errors_.size();
      positive(v.at(key), at, zero_allowed);
      if (errors_.size() == before) target = v.at(key).get<double>();
    };
    take("window_from_s", a.window_from_s, true);
    take("frequency_min_window_s", a.frequency_min_window_s, false);
    take("void_fraction_z_max_m", a.void_fraction_z_max_m, false);
    take("void_fraction_bin_width", a.void_fraction_bin_width, false);
    if (a.void_fraction_bin_width > 1.0)
      error("/accuracy/void_fraction_bin_width", "must be at most 1 (a void fraction lies in [0, 1])");
    if (v.contains("archive")) {
      const ojson& file = v.at("archive");
      if (!file.is_string() || fs::path(file.get<std::string>()).extension() != ".json")
        error("/accuracy/archive", "expected the path of a .json file, relative to the sweep file, got " + file.dump());
      else
        a.archive = (dir_ / file.get<std::string>()).lexically_normal();
    }
  }

  void add_run(PlannedRun r, Sweep& s) {
    for (const auto& other : s.runs) {
      if (other.name != r.name) continue;
      if (other.case_file == r.case_file && other.overlays == r.overlays && other.overrides == r.overrides)
        return;  // the same run, listed twice
      errors_.add(r.where + ": run '" + r.name + "' is also made by " + other.where +
                  " with other overlays or overrides; rename a case or a set");
      return;
    }
    s.runs.push_back(std::move(r));
  }

  void figures(const ojson& v, Sweep& s) {
    if (!v.is_object()) {
      error("/figures", "expected an object {\"name\": {\"kind\": ...}, ...}, got " + type_name(v));
      return;
    }
    std::vector<std::string> run_names;
    for (const auto& r : s.runs) run_names.push_back(r.name);
    const std::vector<std::string> common{"kind", "title", "cases", "runs", "u_over_umf"};
    const std::map<std::string, std::vector<std::string>> extra{{"mixing_entropy", {}},
                                                                {"t95", {}},
                                                                {"void_fraction", {"z_max", "from_time", "bin_width"}},
                                                                {"side_view", {"times", "y_slice"}}};
    for (const auto& [name, spec] : v.items()) {
      const std::string at = child("/figures", name);
      checked_name(name, at, "figure name");
      if (!spec.is_object()) {
        error(at, "expected an object with 'kind', got " + type_name(spec));
        continue;
      }
      if (!spec.contains("kind") || !spec.at("kind").is_string()) {
        error(at, "missing 'kind' (a string); valid: " + join(figure_kinds()));
        continue;
      }
      const std::string kind = spec.at("kind").get<std::string>();
      if (!extra.count(kind)) {
        const std::string guess = closest_match(kind, figure_kinds());
        error(child(at, "kind"), "'" + kind + "' is not a figure kind" +
                                     (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                                     "; valid: " + join(figure_kinds()));
        continue;
      }
      std::vector<std::string> allowed = common;
      allowed.insert(allowed.end(), extra.at(kind).begin(), extra.at(kind).end());
      keys(spec, at, allowed);
      if (spec.contains("title") && !spec.at("title").is_string())
        error(child(at, "title"), "expected a string, got " + type_name(spec.at("title")));
      if (spec.contains("cases") && spec.contains("runs"))
        error(at, "give 'cases' (with 'u_over_umf') or 'runs', not both");
      if (spec.contains("runs") && spec.contains("u_over_umf"))
        error(at, "'u_over_umf' selects among the runs of 'cases'; with 'runs' leave it out");
      if (spec.contains("cases")) names_in(spec.at("cases"), child(at, "cases"), s.case_names, "case");
      if (spec.contains("runs")) names_in(spec.at("runs"), child(at, "runs"), run_names, "run");
      if (spec.contains("u_over_umf")) numbers(spec.at("u_over_umf"), child(at, "u_over_umf"), 0.0, false);
      if (spec.contains("times")) numbers(spec.at("times"), child(at, "times"), 0.0, true);
      if (spec.contains("z_max")) positive(spec.at("z_max"), child(at, "z_max"), false);
      if (spec.contains("from_time")) positive(spec.at("from_time"), child(at, "from_time"), true);
      if (spec.contains("bin_width")) {
        positive(spec.at("bin_width"), child(at, "bin_width"), false);
        if (spec.at("bin_width").is_number() && spec.at("bin_width").get<double>() > 1.0)
          error(child(at, "bin_width"), "must be at most 1 (a void fraction lies in [0, 1])");
      }
      if (spec.contains("y_slice")) {
        const auto& y = spec.at("y_slice");
        if (!y.is_array() || y.size() != 2 || !y[0].is_number() || !y[1].is_number() ||
            !(y[0].get<double>() < y[1].get<double>()))
          error(child(at, "y_slice"), "expected [y_min, y_max] in metres with y_min < y_max, got " + y.dump());
      }
      s.figures[name] = nlohmann::json::parse(spec.dump());
    }
  }

  void names_in(const ojson& v, const std::string& pointer, const std::vector<std::string>& valid,
                const std::string& what) {
    if (!v.is_array() || v.empty()) {
      error(pointer, "expected a non-empty array of " + what + " names, got " + type_name(v));
      return;
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string()) {
        error(child(pointer, i), "expected a " + what + " name, got " + type_name(v[i]));
        continue;
      }
      const std::string name = v[i].get<std::string>();
      if (std::find(valid.begin(), valid.end(), name) != valid.end()) continue;
      const std::string guess = closest_match(name, valid);
      error(child(pointer, i), "unknown " + what + " '" + name + "'" +
                                   (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                                   "; valid: " + join(valid));
    }
  }

  void numbers(const ojson& v, const std::string& pointer, double minimum, bool inclusive) {
    if (!v.is_array() || v.empty()) {
      error(pointer, "expected a non-empty array of numbers, got " + type_name(v));
      return;
    }
    for (std::size_t i = 0; i < v.size(); ++i) positive(v[i], child(pointer, i), inclusive, minimum);
  }

  void positive(const ojson& v, const std::string& pointer, bool zero_allowed, double minimum = 0.0) {
    if (!v.is_number()) {
      error(pointer, "expected a number, got " + type_name(v));
      return;
    }
    const double x = v.get<double>();
    if (zero_allowed ? x < minimum : x <= minimum)
      error(pointer, std::string("must be ") + (zero_allowed ? "at least " : "greater than ") + printf_g(minimum) +
                         ", got " + v.dump());
  }

  fs::path file_, dir_;
  ErrorList errors_;
  std::map<std::string, CaseEntry> known_cases_;
};

}  // namespace

bool Sweep::has_reference() const {
  return std::any_of(groups.begin(), groups.end(), [](const GroupInfo& g) { return g.reference; });
}

const std::vector<std::string>& figure_kinds() {
  static const std::vector<std::string> kinds{"mixing_entropy", "t95", "void_fraction", "side_view"};
  return kinds;
}

std::string safe_name(const std::string& text) {
  // Characters outside the set become one '-' per run, except at either end; a '-' of the text stays.
  std::string out;
  bool pending = false;
  for (char c : text) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (!ok) {
      pending = !out.empty();
      continue;
    }
    if (pending && out.back() != '-') out += '-';
    pending = false;
    out += c;
  }
  if (out == "." || out == "..") return "";
  return out;
}

bool is_safe_name(const std::string& name) { return !name.empty() && safe_name(name) == name; }

Sweep load_sweep(const std::filesystem::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(file.string() + ": no such sweep file");
  const std::string text = read_text_file(file);
  (void)parse_json_text(text, file.string());  // syntax errors with line and column, duplicate keys
  const ojson doc = ojson::parse(text);        // the same document, keys in file order
  if (!doc.is_object())
    throw InputError(file.string() + ": expected a JSON object with 'groups', got " + type_name(doc));
  return Reader(file).read(doc);
}

}  // namespace fluidbed::sweep
