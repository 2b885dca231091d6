#pragma once
// The tiny DEM-only case of the run tests: a bed file and a case file in a folder.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "common/files.hpp"
#include "io/state_file.hpp"

namespace fluidbed::test {

// A bed of 320 spheres (d = 5.3 mm) on a jittered 8 x 8 x 5 lattice with random velocities, the
// lower half colour 0; and a case that runs it for `end` seconds in a 52 x 52 x 300 mm column.
inline std::filesystem::path tiny_case(const std::filesystem::path& dir, double end = 0.06) {
  std::filesystem::create_directories(dir);
  ParticleStore s;
  set_material(s, Shape{ShapeKind::sphere, 5.3e-3, 5.3e-3}, 2500.0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> jitter(-3e-4, 3e-4), speed(-0.1, 0.1);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        s.id.push_back(static_cast<std::int64_t>(s.id.size()));
        s.colour.push_back(k < 2 || (k == 2 && j < 4) ? 0 : 1);
        s.position.push_back(
            {0.004 + 0.006 * i + jitter(rng), 0.004 + 0.006 * j + jitter(rng), 0.005 + 0.006 * k + jitter(rng)});
        s.velocity.push_back({speed(rng), speed(rng), speed(rng)});
        s.omega.push_back({});
      }
  io::write_particle_state(dir / "bed.h5", s, {{"made_by", "tests/run"}});
  const nlohmann::json c = {
      {"description", "tiny DEM-only test case"},
      {"seed", 3},
      {"domain", {{"size", {0.052, 0.052, 0.3}}}},
      {"time", {{"end", end}, {"dem_step", 1e-5}}},
      {"particles",
       {{"count", 320},
        {"shape", "sphere"},
        {"diameter", 5.3e-3},
        {"density", 2500.0},
        {"initial", {{"file", "bed.h5"}}}}},
      {"output", {{"snapshot_interval", 0.01}, {"series_interval", 0.002}, {"checkpoint_interval", 0.02}}},
      {"analysis", {{"mixing", {{"grid", {2, 2, 10}}}}}}};
  write_file_atomically(dir / "tiny.json", c.dump(2));
  return dir / "tiny.json";
}

}  // namespace fluidbed::test
