// The pressure equation: the exact constant-coefficient fast solver and the PCG around it.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "fluid/fast_poisson.hpp"
#include "fluid/pressure_solver.hpp"

using namespace fluidbed;
using fluid::Grid;

namespace {

double max_abs(const std::vector<double>& a) {
  double m = 0.0;
  for (double x : a) m = std::max(m, std::abs(x));
  return m;
}

std::vector<double> random_vector(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  std::vector<double> v(n);
  for (auto& x : v) x = d(rng);
  return v;
}

}  // namespace

TEST_CASE("FastPoisson solves its own operator to round-off", "[fluid][pressure]") {
  // Paper grid, an anisotropic grid, and degenerate single-cell directions.
  const std::vector<Grid> grids{Grid({10, 10, 70}, {0.15, 0.15, 1.05}), Grid({7, 5, 12}, {0.07, 0.2, 0.3}),
                                Grid({1, 1, 9}, {0.01, 0.01, 0.09}), Grid({4, 3, 1}, {0.04, 0.03, 0.01})};
  for (const Grid& g : grids) {
    const fluid::FastPoisson fp(g);
    const auto x = random_vector(g.cells(), 7);
    std::vector<double> b(g.cells()), y(g.cells()), work(fp.work_size());
    fp.apply(x.data(), b.data());
    fp.solve(b.data(), y.data(), work.data());
    for (std::size_t c = 0; c < g.cells(); ++c) y[c] -= x[c];
    // Reference: x itself; tolerance: round-off times the condition number (~1e4 for 70 cells).
    CHECK(max_abs(y) < 1e-10);
  }
}

TEST_CASE("PCG with constant coefficients converges in one iteration", "[fluid][pressure]") {
  const Grid g({10, 10, 70}, {0.15, 0.15, 1.05});
  fluid::PressureSolver ps(g);
  const double beta = 8.3e-5;  // dt/rho of an empty cell
  std::vector<double> bx(g.faces(0), beta), by(g.faces(1), beta), bz(g.faces(2), beta);
  const auto b = random_vector(g.cells(), 3);
  for (auto p : {fluid::PressureSolver::Preconditioner::laplacian, fluid::PressureSolver::Preconditioner::layered,
                 fluid::PressureSolver::Preconditioner::scaled_laplacian,
                 fluid::PressureSolver::Preconditioner::scaled_layered}) {
    ps.set_preconditioner(p);
    ps.set_coefficients(bx.data(), by.data(), bz.data());
    std::vector<double> x(g.cells(), 0.0);
    const double ref = std::sqrt(double(g.cells()));
    const auto res = ps.solve(b.data(), x.data(), ref, 1e-10, 50);
    CHECK(res.converged);
    CHECK(res.iterations == 1);
    std::vector<double> ax(g.cells());
    ps.apply(x.data(), ax.data());
    for (std::size_t c = 0; c < g.cells(); ++c) ax[c] -= b[c];
    CHECK(max_abs(ax) < 1e-10);
  }
}

TEST_CASE("PCG converges in few iterations for a bed-like coefficient field", "[fluid][pressure]") {
  // beta = eps^2/(rho eps/dt + K): a packed bed (eps 0.4, K 2.2e3) in the lower 20 cell rows,
  // cell-to-cell noise of +-20 % in it, empty gas above (docs/numerics.md §1.5: contrast ~4-10x).
  const Grid g({10, 10, 70}, {0.15, 0.15, 1.05});
  const double rho = 1.2, dt = 1e-4;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> noise(0.8, 1.2);
  std::vector<double> eps(g.cells()), K(g.cells());
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i) {
        const bool bed = k < 20;
        eps[g.cell(i, j, k)] = bed ? std::min(0.4 * noise(rng), 1.0) : 1.0;
        K[g.cell(i, j, k)] = bed ? 2.2e3 * noise(rng) : 0.0;
      }
  std::vector<double> beta[3];
  for (int a = 0; a < 3; ++a) {
    beta[a].assign(g.faces(a), 0.0);
    const auto d = g.face_counts(a);
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          int lo[3] = {i, j, k};
          lo[a] -= 1;
          const int hi[3] = {i, j, k};
          const bool has_lo = lo[a] >= 0, has_hi = hi[a] < g.count(a);
          const std::size_t cl = has_lo ? g.cell(lo[0], lo[1], lo[2]) : 0,
                            ch = has_hi ? g.cell(hi[0], hi[1], hi[2]) : 0;
          const double e = has_lo && has_hi ? 0.5 * (eps[cl] + eps[ch]) : has_lo ? eps[cl] : eps[ch];
          const double kf = has_lo && has_hi ? 0.5 * (K[cl] + K[ch]) : has_lo ? K[cl] : K[ch];
          beta[a][g.face(a, i, j, k)] = e * e / (rho * e / dt + kf);
        }
  }
  fluid::PressureSolver ps(g);
  const auto b = random_vector(g.cells(), 5);
  double ref = 0.0;
  for (double x : b) ref += x * x;
  ref = std::sqrt(ref);
  for (auto p : {fluid::PressureSolver::Preconditioner::laplacian, fluid::PressureSolver::Preconditioner::layered,
                 fluid::PressureSolver::Preconditioner::scaled_laplacian,
                 fluid::PressureSolver::Preconditioner::scaled_layered}) {
    ps.set_preconditioner(p);
    ps.set_coefficients(beta[0].data(), beta[1].data(), beta[2].data());
    std::vector<double> x(g.cells(), 0.0);
    const auto res = ps.solve(b.data(), x.data(), ref, 1e-8, 200);
    REQUIRE(res.converged);
    // The true residual, recomputed independently of the iteration.
    std::vector<double> ax(g.cells());
    ps.apply(x.data(), ax.data());
    double r2 = 0.0;
    for (std::size_t c = 0; c < g.cells(); ++c) r2 += (ax[c] - b[c]) * (ax[c] - b[c]);
    CHECK(std::sqrt(r2) <= 1.01e-8 * ref);
    // docs/numerics.md §1.5 expects 5-10 iterations to 1e-8 from a cold start for a smooth contrast;
    // random noise in every bed cell is harder. Bound: 40 (CG without preconditioner needs ~150).
    INFO("preconditioner " << int(p) << ": " << res.iterations << " iterations");
    CHECK(res.iterations <= 40);
  }
}
