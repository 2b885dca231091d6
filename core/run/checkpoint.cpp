#include "run/checkpoint.hpp"

#include "common/errors.hpp"
#include "dem/state_io.hpp"
#include "io/state_file.hpp"

namespace fluidbed::run {

// Contact histories: dem::write_contact_state / dem::read_contact_state (dem/state_io.hpp), the
// layout that bed files use too.

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& cp,
                      const std::function<void(h5::Group&)>& extra) {
  h5::write_atomically(path, [&](h5::File& f) {
    f.set_attribute("format", checkpoint_format);
    f.set_attribute("format_version", checkpoint_version);
    f.set_attribute("step", cp.step);
    f.set_attribute("time", cp.time);
    f.set_attribute("timing", cp.timing.dump());
    h5::Group p = f.create_group("particles");
    io::write_particles(p, cp.particles);
    h5::Group d = f.create_group("dem");
    dem::write_contact_state(d, cp.contacts);
    h5::Group s = f.create_group("series");
    cp.series.write(s);
    h5::Group o = f.create_group("output");
    o.write_dataset<double>("particle_times", {cp.particle_times.size()}, cp.particle_times, "s");
    o.write_dataset<double>("fluid_times", {cp.fluid_times.size()}, cp.fluid_times, "s");
    h5::Group st = f.create_group("stages");
    if (extra) extra(st);
  });
}

Checkpoint read_checkpoint(const std::filesystem::path& path, const std::function<void(const h5::Group&)>& extra) {
  h5::File f = h5::File::open(path);
  if (!f.has_attribute("format") || f.string_attribute("format") != checkpoint_format)
    throw InputError(path.string() + ": not a fluidbed checkpoint");
  if (f.int_attribute("format_version") > checkpoint_version)
    throw InputError(path.string() + ": checkpoint format version " +
                     std::to_string(f.int_attribute("format_version")) + " is newer than this fluidbed reads (" +
                     std::to_string(checkpoint_version) + ")");
  Checkpoint cp;
  cp.step = f.int_attribute("step");
  cp.time = f.double_attribute("time");
  try {
    cp.timing = nlohmann::json::parse(f.string_attribute("timing"));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": attribute timing is not JSON: " + e.what());
  }
  cp.particles = io::read_particles(f.open_group("particles"));
  cp.contacts = dem::read_contact_state(f.open_group("dem"));
  cp.series = io::Series::read(f.open_group("series"));
  cp.particle_times = f.read_dataset<double>("output/particle_times");
  cp.fluid_times = f.read_dataset<double>("output/fluid_times");
  if (extra) extra(f.open_group("stages"));
  return cp;
}

}  // namespace fluidbed::run
