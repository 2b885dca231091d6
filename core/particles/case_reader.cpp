#include "particles/case_reader.hpp"

#include <string>

#include "particles/json_reader.hpp"

namespace fluidbed {

ParticleBlock read_particle_block(const nlohmann::json& case_json) {
  JsonReader in(case_json);
  ParticleBlock block;
  const auto count = in.required_integer("/particles/count", Range{0.0, 4.0e9});  // 0: an empty column
  const std::string shape = in.required_choice("/particles/shape", {"sphere", "spherocylinder"});
  const double d = in.required_number("/particles/diameter", kPositive);
  block.shape.kind = shape == "spherocylinder" ? ShapeKind::spherocylinder : ShapeKind::sphere;
  block.shape.diameter = d;
  block.shape.length = d;
  if (in.has("/particles/length")) {
    const double length = in.number("/particles/length", d, kPositive);
    if (block.shape.is_rod()) {
      if (!(length > d))
        in.errors().add("/particles/length: a spherocylinder needs length > diameter (total tip-to-tip length), got " +
                        std::to_string(length) + " m with diameter " + std::to_string(d) + " m");
      block.shape.length = length;
    } else if (length != d) {
      in.errors().add("/particles/length: a sphere has length = diameter (" + std::to_string(d) + " m), got " +
                      std::to_string(length) + " m; leave it out for spheres");
    }
  } else if (block.shape.is_rod()) {
    in.errors().add("/particles/length: required for a spherocylinder (total tip-to-tip length, > diameter)");
  }
  block.density = in.required_number("/particles/density", kPositive);
  block.frozen = in.boolean("/particles/frozen", false);
  block.count = static_cast<std::size_t>(count);
  in.errors().throw_if_any();
  return block;
}

ParticleStore store_from_case(const nlohmann::json& case_json) {
  const ParticleBlock block = read_particle_block(case_json);
  ParticleStore store = make_store(block.shape, block.density, block.count);
  const nlohmann::json::json_pointer list_ptr("/particles/initial/list");
  if (!case_json.contains(list_ptr) || case_json.at(list_ptr).is_null()) return store;

  const auto& list = case_json.at(list_ptr);
  JsonReader in(case_json);
  if (!list.is_array()) {
    in.errors().add("/particles/initial/list: expected an array of particles, got " + std::string(list.type_name()));
    in.errors().throw_if_any();
  }
  if (list.size() != block.count)
    in.errors().add("/particles/initial/list: has " + std::to_string(list.size()) + " particles but /particles/count is " +
                    std::to_string(block.count));
  in.errors().throw_if_any();
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string at = "/particles/initial/list/" + std::to_string(k);
    if (!list[k].is_object()) {
      in.errors().add(at + ": expected an object {\"position\": [..], \"velocity\": [..], \"axis\": [..]}");
      continue;
    }
    for (const auto& item : list[k].items()) {
      const std::vector<std::string> keys{"position", "velocity", "omega", "axis", "colour"};
      bool known = false;
      for (const auto& key : keys) known = known || item.key() == key;
      if (!known) {
        const std::string guess = closest_match(item.key(), keys);
        in.errors().add(at + "/" + item.key() + ": unknown key" + (guess.empty() ? "" : " (did you mean '" + guess + "'?)") +
                        "; valid: " + join(keys));
      }
    }
    if (!list[k].contains("position")) in.errors().add(at + "/position: required [x, y, z] in m");
    store.position[k] = in.vec3(at + "/position", Vec3{});
    store.velocity[k] = in.vec3(at + "/velocity", Vec3{});
    store.omega[k] = in.vec3(at + "/omega", Vec3{});
    if (block.shape.is_rod()) {
      const Vec3 axis = in.vec3(at + "/axis", Vec3{1.0, 0.0, 0.0});
      const double len = norm(axis);
      if (!(len > 0.0))
        in.errors().add(at + "/axis: must be a non-zero vector");
      else
        store.axis[k] = axis / len;
    } else if (list[k].contains("axis") && in.vec3(at + "/axis", Vec3{0.0, 0.0, 1.0}) != Vec3{0.0, 0.0, 1.0}) {
      // The schema fills its default axis (0, 0, 1) into every entry; any other axis is a mistake.
      in.errors().add(at + "/axis: spheres have no axis; leave it out");
    }
    if (list[k].contains("colour")) {
      const auto& colour = list[k].at("colour");
      if (!colour.is_number_integer() || colour.get<std::int64_t>() < 0 || colour.get<std::int64_t>() > 1)
        in.errors().add(at + "/colour: expected 0 or 1");
      else
        store.colour[k] = static_cast<std::uint8_t>(colour.get<std::int64_t>());
    }
  }
  in.errors().throw_if_any();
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
