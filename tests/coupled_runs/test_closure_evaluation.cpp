// The per-fluid-step closure evaluation (coupling/closure_evaluation.hpp): one batch per family
// and chunk through the registry's models, equal to the models' own evaluation; independent of the
// thread count; families that a case does not select are not evaluated; failures name the particle.
#include <catch2/catch.hpp>
#include <omp.h>

#include <cmath>
#include <random>

#include "common/errors.hpp"
#include "coupling/closure_evaluation.hpp"
#include "registry/registry.hpp"

using namespace fluidbed;
using namespace fluidbed::coupling;
using Json = nlohmann::json;

namespace {

const Shape rod{ShapeKind::spherocylinder, 3e-3, 12e-3};
const Shape sphere{ShapeKind::sphere, 5.3e-3, 5.3e-3};

struct Inputs {
  ParticleStore store;
  std::vector<Vec3> fluid_velocity;
  std::vector<double> fluid_fraction;
};

// n particles with random velocities, gas velocities (slips up to 5 m/s), axes and fluid fractions.
Inputs random_inputs(const Shape& shape, std::size_t n, unsigned seed) {
  Inputs in;
  in.store = make_store(shape, 1442.0, n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(0.35, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    in.store.position[i] = {0.07 + 0.05 * u(rng), 0.07 + 0.05 * u(rng), 0.2 + 0.1 * u(rng)};
    in.store.velocity[i] = {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)};
    if (shape.is_rod()) {
      Vec3 a{u(rng), u(rng), u(rng)};
      in.store.axis[i] = a / norm(a);
    }
    in.fluid_velocity.push_back({2.0 * u(rng), 2.0 * u(rng), 3.0 + 2.0 * u(rng)});
    in.fluid_fraction.push_back(e(rng));
  }
  return in;
}

Hydrodynamics models(const Json& block, const Shape& shape) {
  return Hydrodynamics::from_json(plugin_registry(), block, to_abi_shape(shape), "test");
}

const Json mp_all = {{"drag", {{"model", "sanjeevi_padding_mp"}}},
                     {"lift", {{"model", "sanjeevi_padding_mp"}}},
                     {"torque", {{"model", "sanjeevi_padding_mp"}}}};

struct Outputs {
  std::vector<double> beta;
  std::vector<Vec3> lift, torque;
};

Outputs evaluate(const ClosureEvaluation& ev, const Inputs& in, int threads) {
  const std::size_t n = in.store.size();
  Outputs o{std::vector<double>(n, -1.0), std::vector<Vec3>(n, Vec3{-1, -1, -1}),
            std::vector<Vec3>(n, Vec3{-1, -1, -1})};
  omp_set_num_threads(threads);
  ev.evaluate(in.store, in.fluid_velocity, in.fluid_fraction, o.beta, o.lift, o.torque);
  omp_set_num_threads(1);
  return o;
}

}  // namespace

TEST_CASE("closure evaluation: chunked batches give what the models give, for any thread count") {
  // 1300 rods: two full chunks of 512 and a partial one.
  const Inputs in = random_inputs(rod, 1300, 1);
  const ClosureEvaluation ev(models(mp_all, rod), rod, 1.2, 1.568e-5);
  REQUIRE(ev.needs_axis());
  REQUIRE(ev.needs_fluid_fraction());
  const Outputs one = evaluate(ev, in, 1), two = evaluate(ev, in, 2), three = evaluate(ev, in, 3);
  CHECK(one.beta == two.beta);
  CHECK(one.beta == three.beta);
  CHECK(one.lift == two.lift);
  CHECK(one.torque == three.torque);

  // Reference: the same models called directly, chunk by chunk (the same batches, so the same bits)
  // and particle by particle (scalar path; within 1e-12 of the batched SIMD blocks).
  const Hydrodynamics ref = models(mp_all, rod);
  const std::size_t n = in.store.size();
  std::vector<double> slip(3 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 w = in.fluid_velocity[i] - in.store.velocity[i];
    slip[3 * i] = w.x, slip[3 * i + 1] = w.y, slip[3 * i + 2] = w.z;
  }
  auto batch = [&](std::size_t begin, std::size_t count) {
    return fluidbed_batch{
        count, 1.2,     1.568e-5, &slip[3 * begin], 3, &in.store.axis[begin].x, 3, &in.fluid_fraction[begin],
        1,     nullptr, 0};
  };
  std::vector<double> beta(n);
  std::vector<Vec3> lift(n), torque(n);
  for (std::size_t begin = 0; begin < n; begin += ClosureEvaluation::chunk_size) {
    const std::size_t count = std::min(ClosureEvaluation::chunk_size, n - begin);
    const fluidbed_batch b = batch(begin, count);
    ref.drag->evaluate(b, &beta[begin], 1);
    fluidbed_result rl{&lift[begin].x, 3, nullptr, 0, 0}, rt{&torque[begin].x, 3, nullptr, 0, 0};
    ref.lift->evaluate(b, rl);
    ref.torque->evaluate(b, rt);
  }
  CHECK(one.beta == beta);
  CHECK(one.lift == lift);
  CHECK(one.torque == torque);
  for (std::size_t i = 0; i < n; i += 37) {
    double b1 = 0.0;
    Vec3 l1, t1;
    const fluidbed_batch b = batch(i, 1);
    ref.drag->evaluate(b, &b1, 1);
    fluidbed_result rl{&l1.x, 3, nullptr, 0, 0}, rt{&t1.x, 3, nullptr, 0, 0};
    ref.lift->evaluate(b, rl);
    ref.torque->evaluate(b, rt);
    CHECK(one.beta[i] == Approx(b1).epsilon(1e-12));
    CHECK(norm(one.lift[i] - l1) <= 1e-12 * norm(l1));
    CHECK(norm(one.torque[i] - t1) <= 1e-12 * norm(t1));
    CHECK(one.beta[i] > 0.0);
  }
  // Every particle evaluated once per family and evaluation (three evaluations above).
  for (const auto& c : ev.counts()) {
    INFO(c.family << " " << c.name);
    CHECK(c.evaluated == 3 * n);
  }
}

TEST_CASE("closure evaluation: drag x voidage for spheres, with a stride-0 axis, equals DragModel") {
  const Inputs in = random_inputs(sphere, 700, 2);
  const Json block = {{"drag", {{"model", "hoelzer_sommerfeld"}, {"params", {{"voidage", "di_felice"}}}}}};
  const ClosureEvaluation ev(models(block, sphere), sphere, 1.2, 1.568e-5);
  CHECK_FALSE(ev.has_lift());
  CHECK_FALSE(ev.has_torque());
  const Outputs o = evaluate(ev, in, 2);
  // Lift and torque were not asked for: their outputs are untouched.
  for (std::size_t i = 0; i < in.store.size(); ++i) {
    CHECK(o.lift[i] == Vec3{-1, -1, -1});
    CHECK(o.torque[i] == Vec3{-1, -1, -1});
  }
  CHECK(ev.counts().size() == 2);  // drag and its voidage model
  CHECK(ev.describe().find("drag hoelzer_sommerfeld x di_felice") != std::string::npos);
  CHECK(ev.describe().find("lift") == std::string::npos);

  // Reference: beta = beta_isolated(Re) * eps^(2 - chi(Re)) through DragModel, one particle at a time,
  // with an arbitrary axis (a sphere's law does not depend on it).
  const Hydrodynamics ref = models(block, sphere);
  for (std::size_t i = 0; i < in.store.size(); i += 13) {
    const Vec3 w = in.fluid_velocity[i] - in.store.velocity[i];
    const double slip[3] = {w.x, w.y, w.z}, axis[3] = {0.6, 0.0, 0.8};
    const fluidbed_batch b{1, 1.2, 1.568e-5, slip, 3, axis, 3, &in.fluid_fraction[i], 1, nullptr, 0};
    double beta = 0.0;
    ref.drag->evaluate(b, &beta, 1);
    CHECK(o.beta[i] == Approx(beta).epsilon(1e-12));
  }
}

TEST_CASE("closure evaluation: a non-finite input is a RunError naming the particle") {
  Inputs in = random_inputs(sphere, 600, 3);
  in.fluid_velocity[555] = {std::nan(""), 0.0, 0.0};
  const Json block = {{"drag", {{"model", "hoelzer_sommerfeld"}, {"params", {{"voidage", "di_felice"}}}}}};
  const ClosureEvaluation ev(models(block, sphere), sphere, 1.2, 1.568e-5);
  std::vector<double> beta(600);
  CHECK_THROWS_WITH(ev.evaluate(in.store, in.fluid_velocity, in.fluid_fraction, beta, {}, {}),
                    Catch::Contains("particle id 555") && Catch::Contains("drag"));
}
