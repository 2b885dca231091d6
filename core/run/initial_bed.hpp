#pragma once
// The initial particles of a run (docs/case-layout.md, /particles/initial):
//   list      explicit particles (verification cases)
//   file      a particle-state file (io/state_file.hpp), relative to the case file that sets it;
//             it must hold the case's count, shape, size and density. A /dem group in it (contact
//             histories of a settled bed, dem/state_io.hpp layout) is continued from.
//   generate  the bed generator (dem/bed_generator.hpp); with `file` the file is a cache: loaded if
//             present, else generated and written there (with its contact histories).
#include <nlohmann/json.hpp>
#include <optional>

#include "case/case.hpp"
#include "dem/engine.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::run {

struct InitialBed {
  ParticleStore particles;
  std::optional<dem::ContactState> contacts;  //!< histories of a settled bed (step reset to 0)
  nlohmann::json provenance;  //!< {"source": "list" | "file" | "generated", "file", "sha256", "info"}, for the manifest
};

//! The particles to start from. Throws InputError (bad or mismatching bed file, missing file
//! without generate), RunError (a generated bed that does not come to rest).
InitialBed initial_bed(const Case& c, int threads);

}  // namespace fluidbed::run
