// The results folder: series, snapshots sorted by id, results.h5 layout read back with the C API,
// units on every dataset, XDMF sidecars, refusal to overwrite, restore for resume; SHA-256; manifest.
#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>
#include <numeric>
#include <random>

#include "common/errors.hpp"
#include "common/files.hpp"
#include "io/manifest.hpp"
#include "io/results.hpp"
#include "io/sha256.hpp"
#include "scratch.hpp"

using namespace fluidbed;
using fluidbed::test::scratch;
namespace fs = std::filesystem;

namespace {

ParticleStore rod_store(std::size_t n, unsigned seed) {
  ParticleStore s;
  s.shape = {ShapeKind::spherocylinder, 3e-3, 12e-3};
  s.density = 1000.0;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 0.1);
  for (std::size_t i = 0; i < n; ++i) {
    s.id.push_back(static_cast<std::int64_t>(i));
    s.colour.push_back(static_cast<std::uint8_t>(i % 2));
    s.position.push_back({u(rng), u(rng), u(rng)});
    s.velocity.push_back({u(rng), -u(rng), 0.0});
    s.omega.push_back({0.0, 0.0, u(rng)});
    s.axis.push_back({0.0, 0.0, 1.0});
    s.angular_momentum.push_back({});
  }
  // The engine keeps the store in cell order, not id order.
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  ParticleStore shuffled = s;
  for (std::size_t k = 0; k < n; ++k) {
    shuffled.id[k] = s.id[order[k]];
    shuffled.colour[k] = s.colour[order[k]];
    shuffled.position[k] = s.position[order[k]];
    shuffled.velocity[k] = s.velocity[order[k]];
    shuffled.omega[k] = s.omega[order[k]];
    shuffled.axis[k] = s.axis[order[k]];
  }
  return shuffled;
}

void collect_datasets(const h5::Group& g, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& name : g.children()) {
    if (g.has_group(name))
      collect_datasets(g.open_group(name), prefix + name + "/", out);
    else
      out.push_back(prefix + name);
  }
}

io::ResultsHeader header(std::size_t n, bool fluid) {
  io::ResultsHeader h;
  h.case_json = {{"particles", {{"count", n}}}};
  h.shape = {ShapeKind::spherocylinder, 3e-3, 12e-3};
  h.density = 1000.0;
  h.particle_mass = 1e-4;
  h.particle_count = n;
  if (fluid) h.fluid = io::FluidGrid{{2, 3, 4}, {0, 0, 0}, {0.075, 0.05, 0.25}};
  return h;
}

}  // namespace

TEST_CASE("series: samples, validation and an HDF5 round trip") {
  io::Series s;
  s.add_column("mixing_entropy", "1");
  s.add_column("pressure_drop", "Pa", 1, "no fluid in this case");
  s.add_column("drag_total", "N", 3);
  for (int k = 0; k < 4; ++k) {
    s.begin(0.01 * k);
    s.set("mixing_entropy", 0.1 * k);
    s.set("pressure_drop", std::nan(""));
    s.set("drag_total", Vec3{1.0 * k, 2.0, 3.0});
    s.commit();
  }
  CHECK(s.rows() == 4);
  CHECK(s.values("drag_total")[9] == 3.0);
  CHECK_THROWS_AS(s.add_column("late", "1"), RunError);
  s.begin(0.04);
  s.set("mixing_entropy", 0.4);
  CHECK_THROWS_AS(s.set("drag_total", 1.0), RunError);  // a vector column
  CHECK_THROWS_AS(s.set("nope", 1.0), RunError);
  CHECK_THROWS_WITH(s.commit(), Catch::Contains("column 'pressure_drop' not set"));

  io::Series t;
  t.add_column("a", "1");
  t.add_column("v", "m/s", 3, "a note");
  t.begin(0.5);
  t.set("a", 1.25);
  t.set("v", Vec3{1, 2, 3});
  t.commit();
  const fs::path path = scratch("series.h5");
  h5::write_atomically(path, [&](h5::File& f) {
    h5::Group g = f.create_group("series");
    t.write(g);
  });
  h5::File f = h5::File::open(path);
  const io::Series r = io::Series::read(f.open_group("series"));
  CHECK(r.time() == std::vector<double>{0.5});
  REQUIRE(r.columns().size() == 2);
  CHECK(r.columns()[1].name == "v");
  CHECK(r.columns()[1].width == 3);
  CHECK(r.columns()[1].units == "m/s");
  CHECK(r.columns()[1].note == "a note");
  CHECK(r.values("v") == std::vector<double>{1, 2, 3});
  CHECK(f.open_dataset("series/v").shape() == h5::Dims{1, 3});
}

TEST_CASE("results folder: a new run is refused where a run already is") {
  const fs::path dir = scratch("prepare");
  io::ResultsFolder::prepare_new(dir);
  CHECK(fs::is_directory(dir / "snapshots"));
  io::ResultsFolder::prepare_new(dir);  // still empty but for snapshots/: fine
  write_file_atomically(dir / "summary.json", R"({"status": "finished"})");
  CHECK_THROWS_WITH(io::ResultsFolder::prepare_new(dir), Catch::Contains("holds a finished run"));
  write_file_atomically(dir / "summary.json", R"({"status": "running"})");
  write_file_atomically(dir / "checkpoint.h5", "x");
  CHECK_THROWS_WITH(io::ResultsFolder::prepare_new(dir), Catch::Contains("fluidbed run --resume"));
  fs::remove(dir / "checkpoint.h5");
  CHECK_THROWS_WITH(io::ResultsFolder::prepare_new(dir), Catch::Contains("exists and is not empty"));
  std::ofstream(scratch("plainfile")) << "x";
  CHECK_THROWS_WITH(io::ResultsFolder::prepare_new(scratch("plainfile")), Catch::Contains("is not a folder"));
}

TEST_CASE("results folder: snapshots sorted by id, results.h5 layout, units everywhere, XDMF") {
  const fs::path dir = scratch("layout");
  const std::size_t n = 50;
  io::ResultsFolder::prepare_new(dir);
  io::ResultsFolder out(dir, header(n, true));
  out.series().add_column("mixing_entropy", "1");
  out.series().add_column("pressure_drop", "Pa");
  out.set_analysis_info({{"mixing_grid", {5, 5, 35}}, {"mixing_threshold", 0.95}});
  std::vector<ParticleStore> stores;
  for (int t = 0; t < 3; ++t) {
    stores.push_back(rod_store(n, 10 + t));
    out.write_particle_snapshot(0.05 * t, stores.back());
    io::FluidSnapshot fl;
    fl.grid = *out.header().fluid;
    for (std::size_t c = 0; c < 24; ++c) {
      fl.fluid_fraction.push_back(0.4 + 0.01 * static_cast<double>(c));
      fl.pressure.push_back(100.0 * t + static_cast<double>(c));
      fl.velocity.push_back({0.0, 0.0, static_cast<double>(c)});
    }
    out.write_fluid_snapshot(0.05 * t, fl);
    out.series().begin(0.05 * t);
    out.series().set("mixing_entropy", 0.2 * t);
    out.series().set("pressure_drop", 1500.0 + t);
    out.series().commit();
    out.publish();
  }
  CHECK_FALSE(fs::exists(dir / "results.h5.tmp"));

  h5::File f = h5::File::open(dir / "results.h5");
  CHECK(f.string_attribute("format") == "fluidbed results");
  CHECK(nlohmann::json::parse(f.string_attribute("case"))["particles"]["count"] == n);
  CHECK(f.read_dataset<double>("particles/time") == std::vector<double>{0.0, 0.05, 0.1});
  CHECK(f.open_dataset("particles/position").shape() == h5::Dims{3, n, 3});
  CHECK(f.open_dataset("particles/id").shape() == h5::Dims{3, n});
  CHECK(f.open_dataset("particles/axis").shape() == h5::Dims{3, n, 3});
  for (hsize_t t = 0; t < 3; ++t) {
    const auto id = f.open_dataset("particles/id").read_rows<std::int64_t>(t, 1);
    CHECK(std::is_sorted(id.begin(), id.end()));
    const auto pos = f.open_dataset("particles/position").read_rows<double>(t, 1);
    const auto col = f.open_dataset("particles/colour").read_rows<std::uint8_t>(t, 1);
    // Row k of every snapshot is the particle with the k-th smallest id.
    const ParticleStore& s = stores[t];
    bool same = true;
    for (std::size_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(s.id[i]);
      same = same && id[k] == s.id[i] && pos[3 * k] == s.position[i].x && pos[3 * k + 2] == s.position[i].z &&
             col[k] == s.colour[i];
    }
    CHECK(same);
  }
  // Fluid: [t][k][j][i] holds cell i + nx (j + ny k).
  CHECK(f.open_dataset("fluid/pressure").shape() == h5::Dims{3, 4, 3, 2});
  CHECK(f.open_dataset("fluid/velocity").shape() == h5::Dims{3, 4, 3, 2, 3});
  const auto p2 = f.open_dataset("fluid/pressure").read_rows<double>(2, 1);
  CHECK(p2[1 + 2 * (2 + 3 * 3)] == 200.0 + (1 + 2 * (2 + 3 * 3)));
  CHECK(f.open_group("fluid").ints_attribute("cells") == std::vector<std::int64_t>{2, 3, 4});
  CHECK(f.read_dataset<double>("series/pressure_drop") == std::vector<double>{1500, 1501, 1502});
  CHECK(f.open_group("analysis").ints_attribute("mixing_grid") == std::vector<std::int64_t>{5, 5, 35});
  CHECK(f.open_group("analysis").double_attribute("mixing_threshold") == 0.95);

  std::vector<std::string> datasets;
  collect_datasets(f, "", datasets);
  CHECK(datasets.size() == 18);  // particles 7 + 4 constants (rods), fluid 4, series 3
  // The per-particle constants that particles.xdmf points at: diameter and length as fill values.
  const Shape shape = out.header().shape;
  CHECK(f.read_dataset<std::int64_t>("particles/constant/vertex") == [&] {
    std::vector<std::int64_t> v(n);
    for (std::size_t k = 0; k < n; ++k) v[k] = static_cast<std::int64_t>(k);
    return v;
  }());
  CHECK(f.read_dataset<double>("particles/constant/diameter") == std::vector<double>(n, shape.diameter));
  CHECK(f.read_dataset<double>("particles/constant/length") == std::vector<double>(n, shape.length));
  {
    const h5::Dataset d = f.open_dataset("particles/constant/diameter");
    CHECK(H5Dget_storage_size(d.id()) == 0);  // no data stored
    const auto scale = f.read_dataset<double>("particles/constant/glyph_scale");
    REQUIRE(scale.size() == 3 * n);
    CHECK((scale[3] == shape.length && scale[4] == shape.diameter && scale[5] == shape.diameter));
  }
  // The snapshot datasets are stored with shuffle + deflate (lossless: the checks above read them).
  {
    h5::File snap = h5::File::open(dir / io::ResultsFolder::particle_snapshot_name(1));
    for (const char* name : {"id", "colour", "position", "velocity", "omega", "axis"}) {
      INFO(name);
      const h5::Dataset d = snap.open_dataset(name);
      h5::Handle dcpl(H5Dget_create_plist(d.id()), H5Pclose);
      REQUIRE(H5Pget_nfilters(dcpl.get()) == 2);
      unsigned flags = 0, level = 0;
      std::size_t nelem = 1;
      CHECK(H5Pget_filter2(dcpl.get(), 0, &flags, &nelem, &level, 0, nullptr, nullptr) == H5Z_FILTER_SHUFFLE);
      nelem = 1;
      CHECK(H5Pget_filter2(dcpl.get(), 1, &flags, &nelem, &level, 0, nullptr, nullptr) == H5Z_FILTER_DEFLATE);
      CHECK(level == static_cast<unsigned>(io::snapshot_deflate_level));
    }
  }
  for (const auto& name : datasets) {
    INFO(name);
    CHECK(f.open_dataset(name).has_attribute("units"));
  }

  const std::string xdmf = read_text_file(dir / "particles.xdmf");
  CHECK(xdmf.find("CollectionType=\"Temporal\"") != std::string::npos);
  CHECK(xdmf.find("<Time Value=\"0.1\"/>") != std::string::npos);
  CHECK(xdmf.find("snapshots/particles_000002.h5:/axis") != std::string::npos);
  CHECK(xdmf.find("NumberOfElements=\"50\"") != std::string::npos);
  CHECK(xdmf.find("results.h5:/particles/constant/vertex</DataItem></Topology>") != std::string::npos);
  CHECK(xdmf.find("<Attribute Name=\"glyph_scale\" AttributeType=\"Vector\"") != std::string::npos);
  const std::string fxdmf = read_text_file(dir / "fluid.xdmf");
  CHECK(fxdmf.find("TopologyType=\"3DCoRectMesh\" Dimensions=\"5 4 3\"") != std::string::npos);
  CHECK(fxdmf.find("Dimensions=\"4 3 2 3\"") != std::string::npos);
}

TEST_CASE("results folder: restore keeps the checkpoint's snapshots and removes later ones") {
  const fs::path dir = scratch("restore");
  io::ResultsFolder::prepare_new(dir);
  io::ResultsFolder out(dir, header(10, false));
  for (int t = 0; t < 4; ++t) out.write_particle_snapshot(0.1 * t, rod_store(10, 1));
  write_file_atomically(dir / "snapshots" / "particles_000004.h5.tmp", "half written");
  io::ResultsFolder again(dir, header(10, false));
  again.restore({0.0, 0.1}, {}, io::Series{});
  CHECK(fs::exists(dir / "snapshots" / "particles_000001.h5"));
  CHECK_FALSE(fs::exists(dir / "snapshots" / "particles_000002.h5"));
  CHECK_FALSE(fs::exists(dir / "snapshots" / "particles_000003.h5"));
  CHECK_FALSE(fs::exists(dir / "snapshots" / "particles_000004.h5.tmp"));
  again.write_particle_snapshot(0.2, rod_store(10, 2));
  CHECK(again.particle_times().size() == 3);
  again.publish();
  CHECK(h5::File::open(dir / "results.h5").open_dataset("particles/position").shape() == h5::Dims{3, 10, 3});
  CHECK_FALSE(h5::File::open(dir / "results.h5").contains("fluid"));
  CHECK_FALSE(fs::exists(dir / "fluid.xdmf"));
}

TEST_CASE("sha256: FIPS 180-4 test vectors") {
  CHECK(io::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(io::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(io::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(io::sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  const fs::path file = scratch("hash.bin");
  std::string bytes;
  for (int i = 0; i < 200000; ++i) bytes += static_cast<char>(i * 31 % 251);
  write_file_atomically(file, bytes);
  CHECK(io::sha256_file(file) == io::sha256_hex(bytes));
}

TEST_CASE("manifest: the keys docs/design.md §5 asks for") {
  const fs::path plugin = scratch("libfake_plugin.so");
  write_file_atomically(plugin, "abc");
  io::ManifestInput in;
  in.case_file = "cases/demo/x.json";
  in.command_line = {"fluidbed", "run", "cases/demo/x.json"};
  in.threads = 2;
  in.seed = 42;
  in.plugin_files = {plugin};
  const nlohmann::json m = io::make_manifest(in);
  for (const char* key :
       {"fluidbed_version", "git_commit", "git_dirty", "compiler", "build_type", "arch", "hdf5_version", "plugins",
        "threads", "seed", "host", "start_time", "command_line", "case_file", "resumes"})
    CHECK(m.contains(key));
  CHECK(m["threads"] == 2);
  CHECK(m["seed"] == 42);
  CHECK(m["plugins"][0]["sha256"] == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(m["start_time"].get<std::string>().size() == 20);
  CHECK(m["hdf5_version"].get<std::string>().rfind("1.", 0) == 0);
  // From a git checkout the commit is known; from a source archive it is null.
  if (fs::exists(fs::path(FLUIDBED_SOURCE_DIR) / ".git")) {
    CHECK(m["git_commit"].get<std::string>().size() == 40);
    CHECK(m["git_dirty"].is_boolean());
  } else {
    CHECK(m["git_commit"].is_null());
  }
}
