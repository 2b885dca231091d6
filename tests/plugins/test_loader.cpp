// Plugin conformance: each deliberately broken library gives its exact message; a correct one
// registers its models; failures are collected together; the first library of a file name wins.
#include <dlfcn.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include "common/build_info.hpp"
#include "registry/registry.hpp"

using namespace fluidbed;
namespace fs = std::filesystem;

namespace {

std::string lib(const std::string& name) { return std::string(FLUIDBED_TEST_PLUGIN_DIR) + "/" + name + ".so"; }

//! The lines of the InputError that load_library throws.
std::vector<std::string> load_error(ModelRegistry& r, const std::string& file) {
  try {
    r.load_library(file);
  } catch (const InputError& e) {
    return e.lines();
  }
  return {};
}

std::string single_error(ModelRegistry& r, const std::string& file) {
  const auto lines = load_error(r, file);
  REQUIRE(lines.size() == 1);
  return lines[0];
}

}  // namespace

TEST_CASE("a correct plugin registers every model with its descriptor") {
  ModelRegistry r;
  r.load_library(lib("test_good"));
  CHECK(r.names(Family::drag) == std::vector<std::string>{"test_sphere_only", "test_stokes"});
  CHECK(r.names(Family::voidage) == std::vector<std::string>{"test_power", "test_unity"});
  CHECK(r.names(Family::lift) == std::vector<std::string>{"test_lift"});
  CHECK(r.names(Family::torque) == std::vector<std::string>{"test_torque"});
  const ModelInfo* m = r.find(Family::drag, "test_stokes");
  REQUIRE(m);
  CHECK(m->version == "1.2.3");
  CHECK(m->summary == "Stokes drag for tests");
  CHECK(m->citation == "G. G. Stokes (1851)");
  CHECK(m->validity == "Re < 1");
  CHECK(m->origin == lib("test_good"));
  CHECK(m->needs_voidage_model());
  REQUIRE(m->params.size() == 6);
  CHECK(m->params[1].name == "reynolds");
  CHECK(m->params[1].choices == std::vector<std::string>{"superficial", "interstitial"});
  CHECK(m->params[2].minimum == 0.0);
  CHECK(m->params[2].maximum == 100.0);
  CHECK(m->params[3].default_value == 1);
  CHECK(r.libraries() == std::vector<std::string>{lib("test_good")});
  // Loading the same file again is a no-op, not a duplicate.
  r.load_library(lib("test_good"));
  CHECK(r.models().size() == 6);
}

TEST_CASE("missing file") {
  ModelRegistry r;
  const std::string f = std::string(FLUIDBED_TEST_PLUGIN_DIR) + "/no_such_plugin.so";
  CHECK(single_error(r, f) == f + ": cannot load plugin: no such file");
}

TEST_CASE("a file dlopen refuses: dlopen's own message") {
  ModelRegistry r;
  const fs::path f = fs::temp_directory_path() / ("fluidbed_test_not_elf_" + std::to_string(getpid()) + ".so");
  std::ofstream(f) << std::string(256, 'x') << "\nnot a shared library\n";
  // The expected text is what dlopen itself says about this file.
  void* h = dlopen(f.c_str(), RTLD_NOW | RTLD_LOCAL);
  REQUIRE(h == nullptr);
  const std::string why = dlerror();
  CHECK(single_error(r, f.string()) == f.string() + ": cannot load plugin: " + why);
  CHECK_THAT(why, Catch::Contains("invalid ELF header"));
  fs::remove(f);
}

TEST_CASE("an unresolved symbol fails at load time (RTLD_NOW), not at first call") {
  ModelRegistry r;
  const std::string f = lib("test_undefined_symbol");
  const std::string msg = single_error(r, f);
  CHECK_THAT(msg, Catch::StartsWith(f + ": cannot load plugin: "));
  CHECK_THAT(msg, Catch::Contains("undefined symbol: fluidbed_test_function_that_does_not_exist"));
}

TEST_CASE("missing entry symbol") {
  ModelRegistry r;
  const std::string f = lib("test_no_entry");
  CHECK(single_error(r, f) == f + ": not a fluidbed plugin: it does not export 'fluidbed_plugin_entry'");
}

TEST_CASE("another ABI major is refused, naming both versions") {
  ModelRegistry r;
  const std::string host = std::to_string(FLUIDBED_ABI_MAJOR) + "." + std::to_string(FLUIDBED_ABI_MINOR);
  const std::string expected_tail = ", but this fluidbed " + std::string(build_info::version) + " has ABI " + host +
                                    "; rebuild the plugin against it";
  CHECK(single_error(r, lib("test_abi_major")) ==
        lib("test_abi_major") + ": plugin built for fluidbed plugin ABI 2.3" + expected_tail);
  // A plugin that registers despite the mismatch: refused, and nothing of it stays.
  CHECK(single_error(r, lib("test_abi_major_registers")) ==
        lib("test_abi_major_registers") + ": plugin built for fluidbed plugin ABI 2.0" + expected_tail);
  CHECK(r.find(Family::drag, "test_abi2_model") == nullptr);
  CHECK(r.models().empty());
  CHECK(r.libraries().empty());
}

TEST_CASE("the SDK refuses a host of another major or a too small host table, and registers nothing") {
  void* h = dlopen(lib("test_good").c_str(), RTLD_NOW | RTLD_LOCAL);
  REQUIRE(h);
  auto entry = reinterpret_cast<fluidbed_plugin_entry_fn>(dlsym(h, FLUIDBED_PLUGIN_ENTRY_SYMBOL));
  REQUIRE(entry);
  static int registered = 0;
  fluidbed_host host{
      FLUIDBED_ABI_MAJOR + 1, 0, sizeof(fluidbed_host), nullptr, nullptr, [](void*, const fluidbed_model_desc*) {
        ++registered;
        return int(FLUIDBED_OK);
      }};
  std::uint32_t major = 0, minor = 0;
  CHECK(entry(&host, &major, &minor) == FLUIDBED_ABI_MISMATCH);
  CHECK(major == FLUIDBED_ABI_MAJOR);
  CHECK(minor == FLUIDBED_ABI_MINOR);
  CHECK(registered == 0);
  // A host table too small to hold register_model: refused as well.
  host.abi_major = FLUIDBED_ABI_MAJOR;
  host.struct_size = 8;
  CHECK(entry(&host, &major, &minor) == FLUIDBED_ERROR);
  CHECK(registered == 0);
}

TEST_CASE("a newer minor with a larger descriptor is accepted") {
  ModelRegistry r;
  r.load_library(lib("test_newer_minor"));
  CHECK(r.find(Family::drag, "test_newer_minor") != nullptr);
}

TEST_CASE("a library that registers nothing is a failure") {
  ModelRegistry r;
  CHECK(single_error(r, lib("test_nothing")) == lib("test_nothing") + ": the plugin registered no models");
  CHECK(r.libraries().empty());
}

TEST_CASE("an entry that fails") {
  ModelRegistry r;
  CHECK(single_error(r, lib("test_entry_fails")) ==
        lib("test_entry_fails") + ": fluidbed_plugin_entry failed with status 1");
}

TEST_CASE("a duplicate name is refused naming both files, and the library's other models are discarded") {
  ModelRegistry r;
  r.load_library(lib("test_good"));
  CHECK(single_error(r, lib("test_duplicate")) ==
        lib("test_duplicate") + ": drag model 'test_stokes' is already registered by " + lib("test_good"));
  CHECK(r.find(Family::drag, "test_dup_unique") == nullptr);
  CHECK(r.find(Family::drag, "test_stokes")->origin == lib("test_good"));
  CHECK(r.libraries() == std::vector<std::string>{lib("test_good")});
}

TEST_CASE("a name registered twice by one library") {
  ModelRegistry r;
  CHECK(single_error(r, lib("test_twice")) ==
        lib("test_twice") + ": drag model 'test_twice' is registered twice by this library");
  CHECK(r.models().empty());
}

TEST_CASE("malformed descriptors are refused with the reason") {
  ModelRegistry r;
  const std::string f1 = lib("test_bad_descriptor_1"), f2 = lib("test_bad_descriptor_2"),
                    f3 = lib("test_bad_descriptor_3"), f4 = lib("test_bad_descriptor_4"),
                    f5 = lib("test_bad_descriptor_5");
  CHECK(single_error(r, f1) == f1 + ": model 'test_bad' has family 'friction'; valid: drag, lift, torque, voidage");
  CHECK(single_error(r, f2) == f2 + ": model descriptor has struct_size 16, smaller than the " +
                                   std::to_string(sizeof(fluidbed_model_desc)) + " bytes of ABI 1.0");
  CHECK(single_error(r, f3) == f3 + ": model 'test_bad': parameter 'alpha' has default 5.0 outside its own range");
  CHECK(single_error(r, f4) ==
        f4 + ": model 'test_bad': declares FLUIDBED_NEEDS_VOIDAGE_MODEL but has no string parameter 'voidage'");
  CHECK(single_error(r, f5) ==
        f5 + ": model 'Bad-Name': the name must be snake_case (a-z, 0-9, _), starting with a letter");
  CHECK(r.models().empty());
}

TEST_CASE("load_all collects every failure and keeps the good libraries") {
  ModelRegistry r;
  const std::string missing = std::string(FLUIDBED_TEST_PLUGIN_DIR) + "/missing_folder";
  const auto failures = r.load_all({lib("test_good"), lib("test_nothing"), missing, lib("test_abi_major"),
                                    lib("test_no_entry"), lib("test_second")});
  REQUIRE(failures.size() == 4);
  CHECK(failures[0] == lib("test_nothing") + ": the plugin registered no models");
  CHECK(failures[1] == missing + ": plugin search path entry does not exist");
  CHECK_THAT(failures[2], Catch::StartsWith(lib("test_abi_major") + ": plugin built for fluidbed plugin ABI 2.3"));
  CHECK(failures[3] == lib("test_no_entry") + ": not a fluidbed plugin: it does not export 'fluidbed_plugin_entry'");
  CHECK(r.load_failures() == failures);
  CHECK(r.find(Family::drag, "test_stokes"));
  CHECK(r.find(Family::drag, "test_second"));
}

TEST_CASE("a folder on the path loads every .so in it, and the first file of a name wins") {
  ModelRegistry r;
  const std::string a = std::string(FLUIDBED_TEST_PLUGIN_DIR) + "/same_a";
  const std::string b = std::string(FLUIDBED_TEST_PLUGIN_DIR) + "/same_b";
  CHECK(r.load_all({a, b}).empty());
  CHECK(r.find(Family::drag, "test_same_a"));
  CHECK_FALSE(r.find(Family::drag, "test_same_b"));
  ModelRegistry r2;
  CHECK(r2.load_all({b, a}).empty());
  CHECK(r2.find(Family::drag, "test_same_b"));
  CHECK_FALSE(r2.find(Family::drag, "test_same_a"));
}

TEST_CASE("FLUIDBED_PLUGIN_PATH comes first in the default search path") {
  const char* old = std::getenv("FLUIDBED_PLUGIN_PATH");
  const std::string saved = old ? old : "";
  setenv("FLUIDBED_PLUGIN_PATH", "/x/one::/x/two", 1);
  const auto path = ModelRegistry::default_search_path();
  REQUIRE(path.size() >= 2);
  CHECK(path[0] == fs::path("/x/one"));
  CHECK(path[1] == fs::path("/x/two"));
  // This test runs from the build tree: its plugin folder follows, when it exists.
  if (fs::is_directory(build_info::build_plugin_dir)) {
    REQUIRE(path.size() >= 3);
    CHECK(path[2] == fs::path(build_info::build_plugin_dir));
  }
  if (old)
    setenv("FLUIDBED_PLUGIN_PATH", saved.c_str(), 1);
  else
    unsetenv("FLUIDBED_PLUGIN_PATH");
}

TEST_CASE("plugins log through the host callback into spdlog") {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(16);
  auto logger = std::make_shared<spdlog::logger>("capture", sink);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(logger);
  {
    ModelRegistry r;
    r.load_library(lib("test_good"));
    const ModelInfo& m = r.require(Family::drag, "test_stokes", "test");
    ErrorList errors;
    const auto p = r.resolve_params(m, {{"verbose", true}}, "test", errors);
    REQUIRE(errors.empty());
    const fluidbed_shape sphere{FLUIDBED_SHAPE_SPHERE, 0.002, 0.002};
    auto instance = r.create(m, p, sphere);
  }
  spdlog::set_default_logger(previous);
  const auto lines = sink->last_formatted();
  bool found = false;
  for (const auto& l : lines)
    if (l.find("test_good.so: test_stokes created with d_v = 0.002") != std::string::npos) found = true;
  CHECK(found);
}
