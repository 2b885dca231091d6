#pragma once
// Sweep files of `fluidbed compare` (docs/study.md): a short JSON list of groups, each a set of
// named cases times a list of override sets, expanded into named runs.
//
//   {
//     "name": "mema2020",                                  results folder runs/<name> by default
//     "overlays": ["fast.json"],                           merge patches of every run (--overlay), relative to this file
//     "set": {"/time/end": 20.0},                          overrides of every run
//     "groups": [
//       {"cases": {"ar1": "ar1.json", "ar4_mp": "ar4_mp.json"},          case files, relative to this file
//        "sweep": {"/fluid/inlet/u_over_umf": [1.6, 1.7, 2.0]}},         -> ar1_1.6, ar1_1.7, ..., ar4_mp_2.0
//       {"cases": {"ar4_mp_drag_only": {"file": "ar4_mp_drag_only.json", "set": {...}}},
//        "sets": {"slow": {"/fluid/inlet/u_over_umf": 1.6}}}             -> ar4_mp_drag_only_slow
//     ],
//     "figures": {"fig3": {"kind": "mixing_entropy", "cases": ["ar1", "ar4_mp"], "u_over_umf": [1.6, 2.9]}}
//   }
//
// The error budget (docs/accuracy.md): a group with "reference": true holds the seed runs of the
// reference settings; every other run is compared with the reference runs of the same case and
// U/U_mf, or with the group that its group names in "compared_with". "accuracy": {...} at the top
// sets the observables' window and the archive of their values (AccuracySettings).
//
// Groups and case entries ({"file", "overlays", "set"}) may name "overlays" too. A run's case is
// its case file and extends chain, then the overlays (the sweep's, the group's, the case's), then
// the overrides, later ones winning: the sweep's "set", the group's "set", the case's "set", then
// the swept values (or the named set). Every error is one line
// "<file>: <JSON pointer>: <what>; <valid choices or hint>", all of them reported together.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fluidbed::sweep {

//! One run of a sweep: `fluidbed run <case_file> --overlay <overlays>... --set <overrides>...` into runs/<name>.
struct PlannedRun {
  std::string name;                             //!< unique in the sweep, folder-safe ([A-Za-z0-9._-])
  std::string case_name;                        //!< the case (model variant) it belongs to, e.g. "ar1"
  std::size_t group = 0;                        //!< index into "groups"
  std::filesystem::path case_file;              //!< absolute, lexically normal
  std::vector<std::filesystem::path> overlays;  //!< merge patches (--overlay), absolute, in the order they apply
  std::vector<std::string> overrides;           //!< "/json/pointer=<JSON value>", in the order they apply
  std::string where;                            //!< "<sweep file>: /groups/0", for messages
};

//! A group of a sweep file, as far as the error budget needs it.
struct GroupInfo {
  std::string name;           //!< "name", or "" if it has none
  bool reference = false;     //!< "reference": true: its runs are seeds of the reference settings
  std::string compared_with;  //!< "compared_with": a reference group's name, or "" (match by case and U/U_mf)
};

//! "accuracy": how the observables are taken (docs/accuracy.md).
struct AccuracySettings {
  double window_from_s = 1.0;           //!< statistics over [window_from_s, end]: after the start-up
  double frequency_min_window_s = 3.0;  //!< no dominant frequency from a shorter window
  double void_fraction_z_max_m = 0.3;   //!< the cells below this height (the paper's Fig. 7)
  double void_fraction_bin_width = 0.05;
  //! "archive": the file (absolute; empty: none) where the report keeps each finished run's
  //! observables, so that a run whose folder is gone still counts (sweep/accuracy.hpp).
  std::filesystem::path archive;
};

//! A loaded and validated sweep file.
struct Sweep {
  std::filesystem::path file;
  std::string name;  //!< "name" or the file's stem
  std::string description;
  std::vector<std::string> case_names;                //!< in order of first appearance
  std::vector<PlannedRun> runs;                       //!< in file order; identical duplicates appear once
  nlohmann::json figures = nlohmann::json::object();  //!< name -> validated specification
  std::vector<GroupInfo> groups;                      //!< in file order (PlannedRun::group indexes it)
  AccuracySettings accuracy;

  //! True if some group is a reference group (compare then writes accuracy.json and accuracy.md).
  bool has_reference() const;
};

//! Reads and validates a sweep file. Throws InputError with every problem (file missing, JSON
//! syntax with line and column, unknown keys with a did-you-mean, wrong types, case files that do
//! not exist, pointers that are not JSON pointers, duplicate run names, figures that name unknown
//! cases or runs, a "compared_with" that names no reference group, a reference group without runs).
Sweep load_sweep(const std::filesystem::path& file);

//! A name made folder-safe: each run of characters outside [A-Za-z0-9._-] becomes one '-', or
//! nothing at either end ("[10, 10, 70]" -> "10-10-70", "-1" -> "-1"); "" for "." and "..".
std::string safe_name(const std::string& text);

//! True if `name` is non-empty, folder-safe and not "." or "..".
bool is_safe_name(const std::string& name);

//! The figure kinds a sweep may ask for, with their keys (docs/study.md).
const std::vector<std::string>& figure_kinds();

}  // namespace fluidbed::sweep
