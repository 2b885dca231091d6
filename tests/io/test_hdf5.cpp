// The HDF5 layer: round trips of attributes and datasets, extendible datasets, errors, atomic writes.
#include <catch2/catch.hpp>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "common/errors.hpp"
#include "scratch.hpp"
#include "io/hdf5.hpp"

using namespace fluidbed;
using fluidbed::test::scratch;
namespace fs = std::filesystem;

TEST_CASE("hdf5: attributes round trip") {
  const fs::path path = scratch("attrs.h5");
  {
    h5::File f = h5::File::create(path);
    f.set_attribute("text", "héllo wörld");
    f.set_attribute("x", 0.1 + 0.2);
    f.set_attribute("n", std::int64_t{-42});
    f.set_attribute("v", std::vector<double>{1.0, -2.5, 1e-300});
    f.set_attribute("iv", std::vector<std::int64_t>{3, 4});
    f.set_attribute("empty_iv", std::vector<std::int64_t>{});  // e.g. the counts of a case without models
    f.set_attribute("empty_v", std::vector<double>{});
    f.set_attribute("x", 3.25);  // replaces
    h5::Group g = f.create_group("a/b");
    g.set_attribute("units_note", std::string("m"));
    f.close();
  }
  h5::File f = h5::File::open(path);
  CHECK(f.string_attribute("text") == "héllo wörld");
  CHECK(f.double_attribute("x") == 3.25);
  CHECK(f.int_attribute("n") == -42);
  CHECK(f.doubles_attribute("v") == std::vector<double>{1.0, -2.5, 1e-300});
  CHECK(f.ints_attribute("iv") == std::vector<std::int64_t>{3, 4});
  CHECK(f.ints_attribute("empty_iv").empty());
  CHECK(f.doubles_attribute("empty_v").empty());
  CHECK_THROWS_AS(f.int_attribute("empty_iv"), InputError);  // no number, not one
  CHECK(f.attribute_names() == std::vector<std::string>{"empty_iv", "empty_v", "iv", "n", "text", "v", "x"});
  CHECK(f.has_group("a/b"));
  CHECK(f.open_group("a").open_group("b").string_attribute("units_note") == "m");
  CHECK_THROWS_AS(f.string_attribute("missing"), InputError);
  CHECK_THROWS_AS(f.int_attribute("x"), InputError);     // a double is not an integer
  CHECK_THROWS_AS(f.double_attribute("v"), InputError);  // three numbers, not one
  fs::remove(path);
}

TEST_CASE("hdf5: fixed datasets of every element type round trip with their units") {
  const fs::path path = scratch("fixed.h5");
  const std::vector<double> xyz{0.0, 1.0, 2.0, -3.5, 4.0, 5.0e-17};
  const std::vector<std::int64_t> ids{7, -1, 1LL << 60};
  const std::vector<std::int32_t> small{1, 2, 3, 4};
  const std::vector<std::uint8_t> colours{0, 1, 1};
  {
    h5::File f = h5::File::create(path);
    f.write_dataset<double>("p/position", {2, 3}, xyz, "m");
    f.write_dataset<std::int64_t>("p/id", {3}, ids, "1");
    f.write_dataset<std::int32_t>("cells", {2, 2}, small, "1");
    f.write_dataset<std::uint8_t>("p/colour", {3}, colours, "1");
    f.write_dataset<double>("scalar", {}, std::vector<double>{9.81}, "m/s^2");
    f.write_dataset<double>("empty", {0, 3}, std::vector<double>{}, "m");
  }
  h5::File f = h5::File::open(path);
  h5::Dims dims;
  CHECK(f.read_dataset<double>("p/position", &dims) == xyz);
  CHECK(dims == h5::Dims{2, 3});
  CHECK(f.read_dataset<std::int64_t>("p/id") == ids);
  CHECK(f.read_dataset<std::int32_t>("cells") == small);
  CHECK(f.read_dataset<std::uint8_t>("p/colour") == colours);
  CHECK(f.read_dataset<double>("scalar") == std::vector<double>{9.81});
  CHECK(f.read_dataset<double>("empty").empty());
  CHECK(f.open_dataset("p/position").units() == "m");
  CHECK(f.open_dataset("p/position").element_name() == "double");
  CHECK(f.open_dataset("p/id").element_name() == "int64");
  CHECK(f.open_dataset("cells").element_name() == "int32");
  CHECK(f.open_dataset("p/colour").element_name() == "uint8");
  CHECK(f.open_dataset("scalar").units() == "m/s^2");
  CHECK_FALSE(f.open_dataset("p/position").extendible());
  CHECK(f.children() == std::vector<std::string>{"cells", "empty", "p", "scalar"});
  CHECK(f.open_group("p").children() == std::vector<std::string>{"colour", "id", "position"});
  // Integers read as doubles convert exactly.
  CHECK(f.read_dataset<double>("p/colour") == std::vector<double>{0, 1, 1});
  fs::remove(path);
}

TEST_CASE("hdf5: extendible T x N x 3, T x N and T datasets grow, read back by rows and shrink") {
  const fs::path path = scratch("grow.h5");
  const std::size_t n = 5;
  auto row3 = [&](int t) {
    std::vector<double> r(3 * n);
    for (std::size_t i = 0; i < r.size(); ++i) r[i] = t * 1000.0 + static_cast<double>(i);
    return r;
  };
  {
    h5::File f = h5::File::create(path);
    h5::Dataset pos = f.create_extendible<double>("particles/position", {n, 3}, "m");
    h5::Dataset col = f.create_extendible<std::uint8_t>("particles/colour", {n}, "1");
    h5::Dataset time = f.create_extendible<double>("particles/time", {}, "s", 64);
    for (int t = 0; t < 4; ++t) {
      pos.append<double>(row3(t));
      col.append<std::uint8_t>(std::vector<std::uint8_t>(n, static_cast<std::uint8_t>(t % 2)));
      time.append<double>(std::vector<double>{0.05 * t});
      f.flush();
    }
    CHECK(pos.shape() == h5::Dims{4, n, 3});
    CHECK(pos.row_size() == 3 * n);
    CHECK_THROWS_AS(pos.append<double>(std::vector<double>(4)), RunError);  // not a whole row
  }
  {
    h5::File f = h5::File::open(path, h5::Access::read_write);
    h5::Dataset pos = f.open_dataset("particles/position");
    CHECK(pos.extendible());
    CHECK(pos.rows() == 4);
    CHECK(pos.read_rows<double>(2, 1) == row3(2));
    auto two = pos.read_rows<double>(1, 2);
    auto expect = row3(1);
    const auto r2 = row3(2);
    expect.insert(expect.end(), r2.begin(), r2.end());
    CHECK(two == expect);
    CHECK(f.read_dataset<double>("particles/time") == std::vector<double>{0.0, 0.05, 0.1, 0.05 * 3});
    CHECK_THROWS_AS(pos.read_rows<double>(3, 2), InputError);
    // Shrink (resume drops the snapshots written after the checkpoint) and grow again.
    pos.set_rows(2);
    pos.append<double>(row3(9));
    f.open_dataset("particles/time").set_rows(2);
  }
  h5::File f = h5::File::open(path);
  h5::Dataset pos = f.open_dataset("particles/position");
  CHECK(pos.rows() == 3);
  CHECK(pos.read_rows<double>(1, 1) == row3(1));
  CHECK(pos.read_rows<double>(2, 1) == row3(9));
  CHECK(f.open_dataset("particles/time").rows() == 2);
  CHECK(f.open_dataset("particles/colour").units() == "1");
  fs::remove(path);
}

TEST_CASE("hdf5: errors name the file and the object") {
  const fs::path path = scratch("errors.h5");
  CHECK_THROWS_WITH(h5::File::open(scratch("nope.h5")), Catch::Contains("nope.h5: no such file"));
  { std::ofstream(path) << "not hdf5\n"; }
  CHECK_FALSE(h5::is_hdf5(path));
  CHECK_THROWS_WITH(h5::File::open(path), Catch::Contains("errors.h5: not an HDF5 file"));
  {
    h5::File f = h5::File::create(path);
    f.create_group("g");
    f.write_dataset<double>("g/x", {2}, std::vector<double>{1, 2}, "m");
  }
  h5::File f = h5::File::open(path);
  CHECK_THROWS_WITH(f.open_dataset("g/y"), Catch::Contains("errors.h5:/g/y: no such dataset"));
  CHECK_THROWS_WITH(f.open_group("h"), Catch::Contains("errors.h5:/h: no such group"));
  CHECK_THROWS_WITH(f.open_dataset("g/x").read_rows<double>(1, 5), Catch::Contains("/g/x: rows 1..6"));
  CHECK_FALSE(f.contains("g/y/z"));
  CHECK(f.contains("g/x"));
  CHECK_FALSE(f.has_group("g/x"));
  fs::remove(path);
}

TEST_CASE("hdf5: write_atomically leaves no temporary behind and removes it on failure") {
  const fs::path path = scratch("atomic.h5");
  h5::write_atomically(path, [](h5::File& f) { f.set_attribute("v", std::int64_t{1}); });
  CHECK(h5::File::open(path).int_attribute("v") == 1);
  CHECK_FALSE(fs::exists(path.string() + ".tmp"));
  CHECK_THROWS_AS(h5::write_atomically(path, [](h5::File&) { throw RunError("boom"); }), RunError);
  CHECK_FALSE(fs::exists(path.string() + ".tmp"));
  CHECK(h5::File::open(path).int_attribute("v") == 1);  // the old file is untouched
  fs::remove(path);
}

TEST_CASE("hdf5: a stacked virtual dataset reads rows from other files, relative to its own folder") {
  const fs::path dir = scratch("stacked");
  fs::create_directories(dir / "snapshots");
  for (int t = 0; t < 3; ++t) {
    h5::File f = h5::File::create(dir / "snapshots" / (std::string("s").append(std::to_string(t)).append(".h5")));
    f.write_dataset<double>("position", {4, 3}, std::vector<double>(12, t + 0.5), "m");
    f.write_dataset<std::int64_t>("id", {4}, std::vector<std::int64_t>{10, 11, 12, 13 + t}, "1");
  }
  const std::vector<std::string> files{"snapshots/s0.h5", "snapshots/s1.h5", "snapshots/s2.h5", "snapshots/missing.h5"};
  {
    h5::File f = h5::File::create(dir / "results.h5");
    f.create_stacked<double>("particles/position", {4, 3}, files, "position", "m", std::nan(""));
    f.create_stacked<std::int64_t>("particles/id", {4}, files, "id", "1", -1);
    f.create_stacked<double>("particles/none", {4, 3}, {}, "position", "m", 0.0);
  }
  // Read from another working folder: the sources are found next to results.h5.
  const fs::path here = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  h5::File f = h5::File::open(dir / "results.h5");
  CHECK(f.is_virtual("particles/position"));
  CHECK_FALSE(f.is_virtual("particles/none"));
  CHECK(f.open_dataset("particles/position").shape() == h5::Dims{4, 4, 3});
  CHECK(f.open_dataset("particles/position").units() == "m");
  CHECK(f.open_dataset("particles/position").read_rows<double>(1, 1) == std::vector<double>(12, 1.5));
  CHECK(f.open_dataset("particles/id").read_rows<std::int64_t>(2, 1) == std::vector<std::int64_t>{10, 11, 12, 15});
  const auto missing = f.open_dataset("particles/position").read_rows<double>(3, 1);
  CHECK(std::isnan(missing[0]));
  CHECK(f.open_dataset("particles/id").read_rows<std::int64_t>(3, 1) == std::vector<std::int64_t>(4, -1));
  CHECK(f.open_dataset("particles/none").shape() == h5::Dims{0, 4, 3});
  fs::current_path(here);
}
