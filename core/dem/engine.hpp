#pragma once
// The DEM engine: spheres or spherocylinders in the column [0,Lx]x[0,Ly]x[0,Lz] with four side
// walls, the bottom plate (z = 0) and, with a closed top (Parameters::closed_top, the default), the
// lid z = Lz; with an open top particles above it are counted.
//
// Per step (velocity Verlet, as LIGGGHTS fix nve/sphere; docs/numerics.md §4.6):
//   1. half kick v += dt/2 a, drift x += dt v (rods: L += dt/2 T, axis turned about L/I_t),
//   2. neighbour list rebuilt when some point of some axis moved more than skin/2 (§5),
//   3. contact forces and torques (pairs from the half list, then walls),
//   4. half kick with the new forces.
// The hydrodynamic terms of the ParticleStore (drag_beta, fluid_velocity: Crank-Nicolson drag
// in every half kick; hydro_force, hydro_torque: held fixed) are applied when the store has them.
//
// The engine works on the store in place. At each rebuild it re-sorts the particles by cell
// (ParticleStore::id stays the identity), so particle indices change then; anything that keeps
// indices across step() calls must use ids. Threads: OpenMP, the particles split into one
// contiguous range per thread; forces on particles of a later range are applied after the loop
// in a fixed order, so a given case and thread count give bit-identical results.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dem/parameters.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::dem {

//! Accumulated wall time per stage [s].
struct StageTimes {
  double neighbour = 0.0;    //!< rebuild checks excluded (they are part of integration)
  double forces = 0.0;       //!< pair and wall contacts
  double integration = 0.0;  //!< kicks, drift, rebuild criterion, NaN check
};

struct Statistics {
  std::int64_t steps = 0;
  std::int64_t rebuilds = 0;
  std::int64_t pair_contacts = 0;      //!< touching particle pairs at the last force evaluation
  std::int64_t wall_contacts = 0;      //!< touching wall contacts (rods: per cap) at the last evaluation
  double contacts_per_particle = 0;    //!< mean coordination number, 2 pair_contacts / N (walls excluded)
  std::int64_t neighbour_pairs = 0;    //!< entries of the half list
  std::int64_t particles_outside = 0;  //!< centres outside the column after the last step
  std::int64_t large_overlaps = 0;     //!< contact evaluations with overlap > R so far (bad insertion)
  // The deepest contact (pair or wall) since reset_deepest_overlap(), for the overlap monitor.
  double deepest_overlap = 0;             //!< its overlap [m] (0: no contact)
  std::int64_t deepest_overlap_id = -1;   //!< the id of a particle of it
  std::int64_t deepest_overlap_step = 0;  //!< the step count when it was evaluated
  // The lid (closed top only; rods: per cap). Counts of the last evaluation, and totals since t = 0
  // that export_state / import_state carry, so a resumed run continues them.
  std::int64_t lid_contacts = 0;        //!< touching lid contacts at the last evaluation
  double lid_force = 0;                 //!< upward force of the particles on the lid at the last evaluation [N]
  std::int64_t lid_contact_starts = 0;  //!< lid contacts that began, since t = 0
  double lid_impulse = 0;               //!< sum of lid_force dt over the steps since t = 0 [N s]
  double lid_peak_force = 0;            //!< the largest lid_force of a step since t = 0 [N]
  Vec3 side_wall_force;                 //!< of the four side walls on the particles, last evaluation [N]
  Vec3 floor_force;                     //!< of the floor on the particles, last evaluation [N]
  StageTimes time;
};

//! Tangential and rolling histories keyed by ids, plus the forces of the last evaluation: with
//! the ParticleStore, everything a bit-identical resume needs.
struct ContactState {
  struct Pair {
    std::int64_t id_a = 0, id_b = 0;  //!< id_a < id_b; histories are those of id_a against id_b
    Vec3 shear;                       //!< tangential spring displacement [m]
    Vec3 roll;                        //!< EPSD2 rolling torque [N m]
  };
  struct Wall {
    std::int64_t id = 0;
    std::int32_t wall = 0;  //!< 0: x = 0, 1: x = Lx, 2: y = 0, 3: y = Ly, 4: z = 0, 5: the lid z = Lz
    std::int32_t cap = 0;   //!< rods: 0 the cap at -a u, 1 the cap at +a u; spheres 0
    Vec3 shear, roll;
  };
  std::int64_t step = 0;
  std::vector<Pair> pairs;          //!< sorted by (id_a, id_b)
  std::vector<Wall> walls;          //!< sorted by (id, wall, cap)
  std::vector<std::int64_t> ids;    //!< ascending
  std::vector<Vec3> force, torque;  //!< of the particle ids[k], at the last evaluation
  //! The lid's totals since t = 0 (Statistics::lid_*); present only with a closed top, so that a
  //! checkpoint of an open column holds what it held before the lid existed.
  struct Lid {
    bool present = false;
    std::int64_t contact_starts = 0;
    double impulse = 0.0, peak_force = 0.0;
  } lid;
};

class Engine {
 public:
  //! Checks the parameters (time-step guard: InputError with the numbers), sorts the store, builds
  //! the neighbour list and evaluates the forces of the initial state (without advancing histories).
  Engine(const Parameters& params, ParticleStore& store);
  ~Engine();
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  //! Advances `count` DEM steps. Throws RunError naming the step and the first offending particle
  //! id when the state becomes NaN or infinite.
  void step(std::int64_t count = 1);

  //! Starts a new window of the deepest-overlap monitor (Statistics::deepest_overlap).
  void reset_deepest_overlap() noexcept;

  //! Rebuilds the neighbour list now (sorts the store, carries histories over). The result depends
  //! only on the state, never on earlier rebuilds: call it at a checkpoint in both the continuous
  //! and the resumed run.
  void force_rebuild();

  const Statistics& statistics() const noexcept;
  const Parameters& parameters() const noexcept;
  const ContactLaws& laws() const noexcept;
  const std::vector<ContactTime>& contact_times() const noexcept;
  std::int64_t step_count() const noexcept;
  double time() const noexcept;  //!< step_count() * dt [s], since construction or import

  //! Translational plus rotational kinetic energy [J].
  double kinetic_energy() const;
  //! Largest speed |v| [m/s].
  double max_speed() const;

  //! One line: the assembled stages (shape kernel, rolling model, hydrodynamics, threads, grid).
  std::string describe() const;

  ContactState export_state() const;
  //! Restores histories and forces (the store must already hold the checkpointed particles; ids
  //! are matched), then rebuilds. Throws InputError if ids do not match the store.
  void import_state(const ContactState& state);

  //! The store this engine works on.
  ParticleStore& store() noexcept;

  struct Impl;  //!< opaque (engine_impl.hpp)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace fluidbed::dem
