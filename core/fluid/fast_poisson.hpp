#pragma once
// Exact solver of the pressure operator of the column with coefficients that are uniform within
// each z-layer (docs/numerics.md §1.5 with layer-wise coefficients):
//   (L phi)_c = sum over the faces f of c of  b_f (phi_c - phi_nb) / h_f^2,
// b_f = bx(k), by(k) on the x- and y-faces of layer k and bz(k) on the z-faces k (between layers
// k-1 and k), zero normal gradient on the side walls (x, y) and at the inlet (z = 0), and
// phi = 0 on the outlet face z = Lz (ghost phi_g = -phi). Default: all b = 1, the Laplacian.
// The x and y directions are diagonalised by the orthonormal DCT-II (eigenvectors
// cos(pi k (i+1/2)/n), eigenvalues (2 - 2 cos(pi k/n))/h^2), applied as small dense matrix
// products; what is left is one tridiagonal system in z per (kx, ky) mode, solved with Thomas
// factors computed when the coefficients are set. It is the preconditioner of the
// variable-coefficient PCG (pressure_solver.hpp). Cost per application ~ 2 N (nx + ny) + 5 N
// multiply-adds for N = nx ny nz cells.
#include <vector>

#include "fluid/grid.hpp"

namespace fluidbed::fluid {

class FastPoisson {
 public:
  explicit FastPoisson(const Grid& grid);

  //! Layer coefficients: bx, by of size nz (the x- and y-faces of each layer), bz of size nz + 1
  //! (z-face k; bz[0], the inlet, is not used). All > 0.
  void set_layer_coefficients(const std::vector<double>& bx, const std::vector<double>& by,
                              const std::vector<double>& bz);

  //! x = L^-1 b, serially (b and x: grid.cells() values; `work`: work_size() values).
  void solve(const double* b, double* x, double* work) const;
  //! Size of the spectral work array: nz x ny x (nx rounded up to a multiple of 4).
  std::size_t work_size() const noexcept { return std::size_t(nz_) * modes(); }

  //! y = L x (the operator itself, for tests).
  void apply(const double* x, double* y) const;

  // Stages, for use inside an OpenMP parallel region (each thread its own range, barriers
  // between the stages): forward transform of layers [k0,k1) from b into work; z solves of
  // modes [m0,m1) in place in work; inverse transform of layers [k0,k1) from work into x.
  void forward_layers(const double* b, double* work, int k0, int k1) const;
  void solve_modes(double* work, int m0, int m1) const;
  void inverse_layers(const double* work, double* x, int k0, int k1) const;

  //! Transform modes per layer, including the padding of each kx row to a multiple of 4.
  int modes() const noexcept { return px_ * ny_; }
  int layers() const noexcept { return nz_; }

 private:
  //! out[0..px) = sum_{m<n} coef[m] rows[m][0..px) for rows of px_ doubles.
  void combine_rows(const double* coef, int n, const double* rows, double* out) const;

  int nx_, ny_, nz_, px_ = 0;
  double inv_dx2_, inv_dy2_, inv_dz2_;
  std::vector<double> bx_, by_, bz_;         // layer coefficients
  std::vector<double> lambda_x_, lambda_y_;  // 1-D Neumann eigenvalues per mode
  std::vector<double> cx_, cy_;              // DCT-II matrices C[k][i] (orthonormal); rows of C_x padded to px_
  std::vector<double> cxt_;                  // C_x transposed, C^T[i][k], rows padded to px_
  std::vector<double> cyt_;                  // C_y transposed
  std::vector<double> lower_;                // Thomas: coupling of layer k to k-1, -bz(k)/dz^2, [k]
  std::vector<double> inv_diag_;             // Thomas: 1/(d_k - l_k c'_{k-1}), [k][mode]
  std::vector<double> cprime_;               // Thomas: c'_k = u_k / denominator, [k][mode]
};

}  // namespace fluidbed::fluid
