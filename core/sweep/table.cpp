#include "sweep/table.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>

#include "common/errors.hpp"
#include "common/files.hpp"
#include "common/text.hpp"
#include "io/hdf5.hpp"
#include "io/results.hpp"

namespace fluidbed::sweep {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

ojson read_json_file(const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return nullptr;
  try {
    return ojson::parse(read_text_file(file));
  } catch (const std::exception&) {
    return nullptr;
  }
}

namespace {

ojson at_or_null(const ojson& j, const std::string& pointer) {
  const ojson::json_pointer p(pointer);
  return j.is_object() && j.contains(p) ? j.at(p) : ojson(nullptr);
}

std::optional<double> number(const ojson& v) {
  if (v.is_number()) return v.get<double>();
  return std::nullopt;
}

ojson optional(const std::optional<double>& v) { return v && std::isfinite(*v) ? ojson(*v) : ojson(nullptr); }

// Initial bed height (first series sample) and its mean over the last half of the run.
std::pair<std::optional<double>, std::optional<double>> bed_heights(const fs::path& dir) {
  std::error_code ec;
  const fs::path file = dir / io::names::results;
  if (!fs::is_regular_file(file, ec)) return {};
  try {
    const h5::File f = h5::File::open(file);
    if (!f.has_dataset("series/time") || !f.has_dataset("series/bed_height")) return {};
    const auto t = f.read_dataset<double>("series/time");
    const auto h = f.read_dataset<double>("series/bed_height");
    if (t.empty() || t.size() != h.size()) return {};
    const double from = 0.5 * t.back();
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < t.size(); ++k)
      if (t[k] >= from && std::isfinite(h[k])) {
        sum += h[k];
        ++n;
      }
    return {std::isfinite(h.front()) ? std::optional<double>(h.front()) : std::nullopt,
            n ? std::optional<double>(sum / static_cast<double>(n)) : std::nullopt};
  } catch (const std::exception&) {
    return {};
  }
}

std::string fmt(const ojson& v, const char* format) {
  return v.is_number() ? printf_text(format, v.get<double>()) : "—";
}

std::string duration(const ojson& v) { return v.is_number() ? duration_text(v.get<double>()) : "—"; }

// A Markdown table cell: no '|' or line break inside.
std::string cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n' || c == '\r')
      out += ' ';
    else
      out += c;
  }
  return out;
}

std::string csv_field(const ojson& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return v.dump();
  const std::string s = v.is_string() ? v.get<std::string>() : v.dump();
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", &tm);
  return buf;
}

ojson table_rows(const Sweep& sweep, const fs::path& out, const std::vector<RunOutcome>& outcomes) {
  ojson rows = ojson::array();
  for (std::size_t i = 0; i < sweep.runs.size(); ++i) {
    const PlannedRun& plan = sweep.runs[i];
    const RunOutcome outcome = i < outcomes.size() ? outcomes[i] : RunOutcome{"not run", std::nullopt, ""};
    const fs::path dir = run_dir(out, plan.name);
    const ojson summary = read_json_file(dir / io::names::summary);
    ojson case_json = read_json_file(dir / io::names::case_json);
    if (case_json.is_null() && outcome.action != "refused") {
      try {
        case_json = ojson::parse(planned_case(plan).json().dump());
      } catch (const std::exception&) {
      }
    }

    // Status: what the folder says, else what this invocation saw.
    std::string status = "not run";
    const std::string folder_status = summary.is_object() ? summary.value("status", "") : "";
    if (outcome.action == "refused")
      status = "refused";
    else if (folder_status == "finished")
      status = "finished";
    else if (folder_status == "failed")
      status = "failed";
    else if (folder_status == "stopped" || outcome.action == "interrupted")
      status = "stopped";
    else if (outcome.exit_code && *outcome.exit_code != 0)
      status = "failed";
    else if (folder_status == "running" && outcome.action == "report")
      status = "unfinished";  // --report: the run may still be going, or was stopped; it resumes
    else if (folder_status == "running")
      status = "stopped";
    std::string error = outcome.error;
    if (error.empty() && status == "failed" && summary.is_object() && summary.contains("error") &&
        summary.at("error").is_string())
      error = summary.at("error").get<std::string>();

    ojson row;
    row["run"] = plan.name;
    row["case"] = plan.case_name;
    row["group"] = plan.group;
    row["u_over_umf"] = at_or_null(case_json, "/fluid/inlet/u_over_umf");
    row["status"] = status;
    row["action"] = outcome.action;
    row["exit_code"] = outcome.exit_code ? ojson(*outcome.exit_code) : ojson(nullptr);
    row["error"] = error.empty() ? ojson(nullptr) : ojson(error);
    row["simulated_time_s"] = at_or_null(summary, "/simulated_time_s");
    row["end_time_s"] = at_or_null(summary, "/end_time_s");
    if (row["end_time_s"].is_null()) row["end_time_s"] = at_or_null(case_json, "/time/end");
    row["t95_s"] = at_or_null(summary, "/t95_s");
    row["t95_last_up_crossing_s"] = at_or_null(summary, "/t95_last_up_crossing_s");
    row["t95_stays_above"] = at_or_null(summary, "/t95_stays_above");
    row["mixing_threshold"] = at_or_null(summary, "/mixing_threshold");
    row["mixing_entropy_final"] = at_or_null(summary, "/mixing_entropy_final");
    row["random_mixture_entropy"] = at_or_null(summary, "/random_mixture_entropy");
    row["mean_pressure_drop_pa"] = at_or_null(summary, "/mean_pressure_drop_pa");

    // M g / A: the bed weight over the cross-section, what the fluidised bed's pressure drop
    // should equal (docs/design.md §6 rung 4).
    std::optional<double> weight;
    const auto mass = number(at_or_null(summary, "/total_particle_mass_kg"));
    const ojson g = at_or_null(case_json, "/gravity"), L = at_or_null(case_json, "/domain/size");
    if (mass && g.is_array() && g.size() == 3 && L.is_array() && L.size() == 3 && L[0].is_number() &&
        L[1].is_number()) {
      const double gx = g[0].get<double>(), gy = g[1].get<double>(), gz = g[2].get<double>();
      weight = *mass * std::sqrt(gx * gx + gy * gy + gz * gz) / (L[0].get<double>() * L[1].get<double>());
    }
    row["bed_weight_pa"] = optional(weight);
    const auto dp = number(row["mean_pressure_drop_pa"]);
    row["pressure_drop_ratio"] =
        optional(dp && weight && *weight > 0 ? std::optional<double>(*dp / *weight) : std::nullopt);
    const auto [h0, h_mean] = bed_heights(dir);
    row["bed_height_initial_m"] = optional(h0);
    row["bed_height_mean_m"] = optional(h_mean);
    row["bed_expansion"] = optional(h0 && h_mean && *h0 > 0 ? std::optional<double>(*h_mean / *h0) : std::nullopt);
    row["wall_time_s"] = at_or_null(summary, "/wall_time_s");
    row["threads"] = at_or_null(summary, "/threads");
    row["particle_count"] = at_or_null(summary, "/particle_count");
    row["overrides"] = join(plan.overrides, " ");
    row["dir"] = fs::absolute(dir).lexically_normal().string();
    row["log"] = fs::absolute(log_file(out, plan.name)).lexically_normal().string();
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string table_csv(const ojson& rows) {
  std::string out;
  if (rows.empty()) return out;
  bool first = true;
  for (const auto& [key, v] : rows.front().items()) {
    out += (first ? "" : ",") + key;
    first = false;
  }
  out += "\n";
  for (const auto& row : rows) {
    first = true;
    for (const auto& [key, v] : row.items()) {
      out += (first ? "" : ",") + csv_field(v);
      first = false;
    }
    out += "\n";
  }
  return out;
}

std::string table_markdown(const Sweep& sweep, const fs::path& out, const ojson& rows) {
  std::string md = "# " + sweep.name + ": sweep results\n\n";
  if (!sweep.description.empty()) md += sweep.description + "\n\n";
  md += "Sweep file `" + sweep.file.string() + "`, folder `" + out.string() + "`; written by `fluidbed compare` on " +
        utc_now() + ". Columns: docs/study.md.\n\n";
  md +=
      "| case | run | U/U_mf | t95 [s] | stays above | S final | Δp [Pa] | M g/A [Pa] | H/H0 | wall time | status |\n";
  md += "|---|---|---:|---:|---|---:|---:|---:|---:|---:|---|\n";
  std::vector<const ojson*> problems;
  for (const auto& row : rows) {
    std::string t95 = fmt(row["t95_s"], "%.4g");
    if (row["t95_s"].is_null() && row["mixing_entropy_final"].is_number()) t95 = "not reached";
    std::string stays = "—";
    if (row["t95_stays_above"].is_boolean() && row["t95_s"].is_number()) {
      stays = row["t95_stays_above"].get<bool>() ? "yes" : "no";
      if (!row["t95_stays_above"].get<bool>() && row["t95_last_up_crossing_s"].is_number())
        stays += " (last up-crossing " + fmt(row["t95_last_up_crossing_s"], "%.4g") + " s)";
    }
    std::string status = row["status"].get<std::string>();
    if (status == "finished" && row["action"] == "skipped") status += " (earlier)";
    if (status == "finished" && row["action"] == "resumed") status += " (resumed)";
    if (status == "stopped" || status == "not run" || status == "unfinished") {
      if (row["simulated_time_s"].is_number() && row["end_time_s"].is_number())
        status += " at t = " + fmt(row["simulated_time_s"], "%.4g") + " of " + fmt(row["end_time_s"], "%.4g") + " s";
    }
    if (status == "failed" || status == "refused" || status == "stopped") problems.push_back(&row);
    if ((status.rfind("failed", 0) == 0) && row["exit_code"].is_number())
      status += " (exit " + row["exit_code"].dump() + ")";
    md += "| " + cell(row["case"].get<std::string>()) + " | " + cell(row["run"].get<std::string>()) + " | " +
          fmt(row["u_over_umf"], "%.4g") + " | " + t95 + " | " + stays + " | " +
          fmt(row["mixing_entropy_final"], "%.4f") + " | " + fmt(row["mean_pressure_drop_pa"], "%.0f") + " | " +
          fmt(row["bed_weight_pa"], "%.0f") + " | " + fmt(row["bed_expansion"], "%.3g") + " | " +
          duration(row["wall_time_s"]) + " | " + cell(status) + " |\n";
  }
  if (!problems.empty()) {
    md += "\n## Runs that did not finish\n\n";
    for (const ojson* row : problems) {
      md += "- `" + (*row)["run"].get<std::string>() + "` (" + (*row)["status"].get<std::string>();
      if ((*row)["exit_code"].is_number()) md += ", exit " + (*row)["exit_code"].dump();
      md += "): " +
            cell((*row)["error"].is_string() ? (*row)["error"].get<std::string>() : std::string("no error recorded")) +
            " — log `" + (*row)["log"].get<std::string>() + "`\n";
    }
  }
  return md;
}

void write_tables(const Sweep& sweep, const fs::path& out, const ojson& rows) {
  write_file_atomically(out / "table.csv", table_csv(rows));
  write_file_atomically(out / "table.md", table_markdown(sweep, out, rows));
  ojson doc;
  doc["sweep"] = {{"file", fs::absolute(sweep.file).lexically_normal().string()},
                  {"name", sweep.name},
                  {"description", sweep.description},
                  {"out", fs::absolute(out).lexically_normal().string()},
                  {"cases", sweep.case_names}};
  doc["figures"] = ojson::parse(sweep.figures.dump());
  doc["runs"] = rows;
  write_file_atomically(out / "compare.json", doc.dump(2) + "\n");
}

bool all_finished(const ojson& rows) {
  for (const auto& row : rows)
    if (row["status"] != "finished") return false;
  return true;
}

}  // namespace fluidbed::sweep
