// Case files: JSON errors with line and column, extends chains (RFC 7386), --set, the schema's
// validation (every error at once, with file and JSON pointer) and defaults, model checks.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "case/case.hpp"
#include "common/files.hpp"
#include "registry/registry.hpp"

using namespace fluidbed;
namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

//! A fresh folder per test case under the system temporary folder.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("fluidbed_test_case_" + name + "_" + std::to_string(getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path f = path / name;
    fs::create_directories(f.parent_path());
    std::ofstream(f) << text;
    return f.string();
  }
};

//! A small valid DEM + fluid case of spheres (the keys every case needs), as a JSON object.
json minimal_case() {
  return json::parse(R"({
    "time": {"end": 0.01},
    "particles": {"count": 10, "shape": "sphere", "diameter": 0.005, "density": 1442,
                  "initial": {"generate": {}}},
    "fluid": {"inlet": {"u_mf": 1.58, "u_over_umf": 2.0}}
  })");
}

std::vector<std::string> errors_of(const std::string& file, const std::vector<std::string>& sets = {},
                                   const ModelRegistry* registry = nullptr) {
  try {
    load_case(file, sets, registry);
  } catch (const InputError& e) {
    return e.lines();
  }
  return {};
}

const ModelRegistry& test_registry() {
  static ModelRegistry r;
  static bool loaded = false;
  if (!loaded) {
    r.load_library(std::string(FLUIDBED_TEST_PLUGIN_DIR) + "/test_good.so");
    loaded = true;
  }
  return r;
}

}  // namespace

TEST_CASE("malformed JSON names the file, line and column") {
  TempDir dir("malformed");
  const std::string f = dir.write("bad.json", "{\n  \"time\": {\"end\": 1},\n  particles: 2\n}\n");
  const auto lines = errors_of(f);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0] == f + ": line 3, column 3: syntax error while parsing object key - invalid literal; last read: "
                        "'1},<U+000A>  p'; expected string literal");
  // A file cut short: the position of its last character.
  const std::string g = dir.write("cut.json", "{\"time\": {\"end\": 1}");
  CHECK(errors_of(g) ==
        std::vector<std::string>{
            g + ": line 1, column 20: syntax error while parsing object - unexpected end of input; expected '}'"});
  const std::string h = dir.write("tab.json", "{\n\t\"a\": [1, 2,,]\n}");
  CHECK_THAT(errors_of(h).at(0),
             Catch::StartsWith(h + ": line 2, column 13: syntax error while parsing value - unexpected ','"));
}

TEST_CASE("a number beyond a double is an error with its line and column, not an internal one") {
  TempDir dir("overflow");
  const std::string f = dir.write("inf.json", "{\n  \"time\": {\"end\": 1e999}\n}");
  CHECK(errors_of(f) == std::vector<std::string>{f + ": line 2, column 19: the number 1e999 is beyond the range of a "
                                                     "double (about 1.8e308); infinite values are not allowed"});
}

TEST_CASE("the computed line and column agree with the parser's own position") {
  // parse_json_text computes line and column from the byte offset; nlohmann's message says them too.
  for (const std::string text : {"{\"a\":\n\n   x}", "[1,\n2,\n3", "\n\n\n  {\"k\": tru }", "{} extra"}) {
    try {
      const json parsed = json::parse(text);
      CHECK(parsed.is_null());
      FAIL("parsed");
    } catch (const json::parse_error& e) {
      const std::string what = e.what();
      const auto at = what.find("line ");
      const std::string expected = what.substr(at, what.find(':', at) - at);
      CHECK_THROWS_WITH(parse_json_text(text, "t.json"), Catch::StartsWith("t.json: " + expected + ": "));
    }
  }
}

TEST_CASE("duplicate keys are errors with their pointer") {
  CHECK_THROWS_WITH(parse_json_text(R"({"a": {"b": 1, "c": [0, {"d": 1, "d": 2}], "b": 3}})", "x.json"),
                    "x.json: /a/c/1/d: duplicate key 'd'\nx.json: /a/b: duplicate key 'b'");
}

TEST_CASE("a top level that is not an object") {
  TempDir dir("array");
  const std::string f = dir.write("a.json", "[1, 2]");
  CHECK(errors_of(f) == std::vector<std::string>{f + ": expected a JSON object at the top level, got an array of 2"});
}

TEST_CASE("a missing case file and a missing extends file") {
  TempDir dir("missing");
  CHECK(errors_of((dir.path / "nope.json").string()) ==
        std::vector<std::string>{(dir.path / "nope.json").string() + ": cannot open case file: no such file"});
  const std::string f = dir.write("sub/a.json", R"({"extends": "../base/b.json"})");
  CHECK(errors_of(f) == std::vector<std::string>{f + ": /extends: cannot open '../base/b.json' (resolved to " +
                                                 (dir.path / "base/b.json").string() + "): no such file"});
}

TEST_CASE("an extends cycle is detected") {
  TempDir dir("cycle");
  const std::string a = dir.write("a.json", R"({"extends": "b.json"})");
  const std::string b = dir.write("b.json", R"({"extends": "c.json"})");
  const std::string c = dir.write("c.json", R"({"extends": "./a.json"})");
  CHECK(errors_of(a) == std::vector<std::string>{c + ": /extends: cycle: " + a + " -> " + b + " -> " + c + " -> " + a});
  const std::string self = dir.write("self.json", R"({"extends": "self.json"})");
  CHECK(errors_of(self) == std::vector<std::string>{self + ": /extends: cycle: " + self + " -> " + self});
}

TEST_CASE("merge_patch follows RFC 7386 (the examples of its appendix A)") {
  const std::vector<std::array<const char*, 3>> examples = {
      {R"({"a":"b"})", R"({"a":"c"})", R"({"a":"c"})"},
      {R"({"a":"b"})", R"({"b":"c"})", R"({"a":"b","b":"c"})"},
      {R"({"a":"b"})", R"({"a":null})", R"({})"},
      {R"({"a":"b","b":"c"})", R"({"a":null})", R"({"b":"c"})"},
      {R"({"a":["b"]})", R"({"a":"c"})", R"({"a":"c"})"},
      {R"({"a":"c"})", R"({"a":["b"]})", R"({"a":["b"]})"},
      {R"({"a":{"b":"c"}})", R"({"a":{"b":"d","c":null}})", R"({"a":{"b":"d"}})"},
      {R"({"a":[{"b":"c"}]})", R"({"a":[1]})", R"({"a":[1]})"},
      {R"(["a","b"])", R"(["c","d"])", R"(["c","d"])"},
      {R"({"a":"b"})", R"(["c"])", R"(["c"])"},
      {R"({"a":"foo"})", R"(null)", R"(null)"},
      {R"({"a":"foo"})", R"("bar")", R"("bar")"},
      {R"({"e":null})", R"({"a":1})", R"({"e":null,"a":1})"},
      {R"([1,2])", R"({"a":"b","c":null})", R"({"a":"b"})"},
      {R"({})", R"({"a":{"bb":{"ccc":null}}})", R"({"a":{"bb":{}}})"},
  };
  for (const auto& [target, patch, result] : examples) {
    json t = json::parse(target);
    merge_patch(t, json::parse(patch));
    CHECK(t == json::parse(result));
  }
}

TEST_CASE("an extends chain merges base first, null removes, values are located in the file that set them") {
  TempDir dir("chain");
  json base = minimal_case();
  base["hydrodynamics"] = {{"drag", {{"model", "test_stokes"}}}, {"lift", {{"model", "test_lift"}}}};
  base["particles"]["shape"] = "spherocylinder";
  base["particles"]["length"] = 0.012;
  dir.write("base/base.json", base.dump(2));
  dir.write("mid.json", R"({"extends": "base/base.json", "time": {"end": 2.0}, "hydrodynamics": {"lift": null}})");
  const std::string top = dir.write("top.json", R"({"extends": "mid.json", "seed": 7})");
  const Case c = load_case(top, {}, &test_registry());
  CHECK(c.number("/time/end") == 2.0);
  CHECK(c.integer("/seed") == 7);
  CHECK(c.at("/hydrodynamics/lift").is_null());  // removed, then the default (null)
  CHECK_FALSE(c.has("/hydrodynamics/lift"));
  CHECK(c.string("/hydrodynamics/drag/model") == "test_stokes");
  CHECK_FALSE(c.json().contains("extends"));
  CHECK(c.sources() == std::vector<fs::path>{top, dir.path / "mid.json", dir.path / "base/base.json"});
  CHECK(c.source_of("/seed") == top);
  CHECK(c.source_of("/time/end") == (dir.path / "mid.json").string());
  CHECK(c.source_of("/particles/diameter") == (dir.path / "base/base.json").string());
  CHECK(c.source_of("/contact/friction") == "default");
  CHECK(c.where("/contact/friction") == top + ": /contact/friction");
}

TEST_CASE("overlays: merge patches after the extends chain and before --set, located in their own file") {
  TempDir dir("overlay");
  dir.write("base.json", minimal_case().dump(2));
  const std::string top = dir.write("top.json", R"({"extends": "base.json", "seed": 7, "time": {"end": 2.0}})");
  const std::string fast =
      dir.write("knobs/fast.json", R"({"time": {"end": 3.0, "dem_step": 2e-5}, "contact": {"normal_stiffness": 500},
                                      "particles": {"initial": {"file": "beds/b.h5"}}})");
  const std::string soft = dir.write("soft.json", R"({"contact": {"normal_stiffness": 250}, "seed": null})");
  const Case c = load_case(top, {"/time/end=4.0"}, nullptr, {fast, soft});
  CHECK(c.number("/time/end") == 4.0);                  // --set wins over the overlays
  CHECK(c.number("/time/dem_step") == 2e-5);            // the overlay over the chain
  CHECK(c.number("/contact/normal_stiffness") == 250);  // the later overlay wins
  CHECK(c.integer("/seed") == 1);                       // null removed the chain's 7: the default
  CHECK(c.source_of("/time/dem_step") == fast);
  CHECK(c.source_of("/contact/normal_stiffness") == soft);
  CHECK(c.path_of("/particles/initial/file") == dir.path / "knobs" / "beds" / "b.h5");  // relative to the overlay
  CHECK(c.sources().back() == fs::path(soft));

  // Errors: one line naming the overlay, or the key in it.
  auto overlay_errors = [&](const std::string& overlay) {
    try {
      load_case(top, {}, nullptr, {overlay});
    } catch (const InputError& e) {
      return e.lines();
    }
    return std::vector<std::string>{};
  };
  const std::string missing = (dir.path / "nope.json").string();
  CHECK(overlay_errors(missing) ==
        std::vector<std::string>{"--overlay " + missing + ": cannot open the overlay file: no such file"});
  const std::string array = dir.write("array.json", "[1, 2]");
  CHECK(overlay_errors(array) == std::vector<std::string>{"--overlay " + array +
                                                          ": expected a JSON object (a merge patch on the case), got "
                                                          "an array of 2"});
  const std::string ext = dir.write("ext.json", R"({"extends": "base.json"})");
  CHECK(overlay_errors(ext) == std::vector<std::string>{"--overlay " + ext +
                                                        ": /extends: an overlay is a merge patch on the case and "
                                                        "extends nothing; remove the key"});
  const std::string syntax = dir.write("syntax.json", "{\"time\": {\"end\": }}");
  const auto s = overlay_errors(syntax);
  REQUIRE(s.size() == 1);
  CHECK_THAT(s[0], Catch::StartsWith(syntax + ": line 1, column 18: syntax error"));
  const std::string bad = dir.write("bad.json", R"({"contact": {"normal_stiffnes": 500}})");
  const auto b = overlay_errors(bad);
  REQUIRE(b.size() == 1);
  CHECK_THAT(b[0], Catch::StartsWith(bad + ": /contact/normal_stiffnes: unknown key 'normal_stiffnes' (did you mean "
                                           "'normal_stiffness'?); valid: normal_stiffness, "));
}

TEST_CASE("defaults are filled from the schema, including defaults that are other keys") {
  TempDir dir("defaults");
  const std::string f = dir.write("a.json", minimal_case().dump());
  const Case c = load_case(f);
  CHECK(c.number("/time/dem_step") == 1e-5);
  CHECK(c.number("/time/cfd_step") == 1e-4);
  CHECK(c.number("/contact/normal_stiffness") == 15000);
  CHECK(c.number("/contact/tangential_stiffness_ratio") == Approx(2.0 / 7.0).epsilon(1e-15));
  CHECK(c.string("/contact/rolling_model") == "epsd2");
  CHECK(c.number("/contact/wall/friction") == 0.46);  // = /contact/friction
  CHECK(c.number("/particles/length") == 0.005);      // = /particles/diameter
  CHECK(c.number("/particles/initial/generate/settle_friction") == 0.46);
  CHECK(c.json().at("/fluid/cells"_json_pointer) == json::array({10, 10, 70}));
  CHECK(c.number("/fluid/void_fraction/minimum") == 0.3);
  CHECK(c.at("/analysis/mixing").is_null());  // analysis only when asked
  CHECK(c.at("/hydrodynamics/drag").is_null());
  CHECK(c.flag("/hydrodynamics/pressure_force"));
  CHECK(c.vec3("/gravity").z == -9.81);
  CHECK(c.vec3("/domain/size").z == 1.05);
  // A default object that is present is completed.
  json m = minimal_case();
  m["analysis"] = {{"mixing", json::object()}};
  m["contact"] = {{"friction", 0.3}, {"wall", {{"restitution", 0.9}}}};
  const Case d = load_case(dir.write("b.json", m.dump()));
  CHECK(d.json().at("/analysis/mixing/grid"_json_pointer) == json::array({5, 5, 35}));
  CHECK(d.number("/contact/wall/friction") == 0.3);
  CHECK(d.number("/contact/wall/restitution") == 0.9);
  CHECK(d.number("/contact/wall/rolling_friction") == 0.46);
}

TEST_CASE("every error at once: unknown keys with did-you-mean, wrong types, ranges, choices, missing keys") {
  TempDir dir("errors");
  json m = minimal_case();
  m["time"]["edn"] = 3;
  m["particles"]["count"] = "many";
  m["particles"]["shape"] = "sphare";
  m["contact"] = {{"restitution", 1.5}, {"normal_stiffness", 0}};
  m["fluid"]["cells"] = {10, 10};
  m["fluid"]["inlet"].erase("u_mf");
  m["gravity"] = {0, 0, "down"};
  m["colour"] = 1;
  const std::string f = dir.write("e.json", m.dump());
  const auto lines = errors_of(f);
  const std::vector<std::string> expected = {
      f + ": /colour: unknown key 'colour'; valid: extends, description, seed, domain, gravity, time, particles, "
          "contact, "
          "fluid, hydrodynamics, output, analysis, verification",
      f + ": /contact/normal_stiffness: 0 N/m is out of range; must be > 0 N/m",
      f + ": /contact/restitution: 1.5 is out of range; must be <= 1",
      f + ": /fluid/cells: expected 3 values, got 2",
      f + ": /fluid/inlet: missing required key 'u_mf' (Minimum fluidisation velocity used for scaling.)",
      f + ": /gravity/2: expected a number, got string \"down\"",
      f + ": /particles/count: expected an integer, got string \"many\"",
      f + ": /particles/shape: 'sphare' is not a valid choice (did you mean 'sphere'?); valid: sphere, spherocylinder",
      f + ": /time/edn: unknown key 'edn' (did you mean 'end'?); valid: end, dem_step, cfd_step",
  };
  CHECK(lines == expected);
}

TEST_CASE("integers: integral numbers are accepted, fractions are not") {
  TempDir dir("integers");
  json m = minimal_case();
  m["particles"]["count"] = 10.0;
  m["seed"] = -1;
  m["fluid"]["cells"] = {10, 10.5, 70};
  const std::string f = dir.write("i.json", m.dump());
  CHECK(errors_of(f) == std::vector<std::string>{f + ": /fluid/cells/1: expected an integer, got number 10.5",
                                                 f + ": /seed: -1 is out of range; must be >= 0"});
  m["fluid"]["cells"] = {10, 10, 70};
  m["seed"] = 3;
  const Case c = load_case(dir.write("j.json", m.dump()));
  CHECK(c.json().at("/particles/count"_json_pointer).is_number_integer());
  CHECK(c.integer("/particles/count") == 10);
}

TEST_CASE("required top-level blocks") {
  TempDir dir("required");
  const std::string f = dir.write("r.json", R"({"description": "x"})");
  CHECK(errors_of(f) ==
        std::vector<std::string>{f + ": missing required key 'time' (Time stepping.)",
                                 f + ": missing required key 'particles' (One monodisperse particle species.)"});
}

TEST_CASE("cross-field rules") {
  TempDir dir("cross");
  json m = minimal_case();
  m["time"]["cfd_step"] = 1.5e-5;
  m["particles"]["shape"] = "spherocylinder";
  m["particles"]["diameter"] = 0.003;
  m["particles"]["length"] = 0.003;
  m["output"] = {{"snapshot_interval", 1e-6}};
  const std::string f = dir.write("x.json", m.dump());
  CHECK(errors_of(f) ==
        std::vector<std::string>{f + ": /time/cfd_step: must be an integer multiple of /time/dem_step (1e-05 s); got "
                                     "1.5e-05 s = 1.5 DEM steps",
                                 f + ": /output/snapshot_interval: 1e-06 s is shorter than one DEM step (1e-05 s)",
                                 f + ": /particles/length: a spherocylinder needs length > diameter (3 mm); got 3 mm "
                                     "(for a sphere use shape \"sphere\")"});
  m = minimal_case();
  m["particles"]["shape"] = "spherocylinder";
  const std::string g = dir.write("y.json", m.dump());
  CHECK(errors_of(g) ==
        std::vector<std::string>{g + ": /particles: missing required key 'length' (a spherocylinder needs "
                                     "its total tip-to-tip length, > diameter 5 mm)"});
  m = minimal_case();
  m["particles"]["length"] = 0.01;
  m["domain"] = {{"size", {0.15, 0.004, 1.0}}};
  const std::string h = dir.write("z.json", m.dump());
  CHECK(errors_of(h) ==
        std::vector<std::string>{
            h + ": /particles/length: a sphere's length is its diameter (5 mm); got 10 mm; remove /particles/length",
            h + ": /domain/size: the column (0.004 m in y) must be larger than a particle (0.005 m)"});
  // 1e-4 / 1e-5 is not exactly 10 in floating point: still a whole number of steps.
  m = minimal_case();
  m["time"]["dem_step"] = 2e-5;
  m["time"]["cfd_step"] = 6e-5;
  CHECK(errors_of(dir.write("ok.json", m.dump())).empty());
}

TEST_CASE("the initial state: one source, a bed file to generate need not exist, one to load must") {
  TempDir dir("initial");
  json m = minimal_case();
  m["particles"]["initial"] = {{"file", "beds/bed.h5"}, {"generate", json::object()}};
  const std::string ok = dir.write("cache/ok.json", m.dump());
  const Case c = load_case(ok);
  CHECK(c.path_of("/particles/initial/file") == dir.path / "cache/beds/bed.h5");
  m["particles"]["initial"] = {{"file", "beds/bed.h5"}};
  const std::string f = dir.write("f.json", m.dump());
  CHECK(errors_of(f) ==
        std::vector<std::string>{f + ": /particles/initial/file: 'beds/bed.h5' does not exist (resolved to " +
                                 (dir.path / "beds/bed.h5").string() +
                                 "); add a generate block to create it on the first run"});
  dir.write("beds/bed.h5", "x");
  CHECK(errors_of(f).empty());
  m["particles"]["initial"] = json::object();
  const std::string g = dir.write("g.json", m.dump());
  CHECK(errors_of(g) ==
        std::vector<std::string>{
            g + ": /particles/initial: give one of file, generate (optionally with file as its cache) or list"});
  m["particles"]["count"] = 2;
  m["particles"]["initial"] = {{"list", {{{"position", {0.1, 0.1, 0.1}}}}}, {"generate", json::object()}};
  const std::string h = dir.write("h.json", m.dump());
  CHECK(errors_of(h) ==
        std::vector<std::string>{h + ": /particles/initial/list: an explicit list excludes file and generate",
                                 h + ": /particles/initial/list: has 1 particles, but /particles/count is 2"});
  m["particles"]["initial"] = {{"list", {{{"position", {0.1, 0.1, 0.1}}}, {{"velocity", {0, 0, 1}}}}}};
  const std::string i = dir.write("i.json", m.dump());
  CHECK(errors_of(i) ==
        std::vector<std::string>{i + ": /particles/initial/list/1: missing required key 'position' (Centre.)"});
  m["particles"]["initial"]["list"][1]["position"] = {0.05, 0.05, 0.05};
  const Case l = load_case(dir.write("l.json", m.dump()));
  CHECK(l.json().at("/particles/initial/list/0/velocity"_json_pointer) == json::array({0, 0, 0}));
}

TEST_CASE("a path is relative to the file that set it") {
  TempDir dir("paths");
  json base = minimal_case();
  base["particles"]["initial"] = {{"file", "beds/a.h5"}, {"generate", json::object()}};
  dir.write("study/base.json", base.dump());
  const std::string top = dir.write("mine/case.json", R"({"extends": "../study/base.json"})");
  CHECK(load_case(top).path_of("/particles/initial/file") == dir.path / "study/beds/a.h5");
  const std::string own = dir.write("mine/own.json", R"({"extends": "../study/base.json",
      "particles": {"initial": {"file": "/abs/b.h5"}}})");
  CHECK(load_case(own).path_of("/particles/initial/file") == fs::path("/abs/b.h5"));
  CHECK(load_case(top, {"/particles/initial/file=x/c.h5"}).path_of("/particles/initial/file") ==
        fs::current_path() / "x/c.h5");
}

TEST_CASE("overrides (--set): JSON when it parses, else a string, null removes, errors name the override") {
  TempDir dir("set");
  const std::string f = dir.write("s.json", minimal_case().dump());
  const Case c = load_case(f, {"/fluid/inlet/u_over_umf=2.9", "/description=a sweep point", "/fluid/cells=[5,5,35]",
                               "/analysis={\"mixing\": {}}", "/output/fluid_snapshots=false",
                               "/particles/initial/generate/method=\"lattice\"", "/hydrodynamics/pressure_force=true"});
  CHECK(c.number("/fluid/inlet/u_over_umf") == 2.9);
  CHECK(c.string("/description") == "a sweep point");
  CHECK(c.json().at("/fluid/cells"_json_pointer) == json::array({5, 5, 35}));
  CHECK(c.json().at("/analysis/mixing/threshold"_json_pointer) == 0.95);
  CHECK_FALSE(c.flag("/output/fluid_snapshots"));
  CHECK(c.string("/particles/initial/generate/method") == "lattice");
  CHECK(c.source_of("/fluid/inlet/u_over_umf") == "--set");
  CHECK(c.source_of("/fluid/inlet/u_mf") == f);
  // null removes the key, as in a merge patch: the fluid goes, leaving a DEM-only case.
  CHECK_FALSE(load_case(f, {"/fluid=null"}).has("/fluid"));
  // Errors: where from, and what.
  CHECK(errors_of(f, {"/time/edn=3"}) ==
        std::vector<std::string>{
            "--set: /time/edn: unknown key 'edn' (did you mean 'end'?); valid: end, dem_step, cfd_step"});
  CHECK(errors_of(f, {"/fluid/inlet/u_over_umf=fast"}) ==
        std::vector<std::string>{"--set: /fluid/inlet/u_over_umf: expected a number, got string \"fast\""});
  json with_gravity = minimal_case();
  with_gravity["gravity"] = {0, 0, -9.81};
  CHECK(errors_of(dir.write("g.json", with_gravity.dump()), {"/gravity/2=null"}) ==
        std::vector<std::string>{
            "--set /gravity/2=null: /gravity is an array; null removes object keys only, so give the whole array"});
  CHECK(errors_of(f, {"time/end=3", "/time/end", "/time/end/x=1"}) ==
        std::vector<std::string>{
            "--set 'time/end=3': 'time/end' is not a JSON pointer; expected /json/pointer=value, e.g. "
            "/fluid/inlet/u_over_umf=2.3",
            "--set '/time/end': no '='; expected /json/pointer=value, e.g. /fluid/inlet/u_over_umf=2.3",
            "--set /time/end/x=1: /time/end is number 0.01, not an object, so it has no key 'x'"});
}

TEST_CASE("an error in a base file is reported with the base file's name") {
  TempDir dir("provenance");
  json base = minimal_case();
  base["contact"] = {{"frction", 0.3}};
  const std::string b = dir.write("base.json", base.dump());
  const std::string top = dir.write("top.json", R"({"extends": "base.json", "contact": {"skin": -1}})");
  CHECK(errors_of(top) ==
        std::vector<std::string>{
            b + ": /contact/frction: unknown key 'frction' (did you mean 'friction'?); valid: normal_stiffness, "
                "tangential_stiffness_ratio, restitution, tangential_damping_ratio, friction, rolling_model, "
                "rolling_friction, rolling_lever_arm, skin, max_overlap, limit_normal_force, wall",
            top + ": /contact/skin: -1 m is out of range; must be > 0 m"});
}

TEST_CASE("hydrodynamic models are checked against the registry") {
  TempDir dir("models");
  json m = minimal_case();
  m["hydrodynamics"] = {{"drag", {{"model", "test_stoks"}}},
                        {"lift", {{"model", "test_lift"}, {"params", {{"coeficient", 1}}}}},
                        {"torque", {{"model", "test_torque"}, {"params", {{"coefficient", "big"}}}}}};
  const std::string f = dir.write("m.json", m.dump());
  CHECK(errors_of(f, {}, &test_registry()) ==
        std::vector<std::string>{
            f + ": /hydrodynamics/drag/model: unknown drag model 'test_stoks' (did you mean 'test_stokes'?); valid: "
                "test_sphere_only, test_stokes",
            f + ": /hydrodynamics/lift/params/coeficient: unknown parameter 'coeficient' of lift model 'test_lift' "
                "(did you "
                "mean 'coefficient'?); valid: coefficient",
            f + ": /hydrodynamics/torque/params/coefficient: expected a number, got string \"big\""});
  // Without a registry only the structure is checked.
  CHECK(errors_of(f).empty());
  m["hydrodynamics"] = {{"drag", {{"params", json::object()}}}, {"lift", "test_lift"}};
  const std::string g = dir.write("g.json", m.dump());
  CHECK(errors_of(g, {}, &test_registry()) ==
        std::vector<std::string>{g + ": /hydrodynamics/drag: missing required key 'model' (Registered drag model.)",
                                 g + ": /hydrodynamics/lift: expected an object or null, got string \"test_lift\""});
  // A model name of the wrong type is a case error naming the key (it once escaped as a JSON type error).
  m["hydrodynamics"] = {{"drag", {{"model", 42}}}, {"lift", {{"model", "test_lift"}}}};
  const std::string n = dir.write("n.json", m.dump());
  CHECK(errors_of(n, {}, &test_registry()) ==
        std::vector<std::string>{n + ": /hydrodynamics/drag/model: expected a string, got number 42"});
}

TEST_CASE("model parameters are completed in the merged case, and a model that refuses the shape is reported") {
  TempDir dir("params");
  json m = minimal_case();
  m["hydrodynamics"] = {{"drag", {{"model", "test_stokes"}, {"params", {{"voidage", "test_unity"}}}}}};
  const Case c = load_case(dir.write("p.json", m.dump()), {}, &test_registry());
  CHECK(c.json().at("/hydrodynamics/drag/params"_json_pointer) == json{{"voidage", "test_unity"},
                                                                       {"reynolds", "superficial"},
                                                                       {"scale", 1.0},
                                                                       {"repeat", 1},
                                                                       {"verbose", false},
                                                                       {"coefficients", json::object()}});
  m["particles"]["shape"] = "spherocylinder";
  m["particles"]["diameter"] = 0.003;
  m["particles"]["length"] = 0.012;
  m["hydrodynamics"] = {{"drag", {{"model", "test_sphere_only"}}}};
  const std::string f = dir.write("rod.json", m.dump());
  CHECK(errors_of(f, {}, &test_registry()) ==
        std::vector<std::string>{f +
                                 ": /hydrodynamics/drag: drag model 'test_sphere_only' refused: handles spheres only, "
                                 "got a spherocylinder (particles: spherocylinder d = 3 mm, L = 12 mm)"});
}

TEST_CASE("Case accessors say where and what") {
  TempDir dir("accessors");
  const std::string f = dir.write("a.json", minimal_case().dump());
  const Case c = load_case(f);
  CHECK_THROWS_WITH(c.number("/particles/shape"), f + ": /particles/shape: expected a number, got string \"sphere\"");
  CHECK_THROWS_WITH(c.at("/nothing/here"), f + ": /nothing/here: missing");
  CHECK_THROWS_WITH(c.at("no-slash"), f + ": 'no-slash' is not a JSON pointer");
}

TEST_CASE("docs/case-reference.md is generated from the schema") {
  const fs::path doc = fs::path(FLUIDBED_SOURCE_DIR) / "docs/case-reference.md";
  INFO("regenerate it: build/fluidbed check --print-reference > docs/case-reference.md");
  REQUIRE(fs::exists(doc));
  CHECK(read_text_file(doc) == case_reference_markdown());
}

TEST_CASE("every key of the schema is documented") {
  std::vector<std::string> undocumented;
  std::function<void(const nlohmann::ordered_json&, const std::string&)> walk = [&](const auto& node,
                                                                                    const std::string& p) {
    if (!p.empty() && !node.contains("doc")) undocumented.push_back(p);
    if (node.contains("properties"))
      for (const auto& [k, v] : node.at("properties").items()) walk(v, p + "/" + k);
    if (node.contains("items") && node.at("items").contains("properties")) walk(node.at("items"), p + "/*");
  };
  walk(case_schema(), "");
  CHECK(undocumented.empty());
}
