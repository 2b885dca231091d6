#include "coupling/averaging.hpp"

#include <cmath>
#include <limits>

#include "common/errors.hpp"
#include "common/text.hpp"
#include "coupling/coupling_parts.hpp"

namespace fluidbed::coupling {
namespace {

// A time as a whole number of coupling steps; InputError naming the key otherwise.
std::int64_t steps_of(const Case& c, const std::string& pointer, double cfd_step, bool positive) {
  const double v = c.number(pointer);
  const double k = std::round(v / cfd_step);
  if (std::fabs(k * cfd_step - v) > 1e-9 * std::max(v, cfd_step) || (positive && k < 1.0))
    throw InputError(c.where(pointer) + ": " + printf_g(v) + " s is not a " + (positive ? "positive " : "") +
                     "whole multiple of /time/cfd_step (" + printf_g(cfd_step) + " s)");
  return static_cast<std::int64_t>(k);
}

}  // namespace

std::optional<AveragingConfig> AveragingConfig::from_case(const Case& c) {
  if (!c.has("/output/averaging")) return std::nullopt;
  const double dt = c.number("/time/cfd_step");
  AveragingConfig a;
  a.start = c.number("/output/averaging/start");
  a.interval = c.number("/output/averaging/interval");
  a.start_step = steps_of(c, "/output/averaging/start", dt, false);
  a.interval_steps = steps_of(c, "/output/averaging/interval", dt, true);
  return a;
}

FieldAverages::FieldAverages(const AveragingConfig& config, const fluid::Grid& grid, double cfd_step,
                             double particle_volume)
    : config_(config),
      n_(grid.counts()),
      h_{grid.dx(), grid.dy(), grid.dz()},
      cfd_step_(cfd_step),
      particle_volume_(particle_volume),
      cell_volume_(grid.cell_volume()) {
  const std::size_t cells = grid.cells();
  sum_fluid_fraction_.assign(cells, 0.0);
  sum_gas_velocity_.assign(cells, Vec3{});
  sum_particle_velocity_.assign(cells, Vec3{});
  particle_count_.assign(cells, 0);
}

bool FieldAverages::due(double t) const {
  const auto k = static_cast<std::int64_t>(std::llround(t / cfd_step_));
  return k > 0 && k >= config_.start_step && (k - config_.start_step) % config_.interval_steps == 0;
}

void FieldAverages::sample(double t, const std::vector<double>& fluid_fraction, const std::vector<Vec3>& gas_velocity,
                           const ParticleStore& particles, const IdRanks& ranks) {
  const std::size_t cells = sum_fluid_fraction_.size();
  if (fluid_fraction.size() != cells || gas_velocity.size() != cells)
    throw RunError("averaging: the fields do not match the grid");
  for (std::size_t c = 0; c < cells; ++c) {
    sum_fluid_fraction_[c] += fluid_fraction[c];
    sum_gas_velocity_[c] += gas_velocity[c];
  }
  // Particles in id order, so that the sums do not depend on the DEM's order of the store.
  const std::size_t n = particles.size();
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) order_[ranks.rank(particles.id[i])] = i;
  for (std::size_t r = 0; r < n; ++r) {
    const std::size_t i = order_[r];
    const Vec3& x = particles.position[i];
    const double fi = std::floor(x.x / h_.x), fj = std::floor(x.y / h_.y), fk = std::floor(x.z / h_.z);
    if (!(fi >= 0.0 && fj >= 0.0 && fk >= 0.0 && fi < n_[0] && fj < n_[1] && fk < n_[2])) continue;
    const std::size_t c =
        static_cast<std::size_t>(fi) +
        static_cast<std::size_t>(n_[0]) *
            (static_cast<std::size_t>(fj) + static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(fk));
    sum_particle_velocity_[c] += particles.velocity[i];
    ++particle_count_[c];
  }
  if (samples_ == 0) first_ = t;
  last_ = t;
  ++samples_;
}

io::FluidAverages FieldAverages::means() const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t cells = sum_fluid_fraction_.size();
  io::FluidAverages a;
  a.start = config_.start;
  a.interval = config_.interval;
  a.samples = samples_;
  io::CellField eps{"fluid_fraction", "1", "time mean of the fluid fraction of the gas solver", 1, {}};
  io::CellField gas{"gas_velocity", "m/s", "time mean of the cell-centred interstitial gas velocity", 3, {}};
  io::CellField vel{"particle_velocity",
                    "m/s",
                    "mean velocity of the particles whose centre is in the cell, over every sample (volume weighted; "
                    "NaN where no particle was)",
                    3,
                    {}};
  io::CellField flux{"solids_flux",
                     "m/s",
                     "time mean of the solids volume flux sum_p V_p v_p / V_cell (centre binning); times the particle "
                     "density: mass flux",
                     3,
                     {}};
  eps.values.resize(cells);
  gas.values.resize(3 * cells);
  vel.values.resize(3 * cells);
  flux.values.resize(3 * cells);
  const double inv = samples_ > 0 ? 1.0 / static_cast<double>(samples_) : nan;
  const double flux_scale = particle_volume_ / cell_volume_ * inv;
  for (std::size_t c = 0; c < cells; ++c) {
    eps.values[c] = sum_fluid_fraction_[c] * inv;
    const Vec3 g = inv * sum_gas_velocity_[c];
    const Vec3 f = flux_scale * sum_particle_velocity_[c];
    const Vec3 v = particle_count_[c] > 0 ? (1.0 / static_cast<double>(particle_count_[c])) * sum_particle_velocity_[c]
                                          : Vec3{nan, nan, nan};
    for (int a3 = 0; a3 < 3; ++a3) {
      gas.values[3 * c + a3] = g[a3];
      flux.values[3 * c + a3] = f[a3];
      vel.values[3 * c + a3] = v[a3];
    }
  }
  a.fields = {std::move(eps), std::move(gas), std::move(vel), std::move(flux)};
  return a;
}

void FieldAverages::save(h5::Group& g) const {
  g.set_attribute("samples", samples_);
  g.set_attribute("first_sample", first_);
  g.set_attribute("last_sample", last_);
  const std::size_t cells = sum_fluid_fraction_.size();
  g.write_dataset<double>("sum_fluid_fraction", {cells}, sum_fluid_fraction_, "1");
  g.write_dataset<double>("sum_gas_velocity", {cells, 3}, h5::as_doubles(sum_gas_velocity_), "m/s");
  g.write_dataset<double>("sum_particle_velocity", {cells, 3}, h5::as_doubles(sum_particle_velocity_), "m/s");
  g.write_dataset<std::int64_t>("particle_count", {cells}, particle_count_, "1");
}

void FieldAverages::load(const h5::Group& g) {
  const std::size_t cells = sum_fluid_fraction_.size();
  auto fluid_fraction = g.read_dataset<double>("sum_fluid_fraction");
  auto gas = h5::to_vec3(g.read_dataset<double>("sum_gas_velocity"), g.where());
  auto particles = h5::to_vec3(g.read_dataset<double>("sum_particle_velocity"), g.where());
  auto count = g.read_dataset<std::int64_t>("particle_count");
  if (fluid_fraction.size() != cells || gas.size() != cells || particles.size() != cells || count.size() != cells)
    throw InputError(g.where() + ": the averages do not match the grid of " + std::to_string(cells) + " cells");
  samples_ = g.int_attribute("samples");
  first_ = g.double_attribute("first_sample");
  last_ = g.double_attribute("last_sample");
  sum_fluid_fraction_ = std::move(fluid_fraction);
  sum_gas_velocity_ = std::move(gas);
  sum_particle_velocity_ = std::move(particles);
  particle_count_ = std::move(count);
}

nlohmann::json FieldAverages::summary() const {
  return {{"start_s", config_.start},
          {"interval_s", config_.interval},
          {"samples", samples_},
          {"first_sample_s", samples_ > 0 ? nlohmann::json(first_) : nlohmann::json(nullptr)},
          {"last_sample_s", samples_ > 0 ? nlohmann::json(last_) : nlohmann::json(nullptr)}};
}

std::string FieldAverages::describe() const {
  return "running means of eps, gas velocity, particle velocity and solids flux per cell from t = " +
         printf_g(config_.start) + " s every " + printf_g(config_.interval) + " s (centre binning)";
}

}  // namespace fluidbed::coupling
