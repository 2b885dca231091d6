// The sample values that docs/closures.md documents (computed there by an independent Python
// evaluation), checked against the closures/ functions to the digits printed, plus the closure-level
// limits the document asserts: geometry, the sphere limit and the Phi = 1 trap, the Eq. 19 sign,
// the dilute limit of the multi-particle fit, T_p,isol, and the direction sense check of §6.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "fluidbed/closures/closures.hpp"

namespace cl = fluidbed::closures;
using std::numbers::pi;

namespace {

const cl::ParticleShape kAr4 = cl::ParticleShape::make_spherocylinder(0.003, 0.012);
const cl::ParticleShape kAr1 = cl::ParticleShape::make_sphere(0.0053);
const cl::SanjeeviDragTable kTable2{};

//! A printed value with n decimals: |x - printed| <= half a unit of the last digit (plus round-off).
bool printed(double x, double value, int decimals) {
  return std::fabs(x - value) <= 0.5 * std::pow(10.0, -decimals) + 1e-12;
}

double deg(double d) { return d * pi / 180.0; }

double cd_hs(double re, const cl::ParticleShape& s, double theta_deg,
             cl::LengthwiseArea area = cl::LengthwiseArea::cosine) {
  const auto p = cl::hoelzer_sommerfeld_sphericities(s, deg(theta_deg), area);
  return cl::hoelzer_sommerfeld_drag_coefficient(re, p.sphericity, p.lengthwise, p.crosswise);
}

}  // namespace

TEST_CASE("docs/closures.md §0: derived AR-4 and AR-1 geometry", "[closures][documented]") {
  CHECK(std::fabs(kAr4.volume / 7.77544e-8 - 1) < 1e-6);
  CHECK(std::fabs(kAr4.surface / 1.13097e-4 - 1) < 1e-5);
  CHECK(printed(kAr4.equivalent_diameter * 1e3, 5.2955, 4));
  CHECK(std::fabs(1442 * kAr4.volume / 1.12122e-4 - 1) < 1e-5);
  CHECK(printed(kAr4.sphericity, 0.77896, 5));
  CHECK(kAr4.rod_length == Approx(0.009).epsilon(1e-15));
  CHECK(kAr4.is_ar4());
  CHECK(cl::ParticleShape::make_spherocylinder(0.001, 0.004).is_ar4());  // any size
  CHECK_FALSE(cl::ParticleShape::make_spherocylinder(0.002, 0.004).is_ar4());
  CHECK_FALSE(kAr1.is_ar4());
  CHECK(std::fabs(kAr1.volume / 7.79518e-8 - 1) < 1e-6);
  CHECK(std::fabs(kAr1.surface / 8.82473e-5 - 1) < 1e-5);
  CHECK(std::fabs(1442 * kAr1.volume / 1.12407e-4 - 1) < 1e-5);
  CHECK(kAr1.sphericity == 1.0);              // exactly: never computed for a sphere
  CHECK(kAr1.equivalent_diameter == 0.0053);  // exactly
  // With L_rod = L (the rejected reading) d_v would be 5.74 mm (docs/closures.md §0).
  CHECK(printed(cl::volume_equivalent_diameter(0.003, 0.015) * 1e3, 5.74, 2));
}

TEST_CASE("docs/closures.md §1: Hölzer-Sommerfeld sample values", "[closures][documented]") {
  CHECK(printed(cd_hs(100, kAr4, 0), 0.867, 3));
  CHECK(printed(cd_hs(100, kAr4, 30), 1.338, 3));
  CHECK(printed(cd_hs(100, kAr4, 60), 1.694, 3));
  CHECK(printed(cd_hs(100, kAr4, 90), 1.836, 3));
  CHECK(cd_hs(100, kAr1, 37) == Approx(0.24 + 0.30 + 0.42).epsilon(1e-15));
  // |sin| and |cos|: theta and 180 - theta agree
  CHECK(cd_hs(100, kAr4, 150) == Approx(cd_hs(100, kAr4, 30)).epsilon(1e-14));
  const auto p0 = cl::hoelzer_sommerfeld_sphericities(kAr4, 0.0);
  CHECK(printed(p0.crosswise, 3.116, 3));  // > 1 is right: end-on silhouette smaller than the sphere's
  const auto p90 = cl::hoelzer_sommerfeld_sphericities(kAr4, pi / 2);
  const auto p90_mean = cl::hoelzer_sommerfeld_sphericities(kAr4, pi / 2, cl::LengthwiseArea::exact_mean);
  CHECK(printed(p90.lengthwise, 0.445, 3));
  CHECK(printed(p90_mean.lengthwise, 0.682, 3));
  // the exact mean equals the cosine form at 0 deg
  CHECK(cl::hoelzer_sommerfeld_sphericities(kAr4, 0.0, cl::LengthwiseArea::exact_mean).lengthwise ==
        Approx(p0.lengthwise).epsilon(1e-14));
  // natural log makes the Newton term 11 % larger at Phi = 0.779
  const double ratio = cl::hoelzer_sommerfeld_newton_term(kAr4.sphericity, cl::NewtonLog::natural) /
                       cl::hoelzer_sommerfeld_newton_term(kAr4.sphericity);
  CHECK(printed(ratio, 1.11, 2));
}

TEST_CASE("docs/closures.md §1: sphere limit and the Phi = 1 round-off trap", "[closures][documented]") {
  for (double theta : {0.0, 0.3, 1.0, pi / 2}) {
    const auto p = cl::hoelzer_sommerfeld_sphericities(kAr1, theta);
    CHECK(p.sphericity == 1.0);
    CHECK(p.lengthwise == 1.0);
    CHECK(p.crosswise == 1.0);
  }
  CHECK(cl::hoelzer_sommerfeld_newton_term(1.0) == 0.42);
  CHECK(cl::hoelzer_sommerfeld_newton_term(1.0 + 4e-16) == 0.42);  // (-log10 Phi)^0.2 would be NaN
  CHECK(cl::hoelzer_sommerfeld_newton_term(1.5) == 0.42);
  const double just_below = cl::hoelzer_sommerfeld_newton_term(1.0 - 4e-16) / 0.42 - 1.0;
  CHECK(just_below > 6.0e-4);  // the 0.065 % of docs/closures.md §1: why a sphere must not compute Phi
  CHECK(just_below < 7.0e-4);
  // A spherocylinder with L = d is a sphere, exactly.
  const auto degenerate_rod = cl::ParticleShape::make_spherocylinder(0.0053, 0.0053);
  CHECK(degenerate_rod.sphere);
  CHECK(degenerate_rod.sphericity == 1.0);
}

TEST_CASE("closures: complete elliptic integral E(k) by the AGM", "[closures][documented]") {
  auto e = [](double k) { return cl::complete_elliptic_e(k, std::sqrt((1 - k) * (1 + k))); };
  CHECK(e(0.0) == Approx(pi / 2).epsilon(1e-15));
  CHECK(cl::complete_elliptic_e(1.0, 0.0) == 1.0);
  CHECK(e(0.5) == Approx(1.4674622093394272).epsilon(1e-15));
  CHECK(e(std::sin(deg(80))) == Approx(1.0401143957060106).epsilon(1e-14));  // E(sin 80 deg), by quadrature
  // near k = 1 (theta -> 90 deg): E = 1 + (k'^2/2)(ln(4/k') - 1/2) + O(k'^4 ln k')
  const double kc = 1e-6;
  CHECK(cl::complete_elliptic_e(std::sqrt(1 - kc * kc), kc) ==
        Approx(1 + kc * kc / 2 * (std::log(4 / kc) - 0.5)).epsilon(1e-14));
}

TEST_CASE("docs/closures.md §2: Di Felice chi and factor", "[closures][documented]") {
  double chi_min = 10, re_min = 0;
  for (int i = -300; i <= 500; ++i) {
    const double re = std::pow(10.0, i / 100.0);
    if (cl::di_felice_chi(re) < chi_min) chi_min = cl::di_felice_chi(re), re_min = re;
  }
  CHECK(printed(chi_min, 3.05, 2));
  CHECK(std::fabs(std::log10(re_min) - 1.5) < 0.011);  // Re = 31.6
  CHECK(cl::di_felice_chi(0.0) == 3.7);
  CHECK(cl::di_felice_chi(1e-30) == Approx(3.7).epsilon(1e-15));
  for (double re : {0.0, 1e-3, 1.0, 31.6, 1e3, 1e7}) CHECK(cl::di_felice_factor(re, 1.0) == 1.0);
  CHECK(cl::di_felice_factor(0.0, 0.5) == Approx(std::pow(0.5, -1.7)).epsilon(1e-14));
}

TEST_CASE("docs/closures.md §3: Sanjeevi et al. 2018 isolated drag against the raw DNS", "[closures][documented]") {
  const auto& k0 = kTable2.phi0;
  const auto& k90 = kTable2.phi90;
  CHECK(printed(cl::sanjeevi_isolated_drag_coefficient(300, k0), 0.4203, 4));
  CHECK(printed(cl::sanjeevi_isolated_drag_coefficient(300, k90), 1.2851, 4));
  CHECK(printed(cl::sanjeevi_isolated_drag_coefficient(1000, k0), 0.2155, 4));
  CHECK(printed(cl::sanjeevi_isolated_drag_coefficient(1000, k90), 1.0922, 4));
  // the DNS of SKPsanjeevi/lb3d, within 1 %
  CHECK(std::fabs(cl::sanjeevi_isolated_drag_coefficient(300, k0) / 0.4170 - 1) < 0.01);
  CHECK(std::fabs(cl::sanjeevi_isolated_drag_coefficient(300, k90) / 1.2974 - 1) < 0.01);
  CHECK(std::fabs(cl::sanjeevi_isolated_drag_coefficient(1000, k0) / 0.2146 - 1) < 0.01);
  CHECK(std::fabs(cl::sanjeevi_isolated_drag_coefficient(1000, k90) / 1.0832 - 1) < 0.01);
  // the paper's printed sign, a5 (1 - exp(+a4 Re)), gives 0.375 at Re 300, phi = 0 (docs/closures.md §3),
  // 10 % below the DNS. (At Re 1000 it gives 0.059; docs/closures.md prints 0.162 there, which no reading
  // of the formula reproduced here.)
  auto paper_sign = [](double re, const cl::SanjeeviCoefficients& k) {
    return (k.a1 / re + k.a2 / std::pow(re, k.a3)) * std::exp(-k.a4 * re) + k.a5 * (1 - std::exp(k.a4 * re));
  };
  CHECK(printed(paper_sign(300, k0), 0.375, 3));
  CHECK(paper_sign(1000, k0) < 0.5 * 0.2146);
  // Stokes limit F_d,isol -> a1/24
  CHECK(printed(cl::sanjeevi_isolated_cd_re(1e-12, std::log(1e-12), k0) / 24, 1.020, 3));
  CHECK(printed(cl::sanjeevi_isolated_cd_re(1e-12, std::log(1e-12), k90) / 24, 1.329, 3));
  // the sin^2 rule at 45 deg and Re 300: 0.853 (DNS 0.940, a known limit of the model)
  const double cd45 =
      0.5 * (cl::sanjeevi_isolated_drag_coefficient(300, k0) + cl::sanjeevi_isolated_drag_coefficient(300, k90));
  CHECK(printed(cd45, 0.853, 3));
  // C_d Re form equals C_d times Re
  for (double re : {0.1, 3.0, 300.0, 5000.0})
    CHECK(cl::sanjeevi_isolated_cd_re(re, std::log(re), k90) ==
          Approx(cl::sanjeevi_isolated_drag_coefficient(re, k90) * re).epsilon(1e-13));
}

TEST_CASE("docs/closures.md §4: multi-particle drag, lift and T_p,isol sample values", "[closures][documented]") {
  const double f90 = cl::sanjeevi_normalised_drag(100, 0.3, kTable2.phi90);
  const double f0 = cl::sanjeevi_normalised_drag(100, 0.3, kTable2.phi0);
  CHECK(printed(f90, 32.1, 1));
  CHECK(printed(f0, 13.7, 1));
  CHECK(printed(f90 / f0, 2.35, 2));
  const double isolated_ratio = cl::sanjeevi_isolated_drag_coefficient(100, kTable2.phi90) /
                                cl::sanjeevi_isolated_drag_coefficient(100, kTable2.phi0);
  CHECK(printed(isolated_ratio, 2.37, 2));
  // dilute limit: Fbar_D(Re, 0) = F_d,isol exactly
  for (double re : {0.01, 0.1, 1.0, 10.0, 100.0, 1000.0, 1e4}) {
    for (const auto* k : {&kTable2.phi0, &kTable2.phi90}) {
      const double iso = cl::sanjeevi_isolated_drag_coefficient(re, *k) * re / 24;
      CHECK(cl::sanjeevi_normalised_drag(re, 0.0, *k) == Approx(iso).epsilon(1e-14));
    }
  }
  // lift at eps_s = 0 and 45 deg: C_L = (C_d,90 - C_d,0) sin cos = 0.432 / 0.438 at Re 300 / 1000
  for (auto [re, cl_expected] : {std::pair{300.0, 0.432}, std::pair{1000.0, 0.438}}) {
    const double c = 0.5 * (cl::sanjeevi_isolated_drag_coefficient(re, kTable2.phi90) -
                            cl::sanjeevi_isolated_drag_coefficient(re, kTable2.phi0));
    CHECK(printed(c, cl_expected, 3));
  }
  // T_p,isol = (Re/16) C_T^Z(Re, 45 deg)
  const std::pair<double, std::pair<double, int>> tp[] = {{0.1, {0.0074, 4}}, {1, {0.072, 3}},  {10, {0.683, 3}},
                                                          {100, {6.27, 2}},   {500, {28.7, 1}}, {1000, {54.9, 1}},
                                                          {2000, {104.4, 1}}};
  for (const auto& [re, value] : tp) {
    INFO("Re = " << re);
    CHECK(printed(cl::sanjeevi_isolated_torque(re, std::log(re)), value.first, value.second));
  }
  CHECK(cl::sanjeevi_isolated_torque(1e-12, std::log(1e-12)) < 1e-11);  // Stokes: no torque
}

TEST_CASE("docs/closures.md §5: Zastawny Table 3 sample values and exponent signs", "[closures][documented]") {
  CHECK(printed(cl::zastawny_coefficient(300, pi / 4, cl::kZastawnyTorqueTable3), 0.948, 3));
  CHECK(printed(cl::zastawny_coefficient(1000, pi / 4, cl::kZastawnyTorqueTable3), 0.879, 3));
  CHECK(printed(cl::zastawny_coefficient(1, pi / 4, cl::kZastawnyLiftTable3), 1.16, 2));
  CHECK(printed(0.5 * (cl::sanjeevi_isolated_drag_coefficient(1, kTable2.phi90) -
                       cl::sanjeevi_isolated_drag_coefficient(1, kTable2.phi0)),
                4.43, 2));
  // the 45-deg log-domain form equals the printed form
  for (double re : {0.1, 1.0, 300.0, 1e4})
    CHECK(cl::zastawny_coefficient_45(std::log(re), cl::kZastawnyTorqueTable3) ==
          Approx(cl::zastawny_coefficient(re, pi / 4, cl::kZastawnyTorqueTable3)).epsilon(1e-13));
  // the sin and cos exponents stay positive for Re >= 1e-10 (docs/closures.md §5, §6)
  for (const auto* k : {&cl::kZastawnyLiftTable3, &cl::kZastawnyTorqueTable3}) {
    for (double re : {1e-10, 1e-3, 0.1, 1.0, 1e3, 1e7}) {
      CHECK(k->c[4] + k->c[5] * std::pow(re, k->c[6]) > 0);
      CHECK(k->c[7] + k->c[8] * std::pow(re, k->c[9]) > 0);
    }
  }
}

TEST_CASE("docs/closures.md §6: direction vectors, sense check and degenerate cases", "[closures][documented]") {
  const double phi = deg(30);
  const cl::Vec3T<double> w{2.0, 0.0, 0.0}, u{std::cos(phi), std::sin(phi), 0.0};
  const auto inc = cl::incidence(u, w);
  CHECK(cl::sin_phi(inc) == Approx(std::sin(phi)).epsilon(1e-15));
  CHECK(cl::cos_phi(inc) == Approx(std::cos(phi)).epsilon(1e-15));
  // sin phi cos phi times the directions, as the multi-particle forms use them
  const auto lsc = cl::lift_direction_sin_cos_slip(w, inc);
  const auto tsc = cl::torque_direction_sin_cos(inc);
  CHECK(lsc.y == Approx(-2.0 * std::sin(phi) * std::cos(phi)).epsilon(1e-15));
  CHECK(tsc.z == Approx(std::sin(phi) * std::cos(phi)).epsilon(1e-15));
  CHECK_FALSE(inc.degenerate);
  const auto el = cl::lift_direction(w, inc);
  const auto et = cl::torque_direction(inc);
  CHECK(el.x == Approx(0).margin(1e-16));
  CHECK(el.y == Approx(-1).epsilon(1e-15));  // -y: the Stokes result
  CHECK(el.z == Approx(0).margin(1e-16));
  CHECK(et.z == Approx(1).epsilon(1e-15));  // +z: turns the particle broadside-on
  // even in u
  const auto inc_neg = cl::incidence(cl::Vec3T<double>{-u.x, -u.y, -u.z}, w);
  const auto el_neg = cl::lift_direction(w, inc_neg);
  const auto et_neg = cl::torque_direction(inc_neg);
  CHECK(el_neg.y == el.y);
  CHECK(et_neg.z == et.z);
  CHECK(cl::incidence_angle(u, w) == Approx(phi).epsilon(1e-15));
  CHECK(cl::incidence_angle(cl::Vec3T<double>{-u.x, -u.y, -u.z}, w) == Approx(phi).epsilon(1e-15));
  // degenerate: parallel, perpendicular, zero slip -> zero vectors
  for (const auto& axis : {cl::Vec3T<double>{1, 0, 0}, cl::Vec3T<double>{-1, 0, 0}, cl::Vec3T<double>{0, 1, 0}}) {
    const auto d = cl::incidence(axis, w);
    CHECK(d.degenerate);
    const auto l = cl::lift_direction(w, d);
    const auto t = cl::torque_direction(d);
    CHECK((l.x == 0 && l.y == 0 && l.z == 0));
    CHECK((t.x == 0 && t.y == 0 && t.z == 0));
  }
  const auto zero = cl::incidence(u, cl::Vec3T<double>{0, 0, 0});
  CHECK(zero.degenerate);
  CHECK(zero.sin2 == 0.0);
  CHECK(zero.cos2 == 1.0);
  // just outside the 1e-12 tolerance: not degenerate, unit vectors
  const double tiny = 1e-10;
  const auto near0 = cl::incidence(cl::Vec3T<double>{std::cos(tiny), std::sin(tiny), 0}, w);
  CHECK_FALSE(near0.degenerate);
  CHECK(cl::lift_direction(w, near0).y == Approx(-1).epsilon(1e-15));
}
