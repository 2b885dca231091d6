#include "io/manifest.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <ctime>

#include "common/build_info.hpp"
#include "io/git_info.hpp"
#include "io/sha256.hpp"

namespace fluidbed::io {

std::string utc_timestamp() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json make_manifest(const ManifestInput& in) {
  nlohmann::json m;
  m["fluidbed_version"] = build_info::version;
  // The commit the binary was built from (a copied binary run beside a newer checkout names its own).
  m["git_commit"] = build_info::git_known ? nlohmann::json(build_info::git_commit) : nlohmann::json(nullptr);
  m["git_dirty"] = build_info::git_known ? nlohmann::json(build_info::git_dirty) : nlohmann::json(nullptr);
  m["source_dir"] = build_info::source_dir;
  m["compiler"] = build_info::compiler;
  m["build_type"] = build_info::build_type;
  m["arch"] = build_info::arch;
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  m["hdf5_version"] = std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(release);
  m["plugins"] = nlohmann::json::array();
  for (const auto& file : in.plugin_files)
    m["plugins"].push_back({{"file", std::filesystem::absolute(file).string()}, {"sha256", sha256_file(file)}});
  m["threads"] = in.threads;
  m["seed"] = in.seed;
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  m["host"] = host;
  m["start_time"] = utc_timestamp();
  m["command_line"] = in.command_line;
  m["case_file"] =
      in.case_file.empty() ? nlohmann::json(nullptr) : nlohmann::json(std::filesystem::absolute(in.case_file).string());
  m["overlays"] = nlohmann::json::array();
  for (const auto& f : in.overlays)
    m["overlays"].push_back({{"file", std::filesystem::absolute(f).string()}, {"sha256", sha256_file(f)}});
  m["overrides"] = in.overrides;
  m["bed"] = in.bed;
  m["resumes"] = nlohmann::json::array();
  return m;
}

}  // namespace fluidbed::io
