#pragma once
// The gas phase: volume-averaged Navier-Stokes, model A (paper Eqs. 6-8; docs/numerics.md §1.1-1.4),
//   d(eps)/dt + div(eps u) = 0                                                        (6)
//   rho eps (du/dt + u.grad u) = -eps grad p' + div(eps tau) - K u + S + f_exp        (7)
// with p' = p - rho_f g.x (the hydrostatic head of the gas removed, so gravity drops out of (7)),
// u the interstitial velocity, and the particle exchange R_fp = -K u + S + f_exp of Eq. 8 split
// into an implicit part K = sum w beta / V and explicit parts S = sum w beta v_p / V and
// f_exp = -sum w F_lift / V (docs/numerics.md §1.3). Staggered MAC grid (grid.hpp), advective form with
// a TVD convection, explicit viscous stress, drag implicit in the diagonal, and an incremental
// pressure projection whose Poisson coefficient is eps_f^2/A_f (docs/numerics.md §1.2), solved by PCG
// (pressure_solver.hpp). Boundary conditions: uniform superficial inflow U_in(t) through z = 0
// (ramped), p' = 0 on the outlet face z = Lz with zero-gradient velocity, side walls with zero
// normal flux and free-slip (default) or no-slip tangential velocity. docs/fluid.md has the
// discretisation in full.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "common/vec3.hpp"
#include "fluid/config.hpp"
#include "fluid/grid.hpp"
#include "fluid/pressure_solver.hpp"

namespace fluidbed::fluid {

//! The particle side of a fluid step, cell-centred (grid.cells() values each), filled by the
//! coupling's deposition (coupling/deposition.hpp) at t^{n+1}.
struct Exchange {
  std::vector<double> eps;        //!< fluid fraction eps^{n+1}, in (0, 1] (already clipped) [-]
  std::vector<double> K;          //!< implicit drag coefficient sum_p w beta_p / V_c [kg m^-3 s^-1]
  std::vector<Vec3> S;            //!< explicit drag part sum_p w beta_p v_p / V_c [N m^-3]
  std::vector<Vec3> f_explicit;   //!< other explicit forces on the gas, -sum_p w F_L / V_c [N m^-3]; empty: none
  std::vector<Vec3> solids_flux;  //!< (1-eps) u_s = sum_p w V_p v_p / V_c [m/s]; used by the
                                  //!< solids_continuity option only; empty: none
  //! Sizes every array for `cells` (empty optional arrays stay empty unless asked) with eps = 1 and zeros.
  void reset(std::size_t cells, bool with_explicit_force, bool with_solids_flux);
};

//! What one step measured. Volumes are gas volumes (the gas is incompressible).
struct StepDiagnostics {
  double time = 0.0;            //!< t^{n+1} [s]
  double inlet_velocity = 0.0;  //!< superficial U_in(t^{n+1}) [m/s]
  int pcg_iterations = 0;
  double pcg_residual = 0.0;             //!< final ||r||_2 / flux_scale (docs/fluid.md)
  double flux_scale = 0.0;               //!< ||sum_faces |eps_f u*|/h + |d eps/dt| ||_2 over the cells [1/s]
  double max_continuity_residual = 0.0;  //!< max over cells |(eps^{n+1}-eps^n)/dt + div(eps u)^{n+1}| [1/s]
  double inflow = 0.0;                   //!< U_in A [m^3/s]
  double outflow = 0.0;                  //!< flux through the outlet face [m^3/s]
  double gas_volume_rate = 0.0;          //!< d/dt sum eps V over the step [m^3/s]
  double mass_balance_error = 0.0;       //!< inflow - outflow - gas_volume_rate [m^3/s]
  double pressure_drop = 0.0;            //!< mean p' over the bottom cell row minus p' at the outlet (0) [Pa]
  double inlet_pressure = 0.0;           //!< mean p' extrapolated linearly to the inlet plane z = 0 [Pa]
  double max_cfl = 0.0;                  //!< max over faces |u_a| dt / h_a
  Vec3 exchange_force;                   //!< force of the particles on the gas, sum over the momentum
                                         //!< control volumes of V (S + f_exp - K u^{n+1}) [N]
};

//! Wall time of the parts of step() [s], accumulated since construction (fluidbed bench coupled):
//! one clock read per part per step. Not part of the state.
struct StepTimes {
  double predictor = 0.0;  //!< viscous stresses and the momentum predictor u*
  double pressure = 0.0;   //!< Poisson right-hand side and the PCG solve
  double corrector = 0.0;  //!< velocity correction, face fluxes, pressure gradient
};

//! Everything the solver evolves, for checkpoints: a resumed solver continues bit-identically.
struct FluidState {
  std::array<int, 3> cells{0, 0, 0};
  std::vector<std::pair<std::string, std::vector<double>>> arrays;  //!< name -> values, fixed order
};

class Solver {
 public:
  explicit Solver(const FluidConfig& config);

  const Grid& grid() const noexcept { return grid_; }
  const FluidConfig& config() const noexcept { return config_; }

  //! Sets the particle side for the next step(s): it stays in force until replaced. Before the
  //! first call: no particles (eps = 1, K = S = f = 0). A call before the first step also sets
  //! the initial fluid fraction eps^0 (the bed is there from the start). Sizes must match the grid
  //! (std::invalid_argument otherwise); an eps outside (0, 1] or a non-finite value throws
  //! RunError naming the cell.
  void set_exchange(const Exchange& exchange);

  //! Advances the gas from t to t + dt (t: time at the start of the step; the inlet uses
  //! U_in(t + dt)). Throws RunError when the CFL guard fires (naming the face, the velocity and
  //! the limit), when the pressure solve fails or does not converge, or on a non-finite state.
  void step(double dt, double t);

  // --- state on the MAC lattices (grid.hpp), after the last step
  const std::vector<double>& u() const noexcept { return u_; }  //!< interstitial, x-faces [m/s]
  const std::vector<double>& v() const noexcept { return v_; }  //!< y-faces [m/s]
  const std::vector<double>& w() const noexcept { return w_; }  //!< z-faces; k = 0 is the inlet [m/s]
  //! Face velocity of lattice `axis` (0: u, 1: v, 2: w).
  const std::vector<double>& velocity(int axis) const noexcept { return axis == 0 ? u_ : axis == 1 ? v_ : w_; }
  //! p' = p - rho_f g.x at cell centres [Pa]; p' = 0 on the outlet face.
  const std::vector<double>& pressure() const noexcept { return p_; }
  //! eps at cell centres (the one of the last step, i.e. eps^{n+1} once stepped).
  const std::vector<double>& fluid_fraction() const noexcept { return eps_; }
  //! G p' on the faces of lattice `axis` [Pa/m]: the discrete gradient used in the momentum
  //! equation; 0 on wall and inlet faces (no momentum equation there), defined on the outlet faces.
  const std::vector<double>& pressure_gradient(int axis) const noexcept { return grad_p_[axis]; }
  //! Superficial face flux eps_f u of lattice `axis` [m/s] (inlet: U_in, walls: 0).
  const std::vector<double>& face_flux(int axis) const noexcept { return flux_[axis]; }
  //! Cell-centred interstitial velocity (mean of the two faces per axis), for output.
  std::vector<Vec3> cell_velocity() const;

  const StepDiagnostics& diagnostics() const noexcept { return diag_; }
  const StepTimes& step_times() const noexcept { return times_; }
  long long steps() const noexcept { return steps_; }

  FluidState export_state() const;
  //! Restores a state of export_state(); throws InputError when its grid or arrays do not match.
  void import_state(const FluidState& state);

  //! Pressure preconditioner choice (benchmarks and tests compare them).
  void set_preconditioner(PressureSolver::Preconditioner p) { pressure_solver_.set_preconditioner(p); }

 private:
  void face_coefficients(double dt);
  void viscous_stresses();
  void predictor(double dt);
  double poisson_rhs(double dt, double inlet);
  void correct();
  void update_fluxes(double inlet);
  void update_pressure_gradient();
  void measure(double dt, double t_new, double inlet);

  FluidConfig config_;
  Grid grid_;
  PressureSolver pressure_solver_;
  long long steps_ = 0;

  // State
  std::vector<double> u_, v_, w_, p_, eps_, phi_;
  // Exchange (cell-centred)
  std::vector<double> eps_new_, K_, Sx_, Sy_, Sz_, fx_, fy_, fz_, Jx_, Jy_, Jz_;
  bool has_explicit_force_ = false, has_solids_flux_ = false;
  // Derived per step
  std::array<std::vector<double>, 3> flux_;      // superficial face flux at the current level
  std::array<std::vector<double>, 3> grad_p_;    // G p' on faces
  std::array<std::vector<double>, 3> star_;      // predicted velocity u*
  std::array<std::vector<double>, 3> corr_;      // eps_f / A_f
  std::array<std::vector<double>, 3> beta_;      // eps_f^2 / A_f
  std::array<std::vector<double>, 3> eps_face_;  // eps_f of the new level
  std::vector<double> rhs_, flux_scale_;
  // Viscous stresses: cell-centred normal stresses eps*tau_aa, edge shear stresses eps*tau_ab
  std::array<std::vector<double>, 3> normal_stress_;
  std::vector<double> shear_xy_, shear_xz_, shear_yz_;
  std::vector<double> eps_padded_;  // eps with zero-gradient ghost cells (edge means)
  StepDiagnostics diag_;
  StepTimes times_;
};

}  // namespace fluidbed::fluid
