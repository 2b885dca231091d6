#pragma once
// The error budget of a sweep (docs/accuracy.md): each run's observables, read from its results
// folder, against the spread of the reference seeds, written by `fluidbed compare` when the sweep
// has a reference group:
//
//   OUT/accuracy.json  per reference group its seeds and noise floor; per compared run its knobs,
//                      wall seconds per simulated second, speed-up, and per observable the value,
//                      reference mean, standard deviation, noise, deviation in noise units, within
//   OUT/accuracy.md    the same as tables
//   ARCHIVE            with "accuracy": {"archive": FILE} in the sweep: every finished run's
//                      observables, build and merged case (one line per run, for version
//                      control). A run whose folder is not finished here counts from its archived
//                      values while its case (case_differences) and the accuracy settings are
//                      the same, so that a campaign spread over machines or sessions whose run
//                      folders are gone keeps its seeds; an entry that no longer matches is
//                      named in the report with the reason, and not used.
//
// Noise: a candidate is within the noise when |x - mean| <= 2 s sqrt(1 + 1/n), s the sample
// standard deviation of the n reference seeds (the half-width of a 95 % prediction interval of one
// more seed, with 2 for Student's t); the deviation is (x - mean) / (2 s sqrt(1 + 1/n)). With fewer
// than two seeds there is no noise floor and the report says so.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/observables.hpp"
#include "sweep/sweep.hpp"

namespace fluidbed::sweep {

//! What one finished run gives (null where it gives nothing, e.g. no rods, no fluid, a short window).
struct RunObservables {
  std::string problem;  //!< non-empty: the folder could not be read (why)
  double window_from_s = 0.0, window_to_s = 0.0;
  std::optional<double> pressure_drop_mean_pa, pressure_drop_std_pa, pressure_drop_frequency_hz;
  std::optional<double> bed_height_mean_m, particle_speed_mean_m_s, axis_vertical_abs_cos_mean;
  std::optional<double> t95_s, t80_s;           //!< first sample with S >= 0.95 (0.8), counted from t = 0
  analysis::Curve mixing_entropy;               //!< S(t), the whole run
  std::vector<double> void_fraction_histogram;  //!< fractions per bin, cells below the height, window
  std::optional<double> wall_seconds_per_simulated_second;
  std::optional<double> threads;
};

//! Reads the observables of the run in `dir` (results.h5, its snapshots, summary.json).
RunObservables read_observables(const std::filesystem::path& dir, const AccuracySettings& settings);

//! The archive's form of a run's observables (S(t) to 6 significant digits), and back; a wrong
//! type is an InputError naming `where` and the key.
nlohmann::ordered_json observables_json(const RunObservables& o);
RunObservables observables_from_json(const nlohmann::ordered_json& j, const std::string& where);

//! The report: {"settings", "references": [...], "runs": [...]} (docs/accuracy.md lists every key).
//! `rows` are table_rows() of the sweep (status, dir). With `archive_out`, the sweep's archive as
//! it is to be written (the finished runs' entries added or renewed).
nlohmann::ordered_json accuracy_report(const Sweep& sweep, const nlohmann::ordered_json& rows,
                                       nlohmann::ordered_json* archive_out = nullptr);

std::string accuracy_markdown(const Sweep& sweep, const nlohmann::ordered_json& report);

//! Writes accuracy.json and accuracy.md into `out` (atomically), if the sweep has a reference group.
void write_accuracy(const Sweep& sweep, const std::filesystem::path& out, const nlohmann::ordered_json& rows);

}  // namespace fluidbed::sweep
