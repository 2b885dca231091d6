#pragma once
// Integration (private to core/dem): velocity Verlet as LIGGGHTS fix nve/sphere (docs/numerics.md
// §4.6; rods: space-frame angular momentum and axis), the Crank-Nicolson drag of the
// hydrodynamic terms in every half kick, the skin criterion and the finiteness guard; and the
// assembly of one step from the stages a scene needs (select_kernels).
#include <cstdint>
#include <vector>

#include "dem/engine.hpp"

namespace fluidbed::dem::detail {

//! Per thread range, written by the kicks.
struct IntegrationBuffers {
  std::vector<std::uint8_t> rebuild;  //!< some particle of the range left its skin
  std::vector<std::int64_t> outside;  //!< centres outside the column
  std::vector<double> check;          //!< sum over the range's state (finite or not)
  void resize(int threads) {
    outside.assign(threads, 0);
    rebuild.assign(threads, 0);
    check.assign(threads, 0.0);
  }
};

//! The step and force functions of the scene, chosen once from (sphere | rod) x (none | EPSD2 |
//! CDT) x (hydrodynamics or not).
struct Kernels {
  void (*step)(Engine::Impl&) = nullptr;
  void (*forces)(Engine::Impl&, bool update) = nullptr;
};

//! Fills e.kernels from the scene and the rolling model.
void select_kernels(Engine::Impl& e);

}  // namespace fluidbed::dem::detail
