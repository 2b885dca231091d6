#pragma once
// The results table of a sweep (docs/study.md): one row per run, read from its results folder
// (summary.json, case.json, the bed-height series of results.h5), written as
//
//   OUT/table.csv    every column, numbers in shortest round-trip form, empty for none
//   OUT/table.md     the columns people read, and the failed runs with their errors
//   OUT/compare.json the sweep, its figures and the rows (what tools/plots/plot_sweep.py reads)
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "sweep/runner.hpp"
#include "sweep/sweep.hpp"

namespace fluidbed::sweep {

//! "2026-12-17 20:17 UTC": when a table or report was written.
std::string utc_now();

//! A results folder's JSON file (summary.json, case.json, manifest.json); null if it is missing or
//! not valid JSON.
nlohmann::ordered_json read_json_file(const std::filesystem::path& file);

//! One row per run, in sweep order; keys (in this order): run, case, group, u_over_umf, status
//! (finished, failed, stopped, refused, not run), action (this invocation: ran, resumed, skipped,
//! refused, interrupted, not run), exit_code, error, simulated_time_s, end_time_s, t95_s,
//! t95_last_up_crossing_s, t95_stays_above, mixing_threshold, mixing_entropy_final,
//! random_mixture_entropy, mean_pressure_drop_pa, bed_weight_pa (M g / A), pressure_drop_ratio
//! (their quotient), bed_height_initial_m (first series sample), bed_height_mean_m (mean over the
//! last half of the run, the window of the pressure drop), bed_expansion (their quotient),
//! wall_time_s, threads, particle_count, overrides, dir, log. Missing values are null.
nlohmann::ordered_json table_rows(const Sweep& sweep, const std::filesystem::path& out,
                                  const std::vector<RunOutcome>& outcomes);

std::string table_csv(const nlohmann::ordered_json& rows);
std::string table_markdown(const Sweep& sweep, const std::filesystem::path& out, const nlohmann::ordered_json& rows);

//! Writes table.csv, table.md and compare.json into `out` (atomically).
void write_tables(const Sweep& sweep, const std::filesystem::path& out, const nlohmann::ordered_json& rows);

//! True if every row's status is "finished".
bool all_finished(const nlohmann::ordered_json& rows);

}  // namespace fluidbed::sweep
