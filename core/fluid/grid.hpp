#pragma once
// The uniform fluid grid of the column [0,Lx]x[0,Ly]x[0,Lz] (z up, inlet at z = 0) and its
// staggered (MAC) lattices, docs/numerics.md §1.2:
//   cells    nx x ny x nz, centres ((i+1/2)dx, (j+1/2)dy, (k+1/2)dz): eps, p', K, S, f_exp
//   x-faces  (nx+1) x ny x nz at (i dx, (j+1/2)dy, (k+1/2)dz): u, G_x p'
//   y-faces  nx x (ny+1) x nz at ((i+1/2)dx, j dy, (k+1/2)dz): v, G_y p'
//   z-faces  nx x ny x (nz+1) at ((i+1/2)dx, (j+1/2)dy, k dz): w, G_z p'
// Every lattice is stored x fastest, then y, then z.
#include <array>
#include <cmath>
#include <cstddef>

#include "common/vec3.hpp"

namespace fluidbed::fluid {

class Grid {
 public:
  Grid() = default;
  //! cells: positive counts per axis; size: domain edges [m] (> 0). Throws std::invalid_argument
  //! otherwise (the case reader validates before it gets here).
  Grid(std::array<int, 3> cells, Vec3 size);

  int nx() const noexcept { return n_[0]; }
  int ny() const noexcept { return n_[1]; }
  int nz() const noexcept { return n_[2]; }
  int count(int axis) const noexcept { return n_[axis]; }
  std::array<int, 3> counts() const noexcept { return n_; }
  double spacing(int axis) const noexcept { return h_[axis]; }
  double dx() const noexcept { return h_[0]; }
  double dy() const noexcept { return h_[1]; }
  double dz() const noexcept { return h_[2]; }
  double length(int axis) const noexcept { return size_[axis]; }
  Vec3 size() const noexcept { return {size_[0], size_[1], size_[2]}; }

  std::size_t cells() const noexcept { return std::size_t(n_[0]) * n_[1] * n_[2]; }
  double cell_volume() const noexcept { return h_[0] * h_[1] * h_[2]; }
  double domain_volume() const noexcept { return size_[0] * size_[1] * size_[2]; }
  //! Cross-section normal to z (inlet area) [m^2].
  double inlet_area() const noexcept { return size_[0] * size_[1]; }

  std::size_t cell(int i, int j, int k) const noexcept {
    return std::size_t(i) + std::size_t(n_[0]) * (std::size_t(j) + std::size_t(n_[1]) * k);
  }
  //! Dimensions of the face lattice normal to `axis` (that axis has one more node than cells).
  std::array<int, 3> face_counts(int axis) const noexcept {
    std::array<int, 3> d = n_;
    d[axis] += 1;
    return d;
  }
  std::size_t faces(int axis) const noexcept {
    const auto d = face_counts(axis);
    return std::size_t(d[0]) * d[1] * d[2];
  }
  //! Index of face (i,j,k) of the lattice normal to `axis`.
  std::size_t face(int axis, int i, int j, int k) const noexcept {
    return std::size_t(i) + face_stride_y_[axis] * std::size_t(j) + face_stride_z_[axis] * std::size_t(k);
  }
  //! Index steps of the face lattice normal to `axis` for a unit step in y and in z.
  std::size_t face_stride_y(int axis) const noexcept { return face_stride_y_[axis]; }
  std::size_t face_stride_z(int axis) const noexcept { return face_stride_z_[axis]; }
  std::size_t xface(int i, int j, int k) const noexcept { return face(0, i, j, k); }
  std::size_t yface(int i, int j, int k) const noexcept { return face(1, i, j, k); }
  std::size_t zface(int i, int j, int k) const noexcept { return face(2, i, j, k); }

  //! Index i of the cell interval [i h, (i+1) h) that holds x along `axis`, faces computed as
  //! i * h exactly, without clamping (x is limited to [-2h, L + 2h] first, which keeps the index
  //! small and does not change which side of the domain a point lies on). NaN maps to 0.
  int floor_index(int axis, double x) const noexcept {
    const double h = h_[axis];
    if (!(x >= -2.0 * h)) x = -2.0 * h;  // also NaN
    if (x > size_[axis] + 2.0 * h) x = size_[axis] + 2.0 * h;
    int i = int(std::floor(x * inv_h_[axis]));
    if (x < i * h)
      --i;  // correct the rounding of x / h against the faces i h
    else if (x >= (i + 1) * h)
      ++i;
    return i;
  }
  //! Cell index along `axis` of coordinate x: floor_index clamped to [0, n-1]. Points outside
  //! the domain fold into the adjacent interior cell (docs/numerics.md §9: a point on a face belongs
  //! to the upper cell, a point at x = Lx to cell n-1). NaN maps to 0; callers check finiteness.
  int cell_index(int axis, double x) const noexcept {
    const int i = floor_index(axis, x);
    return i < 0 ? 0 : (i >= n_[axis] ? n_[axis] - 1 : i);
  }
  Vec3 cell_centre(int i, int j, int k) const noexcept {
    return {(i + 0.5) * h_[0], (j + 0.5) * h_[1], (k + 0.5) * h_[2]};
  }

 private:
  std::array<int, 3> n_{0, 0, 0};
  std::array<double, 3> size_{0, 0, 0}, h_{0, 0, 0}, inv_h_{0, 0, 0};
  std::array<std::size_t, 3> face_stride_y_{0, 0, 0}, face_stride_z_{0, 0, 0};
};

}  // namespace fluidbed::fluid
