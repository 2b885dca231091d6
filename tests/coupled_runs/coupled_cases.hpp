#pragma once
// Small coupled cases for the tests: bed files and case files written into a folder, and a helper
// that runs a case in process through the full driver (run::run_case with the standard coupling).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "../io/scratch.hpp"
#include "common/files.hpp"
#include "io/state_file.hpp"
#include "common/errors.hpp"
#include "coupling/stages.hpp"
#include "registry/registry.hpp"
#include "run/driver.hpp"

namespace fluidbed::test {

using Json = nlohmann::json;

//! Runs `case_file` with `overrides` into `out` on `threads` threads, no progress line.
inline Json run_coupled(const std::filesystem::path& case_file, const std::filesystem::path& out,
                        const std::vector<std::string>& overrides = {}, int threads = 1,
                        pipeline::StageFactory stages = {}) {
  run::RunOptions o;
  o.case_file = case_file;
  o.out = out;
  o.overrides = overrides;
  o.threads = threads;
  o.progress_on_terminal = false;
  o.stages = std::move(stages);
  return run::run_case(o).summary;
}

//! A fixed bed of 3 mm spheres (1442 kg/m^3) on a cubic lattice of 3 mm, jittered by up to
//! +-0.3 mm, filling z < `height` of a 60 x 60 mm column: 5 x 5 x 5 particles per 15 mm cell.
inline std::filesystem::path write_lattice_bed(const std::filesystem::path& file, double height, std::size_t* count) {
  ParticleStore s;
  set_material(s, Shape{ShapeKind::sphere, 3e-3, 3e-3}, 1442.0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> jitter(-3e-4, 3e-4);
  const int layers = static_cast<int>(height / 3e-3 + 0.5);
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) {
        s.id.push_back(static_cast<std::int64_t>(s.id.size()));
        s.colour.push_back(0);
        s.position.push_back(
            {1.5e-3 + 3e-3 * i + jitter(rng), 1.5e-3 + 3e-3 * j + jitter(rng), 1.5e-3 + 3e-3 * k + jitter(rng)});
        s.velocity.push_back({});
        s.omega.push_back({});
      }
  std::filesystem::create_directories(file.parent_path());
  io::write_particle_state(file, s, {{"made_by", "tests/coupled_runs: jittered cubic lattice"}});
  if (count) *count = s.size();
  return file;
}

//! A small fluidised bed: `count` spheres of 5.3 mm (1442 kg/m^3, the AR-1 particles) on a loose
//! jittered lattice of 6 mm pitch in a 60 x 60 x 450 mm column of 4 x 4 x 30 cells, with the AR-1
//! drag (Hoelzer-Sommerfeld x Di Felice); the inflow is ramped to u_over_umf x 1.58 m/s over 0.05 s.
inline std::filesystem::path small_bed_case(const std::filesystem::path& dir, std::size_t count, double end,
                                            double u_over_umf = 2.0) {
  std::filesystem::create_directories(dir);
  ParticleStore s;
  set_material(s, Shape{ShapeKind::sphere, 5.3e-3, 5.3e-3}, 1442.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-3e-4, 3e-4), speed(-0.05, 0.05);
  for (std::size_t n = 0; n < count; ++n) {
    const std::size_t i = n % 9, j = (n / 9) % 9, k = n / 81;
    s.id.push_back(static_cast<std::int64_t>(n));
    s.colour.push_back(k % 2 == 0 ? 0 : 1);
    s.position.push_back(
        {0.006 + 0.006 * i + jitter(rng), 0.006 + 0.006 * j + jitter(rng), 0.003 + 0.006 * k + jitter(rng)});
    s.velocity.push_back({speed(rng), speed(rng), speed(rng)});
    s.omega.push_back({});
  }
  io::write_particle_state(dir / "bed.h5", s, {{"made_by", "tests/coupled_runs"}});
  const Json c = {
      {"description", "small fluidised bed of AR-1 spheres (tests/coupled_runs)"},
      {"domain", {{"size", {0.06, 0.06, 0.45}}}},
      {"time", {{"end", end}, {"dem_step", 1e-5}, {"cfd_step", 1e-4}}},
      {"particles",
       {{"count", count},
        {"shape", "sphere"},
        {"diameter", 5.3e-3},
        {"density", 1442.0},
        {"initial", {{"file", "bed.h5"}}}}},
      {"fluid", {{"cells", {4, 4, 30}}, {"inlet", {{"u_mf", 1.58}, {"u_over_umf", u_over_umf}, {"ramp_time", 0.05}}}}},
      {"hydrodynamics", {{"drag", {{"model", "hoelzer_sommerfeld"}, {"params", {{"voidage", "di_felice"}}}}}}},
      {"output", {{"snapshot_interval", 0.02}, {"series_interval", 0.002}, {"checkpoint_interval", 0.02}}}};
  write_file_atomically(dir / "bed.json", c.dump(2));
  return dir / "bed.json";
}

//! The case files of cases/verification.
inline std::filesystem::path verification_case(const std::string& name) {
  return std::filesystem::path(FLUIDBED_SOURCE_DIR) / "cases" / "verification" / (name + ".json");
}

// Throws at a given coupling step: a run that dies after a checkpoint.
class Crash : public pipeline::CouplingStage {
 public:
  explicit Crash(std::int64_t at) : at_(at) {}
  std::string name() const override { return "crash"; }
  std::string describe() const override { return "crash: test stage"; }
  void step(ParticleStore&, double) override {
    if (++calls_ == at_) throw RunError("simulated crash at coupling step " + std::to_string(calls_));
  }
  void save(h5::Group& g) const override { g.set_attribute("calls", calls_); }
  void load(const h5::Group& g) override { calls_ = g.int_attribute("calls"); }

 private:
  std::int64_t at_, calls_ = 0;
};

inline pipeline::StageFactory coupling_with_crash(std::int64_t at) {
  return [at](const Case& c, ParticleStore& p) {
    auto stages = coupling::make_stages(c, p, plugin_registry());
    stages.push_back(std::make_unique<Crash>(at));
    return stages;
  };
}

}  // namespace fluidbed::test
