#pragma once
// Settings of the gas-phase solver, read from the case's /fluid block and /domain/size
// (docs/case-reference.md; the case schema core/case/schema.json is the one source of the
// defaults and ranges).
#include <array>
#include <span>
#include <string>
#include <vector>

#include "case/case.hpp"
#include "common/vec3.hpp"

namespace fluidbed::fluid {

enum class Walls { free_slip, no_slip };
enum class Convection { van_leer, minmod, upwind };
//! Source of d(eps)/dt in the continuity equation (docs/numerics.md §1.2 step 3).
enum class EpsTimeDerivative { difference, solids_continuity };

std::string to_string(Walls w);
std::string to_string(Convection c);
std::string to_string(EpsTimeDerivative d);

//! A point of the inlet schedule: from `time` [s] on the inlet is `fraction` of U0 = u_mf u_over_umf
//! (linear to the next point).
struct InletPoint {
  double time = 0.0;      //!< [s]
  double fraction = 0.0;  //!< of U0 [-]
};

//! The fraction of U0 at time t of a schedule: the first value up to its first time, linear between
//! points, the last value after the last point. Points with equal times make a step. The ramp is
//! the schedule {0, 0}, {ramp_time, 1}: for 0 < t < ramp_time this is 0 + (1 - 0) (t - 0) / (ramp_time
//! - 0) = t / ramp_time exactly, the fraction the ramp had before schedules existed.
double schedule_fraction(std::span<const InletPoint> points, double t) noexcept;

struct FluidConfig {
  Vec3 domain{0.15, 0.15, 1.05};         //!< /domain/size [m]
  std::array<int, 3> cells{10, 10, 70};  //!< /fluid/cells
  double density = 1.2;                  //!< rho_f [kg/m^3]
  double viscosity = 1.568e-5;           //!< mu_f [Pa s]
  double u_mf = 0.0;                     //!< /fluid/inlet/u_mf [m/s]
  double u_over_umf = 0.0;               //!< /fluid/inlet/u_over_umf [-]
  double ramp_time = 0.1;                //!< linear inlet ramp from 0 [s]; 0: full inflow at once
  //! /fluid/inlet/schedule or /fluid/inlet/hold as fractions of U0 against time; empty: the ramp.
  std::vector<InletPoint> schedule;
  Walls walls = Walls::free_slip;
  Convection convection = Convection::van_leer;
  double eps_min = 0.3;  //!< /fluid/void_fraction/minimum: clipping at deposition
  EpsTimeDerivative eps_time_derivative = EpsTimeDerivative::difference;
  double pressure_tolerance = 1e-8;  //!< PCG: residual relative to the flux scale (docs/fluid.md)
  int pressure_max_iterations = 200;
  double max_cfl = 0.5;  //!< CFL guard: max |u_a| dt / h_a

  //! Superficial inlet velocity U0 = u_mf * u_over_umf [m/s].
  double inlet_superficial_velocity() const noexcept { return u_mf * u_over_umf; }
  //! The start-up in effect: `schedule`, or the ramp's points ({0, 0}, {ramp_time, 1}; {0, 1} without a ramp).
  std::vector<InletPoint> inlet_points() const;
  //! Superficial inlet velocity at time t: U0 times the schedule's (or the ramp's) fraction [m/s].
  double inlet_velocity(double t) const noexcept;
  //! The start-up in words for the log, e.g. "ramp 0.1 s" or "schedule (s, U/U0): 0 0, 0.2 0.35, ...".
  std::string describe_inlet() const;

  //! /domain/size and /fluid of a validated case (the schema holds the defaults and ranges; the
  //! member initialisers above equal the schema defaults, which tests/case checks). /fluid absent
  //! or null is an InputError here (a DEM-only case has no fluid solver).
  static FluidConfig from_case(const Case& c);
};

}  // namespace fluidbed::fluid
