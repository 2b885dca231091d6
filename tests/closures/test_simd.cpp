// The SIMD-block instantiation of every model kernel (the plugins' batch path) against the double
// instantiation (the reference path) on random states, lane by lane, to 1e-12 relative (vectors
// against their norm). Lanes mix ordinary states with the edge cases: zero slip, exactly parallel
// and perpendicular axes, eps_s = 0, Re from 1e-6 to 1e6.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "fluidbed/closures/closures.hpp"
#include "fluidbed/closures/simd.hpp"

namespace cl = fluidbed::closures;

namespace {

constexpr double kTol = 1e-12;

template <int W>
cl::ParticleState<cl::Block<W>> block_of(const std::vector<cl::ParticleState<double>>& s, std::size_t start) {
  cl::ParticleState<cl::Block<W>> b;
  for (int j = 0; j < W; ++j) {
    const auto& p = s[start + j];
    b.slip.x[j] = p.slip.x, b.slip.y[j] = p.slip.y, b.slip.z[j] = p.slip.z;
    b.axis.x[j] = p.axis.x, b.axis.y[j] = p.axis.y, b.axis.z[j] = p.axis.z;
    b.fluid_fraction[j] = p.fluid_fraction;
  }
  return b;
}

std::vector<cl::ParticleState<double>> random_states(std::size_t n, double dv, const cl::FluidProperties& f) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss;
  std::vector<cl::ParticleState<double>> s(n);
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = s[i];
    const double re = std::pow(10.0, -6 + 12 * uni(rng));
    const double speed = re * f.viscosity / (f.density * dv);
    cl::Vec3T<double> w{gauss(rng), gauss(rng), gauss(rng)};
    w = cl::scaled(speed / cl::norm(w), w);
    cl::Vec3T<double> u{gauss(rng), gauss(rng), gauss(rng)};
    u = cl::scaled(1.0 / cl::norm(u), u);
    p.fluid_fraction = 0.3 + 0.7 * uni(rng);
    switch (i % 11) {
      case 0:
        w = {0, 0, 0};
        break;  // zero slip
      case 1:
        u = cl::scaled(1.0 / speed, w);
        break;  // parallel
      case 2:
        u = cl::Vec3T<double>{-w.y, w.x, 0};
        u = cl::scaled(1.0 / cl::norm(u), u);
        break;  // perpendicular
      case 3:
        p.fluid_fraction = 1.0;
        break;  // eps_s = 0
      default:
        break;
    }
    p.slip = w;
    p.axis = u;
  }
  return s;
}

bool same(double a, double b, double scale) { return std::fabs(a - b) <= kTol * std::fabs(scale) || a == b; }

template <int W, class Kernel>
void compare_drag(const Kernel& k, const cl::FluidProperties& f, const std::vector<cl::ParticleState<double>>& s) {
  for (std::size_t start = 0; start + W <= s.size(); start += W) {
    const auto out = k.evaluate(f, block_of<W>(s, start));
    for (int j = 0; j < W; ++j) {
      const auto ref = k.evaluate(f, s[start + j]);
      INFO("particle " << start + j << " beta " << out.beta[j] << " vs " << ref.beta);
      REQUIRE(same(out.beta[j], ref.beta, ref.beta));
      REQUIRE(same(out.reynolds[j], ref.reynolds, ref.reynolds));
      REQUIRE(cl::Ops<cl::Block<W>>::lane(out.outside_validity, j) == ref.outside_validity);
    }
  }
}

template <int W, class Kernel>
void compare_vector(const Kernel& k, const cl::FluidProperties& f, const std::vector<cl::ParticleState<double>>& s) {
  for (std::size_t start = 0; start + W <= s.size(); start += W) {
    const auto out = k.evaluate(f, block_of<W>(s, start));
    for (int j = 0; j < W; ++j) {
      const auto ref = k.evaluate(f, s[start + j]);
      const double scale = cl::norm(ref.value);
      INFO("particle " << start + j << " (" << out.value.x[j] << ", " << out.value.y[j] << ", " << out.value.z[j]
                       << ") vs (" << ref.value.x << ", " << ref.value.y << ", " << ref.value.z << ")");
      REQUIRE(same(out.value.x[j], ref.value.x, scale));
      REQUIRE(same(out.value.y[j], ref.value.y, scale));
      REQUIRE(same(out.value.z[j], ref.value.z, scale));
      REQUIRE(cl::Ops<cl::Block<W>>::lane(out.outside_validity, j) == ref.outside_validity);
    }
  }
}

template <int W>
void all_kernels() {
  const cl::FluidProperties air{1.2, 1.568e-5};
  const auto ar4 = cl::ParticleShape::make_spherocylinder(0.003, 0.012);
  const auto sphere = cl::ParticleShape::make_sphere(0.0053);
  const auto s = random_states(W * 400, ar4.equivalent_diameter, air);
  for (auto basis : {cl::ReynoldsBasis::superficial, cl::ReynoldsBasis::interstitial}) {
    cl::HoelzerSommerfeldOptions mean;
    mean.lengthwise_area = cl::LengthwiseArea::exact_mean;
    mean.newton_log = cl::NewtonLog::natural;
    compare_drag<W>(cl::HoelzerSommerfeldDrag(ar4, basis), air, s);
    compare_drag<W>(cl::HoelzerSommerfeldDrag(ar4, basis, mean), air, s);
    compare_drag<W>(cl::HoelzerSommerfeldDrag(sphere, basis), air, s);
    compare_drag<W>(cl::SanjeeviSingleParticleDrag(ar4, basis), air, s);
    compare_drag<W>(cl::SanjeeviMultiParticleDrag(ar4, basis), air, s);
    compare_vector<W>(cl::SanjeeviMultiParticleLift(ar4, basis), air, s);
    compare_vector<W>(cl::SanjeeviMultiParticleTorque(ar4, basis), air, s);
    compare_vector<W>(cl::ZastawnyModel(cl::ZastawnyKind::lift, ar4, basis, cl::kZastawnyLiftTable3), air, s);
    compare_vector<W>(cl::ZastawnyModel(cl::ZastawnyKind::torque, ar4, basis, cl::kZastawnyTorqueTable3), air, s);
  }
  compare_drag<W>(cl::GidaspowDrag(sphere), air, s);
  // voidage
  for (std::size_t start = 0; start + W <= s.size(); start += W) {
    cl::Block<W> re, eps;
    for (int j = 0; j < W; ++j)
      re[j] = j == 0 ? 0.0 : std::pow(10.0, -6.0 + 12.0 * ((start + j) % 97) / 96.0),
      eps[j] = s[start + j].fluid_fraction;
    const auto out = cl::DiFeliceVoidage{}.evaluate(re, eps);
    for (int j = 0; j < W; ++j) {
      const auto ref = cl::DiFeliceVoidage{}.evaluate(re[j], eps[j]);
      REQUIRE(same(out.factor[j], ref.factor, ref.factor));
      REQUIRE(cl::Ops<cl::Block<W>>::lane(out.outside_validity, j) == ref.outside_validity);
    }
  }
}

}  // namespace

TEST_CASE("closures: vectorised exp and log against glibc", "[closures][simd]") {
  using B = cl::Block<4>;
  using M = cl::Ops<B>;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> uni(0, 1);
  double worst_exp = 0, worst_log = 0;
  for (int it = 0; it < 200000; ++it) {
    B x, y;
    for (int j = 0; j < 4; ++j) {
      x[j] = -708.0 + 1417.78 * uni(rng);  // the whole non-subnormal range
      y[j] = j == 0 ? 1.0 + 1e-3 * (uni(rng) - 0.5) : std::exp(-744.0 + 1453.0 * uni(rng));  // incl. subnormals
    }
    const B ex = M::exp(x), ly = M::log(y);
    for (int j = 0; j < 4; ++j) {
      worst_exp = std::max(worst_exp, std::fabs(ex[j] / std::exp(x[j]) - 1));
      worst_log = std::max(worst_log, std::fabs(ly[j] - std::log(y[j])) / std::fabs(std::log(y[j])));
    }
  }
  CHECK(worst_exp < 7e-16);
  CHECK(worst_log < 7e-16);
  const double inf = HUGE_VAL, nan = std::nan("");
  const B ex = M::exp(B{-inf, inf, nan, 0.0}), ex2 = M::exp(B{-800.0, 709.78, 710.0, 1.0});
  CHECK(ex[0] == 0.0);
  CHECK(ex[1] == inf);
  CHECK(std::isnan(ex[2]));
  CHECK(ex[3] == 1.0);
  CHECK(ex2[0] == 0.0);
  CHECK(ex2[1] == Approx(std::exp(709.78)).epsilon(1e-15));
  CHECK(ex2[2] == inf);
  CHECK(ex2[3] == Approx(std::exp(1.0)).epsilon(1e-15));
  const B lg = M::log(B{0.0, -1.0, inf, nan}), lg2 = M::log(B{1.0, 4.9e-324, 1e-310, 2.0});
  CHECK(lg[0] == -inf);
  CHECK(std::isnan(lg[1]));
  CHECK(lg[2] == inf);
  CHECK(std::isnan(lg[3]));
  CHECK(lg2[0] == 0.0);
  CHECK(lg2[1] == Approx(std::log(4.9e-324)).epsilon(1e-15));
  CHECK(lg2[2] == Approx(std::log(1e-310)).epsilon(1e-15));
  CHECK(lg2[3] == Approx(std::log(2.0)).epsilon(1e-15));
  const B sq = M::sqrt(B{4.0, 0.0, 2.0, inf});
  CHECK(sq[0] == 2.0);
  CHECK(sq[1] == 0.0);
  CHECK(sq[2] == std::sqrt(2.0));
  CHECK(sq[3] == inf);
  CHECK(M::abs(B{-2.0, 3.0, -0.0, -inf})[3] == inf);
}

TEST_CASE("closures: SIMD blocks of 2 agree with the scalar path to 1e-12", "[closures][simd]") { all_kernels<2>(); }
TEST_CASE("closures: SIMD blocks of 4 agree with the scalar path to 1e-12", "[closures][simd]") { all_kernels<4>(); }
