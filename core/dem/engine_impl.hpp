#pragma once
// Engine::Impl, the state of a DEM engine (private to core/dem: engine.cpp, neighbour_list.cpp,
// contact_forces.cpp, contact_history.cpp and integration.cpp include it), grouped by concern:
// the scene and the contact laws fixed at construction, the thread ranges, the neighbour list
// and the contact histories on it, the per-range buffers of the force loop and of the kicks, the
// statistics and the step functions chosen for the scene.
#include <chrono>
#include <cstdint>
#include <vector>

#include "dem/contact_forces.hpp"
#include "dem/contact_history.hpp"
#include "dem/engine.hpp"
#include "dem/integration.hpp"
#include "dem/neighbour_list.hpp"
#include "dem/parameters.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::dem {

struct Engine::Impl {
  // fixed at construction
  Parameters params;
  ParticleStore& store;
  ContactLaws laws;
  std::vector<ContactTime> times;
  detail::Scene scene;      // shape, cutoffs, walls
  detail::Threads threads;  // threads used and their particle ranges (reset at every rebuild)

  // neighbour list and contact histories (per list entry), rebuilt together
  detail::NeighbourList list;
  detail::ContactHistory history;
  detail::PreviousLists previous;  // before the last rebuild, for the carry-over
  detail::RebuildScratch rebuild_scratch;

  // per thread range
  detail::ForceBuffers forces;
  detail::IntegrationBuffers integration;

  Statistics stats;
  std::int64_t step = 0;
  detail::Kernels kernels;

  Impl(const Parameters& p, ParticleStore& s) : params(p), store(s) {}
  std::size_t size() const { return store.size(); }
};

namespace detail {

using Clock = std::chrono::steady_clock;
inline double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace detail
}  // namespace fluidbed::dem
