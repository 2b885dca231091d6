#include "run/driver.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>

#include "analysis/bed_statistics.hpp"
#include "analysis/mixing.hpp"
#include "case/case.hpp"
#include "common/errors.hpp"
#include "common/files.hpp"
#include "common/log.hpp"
#include "common/text.hpp"
#include "coupling/stages.hpp"
#include "dem/engine.hpp"
#include "io/manifest.hpp"
#include "io/results.hpp"
#include "io/state_file.hpp"
#include "particles/case_reader.hpp"
#include "registry/registry.hpp"
#include "run/initial_bed.hpp"
#include "run/checkpoint.hpp"
#include "run/stop_signals.hpp"

namespace fluidbed::run {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// ---------------------------------------------------------------- what the case asks for

//! Event intervals as DEM step counts: every event falls on an exact step.
struct Schedule {
  double dt = 0.0;
  std::int64_t coupling_every = 1;  //!< DEM steps per coupling step (1 without coupling stages)
  std::int64_t end_step = 0, series_every = 0, snapshot_every = 0, checkpoint_every = 0;
  double checkpoint_wall_interval = 0.0;  //!< [s] of wall time; 0: off
};

//! How long a run stopped by a signal waits for a step at which its checkpoint keeps the run
//! bit-identical (see Simulation::consistent) before it checkpoints at the next coupling step anyway.
constexpr double stop_grace_s = 10.0;

// An interval as a whole number of `unit` steps of dt (unit: DEM steps per coupling step).
std::int64_t steps_of(const Case& c, const std::string& pointer, double dt, std::int64_t unit, ErrorList& errors) {
  const double v = c.number(pointer);
  const double k = std::round(v / dt);
  const char* of = unit == 1 ? "/time/dem_step" : "/time/cfd_step";
  // Steps are counted in int64 and compared with doubles: beyond 2^53 neither is exact.
  if (k > 9007199254740992.0) {
    errors.add(c.where(pointer) + ": " + printf_g(v) + " s is " + printf_g(k) + " steps of " + printf_g(dt) +
               " s, more than a run can count (2^53 = 9.0e15); give a shorter time");
    return unit;
  }
  if (!(k >= 1.0) || std::fabs(k * dt - v) > 1e-9 * v || static_cast<std::int64_t>(k) % unit != 0) {
    errors.add(c.where(pointer) + ": " + printf_g(v) + " s is not a positive whole multiple of " + of + " (" +
               printf_g(dt * static_cast<double>(unit)) + " s)");
    return unit;
  }
  return static_cast<std::int64_t>(k);
}

//! `coupled`: the events must also fall on coupling steps (multiples of /time/cfd_step).
Schedule make_schedule(const Case& c, bool coupled) {
  ErrorList errors;
  Schedule s;
  s.dt = c.number("/time/dem_step");
  if (coupled) {
    s.coupling_every = steps_of(c, "/time/cfd_step", s.dt, 1, errors);
    errors.throw_if_any();
  }
  s.end_step = steps_of(c, "/time/end", s.dt, s.coupling_every, errors);
  s.series_every = steps_of(c, "/output/series_interval", s.dt, s.coupling_every, errors);
  s.snapshot_every = steps_of(c, "/output/snapshot_interval", s.dt, s.coupling_every, errors);
  s.checkpoint_every = steps_of(c, "/output/checkpoint_interval", s.dt, s.coupling_every, errors);
  if (c.has("/output/checkpoint_wall_interval"))
    s.checkpoint_wall_interval = c.number("/output/checkpoint_wall_interval");
  errors.throw_if_any();
  return s;
}

//! A run without coupling stages is DEM-only: its case has no fluid (a stage factory that makes
//! no stage for a fluid would drop the gas silently) and so no hydrodynamic model either.
void check_dem_only(const Case& c) {
  if (c.has("/fluid"))
    throw RunError(c.where("/fluid") + ": the stage factory made no coupling stage for a case with a fluid");
  ErrorList errors;
  for (const char* family : {"drag", "lift", "torque"}) {
    const std::string ptr = std::string("/hydrodynamics/") + family;
    if (c.has(ptr))
      errors.add(c.where(ptr) + ": a hydrodynamic model needs a fluid, and this case has none (/fluid absent or null)");
  }
  errors.throw_if_any();
}

struct MixingSettings {
  bool enabled = false;
  analysis::MixingGrid grid;
  double threshold = 0.95;
};

MixingSettings mixing_settings(const Case& c) {
  MixingSettings m;
  m.enabled = c.has("/analysis/mixing");
  m.grid.size = c.vec3("/domain/size");
  if (!m.enabled) return m;
  const auto& grid = c.at("/analysis/mixing/grid");
  for (std::size_t a = 0; a < 3; ++a) m.grid.cells[a] = grid.at(a).get<int>();
  m.threshold = c.number("/analysis/mixing/threshold");
  return m;
}

int choose_threads(std::optional<int> requested) {
  if (requested && *requested < 1)
    throw InputError("fluidbed run --threads: must be at least 1, got " + std::to_string(*requested));
  return requested ? *requested : std::max(1, omp_get_max_threads());
}

// ---------------------------------------------------------------- progress

class Progress {
 public:
  Progress(double start_time, double end_time, bool terminal)
      : start_(start_time), end_(end_time), terminal_(terminal), t0_(Clock::now()), last_(t0_) {}

  void update(double t, bool force = false) {
    const double since_last = std::chrono::duration<double>(Clock::now() - last_).count();
    if (!force && since_last < (terminal_ ? 0.5 : 30.0)) return;
    last_ = Clock::now();
    const double wall = seconds_since(t0_);
    const double rate = wall > 0.0 ? (t - start_) / wall : 0.0;  // simulated s per wall s
    const double eta = rate > 0.0 ? (end_ - t) / rate : nan;
    char line[200];
    std::snprintf(line, sizeof line, "t = %.4f of %g s (%.1f %%), %.3g simulated s per wall hour, ETA %s", t, end_,
                  100.0 * t / end_, rate * 3600.0, compact_duration_text(eta).c_str());
    if (terminal_) {
      std::fprintf(stderr, "\r%-100s", line);
      std::fflush(stderr);
      shown_ = true;
    } else {
      spdlog::info("progress: {}", line);
    }
  }

  //! Ends the rewritten line before other output.
  void finish() {
    if (terminal_ && shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }

 private:
  double start_, end_;
  bool terminal_;
  Clock::time_point t0_, last_;
  bool shown_ = false;
};

// ---------------------------------------------------------------- the run

//! Wall time per stage [s], accumulated over every session of the run.
struct StageClock {
  double dem = 0.0, analysis = 0.0, output = 0.0, checkpoint = 0.0;
  double dem_neighbour = 0.0, dem_forces = 0.0, dem_integration = 0.0;  // the engine's own split
  std::map<std::string, double> coupling;                               // per coupling stage

  nlohmann::json to_json() const {
    nlohmann::json j = {{"dem", dem},
                        {"dem_neighbour", dem_neighbour},
                        {"dem_forces", dem_forces},
                        {"dem_integration", dem_integration},
                        {"analysis", analysis},
                        {"output", output},
                        {"checkpoint", checkpoint}};
    for (const auto& [name, t] : coupling) j[name] = t;
    return j;
  }
  static StageClock from_json(const nlohmann::json& j) {
    StageClock s;
    s.dem = j.value("dem", 0.0);
    s.dem_neighbour = j.value("dem_neighbour", 0.0);
    s.dem_forces = j.value("dem_forces", 0.0);
    s.dem_integration = j.value("dem_integration", 0.0);
    s.analysis = j.value("analysis", 0.0);
    s.output = j.value("output", 0.0);
    s.checkpoint = j.value("checkpoint", 0.0);
    const nlohmann::json fixed = StageClock{}.to_json();
    for (const auto& [name, t] : j.items())
      if (!fixed.contains(name) && t.is_number()) s.coupling[name] = t.get<double>();
    return s;
  }
};

//! The DEM engine, or for an empty column (/particles/count 0, a fluid-only verification case) a
//! step counter with the same interface, since the engine needs particles.
class DemStepper {
 public:
  DemStepper(const dem::Parameters& params, ParticleStore& store) : dt_(params.dt) {
    if (store.size() > 0) engine_ = std::make_unique<dem::Engine>(params, store);
  }
  void step(std::int64_t count) { engine_ ? engine_->step(count) : void(steps_ += count); }
  void force_rebuild() {
    if (engine_) engine_->force_rebuild();
  }
  std::int64_t step_count() const { return engine_ ? engine_->step_count() : steps_; }
  //! Neighbour-list rebuilds so far (0 without an engine).
  std::int64_t rebuilds() const { return engine_ ? engine_->statistics().rebuilds : 0; }
  //! Whether a checkpoint's forced rebuild changes what follows: not without particles, nor for a
  //! frozen bed (no neighbour list).
  bool rebuild_matters() const { return engine_ && !engine_->parameters().frozen; }
  double time() const { return engine_ ? engine_->time() : static_cast<double>(steps_) * dt_; }
  double kinetic_energy() const { return engine_ ? engine_->kinetic_energy() : 0.0; }
  double max_speed() const { return engine_ ? engine_->max_speed() : 0.0; }
  const dem::Statistics& statistics() const { return engine_ ? engine_->statistics() : empty_; }
  std::vector<dem::ContactTime> contact_times() const {
    return engine_ ? engine_->contact_times() : std::vector<dem::ContactTime>{};
  }
  void reset_deepest_overlap() {
    if (engine_) engine_->reset_deepest_overlap();
  }
  std::string describe() const { return engine_ ? engine_->describe() : "dem: no particles (an empty column)"; }
  dem::ContactState export_state() const {
    if (engine_) return engine_->export_state();
    dem::ContactState s;
    s.step = steps_;
    return s;
  }
  void import_state(const dem::ContactState& state) {
    engine_ ? engine_->import_state(state) : void(steps_ = state.step);
  }

 private:
  double dt_;
  std::unique_ptr<dem::Engine> engine_;
  std::int64_t steps_ = 0;
  dem::Statistics empty_;
};

class Simulation {
 public:
  Simulation(const Case& c, io::ResultsFolder& out, ParticleStore store,
             std::vector<std::unique_ptr<pipeline::CouplingStage>> stages, int threads, bool terminal,
             const std::optional<dem::ContactState>& settled = std::nullopt)
      : case_(c),
        out_(out),
        mixing_(mixing_settings(c)),
        threads_(threads),
        terminal_(terminal),
        store_(std::move(store)),
        stages_(std::move(stages)),
        schedule_(make_schedule(c, !stages_.empty())),
        stage_time_(stages_.size(), 0.0),
        params_(make_params(c, threads)),
        dem_(params_, store_),
        overlap_limit_(params_.contact.max_overlap),
        diameter_(store_.shape.diameter),
        session_start_(Clock::now()) {
    // A settled bed continues with its contact histories, without re-loading the springs.
    if (settled) dem_.import_state(*settled);
  }

  //! Resumes from a checkpoint: histories, forces, series, snapshot index, wall times, stage states.
  void restore(const Checkpoint& cp) {
    restore_state(cp, out_.path(io::names::checkpoint));
    wall_before_ = cp.timing.value("wall_time_s", 0.0);
    before_ = StageClock::from_json(cp.timing.value("stage_wall_time_s", nlohmann::json::object()));
    io::Series series = out_.series();  // declared columns, no rows
    for (const auto& column : series.assign_rows(cp.series))
      spdlog::info("resume: the checkpoint predates the series column {}; NaN before t = {} s", column,
                   printf_g(cp.time));
    out_.restore(cp.particle_times, cp.fluid_times, std::move(series));
    resumes_ = cp.timing.value("resumes", 0) + 1;
    resumed_ = true;
  }

  //! The simulated state of a checkpoint (file `file`) without the results folder's bookkeeping:
  //! contact histories, the step, every coupling stage's state. Touches no file of the folder.
  void restore_state(const Checkpoint& cp, const std::filesystem::path& file) {
    dem_.import_state(cp.contacts);
    start_step_ = cp.step;
    if (!stages_.empty()) {
      const h5::File f = h5::File::open(file);
      const h5::Group groups = f.open_group("stages");
      for (auto& stage : stages_) stage->load(groups.open_group(stage->name()));
    }
  }

  //! `fluidbed bench coupled`: `warmup` untimed coupling steps, then `steps` timed ones, exactly as
  //! run() steps them (coupling_step) but with no series, snapshot or checkpoint in between.
  StepTimings time_steps(std::int64_t warmup, std::int64_t steps) {
    StepTimings t;
    t.state_time_s = dem_.time();
    for (std::int64_t k = 0; k < warmup; ++k) coupling_step();
    auto parts_now = [&] {
      std::vector<std::vector<std::pair<std::string, double>>> parts;
      for (const auto& stage : stages_) parts.push_back(stage->part_times());
      return parts;
    };
    const StageClock clock0 = stages();
    const auto parts0 = parts_now();
    const std::int64_t rebuilds0 = dem_.rebuilds();
    t.start_time_s = dem_.time();
    const auto t0 = Clock::now();
    for (std::int64_t k = 0; k < steps; ++k) coupling_step();
    t.wall_s = seconds_since(t0);
    const StageClock clock1 = stages();
    const auto parts1 = parts_now();
    t.steps = steps;
    t.warmup_steps = warmup;
    t.dem_steps_per_coupling_step = schedule_.coupling_every;
    t.coupling_step_s = static_cast<double>(schedule_.coupling_every) * schedule_.dt;
    t.particles = store_.size();
    t.threads = threads_;
    t.rebuilds = dem_.rebuilds() - rebuilds0;
    t.stages.push_back({"dem",
                        clock1.dem - clock0.dem,
                        {{"neighbour", clock1.dem_neighbour - clock0.dem_neighbour},
                         {"forces", clock1.dem_forces - clock0.dem_forces},
                         {"integration", clock1.dem_integration - clock0.dem_integration}}});
    for (std::size_t i = 0; i < stages_.size(); ++i) {
      const std::string name = stages_[i]->name();
      StepTimings::Stage s{name, clock1.coupling.at(name) - clock0.coupling.at(name), {}};
      for (std::size_t k = 0; k < parts1[i].size() && k < parts0[i].size(); ++k)
        s.parts.emplace_back(parts1[i][k].first, parts1[i][k].second - parts0[i][k].second);
      t.stages.push_back(std::move(s));
    }
    return t;
  }

  void declare_series() {
    io::Series& s = out_.series();
    s.add_column("kinetic_energy", "J");
    if (stages_.empty())  // DEM-only: the energy monitor's column
      s.add_column("mechanical_energy", "J", 1,
                   "kinetic + gravitational potential energy (-sum m g.x); without gas it never rises above its "
                   "value at t = 0");
    s.add_column("max_speed", "m/s");
    s.add_column("bed_height", "m");
    s.add_column("particles_outside", "1");
    s.add_column("coordination_number", "1");
    s.add_column("max_overlap_over_d", "1", 1,
                 "deepest contact (pair or wall) of the last DEM step over the particle diameter");
    s.add_column("side_wall_force", "N", 3, "force of the four side walls on the particles at the sample");
    s.add_column("floor_force", "N", 3, "force of the floor z = 0 on the particles at the sample");
    if (params_.closed_top) {  // the lid's columns exist only with a closed top (open: the earlier layout)
      s.add_column("lid_contacts", "1", 1, "touching lid contacts at the sample (rods: per cap)");
      s.add_column("lid_force", "N", 1, "upward force of the particles on the lid at the sample");
      s.add_column("lid_contact_starts", "1", 1, "lid contacts that began since t = 0 (every DEM step counted)");
      s.add_column("lid_impulse", "N s", 1, "time integral of the upward force on the lid since t = 0");
    }
    s.add_column("mixing_entropy", "1", 1, mixing_.enabled ? "" : "mixing analysis off (/analysis/mixing is null)");
    if (mixing_.enabled) s.add_column("lacey_index", "1", 1, "NaN where undefined (one colour present)");
    const bool fluid = out_.header().fluid.has_value();
    if (!fluid) s.add_column("pressure_drop", "Pa", 1, "no fluid in this case");
    if (store_.shape.is_rod()) {
      s.add_column("mean_abs_cos_vertical", "1");
      s.add_column("vertical_order", "1");
    }
    for (const auto& stage : stages_) stage->declare_series(s);
    if (fluid && !s.has_column("pressure_drop"))
      throw RunError("pipeline: the stage with the fluid grid must declare the series column pressure_drop");
    std::vector<std::string> timed{"dem", "analysis", "output", "checkpoint"};
    for (const auto& stage : stages_) timed.push_back(stage->name());
    for (const auto& name : timed)
      s.add_column("wall_time_" + name, "s", 1, "cumulative wall time of the stage; differs between runs");
  }

  void log_pipeline() const {
    if (stages_.empty()) {
      spdlog::info("pipeline: DEM-only case (no fluid step, no coupling stages); {} threads", threads_);
    } else {
      spdlog::info("pipeline: coupled case, one coupling step every {} DEM steps ({} s); {} threads",
                   schedule_.coupling_every, printf_g(schedule_.coupling_every * schedule_.dt), threads_);
      for (const auto& stage : stages_) spdlog::info("pipeline: every coupling step: {}", stage->describe());
    }
    spdlog::info("pipeline: every DEM step: {}", dem_.describe());
    std::string series = "kinetic energy, bed height, coordination number";
    if (mixing_.enabled)
      series += ", mixing entropy and Lacey index on " + std::to_string(mixing_.grid.cells[0]) + " x " +
                std::to_string(mixing_.grid.cells[1]) + " x " + std::to_string(mixing_.grid.cells[2]) +
                " cells (t95 threshold " + printf_g(mixing_.threshold) + ")";
    else
      series += "; mixing analysis off";
    if (store_.shape.is_rod()) series += ", axis orientation";
    spdlog::info("pipeline: every {} s: series ({})", printf_g(schedule_.series_every * schedule_.dt), series);
    spdlog::info("pipeline: every {} s: particle snapshot; every {} s: checkpoint; until {} s = {} DEM steps",
                 printf_g(schedule_.snapshot_every * schedule_.dt), printf_g(schedule_.checkpoint_every * schedule_.dt),
                 printf_g(schedule_.end_step * schedule_.dt), schedule_.end_step);
  }

  //! Runs from the current step to the end. On RunError writes the summary as "failed" and rethrows.
  //! SIGTERM, SIGINT and SIGUSR1 (run/stop_signals.hpp, installed for the time loop) stop it at the
  //! next consistent step (see consistent()): a checkpoint, summary.json with status "stopped".
  nlohmann::json run() {
    const StopSignals signals;
    try {
      std::int64_t step = start_step_;
      if (!resumed_) {
        for (auto& stage : stages_) stage->initialise(store_, dem_.time());
        sample();
        snapshot();
        publish("running");
        checkpoint();
      } else {
        publish("running");
        last_checkpoint_step_ = step;  // the checkpoint it resumed from
      }
      Progress progress(step * schedule_.dt, schedule_.end_step * schedule_.dt, terminal_);
      const std::int64_t sub = schedule_.coupling_every;
      const std::int64_t chunk = std::max<std::int64_t>(1, 100 / sub) * sub;  // DEM steps between progress checks
      const bool wall_checkpoints = schedule_.checkpoint_wall_interval > 0.0;
      auto wall_due = [&] {
        return wall_checkpoints && seconds_since(last_checkpoint_wall_) >= schedule_.checkpoint_wall_interval;
      };
      std::optional<Clock::time_point> stop_noticed;
      while (step < schedule_.end_step) {
        // A step boundary (the end of a coupling step): a stop or a wall-time checkpoint waits for
        // one at which the checkpoint leaves the run bit-identical.
        if (const int sig = stop_signal(); sig != 0) {
          if (!stop_noticed) {
            stop_noticed = Clock::now();
            progress.finish();
            spdlog::warn(
                "received {} at t = {} s (step {}): stopping at the next step where a checkpoint keeps the run "
                "bit-identical",
                stop_signal_name(sig), printf_g(dem_.time()), step);
          }
          const bool late = seconds_since(*stop_noticed) >= stop_grace_s;
          if (consistent(step) || late) {
            if (!consistent(step))
              spdlog::warn(
                  "no step with a fresh neighbour list within {} s of wall time: checkpointing at t = {} s anyway; "
                  "the resumed run will differ from an uninterrupted one in the last bits",
                  printf_g(stop_grace_s), printf_g(dem_.time()));
            return stop(sig);
          }
        }
        if (wall_due() && consistent(step) && last_checkpoint_step_ != step) {
          checkpoint();
          spdlog::info("checkpoint by wall time (every {} s of wall time) at t = {} s (step {})",
                       printf_g(schedule_.checkpoint_wall_interval), printf_g(dem_.time()), step);
        }
        // While a stop or a wall-time checkpoint waits, one coupling step at a time.
        const bool waiting = stop_signal() != 0 || wall_due();
        // Every event falls on a multiple of `sub`, so [step, next) is whole coupling steps.
        const std::int64_t next = std::min(
            {next_multiple(step, schedule_.series_every), next_multiple(step, schedule_.snapshot_every),
             next_multiple(step, schedule_.checkpoint_every), schedule_.end_step, step + (waiting ? sub : chunk)});
        if (stages_.empty()) {
          const auto t0 = Clock::now();
          step_dem(next - step);
          stage_.dem += seconds_since(t0);
        } else {
          for (std::int64_t k = step; k < next; k += sub) coupling_step();
        }
        step = next;
        const bool end = step == schedule_.end_step;
        if (end || step % schedule_.series_every == 0) sample();
        if (end || step % schedule_.snapshot_every == 0) {
          snapshot();
          publish("running");
        }
        // A checkpoint at the end too, from which `--resume --set /time/end=T` runs on.
        if (end || step % schedule_.checkpoint_every == 0) checkpoint();
        progress.update(dem_.time(), end);
      }
      progress.finish();
      return publish("finished");
    } catch (const RunError& e) {
      spdlog::error("run failed at t = {} s: {}", printf_g(dem_.time()), e.what());
      try {
        publish("failed", e.what());
      } catch (const std::exception& again) {
        spdlog::error("could not write the results of the failed run: {}", again.what());
      }
      throw;
    }
  }

 private:
  static dem::Parameters make_params(const Case& c, int threads) {
    dem::Parameters p = dem::Parameters::from_case(c);
    p.threads = threads;
    return p;
  }

  static std::int64_t next_multiple(std::int64_t step, std::int64_t every) { return (step / every + 1) * every; }

  //! One coupling step: the DEM sub-cycle, then every coupling stage, each timed (stage_wall_time_s).
  void coupling_step() {
    const auto t0 = Clock::now();
    step_dem(schedule_.coupling_every);
    stage_.dem += seconds_since(t0);
    for (std::size_t i = 0; i < stages_.size(); ++i) {
      const auto t1 = Clock::now();
      stages_[i]->step(store_, dem_.time());
      stage_time_[i] += seconds_since(t1);
    }
  }

  //! `count` DEM steps, the last one on its own, to see whether it rebuilt the neighbour list; the
  //! overlap monitor sees every step, and the series the deepest contact of the last one.
  void step_dem(std::int64_t count) {
    dem_.step(count - 1);
    watch_overlap();
    dem_.reset_deepest_overlap();
    const std::int64_t before = dem_.rebuilds();
    dem_.step(1);
    rebuilt_last_step_ = dem_.rebuilds() != before;
    watch_overlap();
  }

  //! The overlap monitor (docs/stability.md): the deepest contact of the session, and a run error
  //! naming the cause before the contacts let particles pass through each other (the CFL or NaN
  //! guards would only see the symptom, later).
  void watch_overlap() {
    const dem::Statistics& st = dem_.statistics();
    const double ratio = st.deepest_overlap / diameter_;
    if (st.deepest_overlap_id >= 0 && ratio > deepest_.ratio)
      deepest_ = {ratio, st.deepest_overlap_id, static_cast<double>(st.deepest_overlap_step) * schedule_.dt};
    if (!(ratio > overlap_limit_)) return;
    const double t = static_cast<double>(st.deepest_overlap_step) * schedule_.dt;
    std::string remedy = "raise /contact/normal_stiffness (and lower /time/dem_step to keep 10 steps per contact)";
    remedy += stages_.empty() ? " or lower the impact speeds (gravity, initial velocities)"
                              : " or lower /fluid/inlet/u_over_umf";
    throw RunError("largest overlap " + printf_g(100.0 * ratio, 3) + " % of d at t = " + printf_g(t, 6) +
                   " s (particle " + std::to_string(st.deepest_overlap_id) +
                   "): contacts too soft for these impacts; " + remedy +
                   "; the limit is /contact/max_overlap = " + printf_g(overlap_limit_));
  }

  //! Whether a checkpoint at this step boundary keeps the run bit-identical to an uninterrupted
  //! one. A checkpoint rebuilds the neighbour list (the resumed run rebuilds it when it starts, and
  //! the list's cell order decides the order of the force sums), so it may fall only where the
  //! uninterrupted run has that list too: at a scheduled checkpoint, or right after a DEM step that
  //! rebuilt it (a rebuild depends only on the state, so rebuilding again changes nothing); or in
  //! a run without a neighbour list.
  bool consistent(std::int64_t step) const {
    return step == last_checkpoint_step_ || rebuilt_last_step_ || !dem_.rebuild_matters();
  }

  //! Stops on signal `sig` at the current step: the checkpoint (unless one was written here) and
  //! summary.json with status "stopped".
  nlohmann::json stop(int sig) {
    if (last_checkpoint_step_ != dem_.step_count()) checkpoint();
    stopped_by_ = stop_signal_name(sig);
    nlohmann::json s = publish("stopped");
    spdlog::warn("stopped by {} at t = {} s (step {}): checkpoint written; continue with fluidbed run --resume {}",
                 stopped_by_, printf_g(dem_.time()), dem_.step_count(), out_.dir().string());
    return s;
  }

  //! A closed column keeps every particle: one outside it went through a wall (docs/stability.md).
  [[noreturn]] void throw_left_column(double t, std::int64_t outside) const {
    std::size_t i = 0;
    while (i < store_.size() && !outside_column(store_.position[i])) ++i;
    const Vec3& p = store_.position[std::min(i, store_.size() - 1)];
    throw RunError("t = " + printf_g(t) + " s: " + std::to_string(outside) +
                   " particle(s) left the closed column through a wall (particle " +
                   std::to_string(store_.id[std::min(i, store_.size() - 1)]) + " at (" + printf_g(p.x, 4) + ", " +
                   printf_g(p.y, 4) + ", " + printf_g(p.z, 4) +
                   ") m): a wall contact too soft or too short for the step; lower /time/dem_step or "
                   "/contact/max_overlap, or raise /contact/normal_stiffness");
  }

  bool outside_column(const Vec3& p) const {
    const Vec3 L = params_.domain;
    return p.x < 0.0 || p.x > L.x || p.y < 0.0 || p.y > L.y || p.z < 0.0 || p.z > L.z;
  }

  std::int64_t count_outside() const {
    std::int64_t n = 0;
    for (const auto& p : store_.position) n += outside_column(p) ? 1 : 0;
    return n;
  }

  //! The lid's totals over the whole run and over its last half (from the cumulative series, as
  //! mean_pressure_drop_pa uses the last half): contacts that began per second, the mean upward
  //! force on the lid [N] and its peak; forces also over the bed weight M g.
  nlohmann::json lid_summary() const {
    const dem::Statistics& st = dem_.statistics();
    const double t = dem_.time();
    const double weight = store_.mass * static_cast<double>(store_.size()) * norm(params_.gravity);
    auto per = [](double x, double y) { return y > 0.0 ? nlohmann::json(x / y) : nlohmann::json(nullptr); };
    nlohmann::json j = {{"contacts_final", st.lid_contacts},
                        {"contact_starts", st.lid_contact_starts},
                        {"contact_starts_per_s", per(static_cast<double>(st.lid_contact_starts), t)},
                        {"impulse_n_s", st.lid_impulse},
                        {"mean_force_n", per(st.lid_impulse, t)},
                        {"peak_force_n", st.lid_peak_force},
                        {"peak_force_over_weight", per(st.lid_peak_force, weight)}};
    // the last half: from the first series row at or after t/2 to now
    const io::Series& series = out_.series();
    const std::vector<double>& time = series.time();
    std::size_t k = 0;
    while (k < time.size() && time[k] < 0.5 * t) ++k;
    nlohmann::json starts = nullptr, force = nullptr;
    if (k < time.size() && t > time[k]) {
      const double span = t - time[k];
      starts = (static_cast<double>(st.lid_contact_starts) - series.values("lid_contact_starts")[k]) / span;
      force = (st.lid_impulse - series.values("lid_impulse")[k]) / span;
    }
    j["last_half_from_s"] = k < time.size() ? nlohmann::json(time[k]) : nlohmann::json(nullptr);
    j["contact_starts_per_s_last_half"] = starts;
    j["mean_force_n_last_half"] = force;
    j["mean_force_over_weight_last_half"] = force.is_null() ? force : per(force.get<double>(), weight);
    return j;
  }

  std::vector<Vec3> axes_by_id() const {
    const auto order = order_by_id(store_);
    std::vector<Vec3> axes(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) axes[k] = store_.axis[order[k]];
    return axes;
  }

  void sample() {
    const auto t0 = Clock::now();
    const double t = dem_.time();
    const double ke = dem_.kinetic_energy();
    if (!std::isfinite(ke)) throw RunError("t = " + printf_g(t) + " s: the kinetic energy is not finite");
    io::Series& s = out_.series();
    s.begin(t);
    s.set("kinetic_energy", ke);
    const double energy = stages_.empty() ? ke + potential_energy() : 0.0;
    if (stages_.empty()) s.set("mechanical_energy", energy);
    const double max_speed = dem_.max_speed();
    s.set("max_speed", max_speed);
    s.set("bed_height", analysis::bed_height(store_.position));
    const std::int64_t outside = count_outside();
    s.set("particles_outside", static_cast<double>(outside));

    s.set("coordination_number", dem_.statistics().contacts_per_particle);
    s.set("max_overlap_over_d", dem_.statistics().deepest_overlap / diameter_);
    s.set("side_wall_force", dem_.statistics().side_wall_force);
    s.set("floor_force", dem_.statistics().floor_force);
    if (params_.closed_top) {
      const dem::Statistics& st = dem_.statistics();
      s.set("lid_contacts", static_cast<double>(st.lid_contacts));
      s.set("lid_force", st.lid_force);
      s.set("lid_contact_starts", static_cast<double>(st.lid_contact_starts));
      s.set("lid_impulse", st.lid_impulse);
    }
    if (mixing_.enabled) {
      const auto m = analysis::mixing(store_.position, store_.colour, mixing_.grid);
      s.set("mixing_entropy", m.entropy);
      s.set("lacey_index", m.lacey.value_or(nan));
    } else {
      s.set("mixing_entropy", nan);
    }
    if (!out_.header().fluid) s.set("pressure_drop", nan);
    if (store_.shape.is_rod()) {
      const auto o = analysis::orientation(axes_by_id());
      s.set("mean_abs_cos_vertical", o.mean_abs_cos);
      s.set("vertical_order", o.vertical_order);
    }
    for (const auto& stage : stages_) stage->sample_series(s);
    stage_.analysis += seconds_since(t0);
    const StageClock total = stages();
    s.set("wall_time_dem", total.dem);
    s.set("wall_time_analysis", total.analysis);
    s.set("wall_time_output", total.output);
    s.set("wall_time_checkpoint", total.checkpoint);
    for (const auto& [name, t] : total.coupling) s.set("wall_time_" + name, t);
    s.commit();
    // after the sample: the series shows it
    if (outside > 0 && params_.closed_top) throw_left_column(t, outside);
    watch_speed(t, max_speed);
    if (stages_.empty()) watch_energy(t, energy);
  }

  //! The speed monitor (docs/stability.md): a particle that moves /contact/max_overlap of d in one
  //! DEM step can go from no contact to beyond the overlap limit within a step, before any spring
  //! acts; at the study's settings that is 132 m/s, far above any bubbling bed (a few m/s).
  void watch_speed(double t, double max_speed) const {
    const double limit = overlap_limit_ * diameter_ / params_.dt;
    if (!(max_speed > limit)) return;
    std::size_t fastest = 0;
    for (std::size_t i = 1; i < store_.size(); ++i)
      if (norm2(store_.velocity[i]) > norm2(store_.velocity[fastest])) fastest = i;
    throw RunError("t = " + printf_g(t) + " s: particle " + std::to_string(store_.id[fastest]) + " moves at " +
                   printf_g(max_speed, 3) + " m/s, " + printf_g(100.0 * max_speed * params_.dt / diameter_, 3) +
                   " % of d in one DEM step: faster than the contacts can stop it within /contact/max_overlap = " +
                   printf_g(overlap_limit_) + " (at most " + printf_g(limit, 3) + " m/s); lower /time/dem_step" +
                   (stages_.empty() ? std::string(" or the initial velocities") : " or /fluid/inlet/u_over_umf"));
  }

  //! -sum m g.x [J]: the gravitational potential energy, zero at the origin.
  double potential_energy() const {
    double sum = 0.0;
    for (const auto& x : store_.position) sum += dot(params_.gravity, x);
    return -store_.mass * sum;
  }

  //! The DEM energy monitor (docs/stability.md): without gas, walls at rest and a dissipative contact
  //! law, kinetic + potential + elastic energy only falls, so the first two never rise above their
  //! sum at t = 0 (plus the small elastic energy of the initial overlaps). More than 1 % of
  //! M |g| L_z plus the initial kinetic energy above it is energy the explicit step created.
  void watch_energy(double t, double energy) const {
    const io::Series& series = out_.series();
    const std::vector<double>& e = series.values("mechanical_energy");
    std::size_t first = 0;  // a run resumed from an older build has NaN before its resume
    while (first < e.size() && !std::isfinite(e[first])) ++first;
    if (first >= e.size()) return;
    const double weight = store_.mass * static_cast<double>(store_.size()) * norm(params_.gravity);
    const double scale = weight * params_.domain.z + series.values("kinetic_energy")[first];
    const double rise = energy - e[first];
    if (!(rise > 0.01 * scale)) return;
    throw RunError("t = " + printf_g(t) + " s: the particles' energy (kinetic + potential) is " + printf_g(rise, 3) +
                   " J above its value at t = " + printf_g(series.time()[first]) + " s (" +
                   printf_g(100.0 * rise / scale, 3) +
                   " % of M g L_z plus the kinetic energy then), but without gas the contacts only dissipate "
                   "energy: either the initial state stored it in overlaps (initial overlaps up to " +
                   printf_g(100.0 * series.values("max_overlap_over_d")[first], 2) +
                   " % of d; insert the particles apart) or the explicit DEM step is creating it (lower "
                   "/time/dem_step, now " +
                   printf_g(params_.dt) + " s)");
  }

  void snapshot() {
    const auto t0 = Clock::now();
    out_.write_particle_snapshot(dem_.time(), store_);
    if (out_.header().fluid && case_.flag("/output/fluid_snapshots"))
      for (const auto& stage : stages_)
        if (stage->fluid_grid()) out_.write_fluid_snapshot(dem_.time(), stage->fluid_snapshot());
    stage_.output += seconds_since(t0);
  }

  StageClock stages() const {
    StageClock s = before_;
    s.dem += stage_.dem;
    s.analysis += stage_.analysis;
    s.output += stage_.output;
    s.checkpoint += stage_.checkpoint;
    const auto& dem = dem_.statistics().time;
    s.dem_neighbour += dem.neighbour;
    s.dem_forces += dem.forces;
    s.dem_integration += dem.integration;
    for (std::size_t i = 0; i < stages_.size(); ++i) s.coupling[stages_[i]->name()] += stage_time_[i];
    return s;
  }

  double wall_time() const { return wall_before_ + seconds_since(session_start_); }

  nlohmann::json timing() const {
    return {{"wall_time_s", wall_time()}, {"stage_wall_time_s", stages().to_json()}, {"resumes", resumes_}};
  }

  void checkpoint() {
    const auto t0 = Clock::now();
    dem_.force_rebuild();  // both the uninterrupted and the resumed run rebuild here
    Checkpoint cp;
    cp.step = dem_.step_count();
    cp.time = dem_.time();
    cp.particles = store_;
    cp.contacts = dem_.export_state();
    cp.series = out_.series();
    cp.particle_times = out_.particle_times();
    cp.fluid_times = out_.fluid_times();
    cp.timing = timing();
    write_checkpoint(out_.path(io::names::checkpoint), cp, [&](h5::Group& groups) {
      for (const auto& stage : stages_) {
        h5::Group g = groups.create_group(stage->name());
        stage->save(g);
      }
    });
    stage_.checkpoint += seconds_since(t0);
    last_checkpoint_step_ = cp.step;
    last_checkpoint_wall_ = Clock::now();
    spdlog::debug("checkpoint at t = {} s (step {})", printf_g(cp.time), cp.step);
  }

  nlohmann::json summary(const std::string& status, const std::string& error) const {
    nlohmann::json s;
    const double t = dem_.time();
    s["status"] = status;
    if (!error.empty()) s["error"] = error;
    if (status == "stopped") s["stop_signal"] = stopped_by_;
    s["simulated_time_s"] = t;
    s["end_time_s"] = schedule_.end_step * schedule_.dt;
    s["steps"] = dem_.step_count();
    s["wall_time_s"] = wall_time();
    s["threads"] = threads_;
    s["particle_count"] = store_.size();
    s["total_particle_mass_kg"] = store_.mass * static_cast<double>(store_.size());
    const Vec3 L = params_.domain;
    s["domain_size_m"] = {L.x, L.y, L.z};
    s["mean_pressure_drop_pa"] = nullptr;  // no fluid
    s["bed_height_m"] = analysis::bed_height(store_.position);
    s["particles_outside"] = count_outside();
    s["kinetic_energy_j"] = dem_.kinetic_energy();
    s["contacts_per_particle"] = dem_.statistics().contacts_per_particle;
    if (params_.closed_top) s["lid"] = lid_summary();
    if (mixing_.enabled) {
      const auto m = analysis::mixing(store_.position, store_.colour, mixing_.grid);
      const io::Series& series = out_.series();
      const auto crossing =
          analysis::threshold_crossing(series.time(), series.values("mixing_entropy"), mixing_.threshold);
      auto opt = [](const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); };
      s["mixing_entropy_final"] = m.entropy;
      s["lacey_index_final"] = opt(m.lacey);
      s["random_mixture_entropy"] = m.random_mixture_entropy;
      s["t95_s"] = opt(crossing.first);
      s["t95_last_up_crossing_s"] = opt(crossing.last_up_crossing);
      s["t95_stays_above"] = crossing.stays_above;
      s["mixing_threshold"] = mixing_.threshold;
      s["mixing_grid"] = mixing_.grid.cells;
    } else {
      s["mixing_entropy_final"] = nullptr;
      s["t95_s"] = nullptr;
    }
    if (store_.shape.is_rod()) {
      const auto o = analysis::orientation(axes_by_id());
      s["orientation"] = {
          {"mean_abs_cos_vertical", o.mean_abs_cos}, {"vertical_order", o.vertical_order},
          {"nematic_order", o.nematic_order},        {"director", {o.director.x, o.director.y, o.director.z}},
          {"angle_bin_width_deg", o.bin_width_deg},  {"angle_histogram", o.angle_histogram}};
    }
    s["stage_wall_time_s"] = stages().to_json();
    const double session_wall = seconds_since(session_start_);
    // From the step count: t - start time leaves a round-off residue (1e-15 s) right after a resume.
    const double session_sim = static_cast<double>(dem_.step_count() - start_step_) * schedule_.dt;
    s["simulated_seconds_per_wall_hour"] = session_wall > 0.0 ? 3600.0 * session_sim / session_wall : 0.0;
    s["snapshots"] = out_.particle_times().size();
    s["resumes"] = resumes_;
    s["dem_rebuilds_this_session"] = dem_.statistics().rebuilds;
    s["large_overlaps_this_session"] = dem_.statistics().large_overlaps;
    s["max_overlap_over_d_this_session"] = deepest_.ratio;
    s["max_overlap_this_session_at_s"] = deepest_.id >= 0 ? nlohmann::json(deepest_.time) : nlohmann::json(nullptr);
    s["max_overlap_this_session_particle"] = deepest_.id >= 0 ? nlohmann::json(deepest_.id) : nlohmann::json(nullptr);
    for (const auto& stage : stages_) s.update(stage->summary());
    return s;
  }

  nlohmann::json publish(const std::string& status, const std::string& error = "") {
    const auto t0 = Clock::now();
    out_.publish();
    stage_.output += seconds_since(t0);
    nlohmann::json s = summary(status, error);
    out_.write_json(io::names::summary, s);
    return s;
  }

  const Case& case_;
  io::ResultsFolder& out_;
  MixingSettings mixing_;
  int threads_;
  bool terminal_;
  ParticleStore store_;
  std::vector<std::unique_ptr<pipeline::CouplingStage>>
      stages_;  // made before the engine: they may add hydrodynamic arrays
  Schedule schedule_;
  std::vector<double> stage_time_;  // wall time of each coupling stage, this session
  dem::Parameters params_;
  DemStepper dem_;
  double overlap_limit_;  // /contact/max_overlap, a fraction of the diameter
  double diameter_;       // [m]
  struct {
    double ratio = 0.0;  // the deepest overlap of this session over d
    std::int64_t id = -1;
    double time = 0.0;  // [s]
  } deepest_;
  Clock::time_point session_start_;
  double wall_before_ = 0.0;
  StageClock before_, stage_;
  std::int64_t start_step_ = 0;
  bool resumed_ = false;  // the events at start_step_ were handled before the checkpoint
  int resumes_ = 0;
  std::int64_t last_checkpoint_step_ = -1;
  Clock::time_point last_checkpoint_wall_ = Clock::now();
  bool rebuilt_last_step_ = false;  // the last DEM step rebuilt the neighbour list
  std::string stopped_by_;          // the signal that stopped the run ("SIGTERM", ...)
};

// The merged case as the results folder keeps it: path-valued keys resolved to absolute paths, so
// that `fluidbed run DIR/case.json` reproduces the run from any folder.
nlohmann::json case_for_folder(const Case& c) {
  nlohmann::json j = c.json();
  const std::string file = "/particles/initial/file";
  if (c.has(file))
    j[nlohmann::json::json_pointer(file)] = std::filesystem::absolute(c.path_of(file)).lexically_normal().string();
  return j;
}

io::ResultsHeader make_header(const Case& c, const ParticleStore& store,
                              const std::vector<std::unique_ptr<pipeline::CouplingStage>>& stages) {
  io::ResultsHeader h;
  h.case_json = case_for_folder(c);
  h.shape = store.shape;
  h.density = store.density;
  h.particle_mass = store.mass;
  h.particle_count = store.size();
  h.domain = c.vec3("/domain/size");
  for (const auto& stage : stages)
    if (auto grid = stage->fluid_grid()) {
      if (h.fluid) throw RunError("pipeline: two stages (the second " + stage->name() + ") each have a fluid grid");
      h.fluid = grid;
    }
  return h;
}

nlohmann::json mixing_info(const Case& c) {
  const MixingSettings m = mixing_settings(c);
  if (!m.enabled) return {{"mixing", "off"}};
  return {{"mixing_grid", m.grid.cells},
          {"mixing_threshold", m.threshold},
          {"mixing_box_size", {m.grid.size.x, m.grid.size.y, m.grid.size.z}}};
}

// At the end of a run, one warning per closure that was evaluated outside its fitted range: the
// counts are in summary.json, but a user who reads only the log should not miss that a fit was
// extrapolated (the AR-4 MP runs of the paper's bed are mostly outside the MP fits' range).
void warn_outside_validity(const nlohmann::json& summary) {
  if (!summary.contains("closure_validity")) return;
  for (const auto& [family, m] : summary["closure_validity"].items()) {
    const auto outside = m.value("outside_validity", std::uint64_t{0});
    if (outside == 0) continue;
    const auto evaluated = m.value("evaluated", std::uint64_t{0});
    char pct[32];
    std::snprintf(pct, sizeof pct, "%.1f", 100.0 * m.value("outside_fraction", 0.0));
    spdlog::warn(
        "closure validity: {} {}: {} % of {} evaluations outside its fitted range (summary.json "
        "/closure_validity/{})",
        family, m.value("model", std::string("?")), pct, evaluated, family);
  }
}

// Every particle starts with its centre inside the column's side walls and above the bottom plate
// (and finite): a bed made for a wider column, or a damaged one, would start inside the walls'
// contacts and be thrown out at the first step.
void check_inside_column(const Case& c, const ParticleStore& store) {
  const Vec3 L = c.vec3("/domain/size");
  auto outside = [&](std::size_t i) {
    const Vec3& x = store.position[i];
    return !(x.x >= 0.0 && x.x <= L.x && x.y >= 0.0 && x.y <= L.y && x.z >= 0.0 && std::isfinite(x.z));
  };
  std::size_t count = 0, first = 0;  // the lowest id outside, for a message that does not depend on the order
  for (std::size_t i = 0; i < store.size(); ++i)
    if (outside(i) && (count++ == 0 || store.id[i] < store.id[first])) first = i;
  if (count == 0) return;
  const Vec3& x = store.position[first];
  throw InputError(c.where("/domain/size") + ": the column is [0, " + printf_g(L.x) + "] x [0, " + printf_g(L.y) +
                   "] m above z = 0, but particle " + std::to_string(store.id[first]) + " starts at (" + printf_g(x.x) +
                   ", " + printf_g(x.y) + ", " + printf_g(x.z) + ") m (" + std::to_string(count) + " of " +
                   std::to_string(store.size()) +
                   " particles outside); the initial particles were made for another column: make the bed again "
                   "(/particles/initial/generate) or fix /domain/size");
}

// With a closed top (/domain/top "wall") every particle starts below the lid: one reaching above
// z = Lz would start inside the lid's contact.
void check_below_lid(const Case& c, const ParticleStore& store) {
  if (!dem::Parameters::from_case(c).closed_top) return;
  const double Lz = c.vec3("/domain/size").z, R = store.shape.radius(), a = store.shape.half_segment();
  auto top_of = [&](std::size_t i) {
    return store.position[i].z + R + (store.shape.is_rod() ? a * std::fabs(store.axis[i].z) : 0.0);
  };
  std::size_t above = 0, first = 0;  // the lowest id above, for a message that does not depend on the order
  for (std::size_t i = 0; i < store.size(); ++i)
    if (top_of(i) > Lz && (above++ == 0 || store.id[i] < store.id[first])) first = i;
  if (above == 0) return;
  throw InputError(c.where("/domain/top") + ": \"wall\" closes the column at z = Lz = " + printf_g(Lz) +
                   " m, but particle " + std::to_string(store.id[first]) + " reaches z = " + printf_g(top_of(first)) +
                   " m (centre " + printf_g(store.position[first].z) + " m; " + std::to_string(above) + " of " +
                   std::to_string(store.size()) +
                   " particles reach above it); start every particle below the lid, or set /domain/top to \"open\"");
}

// The memory a run needs, estimated from what it allocates per particle and per cell: a run of
// the paper's 32,500 spheres on 7,000 cells peaks at about 80 MB resident (2.5 KiB per particle
// with neighbour lists, histories, snapshot buffers and closure arrays); rods keep more
// neighbours. With margin: 3.5 KiB per sphere, 6 KiB per rod, 1 KiB per cell, 64 MiB besides. A
// case that cannot fit in the machine's memory is refused before anything is allocated; one
// that exceeds what is free now gets a warning.
void check_memory(const Case& c) {
  const double count = static_cast<double>(c.integer("/particles/count"));
  const bool rods = c.string("/particles/shape") == "spherocylinder";
  double cells = 0.0;
  if (c.has("/fluid")) {
    const auto& n = c.at("/fluid/cells");
    cells = n.at(0).get<double>() * n.at(1).get<double>() * n.at(2).get<double>();
  }
  const double kib = 1024.0, gib = kib * kib * kib;
  const double particle_bytes = count * (rods ? 6.0 : 3.5) * kib, cell_bytes = cells * 1.0 * kib;
  const double need = 64.0 * kib * kib + particle_bytes + cell_bytes;
  double total = 0.0, available = 0.0;
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    double value = 0.0;
    std::string unit;
    meminfo >> value >> unit;
    if (key == "MemTotal:") total = value * kib;
    if (key == "MemAvailable:") available = value * kib;
  }
  if (total <= 0.0) return;  // no /proc/meminfo: nothing to compare with
  const std::string what = particle_bytes >= cell_bytes ? c.where("/particles/count") : c.where("/fluid/cells");
  if (need > total)
    throw InputError(what + ": the run needs about " + printf_g(need / gib, 3) + " GiB (" + printf_g(count, 6) +
                     " particles, " + printf_g(cells, 6) + " fluid cells), more than this machine's " +
                     printf_g(total / gib, 3) + " GiB of memory; lower /particles/count or /fluid/cells");
  if (available > 0.0 && need > available)
    spdlog::warn("the run needs about {} GiB of memory and {} GiB are free now: it may swap or be killed",
                 printf_g(need / gib, 3), printf_g(available / gib, 3));
}

bool stderr_is_terminal(std::optional<bool> requested) { return requested.value_or(::isatty(2) == 1); }

// The checkpoint's hydrodynamic terms win over what a stage set up when it was made (they drive
// the next DEM sub-cycle and are part of the state).
void take_hydrodynamics(const Checkpoint& cp, ParticleStore& particles) {
  if (!cp.particles.has_hydrodynamics()) return;
  particles.drag_beta = cp.particles.drag_beta;
  particles.fluid_velocity = cp.particles.fluid_velocity;
  particles.hydro_force = cp.particles.hydro_force;
  particles.hydro_torque = cp.particles.hydro_torque;
}

// A checkpoint restored for another case (bench coupled) must hold that case's particles.
void check_checkpoint_matches(const Case& c, const ParticleStore& s, const std::filesystem::path& file) {
  const ParticleBlock block = read_particle_block(c);
  auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-12 * std::max(std::fabs(a), std::fabs(b)); };
  if (s.size() == block.count && s.shape.kind == block.shape.kind && same(s.shape.diameter, block.shape.diameter) &&
      same(s.shape.length, block.shape.length) && same(s.density, block.density))
    return;
  throw InputError(file.string() + ": holds " + std::to_string(s.size()) + " particles of " + s.shape.describe() +
                   " at " + printf_g(s.density) + " kg/m^3, but " + c.where("/particles") + " has " +
                   std::to_string(block.count) + " of " + block.shape.describe() + " at " + printf_g(block.density) +
                   " kg/m^3; the checkpoint belongs to another case");
}

// Logs into the folder's run.log for the lifetime of the object.
struct RunLog {
  explicit RunLog(const std::filesystem::path& file) { log::add_file(file.string()); }
  ~RunLog() { log::remove_file(); }
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;
};

}  // namespace

std::filesystem::path default_results_dir(const std::filesystem::path& case_file) {
  return std::filesystem::path("runs") / case_file.stem();
}

RunResult run_case(const RunOptions& options) {
  // Everything that can be checked is checked before the first file is written; the models are
  // checked against the plugin registry (names, parameters, the shape they accept).
  const Case c = load_case(options.case_file, options.overrides, &plugin_registry(), options.overlays);
  const pipeline::StageFactory make_stages = options.stages ? options.stages : coupling::stage_factory();
  make_schedule(c, false);
  check_memory(c);
  const int threads = choose_threads(options.threads);
  const std::filesystem::path dir = options.out.value_or(default_results_dir(options.case_file));
  io::ResultsFolder::prepare_new(dir);

  RunLog run_log(dir / io::names::log);
  spdlog::info("fluidbed run {} -> {}", options.case_file.string(), dir.string());
  omp_set_num_threads(threads);
  InitialBed bed = initial_bed(c, threads);
  check_inside_column(c, bed.particles);
  check_below_lid(c, bed.particles);
  std::vector<std::unique_ptr<pipeline::CouplingStage>> stages = make_stages(c, bed.particles);
  if (stages.empty()) check_dem_only(c);

  io::ResultsFolder out(dir, make_header(c, bed.particles, stages));
  out.set_analysis_info(mixing_info(c));
  out.write_json(io::names::case_json, case_for_folder(c));
  io::ManifestInput mi;
  mi.case_file = options.case_file;
  mi.command_line = options.command_line;
  mi.overlays = options.overlays;
  mi.overrides = options.overrides;
  mi.threads = threads;
  mi.seed = c.integer("/seed");
  mi.bed = bed.provenance;
  out.write_json(io::names::manifest, io::make_manifest(mi));

  Simulation sim(c, out, std::move(bed.particles), std::move(stages), threads,
                 stderr_is_terminal(options.progress_on_terminal), bed.contacts);
  sim.declare_series();
  sim.log_pipeline();
  RunResult result{dir, sim.run()};
  if (result.stopped()) return result;
  spdlog::info("finished: {} s simulated in {} s wall; results in {}",
               printf_g(result.summary["simulated_time_s"].get<double>()),
               printf_g(result.summary["wall_time_s"].get<double>()), dir.string());
  warn_outside_validity(result.summary);
  return result;
}

RunResult resume_run(const std::filesystem::path& dir, std::optional<int> threads_requested,
                     const std::vector<std::string>& command_line, std::optional<bool> progress_on_terminal,
                     const pipeline::StageFactory& stage_factory, std::optional<double> new_end) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw InputError(dir.string() + ": no such results folder");
  const nlohmann::json previous = io::read_summary(dir);
  if (!new_end && previous.is_object() && previous.value("status", "") == "finished")
    throw InputError(dir.string() + ": the run is finished; nothing to resume (to run it on: --resume " + dir.string() +
                     " --set /time/end=T, T later than its end)");
  if (!std::filesystem::exists(dir / io::names::checkpoint, ec))
    throw InputError(dir.string() + ": no " + io::names::checkpoint +
                     " (the run stopped before its first checkpoint); start it again");
  // The merged case was validated when the run started; it is taken as it is (its bed file, which
  // the checkpoint makes unnecessary, need not exist any more).
  nlohmann::json merged;
  try {
    merged = nlohmann::json::parse(read_text_file(dir / io::names::case_json));
  } catch (const nlohmann::json::exception& e) {
    throw InputError((dir / io::names::case_json).string() + ": not valid JSON: " + e.what());
  }
  std::optional<double> old_end;
  if (new_end) {
    const nlohmann::json* end = merged.contains("time") ? &merged["time"] : nullptr;
    if (!end || !end->contains("end") || !(*end)["end"].is_number())
      throw InputError((dir / io::names::case_json).string() + ": /time/end: missing; cannot run the case on");
    old_end = (*end)["end"].get<double>();
    if (!std::isfinite(*new_end) || !(*new_end > *old_end))
      throw InputError("fluidbed run --resume " + dir.string() + " --set /time/end=" + printf_g(*new_end) +
                       ": must be later than the run's end, " + printf_g(*old_end) + " s");
    merged["time"]["end"] = *new_end;
  }
  if (const auto filled = add_defaults_of_new_keys(merged); !filled.empty())
    spdlog::info("resume: the run's case.json predates {}; taking the default{}", join(filled, ", "),
                 filled.size() > 1 ? "s" : "");
  const Case c(merged, dir / io::names::case_json, {}, {dir / io::names::case_json});
  const pipeline::StageFactory make_stages = stage_factory ? stage_factory : coupling::stage_factory();
  nlohmann::json manifest;
  try {
    manifest = nlohmann::json::parse(read_text_file(dir / io::names::manifest));
  } catch (const nlohmann::json::exception& e) {
    throw InputError((dir / io::names::manifest).string() + ": not valid JSON: " + e.what());
  }
  const int recorded = manifest.value("threads", 0);
  const int threads = choose_threads(threads_requested ? threads_requested
                                                       : (recorded > 0 ? std::optional<int>(recorded) : std::nullopt));

  RunLog run_log(dir / io::names::log);
  Checkpoint cp = read_checkpoint(dir / io::names::checkpoint);
  spdlog::info("fluidbed run --resume {}: continuing from t = {} s (step {})", dir.string(), printf_g(cp.time),
               cp.step);
  if (recorded > 0 && threads != recorded)
    spdlog::warn(
        "resuming on {} threads, the run started on {}: results will not be bit-identical to an "
        "uninterrupted run",
        threads, recorded);
  omp_set_num_threads(threads);

  std::vector<std::unique_ptr<pipeline::CouplingStage>> stages;
  ParticleStore particles = cp.particles;
  stages = make_stages(c, particles);
  if (stages.empty()) check_dem_only(c);
  take_hydrodynamics(cp, particles);
  io::ResultsFolder out(dir, make_header(c, particles, stages));
  out.set_analysis_info(mixing_info(c));
  nlohmann::json resume_entry = {{"time", io::utc_timestamp()},
                                 {"from_step", cp.step},
                                 {"from_time_s", cp.time},
                                 {"threads", threads},
                                 {"command_line", command_line}};
  // The simulation first: whatever refuses the resume (a key, a series column) refuses it before
  // case.json and manifest.json record a new end or a resume that did not happen.
  Simulation sim(c, out, std::move(particles), std::move(stages), threads, stderr_is_terminal(progress_on_terminal));
  sim.declare_series();
  sim.restore(cp);
  if (new_end) {
    out.write_json(io::names::case_json, merged);
    resume_entry["end_s"] = {{"from", *old_end}, {"to", *new_end}};
    spdlog::info("running on from the end {} s to {} s", printf_g(*old_end), printf_g(*new_end));
  }
  manifest["resumes"].push_back(resume_entry);
  out.write_json(io::names::manifest, manifest);
  sim.log_pipeline();
  RunResult result{dir, sim.run()};
  if (result.stopped()) return result;
  spdlog::info("finished: {} s simulated; results in {}", printf_g(result.summary["simulated_time_s"].get<double>()),
               dir.string());
  warn_outside_validity(result.summary);
  return result;
}

StepTimings time_coupling_steps(const Case& c, const std::filesystem::path& checkpoint,
                                std::optional<int> threads_requested, std::int64_t warmup, std::int64_t steps,
                                const pipeline::StageFactory& stage_factory) {
  if (warmup < 0 || steps < 1)
    throw InputError("time_coupling_steps: needs warmup >= 0 and steps >= 1, got " + std::to_string(warmup) + " and " +
                     std::to_string(steps));
  const pipeline::StageFactory make_stages = stage_factory ? stage_factory : coupling::stage_factory();
  make_schedule(c, false);
  const int threads = choose_threads(threads_requested);
  omp_set_num_threads(threads);
  const Checkpoint cp = read_checkpoint(checkpoint);
  check_checkpoint_matches(c, cp.particles, checkpoint);
  ParticleStore particles = cp.particles;
  std::vector<std::unique_ptr<pipeline::CouplingStage>> stages = make_stages(c, particles);
  if (stages.empty())
    throw InputError(c.where("/fluid") + ": the case has no fluid (DEM-only), so no coupling step to time");
  take_hydrodynamics(cp, particles);
  // The Simulation keeps its outputs in a results folder; this one is never written (the
  // constructor touches no file, and time_steps() neither samples, publishes nor checkpoints).
  io::ResultsFolder out(checkpoint.parent_path(), make_header(c, particles, stages));
  Simulation sim(c, out, std::move(particles), std::move(stages), threads, false);
  try {
    sim.restore_state(cp, checkpoint);
  } catch (const InputError& e) {  // a stage's state of another case: say which file
    std::vector<std::string> lines;
    for (const auto& line : e.lines()) lines.push_back(checkpoint.string() + ": " + line);
    throw InputError(lines);
  }
  return sim.time_steps(warmup, steps);
}

}  // namespace fluidbed::run
