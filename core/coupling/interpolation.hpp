#pragma once
// Grid -> particle (docs/numerics.md §3): at each particle centre
//   u_f   each MAC velocity component trilinearly from its own face lattice
//   eps   trilinearly from the cell centres, clamped to [eps_min, 1]
//   G p'  each face-gradient component trilinearly from its face lattice (the same discrete
//         gradient the gas momentum uses; the particle force is F_p = -V_p G p' - rho_f V_p g)
// Beyond the outermost nodes the lattices are continued by ghost values: tangential velocity
// mirrored at walls (free-slip: equal, no-slip: opposite, i.e. zero on the wall), zero at the
// inlet plane (the inflow has no tangential velocity), zero gradient at the outlet; eps and G p'
// with zero gradient everywhere. G p' has no equation on wall and inlet faces: there it takes
// the value of the adjacent interior face. Points outside the domain are clamped onto it.
#include <span>
#include <vector>

#include "common/vec3.hpp"
#include "fluid/config.hpp"
#include "fluid/grid.hpp"
#include "particles/particle_store.hpp"

namespace fluidbed::fluid {
class Solver;
}

namespace fluidbed::coupling {

class Interpolation {
 public:
  Interpolation(const fluid::Grid& grid, fluid::Walls walls, double eps_min);

  //! Takes the fields of the solver's last step.
  void update(const fluid::Solver& solver);
  //! Takes raw fields on the grid's lattices: u, v, w and G p' per face lattice (grid order),
  //! eps at the cell centres.
  void update(const std::vector<double>& u, const std::vector<double>& v, const std::vector<double>& w,
              const std::vector<double>& eps, const std::vector<double>& grad_x, const std::vector<double>& grad_y,
              const std::vector<double>& grad_z);

  struct Sample {
    Vec3 velocity;           //!< interstitial gas velocity [m/s]
    double fluid_fraction;   //!< eps, clamped to [eps_min, 1]
    Vec3 pressure_gradient;  //!< G p' [Pa/m]
  };
  Sample at(const Vec3& x) const;

  //! Every point at once (OpenMP; each output independent, so the result does not depend on the
  //! thread count). An empty output span is skipped.
  void interpolate(std::span<const Vec3> positions, std::span<Vec3> velocity, std::span<double> fluid_fraction,
                   std::span<Vec3> pressure_gradient) const;
  void interpolate(const ParticleStore& store, std::span<Vec3> velocity, std::span<double> fluid_fraction,
                   std::span<Vec3> pressure_gradient) const {
    interpolate(std::span<const Vec3>(store.position), velocity, fluid_fraction, pressure_gradient);
  }

 private:
  // A padded lattice: per axis either face nodes (i h, n+1 of them) or centre nodes with one
  // ghost on each side ((i - 1/2) h for i = 0..n+1). Values interleaved `width` per node.
  struct Lattice {
    int dims[3] = {0, 0, 0};
    bool face[3] = {false, false, false};
    int width = 1;
    std::vector<double> values;
    std::size_t index(int i, int j, int k) const {
      return (std::size_t(i) + std::size_t(dims[0]) * (j + std::size_t(dims[1]) * k)) * width;
    }
  };
  void setup(Lattice& l, int face_axis, int width) const;
  //! Fills component `slot` of a lattice from a grid array (face lattice `axis`, or cells if
  //! axis < 0) and the ghost rules; `tangential_sign`: ghost factor at the side walls (+1 or -1),
  //! `inlet_sign`, `outlet_sign` for the z ghosts (0 means "not a centre axis in z").
  void fill(Lattice& l, int slot, const std::vector<double>& src, int axis, double wall_sign, double inlet_sign,
            bool extend_face_ends) const;

  fluid::Grid grid_;
  fluid::Walls walls_;
  double eps_min_;
  int n_[3];
  double h_[3], inv_h_[3];
  Lattice x_, y_, z_, c_;  // x_: (u, G_x p'), y_: (v, G_y p'), z_: (w, G_z p'), c_: eps
};

}  // namespace fluidbed::coupling
