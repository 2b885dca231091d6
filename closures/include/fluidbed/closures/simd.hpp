#pragma once
// SIMD blocks for the closure templates (numeric.hpp): Block<W> is W doubles evaluated together,
// a GCC/Clang vector type (4 doubles = one AVX2 register under -march=x86-64-v3; 2 = one SSE2
// register), with lane-wise comparisons giving integer masks (-1 / 0) and selects compiling to
// blends, so that the masked formulas run branch-free.
//
// exp and log are vectorised here (glibc's vector math needs -ffast-math, which the project forbids;
// Eigen 3.4's select is not vectorised). Both are written for accuracy first:
//   exp: x = n ln2 + r (Cody-Waite, |r| <= ln2/2), exp(r) by its Taylor series to r^13
//        (truncation < 2e-17), times 2^n built in the exponent bits.
//   log: x = 2^e m, m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s), s = (m - 1)/(m + 1), |s| < 0.172,
//        series to s^23 (truncation < 1e-19), plus e ln2 in two parts.
// Measured against glibc over the whole double range (tests/closures/test_simd.cpp): within 3 ulp
// (about 6.7e-16 relative). Special values: exp(-inf) = 0, exp(+inf) = inf, exp(nan) = nan;
// log(0) = -inf, log(x < 0) = nan, log(inf) = inf, log(nan) = nan, subnormal x exact. One
// deliberate difference: exp(x) for x < -708 (results below 3.3e-308, the subnormal range) is 0.
#include <cmath>
#include <cstdint>
#if defined(__FMA__)
#include <immintrin.h>
#endif

#include "fluidbed/closures/numeric.hpp"

namespace fluidbed::closures {

namespace simd {

template <int W>
struct Vector;
template <>
struct Vector<2> {
  typedef double Double __attribute__((vector_size(16)));
  typedef long long Mask __attribute__((vector_size(16)));
};
template <>
struct Vector<4> {
  typedef double Double __attribute__((vector_size(32)));
  typedef long long Mask __attribute__((vector_size(32)));
};

template <class D>
inline constexpr int lanes_of = sizeof(D) / sizeof(double);

template <class D>
inline D splat(double v) {
  return D{} + v;
}

//! a b + c with a single rounding: the FMA instruction where the target has it, else lane by lane
//! std::fma (exact, slower).
template <class D>
inline D fma(D a, D b, D c) {
#if defined(__FMA__)
  if constexpr (sizeof(D) == 32) {
    return (D)__builtin_ia32_vfmaddpd256((__v4df)a, (__v4df)b, (__v4df)c);
  } else {
    return (D)__builtin_ia32_vfmaddpd((__v2df)a, (__v2df)b, (__v2df)c);
  }
#else
  D r;
  for (int i = 0; i < lanes_of<D>; ++i) r[i] = std::fma(a[i], b[i], c[i]);
  return r;
#endif
}

template <class D, class L>
inline D exp(D x) {
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52: adding it rounds to an integer
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 0.6931471803691238;  // 32 significant bits: n kLn2Hi is exact
  constexpr double kLn2Lo = 1.9082149292705877e-10;
  const D t = x * kLog2e + kMagic;
  const D n = t - kMagic;  // round(x / ln2)
  const D r = (x - n * kLn2Hi) - n * kLn2Lo;
  // exp(r) = sum r^k / k!, k = 0..13, by Horner
  constexpr double c[] = {1.0 / 479001600.0,
                          1.0 / 39916800.0,
                          1.0 / 3628800.0,
                          1.0 / 362880.0,
                          1.0 / 40320.0,
                          1.0 / 5040.0,
                          1.0 / 720.0,
                          1.0 / 120.0,
                          1.0 / 24.0,
                          1.0 / 6.0,
                          0.5,
                          1.0,
                          1.0};
  D p = splat<D>(1.0 / 6227020800.0);
  for (double ck : c) p = simd::fma(p, r, splat<D>(ck));
  // 2^(n-1) from the exponent bits (n - 1 >= -1022 on the path used), times 2 at the end so that
  // n = 1024 (x up to 709.78) does not overflow the scale itself.
  const L n_int = (L)t - (L)splat<D>(kMagic);
  const D scale = (D)((n_int + 1022) << 52);
  D y = p * scale * 2.0;
  y = x > 709.782712893384 ? splat<D>(HUGE_VAL) : y;
  y = x < -708.0 ? splat<D>(0.0) : y;
  return x != x ? x : y;
}

template <class D, class L>
inline D log(D x) {
  constexpr double kMagic = 6755399441055744.0;
  constexpr double kLn2Hi = 0.6931471803691238, kLn2Lo = 1.9082149292705877e-10;
  const L subnormal = x < 2.2250738585072014e-308;
  const D xs = subnormal ? x * 18014398509481984.0 : x;  // * 2^54
  const L bits = (L)xs;
  const L biased = (bits >> 52) & 0x7ff;
  D m = (D)((bits & 0x000FFFFFFFFFFFFFLL) | 0x3FF0000000000000LL);  // [1, 2)
  const L big = m > 1.4142135623730951;
  m = big ? m * 0.5 : m;
  const L e_int = biased - 1023 - big + (subnormal & -54LL);  // big is -1 where set
  const D e = (D)(e_int + (L)splat<D>(kMagic)) - kMagic;
  const D f = m - 1.0;
  const D s = f / (2.0 + f);
  const D z = s * s;
  // atanh(s)/s = sum z^k / (2k + 1), k = 0..11
  constexpr double c[] = {1.0 / 21, 1.0 / 19, 1.0 / 17, 1.0 / 15, 1.0 / 13, 1.0 / 11,
                          1.0 / 9,  1.0 / 7,  1.0 / 5,  1.0 / 3,  1.0};
  D p = splat<D>(1.0 / 23);
  for (double ck : c) p = simd::fma(p, z, splat<D>(ck));
  D y = e * kLn2Hi + (2.0 * s * p + e * kLn2Lo);
  y = x == 0.0 ? splat<D>(-HUGE_VAL) : y;
  y = (x < 0.0 || x != x) ? splat<D>(NAN) : y;
  return x == HUGE_VAL ? x : y;
}

template <class D>
inline D sqrt(D x) {
  D r;
  for (int i = 0; i < lanes_of<D>; ++i) r[i] = std::sqrt(x[i]);  // vsqrtpd under -fno-math-errno
  return r;
}

}  // namespace simd

//! W doubles evaluated together (W = 2 or 4).
template <int W>
using Block = typename simd::Vector<W>::Double;

template <int W>
struct BlockOps {
  using T = typename simd::Vector<W>::Double;
  using Mask = typename simd::Vector<W>::Mask;
  static constexpr int width = W;
  static T splat(double v) { return simd::splat<T>(v); }
  static T fma(const T& a, const T& b, const T& c) { return simd::fma(a, b, c); }
  static Mask no_lanes() { return Mask{}; }
  static Mask all_lanes() { return Mask{} - 1; }
  static T exp(const T& x) { return simd::exp<T, Mask>(x); }
  static T log(const T& x) { return simd::log<T, Mask>(x); }
  static T sqrt(const T& x) { return simd::sqrt(x); }
  static T abs(const T& x) { return (T)((Mask)x & 0x7FFFFFFFFFFFFFFFLL); }
  static T min(const T& a, const T& b) { return a < b ? a : b; }
  static T max(const T& a, const T& b) { return a > b ? a : b; }
  static T select(const Mask& m, const T& a, const T& b) { return m ? a : b; }
  static T select(const Mask& m, const T& a, double b) { return m ? a : splat(b); }
  static T select(const Mask& m, double a, const T& b) { return m ? splat(a) : b; }
  static T select(const Mask& m, double a, double b) { return m ? splat(a) : splat(b); }
  static bool all_finite(const T& x) {
    for (int i = 0; i < W; ++i)
      if (!std::isfinite(x[i])) return false;
    return true;
  }
  static int count(const Mask& m) {
    int n = 0;
    for (int i = 0; i < W; ++i) n += m[i] != 0;
    return n;
  }
  static bool lane(const Mask& m, int i) { return m[i] != 0; }
  static double lane(const T& x, int i) { return x[i]; }
};

template <>
struct Ops<Block<2>> : BlockOps<2> {};
template <>
struct Ops<Block<4>> : BlockOps<4> {};

}  // namespace fluidbed::closures
