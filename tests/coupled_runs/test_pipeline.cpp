// The assembled coupling pipeline: the stages a case gets (skip what a scene does not need), their
// outputs (series, fluid snapshots, summary keys, per-stage wall times), bad input, and a crash
// followed by --resume continuing a coupled run bit for bit.
#include <catch2/catch.hpp>

#include <cstring>

#include "case/case.hpp"
#include "common/errors.hpp"
#include "common/log.hpp"
#include "../same_results.hpp"
#include "coupled_cases.hpp"
#include "coupling/deposition.hpp"
#include "coupling/stages.hpp"
#include "io/hdf5.hpp"
#include "io/state_file.hpp"
#include "registry/registry.hpp"

using namespace fluidbed;
using namespace fluidbed::test;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> describe_stages(const fs::path& case_file, const std::vector<std::string>& overrides,
                                         std::size_t count, const Shape& shape) {
  const Case c = load_case(case_file, overrides, &plugin_registry());
  ParticleStore p = make_store(shape, 1442.0, count);
  const auto stages = coupling::make_stages(c, p, plugin_registry());
  CHECK(p.has_hydrodynamics() == !stages.empty());  // the stages add the hydrodynamic arrays
  std::vector<std::string> lines;
  for (const auto& s : stages) lines.push_back(s->name() + ": " + s->describe());
  return lines;
}

bool mentions(const std::vector<std::string>& lines, const std::string& stage, const std::string& text) {
  for (const auto& l : lines)
    if (l.rfind(stage + ": ", 0) == 0) return l.find(text) != std::string::npos;
  return false;
}

}  // namespace

TEST_CASE(
    "pipeline: the stages follow the case, drag only has no lift deposition or evaluation, spheres have no axis") {
  log::init("warn");
  const fs::path mema = fs::path(FLUIDBED_SOURCE_DIR) / "cases" / "mema2020";
  const Shape rod{ShapeKind::spherocylinder, 3e-3, 12e-3}, sphere{ShapeKind::sphere, 5.3e-3, 5.3e-3};

  const auto mp = describe_stages(mema / "ar4_mp.json", {}, 50, rod);
  REQUIRE(mp.size() == 4);
  CHECK(mentions(mp, "deposition", "lift"));
  CHECK(mentions(mp, "deposition", "satellite (8 slices)"));
  CHECK(mentions(mp, "closures", "drag sanjeevi_padding_mp; lift sanjeevi_padding_mp; torque sanjeevi_padding_mp"));
  CHECK(mentions(mp, "closures", "inputs: slip, axis, fluid fraction"));
  CHECK(mentions(mp, "interpolation", "u_f, eps trilinear"));
  CHECK(mentions(mp, "interpolation", "G p' cell-centred, gathered with the deposition weights"));

  const auto drag_only = describe_stages(mema / "ar4_mp_drag_only.json", {}, 50, rod);
  CHECK_FALSE(mentions(drag_only, "deposition", "lift"));
  CHECK(mentions(drag_only, "closures", "drag sanjeevi_padding_mp (inputs"));
  CHECK_FALSE(mentions(drag_only, "closures", "lift"));
  CHECK(mentions(drag_only, "closures", "no torque"));

  const auto ar1 = describe_stages(mema / "ar1.json", {}, 50, sphere);
  CHECK(mentions(ar1, "deposition", "divided"));
  CHECK(mentions(ar1, "closures", "drag hoelzer_sommerfeld x di_felice"));
  CHECK_FALSE(mentions(ar1, "closures", ", axis"));  // a sphere has none (a constant one of stride 0 if asked)

  const auto no_pressure = describe_stages(mema / "ar1.json", {"/hydrodynamics/pressure_force=false"}, 50, sphere);
  CHECK(mentions(no_pressure, "interpolation", "u_f, eps trilinear"));
  CHECK_FALSE(mentions(no_pressure, "interpolation", "G p'"));
  CHECK(mentions(no_pressure, "closures", "no pressure force"));

  // A DEM-only case has no coupling stages at all.
  CHECK(describe_stages(mema / "ar1.json", {"/fluid=null", "/hydrodynamics/drag=null"}, 50, sphere).empty());
}

TEST_CASE("pipeline: the pressure-force gather is the transpose of the void-fraction deposition") {
  // sum_p V_p gather(G)_p = sum_c (sum_p w_pc V_p) G_c = sum_c V_c (1 - eps_c) G_c for unclipped
  // cells, with the weights of the deposition: spheres (divided) and rods (satellite), some
  // particles across faces and at the walls.
  const fluid::Grid grid({4, 4, 6}, {0.06, 0.06, 0.09});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const Shape& shape : {Shape{ShapeKind::sphere, 5.3e-3, 5.3e-3}, Shape{ShapeKind::spherocylinder, 3e-3, 12e-3}}) {
    INFO(shape.is_rod());
    ParticleStore p = make_store(shape, 1442.0, 300);
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.position[i] = {0.06 * u(rng), 0.06 * u(rng), 0.09 * u(rng)};
      if (shape.is_rod()) {
        const Vec3 a{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
        p.axis[i] = a / norm(a);
      }
    }
    coupling::DepositionConfig config;
    config.scheme = shape.is_rod() ? coupling::VoidFractionScheme::satellite : coupling::VoidFractionScheme::divided;
    config.eps_min = 0.0;
    coupling::Deposition d(grid, shape, config);
    fluid::Exchange ex;
    d.deposit(p, ex);
    std::vector<Vec3> field(grid.cells());
    for (auto& g : field) g = {u(rng) - 0.5, u(rng) - 0.5, 1000.0 * u(rng)};
    std::vector<Vec3> at(p.size());
    d.gather(p, field, at);
    std::vector<Vec3> kept(p.size());
    d.gather_deposited(p, field, kept);  // the weights kept from the deposit: the same bits
    CHECK(kept == at);
    Vec3 particles, cells;
    for (std::size_t i = 0; i < p.size(); ++i) particles += p.volume * at[i];
    for (std::size_t c = 0; c < grid.cells(); ++c) cells += (grid.cell_volume() * (1.0 - ex.eps[c])) * field[c];
    CHECK(norm(particles - cells) <= 1e-12 * norm(cells));
    // A uniform field comes back unchanged (the weights sum to 1).
    std::fill(field.begin(), field.end(), Vec3{1.0, -2.0, 3.0});
    d.gather(p, field, at);
    for (const Vec3& a : at) CHECK(norm(a - Vec3{1.0, -2.0, 3.0}) <= 1e-14);
  }
}

TEST_CASE("pipeline: a coupled run writes the fluid, the coupling series and the per-stage wall times") {
  log::init("warn");
  const fs::path dir = scratch("outputs");
  const Json s = run_coupled(small_bed_case(dir, 243, 0.02), dir / "out");
  REQUIRE(s["status"] == "finished");
  for (const char* stage : {"dem", "deposition", "fluid", "interpolation", "closures", "output"}) {
    INFO(stage);
    CHECK(s["stage_wall_time_s"].contains(stage));
  }
  CHECK(s["fluid_steps"] == 200);
  CHECK(s["mean_pressure_drop_pa"].is_number());
  CHECK(s["closure_validity"]["drag"]["model"] == "hoelzer_sommerfeld");
  CHECK(s["closure_validity"]["drag"]["evaluated"] == 243 * 201);  // at t = 0 and after each fluid step
  CHECK(s["closure_validity"]["voidage"]["model"] == "di_felice");
  h5::File f = h5::File::open(dir / "out" / "results.h5");
  for (const char* name : {"pressure_drop", "pressure_drop_bottom_row", "pcg_iterations", "mass_balance_error",
                           "clipped_volume", "drag_force", "lift_force", "hydro_torque", "drag_leak",
                           "gas_exchange_force", "wall_time_fluid", "wall_time_closures", "bed_height"}) {
    INFO(name);
    CHECK(f.contains(std::string("series/") + name));
  }
  CHECK(f.open_dataset("series/lift_force").string_attribute("note") == "no lift model in this case");
  CHECK(f.open_dataset("fluid/pressure").shape() == h5::Dims{2, 30, 4, 4});
  const auto eps = f.read_dataset<double>("fluid/fluid_fraction");
  double solid = 0.0;
  for (std::size_t c = 0; c < 480; ++c) solid += (1.0 - eps[480 + c]) * (0.015 * 0.015 * 0.015);
  CHECK(solid == Approx(243 * std::numbers::pi / 6.0 * std::pow(5.3e-3, 3)).epsilon(1e-10));  // no clipping here
}

TEST_CASE("pipeline: a closure evaluated outside its fitted range is named in the run log, with its share") {
  log::init("warn");
  const fs::path dir = scratch("validity_log");
  // The AR-4 multi-particle drag on spheres, allowed explicitly: a fit used off its shape counts
  // every evaluation as outside its range.
  const fs::path case_file = small_bed_case(dir, 243, 0.01);
  const Json s =
      run_coupled(case_file, dir / "mp",
                  {"/hydrodynamics/drag={\"model\":\"sanjeevi_padding_mp\",\"params\":{\"allow_any_shape\":true}}"});
  REQUIRE(s["status"] == "finished");
  const Json& drag = s["closure_validity"]["drag"];
  REQUIRE(drag["outside_validity"].get<std::uint64_t>() > 0);
  char pct[32];
  std::snprintf(pct, sizeof pct, "%.1f", 100.0 * drag["outside_fraction"].get<double>());
  const std::string line = std::string("warning: closure validity: drag sanjeevi_padding_mp: ") + pct + " % of " +
                           std::to_string(drag["evaluated"].get<std::uint64_t>()) +
                           " evaluations outside its fitted range";
  CHECK(read_text_file(dir / "mp" / "run.log").find(line) != std::string::npos);

  // The AR-1 drag in its range all along: no such line.
  const Json inside = run_coupled(case_file, dir / "hs");
  REQUIRE(inside["status"] == "finished");
  for (const auto& [family, m] : inside["closure_validity"].items()) REQUIRE(m["outside_validity"] == 0);
  CHECK(read_text_file(dir / "hs" / "run.log").find("closure validity") == std::string::npos);
}

TEST_CASE("pipeline: a particle above the column top feels no gas and puts nothing into the cells") {
  // The small bed at 2 U_mf plus one sphere 10 mm above the outlet moving up at 1 m/s. Above the
  // top it has left the column: it must fly ballistically, z = z0 + v0 t - g t^2 / 2 (velocity
  // Verlet is exact for a constant force; tolerance 1e-12 m), and the top cells keep eps = 1.
  // (Folded into the top cells, it filled them and the gas squeezed through them carried it on.)
  log::init("warn");
  const fs::path dir = scratch("above_top");
  const fs::path case_file = small_bed_case(dir, 243, 0.02);
  ParticleStore bed = io::read_particle_state(dir / "bed.h5").particles;
  resize(bed, 244);
  bed.id[243] = 243;
  bed.colour[243] = 0;
  bed.position[243] = {0.03, 0.03, 0.46};
  bed.velocity[243] = {0.0, 0.0, 1.0};
  bed.omega[243] = {};
  io::write_particle_state(dir / "bed.h5", bed, {{"made_by", "tests/coupled_runs"}});
  // an open top: with the lid (the default) a particle above it is an input error
  const Json s = run_coupled(case_file, dir / "out", {"/particles/count=244", "/domain/top=open"});
  REQUIRE(s["status"] == "finished");
  h5::File f = h5::File::open(dir / "out" / "results.h5");
  const auto times = f.read_dataset<double>("particles/time");
  const auto x = f.open_dataset("particles/position").read_rows<double>(times.size() - 1, 1);  // sorted by id
  const double t = times.back(), g = 9.81;
  CHECK(t == Approx(0.02));
  CHECK(x[3 * 243 + 0] == 0.03);
  CHECK(x[3 * 243 + 1] == 0.03);
  CHECK(std::abs(x[3 * 243 + 2] - (0.46 + 1.0 * t - 0.5 * g * t * t)) < 1e-12);
  const auto eps = f.read_dataset<double>("fluid/fluid_fraction");  // 2 snapshots x 30 x 4 x 4
  for (std::size_t c = 480 + 29 * 16; c < 960; ++c) CHECK(eps[c] == 1.0);
  CHECK(s["particles_outside"] == 1);
}

TEST_CASE("pipeline: bad verification and hydrodynamics blocks are one-line input errors") {
  log::init("warn");
  const fs::path dir = scratch("bad_input");
  const fs::path case_file = small_bed_case(dir, 81, 0.01);
  CHECK_THROWS_WITH(run_coupled(case_file, dir / "a", {"/verification={\"measure\": \"terminal_velocty\"}"}),
                    Catch::Contains("/verification/measure: unknown measure 'terminal_velocty' (did you mean "
                                    "'terminal_velocity'?)"));
  CHECK_THROWS_WITH(run_coupled(case_file, dir / "b", {"/verification={\"measure\": \"terminal_velocity\"}"}),
                    Catch::Contains("needs exactly one particle, got 81"));
  CHECK_THROWS_WITH(run_coupled(case_file, dir / "c", {"/verification={\"measure\": \"ergun\"}"}),
                    Catch::Contains("needs zone: [z_lo, z_hi]"));
  CHECK_THROWS_AS(run_coupled(case_file, dir / "d", {"/hydrodynamics/drag/model=hoelzer_somerfeld"}), InputError);
}

TEST_CASE("pipeline: a coupled run that crashes after a checkpoint resumes to the uninterrupted results, bit for bit") {
  log::init("warn");
  const fs::path dir = scratch("resume");
  const fs::path case_file = small_bed_case(dir, 243, 0.04);
  run_coupled(case_file, dir / "whole", {}, 1, coupling_with_crash(-1));
  // Checkpoints every 0.02 s = 200 coupling steps; the crash comes 70 steps after the first.
  CHECK_THROWS_WITH(run_coupled(case_file, dir / "crashed", {}, 1, coupling_with_crash(270)),
                    Catch::Contains("simulated crash"));
  const run::RunResult r = run::resume_run(dir / "crashed", std::nullopt, {"test"}, false, coupling_with_crash(-1));
  REQUIRE(r.summary["status"] == "finished");

  const auto na = check_same_results(dir / "whole" / "results.h5", dir / "crashed" / "results.h5");
  CHECK(std::find(na.begin(), na.end(), "fluid/pressure") != na.end());
  const Json sa = Json::parse(read_text_file(dir / "whole" / "summary.json"));
  for (const char* key : {"mean_pressure_drop_pa", "closure_validity", "hydrodynamic_totals_n",
                          "clipped_volume_total_m3", "pcg_iterations_max", "drag_leak_n"}) {
    INFO(key);
    CHECK(r.summary[key] == sa[key]);
  }
}
