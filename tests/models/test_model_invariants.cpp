// The invariants of docs/closures.md §6, §9 and §10 for every registered model, through the plugins.
// Generic ones by family (zero slip, head-tail symmetry, directions of lift and torque, degenerate
// angles, continuity near 0 and 90 deg) and specific ones by model (sphere limit, dilute limits,
// Ergun, ...). A registered model without an entry in kSpecific fails the coverage test.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "fluidbed/closures/closures.hpp"
#include "models_harness.hpp"

using namespace fluidbed;
using namespace fluidbed::test;
namespace cl = fluidbed::closures;
using std::numbers::pi;

namespace {

const double kRho = 1.2, kMu = 1.568e-5;

double speed_for(double re, const fluidbed_shape& s) { return re * kMu / (kRho * volume_equivalent_diameter(s)); }

//! One particle: slip along +x of magnitude `speed`, axis in the x-y plane at angle phi [rad].
Particles at_angle(double speed, double phi, double eps) {
  Particles p;
  p.add({speed, 0.0, 0.0}, {std::cos(phi), std::sin(phi), 0.0}, eps);
  return p;
}

double magnitude(const Outputs& o, std::size_t i = 0) { return o.width == 3 ? norm3(o.vec(i)) : std::fabs(o.at(i)); }

// --- generic invariants -------------------------------------------------------------------------

void zero_slip(const ModelInfo& m) {
  const fluidbed_shape shape = natural_shape(m);
  Particles p;
  for (double eps : {0.35, 0.6, 1.0})
    for (double phi : {0.0, 0.3, pi / 4, pi / 2}) p.add({0.0, 0.0, 0.0}, {std::cos(phi), 0.0, std::sin(phi)}, eps);
  const Outputs o = run(m, json::object(), shape, p);
  for (double v : o.value) CHECK(v == 0.0);
  for (double re : o.reynolds) CHECK(re == 0.0);
  CHECK(o.outside_validity == 0u);
}

void head_tail_symmetry(const ModelInfo& m) {
  const fluidbed_shape shape = natural_shape(m);
  Particles p, q;
  const double angles[] = {0.1, 0.5, 1.0, 1.4, 2.0, 2.9};
  for (double re : {0.3, 30.0, 900.0}) {
    for (double phi : angles) {
      const double s = speed_for(re, shape);
      const double w[3] = {s * 0.6, -s * 0.48, s * 0.64};
      const double u[3] = {std::cos(phi), std::sin(phi) * 0.6, std::sin(phi) * 0.8};
      const double minus_u[3] = {-u[0], -u[1], -u[2]};
      p.add(w, u, 0.55);
      q.add(w, minus_u, 0.55);
    }
  }
  const Outputs a = run(m, json::object(), shape, p), b = run(m, json::object(), shape, q);
  for (std::size_t i = 0; i < a.value.size(); ++i) {
    INFO("entry " << i);
    CHECK(a.value[i] == b.value[i]);
  }
}

void drag_positive_and_angle_continuous(const ModelInfo& m) {
  const fluidbed_shape shape = natural_shape(m);
  for (double re : {0.1, 10.0, 1000.0}) {
    const double s = speed_for(re, shape);
    for (double limit : {0.0, pi / 2}) {
      const double sign = limit == 0.0 ? 1.0 : -1.0;
      const Outputs at_limit = run(m, json::object(), shape, at_angle(s, limit, 0.6));
      const Outputs near = run(m, json::object(), shape, at_angle(s, limit + sign * 1e-8, 0.6));
      INFO("Re " << re << " limit " << limit);
      CHECK(at_limit.at(0) > 0.0);
      CHECK(std::fabs(near.at(0) - at_limit.at(0)) <= 1e-6 * at_limit.at(0));
    }
  }
}

void vector_directions(const ModelInfo& m) {
  const bool lift = m.family == Family::lift;
  const fluidbed_shape shape = natural_shape(m);
  Particles p;
  std::vector<std::pair<std::vector<double>, std::vector<double>>> inputs;
  for (double re : {0.2, 5.0, 300.0}) {
    for (double phi : {0.2, 0.7, 1.2}) {
      const double s = speed_for(re, shape);
      const double w[3] = {0.3 * s, 0.4 * s, -std::sqrt(0.75) * s};
      // an axis at angle phi from w, tilted out of any coordinate plane
      const double e1[3] = {0.3, 0.4, -std::sqrt(0.75)}, t[3] = {0.8, -0.6, 0.0};
      double u[3];
      for (int k = 0; k < 3; ++k) u[k] = std::cos(phi) * e1[k] + std::sin(phi) * t[k];
      p.add(w, u, 0.7);
      inputs.push_back({{w[0], w[1], w[2]}, {u[0], u[1], u[2]}});
    }
  }
  const Outputs o = run(m, json::object(), shape, p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double* v = o.vec(i);
    const double* w = inputs[i].first.data();
    const double* u = inputs[i].second.data();
    double n[3];
    cross3(u, w, n);  // normal of the (u, w) plane
    const double scale = norm3(v) * norm3(w);
    INFO("particle " << i);
    REQUIRE(norm3(v) > 0.0);
    if (lift) {
      CHECK(std::fabs(dot3(v, w)) <= 1e-12 * scale);                // lift normal to the slip
      CHECK(std::fabs(dot3(v, n)) <= 1e-12 * norm3(v) * norm3(n));  // in the (u, w) plane
    } else {
      CHECK(std::fabs(dot3(v, w)) <= 1e-12 * scale);                // torque normal to the slip
      CHECK(std::fabs(dot3(v, u)) <= 1e-12 * norm3(v) * norm3(u));  // and to the axis
    }
  }
  // sense check of docs/closures.md §6: slip +x, axis tilted towards +y: lift along -y, torque along +z
  const Outputs s = run(m, json::object(), shape, at_angle(speed_for(50.0, shape), pi / 6, 0.7));
  if (lift) {
    CHECK(s.vec(0)[1] < 0.0);
    CHECK(std::fabs(s.vec(0)[0]) <= 1e-14 * norm3(s.vec(0)));
  } else {
    CHECK(s.vec(0)[2] > 0.0);
  }
}

void degenerate_angles_and_continuity(const ModelInfo& m) {
  const fluidbed_shape shape = natural_shape(m);
  for (double re : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
    const double s = speed_for(re, shape);
    const double peak = magnitude(run(m, json::object(), shape, at_angle(s, pi / 4, 0.6)));
    REQUIRE(peak > 0.0);
    for (double limit : {0.0, pi / 2}) {
      const double sign = limit == 0.0 ? 1.0 : -1.0;
      INFO("Re " << re << " limit " << limit);
      const Outputs exact = run(m, json::object(), shape, at_angle(s, limit, 0.6));
      CHECK(exact.vec(0)[0] == 0.0);
      CHECK(exact.vec(0)[1] == 0.0);
      CHECK(exact.vec(0)[2] == 0.0);
      const double f10 = magnitude(run(m, json::object(), shape, at_angle(s, limit + sign * 1e-10, 0.6)));
      const double f8 = magnitude(run(m, json::object(), shape, at_angle(s, limit + sign * 1e-8, 0.6)));
      const double f6 = magnitude(run(m, json::object(), shape, at_angle(s, limit + sign * 1e-6, 0.6)));
      CHECK(f8 <= 1e-2 * peak);  // continuous towards the limit value 0
      CHECK(f10 <= f8);
      CHECK(f8 <= f6);
    }
  }
}

void voidage_unity_at_no_solids(const ModelInfo& m) {
  Particles p;
  for (double re : {0.0, 1e-6, 0.01, 1.0, 31.6, 1e3, 1e4, 1e7})
    p.add({0, 0, 0}, {1, 0, 0}, 1.0), p.reynolds.back() = re;
  const Outputs o = run(m, json::object(), kSphere, p);
  for (double f : o.value) CHECK(f == 1.0);
}

std::vector<std::pair<const char*, std::function<void(const ModelInfo&)>>> generic(Family f) {
  switch (f) {
    case Family::drag:
      return {{"zero slip gives zero", zero_slip},
              {"u -> -u changes nothing", head_tail_symmetry},
              {"positive and continuous 1e-8 rad from 0 and 90 deg", drag_positive_and_angle_continuous}};
    case Family::lift:
    case Family::torque:
      return {{"zero slip gives zero", zero_slip},
              {"u -> -u changes nothing", head_tail_symmetry},
              {"directions and sense", vector_directions},
              {"zero at 0 and 90 deg, continuous 1e-8 rad from them", degenerate_angles_and_continuity}};
    case Family::voidage:
      return {{"f = 1 at eps_f = 1", voidage_unity_at_no_solids}};
  }
  return {};
}

// --- specific invariants ------------------------------------------------------------------------

double hs_sphere_beta_isolated(double re, double s, double d) {
  // docs/closures.md §1 sphere: C_D = 24/Re + 3/sqrt(Re) + 0.42, beta = 1/2 C_D rho (pi/4) d^2 |w|, |w| = Re mu/(rho d s)
  const double cd = 24.0 / re + 3.0 / std::sqrt(re) + 0.42;
  return 0.5 * cd * kRho * pi / 4 * d * d * (re * kMu / (kRho * d * s));
}

void hs_sphere_limit(const ModelInfo& m) {
  const double d = kSphere.diameter;
  for (const char* basis : {"superficial", "interstitial"}) {
    Particles p;
    std::vector<double> res;
    for (double re : {1e-3, 0.1, 1.0, 10.0, 100.0, 1e4}) {
      for (double eps : {0.45, 1.0}) {
        const double s = std::string(basis) == "superficial" ? eps : 1.0;
        p.add({re * kMu / (kRho * d * s), 0, 0}, {0.3, 0.4, std::sqrt(0.75)}, eps);
        res.push_back(re);
      }
    }
    const json params = {{"voidage", "none"}, {"reynolds", basis}};
    const Outputs with_axis = run(m, params, kSphere, p);
    const Outputs no_axis = run(m, params, kSphere, p, false);                // a sphere needs no axis
    const fluidbed_shape rod_as_sphere{FLUIDBED_SHAPE_SPHEROCYLINDER, d, d};  // L = d: a sphere, Phi = 1 exactly
    const Outputs rod = run(m, params, rod_as_sphere, p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double s = std::string(basis) == "superficial" ? p.fluid_fraction[i] : 1.0;
      INFO(basis << " Re " << res[i]);
      CHECK(with_axis.at(i) == Approx(hs_sphere_beta_isolated(res[i], s, d)).epsilon(1e-13));
      CHECK(no_axis.at(i) == with_axis.at(i));
      CHECK(rod.at(i) == with_axis.at(i));
    }
  }
}

void composition_with_voidage(const ModelInfo& m) {
  // DragModel multiplies beta_isolated by the voidage model at the drag's own Re and eps_f
  const fluidbed_shape shape = natural_shape(m);
  Particles p;
  for (double re : {0.05, 3.0, 31.6, 400.0}) p.add({speed_for(re, shape), 0.1, 0.0}, {0.6, 0.8, 0.0}, 0.42);
  for (const char* basis : {"superficial", "interstitial"}) {
    const Outputs d = run(m, {{"voidage", "di_felice"}, {"reynolds", basis}}, shape, p);
    const Outputs none = run(m, {{"voidage", "none"}, {"reynolds", basis}}, shape, p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      CHECK(d.beta_isolated[i] == none.at(i));
      CHECK(d.at(i) == Approx(none.at(i) * cl::di_felice_factor(d.reynolds[i], 0.42)).epsilon(1e-13));
    }
  }
  // the two Reynolds bases coincide at eps_f = 1
  const Particles dilute = at_angle(speed_for(20.0, shape), 0.4, 1.0);
  CHECK(run(m, {{"reynolds", "superficial"}}, shape, dilute).at(0) ==
        run(m, {{"reynolds", "interstitial"}}, shape, dilute).at(0));
}

void sp_sin2_interpolation(const ModelInfo& m) {
  for (double re : {0.5, 50.0, 1500.0}) {
    const double s = speed_for(re, kAr4);
    const json none = {{"voidage", "none"}};
    const double b0 = run(m, none, kAr4, at_angle(s, 0.0, 0.8)).at(0);
    const double b45 = run(m, none, kAr4, at_angle(s, pi / 4, 0.8)).at(0);
    const double b90 = run(m, none, kAr4, at_angle(s, pi / 2, 0.8)).at(0);
    CHECK(b45 == Approx(0.5 * (b0 + b90)).epsilon(1e-13));
    CHECK(b90 > b0);
  }
}

void mp_drag_dilute_limit(const ModelInfo& m) {
  const ModelInfo& sp = model(Family::drag, "sanjeevi_padding_sp");
  for (const char* basis : {"superficial", "interstitial"}) {
    Particles p;
    for (double re : {0.01, 0.1, 1.0, 10.0, 100.0, 1000.0, 1e4})
      for (double phi : {0.0, 0.4, pi / 4, 1.2, pi / 2})
        p.add({speed_for(re, kAr4), 0, 0}, {std::cos(phi), std::sin(phi), 0}, 1.0);
    const Outputs mp = run(m, {{"reynolds", basis}}, kAr4, p);
    const Outputs spo = run(sp, {{"reynolds", basis}, {"voidage", "none"}}, kAr4, p);
    for (std::size_t i = 0; i < p.size(); ++i) {
      INFO(basis << " particle " << i);
      CHECK(mp.at(i) == Approx(spo.at(i)).epsilon(1e-12));
    }
  }
  // inside and outside the fitted range (0.1 <= Re <= 1000, 0.1 <= eps_s <= 0.5)
  CHECK(run(m, json::object(), kAr4, at_angle(speed_for(100, kAr4) / 0.7, 0.3, 0.7)).outside_validity == 0u);
  CHECK(run(m, json::object(), kAr4, at_angle(speed_for(100, kAr4) / 0.4, 0.3, 0.4)).outside_validity == 1u);
  CHECK(run(m, json::object(), kAr4, at_angle(speed_for(3000, kAr4) / 0.7, 0.3, 0.7)).outside_validity == 1u);
  // crowding raises the drag
  CHECK(run(m, json::object(), kAr4, at_angle(1.0, 0.3, 0.5)).at(0) >
        run(m, json::object(), kAr4, at_angle(1.0, 0.3, 1.0)).at(0));
}

double printed_f_isol(double re, const cl::SanjeeviCoefficients& k) {
  return cl::sanjeevi_isolated_drag_coefficient(re, k) * re / 24.0;
}

void mp_lift_dilute_limit(const ModelInfo& m) {
  // docs/closures.md §9: at eps_s = 0, F_L = 3 pi mu d_v (F_d,isol,90 - F_d,isol,0) sin phi cos phi s |w| e_L,
  // with e_L = -y for slip +x and axis tilted towards +y
  const cl::SanjeeviDragTable t2;
  const double dv = volume_equivalent_diameter(kAr4);
  for (double re : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
    for (double phi : {0.3, pi / 4, 1.1}) {
      const double s = speed_for(re, kAr4);
      const Outputs o = run(m, json::object(), kAr4, at_angle(s, phi, 1.0));
      const double expected = 3 * pi * kMu * dv * (printed_f_isol(re, t2.phi90) - printed_f_isol(re, t2.phi0)) *
                              std::sin(phi) * std::cos(phi) * s;
      INFO("Re " << re << " phi " << phi);
      CHECK(-o.vec(0)[1] == Approx(expected).epsilon(1e-12));
    }
  }
  // by design it does not equal the Zastawny lift (docs/closures.md §5): about 4x at Re 1, 45 deg
  const double s = speed_for(1.0, kAr4);
  const double mp = norm3(run(m, json::object(), kAr4, at_angle(s, pi / 4, 1.0)).vec(0));
  const double z = norm3(run(model(Family::lift, "zastawny"), json::object(), kAr4, at_angle(s, pi / 4, 1.0)).vec(0));
  CHECK(mp / z == Approx(4.43 / 1.16).epsilon(0.01));
}

void mp_torque_dilute_limit(const ModelInfo& m) {
  // docs/closures.md §9: at eps_s = 0, T = 2 pi mu d_v^2 T_p,isol sin phi cos phi s |w| e_T, with
  // T_p,isol = (Re/16) C_T^Z(Re, 45 deg); it equals the Zastawny torque only at 45 deg
  const double dv = volume_equivalent_diameter(kAr4);
  const ModelInfo& z = model(Family::torque, "zastawny");
  for (double re : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
    const double s = speed_for(re, kAr4);
    for (double phi : {0.3, pi / 4, 1.1}) {
      const Outputs o = run(m, json::object(), kAr4, at_angle(s, phi, 1.0));
      const double t_isol = re / 16 * cl::zastawny_coefficient(re, pi / 4, cl::kZastawnyTorqueTable3);
      const double expected = 2 * pi * kMu * dv * dv * t_isol * std::sin(phi) * std::cos(phi) * s;
      INFO("Re " << re << " phi " << phi);
      CHECK(o.vec(0)[2] == Approx(expected).epsilon(1e-12));
    }
    const double mp45 = run(m, json::object(), kAr4, at_angle(s, pi / 4, 1.0)).vec(0)[2];
    const double z45 = run(z, json::object(), kAr4, at_angle(s, pi / 4, 1.0)).vec(0)[2];
    CHECK(mp45 == Approx(z45).epsilon(1e-12));
    const double mp30 = run(m, json::object(), kAr4, at_angle(s, pi / 6, 1.0)).vec(0)[2];
    const double z30 = run(z, json::object(), kAr4, at_angle(s, pi / 6, 1.0)).vec(0)[2];
    CHECK(std::fabs(mp30 / z30 - 1) > 1e-3);
  }
}

void zastawny_coefficient_through_plugin(const ModelInfo& m) {
  const bool lift = m.family == Family::lift;
  const double dv = volume_equivalent_diameter(kAr4);
  const auto& k = lift ? cl::kZastawnyLiftTable3 : cl::kZastawnyTorqueTable3;
  for (double re : {0.1, 1.0, 300.0, 1000.0, 2000.0}) {
    for (double phi : {0.2, pi / 4, 1.3}) {
      const double s = speed_for(re, kAr4);
      const Outputs o = run(m, json::object(), kAr4, at_angle(s, phi, 0.5));  // interstitial default: eps_f unused
      const double reference =
          lift ? 0.5 * kRho * pi / 4 * dv * dv * s * s : 0.5 * kRho * pi / 8 * dv * dv * dv * s * s;
      INFO("Re " << re << " phi " << phi);
      CHECK(norm3(o.vec(0)) / reference == Approx(cl::zastawny_coefficient(re, phi, k)).epsilon(1e-12));
    }
  }
  if (!lift) {  // docs/closures.md §5: 0.948 / 0.879 at Re 300 / 1000, 45 deg
    const double ref = 0.5 * kRho * pi / 8 * dv * dv * dv;
    const double s300 = speed_for(300, kAr4), s1000 = speed_for(1000, kAr4);
    CHECK(norm3(run(m, json::object(), kAr4, at_angle(s300, pi / 4, 1)).vec(0)) / (ref * s300 * s300) ==
          Approx(0.948).margin(5e-4));
    CHECK(norm3(run(m, json::object(), kAr4, at_angle(s1000, pi / 4, 1)).vec(0)) / (ref * s1000 * s1000) ==
          Approx(0.879).margin(5e-4));
  }
  // the superficial option uses eps_f |w| in Re only
  const double s = speed_for(100, kAr4);
  const Outputs sup = run(m, {{"reynolds", "superficial"}}, kAr4, at_angle(s / 0.5, 0.6, 0.5));
  const Outputs inter = run(m, json::object(), kAr4, at_angle(s, 0.6, 0.5));
  CHECK(sup.reynolds[0] == Approx(inter.reynolds[0]).epsilon(1e-14));
  CHECK(norm3(sup.vec(0)) == Approx(4.0 * norm3(inter.vec(0))).epsilon(1e-12));  // |w|^2, same C
}

void gidaspow_ergun_and_jump(const ModelInfo& m) {
  const double d = kSphere.diameter;
  const double vp = pi * d * d * d / 6;
  // fixed bed: -dp/dz = n beta |w| / eps_f with n = eps_s / V_p particles per volume, U = eps_f |w|
  for (double eps : {0.36, 0.4, 0.5, 0.6, 0.7, 0.79}) {
    for (double u : {0.01, 0.3, 1.0, 1.7, 5.0}) {
      const double w = u / eps;
      const double beta = run(m, json::object(), kSphere, at_angle(w, 0, eps)).at(0);
      const double dpdz = (1 - eps) / vp * beta * w / eps;
      const double ergun = cl::GidaspowDrag::ergun_pressure_gradient({kRho, kMu}, u, eps, d);
      INFO("eps_f " << eps << " U " << u);
      CHECK(dpdz == Approx(ergun).epsilon(1e-12));
    }
  }
  // the jump at eps_f = 0.8: Ergun just below, Wen-Yu at and above (docs/closures.md §10)
  for (double w : {0.05, 1.0, 3.0}) {
    const double below = run(m, json::object(), kSphere, at_angle(w, 0, std::nextafter(0.8, 0.0))).at(0);
    const double at = run(m, json::object(), kSphere, at_angle(w, 0, 0.8)).at(0);
    const double es = 0.2, re = 0.8 * kRho * d * w / kMu;
    const double ergun = vp * (150 * es * kMu / (0.8 * d * d) + 1.75 * kRho * w / d);
    const double cd = re < 1000 ? 24 / re * (1 + 0.15 * std::pow(re, 0.687)) : 0.44;
    const double wen_yu = vp * 0.75 * cd * 0.8 * kRho * w * std::pow(0.8, -2.65) / d;
    INFO("|w| " << w);
    CHECK(below == Approx(ergun).epsilon(1e-12));
    CHECK(at == Approx(wen_yu).epsilon(1e-12));
    CHECK(std::fabs(at / below - 1) > 0.05);  // a real jump, the model's own
  }
  // switch_fluid_fraction moves it: at eps_f = 0.75 Wen-Yu with the switch at 0.7, Ergun with 0.8
  const double w = 1.0, eps = 0.75, re = eps * kRho * d * w / kMu;
  const double wy75 = run(m, {{"switch_fluid_fraction", 0.7}}, kSphere, at_angle(w, 0, eps)).at(0);
  const double er75 = run(m, json::object(), kSphere, at_angle(w, 0, eps)).at(0);
  CHECK(er75 == Approx(vp * (150 * (1 - eps) * kMu / (eps * d * d) + 1.75 * kRho * w / d)).epsilon(1e-12));
  CHECK(wy75 ==
        Approx(vp * 0.75 * 24 / re * (1 + 0.15 * std::pow(re, 0.687)) * eps * kRho * w * std::pow(eps, -2.65) / d)
            .epsilon(1e-12));
  // eps_s -> 0 stays finite
  const Outputs empty = run(m, json::object(), kSphere, at_angle(w, 0, 1.0));
  CHECK(std::isfinite(empty.at(0)));
  CHECK(empty.at(0) > 0);
  // spheres are its validity; a rod is counted as outside
  CHECK(run(m, json::object(), kAr4, at_angle(w, 0.3, 0.6)).outside_validity == 1u);
  CHECK(run(m, json::object(), kSphere, at_angle(w, 0.3, 0.6)).outside_validity == 0u);
}

void di_felice_specific(const ModelInfo& m) {
  Particles p;
  const double res[] = {0.0, 1e-3, 0.01, 1.0, std::pow(10.0, 1.5), 1e4, 1e5};
  for (double re : res) p.add({0, 0, 0}, {1, 0, 0}, 0.5), p.reynolds.back() = re;
  const Outputs o = run(m, json::object(), kSphere, p);
  CHECK(o.at(0) == Approx(std::pow(0.5, -1.7)).epsilon(1e-14));      // Re = 0: chi = 3.7
  CHECK(o.at(4) == Approx(std::pow(0.5, 2 - 3.05)).epsilon(1e-14));  // the minimum of chi, at Re = 10^1.5
  for (std::size_t i = 0; i < p.size(); ++i) CHECK(o.at(i) >= std::pow(0.5, 2 - 3.05) * (1 - 1e-14));
  CHECK(o.outside_validity == 2u);  // 1e-3 and 1e5 (Re = 0 is not counted)
}

void none_specific(const ModelInfo& m) {
  Particles p;
  for (double re : {0.0, 1.0, 1e6}) p.add({0, 0, 0}, {1, 0, 0}, 0.35), p.reynolds.back() = re;
  const Outputs o = run(m, json::object(), kSphere, p);
  for (double f : o.value) CHECK(f == 1.0);
  CHECK(o.outside_validity == 0u);
}

using Check = std::function<void(const ModelInfo&)>;
const std::map<std::pair<Family, std::string>, std::vector<std::pair<const char*, Check>>> kSpecific = {
    {{Family::drag, "hoelzer_sommerfeld"},
     {{"sphere limit and Phi = 1 trap", hs_sphere_limit}, {"drag x voidage composition", composition_with_voidage}}},
    {{Family::drag, "sanjeevi_padding_sp"},
     {{"sin^2 interpolation", sp_sin2_interpolation}, {"drag x voidage composition", composition_with_voidage}}},
    {{Family::drag, "sanjeevi_padding_mp"}, {{"dilute limit equals sanjeevi_padding_sp x none", mp_drag_dilute_limit}}},
    {{Family::drag, "gidaspow"}, {{"Ergun fixed-bed pressure drop and the jump at 0.8", gidaspow_ergun_and_jump}}},
    {{Family::lift, "zastawny"}, {{"C_L through the plugin", zastawny_coefficient_through_plugin}}},
    {{Family::lift, "sanjeevi_padding_mp"}, {{"dilute limit of §9", mp_lift_dilute_limit}}},
    {{Family::torque, "zastawny"}, {{"C_T through the plugin", zastawny_coefficient_through_plugin}}},
    {{Family::torque, "sanjeevi_padding_mp"},
     {{"dilute limit T_p,isol sin cos, = Zastawny at 45 deg", mp_torque_dilute_limit}}},
    {{Family::voidage, "di_felice"}, {{"chi limits and minimum", di_felice_specific}}},
    {{Family::voidage, "none"}, {{"f = 1", none_specific}}},
};

}  // namespace

TEST_CASE("models: every registered model has invariant coverage", "[models][invariants]") {
  for (const ModelInfo* m : standard_registry().models()) {
    INFO(to_string(m->family)
         << " model '" << m->name << "' (" << m->origin
         << ") has no invariant coverage: add it to kSpecific in tests/models/test_model_invariants.cpp");
    CHECK(kSpecific.count({m->family, m->name}) == 1);
    CHECK_FALSE(generic(m->family).empty());
  }
}

TEST_CASE("models: invariants of docs/closures.md §6, §9, §10 through the plugins", "[models][invariants]") {
  for (const ModelInfo* m : standard_registry().models()) {
    const auto specific = kSpecific.find({m->family, m->name});
    for (const auto& [name, check] : generic(m->family)) {
      SECTION(to_string(m->family) + "/" + m->name + ": " + name) { check(*m); }
    }
    if (specific == kSpecific.end()) continue;  // reported by the coverage test
    for (const auto& [name, check] : specific->second) {
      SECTION(to_string(m->family) + "/" + m->name + ": " + name) { check(*m); }
    }
  }
}
