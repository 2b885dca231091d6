#pragma once
// manifest.json of a results folder: what produced the run (docs/design.md §5): fluidbed version, git
// commit of the source tree, compiler, build type and arch, HDF5 version, plugin files with their
// SHA-256, threads, seeds, host, start time, command line.
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fluidbed::io {

struct ManifestInput {
  std::filesystem::path case_file;              //!< as given on the command line
  std::vector<std::string> command_line;        //!< argv
  std::vector<std::filesystem::path> overlays;  //!< the --overlay files
  std::vector<std::string> overrides;           //!< the --set arguments
  int threads = 1;
  std::int64_t seed = 0;                            //!< /seed
  std::vector<std::filesystem::path> plugin_files;  //!< libraries of the models the case uses
  nlohmann::json bed = nullptr;                     //!< where the initial state came from (file, hash, provenance)
};

//! The manifest object. Keys: fluidbed_version, git_commit (of the source tree when the binary was
//! built; null if it was not a git checkout), git_dirty, compiler, build_type, arch, hdf5_version,
//! plugins [{file, sha256}], threads, seed, host, start_time (UTC, ISO 8601), command_line,
//! case_file, overlays [{file, sha256}], overrides, bed, resumes [].
nlohmann::json make_manifest(const ManifestInput& input);

//! Now as "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_timestamp();

}  // namespace fluidbed::io
