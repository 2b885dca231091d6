// The study's case files (cases/mema2020/): they load and validate against the standard models,
// carry the paper's values (Tables 1, 5, 6), and the variants differ only where they must.
#include <catch2/catch.hpp>
#include <set>

#include "case/case.hpp"
#include "registry/registry.hpp"

using namespace fluidbed;
using json = nlohmann::json;

namespace {

const ModelRegistry& standard_models() {
  static ModelRegistry r;
  static const std::vector<std::string> failures = r.load_all({FLUIDBED_PLUGIN_DIR});
  REQUIRE(failures.empty());
  return r;
}

Case study(const std::string& name, const std::vector<std::string>& sets = {}) {
  return load_case(std::string(FLUIDBED_SOURCE_DIR) + "/cases/mema2020/" + name + ".json", sets, &standard_models());
}

//! The JSON pointers at which two merged cases differ (JSON-patch paths of their diff).
std::set<std::string> differences(const Case& a, const Case& b) {
  std::set<std::string> out;
  for (const auto& op : json::diff(a.json(), b.json())) out.insert(op["path"].get<std::string>());
  return out;
}

bool all_within(const std::set<std::string>& paths, const std::set<std::string>& allowed) {
  for (const auto& p : paths) {
    bool ok = false;
    for (const auto& a : allowed) ok = ok || p == a || p.rfind(a + "/", 0) == 0;
    if (!ok) {
      UNSCOPED_INFO("unexpected difference at " << p);
      return false;
    }
  }
  return true;
}

}  // namespace

TEST_CASE("the four variants load and validate against the standard models") {
  for (const char* name : {"ar1", "ar4_sp", "ar4_mp", "ar4_mp_drag_only"}) {
    INFO(name);
    CHECK_NOTHROW(study(name));
  }
}

TEST_CASE("the paper's values (Tables 5 and 6)") {
  for (const char* name : {"ar1", "ar4_sp", "ar4_mp", "ar4_mp_drag_only"}) {
    INFO(name);
    const Case c = study(name);
    CHECK(c.json().at("/domain/size"_json_pointer) == json::array({0.15, 0.15, 1.05}));
    CHECK(c.number("/time/end") == 20.0);
    CHECK(c.number("/time/dem_step") == 1e-5);
    CHECK(c.number("/time/cfd_step") == 1e-4);
    CHECK(c.integer("/particles/count") == 32500);
    CHECK(c.number("/particles/density") == 1442);
    CHECK(c.number("/fluid/density") == 1.2);
    CHECK(c.number("/fluid/viscosity") == 1.568e-5);
    CHECK(c.json().at("/fluid/cells"_json_pointer) == json::array({10, 10, 70}));
    CHECK(c.number("/contact/friction") == 0.46);
    CHECK(c.number("/contact/rolling_friction") == 0.46);
    CHECK(c.number("/contact/restitution") == 0.43);
    // Chosen where the paper is silent (cases/mema2020/README.md): the LIGGGHTS anchor's values.
    CHECK(c.number("/contact/normal_stiffness") == 15000);
    CHECK(c.number("/contact/tangential_stiffness_ratio") == Approx(2.0 / 7.0).epsilon(1e-15));
    CHECK(c.string("/contact/rolling_model") == "epsd2");
    CHECK(c.number("/contact/skin") == 0.001);
    CHECK(c.json().at("/analysis/mixing/grid"_json_pointer) == json::array({5, 5, 35}));
    CHECK(c.number("/analysis/mixing/threshold") == 0.95);
  }
  const Case ar1 = study("ar1");
  CHECK(ar1.string("/particles/shape") == "sphere");
  CHECK(ar1.number("/particles/diameter") == 0.0053);
  CHECK(ar1.number("/fluid/inlet/u_mf") == 1.58);
  const Case ar4 = study("ar4_sp");
  CHECK(ar4.string("/particles/shape") == "spherocylinder");
  CHECK(ar4.number("/particles/diameter") == 0.003);
  CHECK(ar4.number("/particles/length") == 0.012);
  CHECK(ar4.number("/fluid/inlet/u_mf") == 1.7);
}

TEST_CASE("the hydrodynamics of Table 1") {
  const Case ar1 = study("ar1"), sp = study("ar4_sp"), mp = study("ar4_mp"), drag_only = study("ar4_mp_drag_only");
  CHECK(ar1.string("/hydrodynamics/drag/model") == "hoelzer_sommerfeld");
  CHECK(ar1.string("/hydrodynamics/drag/params/voidage") == "di_felice");
  CHECK_FALSE(ar1.has("/hydrodynamics/lift"));
  CHECK_FALSE(ar1.has("/hydrodynamics/torque"));
  CHECK(sp.string("/hydrodynamics/drag/model") == "hoelzer_sommerfeld");
  CHECK(sp.string("/hydrodynamics/drag/params/voidage") == "di_felice");
  CHECK(sp.string("/hydrodynamics/lift/model") == "zastawny");
  CHECK(sp.string("/hydrodynamics/torque/model") == "zastawny");
  for (const char* f : {"drag", "lift", "torque"})
    CHECK(mp.string(std::string("/hydrodynamics/") + f + "/model") == "sanjeevi_padding_mp");
  CHECK_FALSE(mp.json().at("/hydrodynamics/drag/params"_json_pointer).contains("voidage"));
  CHECK(drag_only.string("/hydrodynamics/drag/model") == "sanjeevi_padding_mp");
  CHECK_FALSE(drag_only.has("/hydrodynamics/lift"));
  CHECK_FALSE(drag_only.has("/hydrodynamics/torque"));
}

TEST_CASE("the variants differ only where they must") {
  const Case ar1 = study("ar1"), sp = study("ar4_sp"), mp = study("ar4_mp"), drag_only = study("ar4_mp_drag_only");
  // SP and MP: only in the hydrodynamics block (and the description).
  const auto sp_mp = differences(sp, mp);
  CHECK(all_within(sp_mp, {"/hydrodynamics", "/description"}));
  CHECK(sp_mp.count("/hydrodynamics/drag/model"));
  // MP and drag only: only lift and torque.
  const auto mp_do = differences(mp, drag_only);
  CHECK(all_within(mp_do, {"/hydrodynamics/lift", "/hydrodynamics/torque", "/description"}));
  CHECK(mp_do.count("/hydrodynamics/lift"));
  CHECK(mp_do.count("/hydrodynamics/torque"));
  // AR-1 and AR-4 SP: the particle, its bed (file, insertion method, the speed below which it counts
  // as settled: one AR-4 rod keeps rocking, cases/mema2020/README.md), its U_mf, and the AR-4-only
  // lift and torque; same drag.
  const auto ar1_sp = differences(ar1, sp);
  CHECK(all_within(
      ar1_sp, {"/description", "/particles/shape", "/particles/diameter", "/particles/length",
               "/particles/initial/file", "/particles/initial/generate/method", "/particles/initial/generate/max_speed",
               "/fluid/inlet/u_mf", "/hydrodynamics/lift", "/hydrodynamics/torque"}));
  CHECK(ar1.json().at("/hydrodynamics/drag"_json_pointer) == sp.json().at("/hydrodynamics/drag"_json_pointer));
}

TEST_CASE("the inlet velocity is one value that --set changes") {
  for (const char* name : {"ar1", "ar4_sp", "ar4_mp", "ar4_mp_drag_only"}) {
    INFO(name);
    const Case a = study(name), b = study(name, {"/fluid/inlet/u_over_umf=2.9"});
    CHECK(a.number("/fluid/inlet/u_over_umf") == 2.0);
    CHECK(b.number("/fluid/inlet/u_over_umf") == 2.9);
    CHECK(differences(a, b) == std::set<std::string>{"/fluid/inlet/u_over_umf"});
  }
}

TEST_CASE("the beds are cached next to the cases, one per seed, generated on the first run") {
  const Case ar1 = study("ar1"), sp = study("ar4_sp"), seed2 = study("ar1", {"/seed=2"});
  CHECK(bed_file(ar1) ==
        (std::filesystem::path(FLUIDBED_SOURCE_DIR) / "cases/mema2020/beds/ar1.seed1.h5").lexically_normal());
  CHECK(bed_file(sp) ==
        (std::filesystem::path(FLUIDBED_SOURCE_DIR) / "cases/mema2020/beds/ar4.seed1.h5").lexically_normal());
  CHECK(bed_file(seed2) ==
        (std::filesystem::path(FLUIDBED_SOURCE_DIR) / "cases/mema2020/beds/ar1.seed2.h5").lexically_normal());
  CHECK(ar1.has("/particles/initial/generate"));
  CHECK(sp.string("/particles/initial/generate/method") == "tilted_lattice");
}
