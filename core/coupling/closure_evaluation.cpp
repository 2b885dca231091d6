#include "coupling/closure_evaluation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "common/errors.hpp"

namespace fluidbed::coupling {
namespace {

std::string vec_text(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", v.x, v.y, v.z);
  return buf;
}

// A plugin names the bad particle by its index in the batch ("particle 5"): add its id and place.
std::string name_particle(const std::string& message, const ParticleStore& store, std::size_t begin,
                          std::size_t count) {
  if (message.rfind("closures: ", 0) == 0) return message;  // ours, already names the particle
  const std::string key = "particle ";
  for (std::size_t at = message.find(key); at != std::string::npos; at = message.find(key, at + 1)) {
    std::size_t end = at + key.size(), k = 0;
    bool digits = false;
    while (end < message.size() && message[end] >= '0' && message[end] <= '9') {
      k = 10 * k + static_cast<std::size_t>(message[end++] - '0');
      digits = true;
    }
    if (digits && k < count)
      return "closures: " + message + " (batch particle " + std::to_string(k) + " is particle id " +
             std::to_string(store.id[begin + k]) + " at " + vec_text(store.position[begin + k]) + ")";
  }
  return "closures: " + message;
}

// A fixed axis for spheres, read with stride 0 by models that declare the axis need.
constexpr double sphere_axis[3] = {0.0, 0.0, 1.0};

}  // namespace

fluidbed_shape to_abi_shape(const Shape& shape) noexcept {
  fluidbed_shape s{};
  s.kind = shape.is_rod() ? FLUIDBED_SHAPE_SPHEROCYLINDER : FLUIDBED_SHAPE_SPHERE;
  s.diameter = shape.diameter;
  s.length = shape.length;
  return s;
}

ClosureEvaluation::ClosureEvaluation(Hydrodynamics models, const Shape& shape, double fluid_density,
                                     double fluid_viscosity)
    : models_(std::move(models)), shape_(shape), rho_f_(fluid_density), mu_f_(fluid_viscosity) {
  const std::uint32_t needs = models_.needs();
  needs_fluid_fraction_ = (needs & FLUIDBED_NEEDS_FLUID_FRACTION) != 0;
  needs_axis_ = (needs & FLUIDBED_NEEDS_AXIS) != 0;
}

void ClosureEvaluation::evaluate(const ParticleStore& store, std::span<const Vec3> fluid_velocity,
                                 std::span<const double> fluid_fraction, std::span<double> beta, std::span<Vec3> lift,
                                 std::span<Vec3> torque) const {
  const std::size_t n = store.size();
  if (fluid_velocity.size() != n || (needs_fluid_fraction_ && fluid_fraction.size() != n) ||
      (has_drag() && beta.size() != n) || (has_lift() && lift.size() != n) || (has_torque() && torque.size() != n))
    throw RunError("closures: input or output arrays do not match the particle count " + std::to_string(n));
  if (n == 0 || models_.empty()) return;

  const double* axis = nullptr;
  std::size_t axis_stride = 0;
  if (needs_axis_) {
    if (store.shape.is_rod()) {
      axis = &store.axis[0].x;
      axis_stride = 3;
    } else {
      axis = sphere_axis;  // stride 0: the same axis for every particle
    }
  }
  const double* eps = needs_fluid_fraction_ ? fluid_fraction.data() : nullptr;

  const std::size_t chunks = (n + chunk_size - 1) / chunk_size;
  // The first failure by chunk index (not by thread timing), so the message is reproducible.
  std::size_t failed_chunk = std::numeric_limits<std::size_t>::max();
  std::string failure;

  using Clock = std::chrono::steady_clock;
  auto lap = [](Clock::time_point& t, double& into) {  // into += the time since t; t = now
    const auto now = Clock::now();
    into += std::chrono::duration<double>(now - t).count();
    t = now;
  };

#pragma omp parallel
  {
    std::vector<double> slip(3 * chunk_size);
    FamilyTimes local;
#pragma omp for schedule(static)
    for (std::ptrdiff_t c = 0; c < static_cast<std::ptrdiff_t>(chunks); ++c) {
      const std::size_t begin = static_cast<std::size_t>(c) * chunk_size;
      const std::size_t count = std::min(chunk_size, n - begin);
      auto t = Clock::now();
      try {
        for (std::size_t k = 0; k < count; ++k) {
          const Vec3 w = fluid_velocity[begin + k] - store.velocity[begin + k];
          slip[3 * k] = w.x;
          slip[3 * k + 1] = w.y;
          slip[3 * k + 2] = w.z;
        }
        lap(t, local.slip);
        fluidbed_batch b{};
        b.count = count;
        b.fluid_density = rho_f_;
        b.fluid_viscosity = mu_f_;
        b.slip = slip.data();
        b.slip_stride = 3;
        b.axis = axis ? axis + begin * axis_stride : nullptr;
        b.axis_stride = axis_stride;
        b.fluid_fraction = eps ? eps + begin : nullptr;
        b.fluid_fraction_stride = 1;

        auto bad = [&](const std::string& family, std::size_t k, const std::string& value) {
          const std::size_t p = begin + k;
          std::string text = "closures: " + family + " gave " + value + " for particle id " +
                             std::to_string(store.id[p]) + " at " + vec_text(store.position[p]) + " (slip " +
                             vec_text({slip[3 * k], slip[3 * k + 1], slip[3 * k + 2]}) + " m/s";
          if (eps) text += ", fluid fraction " + std::to_string(eps[p]);
          throw RunError(text + ")");
        };
        if (models_.drag) {
          double* out = beta.data() + begin;
          models_.drag->evaluate(b, out, 1);
          for (std::size_t k = 0; k < count; ++k)
            if (!(out[k] >= 0.0) || !std::isfinite(out[k]))
              bad("drag model '" + models_.drag->describe() + "'", k, "beta = " + std::to_string(out[k]) + " kg/s");
          lap(t, local.drag);
        }
        if (models_.lift) {
          fluidbed_result r{&lift[begin].x, 3, nullptr, 0, 0};
          models_.lift->evaluate(b, r);
          for (std::size_t k = 0; k < count; ++k)
            if (!isfinite(lift[begin + k]))
              bad("lift model '" + models_.lift->info().name + "'", k, "F_L = " + vec_text(lift[begin + k]) + " N");
          lap(t, local.lift);
        }
        if (models_.torque) {
          fluidbed_result r{&torque[begin].x, 3, nullptr, 0, 0};
          models_.torque->evaluate(b, r);
          for (std::size_t k = 0; k < count; ++k)
            if (!isfinite(torque[begin + k]))
              bad("torque model '" + models_.torque->info().name + "'", k,
                  "T = " + vec_text(torque[begin + k]) + " N m");
          lap(t, local.torque);
        }
      } catch (const std::exception& e) {
        const std::string text = name_particle(e.what(), store, begin, count);
#pragma omp critical(fluidbed_closure_failure)
        if (static_cast<std::size_t>(c) < failed_chunk) {
          failed_chunk = static_cast<std::size_t>(c);
          failure = text;
        }
      }
    }
    const double share = 1.0 / omp_get_num_threads();  // thread time -> about the wall time
#pragma omp critical(fluidbed_closure_times)
    {
      times_.slip += share * local.slip;
      times_.drag += share * local.drag;
      times_.lift += share * local.lift;
      times_.torque += share * local.torque;
    }
  }
  if (failed_chunk != std::numeric_limits<std::size_t>::max()) throw RunError(failure);
}

std::vector<ClosureEvaluation::ModelCount> ClosureEvaluation::counts() const {
  std::vector<ModelCount> out;
  auto add = [&](const char* family, const ModelInstance& m) {
    out.push_back({family, m.info().name, m.evaluated(), m.outside_validity()});
  };
  if (models_.drag) {
    add("drag", models_.drag->drag());
    if (const ModelInstance* v = models_.drag->voidage()) add("voidage", *v);
  }
  if (models_.lift) add("lift", *models_.lift);
  if (models_.torque) add("torque", *models_.torque);
  return out;
}

std::string ClosureEvaluation::describe() const {
  if (models_.empty()) return "no closure models";
  std::string inputs = "slip";
  if (needs_axis_) inputs += shape_.is_rod() ? ", axis" : ", a constant axis (sphere)";
  if (needs_fluid_fraction_) inputs += ", fluid fraction";
  std::string text;
  auto add = [&](const std::string& part) { text += (text.empty() ? "" : "; ") + part; };
  if (models_.drag) add("drag " + models_.drag->describe());
  if (models_.lift) add("lift " + models_.lift->info().name);
  if (models_.torque) add("torque " + models_.torque->info().name);
  return text + " (inputs: " + inputs + "; " + std::to_string(chunk_size) + " particles per batch)";
}

}  // namespace fluidbed::coupling
