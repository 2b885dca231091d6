// Closure speed, one thread: ns per particle for every standard model through the real plugin path
// (ModelRegistry, DragModel's drag x voidage composition; the plugins' 4-wide SIMD batch loop), the
// MP set (drag + lift + torque) in total, and for comparison the MP kernels on the scalar double
// path (the reference path of `closure eval` and the tests, glibc exp/log).
// A benchmark, not a test: it prints its figures and asserts nothing about them.
//
//   build-x/tests/closures/bench_closures [--n 32500] [--reps 200]
//
// States: the paper's 32,500 AR-4 particles (d = 3 mm, L = 12 mm) in air, slip 0.05..5 m/s in random
// directions, random axes, eps_f 0.4..1; spheres of 5.3 mm for gidaspow.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "fluidbed/closures/closures.hpp"
#include "fluidbed/closures/simd.hpp"
#include "registry/drag_model.hpp"
#include "registry/registry.hpp"

namespace cl = fluidbed::closures;

namespace {

struct States {
  std::vector<double> slip, axis, eps, re;
};

States make_states(std::size_t n) {
  std::mt19937_64 rng(2020);
  std::uniform_real_distribution<double> uni(0, 1);
  std::normal_distribution<double> gauss;
  States s;
  for (std::size_t i = 0; i < n; ++i) {
    double w[3] = {gauss(rng), gauss(rng), gauss(rng)}, u[3] = {gauss(rng), gauss(rng), gauss(rng)};
    const double nw = std::sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    const double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    const double speed = 0.05 * std::pow(100.0, uni(rng));
    for (int k = 0; k < 3; ++k) s.slip.push_back(w[k] * speed / nw), s.axis.push_back(u[k] / nu);
    s.eps.push_back(0.4 + 0.6 * uni(rng));
    s.re.push_back(1.2 * 0.0053 * speed / 1.568e-5);
  }
  return s;
}

//! A timed case: ns per particle over the repetitions.
struct Case {
  std::string family, model, path;
  std::function<void()> run;
  std::vector<double> ns;
  double min() const { return *std::min_element(ns.begin(), ns.end()); }
  double median() const {
    std::vector<double> t = ns;
    std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
    return t[t.size() / 2];
  }
};

//! Runs every case once per repetition, interleaved, so that load from other processes spreads
//! over all cases alike; the minimum is the best estimate of the unloaded time.
void time_cases(std::vector<Case>& cases, std::size_t n, int reps) {
  for (auto& c : cases) c.run();  // warm up
  for (int r = 0; r < reps; ++r) {
    for (auto& c : cases) {
      const auto a = std::chrono::steady_clock::now();
      c.run();
      const auto b = std::chrono::steady_clock::now();
      c.ns.push_back(std::chrono::duration<double, std::nano>(b - a).count() / static_cast<double>(n));
    }
  }
}

volatile double sink = 0;

template <class Kernel>
void scalar_loop(const Kernel& k, const cl::FluidProperties& f, const States& s, std::vector<double>& out) {
  const std::size_t n = s.eps.size();
  for (std::size_t i = 0; i < n; ++i) {
    const cl::ParticleState<double> p{{s.slip[3 * i], s.slip[3 * i + 1], s.slip[3 * i + 2]},
                                      {s.axis[3 * i], s.axis[3 * i + 1], s.axis[3 * i + 2]},
                                      s.eps[i]};
    const auto o = k.evaluate(f, p);
    if constexpr (requires { o.beta; }) {
      out[i] = o.beta;
    } else {
      out[3 * i] = o.value.x, out[3 * i + 1] = o.value.y, out[3 * i + 2] = o.value.z;
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 32500;
  int reps = 200;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--n"))
      n = std::stoul(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--reps"))
      reps = std::stoi(argv[i + 1]);
  }
  const States s = make_states(n);
  const double rho = 1.2, mu = 1.568e-5;
  const fluidbed_shape ar4{FLUIDBED_SHAPE_SPHEROCYLINDER, 0.003, 0.012};
  const fluidbed_shape sphere{FLUIDBED_SHAPE_SPHERE, 0.0053, 0.0053};
  const fluidbed_batch batch{n, rho, mu, s.slip.data(), 3, s.axis.data(), 3, s.eps.data(), 1, s.re.data(), 1};

  fluidbed::ModelRegistry registry;
  for (const auto& f : registry.load_all({FLUIDBED_PLUGIN_DIR})) std::fprintf(stderr, "load failure: %s\n", f.c_str());

  std::vector<double> out(3 * n), re(n);
  std::vector<Case> cases;
  std::vector<std::unique_ptr<fluidbed::DragModel>> drags;
  std::vector<std::unique_ptr<fluidbed::ModelInstance>> instances;
  std::vector<std::unique_ptr<fluidbed_result>> results;
  for (const fluidbed::ModelInfo* m : registry.models()) {
    const fluidbed_shape shape = m->name == "gidaspow" ? sphere : ar4;
    if (m->family == fluidbed::Family::drag) {
      drags.push_back(
          std::make_unique<fluidbed::DragModel>(registry, m->name, nlohmann::json::object(), shape, "bench"));
      fluidbed::DragModel* d = drags.back().get();
      cases.push_back({"drag",
                       m->name,
                       "plugin (" + d->describe() + ")",
                       [d, &batch, &out, &re] { d->evaluate(batch, out.data(), 1, re.data(), 1); },
                       {}});
    } else {
      fluidbed::ErrorList errors;
      instances.push_back(
          registry.create(*m, registry.resolve_params(*m, nlohmann::json::object(), "bench", errors), shape));
      results.push_back(std::make_unique<fluidbed_result>(
          fluidbed_result{out.data(), m->family == fluidbed::Family::voidage ? 1u : 3u, nullptr, 0, 0}));
      fluidbed::ModelInstance* inst = instances.back().get();
      fluidbed_result* r = results.back().get();
      cases.push_back(
          {fluidbed::to_string(m->family), m->name, "plugin", [inst, r, &batch] { inst->evaluate(batch, *r); }, {}});
    }
  }
  // the MP kernels without the ABI, by number type
  const cl::FluidProperties air{rho, mu};
  const auto shape = cl::ParticleShape::make_spherocylinder(0.003, 0.012);
  const cl::SanjeeviMultiParticleDrag drag(shape, cl::ReynoldsBasis::superficial);
  const cl::SanjeeviMultiParticleLift lift(shape, cl::ReynoldsBasis::superficial);
  const cl::SanjeeviMultiParticleTorque torque(shape, cl::ReynoldsBasis::superficial);
  cases.push_back(
      {"MP set",
       "kernels",
       "scalar double path (glibc exp/log)",
       [&] { scalar_loop(drag, air, s, out), scalar_loop(lift, air, s, out), scalar_loop(torque, air, s, out); },
       {}});
  time_cases(cases, n, reps);

  std::printf("# closure bench: n = %zu particles, %d repetitions interleaved, one thread; ns per particle\n", n, reps);
  std::printf("# command: %s --n %zu --reps %d\n", argv[0], n, reps);
  std::printf("%-7s %-20s %-40s %8s %8s\n", "family", "model", "path", "min", "median");
  double mp_min = 0, mp_median = 0;
  for (const Case& c : cases) {
    std::printf("%-7s %-20s %-40s %8.1f %8.1f\n", c.family.c_str(), c.model.c_str(), c.path.c_str(), c.min(),
                c.median());
    if (c.model == "sanjeevi_padding_mp" && c.family != "MP set") mp_min += c.min(), mp_median += c.median();
  }
  std::printf("%-7s %-20s %-40s %8.1f %8.1f\n", "MP set", "sanjeevi_padding_mp", "plugins, drag + lift + torque",
              mp_min, mp_median);
  sink = out[n / 2];
  return 0;
}
