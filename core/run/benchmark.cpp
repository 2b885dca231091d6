#include "run/benchmark.hpp"

#include "common/log.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "case/case.hpp"
#include "common/errors.hpp"
#include "common/files.hpp"
#include "common/text.hpp"
#include "io/results.hpp"
#include "io/sha256.hpp"
#include "registry/registry.hpp"
#include "run/driver.hpp"

namespace fluidbed::run {
namespace {

// Bump when the way the cached state is made changes, so that old cache folders are not reused.
constexpr const char* kCacheVersion = "bench-coupled-v1";
// The cache folder's record of what it holds, written once the developing run has finished.
constexpr const char* kCacheRecord = "bench_coupled.json";

//! The 1, 5 and 15 minute load averages of /proc/loadavg; null where it cannot be read.
nlohmann::json load_average() {
  std::ifstream in("/proc/loadavg");
  double a = 0.0, b = 0.0, c = 0.0;
  if (!(in >> a >> b >> c)) return nullptr;
  return {a, b, c};
}

//! The case with its --set overrides and, for the developing run, the developing time as its end;
//! snapshots and checkpoints only at that end (the folder holds one state, not a film).
std::vector<std::string> developing_overrides(const CoupledBenchmarkOptions& o) {
  std::vector<std::string> sets = o.overrides;
  const std::string t = printf_g(o.develop_s, 17);
  for (const char* ptr : {"/time/end", "/output/snapshot_interval", "/output/checkpoint_interval"})
    sets.push_back(std::string(ptr) + "=" + t);
  return sets;
}

//! Folder name and key of the cached state of `c` (the developing case): the merged case as the
//! developing run sees it, and the absolute bed file, which a relative path does not name alone.
std::pair<std::string, std::string> cache_key(const Case& c, const std::filesystem::path& case_file) {
  std::string key = std::string(kCacheVersion) + "\n" + c.json().dump();
  if (c.has("/particles/initial/file"))
    key += "\n" + std::filesystem::absolute(bed_file(c)).lexically_normal().string();
  const std::string hash = io::sha256_hex(key).substr(0, 16);
  return {case_file.stem().string() + "-" + hash, key};
}

//! The cached state's folder: reused when its record holds the same key and its checkpoint is
//! there, else (missing, another key, an interrupted developing run) made again with run_case.
std::filesystem::path cached_state(const CoupledBenchmarkOptions& o) {
  if (!(o.develop_s > 0.0) || !std::isfinite(o.develop_s))
    throw InputError("fluidbed bench coupled --develop: must be a positive number of seconds, got " +
                     printf_g(o.develop_s));
  const std::vector<std::string> sets = developing_overrides(o);
  const Case dev = load_case(o.case_file, sets, &plugin_registry(), o.overlays);
  // The developing run ends on a coupling step (say so here rather than about the --set it gets).
  const double cfd = dev.number("/time/cfd_step"), k = std::round(o.develop_s / cfd);
  if (!(k >= 1.0) || std::fabs(k * cfd - o.develop_s) > 1e-9 * o.develop_s)
    throw InputError("fluidbed bench coupled --develop: " + printf_g(o.develop_s) +
                     " s is not a positive whole multiple of /time/cfd_step (" + printf_g(cfd) + " s)");
  const auto [name, key] = cache_key(dev, o.case_file);
  const std::filesystem::path root = o.cache_dir.empty() ? default_coupled_cache_dir() : o.cache_dir;
  const std::filesystem::path dir = root / name;
  std::error_code ec;
  if (std::filesystem::exists(dir / kCacheRecord, ec) && std::filesystem::exists(dir / io::names::checkpoint, ec)) {
    try {
      const nlohmann::json record = nlohmann::json::parse(read_text_file(dir / kCacheRecord));
      if (record.value("key", std::string()) == key) {
        spdlog::info("bench coupled: the developed state of {} from {}", o.case_file.string(), dir.string());
        return dir;
      }
    } catch (const nlohmann::json::exception&) {
      // a damaged record: develop again
    }
  }
  if (std::filesystem::exists(dir, ec)) {
    spdlog::info("bench coupled: {} is not a finished state of this case; developing it again", dir.string());
    std::filesystem::remove_all(dir, ec);
    if (ec) throw RunError("bench coupled: cannot remove the stale cache folder " + dir.string() + ": " + ec.message());
  }
  std::filesystem::create_directories(root, ec);
  if (ec) throw RunError("bench coupled: cannot create the cache folder " + root.string() + ": " + ec.message());
  spdlog::info("bench coupled: developing {} for {} s simulated, once (cached in {})", o.case_file.string(),
               printf_g(o.develop_s), dir.string());
  RunOptions r;
  r.case_file = o.case_file;
  r.overlays = o.overlays;
  r.overrides = sets;
  r.out = dir;
  r.threads = o.threads;
  r.command_line = o.command_line;
  const RunResult result = run_case(r);
  if (result.stopped())
    throw RunError("bench coupled: the developing run in " + dir.string() +
                   " was stopped by a signal; the next bench coupled develops it again");
  write_file_atomically(
      dir / kCacheRecord,
      nlohmann::json{{"key", key}, {"case", o.case_file.string()}, {"develop_s", o.develop_s}}.dump(2) + "\n");
  return dir;
}

double us(double seconds, double per) { return per > 0.0 ? 1e6 * seconds / per : 0.0; }

}  // namespace

std::filesystem::path default_coupled_cache_dir() {
  std::filesystem::path base;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg)
    base = std::filesystem::path(xdg) / "fluidbed";
  else if (const char* home = std::getenv("HOME"); home && *home)
    base = std::filesystem::path(home) / ".cache" / "fluidbed";
  else
    base = std::filesystem::temp_directory_path() / "fluidbed-cache";
  return base / "bench-coupled";
}

nlohmann::ordered_json run_coupled_benchmark(const CoupledBenchmarkOptions& o) {
  ErrorList errors;
  if (o.steps < 1)
    errors.add("fluidbed bench coupled --steps: must be a positive integer, got " + std::to_string(o.steps));
  if (o.warmup_steps < 0)
    errors.add("fluidbed bench coupled: warm-up steps must be >= 0, got " + std::to_string(o.warmup_steps));
  if (o.threads && *o.threads < 1)
    errors.add("fluidbed bench coupled --threads: must be at least 1, got " + std::to_string(*o.threads));
  errors.throw_if_any();
  // The case as it is timed (checked before any work, and before a developing run).
  const Case c = load_case(o.case_file, o.overrides, &plugin_registry(), o.overlays);
  if (!c.has("/fluid"))
    throw InputError(c.where("/fluid") + ": the case has no fluid (DEM-only), so no coupling step to time");

  std::filesystem::path dir;
  std::string source;
  if (o.from) {
    dir = *o.from;
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec))
      throw InputError("fluidbed bench coupled --from " + dir.string() + ": no such results folder");
    if (!std::filesystem::exists(dir / io::names::checkpoint, ec))
      throw InputError("fluidbed bench coupled --from " + dir.string() + ": no " + io::names::checkpoint +
                       " (not a results folder of fluidbed run, or the run stopped before its first checkpoint)");
    source = "run folder";
  } else {
    dir = cached_state(o);
    source = "cache";
  }
  const nlohmann::json load_start = load_average();
  const StepTimings t = time_coupling_steps(c, dir / io::names::checkpoint, o.threads, o.warmup_steps, o.steps);
  const nlohmann::json load_end = load_average();

  const double steps = static_cast<double>(t.steps);
  // A particle-step as in bench dem: one particle through one DEM step (the coupling step's DEM
  // sub-steps times the particles), so that the figures compare with docs/dem.md.
  const double particle_steps = steps * static_cast<double>(t.dem_steps_per_coupling_step) *
                                static_cast<double>(std::max<std::size_t>(t.particles, 1));
  using ordered = nlohmann::ordered_json;  // stages and parts in the order of the step
  ordered stages = ordered::object(), per_particle = ordered::object(), parts = ordered::object();
  double staged = 0.0;
  for (const auto& s : t.stages) {
    stages[s.name] = us(s.seconds, steps);
    per_particle[s.name] = us(s.seconds, particle_steps);
    staged += s.seconds;
    if (s.parts.empty()) continue;
    ordered p = ordered::object();
    for (const auto& [part, seconds] : s.parts) p[part] = us(seconds, steps);
    parts[s.name] = p;
  }
  const double simulated = steps * t.coupling_step_s;
  ordered out = ordered::object();
  out["case"] = o.case_file.string();
  out["from"] = dir.string();
  out["state"] = source;
  out["state_time_s"] = t.state_time_s;
  out["steps"] = t.steps;
  out["warmup_steps"] = t.warmup_steps;
  out["threads"] = t.threads;
  out["particles"] = t.particles;
  out["dem_steps_per_coupling_step"] = t.dem_steps_per_coupling_step;
  out["coupling_step_s"] = t.coupling_step_s;
  out["wall_time_s"] = t.wall_s;
  out["us_per_coupling_step"] = us(t.wall_s, steps);
  out["us_per_particle_step"] = us(t.wall_s, particle_steps);
  out["simulated_s_per_wall_hour"] = t.wall_s > 0.0 ? 3600.0 * simulated / t.wall_s : 0.0;
  out["stages"] = stages;
  out["parts"] = parts;
  out["stages_us_per_particle_step"] = per_particle;
  // the loop and the clock reads between the stages
  out["unstaged_us_per_coupling_step"] = us(std::max(0.0, t.wall_s - staged), steps);
  out["rebuilds"] = t.rebuilds;
  out["load_average_start"] = load_start;
  out["load_average_end"] = load_end;
  out["overrides"] = o.overrides;
  return out;
}

}  // namespace fluidbed::run
