#pragma once
// The case's particle block (docs/case-reference.md, /particles/*): shape, material, count and an
// explicit particle list, read from a validated Case (core/case: the schema holds every default
// and range). The bed generator (dem/bed_generator.hpp) and the particle-state file (core/io) provide the
// other ways to fill positions.
#include <cstddef>

#include "case/case.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed {

struct ParticleBlock {
  Shape shape;
  double density = 0.0;  //!< [kg/m^3]
  std::size_t count = 0;
  bool frozen = false;  //!< /particles/frozen: particles do not move (fixed bed)
};

//! /particles/{count, shape, diameter, length, density, frozen}.
ParticleBlock read_particle_block(const Case& c);

//! A store for the case: shape and exact material from the block, `count` particles with ids
//! 0..count-1. With /particles/initial/list the particles take its positions, velocities, angular
//! velocities, axes (normalised) and colours; without it the state is zero and a generator or a
//! state file fills it. Throws InputError for a zero rod axis or an axis given to a sphere.
ParticleStore store_from_case(const Case& c);

}  // namespace fluidbed
