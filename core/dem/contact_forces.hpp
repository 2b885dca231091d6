#pragma once
// Contact forces (private to core/dem; docs/dem.md "Speed"): per thread range, the touching
// pairs of a few rows of the half list are gathered into structure-of-arrays batches, the
// contact law runs over a batch in one SIMD loop (contact_kernels.hpp), the results are scattered
// in list order; then the wall contacts of those rows. Forces on particles of a later range are
// kept per range and added after the loop in a fixed order (range of origin, then loop order), so
// a case and a thread count give bit-identical results.
//
// The kernels are templates on the shape (Rod), the rolling model and Update (false: the initial
// evaluation, histories read but not advanced); contact_forces.cpp instantiates every combination,
// with the hot loops inlined there.
#include <cstdint>
#include <vector>

#include "common/vec3.hpp"
#include "dem/engine.hpp"
#include "dem/parameters.hpp"

namespace fluidbed::dem::detail {

//! A force and torque owed to a particle of a later thread range, applied after the pair loop.
struct Deferred {
  std::int32_t j;
  Vec3 force, torque;
};

//! Three components stored as three blocks (structure of arrays) for the SIMD contact loop.
struct Soa3 {
  std::vector<double> data;
  double *x = nullptr, *y = nullptr, *z = nullptr;
  void resize(int capacity) {
    data.assign(3 * static_cast<std::size_t>(capacity), 0.0);
    x = data.data();
    y = x + capacity;
    z = y + capacity;
  }
  Vec3 get(int c) const { return {x[c], y[c], z[c]}; }
  void put(int c, const Vec3& a) {
    x[c] = a.x;
    y[c] = a.y;
    z[c] = a.z;
  }
};

//! The touching pairs of a few rows, gathered for one vectorised pass over the contact law.
//! Spheres: a = x_j - x_i, v = v_i - v_j, w = omega_i + omega_j. Rods: a = the unit normal,
//! delta the overlap, v = the relative contact velocity, arm_i/arm_j from the centres.
struct ContactBatch {
  int capacity = 0;  //!< list entries per batch; rows are added while they fit
  // contacts (touching pairs)
  std::vector<std::int32_t> k, i, j;
  std::vector<double> delta;
  Soa3 a, v, w, dw, shear, roll, arm_i, arm_j, force, torque_i, torque_j;
  ContactBatch() { reserve(384); }
  void reserve(int n) {
    if (n <= capacity) return;
    capacity = n;
    for (auto* v32 : {&k, &i, &j}) v32->resize(n);
    delta.resize(n);
    for (Soa3* f : {&a, &v, &w, &dw, &shear, &roll, &arm_i, &arm_j, &force, &torque_i, &torque_j}) f->resize(n);
  }
};

//! The deepest contact of a thread range in one evaluation: overlap [m] and the row (store index) of a particle of it.
struct DeepestContact {
  double overlap = 0.0;
  std::int32_t row = -1;
  void offer(double delta, std::int32_t i) noexcept {
    if (delta > overlap) overlap = delta, row = i;
  }
};

//! Per thread range: the batch, the contributions to later ranges and the counts of the last
//! evaluation (summed in range order afterwards).
struct ForceBuffers {
  std::vector<ContactBatch> batches;
  std::vector<std::vector<Deferred>> deferred;
  std::vector<std::int64_t> contacts, wall_contacts, large;
  std::vector<std::int64_t> lid_contacts, lid_starts;  //!< touching lid contacts, those that began this step
  std::vector<double> lid_force;                       //!< upward force on the lid [N]
  std::vector<Vec3> side_force, floor_force;           //!< of the side walls and the floor on the particles [N]
  std::vector<DeepestContact> deepest;
  void resize(int threads) {
    deferred.resize(threads);
    batches.resize(threads);
    contacts.assign(threads, 0);
    wall_contacts.assign(threads, 0);
    large.assign(threads, 0);
    lid_contacts.assign(threads, 0);
    lid_starts.assign(threads, 0);
    lid_force.assign(threads, 0.0);
    side_force.assign(threads, Vec3{});
    floor_force.assign(threads, Vec3{});
    deepest.assign(threads, DeepestContact{});
  }
};

//! Forces and torques of every contact into the store (gravity included), the contact counts
//! into the statistics.
template <bool Rod, RollingModel Rolling, bool Update>
void compute_forces(Engine::Impl& e);

//! compute_forces with Update chosen at run time (the initial evaluation uses false).
template <bool Rod, RollingModel Rolling>
void compute_forces_dispatch(Engine::Impl& e, bool update);

//! Every (rod, rolling model) pair the force pass is compiled for: X(ROD, ROLLING) for each. The
//! kernels are instantiated once, in contact_forces.cpp, where they inline into the pass.
#define FLUIDBED_DEM_FOR_EACH_KERNEL(X) \
  X(false, none) X(false, epsd2) X(false, cdt) X(true, none) X(true, epsd2) X(true, cdt)

#define FLUIDBED_DEM_FORCES_EXTERN(ROD, ROLLING)                                         \
  extern template void compute_forces<ROD, RollingModel::ROLLING, true>(Engine::Impl&);  \
  extern template void compute_forces<ROD, RollingModel::ROLLING, false>(Engine::Impl&); \
  extern template void compute_forces_dispatch<ROD, RollingModel::ROLLING>(Engine::Impl&, bool);
FLUIDBED_DEM_FOR_EACH_KERNEL(FLUIDBED_DEM_FORCES_EXTERN)
#undef FLUIDBED_DEM_FORCES_EXTERN

}  // namespace fluidbed::dem::detail
