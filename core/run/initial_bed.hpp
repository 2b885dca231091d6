#pragma once
// The initial particles of a run (docs/case-layout.md, /particles/initial):
//   list      explicit particles (verification cases)
//   file      a particle-state file (io/state_file.hpp), relative to the case file that sets it,
//             `{seed}` in its name replaced by /seed; it must hold the case's count, shape, size and
//             density. A /dem group in it (contact histories of a settled bed, dem/state_io.hpp
//             layout) is continued from. A bed that fluidbed generated stores its specification
//             (bed_specification); without `generate` a file whose stored specification differs
//             from the case's particles or contact law is an input error naming the keys.
//   generate  the bed generator (dem/bed_generator.hpp); with `file` the file is a cache: loaded if
//             present and made from the case's specification, else generated (again) and written
//             there, with its contact histories unless it settled with another friction.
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

//! What a generated bed is made from, as case JSON pointer -> value: the particle block, the DEM
//! step, gravity, the column and the contact law (not the neighbour-list skin) and, when the case
//! has a generate block, every generator key and /seed. Stored in the bed file (info/specification).
nlohmann::json bed_specification(const Case& c);

//! The keys of `wanted` (a bed_specification) that differ in a bed file's `stored` one, as
//! "<pointer> (bed file: <value>, case: <value>)". A key that the stored specification lacks (a
//! file written before the key existed) counts as the key's schema default.
std::vector<std::string> specification_differences(const nlohmann::json& stored, const nlohmann::json& wanted);

//! Where the case's bed lives: /particles/initial/file, unless that file holds a bed made for
//! another specification and the case has a generate block; then beside it, named by the case's
//! specification (beds/ar1.seed1.h5 -> beds/ar1.seed1.spec-<8 hex of its sha256>.h5), so that the
//! runs of a sweep whose knobs change the bed (stiffness, DEM step) keep one file each instead of
//! making one file again and again. Empty for a case without a bed file.
std::filesystem::path bed_location(const Case& c);

//! True if the case's bed file (bed_location) exists and stores the case's bed specification, so
//! that a run loads it instead of generating it; false if it is missing, made for another case,
//! stores no specification or cannot be read.
bool bed_file_is_current(const Case& c);

//! The particles to start from. Throws InputError (bad or mismatching bed file, missing file
//! without generate), RunError (a generated bed that does not come to rest).
InitialBed initial_bed(const Case& c, int threads);

}  // namespace fluidbed::run
