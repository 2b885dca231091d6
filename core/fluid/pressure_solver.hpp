#pragma once
// Variable-coefficient pressure-correction equation of the projection (docs/numerics.md §1.2 step 3,
// §1.5), in the symmetric positive definite form A phi = b with
//   (A phi)_c = sum over the faces f of c of  beta_f (phi_c - phi_nb) / h_f^2,
// beta_f = eps_f^2 / A_f, no flux through the side walls and the inlet (Neumann), and phi = 0
// on the outlet face (ghost -phi, distance h/2: 2 beta (phi_c) / dz^2).
// Solved by preconditioned conjugate gradients; the preconditioner is the exact fast solver
// (fast_poisson.hpp) of the operator with the layer-mean coefficients (see Preconditioner). OpenMP: one parallel region
// per solve, work split by z-layers (and transform modes); dot products are summed per layer and the layer sums in a
// fixed order, so the result is bit-identical for any thread count.
#include <vector>

#include "fluid/fast_poisson.hpp"
#include "fluid/grid.hpp"

namespace fluidbed::fluid {

class PressureSolver {
 public:
  explicit PressureSolver(const Grid& grid);

  //! Face coefficients beta = eps_f^2/A_f [m^3 s/kg] on the three face lattices (grid order);
  //! values on wall and inlet faces are ignored, the outlet faces (z-face k = nz) are used.
  void set_coefficients(const double* beta_x, const double* beta_y, const double* beta_z);

  struct Result {
    int iterations = 0;
    double residual = 0.0;  //!< ||b - A x||_2 / reference (see solve())
    bool converged = false;
    bool finite = true;  //!< false if the iteration met a NaN or infinity
  };

  //! Solves A x = b. x holds the start guess on entry (warm start) and the solution on exit.
  //! Stops when ||b - A x||_2 <= tolerance * reference; with reference <= 0 (nothing flows, b = 0)
  //! it returns x = 0 at once. Uses the OpenMP threads of the caller's setting.
  Result solve(const double* b, double* x, double reference, double tolerance, int max_iterations);

  //! y = A x, serially (tests, diagnostics).
  void apply(const double* x, double* y) const;

  //! Preconditioner M (docs/fluid.md compares them):
  //!   laplacian         the constant-coefficient fast solver (docs/numerics.md §1.5)
  //!   scaled_laplacian  D^1/2 L D^1/2 with D = diag(A)/diag(L) (local coefficient level)
  //!   layered           (default) the fast solver with the layer means of the coefficients (exact for a
  //!                     bed that varies only with height)
  //!   scaled_layered    layered, with the diagonal scaling on top
  //! Takes effect at the next set_coefficients().
  enum class Preconditioner { laplacian, scaled_laplacian, layered, scaled_layered };
  void set_preconditioner(Preconditioner p) { preconditioner_ = p; }
  Preconditioner preconditioner() const noexcept { return preconditioner_; }

 private:
  void matvec_layers(const double* x_padded, double* y, int k0, int k1) const;

  Grid grid_;
  FastPoisson fast_;
  Preconditioner preconditioner_ = Preconditioner::layered;
  std::size_t n_ = 0, layer_ = 0;
  // Matrix, cell-centred, padded by one layer of zeros after the end:
  // diag_[c], and the couplings of c to its lower neighbours ax_[c] (c-1), ay_[c] (c-nx), az_[c] (c-layer).
  std::vector<double> diag_, ax_, ay_, az_;
  std::vector<double> inv_sqrt_d_;                // scaled preconditioners: 1/sqrt(diag(A)_c / diag(M)_c)
  std::vector<double> mean_x_, mean_y_, mean_z_;  // layer means of beta
  // Work vectors; x_ and p_ are padded by one layer of zeros on both sides.
  std::vector<double> x_, p_, r_, z_, q_, work_, layer_sum_a_, layer_sum_b_;
};

}  // namespace fluidbed::fluid
