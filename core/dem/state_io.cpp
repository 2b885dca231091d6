#include "dem/state_io.hpp"

#include "common/errors.hpp"

namespace fluidbed::dem {

namespace {
std::vector<Vec3> read_rows3(const h5::Group& g, const std::string& name, std::size_t n) {
  h5::Dims dims;
  const auto raw = g.read_dataset<double>(name, &dims);
  if (dims.size() != 2 || dims[0] != n || dims[1] != 3)
    throw InputError(g.where() + "/" + name + ": expected shape " + std::to_string(n) + " x 3");
  return h5::to_vec3(raw, g.where() + "/" + name);
}
}  // namespace

void write_contact_state(h5::Group& g, const ContactState& c) {
  g.set_attribute("step", c.step);
  if (c.lid.present) {  // a closed top only: an open column's state keeps its earlier layout
    g.set_attribute("lid_contact_starts", c.lid.contact_starts);
    g.set_attribute("lid_impulse", c.lid.impulse);
    g.set_attribute("lid_peak_force", c.lid.peak_force);
  }
  const std::size_t np = c.pairs.size(), nw = c.walls.size(), n = c.ids.size();
  std::vector<std::int64_t> id_a(np), id_b(np), wid(nw);
  std::vector<std::int32_t> wall(nw), cap(nw);
  std::vector<Vec3> shear(np), roll(np), wshear(nw), wroll(nw);
  for (std::size_t k = 0; k < np; ++k) {
    id_a[k] = c.pairs[k].id_a;
    id_b[k] = c.pairs[k].id_b;
    shear[k] = c.pairs[k].shear;
    roll[k] = c.pairs[k].roll;
  }
  for (std::size_t k = 0; k < nw; ++k) {
    wid[k] = c.walls[k].id;
    wall[k] = c.walls[k].wall;
    cap[k] = c.walls[k].cap;
    wshear[k] = c.walls[k].shear;
    wroll[k] = c.walls[k].roll;
  }
  g.write_dataset<std::int64_t>("pairs/id_a", {np}, id_a, "1");
  g.write_dataset<std::int64_t>("pairs/id_b", {np}, id_b, "1");
  g.write_dataset<double>("pairs/shear", {np, 3}, h5::as_doubles(shear), "m");
  g.write_dataset<double>("pairs/roll", {np, 3}, h5::as_doubles(roll), "N m");
  g.write_dataset<std::int64_t>("walls/id", {nw}, wid, "1");
  g.write_dataset<std::int32_t>("walls/wall", {nw}, wall, "1");
  g.write_dataset<std::int32_t>("walls/cap", {nw}, cap, "1");
  g.write_dataset<double>("walls/shear", {nw, 3}, h5::as_doubles(wshear), "m");
  g.write_dataset<double>("walls/roll", {nw, 3}, h5::as_doubles(wroll), "N m");
  g.write_dataset<std::int64_t>("ids", {n}, c.ids, "1");
  g.write_dataset<double>("force", {n, 3}, h5::as_doubles(c.force), "N");
  g.write_dataset<double>("torque", {n, 3}, h5::as_doubles(c.torque), "N m");
}

ContactState read_contact_state(const h5::Group& g) {
  ContactState c;
  c.step = g.int_attribute("step");
  if (g.has_attribute("lid_contact_starts")) {
    c.lid.present = true;
    c.lid.contact_starts = g.int_attribute("lid_contact_starts");
    c.lid.impulse = g.double_attribute("lid_impulse");
    c.lid.peak_force = g.double_attribute("lid_peak_force");
  }
  const auto id_a = g.read_dataset<std::int64_t>("pairs/id_a");
  const auto id_b = g.read_dataset<std::int64_t>("pairs/id_b");
  const std::size_t np = id_a.size();
  if (id_b.size() != np) throw InputError(g.where() + "/pairs: id_a and id_b differ in length");
  const auto shear = read_rows3(g, "pairs/shear", np), roll = read_rows3(g, "pairs/roll", np);
  c.pairs.reserve(np);
  for (std::size_t k = 0; k < np; ++k) c.pairs.push_back({id_a[k], id_b[k], shear[k], roll[k]});
  const auto wid = g.read_dataset<std::int64_t>("walls/id");
  const std::size_t nw = wid.size();
  const auto wall = g.read_dataset<std::int32_t>("walls/wall"), cap = g.read_dataset<std::int32_t>("walls/cap");
  if (wall.size() != nw || cap.size() != nw) throw InputError(g.where() + "/walls: arrays differ in length");
  const auto wshear = read_rows3(g, "walls/shear", nw), wroll = read_rows3(g, "walls/roll", nw);
  c.walls.reserve(nw);
  for (std::size_t k = 0; k < nw; ++k) c.walls.push_back({wid[k], wall[k], cap[k], wshear[k], wroll[k]});
  c.ids = g.read_dataset<std::int64_t>("ids");
  c.force = read_rows3(g, "force", c.ids.size());
  c.torque = read_rows3(g, "torque", c.ids.size());
  return c;
}

}  // namespace fluidbed::dem
