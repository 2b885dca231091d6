#include "particles/particle_store.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "common/errors.hpp"
#include "fluidbed/closures/geometry.hpp"

namespace fluidbed {

std::string Shape::describe() const {
  char text[96];
  if (is_rod())
    std::snprintf(text, sizeof text, "spherocylinder d=%g mm L=%g mm", diameter * 1e3, length * 1e3);
  else
    std::snprintf(text, sizeof text, "sphere d=%g mm", diameter * 1e3);
  return text;
}

void set_material(ParticleStore& store, const Shape& shape, double density) {
  ErrorList errors;
  if (!(shape.diameter > 0.0) || !std::isfinite(shape.diameter))
    errors.add("particles: diameter " + std::to_string(shape.diameter) + " m must be > 0");
  if (shape.is_rod() && !(shape.length > shape.diameter))
    errors.add("particles: a spherocylinder needs length > diameter (length is tip to tip), got length " +
               std::to_string(shape.length) + " m, diameter " + std::to_string(shape.diameter) + " m");
  if (!shape.is_rod() && shape.length != shape.diameter)
    errors.add("particles: a sphere has length = diameter, got length " + std::to_string(shape.length) + " m");
  if (!(density > 0.0) || !std::isfinite(density))
    errors.add("particles: density " + std::to_string(density) + " kg/m^3 must be > 0");
  errors.throw_if_any();
  store.shape = shape;
  store.density = density;
  store.volume = closures::spherocylinder_volume(shape.diameter, shape.length);
  store.mass = closures::particle_mass(density, shape.diameter, shape.length);
  const auto inertia = closures::spherocylinder_inertia(density, shape.diameter, shape.length);
  store.inertia_axial = inertia.axial;
  store.inertia_transverse = inertia.transverse;
}

ParticleStore make_store(const Shape& shape, double density, std::size_t count) {
  ParticleStore store;
  set_material(store, shape, density);
  resize(store, count);
  return store;
}

void resize(ParticleStore& store, std::size_t count) {
  const std::size_t old = store.size();
  std::int64_t next_id = 0;
  for (auto id : store.id) next_id = std::max(next_id, id + 1);
  store.id.resize(count);
  for (std::size_t k = old; k < count; ++k) store.id[k] = next_id++;
  store.colour.resize(count, 0);
  store.position.resize(count);
  store.velocity.resize(count);
  store.omega.resize(count);
  store.force.resize(count);
  store.torque.resize(count);
  if (store.shape.is_rod()) {
    store.axis.resize(count, Vec3{1.0, 0.0, 0.0});
    store.angular_momentum.resize(count);
  } else {
    store.axis.clear();
    store.angular_momentum.clear();
  }
  if (store.has_hydrodynamics()) {
    store.drag_beta.resize(count, 0.0);
    store.fluid_velocity.resize(count);
    store.hydro_force.resize(count);
    store.hydro_torque.resize(count);
  }
}

void enable_hydrodynamics(ParticleStore& store) {
  const std::size_t n = store.size();
  store.drag_beta.assign(n, 0.0);
  store.fluid_velocity.assign(n, Vec3{});
  store.hydro_force.assign(n, Vec3{});
  store.hydro_torque.assign(n, Vec3{});
}

namespace {
template <class T>
void gather(std::vector<T>& field, std::span<const std::uint32_t> order, std::vector<T>& scratch) {
  if (field.empty()) return;
  scratch.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = field[order[k]];
  field.swap(scratch);
}
}  // namespace

void permute(ParticleStore& store, std::span<const std::uint32_t> order, PermuteScratch& t) {
  // Independent fields: gathered in parallel (deterministic, each field is one task); a small
  // store is copied serially (a parallel region would cost more than the copies).
#pragma omp parallel sections if (order.size() >= 20000)
  {
#pragma omp section
    {
      gather(store.id, order, t.id);
      gather(store.colour, order, t.colour);
    }
#pragma omp section
    gather(store.position, order, t.position);
#pragma omp section
    gather(store.velocity, order, t.velocity);
#pragma omp section
    gather(store.omega, order, t.omega);
#pragma omp section
    {
      gather(store.axis, order, t.axis);
      gather(store.angular_momentum, order, t.angular_momentum);
    }
#pragma omp section
    {
      gather(store.force, order, t.force);
      gather(store.torque, order, t.torque);
    }
#pragma omp section
    {
      gather(store.drag_beta, order, t.drag_beta);
      gather(store.fluid_velocity, order, t.fluid_velocity);
    }
#pragma omp section
    {
      gather(store.hydro_force, order, t.hydro_force);
      gather(store.hydro_torque, order, t.hydro_torque);
    }
  }
}

void permute(ParticleStore& store, std::span<const std::uint32_t> order) {
  const std::size_t n = store.size();
  if (order.size() != n)
    throw std::invalid_argument("permute: order has " + std::to_string(order.size()) + " entries for " +
                                std::to_string(n) + " particles");
  std::vector<char> seen(n, 0);
  for (auto k : order) {
    if (k >= n || seen[k]) throw std::invalid_argument("permute: order is not a permutation");
    seen[k] = 1;
  }
  PermuteScratch scratch;
  permute(store, order, scratch);
}

std::vector<std::uint32_t> order_by_id(const ParticleStore& store) {
  std::vector<std::uint32_t> order(store.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return store.id[a] < store.id[b]; });
  return order;
}

}  // namespace fluidbed
