// The verification stage (cases/verification/*.json, docs/coupling.md §5): a case with
// /verification/measure records, through the full coupled driver, the quantity it verifies and
// writes it into summary.json next to the expected value, with the tolerance of the case and
// whether it passed ("passed": null when the case gives no tolerance, i.e. a report).
//
//   uniform_flow       empty column: max |w - U_in(t)| / U0 and max |u|, |v| / U0 over every face
//                      and step; max |p' - rho a (Lz - z)| over every cell and step, a the inlet
//                      acceleration of the step (p' = 0 after the ramp). Keys: tolerance
//                      (relative velocity), pressure_tolerance_pa.
//   rest               no inflow: max |u|, |v|, |w| [m/s] and max |p'| [Pa] over the run.
//                      Keys: tolerance [m/s], pressure_tolerance_pa.
//   terminal_velocity  one sphere in a steady upflow: its velocity relative to the undisturbed
//                      gas, U_in e_z - v, at the end, against the root of beta(w) w = (m - rho_f V_p) |g|
//                      with the case's drag model at eps = 1 (an isolated sphere). Key: tolerance
//                      (relative).
//   ergun              fixed bed: the p' drop between the cell rows of /verification/zone [z_lo,
//                      z_hi] (m) against the Ergun equation integrated over the same rows with the
//                      measured (deposited) row-mean voidage and the superficial inlet velocity.
//                      Key: tolerance (relative; null: report the ratio only).
//   bed_weight         fluidised bed: mean_pressure_drop_pa against M |g| / A. Key: tolerance.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "common/errors.hpp"
#include "coupling/coupling_parts.hpp"
#include "io/hdf5.hpp"

namespace fluidbed::coupling {
namespace {

enum class Measure { uniform_flow, rest, terminal_velocity, ergun, bed_weight };

const std::vector<std::string>& measure_names() {
  static const std::vector<std::string> names{"uniform_flow", "rest", "terminal_velocity", "ergun", "bed_weight"};
  return names;
}

//! Ergun pressure gradient -dp/dz [Pa/m] of a packed bed (docs/closures.md §10): eps fluid fraction, U
//! superficial velocity [m/s], d particle diameter [m].
double ergun_gradient(double eps, double U, double d, double rho, double mu) {
  const double s = 1.0 - eps, e3 = eps * eps * eps;
  return 150.0 * mu * U * s * s / (e3 * d * d) + 1.75 * rho * U * std::abs(U) * s / (e3 * d);
}

class VerificationStage : public pipeline::CouplingStage {
 public:
  VerificationStage(const Case& c, std::shared_ptr<CouplingParts> p, const ModelRegistry& registry) : p_(std::move(p)) {
    ErrorList errors;
    const std::string name = c.string("/verification/measure");
    const auto& names = measure_names();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      const std::string near = closest_match(name, names);
      errors.add(c.where("/verification/measure") + ": unknown measure '" + name + "'" +
                 (near.empty() ? "" : " (did you mean '" + near + "'?)") + "; valid: " + join(names));
      errors.throw_if_any();
    }
    measure_ = static_cast<Measure>(it - names.begin());
    auto number = [&](const char* key, bool required) -> std::optional<double> {
      const std::string ptr = std::string("/verification/") + key;
      if (!c.has(ptr)) {
        if (required) errors.add(c.where("/verification") + ": measure '" + name + "' needs " + key);
        return std::nullopt;
      }
      const auto& v = c.at(ptr);
      if (!v.is_number() || !(v.get<double>() >= 0.0)) {
        errors.add(c.where(ptr) + ": expected a number >= 0");
        return std::nullopt;
      }
      return v.get<double>();
    };
    tolerance_ = number("tolerance", false);
    pressure_tolerance_ = number("pressure_tolerance_pa", false);
    const CouplingParts& pl = *p_;
    if (measure_ == Measure::terminal_velocity) {
      if (pl.particle_count != 1)
        errors.add(c.where("/particles/count") + ": the terminal_velocity measure needs exactly one particle, got " +
                   std::to_string(pl.particle_count));
      if (!pl.closures.has_drag())
        errors.add(c.where("/hydrodynamics/drag") + ": the terminal_velocity measure needs a drag model");
      if (pl.gravity.x != 0.0 || pl.gravity.y != 0.0 || !(pl.gravity.z < 0.0))
        errors.add(c.where("/gravity") + ": the terminal_velocity measure needs gravity along -z");
    }
    if (measure_ == Measure::ergun) {
      if (!c.has("/verification/zone") || !c.at("/verification/zone").is_array() ||
          c.at("/verification/zone").size() != 2 || !c.at("/verification/zone")[0].is_number() ||
          !c.at("/verification/zone")[1].is_number()) {
        errors.add(c.where("/verification") +
                   ": measure 'ergun' needs zone: [z_lo, z_hi] in m (cell rows inside the bed)");
      } else {
        zone_[0] = c.at("/verification/zone")[0].get<double>();
        zone_[1] = c.at("/verification/zone")[1].get<double>();
        const fluid::Grid& grid = pl.solver.grid();
        k_lo_ = static_cast<int>(std::ceil(zone_[0] / grid.dz() - 0.5));
        k_hi_ = static_cast<int>(std::floor(zone_[1] / grid.dz() - 0.5));
        if (k_lo_ < 0 || k_hi_ >= grid.nz() || k_hi_ - k_lo_ < 1)
          errors.add(c.where("/verification/zone") + ": [" + std::to_string(zone_[0]) + ", " +
                     std::to_string(zone_[1]) +
                     "] m must hold the centres of at least two cell rows inside the column");
      }
      if (!pl.closures.has_drag())
        errors.add(c.where("/hydrodynamics/drag") + ": the ergun measure needs a drag model");
    }
    errors.throw_if_any();
    if (measure_ == Measure::terminal_velocity) expected_terminal_ = expected_terminal_velocity(c, registry);
  }

  std::string name() const override { return "verification"; }
  std::string describe() const override { return "verification: measures " + measure_names()[int(measure_)]; }

  void step(ParticleStore& particles, double t) override {
    const CouplingParts& p = *p_;
    const fluid::Solver& s = p.solver;
    switch (measure_) {
      case Measure::uniform_flow: {
        const double U0 = p.fluid_config.inlet_superficial_velocity();
        const double U = s.diagnostics().inlet_velocity;
        const double a = (U - previous_inlet_) / p.cfd_step;
        previous_inlet_ = U;
        double vel = 0.0;
        for (double w : s.w()) vel = std::max(vel, std::abs(w - U));
        for (double u : s.u()) vel = std::max(vel, std::abs(u));
        for (double v : s.v()) vel = std::max(vel, std::abs(v));
        velocity_error_ = std::max(velocity_error_, U0 > 0.0 ? vel / U0 : vel);
        const fluid::Grid& g = s.grid();
        const double rho = p.fluid_config.density, Lz = g.length(2);
        for (int k = 0; k < g.nz(); ++k) {
          const double expected = rho * a * (Lz - (k + 0.5) * g.dz());
          for (int j = 0; j < g.ny(); ++j)
            for (int i = 0; i < g.nx(); ++i)
              pressure_error_ = std::max(pressure_error_, std::abs(s.pressure()[g.cell(i, j, k)] - expected));
        }
        break;
      }
      case Measure::rest: {
        double vel = 0.0, pr = 0.0;
        for (int a = 0; a < 3; ++a)
          for (double u : s.velocity(a)) vel = std::max(vel, std::abs(u));
        for (double q : s.pressure()) pr = std::max(pr, std::abs(q));
        velocity_error_ = std::max(velocity_error_, vel);
        pressure_error_ = std::max(pressure_error_, pr);
        break;
      }
      case Measure::terminal_velocity: {
        particle_velocity_ = particles.velocity[0];
        gas_at_particle_ = particles.fluid_velocity[0];
        fluid_fraction_at_particle_ =
            p.handoff.fluid_fraction.empty() ? std::numeric_limits<double>::quiet_NaN() : p.handoff.fluid_fraction[0];
        height_ = particles.position[0].z;
        inlet_ = s.diagnostics().inlet_velocity;
        if (!have_reference_ && t >= 0.9 * p.end_time) {
          reference_velocity_ = particle_velocity_.z;
          reference_time_ = t;
          have_reference_ = true;
        }
        break;
      }
      case Measure::ergun:
      case Measure::bed_weight:
        break;  // from the state at the end / the fluid stage's mean
    }
  }

  void save(h5::Group& g) const override {
    g.set_attribute("values",
                    std::vector<double>{velocity_error_, pressure_error_, previous_inlet_, particle_velocity_.x,
                                        particle_velocity_.y, particle_velocity_.z, gas_at_particle_.x,
                                        gas_at_particle_.y, gas_at_particle_.z, fluid_fraction_at_particle_, height_,
                                        inlet_, reference_velocity_, reference_time_, have_reference_ ? 1.0 : 0.0});
  }
  void load(const h5::Group& g) override {
    const auto v = g.doubles_attribute("values");
    if (v.size() != 15) throw InputError("checkpoint: /stages/verification: values must have 15 entries");
    velocity_error_ = v[0];
    pressure_error_ = v[1];
    previous_inlet_ = v[2];
    particle_velocity_ = {v[3], v[4], v[5]};
    gas_at_particle_ = {v[6], v[7], v[8]};
    fluid_fraction_at_particle_ = v[9];
    height_ = v[10];
    inlet_ = v[11];
    reference_velocity_ = v[12];
    reference_time_ = v[13];
    have_reference_ = v[14] != 0.0;
  }

  nlohmann::json summary() const override {
    nlohmann::json s, v;
    v["measure"] = measure_names()[int(measure_)];
    v["tolerance"] = tolerance_ ? nlohmann::json(*tolerance_) : nlohmann::json(nullptr);
    std::optional<bool> passed;
    auto relative_check = [&](double measured, double expected) {
      const double err = std::abs(measured / expected - 1.0);
      v["relative_error"] = err;
      if (tolerance_) passed = err <= *tolerance_;
    };
    const CouplingParts& p = *p_;
    switch (measure_) {
      case Measure::uniform_flow:
      case Measure::rest: {
        const bool uniform = measure_ == Measure::uniform_flow;
        const std::string key = uniform ? "uniform_flow" : "rest";
        s[key + (uniform ? "_max_relative_velocity_error" : "_max_velocity_m_s")] = velocity_error_;
        s[key + "_max_pressure_error_pa"] = pressure_error_;
        v["pressure_tolerance_pa"] =
            pressure_tolerance_ ? nlohmann::json(*pressure_tolerance_) : nlohmann::json(nullptr);
        if (tolerance_ || pressure_tolerance_)
          passed = (!tolerance_ || velocity_error_ <= *tolerance_) &&
                   (!pressure_tolerance_ || pressure_error_ <= *pressure_tolerance_);
        v["expected"] = uniform ? "w = U_in(t) on every z-face, u = v = 0, p' = rho a (Lz - z)" : "u = 0, p' = 0";
        break;
      }
      case Measure::terminal_velocity: {
        const Vec3 far = Vec3{0.0, 0.0, inlet_} - particle_velocity_;  // the undisturbed gas has eps = 1
        const double measured = far.z;
        s["terminal_velocity_m_s"] = measured;
        s["terminal_velocity_expected_m_s"] = expected_terminal_;
        s["terminal_velocity_slip_at_particle_m_s"] = (gas_at_particle_ - particle_velocity_).z;
        s["terminal_velocity_particle_velocity_m_s"] = particle_velocity_.z;
        s["terminal_velocity_particle_height_m"] = height_;
        s["terminal_velocity_fluid_fraction_at_particle"] = std::isfinite(fluid_fraction_at_particle_)
                                                                ? nlohmann::json(fluid_fraction_at_particle_)
                                                                : nlohmann::json(nullptr);
        if (have_reference_) s["terminal_velocity_change_last_tenth_m_s"] = particle_velocity_.z - reference_velocity_;
        relative_check(measured, expected_terminal_);
        break;
      }
      case Measure::ergun: {
        const fluid::Solver& sol = p.solver;
        const fluid::Grid& g = sol.grid();
        const std::size_t layer = static_cast<std::size_t>(g.nx()) * g.ny();
        auto row_mean = [&](const std::vector<double>& a, int k) {
          double sum = 0.0;
          for (std::size_t c = 0; c < layer; ++c) sum += a[k * layer + c];
          return sum / static_cast<double>(layer);
        };
        const double U = sol.diagnostics().inlet_velocity;
        const double d = volume_equivalent_diameter(to_abi_shape(p.shape));
        double expected = 0.0, eps_mean = 0.0;
        for (int k = k_lo_; k < k_hi_; ++k) {
          const double eps_face = 0.5 * (row_mean(sol.fluid_fraction(), k) + row_mean(sol.fluid_fraction(), k + 1));
          expected += g.dz() * ergun_gradient(eps_face, U, d, p.fluid_config.density, p.fluid_config.viscosity);
        }
        for (int k = k_lo_; k <= k_hi_; ++k) eps_mean += row_mean(sol.fluid_fraction(), k);
        eps_mean /= (k_hi_ - k_lo_ + 1);
        const double measured = row_mean(sol.pressure(), k_lo_) - row_mean(sol.pressure(), k_hi_);
        s["ergun_pressure_drop_pa"] = measured;
        s["ergun_pressure_drop_expected_pa"] = expected;
        s["ergun_ratio"] = measured / expected;
        s["ergun_zone_m"] = {(k_lo_ + 0.5) * g.dz(), (k_hi_ + 0.5) * g.dz()};
        s["ergun_zone_fluid_fraction"] = eps_mean;
        s["ergun_superficial_velocity_m_s"] = U;
        s["ergun_diameter_m"] = d;
        relative_check(measured, expected);
        break;
      }
      case Measure::bed_weight: {
        const double weight = p.bed_weight_pressure();
        s["bed_weight_expected_pa"] = weight;
        if (const auto mean = p.handoff.pressure_drop->mean()) {  // the fluid stage's mean
          s["bed_weight_measured_pa"] = *mean;
          relative_check(*mean, weight);
        }
        break;
      }
    }
    v["passed"] = passed ? nlohmann::json(*passed) : nlohmann::json(nullptr);
    s["verification"] = v;
    return s;
  }

 private:
  //! Root of beta(w) w = (m - rho_f V_p) |g| with the case's drag model for an isolated particle
  //! (eps = 1, slip along +z), by bisection (beta w increases with w).
  double expected_terminal_velocity(const Case& c, const ModelRegistry& registry) const {
    const CouplingParts& p = *p_;
    const Shape shape = p.shape;
    Hydrodynamics h =
        Hydrodynamics::from_json(registry, c.at("/hydrodynamics"), to_abi_shape(shape), c.where("/hydrodynamics"));
    const double mass = p.total_mass;  // one particle
    const double net = (mass - p.fluid_config.density * p.particle_volume) * norm(p.gravity);
    auto force = [&](double w) {
      const double slip[3] = {0.0, 0.0, w}, axis[3] = {0.0, 0.0, 1.0}, eps = 1.0;
      fluidbed_batch b{1, p.fluid_config.density, p.fluid_config.viscosity, slip, 3, axis, 0, &eps, 1, nullptr, 0};
      double beta = 0.0;
      h.drag->evaluate(b, &beta, 1);
      return beta * w;
    };
    double lo = 0.0, hi = 1.0;
    while (force(hi) < net) {
      lo = hi;
      hi *= 2.0;
      if (hi > 1e4) throw RunError("verification: no terminal velocity below 1e4 m/s for this drag model");
    }
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (force(mid) < net ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }

  std::shared_ptr<CouplingParts> p_;
  Measure measure_ = Measure::rest;
  std::optional<double> tolerance_, pressure_tolerance_;
  double zone_[2] = {0.0, 0.0};
  int k_lo_ = 0, k_hi_ = 0;
  double expected_terminal_ = 0.0;
  // accumulated (checkpointed)
  double velocity_error_ = 0.0, pressure_error_ = 0.0, previous_inlet_ = 0.0;
  Vec3 particle_velocity_, gas_at_particle_;
  double fluid_fraction_at_particle_ = std::numeric_limits<double>::quiet_NaN(), height_ = 0.0, inlet_ = 0.0;
  double reference_velocity_ = 0.0, reference_time_ = 0.0;
  bool have_reference_ = false;
};

}  // namespace

std::unique_ptr<pipeline::CouplingStage> make_verification_stage(const Case& c, std::shared_ptr<CouplingParts> parts,
                                                                 const ModelRegistry& registry) {
  return std::make_unique<VerificationStage>(c, std::move(parts), registry);
}

}  // namespace fluidbed::coupling
