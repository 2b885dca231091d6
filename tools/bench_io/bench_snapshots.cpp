// bench_snapshots: what the deflate level of the snapshot files costs and saves (docs/outputs.md,
// "Compression"). Writes the same snapshots through io::ResultsFolder at deflate levels 0, 1, 4, 6
// and 9 into a scratch folder and prints, per level, the bytes on disk and the write time (the
// atomic write with its fsync, as a run pays it), and checks that every level reads back the same
// values bit for bit.
//
//   bench_snapshots --run DIR [--scratch DIR]            the particle and fluid snapshots of a results folder
//   bench_snapshots --synthetic N [--snapshots T] [--cells NX,NY,NZ] [--rods] [--scratch DIR]
//                                                        T snapshots of N particles in the study's column
#include <chrono>
#include <cstdio>
#include <array>
#include <stdexcept>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "io/hdf5.hpp"
#include "io/results.hpp"
#include "particles/particle_store.hpp"

namespace fs = std::filesystem;
using namespace fluidbed;

namespace {

struct Snapshot {
  double time = 0.0;
  ParticleStore particles;
  io::FluidSnapshot fluid;
  bool has_fluid = false;
};

std::vector<Snapshot> from_run(const fs::path& dir, io::ResultsHeader& header) {
  std::vector<Snapshot> out;
  h5::File results = h5::File::open(dir / io::names::results);
  h5::Group p = results.open_group("particles");
  Shape shape;
  shape.kind = p.string_attribute("shape") == "spherocylinder" ? ShapeKind::spherocylinder : ShapeKind::sphere;
  shape.diameter = p.double_attribute("diameter");
  shape.length = p.double_attribute("length");
  header.shape = shape;
  header.particle_count = static_cast<std::size_t>(p.int_attribute("count"));
  const std::vector<double> times = p.read_dataset<double>("time");
  if (results.has_group("fluid")) {
    h5::Group fl = results.open_group("fluid");
    io::FluidGrid g;
    const auto cells = fl.ints_attribute("cells");
    for (int a = 0; a < 3; ++a) g.cells[a] = static_cast<int>(cells[a]);
    const auto cs = fl.doubles_attribute("cell_size");
    g.cell_size = {cs[0], cs[1], cs[2]};
    header.fluid = g;
  }
  for (std::size_t t = 0; t < times.size(); ++t) {
    Snapshot s;
    s.time = times[t];
    h5::File f = h5::File::open(dir / io::ResultsFolder::particle_snapshot_name(t));
    s.particles = make_store(shape, 1000.0, header.particle_count);
    s.particles.id = f.read_dataset<std::int64_t>("id");
    s.particles.colour = f.read_dataset<std::uint8_t>("colour");
    s.particles.position = h5::to_vec3(f.read_dataset<double>("position"), "position");
    s.particles.velocity = h5::to_vec3(f.read_dataset<double>("velocity"), "velocity");
    s.particles.omega = h5::to_vec3(f.read_dataset<double>("omega"), "omega");
    if (shape.is_rod()) s.particles.axis = h5::to_vec3(f.read_dataset<double>("axis"), "axis");
    const fs::path fluid = dir / io::ResultsFolder::fluid_snapshot_name(t);
    if (header.fluid && fs::exists(fluid)) {
      h5::File ff = h5::File::open(fluid);
      s.fluid.grid = *header.fluid;
      s.fluid.fluid_fraction = ff.read_dataset<double>("fluid_fraction");
      s.fluid.pressure = ff.read_dataset<double>("pressure");
      s.fluid.velocity = h5::to_vec3(ff.read_dataset<double>("velocity"), "velocity");
      s.has_fluid = true;
    }
    out.push_back(std::move(s));
  }
  return out;
}

// N particles in the study's 0.15 x 0.15 column: random positions in the bottom 0.5 m, velocities
// and spins of a bubbling bed; all mantissa bits random, as in a run.
std::vector<Snapshot> synthetic(std::size_t n, std::size_t count, std::array<int, 3> cells, bool rods,
                                io::ResultsHeader& header) {
  Shape shape;
  shape.kind = rods ? ShapeKind::spherocylinder : ShapeKind::sphere;
  shape.diameter = rods ? 0.003 : 0.0053;
  shape.length = rods ? 0.012 : 0.0053;
  header.shape = shape;
  header.particle_count = n;
  io::FluidGrid g;
  g.cells = cells;
  g.cell_size = {0.15 / cells[0], 0.15 / cells[1], 1.05 / cells[2]};
  header.fluid = g;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ux(0.0, 0.15), uz(0.0, 0.5), ue(0.35, 1.0);
  std::normal_distribution<double> v(0.0, 0.3), w(0.0, 50.0), p(0.0, 200.0);
  std::vector<Snapshot> out;
  for (std::size_t t = 0; t < count; ++t) {
    Snapshot s;
    s.time = 0.05 * static_cast<double>(t);
    s.particles = make_store(shape, 1000.0, n);
    for (std::size_t i = 0; i < n; ++i) {
      s.particles.position[i] = {ux(rng), ux(rng), uz(rng)};
      s.particles.colour[i] = s.particles.position[i].z > 0.25 ? 1 : 0;
      s.particles.velocity[i] = {v(rng), v(rng), v(rng)};
      s.particles.omega[i] = {w(rng), w(rng), w(rng)};
      if (rods) {
        const Vec3 a{v(rng), v(rng), v(rng)};
        s.particles.axis[i] = (1.0 / norm(a)) * a;
      }
    }
    s.fluid.grid = g;
    const std::size_t c = g.cell_count();
    s.fluid.fluid_fraction.resize(c);
    s.fluid.pressure.resize(c);
    s.fluid.velocity.resize(c);
    for (std::size_t k = 0; k < c; ++k) {
      s.fluid.fluid_fraction[k] = ue(rng);
      s.fluid.pressure[k] = 1000.0 + p(rng);
      s.fluid.velocity[k] = {v(rng), v(rng), 3.0 + v(rng)};
    }
    s.has_fluid = true;
    out.push_back(std::move(s));
  }
  return out;
}

bool same_file_data(const fs::path& a, const fs::path& b) {
  h5::File fa = h5::File::open(a), fb = h5::File::open(b);
  for (const auto& name : fa.children()) {
    if (fa.read_dataset<double>(name) != fb.read_dataset<double>(name)) return false;
  }
  return fa.children() == fb.children();
}

}  // namespace

int main(int argc, char** argv) {
  fs::path run, scratch = fs::temp_directory_path() / "fluidbed_bench_snapshots";
  std::size_t n = 0, count = 20;
  std::array<int, 3> cells{10, 10, 70};
  bool rods = false;
  std::string command = argv[0];
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    command += " " + a;
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw std::runtime_error(a + " needs a value");
      command += std::string(" ") + argv[i + 1];
      return argv[++i];
    };
    if (a == "--run")
      run = next();
    else if (a == "--synthetic")
      n = std::stoul(next());
    else if (a == "--snapshots")
      count = std::stoul(next());
    else if (a == "--scratch")
      scratch = next();
    else if (a == "--rods")
      rods = true;
    else if (a == "--cells") {
      const std::string v = next();
      if (std::sscanf(v.c_str(), "%d,%d,%d", &cells[0], &cells[1], &cells[2]) != 3)
        throw std::runtime_error("--cells NX,NY,NZ");
    } else {
      std::fprintf(stderr,
                   "usage: bench_snapshots --run DIR | --synthetic N [--snapshots T] [--cells NX,NY,NZ] [--rods] "
                   "[--scratch DIR]\n");
      return 2;
    }
  }
  io::ResultsHeader header;
  const std::vector<Snapshot> snaps = !run.empty() ? from_run(run, header) : synthetic(n, count, cells, rods, header);
  std::printf("# %s\n# %zu snapshots of %zu particles%s\n", command.c_str(), snaps.size(), header.particle_count,
              header.fluid ? (", fluid " + std::to_string(header.fluid->cells[0]) + " x " +
                              std::to_string(header.fluid->cells[1]) + " x " + std::to_string(header.fluid->cells[2]))
                                 .c_str()
                           : "");
  std::printf("%5s %14s %14s %8s %14s %14s %10s\n", "level", "particles_B", "fluid_B", "ratio", "write_part_ms",
              "write_fluid_ms", "identical");
  double base_bytes = 0.0;
  for (int level : {0, 1, 4, 6, 9}) {
    const fs::path dir = scratch / ("level_" + std::to_string(level));
    fs::remove_all(dir);
    fs::create_directories(dir / io::names::snapshots);
    io::ResultsFolder folder(dir, header);
    folder.set_snapshot_deflate_level(level);
    double tp = 0.0, tf = 0.0;
    for (const auto& s : snaps) {
      auto t0 = std::chrono::steady_clock::now();
      folder.write_particle_snapshot(s.time, s.particles);
      auto t1 = std::chrono::steady_clock::now();
      if (s.has_fluid) folder.write_fluid_snapshot(s.time, s.fluid);
      auto t2 = std::chrono::steady_clock::now();
      tp += std::chrono::duration<double, std::milli>(t1 - t0).count();
      tf += std::chrono::duration<double, std::milli>(t2 - t1).count();
    }
    std::uintmax_t pb = 0, fb = 0;
    for (const auto& e : fs::directory_iterator(dir / io::names::snapshots))
      (e.path().filename().string().rfind("particles", 0) == 0 ? pb : fb) += e.file_size();
    if (level == 0) base_bytes = static_cast<double>(pb + fb);
    bool identical = true;
    if (level > 0)
      for (std::size_t t = 0; t < snaps.size() && identical; ++t)
        for (const auto& name :
             {io::ResultsFolder::particle_snapshot_name(t), io::ResultsFolder::fluid_snapshot_name(t)})
          if (fs::exists(dir / name)) identical = identical && same_file_data(scratch / "level_0" / name, dir / name);
    std::printf("%5d %14ju %14ju %8.3f %14.1f %14.1f %10s\n", level, pb, fb, static_cast<double>(pb + fb) / base_bytes,
                tp, tf, identical ? "yes" : "NO");
  }
  fs::remove_all(scratch);
  return 0;
}
