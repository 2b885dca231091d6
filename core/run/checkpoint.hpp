#pragma once
// checkpoint.h5 of a results folder: the full state a resumed run needs to continue with results
// identical to an uninterrupted run on the same thread count (written atomically):
//
//   /              attributes format = "fluidbed checkpoint", format_version, step (DEM steps done),
//                  time [s], timing (JSON text: wall time and per-stage wall times so far)
//   /particles     the ParticleStore (io/state_file.hpp layout, in the engine's order, with forces)
//   /dem           contact histories (dem::ContactState): pairs/{id_a, id_b, shear, roll},
//                  walls/{id, wall, cap, shear, roll}, ids, force, torque
//   /series        the time series so far (io::Series layout)
//   /output        particle_times, fluid_times: the snapshots written so far
//   /stages/<name> state of each coupling stage (pipeline/stage.hpp), written by the stage, random
//                  generators included (the DEM-only pipeline draws no random numbers after the bed)
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dem/engine.hpp"
#include "io/results.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::run {

inline constexpr const char* checkpoint_format = "fluidbed checkpoint";
inline constexpr std::int64_t checkpoint_version = 1;

struct Checkpoint {
  std::int64_t step = 0;  //!< DEM steps done
  double time = 0.0;      //!< step * dt [s]
  ParticleStore particles;
  dem::ContactState contacts;
  nlohmann::json timing = nlohmann::json::object();
  io::Series series;
  std::vector<double> particle_times, fluid_times;
};

//! Writes a checkpoint atomically. `extra` (may be empty) writes the /stages group of further stages.
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& cp,
                      const std::function<void(h5::Group& stages)>& extra = {});

//! Reads a checkpoint. `extra` (may be empty) reads the /stages group. Throws InputError if the
//! file is missing or is not a checkpoint.
Checkpoint read_checkpoint(const std::filesystem::path& path,
                           const std::function<void(const h5::Group& stages)>& extra = {});

}  // namespace fluidbed::run
