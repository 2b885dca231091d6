#include "sweep/stress.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "case/case.hpp"
#include "common/errors.hpp"
#include "common/files.hpp"
#include "common/text.hpp"
#include "io/hdf5.hpp"
#include "io/results.hpp"
#include "registry/registry.hpp"

namespace fluidbed::sweep {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using ojson = nlohmann::ordered_json;

// One knob: its pointer and levels, each a factor on the case's value or a value of its own.
struct Knob {
  std::string name;
  std::string pointer;
  bool factor;                 //!< levels multiply the case's value (vectors: every component)
  std::vector<double> levels;  //!< the reference (1 or the case's value) is not among them
  bool changes_bed;            //!< the bed depends on it: each level settles its own bed
  bool needs_fluid;
  bool rods_only;
  std::string why;  //!< what the levels probe
};

const std::vector<Knob>& knob_table() {
  static const std::vector<Knob> knobs{
      {"dem_step",
       "/time/dem_step",
       true,
       {2, 4},
       true,
       false,
       false,
       "fewer DEM steps per contact (the contact-time guard asks for 10)"},
      {"normal_stiffness",
       "/contact/normal_stiffness",
       true,
       {0.001, 0.01, 10},
       true,
       false,
       false,
       "soft contacts (deep overlaps), stiff ones (fewer steps per contact)"},
      {"restitution",
       "/contact/restitution",
       false,
       {0.9, 0.1, 1e-3, 1e-6},
       true,
       false,
       false,
       "weak and strong contact damping"},
      {"cfd_step", "/time/cfd_step", true, {2, 5, 20}, false, true, false, "the fluid step against the CFL guard"},
      {"viscosity",
       "/fluid/viscosity",
       true,
       {1e3, 1e6, 1e7},
       false,
       true,
       false,
       "the explicit viscous stress against its stability limit"},
      {"u_over_umf",
       "/fluid/inlet/u_over_umf",
       false,
       {1, 5, 10, 20, 50},
       false,
       true,
       false,
       "from a fixed bed to pneumatic transport"},
      {"ramp_time", "/fluid/inlet/ramp_time", false, {0}, false, true, false, "the inlet at full speed at t = 0"},
      {"void_fraction_minimum",
       "/fluid/void_fraction/minimum",
       false,
       {0.05, 0.5},
       false,
       true,
       false,
       "the clip of the deposited void fraction"},
      {"density", "/particles/density", true, {0.1, 10}, true, false, false, "light and heavy particles"},
      {"gravity", "/gravity", true, {0, 10}, true, false, false, "no gravity, ten times gravity"},
      {"cells", "/fluid/cells", true, {2, 4}, false, true, false, "finer grids: cells against the particle size"},
      {"aspect_ratio", "/particles/length", true, {0.5, 2}, true, false, true, "shorter and longer rods"}};
  return knobs;
}

json at(const json& j, const std::string& pointer) {
  const json::json_pointer p(pointer);
  return j.contains(p) ? j.at(p) : json(nullptr);
}

// "0.001", "1e06" (a '+' would become a '-' in a folder-safe name: 1e+06 must not read 1e-06).
std::string level_text(double v) {
  std::string t = shortest_text(v);
  t.erase(std::remove(t.begin(), t.end(), '+'), t.end());
  return safe_name(t);
}

// The value of a knob at a level, as the JSON text of a --set.
std::optional<json> knob_value(const Knob& k, double level, const json& base) {
  const json current = at(base, k.pointer);
  const auto tidy = [](double v) { return std::stod(printf_text("%.12g", v)); };  // 156.8, not 156.79999999999998
  if (!k.factor) return json(level);
  if (current.is_number()) {
    const double v = current.get<double>() * level;
    if (k.pointer == "/particles/length") {  // a rod stays longer than its diameter
      const double d = at(base, "/particles/diameter").get<double>();
      return json(tidy(d + (current.get<double>() - d) * level));
    }
    return json(tidy(v));
  }
  if (current.is_array()) {
    json out = json::array();
    for (const auto& c : current) {
      if (!c.is_number()) return std::nullopt;
      if (k.pointer == "/fluid/cells")  // cell counts stay whole and at least 1
        out.push_back(std::max<std::int64_t>(1, std::llround(c.get<double>() * level)));
      else
        out.push_back(tidy(c.get<double>() * level));
    }
    return out;
  }
  return std::nullopt;
}

// The small derived case: at most max_particles, the column narrowed in x and y by the same
// factor (the bed keeps its height), the fluid cells in x and y reduced to keep their size.
json derive_case(const json& merged, const StressOptions& o) {
  json c = merged;
  const double n = at(c, "/particles/count").get<double>();
  if (n > static_cast<double>(o.max_particles) && c["particles"]["initial"].contains("generate")) {
    const double shrink = std::sqrt(static_cast<double>(o.max_particles) / n);
    c["particles"]["count"] = o.max_particles;
    for (int a = 0; a < 2; ++a) {
      const double L = c["domain"]["size"][a].get<double>();
      c["domain"]["size"][a] = L * shrink;
      if (c.contains("fluid") && c["fluid"].is_object()) {
        const double cells = c["fluid"]["cells"][a].get<double>();
        c["fluid"]["cells"][a] = std::max<std::int64_t>(1, std::llround(cells * shrink));
      }
    }
  }
  const double end = o.duration_s;
  c["time"]["end"] = end;
  c["output"]["series_interval"] = std::min(0.01, end);
  c["output"]["snapshot_interval"] = end;
  c["output"]["checkpoint_interval"] = end;
  if (c["output"].contains("checkpoint_wall_interval")) c["output"].erase("checkpoint_wall_interval");
  if (c["output"].contains("averaging")) c["output"].erase("averaging");
  if (c["fluid"].is_object()) c["output"]["fluid_snapshots"] = false;
  if (c["particles"]["initial"].contains("generate")) c["particles"]["initial"]["file"] = "beds/base.h5";
  return c;
}

bool finite_numbers(const json& j) {
  if (j.is_number_float()) return std::isfinite(j.get<double>());
  if (j.is_object() || j.is_array())
    for (const auto& v : j) {
      if (!finite_numbers(v)) return false;
    }
  return true;
}

// The largest value of a series of a results folder, none if absent.
std::optional<double> series_max(const fs::path& dir, const std::string& name) {
  try {
    const h5::File f = h5::File::open(dir / io::names::results);
    if (!f.has_dataset("series/" + name)) return std::nullopt;
    std::optional<double> m;
    for (double v : f.open_dataset("series/" + name).read<double>())
      if (!m || !(v <= *m)) m = v;  // NaN wins: it is what a blow-up leaves
    return m;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace

const std::vector<std::string>& stress_knobs() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (const auto& k : knob_table()) v.push_back(k.name);
    return v;
  }();
  return names;
}

Sweep plan_stress(const StressOptions& o) {
  for (const auto& name : o.knobs)
    if (std::find(stress_knobs().begin(), stress_knobs().end(), name) == stress_knobs().end()) {
      const std::string guess = closest_match(name, stress_knobs());
      throw InputError("fluidbed stress: --knobs: unknown knob '" + name + "'" +
                       (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; valid: " + join(stress_knobs()));
    }
  const Case c = load_case(o.case_file, o.overrides, &plugin_registry(), o.overlays);
  const json base = derive_case(c.json(), o);
  const bool fluid = base.contains("fluid") && base["fluid"].is_object();
  const bool rods = at(base, "/particles/shape") == "spherocylinder";
  fs::create_directories(o.out / "beds");
  write_file_atomically(o.out / "base.json", base.dump(2) + "\n");

  ojson sweep;
  sweep["name"] = "stress";
  sweep["description"] = "fluidbed stress " + o.case_file.string() + ": " + shortest_text(o.duration_s) +
                         " s variants of the derived case base.json, one knob at a time (docs/stability.md)";
  ojson groups = ojson::array();
  ojson reference;
  reference["name"] = "reference";
  reference["cases"] = {{"base", "base.json"}};
  groups.push_back(reference);
  for (const Knob& k : knob_table()) {
    if (!o.knobs.empty() && std::find(o.knobs.begin(), o.knobs.end(), k.name) == o.knobs.end()) continue;
    if ((k.needs_fluid && !fluid) || (k.rods_only && !rods)) continue;
    ojson sets = ojson::object();
    for (double level : k.levels) {
      const auto value = knob_value(k, level, base);
      if (!value) continue;
      const std::string set_name = k.name + "_" + (k.factor ? "x" : "") + level_text(level);
      ojson set = ojson::object();
      set[k.pointer] = ojson::parse(value->dump());
      // The fluid step must stay a whole number of DEM steps: the largest one not above it (at least one).
      if (k.pointer == "/time/dem_step" && at(base, "/time/cfd_step").is_number()) {
        const double dem = value->get<double>(), cfd = at(base, "/time/cfd_step").get<double>();
        const double n = std::max(1.0, std::floor(cfd / dem * (1.0 + 1e-9)));
        if (std::fabs(n * dem - cfd) > 1e-9 * cfd) set["/time/cfd_step"] = std::stod(printf_text("%.12g", n * dem));
      }
      if (k.changes_bed && base["particles"]["initial"].contains("generate"))
        set["/particles/initial/file"] = fs::absolute(o.out / "beds" / (set_name + ".h5")).lexically_normal().string();
      sets[set_name] = set;
    }
    if (sets.empty()) continue;
    ojson g;
    g["name"] = k.name;
    g["description"] = k.why;
    g["cases"] = {{"base", "base.json"}};
    g["sets"] = sets;
    groups.push_back(g);
  }
  sweep["groups"] = groups;
  const fs::path file = o.out / "stress_sweep.json";
  write_file_atomically(file, sweep.dump(2) + "\n");
  return load_sweep(file);
}

ojson write_stability_map(const Sweep& sweep, const StressOptions& o, const std::vector<RunOutcome>& outcomes) {
  const json base = json::parse(read_text_file(o.out / "base.json"));
  ojson rows = ojson::array();
  std::map<std::string, int> counts;
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    const PlannedRun& r = sweep.runs[i];
    const RunOutcome& outcome = i < outcomes.size() ? outcomes[i] : RunOutcome{"not run", std::nullopt, ""};
    const fs::path dir = run_dir(o.out, r.name);
    const json summary = io::read_summary(dir);
    const std::string knob = sweep.groups[r.group].name;
    ojson row;
    row["run"] = r.name;
    row["knob"] = knob;
    std::string pointer, value = "reference";
    for (const Knob& k : knob_table())
      if (k.name == knob) pointer = k.pointer;
    for (const auto& ov : r.overrides)
      if (!pointer.empty() && ov.rfind(pointer + "=", 0) == 0) value = ov.substr(pointer.size() + 1);
    row["pointer"] = pointer.empty() ? ojson(nullptr) : ojson(pointer);
    row["value"] = value;
    row["reference_value"] = pointer.empty() ? ojson(nullptr) : ojson::parse(at(base, pointer).dump());
    row["exit_code"] = outcome.exit_code ? ojson(*outcome.exit_code) : ojson(nullptr);
    std::string cls, message;
    const auto max_speed = series_max(dir, "max_speed");
    const auto overlap = series_max(dir, "max_overlap_over_d");
    if (!outcome.exit_code) {
      cls = "not run";
      message = outcome.error;
    } else if (*outcome.exit_code == 0) {
      const double outside = summary.is_object() ? summary.value("particles_outside", 0.0) : 0.0;
      const bool closed = at(base, "/domain/top") != "open";
      if (!finite_numbers(summary)) {
        cls = "unstable";
        message = "finished, but summary.json holds a NaN or infinite number";
      } else if (max_speed && !(*max_speed <= o.blow_up_speed)) {
        cls = "unstable";
        message = "finished, but a particle reached " + shortest_text(*max_speed) + " m/s (blow-up above " +
                  shortest_text(o.blow_up_speed) + " m/s)";
      } else if (closed && outside > 0) {
        cls = "unstable";
        message = "finished, but " + shortest_text(outside) + " particles are outside the closed column";
      } else {
        cls = "stable";
      }
    } else if (*outcome.exit_code == 1 || *outcome.exit_code == 2) {
      cls = "guarded";
      message = outcome.error;
      if (message.rfind("error: ", 0) == 0) message = message.substr(7);
      if (message.find("internal:") != std::string::npos) cls = "unstable";  // an unexpected error is no guard
    } else {
      cls = "unstable";
      message = outcome.error.empty() ? "exit " + std::to_string(*outcome.exit_code) : outcome.error;
    }
    ++counts[cls];
    row["class"] = cls;
    row["message"] = message.empty() ? ojson(nullptr) : ojson(message);
    row["max_speed_m_s"] = max_speed && std::isfinite(*max_speed) ? ojson(*max_speed) : ojson(nullptr);
    row["max_overlap_over_d"] = overlap && std::isfinite(*overlap) ? ojson(*overlap) : ojson(nullptr);
    row["max_cfl"] =
        summary.is_object() && summary.contains("max_cfl") ? ojson::parse(summary["max_cfl"].dump()) : ojson(nullptr);
    row["wall_time_s"] = summary.is_object() && summary.contains("wall_time_s")
                             ? ojson::parse(summary["wall_time_s"].dump())
                             : ojson(nullptr);
    rows.push_back(row);
  }
  ojson map;
  map["case"] = fs::absolute(o.case_file).lexically_normal().string();
  map["derived_case"] = fs::absolute(o.out / "base.json").lexically_normal().string();
  map["particles"] = at(base, "/particles/count");
  map["domain_size_m"] = ojson::parse(at(base, "/domain/size").dump());
  map["duration_s"] = o.duration_s;
  map["blow_up_speed_m_s"] = o.blow_up_speed;
  map["counts"] = counts;
  map["runs"] = rows;
  write_file_atomically(o.out / "stability.json", map.dump(2) + "\n");

  std::string md = "# Stability map of " + o.case_file.string() + "\n\n";
  md +=
      "`fluidbed stress`: " + shortest_text(o.duration_s) + " s of the derived case `base.json` (" +
      at(base, "/particles/count").dump() + " particles in a " + at(base, "/domain/size").dump() +
      " m column) per variant, one knob at a time. stable: finished with finite results, every particle in "
      "the column, none faster than " +
      shortest_text(o.blow_up_speed) +
      " m/s; guarded: stopped by a guard with the message below; unstable: no guard caught it (docs/stability.md).\n\n";
  md += "| knob | key | value (reference) | class | max speed [m/s] | max overlap / d | message |\n";
  md += "|---|---|---|---|---:|---:|---|\n";
  for (const auto& row : rows) {
    const auto num = [](const ojson& v, const char* f) {
      return v.is_number() ? printf_text(f, v.get<double>()) : std::string("—");
    };
    std::string message = row["message"].is_string() ? row["message"].get<std::string>() : "";
    std::replace(message.begin(), message.end(), '|', '/');
    md += "| " + row["knob"].get<std::string>() + " | " +
          (row["pointer"].is_string() ? "`" + row["pointer"].get<std::string>() + "`" : std::string("—")) + " | " +
          row["value"].get<std::string>() +
          (row["reference_value"].is_null() ? std::string() : " (" + row["reference_value"].dump() + ")") + " | " +
          row["class"].get<std::string>() + " | " + num(row["max_speed_m_s"], "%.3g") + " | " +
          num(row["max_overlap_over_d"], "%.3g") + " | " + message + " |\n";
  }
  write_file_atomically(o.out / "stability.md", md);
  return map;
}

}  // namespace fluidbed::sweep
