#pragma once
// Initial beds (docs/numerics.md §7): insertion without overlap, settling under gravity until at rest,
// colouring by height into two equal halves. Case keys: /particles/initial/generate/* (below),
// /seed. Spheres: a jittered simple-cubic lattice. Rods: a lattice of nearly horizontal rods with
// random tilts, alternating x and y per layer, or random insertion in batches poured onto the
// bed (random sequential addition with the exact segment-distance overlap test).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "common/vec3.hpp"
#include "dem/engine.hpp"
#include "dem/parameters.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::dem {

//! /particles/initial/generate (keys and defaults as in core/case/schema.json). Lengths in m,
//! speeds in m/s, times in s, energies in J.
struct BedSpec {
  std::string method =
      "auto";  //!< auto (lattice for spheres, tilted_lattice for rods), lattice, tilted_lattice, random_batches
  Vec3 region_min{0.0, 0.0, 0.0};  //!< insertion region, clipped to the column
  Vec3 region_max{0.0, 0.0, 0.0};  //!< a component <= 0: the column's extent
  double spacing = 0.0;            //!< lattice pitch; 0: from the particle size (d + 0.1 d; rods: room for the tilt)
  double jitter = 0.2;             //!< lattice sites moved by up to +-jitter x (clearance / 2) per component, in [0, 1]
  double tilt_deg = 15.0;          //!< tilted_lattice: rods turned by up to +-tilt about two axes normal to their axis
  int batch_size = 2500;           //!< random_batches: particles per batch
  double batch_interval = 0.1;     //!< random_batches: simulated time between batches
  double initial_speed = 0.1;      //!< |v| of the random initial velocities (random directions)
  double settle_friction = -1.0;   //!< sliding friction (particles and walls) while settling; < 0: /contact/friction
  double settle_rolling_friction =
      -1.0;                 //!< rolling friction (particles and walls) while settling; < 0: /contact/rolling_friction
  double max_speed = 1e-3;  //!< settled when every |v| is below this ...
  double max_kinetic_energy = 1e-8;  //!< ... and the mean kinetic energy per particle below this
  double max_time = 5.0;             //!< settling longer than this is an error (RunError)
  bool colour_by_height = true;      //!< colour_by: "height" or "none"
  std::uint64_t seed = 1;            //!< /seed
  double check_interval = 0.01;      //!< how often the rest criteria are evaluated (not a case key)

  //! /particles/initial/generate/* and /seed of a validated case that has a generate block.
  static BedSpec from_case(const Case& c);
  nlohmann::json to_json() const;
};

//! Height and packing of a bed in the column [0,Lx]x[0,Ly]: the height is the highest particle
//! point; the mean solid fraction is N V_p / (Lx Ly H); the bulk solid fraction counts the
//! particle centres in the slab 0.25 H < z < 0.75 H (away from floor and surface).
struct BedGeometry {
  double height = 0.0;  //!< [m]
  double solid_fraction_mean = 0.0;
  double solid_fraction_bulk = 0.0;
  double centre_of_mass_z = 0.0;  //!< [m]
};
BedGeometry measure_bed(const ParticleStore& store, const Vec3& domain);

struct BedReport {
  std::string method;
  double settle_friction = 0.0;  //!< the sliding and rolling friction the bed settled with
  double settle_rolling_friction = 0.0;
  bool settled = false;
  double settle_time = 0.0;  //!< simulated [s]
  std::int64_t steps = 0;
  double max_speed = 0.0;                    //!< at the end of settling [m/s]
  double kinetic_energy_per_particle = 0.0;  //!< [J]
  double contacts_per_particle = 0.0;
  int quenches = 0;        //!< velocities zeroed because only rattlers still moved (see bed_generator.cpp)
  double wall_time = 0.0;  //!< [s]
  BedGeometry geometry;
  nlohmann::json to_json() const;  //!< provenance for the particle-state file
};

//! Fills `store` (shape and material set; its size is the particle count) with a settled bed:
//! insertion, settling with `params` (sliding friction replaced by spec.settle_friction), then
//! zero velocities and spins, colour 0 for the lower half by centre height (ties by id), and the
//! store sorted by id. Throws InputError when the region cannot hold the particles, RunError when
//! the bed is not at rest after spec.max_time. If `contacts` is given it receives the contact
//! histories at the end of settling (keyed by ids; Engine::import_state continues from them
//! without the transient of re-loading the tangential and rolling springs).
BedReport generate_bed(const Parameters& params, const BedSpec& spec, ParticleStore& store,
                       ContactState* contacts = nullptr);

}  // namespace fluidbed::dem
