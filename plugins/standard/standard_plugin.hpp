// SPDX-License-Identifier: MIT
//
// Shared pieces of the standard closure plugins (drag.cpp, voidage.cpp, lift.cpp, torque.cpp):
// parameter reading, the coefficient overrides of docs/closures.md §9, the AR-4 shape rule, input
// checks with one-line messages, and the SIMD batch loop that feeds the closures/ kernels.
//
// The batch loop reads kWidth particles at a time into a closures::Block (whole-register loads and
// shuffles for the particle store's layout, strided gathers otherwise), evaluates the kernel
// template once for the block, and writes the lanes back. The last, partial block repeats its last
// particle in the unused lanes. Every input block is checked with vector compares (finite, fluid
// fraction in (0, 1], non-zero axis) and every output block before it is written (finite), so that
// a NaN or inf never leaves a plugin silently: the error names the particle index and the field.
#pragma once

#include <fluidbed/plugin_abi.h>
#include <fluidbed/plugin_sdk.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include "fluidbed/closures/closures.hpp"
#include "fluidbed/closures/simd.hpp"

namespace fluidbed::standard {

namespace cl = fluidbed::closures;

//! Lanes per block: one AVX2 register of doubles (wider generic vectors are lowered badly on AVX2;
//! measured by tests/closures/bench_closures.cpp).
inline constexpr int kWidth = 4;
using Block = cl::Block<kWidth>;

[[noreturn]] inline void fail(const std::string& message) { throw std::runtime_error(message); }

//! printf's "%.17g": every double reads back exactly. The kernel's formats (core/common/text.hpp) are
//! in a library a plugin cannot link (docs/plugins.md), and no kernel message uses this one.
inline std::string printf_17g(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

inline std::string join(std::initializer_list<const char*> items) {
  std::string s;
  for (const char* item : items) s += (s.empty() ? "" : ", ") + std::string(item);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Parameters. The host has already checked them against the schema and filled the defaults; the
// checks here repeat the essentials so that a direct ABI user (a bench, another host) gets the same
// clear messages.

//! Refuses keys outside `allowed`.
inline void check_keys(const nlohmann::json& params, std::initializer_list<const char*> allowed) {
  if (!params.is_object()) fail("params must be a JSON object, got " + params.dump());
  for (const auto& [key, value] : params.items()) {
    if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; }) == allowed.end())
      fail("params: unknown key '" + key + "'; valid: " + join(allowed));
  }
}

inline std::string string_param(const nlohmann::json& params, const char* key, const char* fallback,
                                std::initializer_list<const char*> choices) {
  if (!params.contains(key)) return fallback;
  const auto& v = params.at(key);
  if (!v.is_string()) fail(std::string("params/") + key + ": expected a string, got " + v.dump());
  const std::string s = v.get<std::string>();
  if (choices.size() == 0) return s;
  for (const char* c : choices)
    if (s == c) return s;
  fail(std::string("params/") + key + ": '" + s + "' is not a valid choice; valid: " + join(choices));
}

inline bool bool_param(const nlohmann::json& params, const char* key, bool fallback) {
  if (!params.contains(key)) return fallback;
  const auto& v = params.at(key);
  if (!v.is_boolean()) fail(std::string("params/") + key + ": expected true or false, got " + v.dump());
  return v.get<bool>();
}

inline double number_param(const nlohmann::json& params, const char* key, double fallback, double lo, double hi) {
  if (!params.contains(key)) return fallback;
  const auto& v = params.at(key);
  if (!v.is_number()) fail(std::string("params/") + key + ": expected a number, got " + v.dump());
  const double x = v.get<double>();
  if (!(x >= lo && x <= hi))
    fail(std::string("params/") + key + ": " + printf_17g(x) + " is outside [" + printf_17g(lo) + ", " +
         printf_17g(hi) + "]");
  return x;
}

inline cl::ReynoldsBasis reynolds_param(const nlohmann::json& params, const char* fallback) {
  return string_param(params, "reynolds", fallback, {"superficial", "interstitial"}) == "superficial"
             ? cl::ReynoldsBasis::superficial
             : cl::ReynoldsBasis::interstitial;
}

//! Sets `target` from `object[key]` when present; the value must be a number.
inline bool override_number(const nlohmann::json& object, const std::string& where, const char* key, double& target) {
  if (!object.contains(key)) return false;
  const auto& v = object.at(key);
  if (!v.is_number()) fail(where + "/" + key + ": expected a number, got " + v.dump());
  target = v.get<double>();
  if (!std::isfinite(target)) fail(where + "/" + key + ": must be finite");
  return true;
}

inline const nlohmann::json& coefficients_object(const nlohmann::json& params) {
  static const nlohmann::json empty = nlohmann::json::object();
  if (!params.contains("coefficients") || params.at("coefficients").is_null()) return empty;
  const auto& c = params.at("coefficients");
  if (!c.is_object()) fail("params/coefficients: expected an object, got " + c.dump());
  return c;
}

//! Table 2 overrides {"phi0": {a..g, a1..a5}, "phi90": {...}}; `multi` false allows a1..a5 only
//! (the isolated drag). Returns whether anything was overridden.
inline bool read_table2(const nlohmann::json& params, bool multi, cl::SanjeeviDragTable& table) {
  const nlohmann::json& c = coefficients_object(params);
  bool any = false;
  for (const auto& [side, values] : c.items()) {
    if (side != "phi0" && side != "phi90") fail("params/coefficients: unknown key '" + side + "'; valid: phi0, phi90");
    const std::string where = "params/coefficients/" + side;
    if (!values.is_object()) fail(where + ": expected an object, got " + values.dump());
    cl::SanjeeviCoefficients& k = side == "phi0" ? table.phi0 : table.phi90;
    for (const auto& [key, v] : values.items()) {
      static const char* const isolated_keys[] = {"a1", "a2", "a3", "a4", "a5"};
      static const char* const multi_keys[] = {"a", "b", "c", "d", "e", "f", "g"};
      const bool is_isolated =
          std::find(std::begin(isolated_keys), std::end(isolated_keys), key) != std::end(isolated_keys);
      const bool is_multi = std::find(std::begin(multi_keys), std::end(multi_keys), key) != std::end(multi_keys);
      if (!is_isolated && !(multi && is_multi))
        fail(where + ": unknown key '" + key + "'; valid: " +
             (multi ? std::string("a, b, c, d, e, f, g, a1, a2, a3, a4, a5") : std::string("a1, a2, a3, a4, a5")));
      (void)v;
    }
    double* const fields[] = {&k.a, &k.b, &k.c, &k.d, &k.e, &k.f, &k.g, &k.a1, &k.a2, &k.a3, &k.a4, &k.a5};
    const char* const names[] = {"a", "b", "c", "d", "e", "f", "g", "a1", "a2", "a3", "a4", "a5"};
    for (int i = 0; i < 12; ++i) any = override_number(values, where, names[i], *fields[i]) || any;
  }
  return any;
}

//! Table 3 overrides {"b1".."b10"} (lift, prefix "b") or {"c1".."c10"} (torque, prefix "c").
inline bool read_table3(const nlohmann::json& params, char prefix, cl::ZastawnyCoefficients& k) {
  const nlohmann::json& c = coefficients_object(params);
  bool any = false;
  for (const auto& [key, v] : c.items()) {
    bool known = false;
    for (int i = 1; i <= 10; ++i) known = known || key == std::string(1, prefix) + std::to_string(i);
    if (!known) fail("params/coefficients: unknown key '" + key + "'; valid: " + prefix + "1 .. " + prefix + "10");
    (void)v;
  }
  for (int i = 0; i < 10; ++i) {
    const std::string key = std::string(1, prefix) + std::to_string(i + 1);
    any = override_number(c, "params/coefficients", key.c_str(), k.c[i]) || any;
  }
  return any;
}

//! Table 4 overrides {"a".."e"}.
inline bool read_table4(const nlohmann::json& params, cl::SanjeeviTorqueCoefficients& k) {
  const nlohmann::json& c = coefficients_object(params);
  for (const auto& [key, v] : c.items()) {
    if (key != "a" && key != "b" && key != "c" && key != "d" && key != "e")
      fail("params/coefficients: unknown key '" + key + "'; valid: a, b, c, d, e");
    (void)v;
  }
  bool any = false;
  any = override_number(c, "params/coefficients", "a", k.a) || any;
  any = override_number(c, "params/coefficients", "b", k.b) || any;
  any = override_number(c, "params/coefficients", "c", k.c) || any;
  any = override_number(c, "params/coefficients", "d", k.d) || any;
  any = override_number(c, "params/coefficients", "e", k.e) || any;
  return any;
}

// ---------------------------------------------------------------------------------------------
// Shapes

inline std::string describe(const fluidbed_shape& s) {
  char buffer[128];
  if (s.kind == FLUIDBED_SHAPE_SPHERE)
    std::snprintf(buffer, sizeof buffer, "sphere d=%g m", s.diameter);
  else
    std::snprintf(buffer, sizeof buffer, "spherocylinder d=%g m L=%g m (L/D=%g)", s.diameter, s.length,
                  s.length / s.diameter);
  return buffer;
}

//! Checks the host's shape and converts it.
inline cl::ParticleShape particle_shape(const fluidbed_shape& s) {
  if (s.kind != FLUIDBED_SHAPE_SPHERE && s.kind != FLUIDBED_SHAPE_SPHEROCYLINDER)
    fail("shape: unknown kind " + std::to_string(s.kind) + "; valid: sphere (0), spherocylinder (1)");
  if (!(std::isfinite(s.diameter) && s.diameter > 0))
    fail("shape: diameter must be positive and finite, got " + printf_17g(s.diameter));
  if (s.kind == FLUIDBED_SHAPE_SPHERE) return cl::ParticleShape::make_sphere(s.diameter);
  if (!(std::isfinite(s.length) && s.length >= s.diameter))
    fail("shape: a spherocylinder's total length must be finite and at least its diameter, got L=" +
         printf_17g(s.length) + " m for d=" + printf_17g(s.diameter) + " m");
  return cl::ParticleShape::make_spherocylinder(s.diameter, s.length);
}

//! The AR-4 rule of docs/closures.md §9: the Sanjeevi and Table 3 fits refuse another shape unless the
//! case says allow_any_shape or overrides the coefficients.
inline cl::ParticleShape ar4_shape(const fluidbed_shape& s, bool allow_any_shape, bool coefficients_overridden) {
  const cl::ParticleShape shape = particle_shape(s);
  if (!shape.is_ar4() && !allow_any_shape && !coefficients_overridden)
    fail("this fit is for the AR-4 spherocylinder (L/D = 4, any size) only, got " + describe(s) +
         "; set \"allow_any_shape\": true or override \"coefficients\" to use it for another shape");
  return shape;
}

// ---------------------------------------------------------------------------------------------
// Batch evaluation

//! Which inputs a model reads.
struct InputUse {
  bool axis = false;
  bool fluid_fraction = false;
};

inline cl::FluidProperties fluid_of(const fluidbed_batch& b) {
  if (!(std::isfinite(b.fluid_density) && b.fluid_density > 0))
    fail("batch: fluid_density must be positive and finite, got " + printf_17g(b.fluid_density));
  if (!(std::isfinite(b.fluid_viscosity) && b.fluid_viscosity > 0))
    fail("batch: fluid_viscosity must be positive and finite, got " + printf_17g(b.fluid_viscosity));
  return {b.fluid_density, b.fluid_viscosity};
}

inline std::string vector_text(const double* v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.17g, %.17g, %.17g)", v[0], v[1], v[2]);
  return buffer;
}

[[noreturn]] __attribute__((noinline, cold)) inline void bad_particle(const fluidbed_batch& b, const InputUse& use,
                                                                      std::size_t i) {
  const double* w = sdk::at(b.slip, b.slip_stride, i);
  if (!(std::isfinite(w[0]) && std::isfinite(w[1]) && std::isfinite(w[2])))
    fail("particle " + std::to_string(i) + ": slip = " + vector_text(w) + " is not finite");
  if (use.axis) {
    const double* u = sdk::at(b.axis, b.axis_stride, i);
    if (!(std::isfinite(u[0]) && std::isfinite(u[1]) && std::isfinite(u[2])))
      fail("particle " + std::to_string(i) + ": axis = " + vector_text(u) + " is not finite");
    if (u[0] == 0 && u[1] == 0 && u[2] == 0)
      fail("particle " + std::to_string(i) + ": axis = " + vector_text(u) +
           " has zero length; the axis must be a unit vector");
  }
  if (use.fluid_fraction) {
    const double e = *sdk::at(b.fluid_fraction, b.fluid_fraction_stride, i);
    fail("particle " + std::to_string(i) + ": fluid_fraction = " + printf_17g(e) +
         (std::isfinite(e) ? " is outside (0, 1]" : " is not finite; it must lie in (0, 1]"));
  }
  fail("particle " + std::to_string(i) + ": invalid input");
}

//! Lane masks of a block: -1 where true.
using Mask = cl::MaskOf<Block>;
using M = cl::Ops<Block>;

inline bool all_lanes(const Mask& m) {
  bool all = true;
  for (int j = 0; j < kWidth; ++j) all = all && m[j] != 0;
  return all;
}

//! -1 where finite (x - x is 0 for finite x, NaN for inf and NaN).
inline Mask finite(const Block& x) { return (x - x) == 0.0; }

// The ParticleStore layout (vectors interleaved x,y,z: stride 3; scalars stride 1) is read and
// written with whole-register loads and shuffles: 4 particles' xyz are 12 consecutive doubles.
static_assert(kWidth == 4, "the interleaved fast path is written for blocks of 4");

//! (x0 y0 z0 x1)(y1 z1 x2 y2)(z2 x3 y3 z3) -> x, y, z.
inline cl::Vec3T<Block> deinterleave(const double* p) {
  Block a, b, c;
  std::memcpy(&a, p, sizeof a);
  std::memcpy(&b, p + 4, sizeof b);
  std::memcpy(&c, p + 8, sizeof c);
  const Block tx = __builtin_shufflevector(a, b, 0, 3, 6, 6), ty = __builtin_shufflevector(a, b, 1, 4, 7, 7),
              tz = __builtin_shufflevector(a, b, 2, 5, 5, 5);
  return {__builtin_shufflevector(tx, c, 0, 1, 2, 5), __builtin_shufflevector(ty, c, 0, 1, 2, 6),
          __builtin_shufflevector(tz, c, 0, 1, 4, 7)};
}

//! x, y, z -> (x0 y0 z0 x1)(y1 z1 x2 y2)(z2 x3 y3 z3).
inline void interleave(const cl::Vec3T<Block>& v, double* p) {
  const Block t1 = __builtin_shufflevector(v.x, v.y, 0, 4, 1, 5), t2 = __builtin_shufflevector(v.y, v.z, 1, 5, 2, 6),
              t3 = __builtin_shufflevector(v.z, v.x, 2, 7, 3, 7);
  const Block a = __builtin_shufflevector(t1, v.z, 0, 1, 4, 2), b = __builtin_shufflevector(t2, v.x, 0, 1, 6, 2),
              c = __builtin_shufflevector(t3, v.y, 0, 1, 7, 2);
  std::memcpy(p, &a, sizeof a);
  std::memcpy(p + 4, &b, sizeof b);
  std::memcpy(p + 8, &c, sizeof c);
}

//! The general strides.
inline void gather_block(const fluidbed_batch& b, const InputUse& use, std::size_t start, int lanes,
                         cl::ParticleState<Block>& s) {
  double v[7][kWidth];
  for (int j = 0; j < kWidth; ++j) {
    const std::size_t i = start + static_cast<std::size_t>(std::min(j, lanes - 1));
    const double* w = sdk::at(b.slip, b.slip_stride, i);
    v[0][j] = w[0], v[1][j] = w[1], v[2][j] = w[2];
    if (use.axis) {
      const double* u = sdk::at(b.axis, b.axis_stride, i);
      v[3][j] = u[0], v[4][j] = u[1], v[5][j] = u[2];
    } else {
      v[3][j] = 1.0, v[4][j] = v[5][j] = 0.0;
    }
    v[6][j] = use.fluid_fraction ? *sdk::at(b.fluid_fraction, b.fluid_fraction_stride, i) : 1.0;
  }
  Block* fields[7] = {&s.slip.x, &s.slip.y, &s.slip.z, &s.axis.x, &s.axis.y, &s.axis.z, &s.fluid_fraction};
  for (int c = 0; c < 7; ++c) std::memcpy(fields[c], v[c], sizeof(Block));
}

//! Finite inputs, a non-zero axis and eps_f in (0, 1], by vector compares.
inline void check_block(const fluidbed_batch& b, const InputUse& use, std::size_t start, int lanes,
                        const cl::ParticleState<Block>& s) {
  Mask ok = finite(s.slip.x) && finite(s.slip.y) && finite(s.slip.z) && finite(s.axis.x) && finite(s.axis.y) &&
            finite(s.axis.z) && (s.fluid_fraction > 0.0) && (s.fluid_fraction <= 1.0);
  ok = ok && ((s.axis.x != 0.0) || (s.axis.y != 0.0) || (s.axis.z != 0.0));
  if (!all_lanes(ok)) {
    for (int j = 0; j < lanes; ++j)
      if (!ok[j]) bad_particle(b, use, start + j);
  }
}

//! Gathers particles start .. start + lanes - 1 into a block (the unused lanes repeat the last
//! particle) and checks them with vector compares; a bad block is searched particle by particle for
//! the message.
inline void load_block(const fluidbed_batch& b, const InputUse& use, std::size_t start, int lanes,
                       cl::ParticleState<Block>& s) {
  const bool interleaved = lanes == kWidth && b.slip_stride == 3 && (!use.axis || b.axis_stride == 3) &&
                           (!use.fluid_fraction || b.fluid_fraction_stride == 1);
  if (interleaved) {
    s.slip = deinterleave(b.slip + 3 * start);
    s.axis =
        use.axis ? deinterleave(b.axis + 3 * start) : cl::Vec3T<Block>{M::splat(1.0), M::splat(0.0), M::splat(0.0)};
    if (use.fluid_fraction)
      std::memcpy(&s.fluid_fraction, b.fluid_fraction + start, sizeof(Block));
    else
      s.fluid_fraction = M::splat(1.0);
  } else {
    gather_block(b, use, start, lanes, s);
  }
  check_block(b, use, start, lanes, s);
}

inline void check_batch(const fluidbed_batch& b, const fluidbed_result& r, const InputUse& use,
                        const char* output_name) {
  if (b.count == 0) return;
  if (!b.slip) fail("batch: slip is NULL");
  if (use.axis && !b.axis) fail("batch: axis is NULL, but this model needs the particle axis (FLUIDBED_NEEDS_AXIS)");
  if (use.fluid_fraction && !b.fluid_fraction)
    fail("batch: fluid_fraction is NULL, but this model needs it (FLUIDBED_NEEDS_FLUID_FRACTION)");
  if (!r.value) fail(std::string("result: value (") + output_name + ") is NULL");
}

[[noreturn]] __attribute__((noinline, cold)) inline void bad_output(const fluidbed_batch& b, std::size_t i,
                                                                    const char* what, double value) {
  fail("particle " + std::to_string(i) + ": " + what + " = " + printf_17g(value) +
       " is not finite (the inputs overflow the formula)" +
       (b.slip ? ": slip = " + vector_text(sdk::at(b.slip, b.slip_stride, i)) : std::string()));
}

//! Adds the outside-validity lanes of a block (only the used ones).
inline void count_outside(const Mask& outside, int lanes, fluidbed_result& r) {
  for (int j = 0; j < lanes; ++j) r.outside_validity += outside[j] != 0;
}

//! Runs `kernel` over the batch in blocks. Drag: writes beta (and Re when asked).
template <class Kernel>
__attribute__((flatten)) void evaluate_drag(const Kernel& kernel, const InputUse& use, const fluidbed_batch& b,
                                            fluidbed_result& r) {
  if (b.count == 0) return;
  check_batch(b, r, use, "beta");
  const cl::FluidProperties fluid = fluid_of(b);
  cl::ParticleState<Block> s{};
  for (std::size_t start = 0; start < b.count; start += kWidth) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kWidth, b.count - start));
    load_block(b, use, start, lanes, s);
    const cl::DragOutput<Block> out = kernel.evaluate(fluid, s);
    if (!all_lanes(finite(out.beta)))
      for (int j = 0; j < lanes; ++j)
        if (!std::isfinite(out.beta[j])) bad_output(b, start + j, "beta", out.beta[j]);
    if (lanes == kWidth && r.value_stride == 1)
      std::memcpy(r.value + start, &out.beta, sizeof(Block));
    else
      for (int j = 0; j < lanes; ++j) *sdk::at(r.value, r.value_stride, start + j) = out.beta[j];
    if (r.reynolds)
      for (int j = 0; j < lanes; ++j) *sdk::at(r.reynolds, r.reynolds_stride, start + j) = out.reynolds[j];
    count_outside(out.outside_validity, lanes, r);
  }
}

//! Lift and torque: writes the 3-vector.
template <class Kernel>
__attribute__((flatten)) void evaluate_vector(const Kernel& kernel, const InputUse& use, const char* name,
                                              const fluidbed_batch& b, fluidbed_result& r) {
  if (b.count == 0) return;
  check_batch(b, r, use, name);
  const cl::FluidProperties fluid = fluid_of(b);
  cl::ParticleState<Block> s{};
  for (std::size_t start = 0; start < b.count; start += kWidth) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kWidth, b.count - start));
    load_block(b, use, start, lanes, s);
    const cl::VectorOutput<Block> out = kernel.evaluate(fluid, s);
    if (!all_lanes(finite(out.value.x) && finite(out.value.y) && finite(out.value.z)))
      for (int j = 0; j < lanes; ++j)
        for (double c : {out.value.x[j], out.value.y[j], out.value.z[j]})
          if (!std::isfinite(c)) bad_output(b, start + j, name, c);
    if (lanes == kWidth && r.value_stride == 3) {
      interleave(out.value, r.value + 3 * start);
    } else {
      for (int j = 0; j < lanes; ++j) {
        double* v = sdk::at(r.value, r.value_stride, start + j);
        v[0] = out.value.x[j], v[1] = out.value.y[j], v[2] = out.value.z[j];
      }
    }
    if (r.reynolds)
      for (int j = 0; j < lanes; ++j) *sdk::at(r.reynolds, r.reynolds_stride, start + j) = out.reynolds[j];
    count_outside(out.outside_validity, lanes, r);
  }
}

//! Voidage: inputs Re and eps_f, output the factor.
template <class Kernel>
__attribute__((flatten)) void evaluate_voidage(const Kernel& kernel, const fluidbed_batch& b, fluidbed_result& r) {
  if (b.count == 0) return;
  if (!b.reynolds)
    fail("batch: reynolds is NULL, but a voidage model needs the drag model's Re (FLUIDBED_NEEDS_REYNOLDS)");
  if (!b.fluid_fraction)
    fail("batch: fluid_fraction is NULL, but a voidage model needs it (FLUIDBED_NEEDS_FLUID_FRACTION)");
  if (!r.value) fail("result: value (factor) is NULL");
  for (std::size_t start = 0; start < b.count; start += kWidth) {
    const int lanes = static_cast<int>(std::min<std::size_t>(kWidth, b.count - start));
    Block re, eps;
    if (lanes == kWidth && b.reynolds_stride == 1 && b.fluid_fraction_stride == 1) {
      std::memcpy(&re, b.reynolds + start, sizeof re);
      std::memcpy(&eps, b.fluid_fraction + start, sizeof eps);
    } else {
      double v[2][kWidth];
      for (int j = 0; j < kWidth; ++j) {
        const std::size_t i = start + static_cast<std::size_t>(std::min(j, lanes - 1));
        v[0][j] = *sdk::at(b.reynolds, b.reynolds_stride, i);
        v[1][j] = *sdk::at(b.fluid_fraction, b.fluid_fraction_stride, i);
      }
      std::memcpy(&re, v[0], sizeof re);
      std::memcpy(&eps, v[1], sizeof eps);
    }
    if (!all_lanes(finite(re) && (re >= 0.0) && (eps > 0.0) && (eps <= 1.0))) {
      for (int j = 0; j < lanes; ++j) {
        const std::size_t i = start + j;
        if (!(std::isfinite(re[j]) && re[j] >= 0))
          fail("particle " + std::to_string(i) + ": reynolds = " + printf_17g(re[j]) + " must be finite and >= 0");
        if (!(eps[j] > 0.0 && eps[j] <= 1.0))
          fail("particle " + std::to_string(i) + ": fluid_fraction = " + printf_17g(eps[j]) +
               (std::isfinite(eps[j]) ? " is outside (0, 1]" : " is not finite; it must lie in (0, 1]"));
      }
    }
    const cl::FactorOutput<Block> out = kernel.evaluate(re, eps);
    if (!all_lanes(finite(out.factor)))
      for (int j = 0; j < lanes; ++j)
        if (!std::isfinite(out.factor[j])) bad_output(b, start + j, "factor", out.factor[j]);
    if (lanes == kWidth && r.value_stride == 1)
      std::memcpy(r.value + start, &out.factor, sizeof(Block));
    else
      for (int j = 0; j < lanes; ++j) *sdk::at(r.value, r.value_stride, start + j) = out.factor[j];
    count_outside(out.outside_validity, lanes, r);
  }
}

// ---------------------------------------------------------------------------------------------
// Parameter schema entries shared by several models (static storage, as the ABI requires).

inline constexpr fluidbed_param_desc reynolds_desc(const char* default_json) {
  return {"reynolds",
          "string",
          default_json,
          "",
          -HUGE_VAL,
          HUGE_VAL,
          "superficial|interstitial",
          "Reynolds-number basis: Re = rho_f d_v s |w| / mu_f with s = eps_f (superficial) or 1 (interstitial); "
          "docs/closures.md §9"};
}

inline constexpr fluidbed_param_desc allow_any_shape_desc() {
  return {
      "allow_any_shape", "boolean",
      "false",           "",
      -HUGE_VAL,         HUGE_VAL,
      nullptr,           "let this AR-4 fit run on another shape (its particles are then counted as outside validity)"};
}

inline constexpr fluidbed_param_desc voidage_desc() {
  return {"voidage",
          "string",
          "\"di_felice\"",
          "",
          -HUGE_VAL,
          HUGE_VAL,
          nullptr,
          "voidage model whose factor the host multiplies beta by: di_felice (eps_f^(2-chi)), none (1), or any "
          "registered voidage model; docs/closures.md §2, §9"};
}

}  // namespace fluidbed::standard
