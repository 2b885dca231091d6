#include "fluid/config.hpp"

#include <algorithm>

#include "common/errors.hpp"
#include "common/log.hpp"
#include "common/text.hpp"

namespace fluidbed::fluid {

std::string to_string(Walls w) { return w == Walls::free_slip ? "free_slip" : "no_slip"; }
std::string to_string(Convection c) {
  switch (c) {
    case Convection::van_leer:
      return "van_leer";
    case Convection::minmod:
      return "minmod";
    case Convection::upwind:
      return "upwind";
  }
  return "?";
}
std::string to_string(EpsTimeDerivative d) {
  return d == EpsTimeDerivative::difference ? "difference" : "solids_continuity";
}

double schedule_fraction(std::span<const InletPoint> p, double t) noexcept {
  if (p.empty()) return 1.0;
  if (!(t > p.front().time)) return p.front().fraction;
  for (std::size_t k = 1; k < p.size(); ++k)
    if (t < p[k].time)
      return p[k - 1].fraction +
             (p[k].fraction - p[k - 1].fraction) * ((t - p[k - 1].time) / (p[k].time - p[k - 1].time));
  return p.back().fraction;
}

std::vector<InletPoint> FluidConfig::inlet_points() const {
  if (!schedule.empty()) return schedule;
  if (!(ramp_time > 0.0)) return {{0.0, 1.0}};
  return {{0.0, 0.0}, {ramp_time, 1.0}};
}

double FluidConfig::inlet_velocity(double t) const noexcept {
  const double u0 = inlet_superficial_velocity();
  if (!schedule.empty()) return u0 * schedule_fraction(schedule, t);
  if (!(ramp_time > 0.0)) return u0;
  const InletPoint ramp[2] = {{0.0, 0.0}, {ramp_time, 1.0}};
  return u0 * schedule_fraction(ramp, t);
}

std::string FluidConfig::describe_inlet() const {
  if (schedule.empty()) return ramp_time > 0.0 ? "ramp " + printf_g(ramp_time) + " s" : "no ramp";
  std::string text = "schedule (s, U/U0):";
  for (const auto& p : schedule) text += " " + printf_g(p.time) + " " + printf_g(p.fraction) + ",";
  text.back() = ';';
  return text + " U/U0 = 1 is u_over_umf " + printf_g(u_over_umf);
}

namespace {

//! /fluid/inlet/schedule (validated with the case), else /fluid/inlet/hold as schedule points; empty
//! for the plain ramp. Logs what a schedule replaces, a hold that does nothing, and a start-up that
//! ends after /time/end.
std::vector<InletPoint> inlet_schedule(const Case& c, const FluidConfig& f) {
  std::vector<InletPoint> points;
  const bool hold = c.has("/fluid/inlet/hold");
  if (c.has("/fluid/inlet/schedule")) {
    std::vector<std::string> replaced;
    // a ramp other than the default's (equal to the schema's, tests/case) was asked for
    if (f.ramp_time != FluidConfig{}.ramp_time)
      replaced.push_back("/fluid/inlet/ramp_time (" + printf_g(f.ramp_time) + " s)");
    if (hold) replaced.push_back("/fluid/inlet/hold");
    if (!replaced.empty())
      spdlog::warn("{}: replaces {}, which this case also sets (the schedule is the whole start-up)",
                   c.where("/fluid/inlet/schedule"), join(replaced, " and "));
    for (const auto& q : c.at("/fluid/inlet/schedule"))
      points.push_back({q.at(0).get<double>(), q.at(1).get<double>()});
  } else if (hold) {
    const double h = c.number("/fluid/inlet/hold/u_over_umf"), d = c.number("/fluid/inlet/hold/duration");
    const double target = f.u_over_umf, R = f.ramp_time;
    if (h < target && d > 0.0) {
      const double q = h / target;  // the hold as a fraction of U0; the ramp keeps its rate U0 / R
      if (R > 0.0)
        points = {{0.0, 0.0}, {R * q, q}, {R * q + d, q}, {R + d, 1.0}};
      else
        points = {{0.0, q}, {d, q}, {d, 1.0}};  // equal times: a step to U0
    } else {
      spdlog::info("{}: a hold at {} u_mf for {} s does nothing for u_over_umf {} (the ramp reaches it first)",
                   c.where("/fluid/inlet/hold"), printf_g(h), printf_g(d), printf_g(target));
    }
  }
  const double end = c.number("/time/end");
  const double last = points.empty() ? f.ramp_time : points.back().time;
  if (last > end) {
    const std::string key = c.has("/fluid/inlet/schedule") ? "/fluid/inlet/schedule"
                            : points.empty()               ? "/fluid/inlet/ramp_time"
                                                           : "/fluid/inlet/hold";
    spdlog::warn(
        "{}: the inlet reaches its final value at {} s, after /time/end = {} s: the run ends during the start-up "
        "(continue it with fluidbed run --resume DIR --set /time/end=T)",
        c.where(key), printf_g(last), printf_g(end));
  }
  return points;
}

}  // namespace

FluidConfig FluidConfig::from_case(const Case& c) {
  if (!c.has("/fluid")) throw InputError(c.where("/fluid") + ": absent or null (a DEM-only case has no fluid solver)");
  FluidConfig f;
  f.domain = c.vec3("/domain/size");
  const auto& cells = c.at("/fluid/cells");
  for (int a = 0; a < 3; ++a) f.cells[a] = cells.at(a).get<int>();
  f.density = c.number("/fluid/density");
  f.viscosity = c.number("/fluid/viscosity");
  f.u_mf = c.number("/fluid/inlet/u_mf");
  f.u_over_umf = c.number("/fluid/inlet/u_over_umf");
  f.ramp_time = c.number("/fluid/inlet/ramp_time");
  f.schedule = inlet_schedule(c, f);
  f.walls = c.string("/fluid/walls") == "no_slip" ? Walls::no_slip : Walls::free_slip;
  const std::string conv = c.string("/fluid/convection");
  f.convection = conv == "minmod" ? Convection::minmod : conv == "upwind" ? Convection::upwind : Convection::van_leer;
  f.eps_min = c.number("/fluid/void_fraction/minimum");
  f.eps_time_derivative = c.string("/fluid/void_fraction/time_derivative") == "solids_continuity"
                              ? EpsTimeDerivative::solids_continuity
                              : EpsTimeDerivative::difference;
  f.pressure_tolerance = c.number("/fluid/pressure/tolerance");
  f.pressure_max_iterations = static_cast<int>(c.integer("/fluid/pressure/max_iterations"));
  f.max_cfl = c.number("/fluid/max_cfl");
  return f;
}

}  // namespace fluidbed::fluid
