#include "particles/case_reader.hpp"

#include <string>

namespace fluidbed {

ParticleBlock read_particle_block(const Case& c) {
  ParticleBlock block;
  block.shape.kind = c.string("/particles/shape") == "spherocylinder" ? ShapeKind::spherocylinder : ShapeKind::sphere;
  block.shape.diameter = c.number("/particles/diameter");
  block.shape.length = c.number("/particles/length");  // the schema defaults it to the diameter
  block.density = c.number("/particles/density");
  block.frozen = c.flag("/particles/frozen");
  block.count = static_cast<std::size_t>(c.integer("/particles/count"));
  return block;
}

ParticleStore store_from_case(const Case& c) {
  const ParticleBlock block = read_particle_block(c);
  ParticleStore store = make_store(block.shape, block.density, block.count);
  if (!c.has("/particles/initial/list")) return store;

  // The schema checked every entry (position required; velocity, omega, axis and colour filled)
  // and the cross-key rules that the list has exactly `count` entries.
  ErrorList errors;
  const std::size_t n = c.at("/particles/initial/list").size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::string at = "/particles/initial/list/" + std::to_string(k);
    store.position[k] = c.vec3(at + "/position");
    store.velocity[k] = c.vec3(at + "/velocity");
    store.omega[k] = c.vec3(at + "/omega");
    store.colour[k] = static_cast<std::uint8_t>(c.integer(at + "/colour"));
    const Vec3 axis = c.vec3(at + "/axis");
    if (block.shape.is_rod()) {
      const double len = norm(axis);
      if (!(len > 0.0))
        errors.add(c.where(at + "/axis") + ": must be a non-zero vector");
      else
        store.axis[k] = axis / len;
    } else if (axis != Vec3{0.0, 0.0, 1.0}) {
      // The schema fills its default axis (0, 0, 1) into every entry; any other axis is a mistake.
      errors.add(c.where(at + "/axis") + ": spheres have no axis; leave it out");
    }
  }
  errors.throw_if_any();
  if (block.shape.is_rod()) {
    // Angular momentum from the given angular velocity: L = I omega with I = I_t (1 - uu) + I_a uu.
    for (std::size_t k = 0; k < store.size(); ++k) {
      const Vec3 u = store.axis[k], w = store.omega[k];
      const double wa = dot(w, u);
      store.angular_momentum[k] = store.inertia_transverse * (w - wa * u) + store.inertia_axial * wa * u;
    }
  }
  return store;
}

}  // namespace fluidbed
