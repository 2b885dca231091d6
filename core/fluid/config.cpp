#include "fluid/config.hpp"

#include <algorithm>

#include "common/errors.hpp"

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

double FluidConfig::inlet_velocity(double t) const noexcept {
  const double u0 = inlet_superficial_velocity();
  if (!(ramp_time > 0.0)) return u0;
  return u0 * std::clamp(t / ramp_time, 0.0, 1.0);
}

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
