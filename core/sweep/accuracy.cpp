#include "sweep/accuracy.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "analysis/mixing.hpp"
#include "common/errors.hpp"
#include "common/files.hpp"
#include "common/text.hpp"
#include "io/hdf5.hpp"
#include "io/results.hpp"
#include "sweep/runner.hpp"
#include "sweep/table.hpp"

namespace fluidbed::sweep {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

ojson optional(const std::optional<double>& v) { return v && std::isfinite(*v) ? ojson(*v) : ojson(nullptr); }

std::optional<double> number(const nlohmann::json& j, const char* key) {
  if (j.is_object() && j.contains(key) && j.at(key).is_number()) return j.at(key).get<double>();
  return std::nullopt;
}

std::vector<double> series(const h5::File& f, const std::string& name) {
  return f.has_dataset("series/" + name) ? f.open_dataset("series/" + name).read<double>() : std::vector<double>{};
}

// The rows of a T x ... snapshot dataset whose times lie in [from, to], one at a time.
void each_snapshot(const h5::File& f, const std::string& group, const std::string& name, double from, double to,
                   const std::function<void(const std::vector<double>&)>& visit) {
  if (!f.has_dataset(group + "/time") || !f.has_dataset(group + "/" + name)) return;
  const auto times = f.open_dataset(group + "/time").read<double>();
  const h5::Dataset data = f.open_dataset(group + "/" + name);
  for (std::size_t k = 0; k < times.size() && k < data.rows(); ++k)
    if (times[k] >= from && times[k] <= to) visit(data.read_rows<double>(k, 1));
}

}  // namespace

RunObservables read_observables(const fs::path& dir, const AccuracySettings& settings) {
  RunObservables o;
  const nlohmann::json summary = io::read_summary(dir);
  if (!summary.is_object()) {
    o.problem = "no summary.json";
    return o;
  }
  const auto wall = number(summary, "wall_time_s"), simulated = number(summary, "simulated_time_s");
  if (wall && simulated && *simulated > 0.0) o.wall_seconds_per_simulated_second = *wall / *simulated;
  o.threads = number(summary, "threads");
  try {
    const h5::File f = h5::File::open(dir / io::names::results);
    const auto t = series(f, "time");
    if (t.empty()) {
      o.problem = "results.h5 has no series";
      return o;
    }
    o.window_from_s = settings.window_from_s;
    o.window_to_s = t.back();
    const double from = o.window_from_s, to = o.window_to_s;
    const auto dp = series(f, "pressure_drop");
    if (dp.size() == t.size()) {
      const auto stats = analysis::window_statistics(t, dp, from, to);
      o.pressure_drop_mean_pa = stats.mean;
      o.pressure_drop_std_pa = stats.stddev;
      o.pressure_drop_frequency_hz = analysis::dominant_frequency(t, dp, from, to, settings.frequency_min_window_s);
    }
    const auto h = series(f, "bed_height");
    if (h.size() == t.size()) o.bed_height_mean_m = analysis::window_statistics(t, h, from, to).mean;
    const auto s = series(f, "mixing_entropy");
    if (s.size() == t.size() && std::any_of(s.begin(), s.end(), [](double v) { return std::isfinite(v); })) {
      for (std::size_t k = 0; k < t.size(); ++k)
        if (std::isfinite(s[k])) {
          o.mixing_entropy.time.push_back(t[k]);
          o.mixing_entropy.value.push_back(s[k]);
        }
      o.t95_s = analysis::threshold_crossing(o.mixing_entropy.time, o.mixing_entropy.value, 0.95).first;
      o.t80_s = analysis::threshold_crossing(o.mixing_entropy.time, o.mixing_entropy.value, 0.8).first;
    }

    // Particle snapshots in the window: the mean speed |v| and, for rods, <|cos|> of the axis to z.
    double speed_sum = 0.0, cos_sum = 0.0;
    std::size_t speeds = 0, axes = 0;
    each_snapshot(f, "particles", "velocity", from, to, [&](const std::vector<double>& v) {
      for (std::size_t i = 0; i + 2 < v.size(); i += 3) {
        const double speed = std::sqrt(v[i] * v[i] + v[i + 1] * v[i + 1] + v[i + 2] * v[i + 2]);
        if (std::isfinite(speed)) {
          speed_sum += speed;
          ++speeds;
        }
      }
    });
    each_snapshot(f, "particles", "axis", from, to, [&](const std::vector<double>& a) {
      for (std::size_t i = 0; i + 2 < a.size(); i += 3) {
        const double len = std::sqrt(a[i] * a[i] + a[i + 1] * a[i + 1] + a[i + 2] * a[i + 2]);
        if (len > 0.0 && std::isfinite(len)) {
          cos_sum += std::min(1.0, std::fabs(a[i + 2]) / len);
          ++axes;
        }
      }
    });
    if (speeds) o.particle_speed_mean_m_s = speed_sum / static_cast<double>(speeds);
    if (axes) o.axis_vertical_abs_cos_mean = cos_sum / static_cast<double>(axes);

    // Fluid snapshots in the window: the void fractions of the cells whose centre lies below z_max.
    if (f.has_group("fluid")) {
      const h5::Group fluid = f.open_group("fluid");
      if (fluid.has_attribute("cells") && fluid.has_attribute("cell_size") && fluid.has_attribute("origin")) {
        const auto cells = fluid.ints_attribute("cells");
        const auto size = fluid.doubles_attribute("cell_size");
        const auto origin = fluid.doubles_attribute("origin");
        if (cells.size() == 3 && size.size() == 3 && origin.size() == 3) {
          const auto layer = static_cast<std::size_t>(cells[0] * cells[1]);
          std::int64_t layers = 0;  // cells are z-major: the first `layers` layers lie below z_max
          while (layers < cells[2] &&
                 origin[2] + (static_cast<double>(layers) + 0.5) * size[2] < settings.void_fraction_z_max_m)
            ++layers;
          std::vector<double> eps;
          each_snapshot(f, "fluid", "fluid_fraction", from, to, [&](const std::vector<double>& field) {
            const std::size_t n = std::min(field.size(), layer * static_cast<std::size_t>(layers));
            eps.insert(eps.end(), field.begin(), field.begin() + static_cast<std::ptrdiff_t>(n));
          });
          o.void_fraction_histogram = analysis::unit_histogram(eps, settings.void_fraction_bin_width);
        }
      }
    }
  } catch (const Error& e) {
    o.problem = std::string("results.h5: ") + e.what();
  }
  return o;
}

namespace {

// S(t) in the archive: 6 significant digits for time and value (about 1e-6, far below any noise
// floor of the curve distance), so that an archived run is a few kilobytes.
ojson rounded(const std::vector<double>& v) {
  ojson a = ojson::array();
  for (double x : v) a.push_back(std::stod(printf_text("%.6g", x)));
  return a;
}

// Reads the archive's value at `key` of `j` (null: none); a wrong type is an InputError naming the place.
std::optional<double> archived_number(const ojson& j, const char* key, const std::string& where) {
  if (!j.contains(key) || j.at(key).is_null()) return std::nullopt;
  if (!j.at(key).is_number())
    throw InputError(where + "/" + key + ": expected a number or null, got " + j.at(key).dump());
  return j.at(key).get<double>();
}

std::vector<double> archived_numbers(const ojson& j, const char* key, const std::string& where) {
  std::vector<double> out;
  if (!j.contains(key)) return out;
  if (!j.at(key).is_array()) throw InputError(where + "/" + key + ": expected an array of numbers");
  for (const auto& x : j.at(key)) {
    if (!x.is_number()) throw InputError(where + "/" + key + ": expected an array of numbers, got " + x.dump());
    out.push_back(x.get<double>());
  }
  return out;
}

// The optional numbers of RunObservables, by their key in the archive.
const std::vector<std::pair<const char*, std::optional<double> RunObservables::*>>& archived_scalars() {
  static const std::vector<std::pair<const char*, std::optional<double> RunObservables::*>> list{
      {"pressure_drop_mean_pa", &RunObservables::pressure_drop_mean_pa},
      {"pressure_drop_std_pa", &RunObservables::pressure_drop_std_pa},
      {"pressure_drop_frequency_hz", &RunObservables::pressure_drop_frequency_hz},
      {"bed_height_mean_m", &RunObservables::bed_height_mean_m},
      {"particle_speed_mean_m_s", &RunObservables::particle_speed_mean_m_s},
      {"axis_vertical_abs_cos_mean", &RunObservables::axis_vertical_abs_cos_mean},
      {"t95_s", &RunObservables::t95_s},
      {"t80_s", &RunObservables::t80_s},
      {"wall_seconds_per_simulated_second", &RunObservables::wall_seconds_per_simulated_second},
      {"threads", &RunObservables::threads}};
  return list;
}

}  // namespace

ojson observables_json(const RunObservables& o) {
  ojson j;
  j["window_from_s"] = o.window_from_s;
  j["window_to_s"] = o.window_to_s;
  for (const auto& [key, member] : archived_scalars()) j[key] = optional(o.*member);
  j["mixing_entropy"] = {{"time", rounded(o.mixing_entropy.time)}, {"value", rounded(o.mixing_entropy.value)}};
  j["void_fraction_histogram"] = o.void_fraction_histogram;
  return j;
}

RunObservables observables_from_json(const ojson& j, const std::string& where) {
  if (!j.is_object()) throw InputError(where + ": expected an object, got " + j.dump());
  RunObservables o;
  o.window_from_s = archived_number(j, "window_from_s", where).value_or(0.0);
  o.window_to_s = archived_number(j, "window_to_s", where).value_or(0.0);
  for (const auto& [key, member] : archived_scalars()) o.*member = archived_number(j, key, where);
  if (j.contains("mixing_entropy")) {
    const auto& m = j.at("mixing_entropy");
    if (!m.is_object()) throw InputError(where + "/mixing_entropy: expected {\"time\": [...], \"value\": [...]}");
    o.mixing_entropy.time = archived_numbers(m, "time", where + "/mixing_entropy");
    o.mixing_entropy.value = archived_numbers(m, "value", where + "/mixing_entropy");
    if (o.mixing_entropy.time.size() != o.mixing_entropy.value.size())
      throw InputError(where + "/mixing_entropy: time and value differ in length");
  }
  o.void_fraction_histogram = archived_numbers(j, "void_fraction_histogram", where);
  return o;
}

namespace {

ojson settings_json(const AccuracySettings& a) {
  return {{"window_from_s", a.window_from_s},
          {"frequency_min_window_s", a.frequency_min_window_s},
          {"void_fraction_z_max_m", a.void_fraction_z_max_m},
          {"void_fraction_bin_width", a.void_fraction_bin_width}};
}

// The archive file: {"sweep", "note", "runs": {name: entry}}; none yet is an empty one, a damaged one an InputError.
ojson load_archive(const fs::path& file) {
  std::error_code ec;
  if (file.empty() || !fs::exists(file, ec)) return {{"runs", ojson::object()}};
  ojson a;
  try {
    a = ojson::parse(read_text_file(file));
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string() + ": not valid JSON (" + e.what() +
                     "); repair it from version control or delete it");
  }
  if (!a.is_object() || !a.contains("runs") || !a["runs"].is_object())
    throw InputError(file.string() + ": expected {\"runs\": {<run>: {...}}}, the archive of fluidbed compare --report");
  for (const auto& [name, entry] : a["runs"].items()) {
    const std::string where = file.string() + ": /runs/" + name;
    if (!entry.is_object() || !entry.contains("case") || !entry.contains("observables"))
      throw InputError(where + ": expected {\"case\", \"settings\", \"observables\", ...}");
    observables_from_json(entry["observables"], where + "/observables");  // every value's type, at once
  }
  return a;
}

// One run per line, so that a version-control diff shows which runs changed.
std::string archive_text(const ojson& a) {
  std::string text = "{\"sweep\": " + a.value("sweep", ojson("")).dump() +
                     ",\n \"note\": " + a.value("note", ojson("")).dump() + ",\n \"runs\": {";
  bool first = true;
  for (const auto& [name, entry] : a["runs"].items()) {
    text += std::string(first ? "\n" : ",\n") + "  " + ojson(name).dump() + ": " + entry.dump();
    first = false;
  }
  return text + "\n }\n}\n";
}

// One comparison of a run (or a seed) with reference seeds.
struct Observable {
  const char* name;
  const char* units;
  bool distance;  //!< a distance to the reference mean (one-sided: closer than the seeds is fine)
};

// The scalar observables in report order; mixing_time_s (t95, or t80 where some run of the
// comparison does not reach 0.95) and the two distances follow them.
const std::vector<std::pair<Observable, std::optional<double> RunObservables::*>>& scalars() {
  static const std::vector<std::pair<Observable, std::optional<double> RunObservables::*>> list{
      {{"pressure_drop_mean_pa", "Pa", false}, &RunObservables::pressure_drop_mean_pa},
      {{"pressure_drop_std_pa", "Pa", false}, &RunObservables::pressure_drop_std_pa},
      {{"pressure_drop_frequency_hz", "Hz", false}, &RunObservables::pressure_drop_frequency_hz},
      {{"bed_height_mean_m", "m", false}, &RunObservables::bed_height_mean_m},
      {{"particle_speed_mean_m_s", "m/s", false}, &RunObservables::particle_speed_mean_m_s},
      {{"axis_vertical_abs_cos_mean", "1", false}, &RunObservables::axis_vertical_abs_cos_mean}};
  return list;
}

double mean_of(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

std::optional<double> stddev_of(const std::vector<double>& v) {
  if (v.size() < 2) return std::nullopt;
  const double m = mean_of(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// {value, reference_mean, reference_std, reference_n, noise, deviation, within} of a value against
// reference values (distance: one-sided).
ojson judged(std::optional<double> value, const std::vector<double>& reference, bool distance, const char* units) {
  ojson j;
  j["value"] = optional(value);
  j["units"] = units;
  j["reference_n"] = reference.size();
  j["reference_mean"] = reference.empty() ? ojson(nullptr) : ojson(mean_of(reference));
  const auto s = stddev_of(reference);
  j["reference_std"] = optional(s);
  std::optional<double> noise;
  if (s) noise = 2.0 * *s * std::sqrt(1.0 + 1.0 / static_cast<double>(reference.size()));
  j["noise"] = optional(noise);
  if (value && !reference.empty() && noise && *noise > 0.0) {
    const double deviation = (*value - mean_of(reference)) / *noise;
    j["deviation"] = deviation;
    j["within_noise"] = distance ? deviation <= 1.0 : std::fabs(deviation) <= 1.0;
  } else if (value && !reference.empty() && noise) {  // the seeds agree exactly (a deterministic observable)
    const double difference = *value - mean_of(reference);
    j["deviation"] = difference == 0.0 ? ojson(0.0) : ojson(nullptr);
    j["within_noise"] = distance ? difference <= 0.0 : difference == 0.0;
  } else {
    j["deviation"] = nullptr;
    j["within_noise"] = nullptr;
  }
  if (!value)
    j["note"] = "the run gives no value";
  else if (reference.size() < 2)
    j["note"] = "fewer than two reference seeds give a value: no noise floor";
  return j;
}

// The observables of `candidate` against the seeds: scalars against the seeds' values, distances
// (to the seeds' mean) against each seed's distance to the mean of the other seeds.
ojson compare_with_seeds(const RunObservables& candidate, const std::vector<const RunObservables*>& seeds) {
  ojson out = ojson::object();
  for (const auto& [obs, member] : scalars()) {
    std::vector<double> ref;
    for (const RunObservables* s : seeds)
      if ((s->*member) && std::isfinite(*(s->*member))) ref.push_back(*(s->*member));
    if (!(candidate.*member) && ref.empty()) continue;  // e.g. no rods in the case: not an observable here
    out[obs.name] = judged(candidate.*member, ref, false, obs.units);
  }

  // Mixing time: t95 where every run of the comparison reaches 0.95, else t80 where all reach 0.8.
  const auto all_have = [&](std::optional<double> RunObservables::*m) {
    if (!(candidate.*m)) return false;
    return std::all_of(seeds.begin(), seeds.end(), [&](const RunObservables* s) { return (s->*m).has_value(); });
  };
  const bool any_mixing = !candidate.mixing_entropy.time.empty();
  if (any_mixing) {
    ojson mt;
    std::optional<double> RunObservables::*m = nullptr;
    double threshold = 0.0;
    if (all_have(&RunObservables::t95_s)) {
      m = &RunObservables::t95_s;
      threshold = 0.95;
    } else if (all_have(&RunObservables::t80_s)) {
      m = &RunObservables::t80_s;
      threshold = 0.8;
    }
    if (m) {
      std::vector<double> ref;
      for (const RunObservables* s : seeds) ref.push_back(*(s->*m));
      mt = judged(candidate.*m, ref, false, "s");
      mt["threshold"] = threshold;
    } else {
      mt = judged(std::nullopt, {}, false, "s");
      mt["note"] = "S does not reach 0.8 in every run of the comparison";
    }
    out["mixing_time_s"] = mt;
  }

  // Distances to the seeds' mean: the candidate's, against each seed's to the mean of the others.
  const auto distance = [&](const char* name, const char* units, auto&& measure) {
    // Two seeds give one distance twice (D is symmetric): no spread. Three are the least.
    std::vector<double> own;
    for (std::size_t i = 0; i < seeds.size() && seeds.size() >= 3; ++i) {
      std::vector<const RunObservables*> others;
      for (std::size_t k = 0; k < seeds.size(); ++k)
        if (k != i) others.push_back(seeds[k]);
      if (const auto d = measure(*seeds[i], others)) own.push_back(*d);
    }
    const auto d = measure(candidate, seeds);
    if (!d && own.empty()) return;
    ojson j = judged(d, own, true, units);
    j["reference_is"] = "each seed's distance to the mean of the other seeds";
    if (seeds.size() < 3) j["note"] = "a distance needs three reference seeds for a noise floor";
    out[name] = j;
  };
  distance("mixing_entropy_curve_largest_difference", "1",
           [](const RunObservables& c, const std::vector<const RunObservables*>& refs) -> std::optional<double> {
             std::vector<analysis::Curve> curves;
             for (const RunObservables* r : refs)
               if (!r->mixing_entropy.time.empty()) curves.push_back(r->mixing_entropy);
             if (curves.size() != refs.size() || refs.empty() || c.mixing_entropy.time.empty()) return std::nullopt;
             return analysis::largest_difference(c.mixing_entropy, analysis::mean_curve(curves));
           });
  distance("void_fraction_histogram_l1", "1",
           [](const RunObservables& c, const std::vector<const RunObservables*>& refs) -> std::optional<double> {
             if (refs.empty() || c.void_fraction_histogram.empty()) return std::nullopt;
             std::vector<double> mean(c.void_fraction_histogram.size(), 0.0);
             for (const RunObservables* r : refs) {
               if (r->void_fraction_histogram.size() != mean.size()) return std::nullopt;
               for (std::size_t k = 0; k < mean.size(); ++k)
                 mean[k] += r->void_fraction_histogram[k] / static_cast<double>(refs.size());
             }
             return analysis::l1_distance(c.void_fraction_histogram, mean);
           });
  return out;
}

// The worst (largest) deviation in noise units of a comparison, and whether every judged observable is within.
std::pair<std::optional<double>, bool> worst(const ojson& observables) {
  std::optional<double> w;
  bool all_within = true;
  for (const auto& [name, j] : observables.items()) {
    if (j["deviation"].is_number()) {
      const double d = std::fabs(j["deviation"].get<double>());
      if (!w || d > *w) w = d;
    }
    if (j["within_noise"].is_boolean() && !j["within_noise"].get<bool>()) all_within = false;
  }
  return {w, all_within};
}

// The run's settings that its reference seeds do not share: overlays and overrides, but not /seed.
std::vector<std::string> knobs(const PlannedRun& run, const std::vector<const PlannedRun*>& seeds) {
  std::vector<std::string> out;
  const auto shared = [&](auto&& has) {
    return !seeds.empty() && std::all_of(seeds.begin(), seeds.end(), [&](const PlannedRun* s) { return has(*s); });
  };
  for (const fs::path& o : run.overlays)
    if (!shared([&](const PlannedRun& s) {
          return std::find(s.overlays.begin(), s.overlays.end(), o) != s.overlays.end();
        }))
      out.push_back("overlay " + o.filename().string());
  for (const std::string& o : run.overrides) {
    if (o.rfind("/seed=", 0) == 0) continue;
    if (!shared([&](const PlannedRun& s) {
          return std::find(s.overrides.begin(), s.overrides.end(), o) != s.overrides.end();
        }))
      out.push_back(o);
  }
  if (run.case_file != (seeds.empty() ? run.case_file : seeds.front()->case_file))
    out.insert(out.begin(), "case " + run.case_file.filename().string());
  return out;
}

}  // namespace

ojson accuracy_report(const Sweep& sweep, const ojson& rows, ojson* archive_out) {
  // Every finished run's observables, from its folder, or else from the archive where it holds this
  // run's case and settings; and each run's U/U_mf (from the table rows).
  const fs::path& archive_file = sweep.accuracy.archive;
  ojson archive = load_archive(archive_file);
  ojson& archived = archive["runs"];
  const ojson settings_now = settings_json(sweep.accuracy);
  std::vector<std::optional<RunObservables>> observed(sweep.runs.size());
  std::vector<ojson> u(sweep.runs.size()), provenance(sweep.runs.size());
  std::vector<std::string> archive_refused(sweep.runs.size());
  for (std::size_t i = 0; i < sweep.runs.size() && i < rows.size(); ++i) {
    const PlannedRun& r = sweep.runs[i];
    u[i] = rows[i]["u_over_umf"];
    if (rows[i]["status"] == "finished") {
      const fs::path dir = rows[i]["dir"].get<std::string>();
      observed[i] = read_observables(dir, sweep.accuracy);
      provenance[i] = {{"source", "folder"}};
      if (archive_file.empty() || !observed[i]->problem.empty()) continue;
      const ojson manifest = read_json_file(dir / io::names::manifest);
      ojson entry;
      entry["git_commit"] = manifest.is_object() ? manifest.value("git_commit", ojson(nullptr)) : ojson(nullptr);
      entry["git_dirty"] = manifest.is_object() ? manifest.value("git_dirty", ojson(nullptr)) : ojson(nullptr);
      entry["settings"] = settings_now;
      entry["case"] = read_json_file(dir / io::names::case_json);
      entry["observables"] = observables_json(*observed[i]);
      const bool same = archived.contains(r.name) && archived[r.name].is_object() &&
                        archived[r.name].value("case", ojson()) == entry["case"] &&
                        archived[r.name].value("settings", ojson()) == entry["settings"] &&
                        archived[r.name].value("observables", ojson()) == entry["observables"];
      if (!same) {
        entry["archived"] = utc_now();
        archived[r.name] = entry;
      }
      continue;
    }
    if (!archived.contains(r.name)) continue;
    const ojson& entry = archived[r.name];
    const std::string where = archive_file.string() + ": /runs/" + r.name;
    std::string why;
    if (entry.value("settings", ojson()) != settings_now) {
      why = "archived with other accuracy settings (" + entry.value("settings", ojson()).dump() + ")";
    } else {
      try {
        std::optional<double> later_end;
        const auto diff =
            case_differences(nlohmann::json::parse(entry["case"].dump()), planned_case(r).json(), &later_end);
        if (!diff.empty())
          why = "archived for another case (" + diff.front() +
                (diff.size() > 1 ? ", and " + std::to_string(diff.size() - 1) + " more" : std::string()) + ")";
        else if (later_end)
          why = "archived to an earlier /time/end";
      } catch (const InputError& e) {
        why = std::string("its case does not load: ") + e.what();
      }
    }
    if (!why.empty()) {
      archive_refused[i] = why;
      continue;
    }
    observed[i] = observables_from_json(entry["observables"], where + "/observables");
    provenance[i] = {{"source", "archive"},
                     {"archived", entry.value("archived", ojson(nullptr))},
                     {"git_commit", entry.value("git_commit", ojson(nullptr))}};
  }
  if (archive_out) {
    archive["sweep"] = sweep.name;
    archive["note"] =
        "The observables of each finished run of " + sweep.file.filename().string() +
        ", kept by fluidbed compare --report (docs/accuracy.md, The archive): a run whose folder is gone counts "
        "from here while its case and the accuracy settings are the same.";
    *archive_out = archive;
  }
  const auto usable = [&](std::size_t i) { return observed[i] && observed[i]->problem.empty(); };

  ojson report;
  report["sweep"] = sweep.name;
  report["settings"] = settings_now;
  report["settings"]["noise"] = "2 s sqrt(1 + 1/n), s the reference seeds' sample standard deviation";

  // The reference groups, split by case and U/U_mf: each (group, case, U) is one reference.
  struct Reference {
    std::size_t group;
    std::string case_name;
    ojson u;
    std::vector<std::size_t> runs;  // all of its runs
  };
  std::vector<Reference> references;
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    const PlannedRun& r = sweep.runs[i];
    if (!sweep.groups[r.group].reference) continue;
    auto it = std::find_if(references.begin(), references.end(), [&](const Reference& ref) {
      return ref.group == r.group && ref.case_name == r.case_name && ref.u == u[i];
    });
    if (it == references.end()) it = references.insert(references.end(), Reference{r.group, r.case_name, u[i], {}});
    it->runs.push_back(i);
  }
  const auto seeds_of = [&](const Reference& ref) {
    std::vector<const RunObservables*> seeds;
    for (std::size_t i : ref.runs)
      if (usable(i)) seeds.push_back(&*observed[i]);
    return seeds;
  };
  const auto speed = [&](const std::vector<std::size_t>& runs) -> std::optional<double> {
    std::vector<double> w;
    for (std::size_t i : runs)
      if (usable(i) && observed[i]->wall_seconds_per_simulated_second)
        w.push_back(*observed[i]->wall_seconds_per_simulated_second);
    if (w.empty()) return std::nullopt;
    return mean_of(w);
  };

  ojson refs = ojson::array();
  for (const Reference& ref : references) {
    ojson j;
    j["group"] = sweep.groups[ref.group].name;
    j["case"] = ref.case_name;
    j["u_over_umf"] = ref.u;
    ojson runs = ojson::array(), missing = ojson::array();
    ojson from_archive = ojson::object();  // seed -> {"source", "archived", "git_commit"}
    for (std::size_t i : ref.runs) {
      (usable(i) ? runs : missing).push_back(sweep.runs[i].name);
      if (usable(i) && provenance[i].value("source", "") == "archive") from_archive[sweep.runs[i].name] = provenance[i];
    }
    j["seeds"] = runs;
    j["seeds_missing"] = missing;
    j["seeds_from_archive"] = from_archive;
    ojson refused = ojson::object();
    for (std::size_t i : ref.runs)
      if (!archive_refused[i].empty()) refused[sweep.runs[i].name] = archive_refused[i];
    if (!refused.empty()) j["archive_refused"] = refused;
    j["wall_seconds_per_simulated_second"] = optional(speed(ref.runs));
    // The noise floor: the seeds' mean, s and noise per observable (the comparison of any one
    // seed with all of them carries these; its own value is not reported).
    const auto seeds = seeds_of(ref);
    ojson floor = ojson::object();
    if (!seeds.empty()) {
      const ojson self = compare_with_seeds(*seeds.front(), seeds);
      for (const auto& [name, o] : self.items()) {
        ojson e;
        for (const char* key :
             {"units", "reference_n", "reference_mean", "reference_std", "noise", "threshold", "note", "reference_is"})
          if (o.contains(key)) e[key] = o[key];
        if (e.contains("note") && e["note"] == "the run gives no value") e.erase("note");
        floor[name] = e;
      }
    }
    j["observables"] = floor;
    if (seeds.size() < 2) j["note"] = "fewer than two finished seeds: no noise floor";
    refs.push_back(j);
  }
  report["references"] = refs;

  ojson compared = ojson::array();
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    const PlannedRun& r = sweep.runs[i];
    const GroupInfo& g = sweep.groups[r.group];
    if (g.reference) continue;
    ojson j;
    j["run"] = r.name;
    j["case"] = r.case_name;
    j["group"] = g.name;
    j["u_over_umf"] = u[i];
    const Reference* ref = nullptr;
    for (const Reference& candidate : references) {
      const bool group_ok = g.compared_with.empty() || sweep.groups[candidate.group].name == g.compared_with;
      if (group_ok && candidate.case_name == r.case_name && candidate.u == u[i]) {
        ref = &candidate;
        break;
      }
    }
    j["status"] = rows.size() > i ? rows[i]["status"] : ojson("not run");
    if (!provenance[i].is_null()) j["results"] = provenance[i];
    if (!archive_refused[i].empty()) j["archive_refused"] = archive_refused[i];
    if (!ref) {
      j["reference"] = nullptr;
      j["note"] = "no reference group has runs of case '" + r.case_name + "' at this U/U_mf";
      compared.push_back(j);
      continue;
    }
    std::vector<const PlannedRun*> seed_plans;
    for (std::size_t k : ref->runs) seed_plans.push_back(&sweep.runs[k]);
    j["reference"] = sweep.groups[ref->group].name;
    j["knobs"] = knobs(r, seed_plans);
    if (!usable(i)) {
      j["note"] = observed[i] ? "results unreadable: " + observed[i]->problem : std::string("not finished");
      compared.push_back(j);
      continue;
    }
    const RunObservables& o = *observed[i];
    const auto ref_speed = speed(ref->runs);
    j["wall_seconds_per_simulated_second"] = optional(o.wall_seconds_per_simulated_second);
    j["threads"] = optional(o.threads);
    j["speed_up"] =
        optional(ref_speed && o.wall_seconds_per_simulated_second && *o.wall_seconds_per_simulated_second > 0
                     ? std::optional<double>(*ref_speed / *o.wall_seconds_per_simulated_second)
                     : std::nullopt);
    const auto seeds = seeds_of(*ref);
    const ojson obs = compare_with_seeds(o, seeds);
    const auto [w, all_within] = worst(obs);
    j["worst_deviation"] = optional(w);
    j["all_within_noise"] = seeds.size() >= 2 ? ojson(all_within) : ojson(nullptr);
    j["observables"] = obs;
    compared.push_back(j);
  }
  report["runs"] = compared;
  return report;
}

std::string accuracy_markdown(const Sweep& sweep, const ojson& report) {
  const auto num = [](const ojson& v, const char* format) {
    return v.is_number() ? printf_text(format, v.get<double>()) : std::string("—");
  };
  std::string md = "# " + sweep.name + ": error budget\n\n";
  md += "Written by `fluidbed compare` on " + utc_now() +
        " (docs/accuracy.md). Statistics over t >= " + num(report["settings"]["window_from_s"], "%g") +
        " s; noise = 2 s sqrt(1 + 1/n) of the reference seeds; deviation in noise units, |deviation| <= 1 is "
        "within the noise (distances: deviation <= 1).\n\n";
  md += "## References (the noise floor)\n\n";
  md += "| reference | case | U/U_mf | seeds | wall s per simulated s | observable | mean | s | noise |\n";
  md += "|---|---|---:|---:|---:|---|---:|---:|---:|\n";
  for (const auto& ref : report["references"]) {
    bool first = true;
    for (const auto& [name, o] : ref["observables"].items()) {
      md += "| " + (first ? ref["group"].get<std::string>() : std::string()) + " | " +
            (first ? ref["case"].get<std::string>() : std::string()) + " | " +
            (first ? num(ref["u_over_umf"], "%.4g") : std::string()) + " | " +
            (first ? std::to_string(ref["seeds"].size()) : std::string()) + " | " +
            (first ? num(ref["wall_seconds_per_simulated_second"], "%.0f") : std::string()) + " | " + name +
            (o.contains("threshold") ? " (S = " + num(o["threshold"], "%g") + ")" : std::string()) +
            (o.contains("note") && !o["reference_mean"].is_number() ? " (" + o["note"].get<std::string>() + ")"
                                                                    : std::string()) +
            " | " + num(o["reference_mean"], "%.4g") + " | " + num(o["reference_std"], "%.3g") + " | " +
            num(o["noise"], "%.3g") + " |\n";
      first = false;
    }
    if (first)
      md += "| " + ref["group"].get<std::string>() + " | " + ref["case"].get<std::string>() + " | " +
            num(ref["u_over_umf"], "%.4g") + " | 0 | — | no finished seed | | | |\n";
  }
  // Where the values come from when some are not from the runs' folders.
  std::string archived_runs, refused_runs;
  const auto note_sources = [&](const std::string& name, const ojson& results, const ojson& refused) {
    if (results.is_object() && results.value("source", "") == "archive")
      archived_runs += "- " + name + ": archived " + results.value("archived", ojson("?")).dump() + ", build " +
                       results.value("git_commit", ojson("?")).dump() + "\n";
    if (refused.is_string()) refused_runs += "- " + name + ": " + refused.get<std::string>() + "\n";
  };
  for (const auto& ref : report["references"]) {
    for (const auto& [seed, results] : ref["seeds_from_archive"].items()) note_sources(seed, results, nullptr);
    if (ref.contains("archive_refused"))
      for (const auto& [name, why] : ref["archive_refused"].items()) note_sources(name, nullptr, why);
  }
  for (const auto& run : report["runs"])
    note_sources(run["run"].get<std::string>(), run.value("results", ojson(nullptr)),
                 run.value("archive_refused", ojson(nullptr)));
  if (!archived_runs.empty())
    md += "\nFrom the archive " + sweep.accuracy.archive.filename().string() + " (their folders are not here):\n\n" +
          archived_runs;
  if (!refused_runs.empty()) md += "\nArchived but not used (and not finished here):\n\n" + refused_runs;
  md += "\n## Compared runs\n\n";
  md += "| run | knobs | reference | speed-up | worst deviation | all within | not within |\n";
  md += "|---|---|---|---:|---:|---|---|\n";
  for (const auto& run : report["runs"]) {
    std::string knob_text, outside;
    if (run.contains("knobs"))
      for (const auto& k : run["knobs"])
        knob_text += (knob_text.empty() ? "" : ", ") + ("`" + k.get<std::string>() + "`");
    if (run.contains("observables"))
      for (const auto& [name, o] : run["observables"].items())
        if (o["within_noise"].is_boolean() && !o["within_noise"].get<bool>())
          outside += (outside.empty() ? "" : ", ") + name + " (" + num(o["deviation"], "%+.2f") + ")";
    std::string within = "—";
    if (run.contains("all_within_noise") && run["all_within_noise"].is_boolean())
      within = run["all_within_noise"].get<bool>() ? "yes" : "no";
    if (run.contains("note")) within = run["note"].get<std::string>();
    md += "| " + run["run"].get<std::string>() + " | " + knob_text + " | " +
          (run["reference"].is_string() ? run["reference"].get<std::string>() : std::string("—")) + " | " +
          num(run.value("speed_up", ojson(nullptr)), "%.2f") + " | " +
          num(run.value("worst_deviation", ojson(nullptr)), "%.2f") + " | " + within + " | " + outside + " |\n";
  }
  return md;
}

void write_accuracy(const Sweep& sweep, const fs::path& out, const ojson& rows) {
  if (!sweep.has_reference()) return;
  ojson archive;
  const ojson report = accuracy_report(sweep, rows, &archive);
  write_file_atomically(out / "accuracy.json", report.dump(2) + "\n");
  write_file_atomically(out / "accuracy.md", accuracy_markdown(sweep, report));
  if (sweep.accuracy.archive.empty()) return;
  std::error_code ec;
  fs::create_directories(sweep.accuracy.archive.parent_path(), ec);
  write_file_atomically(sweep.accuracy.archive, archive_text(archive));
}

}  // namespace fluidbed::sweep
