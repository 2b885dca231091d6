#include "fluid/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "common/errors.hpp"
#include "common/text.hpp"

namespace fluidbed::fluid {
namespace {

// ---------------------------------------------------------------------------------------------
// TVD face values (docs/numerics.md §1.2): phi_f = phi_U + 1/2 psi(r) (phi_D - phi_U), written without
// the ratio r = (phi_U - phi_UU)/(phi_D - phi_U) so that it stays finite: limited(up, dn) = psi(r) dn.

template <Convection C>
inline double limited(double up, double dn) {
  if constexpr (C == Convection::van_leer) {
    // psi = (r + |r|)/(1 + |r|): the harmonic mean of the two slopes where they agree in sign.
    const double den = std::abs(up) + std::abs(dn);
    return den > 0.0 ? (up * std::abs(dn) + std::abs(up) * dn) / den : 0.0;
  } else if constexpr (C == Convection::minmod) {
    if (up * dn <= 0.0) return 0.0;
    return std::abs(up) < std::abs(dn) ? up : dn;
  } else {
    (void)up;
    (void)dn;
    return 0.0;
  }
}

//! Value on the control-volume face between nodes a and b (aa beyond a, bb beyond b) carried by
//! the flux F (> 0 from a to b). Pass aa = a or bb = b where no such node exists: that side
//! falls back to first-order upwind.
template <Convection C>
inline double face_value(double F, double aa, double a, double b, double bb) {
  return F >= 0.0 ? a + 0.5 * limited<C>(a - aa, b - a) : b + 0.5 * limited<C>(b - bb, a - b);
}

}  // namespace

void Exchange::reset(std::size_t cells, bool with_explicit_force, bool with_solids_flux) {
  eps.assign(cells, 1.0);
  K.assign(cells, 0.0);
  S.assign(cells, Vec3{});
  if (with_explicit_force)
    f_explicit.assign(cells, Vec3{});
  else
    f_explicit.clear();
  if (with_solids_flux)
    solids_flux.assign(cells, Vec3{});
  else
    solids_flux.clear();
}

Solver::Solver(const FluidConfig& config)
    : config_(config), grid_(config.cells, config.domain), pressure_solver_(grid_) {
  const std::size_t nc = grid_.cells();
  u_.assign(grid_.faces(0), 0.0);
  v_.assign(grid_.faces(1), 0.0);
  w_.assign(grid_.faces(2), 0.0);
  p_.assign(nc, 0.0);
  eps_.assign(nc, 1.0);
  phi_.assign(nc, 0.0);
  eps_new_.assign(nc, 1.0);
  for (auto* a : {&K_, &Sx_, &Sy_, &Sz_, &fx_, &fy_, &fz_, &Jx_, &Jy_, &Jz_}) a->assign(nc, 0.0);
  for (int a = 0; a < 3; ++a) {
    flux_[a].assign(grid_.faces(a), 0.0);
    grad_p_[a].assign(grid_.faces(a), 0.0);
    star_[a].assign(grid_.faces(a), 0.0);
    corr_[a].assign(grid_.faces(a), 0.0);
    beta_[a].assign(grid_.faces(a), 0.0);
    eps_face_[a].assign(grid_.faces(a), 0.0);
    normal_stress_[a].assign(nc, 0.0);
  }
  rhs_.assign(nc, 0.0);
  flux_scale_.assign(nc, 0.0);
  const int nx = grid_.nx(), ny = grid_.ny(), nz = grid_.nz();
  shear_xy_.assign(std::size_t(nx + 1) * (ny + 1) * nz, 0.0);
  shear_xz_.assign(std::size_t(nx + 1) * ny * (nz + 1), 0.0);
  shear_yz_.assign(std::size_t(nx) * (ny + 1) * (nz + 1), 0.0);
}

void Solver::set_exchange(const Exchange& ex) {
  const std::size_t nc = grid_.cells();
  auto bad_size = [&](const char* name, std::size_t got) {
    throw std::invalid_argument(std::string("fluid::Solver::set_exchange: ") + name + " has " + std::to_string(got) +
                                " values, the grid has " + std::to_string(nc) + " cells");
  };
  if (ex.eps.size() != nc) bad_size("eps", ex.eps.size());
  if (ex.K.size() != nc) bad_size("K", ex.K.size());
  if (ex.S.size() != nc) bad_size("S", ex.S.size());
  if (!ex.f_explicit.empty() && ex.f_explicit.size() != nc) bad_size("f_explicit", ex.f_explicit.size());
  if (!ex.solids_flux.empty() && ex.solids_flux.size() != nc) bad_size("solids_flux", ex.solids_flux.size());
  has_explicit_force_ = !ex.f_explicit.empty();
  has_solids_flux_ = !ex.solids_flux.empty();
  if (config_.eps_time_derivative == EpsTimeDerivative::solids_continuity && !has_solids_flux_)
    throw std::invalid_argument(
        "fluid::Solver::set_exchange: /fluid/void_fraction/time_derivative = solids_continuity needs solids_flux");
  for (std::size_t c = 0; c < nc; ++c) {
    const double e = ex.eps[c], k = ex.K[c];
    const bool ok = e > 0.0 && e <= 1.0 && k >= 0.0 && std::isfinite(k) && isfinite(ex.S[c]) &&
                    (!has_explicit_force_ || isfinite(ex.f_explicit[c])) &&
                    (!has_solids_flux_ || isfinite(ex.solids_flux[c]));
    if (!ok) {
      const int i = int(c % grid_.nx()), j = int((c / grid_.nx()) % grid_.ny()),
                kk = int(c / (grid_.nx() * grid_.ny()));
      throw RunError("fluid exchange: cell (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                     std::to_string(kk) + "): eps = " + printf_g(e, 4) + ", K = " + printf_g(k, 4) +
                     " (need 0 < eps <= 1, K >= 0 and finite S, f_exp); check the deposition and the drag closure");
    }
    eps_new_[c] = e;
    K_[c] = k;
    Sx_[c] = ex.S[c].x;
    Sy_[c] = ex.S[c].y;
    Sz_[c] = ex.S[c].z;
    const Vec3 f = has_explicit_force_ ? ex.f_explicit[c] : Vec3{};
    fx_[c] = f.x;
    fy_[c] = f.y;
    fz_[c] = f.z;
    const Vec3 J = has_solids_flux_ ? ex.solids_flux[c] : Vec3{};
    Jx_[c] = J.x;
    Jy_[c] = J.y;
    Jz_[c] = J.z;
  }
  // Before the first step the bed is already there: no d(eps)/dt from the empty start.
  if (steps_ == 0) eps_ = eps_new_;
}

// ---------------------------------------------------------------------------------------------
// Viscous stresses eps tau, tau = mu (grad u + grad u^T - 2/3 div u I), with the velocities of
// level n and eps of level n+1 (docs/numerics.md §1.2: explicit). Normal stresses at cell centres,
// shear stresses on the cell edges. Walls: free-slip carries no shear; no-slip uses the ghost
// -u (tangential velocity 0 on the wall). Inlet: the inflow has no tangential velocity. Outlet:
// zero normal gradient of the tangential velocity.
void Solver::viscous_stresses() {
  const int nx = grid_.nx(), ny = grid_.ny(), nz = grid_.nz();
  const double mu = config_.viscosity;
  const double idx = 1.0 / grid_.dx(), idy = 1.0 / grid_.dy(), idz = 1.0 / grid_.dz();
  const bool no_slip = config_.walls == Walls::no_slip;
  const Grid& g = grid_;
  const double* eps = eps_new_.data();
  auto U = [&](int i, int j, int k) { return u_[g.xface(i, j, k)]; };
  auto V = [&](int i, int j, int k) { return v_[g.yface(i, j, k)]; };
  auto W = [&](int i, int j, int k) { return w_[g.zface(i, j, k)]; };
  // eps with one layer of zero-gradient ghost cells: the mean of the 4 (padded) cells around an
  // edge is then the mean of the cells that exist (2 on a wall, 1 in a corner).
  const int px = nx + 2, py = ny + 2, pz = nz + 2;
  eps_padded_.resize(std::size_t(px) * py * pz);
  auto pad = [&](int i, int j, int k) -> double& {
    return eps_padded_[i + std::size_t(px) * (j + std::size_t(py) * k)];
  };
  auto clampi = [](int i, int n) { return i < 0 ? 0 : (i >= n ? n - 1 : i); };
  for (int k = 0; k < pz; ++k)
    for (int j = 0; j < py; ++j)
      for (int i = 0; i < px; ++i) pad(i, j, k) = eps[g.cell(clampi(i - 1, nx), clampi(j - 1, ny), clampi(k - 1, nz))];
  // Mean over the cells [i0, i1] x [j0, j1] x [k0, k1] around an edge (indices -1 and n are ghosts).
  auto edge_eps = [&](int i0, int i1, int j0, int j1, int k0, int k1) {
    return 0.125 * (pad(i0 + 1, j0 + 1, k0 + 1) + pad(i1 + 1, j0 + 1, k0 + 1) + pad(i0 + 1, j1 + 1, k0 + 1) +
                    pad(i1 + 1, j1 + 1, k0 + 1) + pad(i0 + 1, j0 + 1, k1 + 1) + pad(i1 + 1, j0 + 1, k1 + 1) +
                    pad(i0 + 1, j1 + 1, k1 + 1) + pad(i1 + 1, j1 + 1, k1 + 1));
  };

#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = g.cell(i, j, k);
          const double dudx = (U(i + 1, j, k) - U(i, j, k)) * idx;
          const double dvdy = (V(i, j + 1, k) - V(i, j, k)) * idy;
          const double dwdz = (W(i, j, k + 1) - W(i, j, k)) * idz;
          const double div = dudx + dvdy + dwdz;
          const double me = mu * eps[c];
          normal_stress_[0][c] = me * (2.0 * dudx - 2.0 / 3.0 * div);
          normal_stress_[1][c] = me * (2.0 * dvdy - 2.0 / 3.0 * div);
          normal_stress_[2][c] = me * (2.0 * dwdz - 2.0 / 3.0 * div);
        }

        // xy edges at (ia dx, ib dy, (k+1/2) dz)
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int ib = 0; ib <= ny; ++ib)
        for (int ia = 0; ia <= nx; ++ia) {
          const bool wall_x = ia == 0 || ia == nx, wall_y = ib == 0 || ib == ny;
          double t = 0.0;
          if ((wall_x && wall_y) || ((wall_x || wall_y) && !no_slip)) {
            t = 0.0;
          } else {
            const double e = edge_eps(ia - 1, ia, ib - 1, ib, k, k);
            if (wall_x)  // tangential v, normal x
              t = mu * e * (ia == 0 ? 2.0 * V(0, ib, k) : -2.0 * V(nx - 1, ib, k)) * idx;
            else if (wall_y)
              t = mu * e * (ib == 0 ? 2.0 * U(ia, 0, k) : -2.0 * U(ia, ny - 1, k)) * idy;
            else
              t = mu * e * ((U(ia, ib, k) - U(ia, ib - 1, k)) * idy + (V(ia, ib, k) - V(ia - 1, ib, k)) * idx);
          }
          shear_xy_[ia + std::size_t(nx + 1) * (ib + std::size_t(ny + 1) * k)] = t;
        }

        // xz edges at (ia dx, (j+1/2) dy, ib dz)
#pragma omp for schedule(static)
    for (int ib = 0; ib <= nz; ++ib)
      for (int j = 0; j < ny; ++j)
        for (int ia = 0; ia <= nx; ++ia) {
          const bool wall_x = ia == 0 || ia == nx;
          double t = 0.0;
          if (wall_x) {
            if (no_slip && ib > 0) {
              const double e = edge_eps(ia - 1, ia, j, j, ib - 1, ib);
              t = mu * e * (ia == 0 ? 2.0 * W(0, j, ib) : -2.0 * W(nx - 1, j, ib)) * idx;
            }
          } else {
            const double e = edge_eps(ia - 1, ia, j, j, ib - 1, ib);
            const double dwdx = (W(ia, j, ib) - W(ia - 1, j, ib)) * idx;
            double dudz;
            if (ib == 0)
              dudz = 2.0 * U(ia, j, 0) * idz;  // inflow without tangential velocity
            else if (ib == nz)
              dudz = 0.0;  // outlet: zero gradient
            else
              dudz = (U(ia, j, ib) - U(ia, j, ib - 1)) * idz;
            t = mu * e * (dudz + dwdx);
          }
          shear_xz_[ia + std::size_t(nx + 1) * (j + std::size_t(ny) * ib)] = t;
        }

        // yz edges at ((i+1/2) dx, ia dy, ib dz)
#pragma omp for schedule(static)
    for (int ib = 0; ib <= nz; ++ib)
      for (int ia = 0; ia <= ny; ++ia)
        for (int i = 0; i < nx; ++i) {
          const bool wall_y = ia == 0 || ia == ny;
          double t = 0.0;
          if (wall_y) {
            if (no_slip && ib > 0) {
              const double e = edge_eps(i, i, ia - 1, ia, ib - 1, ib);
              t = mu * e * (ia == 0 ? 2.0 * W(i, 0, ib) : -2.0 * W(i, ny - 1, ib)) * idy;
            }
          } else {
            const double e = edge_eps(i, i, ia - 1, ia, ib - 1, ib);
            const double dwdy = (W(i, ia, ib) - W(i, ia - 1, ib)) * idy;
            double dvdz;
            if (ib == 0)
              dvdz = 2.0 * V(i, ia, 0) * idz;
            else if (ib == nz)
              dvdz = 0.0;
            else
              dvdz = (V(i, ia, ib) - V(i, ia, ib - 1)) * idz;
            t = mu * e * (dvdz + dwdy);
          }
          shear_yz_[i + std::size_t(nx) * (ia + std::size_t(ny + 1) * ib)] = t;
        }
  }
}

// ---------------------------------------------------------------------------------------------
// Predictor (docs/numerics.md §1.2 step 2) on every face with a momentum equation:
//   A_f u* = rho eps_f u^n/dt - rho C(u^n) + V(u^n) - eps_f G p'^n + S_f + f_f,  A_f = rho eps_f/dt + K_f
// C is the advective term eps (u.grad)u in the form div(F u) - u div(F) over the staggered
// control volume, F the superficial face flux of level n, face values of u by the TVD limiter.
// Face values of eps, K, S, f: the mean of the two cells; the outlet face (half control volume)
// takes its cell's values.
namespace {

struct PredictorContext {
  const Grid* g;
  double rho, dt;
  const double *u, *v, *w, *p, *eps, *K, *S[3], *f[3];
  const double *Fx, *Fy, *Fz;
  const double *tau_n[3], *sxy, *sxz, *syz;
  double *star[3], *corr[3], *beta[3], *ef[3];
};

template <Convection C>
void predict_x(const PredictorContext& q) {
  const Grid& g = *q.g;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double idx = 1.0 / g.dx(), idy = 1.0 / g.dy(), idz = 1.0 / g.dz();
  auto U = [&](int i, int j, int k) { return q.u[g.xface(i, j, k)]; };
#pragma omp for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 1; i < nx; ++i) {
        const std::size_t f = g.xface(i, j, k), cl = g.cell(i - 1, j, k), cr = g.cell(i, j, k);
        const double P = q.u[f];
        // x: control-volume faces at the centres of cells i-1 (W) and i (E)
        const double FE = 0.5 * (q.Fx[f] + q.Fx[f + 1]);
        const double FW = 0.5 * (q.Fx[f - 1] + q.Fx[f]);
        const double uE =
            face_value<C>(FE, U(i - 1, j, k), P, U(i + 1, j, k), i + 2 <= nx ? U(i + 2, j, k) : U(i + 1, j, k));
        const double uW =
            face_value<C>(FW, i >= 2 ? U(i - 2, j, k) : U(i - 1, j, k), U(i - 1, j, k), P, U(i + 1, j, k));
        double conv = (FE * (uE - P) - FW * (uW - P)) * idx;
        // y: faces on the edges y = (j+1) dy (N) and j dy (S); walls carry no flux
        double cy = 0.0;
        if (j + 1 < ny) {
          const double FN = 0.5 * (q.Fy[g.yface(i - 1, j + 1, k)] + q.Fy[g.yface(i, j + 1, k)]);
          const double uN = face_value<C>(FN, j >= 1 ? U(i, j - 1, k) : P, P, U(i, j + 1, k),
                                          j + 2 < ny ? U(i, j + 2, k) : U(i, j + 1, k));
          cy += FN * (uN - P);
        }
        if (j >= 1) {
          const double FS = 0.5 * (q.Fy[g.yface(i - 1, j, k)] + q.Fy[g.yface(i, j, k)]);
          const double uS = face_value<C>(FS, j >= 2 ? U(i, j - 2, k) : U(i, j - 1, k), U(i, j - 1, k), P,
                                          j + 1 < ny ? U(i, j + 1, k) : P);
          cy -= FS * (uS - P);
        }
        // z: the outlet (zero gradient) carries nothing; the inlet brings u = 0
        double cz = 0.0;
        if (k + 1 < nz) {
          const double FT = 0.5 * (q.Fz[g.zface(i - 1, j, k + 1)] + q.Fz[g.zface(i, j, k + 1)]);
          const double uT = face_value<C>(FT, k >= 1 ? U(i, j, k - 1) : P, P, U(i, j, k + 1),
                                          k + 2 < nz ? U(i, j, k + 2) : U(i, j, k + 1));
          cz += FT * (uT - P);
        }
        {
          const double FB = 0.5 * (q.Fz[g.zface(i - 1, j, k)] + q.Fz[g.zface(i, j, k)]);
          double uB;
          if (k >= 1)
            uB = face_value<C>(FB, k >= 2 ? U(i, j, k - 2) : U(i, j, k - 1), U(i, j, k - 1), P,
                               k + 1 < nz ? U(i, j, k + 1) : P);
          else
            uB = FB >= 0.0 ? 0.0 : P;
          cz -= FB * (uB - P);
        }
        conv += cy * idy + cz * idz;
        const double visc = (q.tau_n[0][cr] - q.tau_n[0][cl]) * idx +
                            (q.sxy[i + std::size_t(nx + 1) * (j + 1 + std::size_t(ny + 1) * k)] -
                             q.sxy[i + std::size_t(nx + 1) * (j + std::size_t(ny + 1) * k)]) *
                                idy +
                            (q.sxz[i + std::size_t(nx + 1) * (j + std::size_t(ny) * (k + 1))] -
                             q.sxz[i + std::size_t(nx + 1) * (j + std::size_t(ny) * k)]) *
                                idz;
        const double ef = 0.5 * (q.eps[cl] + q.eps[cr]);
        const double A = q.rho * ef / q.dt + 0.5 * (q.K[cl] + q.K[cr]);
        const double rhs = q.rho * ef * P / q.dt - q.rho * conv + visc - ef * (q.p[cr] - q.p[cl]) * idx +
                           0.5 * (q.S[0][cl] + q.S[0][cr]) + 0.5 * (q.f[0][cl] + q.f[0][cr]);
        q.star[0][f] = rhs / A;
        q.corr[0][f] = ef / A;
        q.beta[0][f] = ef * (ef / A);
        q.ef[0][f] = ef;
      }
}

template <Convection C>
void predict_y(const PredictorContext& q) {
  const Grid& g = *q.g;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double idx = 1.0 / g.dx(), idy = 1.0 / g.dy(), idz = 1.0 / g.dz();
  auto Vv = [&](int i, int j, int k) { return q.v[g.yface(i, j, k)]; };
#pragma omp for schedule(static)
  for (int k = 0; k < nz; ++k)
    for (int j = 1; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t f = g.yface(i, j, k), cl = g.cell(i, j - 1, k), cr = g.cell(i, j, k);
        const double P = q.v[f];
        const std::size_t sy = std::size_t(nx);
        const double FN = 0.5 * (q.Fy[f] + q.Fy[f + sy]);
        const double FS = 0.5 * (q.Fy[f - sy] + q.Fy[f]);
        const double vN =
            face_value<C>(FN, Vv(i, j - 1, k), P, Vv(i, j + 1, k), j + 2 <= ny ? Vv(i, j + 2, k) : Vv(i, j + 1, k));
        const double vS =
            face_value<C>(FS, j >= 2 ? Vv(i, j - 2, k) : Vv(i, j - 1, k), Vv(i, j - 1, k), P, Vv(i, j + 1, k));
        double conv = (FN * (vN - P) - FS * (vS - P)) * idy;
        double cx = 0.0;
        if (i + 1 < nx) {
          const double FE = 0.5 * (q.Fx[g.xface(i + 1, j - 1, k)] + q.Fx[g.xface(i + 1, j, k)]);
          const double vE = face_value<C>(FE, i >= 1 ? Vv(i - 1, j, k) : P, P, Vv(i + 1, j, k),
                                          i + 2 < nx ? Vv(i + 2, j, k) : Vv(i + 1, j, k));
          cx += FE * (vE - P);
        }
        if (i >= 1) {
          const double FW = 0.5 * (q.Fx[g.xface(i, j - 1, k)] + q.Fx[g.xface(i, j, k)]);
          const double vW = face_value<C>(FW, i >= 2 ? Vv(i - 2, j, k) : Vv(i - 1, j, k), Vv(i - 1, j, k), P,
                                          i + 1 < nx ? Vv(i + 1, j, k) : P);
          cx -= FW * (vW - P);
        }
        double cz = 0.0;
        if (k + 1 < nz) {
          const double FT = 0.5 * (q.Fz[g.zface(i, j - 1, k + 1)] + q.Fz[g.zface(i, j, k + 1)]);
          const double vT = face_value<C>(FT, k >= 1 ? Vv(i, j, k - 1) : P, P, Vv(i, j, k + 1),
                                          k + 2 < nz ? Vv(i, j, k + 2) : Vv(i, j, k + 1));
          cz += FT * (vT - P);
        }
        {
          const double FB = 0.5 * (q.Fz[g.zface(i, j - 1, k)] + q.Fz[g.zface(i, j, k)]);
          double vB;
          if (k >= 1)
            vB = face_value<C>(FB, k >= 2 ? Vv(i, j, k - 2) : Vv(i, j, k - 1), Vv(i, j, k - 1), P,
                               k + 1 < nz ? Vv(i, j, k + 1) : P);
          else
            vB = FB >= 0.0 ? 0.0 : P;
          cz -= FB * (vB - P);
        }
        conv += cx * idx + cz * idz;
        const double visc = (q.tau_n[1][cr] - q.tau_n[1][cl]) * idy +
                            (q.sxy[i + 1 + std::size_t(nx + 1) * (j + std::size_t(ny + 1) * k)] -
                             q.sxy[i + std::size_t(nx + 1) * (j + std::size_t(ny + 1) * k)]) *
                                idx +
                            (q.syz[i + std::size_t(nx) * (j + std::size_t(ny + 1) * (k + 1))] -
                             q.syz[i + std::size_t(nx) * (j + std::size_t(ny + 1) * k)]) *
                                idz;
        const double ef = 0.5 * (q.eps[cl] + q.eps[cr]);
        const double A = q.rho * ef / q.dt + 0.5 * (q.K[cl] + q.K[cr]);
        const double rhs = q.rho * ef * P / q.dt - q.rho * conv + visc - ef * (q.p[cr] - q.p[cl]) * idy +
                           0.5 * (q.S[1][cl] + q.S[1][cr]) + 0.5 * (q.f[1][cl] + q.f[1][cr]);
        q.star[1][f] = rhs / A;
        q.corr[1][f] = ef / A;
        q.beta[1][f] = ef * (ef / A);
        q.ef[1][f] = ef;
      }
}

template <Convection C>
void predict_z(const PredictorContext& q) {
  const Grid& g = *q.g;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double idx = 1.0 / g.dx(), idy = 1.0 / g.dy(), idz = 1.0 / g.dz();
  auto W = [&](int i, int j, int k) { return q.w[g.zface(i, j, k)]; };
  // Lateral flux through the w control volume: mean of the two cells' faces below and above
  // the z-face; the outlet half volume has only the cell below.
  auto lateral_x = [&](int ia, int j, int k) {
    return k < nz ? 0.5 * (q.Fx[g.xface(ia, j, k - 1)] + q.Fx[g.xface(ia, j, k)]) : q.Fx[g.xface(ia, j, k - 1)];
  };
  auto lateral_y = [&](int i, int ja, int k) {
    return k < nz ? 0.5 * (q.Fy[g.yface(i, ja, k - 1)] + q.Fy[g.yface(i, ja, k)]) : q.Fy[g.yface(i, ja, k - 1)];
  };
#pragma omp for schedule(static)
  for (int k = 1; k <= nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t f = g.zface(i, j, k);
        const bool outlet = k == nz;
        const std::size_t cl = g.cell(i, j, k - 1);
        const std::size_t cr = outlet ? cl : g.cell(i, j, k);
        const double P = q.w[f];
        const double ihz = outlet ? 2.0 * idz : idz;  // the outlet face has half a control volume
        double cz = 0.0;
        if (!outlet) {
          const double FT = 0.5 * (q.Fz[f] + q.Fz[g.zface(i, j, k + 1)]);
          const double wT =
              face_value<C>(FT, W(i, j, k - 1), P, W(i, j, k + 1), k + 2 <= nz ? W(i, j, k + 2) : W(i, j, k + 1));
          cz += FT * (wT - P);
        }
        {
          const double FB = 0.5 * (q.Fz[g.zface(i, j, k - 1)] + q.Fz[f]);
          const double wB = face_value<C>(FB, k >= 2 ? W(i, j, k - 2) : W(i, j, k - 1), W(i, j, k - 1), P,
                                          k + 1 <= nz ? W(i, j, k + 1) : P);
          cz -= FB * (wB - P);
        }
        double cx = 0.0;
        if (i + 1 < nx) {
          const double FE = lateral_x(i + 1, j, k);
          const double wE = face_value<C>(FE, i >= 1 ? W(i - 1, j, k) : P, P, W(i + 1, j, k),
                                          i + 2 < nx ? W(i + 2, j, k) : W(i + 1, j, k));
          cx += FE * (wE - P);
        }
        if (i >= 1) {
          const double FW = lateral_x(i, j, k);
          const double wW = face_value<C>(FW, i >= 2 ? W(i - 2, j, k) : W(i - 1, j, k), W(i - 1, j, k), P,
                                          i + 1 < nx ? W(i + 1, j, k) : P);
          cx -= FW * (wW - P);
        }
        double cy = 0.0;
        if (j + 1 < ny) {
          const double FN = lateral_y(i, j + 1, k);
          const double wN = face_value<C>(FN, j >= 1 ? W(i, j - 1, k) : P, P, W(i, j + 1, k),
                                          j + 2 < ny ? W(i, j + 2, k) : W(i, j + 1, k));
          cy += FN * (wN - P);
        }
        if (j >= 1) {
          const double FS = lateral_y(i, j, k);
          const double wS = face_value<C>(FS, j >= 2 ? W(i, j - 2, k) : W(i, j - 1, k), W(i, j - 1, k), P,
                                          j + 1 < ny ? W(i, j + 1, k) : P);
          cy -= FS * (wS - P);
        }
        const double conv = cz * ihz + cx * idx + cy * idy;
        // Normal stress: zero gradient through the outlet.
        const double visc_n = outlet ? 0.0 : (q.tau_n[2][cr] - q.tau_n[2][cl]) * idz;
        const double visc = visc_n +
                            (q.sxz[i + 1 + std::size_t(nx + 1) * (j + std::size_t(ny) * k)] -
                             q.sxz[i + std::size_t(nx + 1) * (j + std::size_t(ny) * k)]) *
                                idx +
                            (q.syz[i + std::size_t(nx) * (j + 1 + std::size_t(ny + 1) * k)] -
                             q.syz[i + std::size_t(nx) * (j + std::size_t(ny + 1) * k)]) *
                                idy;
        const double ef = 0.5 * (q.eps[cl] + q.eps[cr]);
        const double A = q.rho * ef / q.dt + 0.5 * (q.K[cl] + q.K[cr]);
        const double grad = outlet ? (0.0 - q.p[cl]) * 2.0 * idz : (q.p[cr] - q.p[cl]) * idz;
        const double rhs = q.rho * ef * P / q.dt - q.rho * conv + visc - ef * grad + 0.5 * (q.S[2][cl] + q.S[2][cr]) +
                           0.5 * (q.f[2][cl] + q.f[2][cr]);
        q.star[2][f] = rhs / A;
        q.corr[2][f] = ef / A;
        q.beta[2][f] = ef * (ef / A);
        q.ef[2][f] = ef;
      }
}

template <Convection C>
void predict_all(const PredictorContext& q) {
#pragma omp parallel
  {
    predict_x<C>(q);
    predict_y<C>(q);
    predict_z<C>(q);
  }
}

}  // namespace

void Solver::predictor(double dt) {
  PredictorContext q;
  q.g = &grid_;
  q.rho = config_.density;
  q.dt = dt;
  q.u = u_.data();
  q.v = v_.data();
  q.w = w_.data();
  q.p = p_.data();
  q.eps = eps_new_.data();
  q.K = K_.data();
  q.S[0] = Sx_.data();
  q.S[1] = Sy_.data();
  q.S[2] = Sz_.data();
  q.f[0] = fx_.data();
  q.f[1] = fy_.data();
  q.f[2] = fz_.data();
  q.Fx = flux_[0].data();
  q.Fy = flux_[1].data();
  q.Fz = flux_[2].data();
  for (int a = 0; a < 3; ++a) {
    q.tau_n[a] = normal_stress_[a].data();
    q.star[a] = star_[a].data();
    q.corr[a] = corr_[a].data();
    q.beta[a] = beta_[a].data();
    q.ef[a] = eps_face_[a].data();
  }
  q.sxy = shear_xy_.data();
  q.sxz = shear_xz_.data();
  q.syz = shear_yz_.data();
  switch (config_.convection) {
    case Convection::van_leer:
      predict_all<Convection::van_leer>(q);
      break;
    case Convection::minmod:
      predict_all<Convection::minmod>(q);
      break;
    case Convection::upwind:
      predict_all<Convection::upwind>(q);
      break;
  }
}

// ---------------------------------------------------------------------------------------------
// Right-hand side of the projection (docs/numerics.md §1.2 step 3):
//   D((eps_f^2/A_f) G phi) = D(eps_f u*) + d(eps)/dt   ->   A phi = b,  b = -(D(eps_f u*) + d(eps)/dt)
// with the inlet flux U_in through the bottom faces and no flux through the walls. Also the
// flux scale sum |face fluxes|/h + |d eps/dt| per cell, the reference of the PCG residual.
// Returns the 2-norm of the flux scale.
double Solver::poisson_rhs(double dt, double inlet) {
  const Grid& g = grid_;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double idx = 1.0 / g.dx(), idy = 1.0 / g.dy(), idz = 1.0 / g.dz();
  const bool solids = config_.eps_time_derivative == EpsTimeDerivative::solids_continuity;
  const int nz_layers = nz;
  std::vector<double> layer_sq(nz_layers, 0.0);
  // Superficial predicted flux eps_f u* on a face (the same eps_f as in update_fluxes()).
  auto star_flux = [&](int a, std::size_t f) { return eps_face_[a][f] * star_[a][f]; };
#pragma omp parallel for schedule(static)
  for (int k = 0; k < nz; ++k) {
    double sq = 0.0;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = g.cell(i, j, k);
        const double fw = (i > 0) ? star_flux(0, g.xface(i, j, k)) : 0.0;
        const double fe = (i < nx - 1) ? star_flux(0, g.xface(i + 1, j, k)) : 0.0;
        const double fs = (j > 0) ? star_flux(1, g.yface(i, j, k)) : 0.0;
        const double fn = (j < ny - 1) ? star_flux(1, g.yface(i, j + 1, k)) : 0.0;
        const double fb = (k > 0) ? star_flux(2, g.zface(i, j, k)) : inlet;
        const double ft = star_flux(2, g.zface(i, j, k + 1));
        double deps;
        if (solids) {
          // d(eps)/dt = div((1-eps) u_s), face values the mean of the two cells, none through the boundary
          const double jw = (i > 0) ? 0.5 * (Jx_[c - 1] + Jx_[c]) : 0.0;
          const double je = (i < nx - 1) ? 0.5 * (Jx_[c] + Jx_[c + 1]) : 0.0;
          const double js = (j > 0) ? 0.5 * (Jy_[c - nx] + Jy_[c]) : 0.0;
          const double jn = (j < ny - 1) ? 0.5 * (Jy_[c] + Jy_[c + nx]) : 0.0;
          const std::size_t L = std::size_t(nx) * ny;
          const double jb = (k > 0) ? 0.5 * (Jz_[c - L] + Jz_[c]) : 0.0;
          const double jt = (k < nz - 1) ? 0.5 * (Jz_[c] + Jz_[c + L]) : 0.0;
          deps = (je - jw) * idx + (jn - js) * idy + (jt - jb) * idz;
        } else {
          deps = (eps_new_[c] - eps_[c]) / dt;
        }
        const double div = (fe - fw) * idx + (fn - fs) * idy + (ft - fb) * idz;
        rhs_[c] = -(div + deps);
        const double scale = (std::abs(fe) + std::abs(fw)) * idx + (std::abs(fn) + std::abs(fs)) * idy +
                             (std::abs(ft) + std::abs(fb)) * idz + std::abs(deps);
        flux_scale_[c] = scale;
        sq += scale * scale;
      }
    layer_sq[k] = sq;
  }
  double total = 0.0;
  for (double s : layer_sq) total += s;
  return std::sqrt(total);
}

// u^{n+1} = u* - (eps_f/A_f) G phi on every solved face; p' += phi.
void Solver::correct() {
  const Grid& g = grid_;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double idx = 1.0 / g.dx(), idy = 1.0 / g.dy(), idz = 1.0 / g.dz();
  const double* phi = phi_.data();
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 1; i < nx; ++i) {
          const std::size_t f = g.xface(i, j, k);
          u_[f] = star_[0][f] - corr_[0][f] * (phi[g.cell(i, j, k)] - phi[g.cell(i - 1, j, k)]) * idx;
        }
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 1; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t f = g.yface(i, j, k);
          v_[f] = star_[1][f] - corr_[1][f] * (phi[g.cell(i, j, k)] - phi[g.cell(i, j - 1, k)]) * idy;
        }
#pragma omp for schedule(static)
    for (int k = 1; k <= nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t f = g.zface(i, j, k);
          const double gphi = (k < nz) ? (phi[g.cell(i, j, k)] - phi[g.cell(i, j, k - 1)]) * idz
                                       : (0.0 - phi[g.cell(i, j, nz - 1)]) * 2.0 * idz;
          w_[f] = star_[2][f] - corr_[2][f] * gphi;
        }
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) p_[g.cell(i, j, k)] += phi[g.cell(i, j, k)];
  }
}

// Superficial fluxes eps_f u of the new level (eps_f of the predictor); inlet faces: the
// prescribed flux U_in, and w = U_in / eps of the bottom cell.
void Solver::update_fluxes(double inlet) {
  const Grid& g = grid_;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double* eps = eps_new_.data();
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i <= nx; ++i) {
          const std::size_t f = g.xface(i, j, k);
          flux_[0][f] = (i > 0 && i < nx) ? eps_face_[0][f] * u_[f] : 0.0;
        }
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t f = g.yface(i, j, k);
          flux_[1][f] = (j > 0 && j < ny) ? eps_face_[1][f] * v_[f] : 0.0;
        }
#pragma omp for schedule(static)
    for (int k = 0; k <= nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t f = g.zface(i, j, k);
          if (k == 0) {
            flux_[2][f] = inlet;
            w_[f] = inlet / eps[g.cell(i, j, 0)];
          } else {
            flux_[2][f] = eps_face_[2][f] * w_[f];
          }
        }
  }
}

void Solver::update_pressure_gradient() {
  const Grid& g = grid_;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double idx = 1.0 / g.dx(), idy = 1.0 / g.dy(), idz = 1.0 / g.dz();
#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i <= nx; ++i)
          grad_p_[0][g.xface(i, j, k)] =
              (i > 0 && i < nx) ? (p_[g.cell(i, j, k)] - p_[g.cell(i - 1, j, k)]) * idx : 0.0;
#pragma omp for schedule(static)
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i < nx; ++i)
          grad_p_[1][g.yface(i, j, k)] =
              (j > 0 && j < ny) ? (p_[g.cell(i, j, k)] - p_[g.cell(i, j - 1, k)]) * idy : 0.0;
#pragma omp for schedule(static)
    for (int k = 0; k <= nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          double gz = 0.0;
          if (k == nz)
            gz = (0.0 - p_[g.cell(i, j, nz - 1)]) * 2.0 * idz;
          else if (k > 0)
            gz = (p_[g.cell(i, j, k)] - p_[g.cell(i, j, k - 1)]) * idz;
          grad_p_[2][g.zface(i, j, k)] = gz;
        }
  }
}

// Diagnostics of the finished step and the CFL guard.
void Solver::measure(double dt, double t_new, double inlet) {
  const Grid& g = grid_;
  const int nx = g.nx(), ny = g.ny(), nz = g.nz();
  const double idx = 1.0 / g.dx(), idy = 1.0 / g.dy(), idz = 1.0 / g.dz();
  const double Vc = g.cell_volume();
  const std::size_t L = std::size_t(nx) * ny;
  const double lim[3] = {dt * idx, dt * idy, dt * idz};
  // CFL number of a face; a non-finite velocity counts as infinite so that the guard reports it.
  auto cfl_of = [&](int a, double vel) { return std::isfinite(vel) ? std::abs(vel) * lim[a] : HUGE_VAL; };
  struct Layer {
    double gas = 0.0, continuity = 0.0, cfl = 0.0;
    std::size_t cfl_face = 0;
    int cfl_axis = 2;
    double force[3] = {0.0, 0.0, 0.0};
  };
  // Per-layer partial results, combined in layer order (same bits for any thread count).
  std::vector<Layer> layers(nz + 1);
#pragma omp parallel for schedule(static)
  for (int k = 0; k <= nz; ++k) {
    Layer l;
    auto track = [&](int a, std::size_t f, double vel) {
      const double c = cfl_of(a, vel);
      if (c > l.cfl) l.cfl = c, l.cfl_face = f, l.cfl_axis = a;
    };
    // z-faces of this layer; exchange force of their momentum control volumes (outlet: half)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t f = g.zface(i, j, k);
        track(2, f, w_[f]);
        if (k > 0) {
          const std::size_t cl = g.cell(i, j, k - 1), cr = (k < nz) ? g.cell(i, j, k) : cl;
          const double vol = (k < nz) ? Vc : 0.5 * Vc;
          l.force[2] += vol * (0.5 * (Sz_[cl] + Sz_[cr]) + 0.5 * (fz_[cl] + fz_[cr]) - 0.5 * (K_[cl] + K_[cr]) * w_[f]);
        }
      }
    if (k < nz) {
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i <= nx; ++i) {
          const std::size_t f = g.xface(i, j, k);
          track(0, f, u_[f]);
          if (i > 0 && i < nx) {
            const std::size_t cl = g.cell(i - 1, j, k), cr = g.cell(i, j, k);
            l.force[0] +=
                Vc * (0.5 * (Sx_[cl] + Sx_[cr]) + 0.5 * (fx_[cl] + fx_[cr]) - 0.5 * (K_[cl] + K_[cr]) * u_[f]);
          }
        }
      for (int j = 0; j <= ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t f = g.yface(i, j, k);
          track(1, f, v_[f]);
          if (j > 0 && j < ny) {
            const std::size_t cl = g.cell(i, j - 1, k), cr = g.cell(i, j, k);
            l.force[1] +=
                Vc * (0.5 * (Sy_[cl] + Sy_[cr]) + 0.5 * (fy_[cl] + fy_[cr]) - 0.5 * (K_[cl] + K_[cr]) * v_[f]);
          }
        }
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const std::size_t c = g.cell(i, j, k);
          l.gas += (eps_new_[c] - eps_[c]) * Vc;
          const double div = (flux_[0][g.xface(i + 1, j, k)] - flux_[0][g.xface(i, j, k)]) * idx +
                             (flux_[1][g.yface(i, j + 1, k)] - flux_[1][g.yface(i, j, k)]) * idy +
                             (flux_[2][g.zface(i, j, k + 1)] - flux_[2][g.zface(i, j, k)]) * idz;
          l.continuity = std::max(l.continuity, std::abs((eps_new_[c] - eps_[c]) / dt + div));
        }
    }
    layers[k] = l;
  }

  StepDiagnostics d = diag_;
  d.time = t_new;
  d.inlet_velocity = inlet;
  double gas = 0.0, cont = 0.0, cfl = 0.0;
  std::size_t cfl_face = 0;
  int cfl_axis = 2;
  Vec3 force;
  for (const Layer& l : layers) {
    gas += l.gas;
    cont = std::max(cont, l.continuity);
    if (l.cfl > cfl) cfl = l.cfl, cfl_face = l.cfl_face, cfl_axis = l.cfl_axis;
    force += Vec3{l.force[0], l.force[1], l.force[2]};
  }
  double outflow = 0.0, row0 = 0.0, row1 = 0.0;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      outflow += flux_[2][g.zface(i, j, nz)];
      row0 += p_[g.cell(i, j, 0)];
      row1 += p_[g.cell(i, j, std::min(1, nz - 1))];
    }
  d.inflow = inlet * g.inlet_area();
  d.outflow = outflow * g.dx() * g.dy();
  d.gas_volume_rate = gas / dt;
  d.mass_balance_error = d.inflow - d.outflow - d.gas_volume_rate;
  d.max_continuity_residual = cont;
  d.pressure_drop = row0 / double(L);
  d.inlet_pressure = nz > 1 ? (1.5 * row0 - 0.5 * row1) / double(L) : row0 / double(L);
  d.max_cfl = cfl;
  d.exchange_force = force;
  diag_ = d;

  // The gas mass balance: inflow - outflow - d/dt of the gas volume is round-off in a converged
  // step (below 1e-8 of the inflow on the paper's beds); far above it the pressure solve did not
  // enforce continuity, and the velocities it leaves grow until the CFL guard sees them.
  const double flow_scale = std::max(std::abs(d.inflow), 1e-2 * config_.inlet_superficial_velocity() * g.inlet_area());
  const double allowed = 1e-4 * flow_scale + 1e-9 * Vc * double(nx) * ny * nz / dt;
  if (std::isfinite(d.mass_balance_error) && std::abs(d.mass_balance_error) > allowed) {
    std::ostringstream msg;
    msg << "fluid step to t = " << printf_g(t_new, 4) << " s: the gas mass balance is off by "
        << printf_g(d.mass_balance_error, 3) << " m^3/s (inflow " << printf_g(d.inflow, 4) << " m^3/s, limit "
        << printf_g(allowed, 3)
        << "): the pressure solve did not enforce continuity; tighten /fluid/pressure/tolerance (now "
        << printf_g(config_.pressure_tolerance, 3) << ") or raise /fluid/pressure/max_iterations";
    throw RunError(msg.str());
  }
  if (cfl > config_.max_cfl) {
    const auto dims = g.face_counts(cfl_axis);
    const int i = int(cfl_face % dims[0]), j = int((cfl_face / dims[0]) % dims[1]);
    const int k = int(cfl_face / (std::size_t(dims[0]) * dims[1]));
    const char* names[3] = {"u", "v", "w"};
    const char* lattice[3] = {"x", "y", "z"};
    const double vel = velocity(cfl_axis)[cfl_face];
    std::ostringstream msg;
    msg << "fluid step to t = " << printf_g(t_new, 4) << " s: ";
    if (std::isfinite(vel))
      msg << "CFL number " << printf_g(cfl, 4) << " exceeds /fluid/max_cfl = " << printf_g(config_.max_cfl, 4);
    else
      msg << "non-finite velocity";
    msg << " at " << lattice[cfl_axis] << "-face (" << i << ", " << j << ", " << k << ") where " << names[cfl_axis]
        << " = " << printf_g(vel, 4) << " m/s (dt = " << printf_g(dt, 4)
        << " s, h = " << printf_g(g.spacing(cfl_axis), 4)
        << " m); reduce /time/cfd_step, or check the exchange terms and the inlet";
    throw RunError(msg.str());
  }
}

void Solver::step(double dt, double t) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("fluid::Solver::step: dt must be > 0");
  const double t_new = t + dt;
  const double inlet = config_.inlet_velocity(t_new);

  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  viscous_stresses();
  predictor(dt);
  const auto t1 = Clock::now();
  times_.predictor += std::chrono::duration<double>(t1 - t0).count();
  const double reference = poisson_rhs(dt, inlet);
  pressure_solver_.set_coefficients(beta_[0].data(), beta_[1].data(), beta_[2].data());
  const auto res = pressure_solver_.solve(rhs_.data(), phi_.data(), reference, config_.pressure_tolerance,
                                          config_.pressure_max_iterations);
  diag_.pcg_iterations = res.iterations;
  diag_.flux_scale = reference;
  diag_.pcg_residual = res.residual;
  if (!res.finite)
    throw RunError("fluid step to t = " + printf_g(t_new, 4) +
                   " s: the pressure solve met a non-finite value; check the exchange terms (K, S) and the time step");
  if (!res.converged)
    throw RunError("fluid step to t = " + printf_g(t_new, 4) + " s: the pressure solve did not converge in " +
                   std::to_string(res.iterations) + " iterations (relative residual " + printf_g(res.residual, 4) +
                   ", /fluid/pressure/tolerance = " + printf_g(config_.pressure_tolerance, 4) +
                   "); raise /fluid/pressure/max_iterations or check the state");
  const auto t2 = Clock::now();
  times_.pressure += std::chrono::duration<double>(t2 - t1).count();
  correct();
  update_fluxes(inlet);
  update_pressure_gradient();
  times_.corrector += std::chrono::duration<double>(Clock::now() - t2).count();
  measure(dt, t_new, inlet);
  eps_ = eps_new_;
  ++steps_;
}

std::vector<Vec3> Solver::cell_velocity() const {
  const Grid& g = grid_;
  std::vector<Vec3> out(g.cells());
  for (int k = 0; k < g.nz(); ++k)
    for (int j = 0; j < g.ny(); ++j)
      for (int i = 0; i < g.nx(); ++i)
        out[g.cell(i, j, k)] = {0.5 * (u_[g.xface(i, j, k)] + u_[g.xface(i + 1, j, k)]),
                                0.5 * (v_[g.yface(i, j, k)] + v_[g.yface(i, j + 1, k)]),
                                0.5 * (w_[g.zface(i, j, k)] + w_[g.zface(i, j, k + 1)])};
  return out;
}

FluidState Solver::export_state() const {
  FluidState s;
  s.cells = grid_.counts();
  s.arrays = {{"u", u_},
              {"v", v_},
              {"w", w_},
              {"p", p_},
              {"eps", eps_},
              {"phi", phi_},
              {"eps_next", eps_new_},
              {"K", K_},
              {"Sx", Sx_},
              {"Sy", Sy_},
              {"Sz", Sz_},
              {"fx", fx_},
              {"fy", fy_},
              {"fz", fz_},
              {"Jx", Jx_},
              {"Jy", Jy_},
              {"Jz", Jz_},
              {"flux_x", flux_[0]},
              {"flux_y", flux_[1]},
              {"flux_z", flux_[2]},
              {"flags", {double(has_explicit_force_), double(has_solids_flux_), double(steps_)}}};
  return s;
}

void Solver::import_state(const FluidState& s) {
  ErrorList errors;
  const std::string where = "checkpoint: fluid state";
  if (s.cells != grid_.counts()) {
    errors.add(where + ": grid " + std::to_string(s.cells[0]) + "x" + std::to_string(s.cells[1]) + "x" +
               std::to_string(s.cells[2]) + " does not match the case's /fluid/cells " + std::to_string(grid_.nx()) +
               "x" + std::to_string(grid_.ny()) + "x" + std::to_string(grid_.nz()));
    errors.throw_if_any();
  }
  FluidState expected = export_state();
  for (const auto& [name, values] : expected.arrays) {
    const auto it = std::find_if(s.arrays.begin(), s.arrays.end(), [&](const auto& a) { return a.first == name; });
    if (it == s.arrays.end())
      errors.add(where + ": array '" + name + "' is missing");
    else if (it->second.size() != values.size())
      errors.add(where + ": array '" + name + "' has " + std::to_string(it->second.size()) + " values, expected " +
                 std::to_string(values.size()));
  }
  errors.throw_if_any();
  auto get = [&](const std::string& name) -> const std::vector<double>& {
    return std::find_if(s.arrays.begin(), s.arrays.end(), [&](const auto& a) { return a.first == name; })->second;
  };
  u_ = get("u");
  v_ = get("v");
  w_ = get("w");
  p_ = get("p");
  eps_ = get("eps");
  phi_ = get("phi");
  eps_new_ = get("eps_next");
  K_ = get("K");
  Sx_ = get("Sx");
  Sy_ = get("Sy");
  Sz_ = get("Sz");
  fx_ = get("fx");
  fy_ = get("fy");
  fz_ = get("fz");
  Jx_ = get("Jx");
  Jy_ = get("Jy");
  Jz_ = get("Jz");
  flux_[0] = get("flux_x");
  flux_[1] = get("flux_y");
  flux_[2] = get("flux_z");
  const auto& flags = get("flags");
  has_explicit_force_ = flags[0] != 0.0;
  has_solids_flux_ = flags[1] != 0.0;
  steps_ = (long long)flags[2];
  update_pressure_gradient();
}

}  // namespace fluidbed::fluid
