// libfluidbed_py.so: the C-ABI shim under the Python package `fluidbed` (python/fluidbed/, read with
// ctypes; docs/python.md). It links the kernel's registry module, so the Python side loads the
// plugins, checks parameters and composes drag with voidage exactly as `fluidbed closure eval`
// does (through ModelRegistry and DragModel), on whole arrays of states in one batch.
//
// Every function catches everything: it returns 0 on success, 2 for bad input (InputError: model,
// parameter, shape, state) and 1 for a failure while evaluating (RunError), and leaves the kernel's
// message in fluidbed_py_last_error(). Strings returned stay valid until the next call on the same
// thread.
#include <dlfcn.h>

#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/build_info.hpp"
#include "common/errors.hpp"
#include "common/text.hpp"
#include "common/vec3.hpp"
#include "registry/drag_model.hpp"
#include "registry/registry.hpp"

#define FLUIDBED_PY_EXPORT extern "C" __attribute__((visibility("default")))

#ifndef FLUIDBED_PY_PLUGIN_REL
#define FLUIDBED_PY_PLUGIN_REL "../../../fluidbed/plugins"
#endif

namespace fs = std::filesystem;
using namespace fluidbed;

namespace {

thread_local std::string last_error;
thread_local std::string last_text;

//! This library's own file (dladdr of one of its functions).
fs::path self_library() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&self_library), &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  fs::path p = fs::canonical(info.dli_fname, ec);
  return ec ? fs::path(info.dli_fname) : p;
}

bool is_inside(const fs::path& file, const fs::path& folder) {
  std::error_code ec;
  const fs::path f = fs::weakly_canonical(file, ec);
  const fs::path d = fs::weakly_canonical(folder, ec);
  if (ec || d.empty()) return false;
  const auto rel = f.lexically_relative(d);
  return !rel.empty() && *rel.begin() != "..";
}

//! The fluidbed command's search path (docs/plugins.md), with this library in place of the
//! executable: FLUIDBED_PLUGIN_PATH, then the build tree's plugin folder when this library lives in
//! the build tree, else the installed plugin folder relative to this library.
std::vector<fs::path> search_path() {
  std::vector<fs::path> out;
  if (const char* env = std::getenv("FLUIDBED_PLUGIN_PATH"))
    for (const auto& entry : split(env, ':'))
      if (!entry.empty()) out.emplace_back(entry);
  if (const char* only = std::getenv("FLUIDBED_PLUGIN_PATH_ONLY"); only && std::string(only) == "1") return out;
  const fs::path self = self_library();
  const fs::path build_plugins = build_info::build_plugin_dir;
  std::error_code ec;
  if (!self.empty() && is_inside(self, build_plugins.parent_path())) {
    if (fs::is_directory(build_plugins, ec)) out.push_back(build_plugins);
    return out;
  }
  const fs::path installed = self.empty() ? fs::path(build_info::install_plugin_dir)
                                          : (self.parent_path() / FLUIDBED_PY_PLUGIN_REL).lexically_normal();
  if (fs::is_directory(installed, ec)) out.push_back(installed);
  return out;
}

//! The registry of this process, loaded once; every load failure is reported on every call (as the
//! command does: nothing runs with a half-loaded set of models).
const ModelRegistry& registry() {
  static ModelRegistry r;
  static std::vector<std::string> failures;
  static std::once_flag once;
  std::call_once(once, [] {
    const auto path = search_path();
    failures = r.load_all(path);
    if (r.models().empty() && failures.empty()) {
      std::vector<std::string> where;
      for (const auto& p : path) where.push_back(p.string());
      failures.push_back("no closure plugins found (searched: " +
                         (where.empty() ? std::string("nothing") : join(where)) + "); set FLUIDBED_PLUGIN_PATH");
    }
  });
  if (!failures.empty()) throw InputError(failures);
  return r;
}

template <class F>
int guarded(F&& f) {
  try {
    f();
    last_error.clear();
    return 0;
  } catch (const InputError& e) {
    last_error = e.what();
    return 2;
  } catch (const std::exception& e) {
    last_error = e.what();
    return 1;
  } catch (...) {
    last_error = "unknown error";
    return 1;
  }
}

std::string number_text(double v) { return printf_g(v); }

std::string state(const std::string& where, const char* name, std::size_t i) {
  return where + " " + name + "[" + std::to_string(i) + "]";
}

}  // namespace

//! The message of the last failed call on this thread ("" after a success).
FLUIDBED_PY_EXPORT const char* fluidbed_py_last_error(void) { return last_error.c_str(); }

//! The kernel's version ("0.1.0").
FLUIDBED_PY_EXPORT const char* fluidbed_py_version(void) { return build_info::version; }

//! Every registered model as JSON text: the array `fluidbed models --json` prints. NULL on failure.
FLUIDBED_PY_EXPORT const char* fluidbed_py_models(void) {
  const int status = guarded([] {
    const ModelRegistry& r = registry();
    nlohmann::json out = nlohmann::json::array();
    for (const ModelInfo* m : r.models()) out.push_back(r.describe(*m));
    last_text = out.dump();
  });
  return status == 0 ? last_text.c_str() : nullptr;
}

//! The plugin files loaded, as a JSON array of strings. NULL on failure.
FLUIDBED_PY_EXPORT const char* fluidbed_py_libraries(void) {
  const int status = guarded([] { last_text = nlohmann::json(registry().libraries()).dump(); });
  return status == 0 ? last_text.c_str() : nullptr;
}

//! Evaluates one closure on `count` states as `fluidbed closure eval` does on one.
//!   family, model: "drag" | "lift" | "torque" | "voidage", the registry name
//!   params_json:   the "params" object as JSON text (NULL or "" for none); checked against the schema
//!   where:         the prefix of error messages (e.g. "fluidbed.evaluate")
//!   shape_kind, diameter, length: FLUIDBED_SHAPE_SPHERE (length ignored) or _SPHEROCYLINDER [m]
//!   slip:          3 * count [m/s]; axis: 3 * count, or NULL (spheres only: (0, 0, 1), angle 0);
//!   fluid_fraction: count; reynolds: count, voidage only (NULL: computed as the command does)
//! Outputs (count each, value 3 * count for lift and torque): value = beta | factor | F_L | T,
//! re, angle_deg. *info_json (on success): {"params": resolved params, "voidage": name or null}.
FLUIDBED_PY_EXPORT int fluidbed_py_evaluate(const char* family_name, const char* model, const char* params_json,
                                            const char* where_text, int shape_kind, double diameter, double length,
                                            double rho, double mu, size_t count, const double* slip,
                                            const double* axis_in, const double* fluid_fraction,
                                            const double* reynolds_in, double* value, double* re_out, double* angle_out,
                                            const char** info_json) {
  return guarded([&] {
    const std::string where = where_text ? where_text : "fluidbed.evaluate";
    const std::string fam_text = family_name ? family_name : "";
    const auto family_opt = family_from_string(fam_text);
    if (!family_opt) {
      const std::string guess = closest_match(fam_text, family_names());
      throw InputError(where + " family: unknown family '" + fam_text + "'" +
                       (guess.empty() ? "" : " (did you mean '" + guess + "'?)") + "; valid: " + join(family_names()));
    }
    const Family family = *family_opt;
    const std::string name = model ? model : "";

    fluidbed_shape shape{};
    if (shape_kind == FLUIDBED_SHAPE_SPHERE) {
      if (!(diameter > 0) || !std::isfinite(diameter))
        throw InputError(where + " shape: the diameter must be > 0 m, got " + number_text(diameter));
      shape = {FLUIDBED_SHAPE_SPHERE, diameter, diameter};
    } else if (shape_kind == FLUIDBED_SHAPE_SPHEROCYLINDER) {
      if (!(diameter > 0) || !std::isfinite(diameter))
        throw InputError(where + " shape: the diameter must be > 0 m, got " + number_text(diameter));
      if (!(length > diameter) || !std::isfinite(length))
        throw InputError(where + " shape: the total length L must exceed the diameter D (" + number_text(diameter) +
                         " m), got " + number_text(length) + "; for L = D use a sphere");
      shape = {FLUIDBED_SHAPE_SPHEROCYLINDER, diameter, length};
    } else {
      throw InputError(where + " shape: unknown shape kind " + std::to_string(shape_kind) +
                       "; valid: sphere, spherocylinder");
    }
    if (!(rho > 0) || !std::isfinite(rho))
      throw InputError(where + " rho_f: must be a finite number > 0 kg/m^3, got " + number_text(rho));
    if (!(mu > 0) || !std::isfinite(mu))
      throw InputError(where + " mu_f: must be a finite number > 0 Pa s, got " + number_text(mu));
    if (reynolds_in && family != Family::voidage)
      throw InputError(where + " reynolds: only for family voidage (other families compute Re themselves)");
    if (!axis_in && shape.kind == FLUIDBED_SHAPE_SPHEROCYLINDER)
      throw InputError(where + " axis: required for a spherocylinder");

    // The states, checked as the command checks its one state.
    std::vector<double> axis(3 * count);
    for (std::size_t i = 0; i < count; ++i) {
      const double* w = slip + 3 * i;
      if (!std::isfinite(w[0]) || !std::isfinite(w[1]) || !std::isfinite(w[2]))
        throw InputError(state(where, "slip", i) + ": must be finite");
      Vec3 u{0, 0, 1};
      if (axis_in) {
        u = Vec3{axis_in[3 * i], axis_in[3 * i + 1], axis_in[3 * i + 2]};
        const double n = norm(u);
        if (!std::isfinite(u.x) || !std::isfinite(u.y) || !std::isfinite(u.z) || !(n > 0))
          throw InputError(state(where, "axis", i) + ": must be a finite non-zero vector");
        if (std::fabs(n - 1.0) > 1e-12) u /= n;  // as closure eval: a unit axis to round-off is passed as given
      }
      axis[3 * i] = u.x;
      axis[3 * i + 1] = u.y;
      axis[3 * i + 2] = u.z;
      const double eps = fluid_fraction[i];
      if (!(eps > 0 && eps <= 1))
        throw InputError(state(where, "fluid_fraction", i) + ": must be in (0, 1], got " + number_text(eps));
      if (reynolds_in && (!(reynolds_in[i] >= 0) || !std::isfinite(reynolds_in[i])))
        throw InputError(state(where, "reynolds", i) + ": must be >= 0, got " + number_text(reynolds_in[i]));
    }

    nlohmann::json given = nlohmann::json::object();
    if (params_json && *params_json) {
      given = nlohmann::json::parse(params_json, nullptr, false);
      if (given.is_discarded() || !given.is_object())
        throw InputError(where + " params: expected a dict of parameters");
    }

    const ModelRegistry& r = registry();
    const ModelInfo& info = r.require(family, name, where + " model");
    ErrorList errors;
    const nlohmann::json params = r.resolve_params(
        info, given, [&](const std::string& key) { return where + " params['" + key + "']"; }, errors);
    errors.throw_if_any();

    const double dv = volume_equivalent_diameter(shape);
    const bool with_angle = axis_in || shape.kind == FLUIDBED_SHAPE_SPHEROCYLINDER;
    for (std::size_t i = 0; i < count; ++i)
      angle_out[i] = with_angle ? incidence_angle_deg(&axis[3 * i], slip + 3 * i) : 0.0;
    fluidbed_batch batch{count, rho, mu, slip, 3, axis.data(), 3, fluid_fraction, 1, nullptr, 0};
    const char* what = "";
    int width = 1;
    nlohmann::json out_info{{"params", params}, {"voidage", nullptr}};
    const ModelInstance* checked = nullptr;
    std::unique_ptr<ModelInstance> instance;
    std::optional<DragModel> drag;

    if (family == Family::drag) {
      drag.emplace(r, name, params, shape, where);
      for (std::size_t i = 0; i < count; ++i) re_out[i] = std::numeric_limits<double>::quiet_NaN();
      if (count > 0) drag->evaluate(batch, value, 1, re_out, 1);
      out_info["params"] = drag->params();
      if (drag->voidage()) out_info["voidage"] = drag->voidage()->info().name;
      checked = &drag->drag();
      what = "beta";
    } else {
      instance = r.create(info, params, shape, where);
      checked = instance.get();
      // Re as the model defines it: its "reynolds" basis when it has one (superficial: eps_f |w|).
      const bool superficial = !params.contains("reynolds") || params["reynolds"] == "superficial";
      for (std::size_t i = 0; i < count; ++i) {
        const double speed = norm(Vec3{slip[3 * i], slip[3 * i + 1], slip[3 * i + 2]});
        re_out[i] = rho * dv * (superficial ? fluid_fraction[i] : 1.0) * speed / mu;
      }
      if (family == Family::voidage) {
        if (reynolds_in)
          for (std::size_t i = 0; i < count; ++i) re_out[i] = reynolds_in[i];
        batch.reynolds = re_out;
        batch.reynolds_stride = 1;
        fluidbed_result res{value, 1, nullptr, 0, 0};
        if (count > 0) instance->evaluate(batch, res);
        what = "factor";
      } else {
        // A plugin may report the Re it used; where it does not, the computed one stays.
        std::vector<double> plugin_re(count, std::numeric_limits<double>::quiet_NaN());
        fluidbed_result res{value, 3, plugin_re.data(), 1, 0};
        if (count > 0) instance->evaluate(batch, res);
        for (std::size_t i = 0; i < count; ++i)
          if (std::isfinite(plugin_re[i])) re_out[i] = plugin_re[i];
        width = 3;
        what = family == Family::lift ? "force" : "torque";
      }
    }
    for (std::size_t i = 0; i < count; ++i)
      for (int k = 0; k < width; ++k)
        if (!std::isfinite(value[width * i + k]))
          throw RunError(checked->info().label() + " (" + checked->info().origin + ") returned a non-finite " + what +
                         " at state " + std::to_string(i));
    last_text = out_info.dump();
    if (info_json) *info_json = last_text.c_str();
  });
}
