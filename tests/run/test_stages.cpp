// The driver's coupling-stage hooks (pipeline/stage.hpp) with a test stage, in process: one call per
// coupling step, series columns, fluid snapshots, summary keys, and checkpoint state that a
// resumed run continues bit-identically.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstring>

#include "../io/scratch.hpp"
#include "common/errors.hpp"
#include "common/log.hpp"
#include "io/hdf5.hpp"
#include "run/driver.hpp"
#include "../same_results.hpp"
#include "tiny_case.hpp"

using namespace fluidbed;
using fluidbed::test::scratch;
using fluidbed::test::tiny_case;
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

// Pushes every particle up with a fraction of its weight that a random sequence redraws at each
// coupling step, and reports a "fluid" whose fields follow that sequence.
class Updraft : public pipeline::CouplingStage {
 public:
  Updraft(ParticleStore& particles, const Vec3& domain, std::int64_t crash_at)
      : domain_(domain), weight_(particles.mass * 9.81), crash_at_(crash_at) {
    enable_hydrodynamics(particles);
  }
  std::string name() const override { return "updraft"; }
  std::string describe() const override { return "updraft: test stage, a random fraction of the weight upward"; }
  void initialise(ParticleStore& p, double) override { apply(p); }
  void step(ParticleStore& p, double t) override {
    ++calls_;
    last_time_ = t;
    if (calls_ == crash_at_) throw RunError("simulated crash at coupling step " + std::to_string(calls_));
    lcg_ = lcg_ * 6364136223846793005ULL + 1442695040888963407ULL;
    fraction_ = 0.5 + 0.4 * static_cast<double>(lcg_ >> 11) * 0x1.0p-53;
    apply(p);
  }
  void declare_series(io::Series& s) const override {
    s.add_column("updraft_calls", "1");
    s.add_column("pressure_drop", "Pa");
  }
  void sample_series(io::Series& s) const override {
    s.set("updraft_calls", static_cast<double>(calls_));
    s.set("pressure_drop", 1000.0 * fraction_);
  }
  std::optional<io::FluidGrid> fluid_grid() const override {
    return io::FluidGrid{{2, 2, 3}, {0, 0, 0}, {domain_.x / 2, domain_.y / 2, domain_.z / 3}};
  }
  io::FluidSnapshot fluid_snapshot() const override {
    io::FluidSnapshot f;
    f.grid = *fluid_grid();
    for (int c = 0; c < 12; ++c) {
      f.fluid_fraction.push_back(0.4 + 0.01 * c);
      f.pressure.push_back(fraction_ * c);
      f.velocity.push_back({0.0, 0.0, fraction_});
    }
    return f;
  }
  void save(h5::Group& g) const override {
    g.set_attribute("calls", calls_);
    g.set_attribute("lcg", std::bit_cast<std::int64_t>(lcg_));
    g.set_attribute("fraction", fraction_);
  }
  void load(const h5::Group& g) override {
    calls_ = g.int_attribute("calls");
    lcg_ = std::bit_cast<std::uint64_t>(g.int_attribute("lcg"));
    fraction_ = g.double_attribute("fraction");
  }
  Json summary() const override { return {{"mean_pressure_drop_pa", 1000.0 * fraction_}, {"updraft_calls", calls_}}; }

  static inline double last_time_ = 0.0;

 private:
  void apply(ParticleStore& p) const {
    for (auto& f : p.hydro_force) f = {0.0, 0.0, fraction_ * weight_};
  }
  Vec3 domain_;
  double weight_;
  std::int64_t crash_at_;
  std::int64_t calls_ = 0;
  std::uint64_t lcg_ = 12345;
  double fraction_ = 0.5;
};

pipeline::StageFactory updraft(std::int64_t crash_at = -1) {
  return [crash_at](const Case& c, ParticleStore& p) {
    std::vector<std::unique_ptr<pipeline::CouplingStage>> stages;
    stages.push_back(std::make_unique<Updraft>(p, c.vec3("/domain/size"), crash_at));
    return stages;
  };
}

run::RunOptions options(const fs::path& case_file, const fs::path& out, pipeline::StageFactory stages) {
  run::RunOptions o;
  o.case_file = case_file;
  o.out = out;
  o.threads = 1;
  o.progress_on_terminal = false;
  o.stages = std::move(stages);
  return o;
}

}  // namespace

TEST_CASE("stages: a coupling stage runs once per coupling step, with its series, fluid snapshots and summary") {
  log::init("info");  // the pipeline lines are info lines of run.log
  const fs::path dir = scratch("stages_basic");
  const fs::path case_file = tiny_case(dir, 0.02);
  const run::RunResult r = run::run_case(options(case_file, dir / "out", updraft()));
  // /time/cfd_step defaults to 1e-4 s: 200 coupling steps of 10 DEM steps in 0.02 s.
  CHECK(r.summary["updraft_calls"] == 200);
  CHECK(Updraft::last_time_ == Approx(0.02).epsilon(1e-12));
  CHECK(r.summary["mean_pressure_drop_pa"].is_number());
  CHECK(r.summary["stage_wall_time_s"].contains("updraft"));
  h5::File f = h5::File::open(dir / "out" / "results.h5");
  const auto calls = f.read_dataset<double>("series/updraft_calls");
  CHECK(calls.front() == 0.0);
  CHECK(calls[1] == 20.0);  // series every 0.002 s = 20 coupling steps
  CHECK(calls.back() == 200.0);
  CHECK(f.contains("series/wall_time_updraft"));
  CHECK_FALSE(f.open_dataset("series/pressure_drop").has_attribute("note"));  // the stage's, not the no-fluid column
  CHECK(f.read_dataset<double>("fluid/time") == f.read_dataset<double>("particles/time"));
  CHECK(f.open_dataset("fluid/pressure").shape() == h5::Dims{3, 3, 2, 2});
  CHECK(f.open_dataset("fluid/velocity").shape() == h5::Dims{3, 3, 2, 2, 3});
  CHECK(fs::exists(dir / "out" / "fluid.xdmf"));
  if (fs::exists("/usr/bin/python3") && std::system("/usr/bin/python3 -c 'import h5py, numpy' 2>/dev/null") == 0) {
    const std::string cmd = "/usr/bin/python3 " + std::string(FLUIDBED_SOURCE_DIR) +
                            "/tests/io/check_results_h5py.py " + (dir / "out").string() + " 2>&1";
    CHECK(std::system(cmd.c_str()) == 0);  // includes the /fluid shapes
  }
  const std::string log = read_text_file(dir / "out" / "run.log");
  CHECK(log.find("pipeline: coupled case, one coupling step every 10 DEM steps") != std::string::npos);
  CHECK(log.find("pipeline: every coupling step: updraft: test stage") != std::string::npos);
}

TEST_CASE("stages: a crash after a checkpoint, then --resume, gives the uninterrupted results bit for bit") {
  log::init("warn");
  const fs::path dir = scratch("stages_resume");
  const fs::path case_file = tiny_case(dir, 0.04);
  run::run_case(options(case_file, dir / "whole", updraft()));
  // Checkpoints every 0.02 s = 200 coupling steps; the crash comes 70 steps after the first.
  CHECK_THROWS_WITH(run::run_case(options(case_file, dir / "crashed", updraft(270))),
                    Catch::Contains("simulated crash"));
  CHECK(Json::parse(read_text_file(dir / "crashed" / "summary.json"))["status"] == "failed");
  const run::RunResult r = run::resume_run(dir / "crashed", std::nullopt, {"test"}, false, updraft());
  CHECK(r.summary["status"] == "finished");
  CHECK(r.summary["updraft_calls"] == 400);

  fluidbed::test::check_same_results(dir / "whole" / "results.h5", dir / "crashed" / "results.h5");
}

TEST_CASE("stages: with coupling stages every interval must be a whole number of fluid steps") {
  log::init("warn");
  const fs::path dir = scratch("stages_schedule");
  const fs::path case_file = tiny_case(dir, 0.02);
  run::RunOptions o = options(case_file, dir / "out", updraft());
  o.overrides = {"/output/series_interval=0.00015"};  // 15 DEM steps: not a multiple of 10
  CHECK_THROWS_WITH(run::run_case(o),
                    Catch::Contains("/output/series_interval: 0.00015 s is not a positive whole multiple "
                                    "of /time/cfd_step (0.0001 s)"));
}
