// bench_fluid: wall time of the grid side of one coupling step on the paper's column
// (0.15 x 0.15 x 1.05 m, 10 x 10 x 70 cells, 32,500 particles in a bed of mean eps = 0.4):
//   deposit   void fraction, K, S (and lift for rods) with the case's default scheme
//   fluid     one gas step (predictor, PCG pressure projection, correction, diagnostics)
//   interp    u_f, eps and G p' at every particle centre
// The particles drift with random velocities between steps, so the void fraction changes every
// step as in a bubbling bed (positions are random, not a settled packing: that does not change
// the work per particle), and are sorted by cell once, as the DEM keeps its store sorted.
// Reported per stage: mean, median and minimum wall time per step (on a shared machine the
// minimum is the least disturbed figure) and the process CPU time per step. Usage:
//   bench_fluid [--shape sphere|ar4] [--threads N] [--steps K] [--warmup W]
//               [--preconditioner laplacian|scaled_laplacian|layered|scaled_layered] [--json]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "coupling/deposition.hpp"
#include "coupling/interpolation.hpp"
#include "fluid/solver.hpp"
#include "particles/particle_store.hpp"

using namespace fluidbed;
using Clock = std::chrono::steady_clock;

namespace {

int usage(const char* why) {
  std::fprintf(stderr,
               "bench_fluid: %s\nusage: bench_fluid [--shape sphere|ar4] [--threads N] [--steps K] [--warmup W] "
               "[--preconditioner laplacian|scaled_laplacian|layered|scaled_layered] [--json]\n",
               why);
  return 2;
}

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

double cpu_seconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

struct Stat {
  std::vector<double> t;
  double mean() const {
    double s = 0.0;
    for (double x : t) s += x;
    return s / double(t.size());
  }
  double median() const {
    std::vector<double> c = t;
    std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
    return c[c.size() / 2];
  }
  double min() const { return *std::min_element(t.begin(), t.end()); }
};

}  // namespace

int main(int argc, char** argv) {
  std::string shape_name = "sphere", precond = "layered";
  int threads = omp_get_max_threads(), steps = 500, warmup = 100;
  bool json = false;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    auto value = [&]() -> std::string {
      if (a + 1 >= argc) throw std::runtime_error(arg + " needs a value");
      return argv[++a];
    };
    try {
      if (arg == "--shape")
        shape_name = value();
      else if (arg == "--threads")
        threads = std::stoi(value());
      else if (arg == "--steps")
        steps = std::stoi(value());
      else if (arg == "--warmup")
        warmup = std::stoi(value());
      else if (arg == "--preconditioner")
        precond = value();
      else if (arg == "--json")
        json = true;
      else
        return usage(("unknown argument '" + arg + "'").c_str());
    } catch (const std::exception& e) {
      return usage(e.what());
    }
  }
  if (shape_name != "sphere" && shape_name != "ar4") return usage("--shape: valid: sphere, ar4");
  if (threads < 1 || steps < 1 || warmup < 0) return usage("--threads and --steps must be >= 1, --warmup >= 0");
  fluid::PressureSolver::Preconditioner pc;
  if (precond == "laplacian")
    pc = fluid::PressureSolver::Preconditioner::laplacian;
  else if (precond == "scaled_laplacian")
    pc = fluid::PressureSolver::Preconditioner::scaled_laplacian;
  else if (precond == "layered")
    pc = fluid::PressureSolver::Preconditioner::layered;
  else if (precond == "scaled_layered")
    pc = fluid::PressureSolver::Preconditioner::scaled_layered;
  else
    return usage("--preconditioner: valid: laplacian, scaled_laplacian, layered, scaled_layered");
  omp_set_num_threads(threads);

  // The paper's case (Mema & Padding 2020, Table 5; docs/numerics.md §0).
  const bool rod = shape_name == "ar4";
  const Shape shape = rod ? Shape{ShapeKind::spherocylinder, 3e-3, 12e-3} : Shape{ShapeKind::sphere, 5.3e-3, 5.3e-3};
  const std::size_t n = 32500;
  fluid::FluidConfig fc;
  fc.u_mf = rod ? 1.70 : 1.58;
  fc.u_over_umf = 2.0;
  fc.ramp_time = 0.0;
  fluid::Solver solver(fc);
  solver.set_preconditioner(pc);
  const fluid::Grid& grid = solver.grid();
  coupling::DepositionConfig dc;
  dc.scheme = rod ? coupling::VoidFractionScheme::satellite : coupling::VoidFractionScheme::divided;
  coupling::Deposition deposition(grid, shape, dc);
  coupling::Interpolation interpolation(grid, fc.walls, fc.eps_min);

  ParticleStore store = make_store(shape, 1442.0, n);
  enable_hydrodynamics(store);
  const double bed_height = double(n) * store.volume / (0.6 * grid.inlet_area());  // mean eps 0.4
  std::mt19937_64 rng(20200079);
  std::uniform_real_distribution<double> u01(0.0, 1.0), vel(-0.3, 0.3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t p = 0; p < n; ++p) {
    store.position[p] = {0.15 * u01(rng), 0.15 * u01(rng), bed_height * u01(rng)};
    store.velocity[p] = {vel(rng), vel(rng), vel(rng)};
    store.drag_beta[p] = 2.8e-4 * (0.5 + u01(rng));  // docs/numerics.md §0: beta_p ~ 2.8e-4 kg/s at U_mf
    if (rod) {
      Vec3 u{normal(rng), normal(rng), normal(rng)};
      store.axis[p] = u / norm(u);
    }
  }
  {  // sort by cell, z-y-x, as the DEM engine does at each neighbour-list rebuild
    std::vector<std::uint32_t> order(n);
    std::vector<std::size_t> key(n);
    for (std::size_t p = 0; p < n; ++p) {
      const Vec3 x = store.position[p];
      order[p] = std::uint32_t(p);
      key[p] = grid.cell(grid.cell_index(0, x.x), grid.cell_index(1, x.y), grid.cell_index(2, x.z));
    }
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
    permute(store, order);
  }
  std::vector<Vec3> lift(rod ? n : 0, Vec3{1e-6, 0.0, 2e-6}), u_f(n), grad_p(n);
  std::vector<double> eps_p(n);
  fluid::Exchange exchange;
  const double dt = 1e-4;
  const Vec3 box{0.15, 0.15, bed_height};

  Stat dep, flu, itp, tot;
  double t = 0.0, cpu = 0.0;
  long long iterations = 0;
  int max_iterations = 0;
  for (int s = 0; s < warmup + steps; ++s, t += dt) {
    // Particles drift (reflected at the bed box), so eps changes every step.
    for (std::size_t p = 0; p < n; ++p) {
      Vec3& x = store.position[p];
      Vec3& v = store.velocity[p];
      x += dt * v;
      for (int a = 0; a < 3; ++a)
        if (x[a] < 0.0 || x[a] > box[a]) v[a] = -v[a], x[a] = std::clamp(x[a], 0.0, box[a]);
    }
    const double c0 = cpu_seconds();
    const auto t0 = Clock::now();
    deposition.deposit(store, exchange, {lift, false});
    solver.set_exchange(exchange);
    const auto t1 = Clock::now();
    solver.step(dt, t);
    const auto t2 = Clock::now();
    interpolation.update(solver);
    interpolation.interpolate(store, u_f, eps_p, grad_p);
    const auto t3 = Clock::now();
    const double c1 = cpu_seconds();
    if (s >= warmup) {
      dep.t.push_back(seconds(t0, t1));
      flu.t.push_back(seconds(t1, t2));
      itp.t.push_back(seconds(t2, t3));
      tot.t.push_back(seconds(t0, t3));
      cpu += c1 - c0;
      iterations += solver.diagnostics().pcg_iterations;
      max_iterations = std::max(max_iterations, solver.diagnostics().pcg_iterations);
    }
  }
  auto figures = [](const Stat& st) {
    return nlohmann::json{{"mean", st.mean() * 1e6}, {"median", st.median() * 1e6}, {"min", st.min() * 1e6}};
  };
  nlohmann::json out = {{"shape", shape_name},
                        {"particles", n},
                        {"cells", grid.cells()},
                        {"threads", threads},
                        {"steps", steps},
                        {"preconditioner", precond},
                        {"deposit_us", figures(dep)},
                        {"fluid_us", figures(flu)},
                        {"interpolate_us", figures(itp)},
                        {"total_us", figures(tot)},
                        {"cpu_us_per_step", cpu / steps * 1e6},
                        {"pcg_iterations_mean", double(iterations) / steps},
                        {"pcg_iterations_max", max_iterations},
                        {"pressure_drop_pa", solver.diagnostics().pressure_drop}};
  std::string command = "bench_fluid --shape " + shape_name + " --threads " + std::to_string(threads) + " --steps " +
                        std::to_string(steps) + " --warmup " + std::to_string(warmup) + " --preconditioner " + precond;
  out["command"] = command;
  if (json) {
    std::cout << out.dump() << "\n";
  } else {
    std::printf("%s, %zu particles, %zu cells, %d thread(s), %d steps (after %d warm-up), preconditioner %s\n",
                shape_name.c_str(), n, grid.cells(), threads, steps, warmup, precond.c_str());
    std::printf("  wall time per step [us]     mean    median       min\n");
    auto line = [](const char* name, const Stat& st) {
      std::printf("  %-22s %9.1f %9.1f %9.1f\n", name, st.mean() * 1e6, st.median() * 1e6, st.min() * 1e6);
    };
    line("deposit", dep);
    line("fluid step", flu);
    line("interpolate", itp);
    line("total", tot);
    std::printf("  process CPU time per step: %.1f us; PCG iterations: %.2f mean, %d max\n", cpu / steps * 1e6,
                double(iterations) / steps, max_iterations);
    std::printf("  reproduce: %s\n", command.c_str());
  }
  return 0;
}
