#include "coupling/stages.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>

#include "common/errors.hpp"
#include "common/log.hpp"
#include "common/text.hpp"
#include "coupling/averaging.hpp"
#include "coupling/coupling_parts.hpp"
#include "io/hdf5.hpp"

namespace fluidbed::coupling {
namespace {

std::string cells_text(const fluid::Grid& grid) {
  return std::to_string(grid.nx()) + " x " + std::to_string(grid.ny()) + " x " + std::to_string(grid.nz());
}

nlohmann::json vec_json(const Vec3& v) { return {v.x, v.y, v.z}; }

//! G_z p' on the inlet face of the bottom cell (i, j, 0) [Pa/m]. The inlet faces carry a prescribed flux and
//! no momentum equation, so the bottom half of each bottom cell, [0, dz/2], belongs to no momentum
//! control volume of the gas: the drag of the particles there is balanced by the pressure on the
//! inlet plane. The steady momentum balance of that half cell, Eq. 7 without the gas inertia and
//! the viscous stress (below 0.1 Pa over the half cell after the ramp at the study's rates),
//!   -eps_0 G_in = K_0 w_in - S_0,z - f_0,z,
//! gives the gradient there.
double inlet_gradient(const CouplingParts& p, int i, int j) {
  const fluid::Grid& g = p.solver.grid();
  const fluid::Exchange& ex = p.exchange;
  const std::size_t c = g.cell(i, j, 0);
  const double w_in = p.solver.w()[g.zface(i, j, 0)];
  const double f = ex.f_explicit.empty() ? 0.0 : ex.f_explicit[c].z;
  return -(ex.K[c] * w_in - ex.S[c].z - f) / ex.eps[c];
}

//! Cell-centred G p' [Pa/m]: per axis the mean of the cell's two faces, with 0 on the side walls
//! (no momentum equation there), inlet_gradient on the inlet faces and the outlet faces' own.
//! Summed with the deposition weights, sum_p V_p sum_c w_pc G_c = sum_c V (1 - eps_c) G_c equals
//! sum_f V (1 - eps_f) G_f over the gas momentum control volumes (eps_f the mean of the two
//! cells, as in the gas) plus the inlet half cells: the particles get exactly the share of the
//! pressure drop that the gas momentum leaves them (unclipped cells).
void cell_pressure_gradient(const CouplingParts& p, std::vector<Vec3>& out) {
  const fluid::Grid& g = p.solver.grid();
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const auto& gx = p.solver.pressure_gradient(0);
  const auto& gy = p.solver.pressure_gradient(1);
  const auto& gz = p.solver.pressure_gradient(2);
  out.resize(g.cells());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const double x_lo = i == 0 ? 0.0 : gx[g.xface(i, j, k)], x_hi = i + 1 == nx ? 0.0 : gx[g.xface(i + 1, j, k)];
        const double y_lo = j == 0 ? 0.0 : gy[g.yface(i, j, k)], y_hi = j + 1 == ny ? 0.0 : gy[g.yface(i, j + 1, k)];
        const double z_lo = k == 0 ? inlet_gradient(p, i, j) : gz[g.zface(i, j, k)];
        out[g.cell(i, j, k)] = {0.5 * (x_lo + x_hi), 0.5 * (y_lo + y_hi), 0.5 * (z_lo + gz[g.zface(i, j, k + 1)])};
      }
}

// ------------------------------------------------------------------------------------ deposition

class DepositionStage : public pipeline::CouplingStage {
 public:
  explicit DepositionStage(std::shared_ptr<CouplingParts> p) : p_(std::move(p)) {}
  std::string name() const override { return "deposition"; }
  std::string describe() const override {
    const auto& cfg = p_->deposition.config();
    std::string what = "eps";
    if (p_->closures.has_drag()) what += ", K and S from beta";
    if (p_->has_lift()) what += ", lift";
    if (deposit_flux()) what += ", solids flux";
    std::string scheme = to_string(cfg.scheme);
    if (cfg.scheme == VoidFractionScheme::satellite) scheme += " (" + std::to_string(cfg.satellites) + " slices)";
    return "deposition: " + what + " with one set of " + scheme + " weights on " + cells_text(p_->solver.grid()) +
           " cells, eps clipped at " + printf_g(cfg.eps_min);
  }

  void initialise(ParticleStore& particles, double) override { deposit(particles); }
  void step(ParticleStore& particles, double) override { deposit(particles); }

  void declare_series(io::Series& s) const override {
    s.add_column("clipped_volume", "m^3", 1, "particle volume removed by clipping eps at the minimum, last deposit");
    s.add_column("min_raw_fluid_fraction", "1", 1, "smallest cell eps before clipping, last deposit");
  }
  void sample_series(io::Series& s) const override {
    s.set("clipped_volume", stats_.clipped_volume);
    s.set("min_raw_fluid_fraction", stats_.min_raw_fluid_fraction);
  }
  void save(h5::Group& g) const override {
    g.set_attribute("clipped_volume_total", clipped_volume_total_);
    g.set_attribute("deposits", static_cast<std::int64_t>(deposits_));
  }
  void load(const h5::Group& g) override {
    clipped_volume_total_ = g.double_attribute("clipped_volume_total");
    deposits_ = g.int_attribute("deposits");
  }
  nlohmann::json summary() const override {
    const double solid = p_->particle_volume * static_cast<double>(p_->particle_count);
    const double mean_fraction =
        deposits_ > 0 && solid > 0.0 ? clipped_volume_total_ / static_cast<double>(deposits_) / solid : 0.0;
    return {{"clipped_volume_total_m3", clipped_volume_total_},
            {"clipped_volume_mean_fraction", mean_fraction},
            {"min_raw_fluid_fraction_last", stats_.min_raw_fluid_fraction}};
  }

 private:
  bool deposit_flux() const {
    return p_->fluid_config.eps_time_derivative == fluid::EpsTimeDerivative::solids_continuity;
  }
  void deposit(const ParticleStore& s) {
    CouplingParts& p = *p_;
    const std::size_t n = s.size();
    // The particles' side of the drag leak: what they were given during the sub-cycle.
    p.handoff.particle_drag_sum =
        ordered_sum<Vec3>(n, [&](std::size_t i) { return s.drag_beta[i] * s.fluid_velocity[i]; });
    Deposition::Request request;
    request.solids_flux = deposit_flux();
    if (p.has_lift()) {
      // The lift the particles felt, in the order the DEM left them in.
      const std::span<const Vec3> lift_by_rank = p.handoff.lift_by_rank;
      lift_.resize(n);
#pragma omp parallel for schedule(static)
      for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i)
        lift_[i] = lift_by_rank[p.ranks.rank(s.id[i])];
      request.lift = lift_;
    }
    stats_ = p.deposition.deposit(s, p.exchange, request);
    clipped_volume_total_ += stats_.clipped_volume;
    ++deposits_;
    p.solver.set_exchange(p.exchange);
  }
  std::shared_ptr<CouplingParts> p_;
  std::vector<Vec3> lift_;  //!< the closures' lift by rank, gathered into the current store order
  DepositionStats stats_;   //!< of the last deposit
  // accumulated over the run (checkpointed)
  double clipped_volume_total_ = 0.0;  //!< [m^3]
  std::int64_t deposits_ = 0;
};

// ------------------------------------------------------------------------------------ fluid

class FluidStage : public pipeline::CouplingStage {
 public:
  FluidStage(std::shared_ptr<CouplingParts> p, const std::optional<AveragingConfig>& averaging) : p_(std::move(p)) {
    p_->handoff.pressure_drop = &pressure_drop_;
    if (averaging) averages_.emplace(*averaging, p_->solver.grid(), p_->cfd_step, p_->particle_volume);
  }
  std::string name() const override { return "fluid"; }
  std::string describe() const override {
    const auto& c = p_->fluid_config;
    return "fluid: volume-averaged Navier-Stokes (model A) on " + cells_text(p_->solver.grid()) + " cells, dt " +
           printf_g(p_->cfd_step) + " s, " + fluid::to_string(c.convection) + " convection, " +
           fluid::to_string(c.walls) + " walls, implicit drag, projection with PCG (tolerance " +
           printf_g(c.pressure_tolerance) + "), eps time derivative: " + fluid::to_string(c.eps_time_derivative) +
           "; inlet " + printf_g(c.inlet_superficial_velocity()) + " m/s superficial (" + c.describe_inlet() + ")" +
           (averages_ ? "; " + averages_->describe() : std::string());
  }

  void step(ParticleStore& particles, double t) override {
    CouplingParts& p = *p_;
    p.solver.step(p.cfd_step, t - p.cfd_step);
    const fluid::StepDiagnostics& d = p.solver.diagnostics();
    ++fluid_steps_;
    pcg_iterations_sum_ += d.pcg_iterations;
    pcg_iterations_max_ = std::max<std::int64_t>(pcg_iterations_max_, d.pcg_iterations);
    max_abs_mass_balance_ = std::max(max_abs_mass_balance_, std::abs(d.mass_balance_error));
    max_cfl_ = std::max(max_cfl_, d.max_cfl);
    inlet_pressure_ = plenum_pressure();
    if (d.time > 0.5 * p.end_time) pressure_drop_.add(d.time, inlet_pressure_);  // docs/design.md §5: the last half
    // The gas side of the drag leak of the implicit exchange (docs/numerics.md §1.3): the particles saw
    // beta_p u_f(x_p)^n, the gas K_c u_c^{n+1} with the same weights (the v_p parts cancel exactly).
    const std::vector<Vec3> u = p.solver.cell_velocity();
    const double V = p.solver.grid().cell_volume();
    Vec3 gas;
    for (std::size_t c = 0; c < u.size(); ++c) gas += (V * p.exchange.K[c]) * u[c];
    p.handoff.gas_drag_sum = gas;
    // The particles have not moved since the sub-cycle ended at t: the state of the snapshots at t.
    if (averages_ && averages_->due(t)) averages_->sample(t, p.solver.fluid_fraction(), u, particles, p.ranks);
  }

  //! Mean p' on the inlet plane z = 0 [Pa]: p'_0 - (dz/2) G_in per column of cells
  //! (inlet_gradient). A linear extrapolation of the bottom two rows misses the difference of the
  //! bottom row (the floor packs looser) and under-reads the bed weight by a few percent.
  double inlet_plane_pressure() const {
    const CouplingParts& p = *p_;
    const fluid::Grid& g = p.solver.grid();
    double sum = 0.0;
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i)
        sum += p.solver.pressure()[g.cell(i, j, 0)] - 0.5 * g.dz() * inlet_gradient(p, i, j);
    return sum / (static_cast<double>(g.nx()) * g.ny());
  }
  //! Mean p' in the plenum below the inlet [Pa], where the gas moves at the superficial velocity
  //! U as it does at the outlet, so that the drop to the outlet compares with M g / A: the inlet
  //! injects the gas at w_in = U / eps_0 into the bottom cells, and the momentum it gains there,
  //! rho U (w_in - U) per area (1-D momentum balance of the acceleration, no drag), is paid by the
  //! pressure below the plane: p_plenum = p_in + rho U (w_in - U). The outlet gives it back as the
  //! gas slows to U above the bed. Without it the drop reads low by rho U (U/eps_0 - U), 9 Pa
  //! (2.4 % of the weight) in a bed at 3 m/s with eps_0 = 0.57.
  double plenum_pressure() const {
    const CouplingParts& p = *p_;
    const fluid::Grid& g = p.solver.grid();
    const double U = p.solver.diagnostics().inlet_velocity, rho = p.fluid_config.density;
    double sum = 0.0;
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) sum += rho * U * (p.solver.w()[g.zface(i, j, 0)] - U);
    return inlet_plane_pressure() + sum / (static_cast<double>(g.nx()) * g.ny());
  }

  void declare_series(io::Series& s) const override {
    s.add_column("pressure_drop", "Pa", 1,
                 "mean p' in the plenum below the inlet (gas at the superficial velocity) minus p' at the outlet (0)");
    s.add_column("pressure_drop_inlet_plane", "Pa", 1,
                 "mean p' on the inlet plane (momentum balance of the bottom half cells) minus p' at the outlet");
    s.add_column("pressure_drop_extrapolated", "Pa", 1,
                 "mean p' of the bottom two cell rows extrapolated linearly to z = 0");
    s.add_column("pressure_drop_bottom_row", "Pa", 1, "mean p' of the bottom cell row minus p' at the outlet");
    s.add_column("inlet_velocity", "m/s", 1, "superficial");
    s.add_column("pcg_iterations", "1", 1, "pressure PCG iterations of the last fluid step");
    s.add_column("max_cfl", "1", 1, "of the last fluid step");
    s.add_column("mass_balance_error", "m^3/s", 1, "inflow - outflow - d/dt of the gas volume, last fluid step");
    s.add_column("max_continuity_residual", "1/s", 1, "max over cells, last fluid step");
    s.add_column("gas_exchange_force", "N", 3, "force of the particles on the gas over the momentum control volumes");
  }
  void sample_series(io::Series& s) const override {
    const fluid::StepDiagnostics& d = p_->solver.diagnostics();
    s.set("pressure_drop", inlet_pressure_);
    s.set("pressure_drop_inlet_plane", inlet_plane_pressure());
    s.set("pressure_drop_extrapolated", d.inlet_pressure);
    s.set("pressure_drop_bottom_row", d.pressure_drop);
    s.set("inlet_velocity", d.inlet_velocity);
    s.set("pcg_iterations", static_cast<double>(d.pcg_iterations));
    s.set("max_cfl", d.max_cfl);
    s.set("mass_balance_error", d.mass_balance_error);
    s.set("max_continuity_residual", d.max_continuity_residual);
    s.set("gas_exchange_force", d.exchange_force);
  }

  std::optional<io::FluidGrid> fluid_grid() const override {
    const fluid::Grid& grid = p_->solver.grid();
    return io::FluidGrid{grid.counts(), {0.0, 0.0, 0.0}, {grid.dx(), grid.dy(), grid.dz()}};
  }
  io::FluidSnapshot fluid_snapshot() const override {
    io::FluidSnapshot f;
    f.grid = *fluid_grid();
    f.fluid_fraction = p_->solver.fluid_fraction();
    f.pressure = p_->solver.pressure();
    f.velocity = p_->solver.cell_velocity();
    if (averages_) f.averages = averages_->means();
    return f;
  }

  void save(h5::Group& g) const override {
    const fluid::FluidState state = p_->solver.export_state();
    g.set_attribute("cells", std::vector<std::int64_t>(state.cells.begin(), state.cells.end()));
    h5::Group arrays = g.create_group("state");
    std::vector<std::string> names;
    for (const auto& [name, values] : state.arrays) {
      arrays.write_dataset<double>(name, {values.size()}, values, "");
      names.push_back(name);
    }
    g.set_attribute("fluid_steps", static_cast<std::int64_t>(fluid_steps_));
    g.set_attribute("pcg_iterations_sum", pcg_iterations_sum_);
    g.set_attribute("pcg_iterations_max", static_cast<std::int64_t>(pcg_iterations_max_));
    g.set_attribute("max_abs_mass_balance", max_abs_mass_balance_);
    g.set_attribute("max_cfl", max_cfl_);
    g.set_attribute("inlet_pressure", inlet_pressure_);
    g.set_attribute("pressure_drop_sum", pressure_drop_.sum);
    g.set_attribute("pressure_drop_steps", static_cast<std::int64_t>(pressure_drop_.steps));
    g.set_attribute("pressure_drop_from", pressure_drop_.from);
    g.set_attribute("pressure_drop_to", pressure_drop_.to);
    if (averages_) {
      h5::Group a = g.create_group("averages");
      averages_->save(a);
    }
  }
  std::vector<std::pair<std::string, double>> part_times() const override {
    const fluid::StepTimes& t = p_->solver.step_times();
    return {{"predictor", t.predictor}, {"pressure", t.pressure}, {"corrector", t.corrector}};
  }
  void load(const h5::Group& g) override {
    fluid::FluidState state;
    const auto cells = g.ints_attribute("cells");
    if (cells.size() != 3) throw InputError("checkpoint: /stages/fluid: attribute cells must have 3 values");
    for (int a = 0; a < 3; ++a) state.cells[a] = static_cast<int>(cells[a]);
    const h5::Group arrays = g.open_group("state");
    for (const auto& name : arrays.children()) state.arrays.emplace_back(name, arrays.read_dataset<double>(name));
    p_->solver.import_state(state);
    fluid_steps_ = g.int_attribute("fluid_steps");
    pcg_iterations_sum_ = g.double_attribute("pcg_iterations_sum");
    pcg_iterations_max_ = g.int_attribute("pcg_iterations_max");
    max_abs_mass_balance_ = g.double_attribute("max_abs_mass_balance");
    max_cfl_ = g.double_attribute("max_cfl");
    inlet_pressure_ = g.double_attribute("inlet_pressure");
    pressure_drop_.sum = g.double_attribute("pressure_drop_sum");
    pressure_drop_.steps = g.int_attribute("pressure_drop_steps");
    pressure_drop_.from = g.double_attribute("pressure_drop_from");
    pressure_drop_.to = g.double_attribute("pressure_drop_to");
    if (averages_) {
      if (!g.has_group("averages"))
        throw InputError("checkpoint: /stages/fluid: no averages; the run was started without /output/averaging");
      averages_->load(g.open_group("averages"));
    }
  }

  nlohmann::json summary() const override {
    const CouplingParts& p = *p_;
    nlohmann::json s;
    const double weight = p.bed_weight_pressure();
    if (const auto mean = pressure_drop_.mean()) {
      s["mean_pressure_drop_pa"] = *mean;
      s["pressure_drop_over_bed_weight"] = weight > 0.0 ? nlohmann::json(*mean / weight) : nlohmann::json(nullptr);
    } else {
      s["mean_pressure_drop_pa"] = nullptr;  // the run has not reached its second half
      s["pressure_drop_over_bed_weight"] = nullptr;
    }
    s["pressure_drop_averaging"] = {
        {"from_s", pressure_drop_.from},
        {"to_s", pressure_drop_.to},
        {"fluid_steps", pressure_drop_.steps},
        {"quantity",
         "mean p' in the plenum below the inlet (gas at the superficial velocity) minus p' at "
         "the outlet, every fluid step (docs/coupling.md)"}};
    s["bed_weight_pressure_pa"] = weight;
    s["fluid_steps"] = fluid_steps_;
    s["pcg_iterations_mean"] = fluid_steps_ > 0 ? pcg_iterations_sum_ / static_cast<double>(fluid_steps_) : 0.0;
    s["pcg_iterations_max"] = pcg_iterations_max_;
    s["max_abs_mass_balance_error_m3_s"] = max_abs_mass_balance_;
    s["max_cfl"] = max_cfl_;
    s["inlet_superficial_velocity_m_s"] = p.fluid_config.inlet_superficial_velocity();
    if (averages_) s["averaging"] = averages_->summary();
    return s;
  }

 private:
  std::shared_ptr<CouplingParts> p_;
  // accumulated over the run (checkpointed)
  std::int64_t fluid_steps_ = 0;
  double pcg_iterations_sum_ = 0.0;
  std::int64_t pcg_iterations_max_ = 0;
  double max_abs_mass_balance_ = 0.0;  //!< [m^3/s]
  double max_cfl_ = 0.0;
  double inlet_pressure_ = 0.0;  //!< plenum_pressure of the last fluid step [Pa]
  PressureDropMean pressure_drop_;
  std::optional<FieldAverages> averages_;  //!< /output/averaging (checkpointed)
};

// ------------------------------------------------------------------------------------ interpolation

class InterpolationStage : public pipeline::CouplingStage {
 public:
  explicit InterpolationStage(std::shared_ptr<CouplingParts> p) : p_(std::move(p)) {}
  std::string name() const override { return "interpolation"; }
  std::string describe() const override {
    std::string what = "u_f";
    if (p_->closures.needs_fluid_fraction()) what += ", eps";
    std::string text = "interpolation: " + what + " trilinear from the MAC lattices to the particle centres";
    if (p_->pressure_force) text += "; G p' cell-centred, gathered with the deposition weights";
    return text;
  }
  void initialise(ParticleStore& particles, double) override { interpolate(particles); }
  void step(ParticleStore& particles, double) override {
    interpolate(particles);
    // The drag leak of the implicit exchange (docs/numerics.md §1.3) and its split: beta is still
    // the one of the sub-cycle just done and the particles have not moved since the deposition.
    const StepHandoff& h = p_->handoff;
    const ParticleStore& s = particles;
    const Vec3 now = ordered_sum<Vec3>(s.size(), [&](std::size_t i) { return s.drag_beta[i] * s.fluid_velocity[i]; });
    leak_ = h.particle_drag_sum - h.gas_drag_sum;
    leak_lag_ = h.particle_drag_sum - now;
    leak_transfer_ = now - h.gas_drag_sum;
  }

  void declare_series(io::Series& s) const override {
    s.add_column("drag_leak", "N", 3,
                 "sum beta_p u_f,p - sum_c V K_c u_c^{n+1}: Newton's-third-law leak of the implicit drag "
                 "(docs/numerics.md 1.3)");
    s.add_column("drag_leak_lag", "N", 3,
                 "part of drag_leak from the one-step-old gas velocity: sum beta_p (u_f^n - u_f^{n+1})(x_p)");
    s.add_column(
        "drag_leak_transfer", "N", 3,
        "part of drag_leak from interpolation vs deposition: sum beta_p u_f^{n+1}(x_p) - sum_c V K_c u_c^{n+1}");
  }
  void sample_series(io::Series& s) const override {
    s.set("drag_leak", leak_);
    s.set("drag_leak_lag", leak_lag_);
    s.set("drag_leak_transfer", leak_transfer_);
  }
  void save(h5::Group& g) const override {
    g.set_attribute("drag_leak", std::vector<double>{leak_.x, leak_.y, leak_.z, leak_lag_.x, leak_lag_.y, leak_lag_.z,
                                                     leak_transfer_.x, leak_transfer_.y, leak_transfer_.z});
  }
  void load(const h5::Group& g) override {
    // Checkpoints written before the stages owned their state keep the leak in /stages/fluid: it
    // is set again by the next coupling step, before the next series sample.
    if (!g.has_attribute("drag_leak")) return;
    const auto leak = g.doubles_attribute("drag_leak");
    if (leak.size() != 9) throw InputError("checkpoint: /stages/interpolation: attribute drag_leak must have 9 values");
    leak_ = {leak[0], leak[1], leak[2]};
    leak_lag_ = {leak[3], leak[4], leak[5]};
    leak_transfer_ = {leak[6], leak[7], leak[8]};
  }
  nlohmann::json summary() const override {
    return {{"drag_leak_n", vec_json(leak_)},
            {"drag_leak_lag_n", vec_json(leak_lag_)},
            {"drag_leak_transfer_n", vec_json(leak_transfer_)}};
  }

 private:
  void interpolate(ParticleStore& s) {
    CouplingParts& p = *p_;
    p.interpolation.update(p.solver);
    const std::size_t n = s.size();
    std::span<double> eps;
    if (p.closures.needs_fluid_fraction()) {
      fluid_fraction_.resize(n);
      eps = fluid_fraction_;
    }
    p.interpolation.interpolate(s, s.fluid_velocity, eps, {});
    p.handoff.fluid_fraction = fluid_fraction_;
    if (p.pressure_force) {
      // The transpose of the deposition, not trilinear: the pressure force of model A is the
      // particles' share (1 - eps) of the pressure drop, and only the deposition's own weights
      // hand it over exactly (cell_pressure_gradient); CFDEM's gradPForce takes the cell value.
      cell_pressure_gradient(p, cell_gradient_);
      pressure_gradient_.resize(n);
      p.deposition.gather_deposited(s, cell_gradient_, pressure_gradient_);  // unmoved since the deposition
      p.handoff.pressure_gradient = pressure_gradient_;
    }
  }
  std::shared_ptr<CouplingParts> p_;
  std::vector<double> fluid_fraction_;   //!< eps at the particles (only when a closure needs it)
  std::vector<Vec3> pressure_gradient_;  //!< G p' at the particles (only with the pressure force)
  std::vector<Vec3> cell_gradient_;      //!< cell-centred G p' (cell_pressure_gradient)
  //! drag_leak = lag + transfer: lag = sum_p beta_p (u_f^n - u_f^{n+1})(x_p), the gas velocity the
  //! particles used being one fluid step old; transfer = sum_p beta_p u_f^{n+1}(x_p) - sum_c V K_c
  //! u_c^{n+1}, trilinear interpolation from the face lattices not being the transpose of the
  //! deposition weights times the cell-centred velocity [N]
  Vec3 leak_, leak_lag_, leak_transfer_;
};

// ------------------------------------------------------------------------------------ closures

struct Totals {
  Vec3 drag, lift, pressure, torque;
  Totals& operator+=(const Totals& o) {
    drag += o.drag;
    lift += o.lift;
    pressure += o.pressure;
    torque += o.torque;
    return *this;
  }
};

class ClosureStage : public pipeline::CouplingStage {
 public:
  explicit ClosureStage(std::shared_ptr<CouplingParts> p) : p_(std::move(p)) {
    if (p_->has_lift()) lift_by_rank_.assign(p_->particle_count, Vec3{});
    p_->handoff.lift_by_rank = lift_by_rank_;
    counts_before_.assign(2 * p_->closures.counts().size(), 0);
  }
  std::string name() const override { return "closures"; }
  std::string describe() const override {
    std::string text = "closures: " + p_->closures.describe();
    text += p_->pressure_force ? "; pressure force -V_p G p' + buoyancy" : "; no pressure force";
    if (!p_->closures.has_torque()) text += "; no torque";
    return text;
  }
  void initialise(ParticleStore& particles, double) override { evaluate(particles); }
  void step(ParticleStore& particles, double) override { evaluate(particles); }

  void declare_series(io::Series& s) const override {
    const CouplingParts& p = *p_;
    s.add_column("drag_force", "N", 3,
                 p.closures.has_drag() ? "sum of beta (u_f - v) over the particles" : "no drag model");
    s.add_column("lift_force", "N", 3, p.closures.has_lift() ? "" : "no lift model in this case");
    s.add_column(
        "pressure_force", "N", 3,
        p.pressure_force ? "sum of -V_p G p' + buoyancy over the particles" : "/hydrodynamics/pressure_force is false");
    s.add_column("hydro_torque", "N m", 3, p.closures.has_torque() ? "" : "no torque model in this case");
  }
  void sample_series(io::Series& s) const override {
    s.set("drag_force", totals_.drag);
    s.set("lift_force", totals_.lift);
    s.set("pressure_force", totals_.pressure);
    s.set("hydro_torque", totals_.torque);
  }

  void save(h5::Group& g) const override {
    if (p_->has_lift())
      g.write_dataset<double>("lift_by_rank", {lift_by_rank_.size(), 3}, h5::as_doubles(lift_by_rank_), "N");
    std::vector<std::int64_t> counts;
    const auto now = p_->closures.counts();
    for (std::size_t m = 0; m < now.size(); ++m) {
      counts.push_back(static_cast<std::int64_t>(counts_before_[2 * m] + now[m].evaluated));
      counts.push_back(static_cast<std::int64_t>(counts_before_[2 * m + 1] + now[m].outside_validity));
    }
    g.set_attribute("model_counts", counts);
    const Totals& t = totals_;
    g.set_attribute("totals",
                    std::vector<double>{t.drag.x, t.drag.y, t.drag.z, t.lift.x, t.lift.y, t.lift.z, t.pressure.x,
                                        t.pressure.y, t.pressure.z, t.torque.x, t.torque.y, t.torque.z});
  }
  void load(const h5::Group& g) override {
    if (p_->has_lift()) {
      lift_by_rank_ = h5::to_vec3(g.read_dataset<double>("lift_by_rank"), "checkpoint: /stages/closures/lift_by_rank");
      if (lift_by_rank_.size() != p_->ranks.size())
        throw InputError("checkpoint: /stages/closures/lift_by_rank: " + std::to_string(lift_by_rank_.size()) +
                         " particles, the run has " + std::to_string(p_->ranks.size()));
      p_->handoff.lift_by_rank = lift_by_rank_;
    }
    const auto counts = g.ints_attribute("model_counts");
    if (counts.size() != counts_before_.size())
      throw InputError("checkpoint: /stages/closures: the models differ from the run's (" +
                       std::to_string(counts.size() / 2) + " counted, " + std::to_string(counts_before_.size() / 2) +
                       " in the case)");
    for (std::size_t k = 0; k < counts.size(); ++k) counts_before_[k] = static_cast<std::uint64_t>(counts[k]);
    const auto t = g.doubles_attribute("totals");
    if (t.size() == 12) totals_ = {{t[0], t[1], t[2]}, {t[3], t[4], t[5]}, {t[6], t[7], t[8]}, {t[9], t[10], t[11]}};
  }

  //! Per family that the case selects (drag includes its voidage model); slip: the gather of the inputs.
  std::vector<std::pair<std::string, double>> part_times() const override {
    const ClosureEvaluation& e = p_->closures;
    const ClosureEvaluation::FamilyTimes& t = e.family_times();
    std::vector<std::pair<std::string, double>> parts{{"slip", t.slip}};
    if (e.has_drag()) parts.emplace_back("drag", t.drag);
    if (e.has_lift()) parts.emplace_back("lift", t.lift);
    if (e.has_torque()) parts.emplace_back("torque", t.torque);
    return parts;
  }

  nlohmann::json summary() const override {
    nlohmann::json models = nlohmann::json::object();
    const auto now = p_->closures.counts();
    for (std::size_t m = 0; m < now.size(); ++m) {
      const std::uint64_t evaluated = counts_before_[2 * m] + now[m].evaluated;
      const std::uint64_t outside = counts_before_[2 * m + 1] + now[m].outside_validity;
      models[now[m].family] = {
          {"model", now[m].name},
          {"evaluated", evaluated},
          {"outside_validity", outside},
          {"outside_fraction", evaluated > 0 ? static_cast<double>(outside) / static_cast<double>(evaluated) : 0.0}};
    }
    return {{"closure_validity", models},
            {"hydrodynamic_totals_n",
             {{"drag", vec_json(totals_.drag)},
              {"lift", vec_json(totals_.lift)},
              {"pressure", vec_json(totals_.pressure)},
              {"torque_n_m", vec_json(totals_.torque)}}}};
  }

 private:
  void evaluate(ParticleStore& s) {
    const CouplingParts& p = *p_;
    const std::size_t n = s.size();
    if (p.has_lift()) lift_new_.resize(n);
    p.closures.evaluate(s, s.fluid_velocity, p.handoff.fluid_fraction, s.drag_beta, lift_new_, s.hydro_torque);
    const std::span<const Vec3> pressure_gradient = p.handoff.pressure_gradient;
    // Frozen explicit force for the next sub-cycle: lift + pressure gradient + buoyancy (model A).
    const bool lift = p.has_lift(), pressure = p.pressure_force;
    const double Vp = p.particle_volume;
    const Vec3 buoyancy = (-p.fluid_config.density * Vp) * p.gravity;
    const Totals t = ordered_sum<Totals>(n, [&](std::size_t i) {
      Totals local;
      Vec3 f;
      if (p.deposition.above_top(s, i)) {  // left through the outlet: no gas acts on it
        s.drag_beta[i] = 0.0;
        s.hydro_torque[i] = {};
        s.hydro_force[i] = {};
        if (lift) lift_by_rank_[p.ranks.rank(s.id[i])] = {};
        return local;
      }
      if (lift) {
        f = lift_new_[i];
        lift_by_rank_[p.ranks.rank(s.id[i])] = f;
        local.lift = f;
      }
      if (pressure) {
        const Vec3 fp = buoyancy - Vp * pressure_gradient[i];
        f += fp;
        local.pressure = fp;
      }
      s.hydro_force[i] = f;
      local.drag = s.drag_beta[i] * (s.fluid_velocity[i] - s.velocity[i]);
      local.torque = s.hydro_torque[i];
      return local;
    });
    totals_ = t;
  }
  std::shared_ptr<CouplingParts> p_;
  std::vector<Vec3> lift_new_;  //!< output of the closures, store order
  //! lift of the last evaluation by id rank (checkpointed; the next deposition reads it)
  std::vector<Vec3> lift_by_rank_;
  std::vector<std::uint64_t> counts_before_;  //!< evaluated / outside counts of earlier sessions, per model (2 each)
  Totals totals_;                             //!< on the particles, for the next sub-cycle (checkpointed)
};

}  // namespace

// ------------------------------------------------------------------------------------ shared parts

IdRanks::IdRanks(const std::vector<std::int64_t>& ids) : count_(ids.size()) {
  if (ids.empty()) return;
  const auto [lo, hi] = std::minmax_element(ids.begin(), ids.end());
  min_ = *lo;
  const std::uint64_t span = static_cast<std::uint64_t>(*hi) - static_cast<std::uint64_t>(*lo) + 1;
  if (span <= 4 * static_cast<std::uint64_t>(ids.size()) + 64) {
    // Dense table: rank = position of the id in ascending order.
    std::vector<std::uint8_t> present(span, 0);
    for (auto id : ids) present[static_cast<std::size_t>(id - min_)] = 1;
    table_.assign(span, 0);
    std::uint32_t r = 0;
    for (std::size_t k = 0; k < span; ++k)
      if (present[k]) table_[k] = r++;
  } else {
    sorted_ = ids;
    std::sort(sorted_.begin(), sorted_.end());
  }
}

std::size_t IdRanks::rank(std::int64_t id) const {
  if (!table_.empty()) return table_[static_cast<std::size_t>(id - min_)];
  return static_cast<std::size_t>(std::lower_bound(sorted_.begin(), sorted_.end(), id) - sorted_.begin());
}

CouplingParts::CouplingParts(const Case& c, ParticleStore& particles, Hydrodynamics models)
    : fluid_config(fluid::FluidConfig::from_case(c)),
      cfd_step(c.number("/time/cfd_step")),
      end_time(c.number("/time/end")),
      pressure_force(c.flag("/hydrodynamics/pressure_force")),
      gravity(c.vec3("/gravity")),
      shape(particles.shape),
      particle_volume(particles.volume),
      total_mass(particles.mass * static_cast<double>(particles.size())),
      particle_count(particles.size()),
      solver(fluid_config),
      deposition(solver.grid(), particles.shape, DepositionConfig::from_case(c, particles.shape)),
      interpolation(solver.grid(), fluid_config.walls, fluid_config.eps_min),
      closures(std::move(models), particles.shape, fluid_config.density, fluid_config.viscosity),
      ranks(particles.id) {}

double CouplingParts::bed_weight_pressure() const {
  const double area = solver.grid().inlet_area();
  return area > 0.0 ? total_mass * norm(gravity) / area : 0.0;
}

std::vector<std::unique_ptr<pipeline::CouplingStage>> make_stages(const Case& c, ParticleStore& particles,
                                                                  const ModelRegistry& registry) {
  std::vector<std::unique_ptr<pipeline::CouplingStage>> stages;
  if (!c.has("/fluid")) {
    if (c.has("/output/averaging"))
      throw InputError(c.where("/output/averaging") +
                       ": time averages are fields of the fluid grid; this case has no "
                       "/fluid (set it to null)");
    return stages;
  }
  Hydrodynamics models = Hydrodynamics::from_json(registry, c.at("/hydrodynamics"), to_abi_shape(particles.shape),
                                                  c.where("/hydrodynamics"));
  enable_hydrodynamics(particles);
  // The order of the coupling step; each stage reads from the handoff only what an earlier one set.
  auto parts = std::make_shared<CouplingParts>(c, particles, std::move(models));
  stages.push_back(std::make_unique<DepositionStage>(parts));
  stages.push_back(std::make_unique<FluidStage>(parts, AveragingConfig::from_case(c)));
  stages.push_back(std::make_unique<InterpolationStage>(parts));
  stages.push_back(std::make_unique<ClosureStage>(parts));
  if (c.has("/verification/measure")) stages.push_back(make_verification_stage(c, parts, registry));
  return stages;
}

pipeline::StageFactory stage_factory() {
  return [](const Case& c, ParticleStore& particles) { return make_stages(c, particles, plugin_registry()); };
}

}  // namespace fluidbed::coupling
