// SPDX-License-Identifier: MIT
//
// Header-only C++ helper for writing fluidbed plugins. It turns an ordinary C++ model class into
// the C thunks of plugin_abi.h, catches every exception at the boundary and reports it through
// the status code and message buffer, and performs the ABI handshake. Plugins never link the
// kernel or spdlog: they log through the host callback (sdk::log).
//
// A model class provides
//     Model(const nlohmann::json& params, const fluidbed_shape& shape);   // may throw
//     void evaluate(const fluidbed_batch& batch, fluidbed_result& result) const;  // may throw
// and the plugin exports its models with
//     static const fluidbed_model_desc kMyDrag = fluidbed::sdk::describe<MyDrag>({...});
//     FLUIDBED_PLUGIN_MODELS(&kMyDrag, &kOther)
#pragma once

#include <fluidbed/closures/geometry.hpp>
#include <fluidbed/plugin_abi.h>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdio>
#include <cstring>
#include <exception>
#include <initializer_list>
#include <string>

namespace fluidbed::sdk {

//! Copies `text` into the error buffer, truncated and NUL-terminated.
inline void set_error(fluidbed_error* error, const char* text) noexcept {
  if (!error) return;
  std::snprintf(error->message, sizeof(error->message), "%s", text ? text : "unknown error");
}

//! Runs `body`, converting any exception into FLUIDBED_ERROR plus a message.
template <class Body>
int guarded(fluidbed_error* error, Body&& body) noexcept {
  try {
    body();
    return FLUIDBED_OK;
  } catch (const std::exception& e) {
    set_error(error, e.what());
  } catch (...) {
    set_error(error, "unknown exception (not derived from std::exception)");
  }
  return FLUIDBED_ERROR;
}

namespace detail {
inline const fluidbed_host*& host_slot() noexcept {
  static const fluidbed_host* host = nullptr;
  return host;
}
}  // namespace detail

//! Logs through the host (no-op before registration).
inline void log(int level, const std::string& message) noexcept {
  const fluidbed_host* host = detail::host_slot();
  if (host && host->log) host->log(host->context, level, message.c_str());
}

//! The volume-equivalent diameter d_v = (6 V / pi)^(1/3) of a shape [m] (docs/closures.md §0): d for a
//! sphere, closures::volume_equivalent_diameter(d, L) for a spherocylinder. The one place the C-ABI
//! shape is turned into d_v, for plugins and the kernel alike.
inline double volume_equivalent_diameter(const fluidbed_shape& shape) noexcept {
  if (shape.kind == FLUIDBED_SHAPE_SPHERE) return shape.diameter;
  return closures::volume_equivalent_diameter(shape.diameter, shape.length);
}

//! Strided element access into batch arrays.
inline const double* at(const double* base, size_t stride, size_t i) noexcept { return base + i * stride; }
inline double* at(double* base, size_t stride, size_t i) noexcept { return base + i * stride; }

template <class Model>
struct Thunks {
  static int create(const char* params_json, const fluidbed_shape* shape, void** instance,
                    fluidbed_error* error) noexcept {
    return guarded(error, [&] {
      *instance = nullptr;
      const nlohmann::json params = nlohmann::json::parse(params_json ? params_json : "{}");
      *instance = new Model(params, *shape);
    });
  }
  static void destroy(void* instance) noexcept { delete static_cast<Model*>(instance); }
  static int evaluate(void* instance, const fluidbed_batch* batch, fluidbed_result* result,
                      fluidbed_error* error) noexcept {
    return guarded(error, [&] { static_cast<const Model*>(instance)->evaluate(*batch, *result); });
  }
};

//! Everything of a descriptor except the three functions, which describe<Model>() fills in.
struct ModelInfo {
  const char* family;
  const char* name;
  const char* version;
  const char* summary;
  const char* citation;
  const char* validity;
  const fluidbed_param_desc* params;
  size_t param_count;
  uint32_t needs;
};

template <class Model>
constexpr fluidbed_model_desc describe(const ModelInfo& info) noexcept {
  return fluidbed_model_desc{sizeof(fluidbed_model_desc),
                             info.family,
                             info.name,
                             info.version,
                             info.summary,
                             info.citation,
                             info.validity,
                             info.params,
                             info.param_count,
                             info.needs,
                             &Thunks<Model>::create,
                             &Thunks<Model>::destroy,
                             &Thunks<Model>::evaluate};
}

//! The body of fluidbed_plugin_entry: handshake, then registration of every model.
inline int register_models(const fluidbed_host* host, uint32_t* plugin_abi_major, uint32_t* plugin_abi_minor,
                           std::initializer_list<const fluidbed_model_desc*> models) noexcept {
  if (plugin_abi_major) *plugin_abi_major = FLUIDBED_ABI_MAJOR;
  if (plugin_abi_minor) *plugin_abi_minor = FLUIDBED_ABI_MINOR;
  if (!host || host->abi_major != FLUIDBED_ABI_MAJOR) return FLUIDBED_ABI_MISMATCH;
  // The host table must hold every field of ABI 1.0 that is used here.
  if (host->struct_size < offsetof(fluidbed_host, register_model) + sizeof(host->register_model) ||
      !host->register_model)
    return FLUIDBED_ERROR;
  detail::host_slot() = host;
  for (const fluidbed_model_desc* m : models) {
    const int status = host->register_model(host->context, m);
    if (status != FLUIDBED_OK) return status;
  }
  return FLUIDBED_OK;
}

}  // namespace fluidbed::sdk

//! Defines the plugin's single exported symbol, registering the given descriptors.
#define FLUIDBED_PLUGIN_MODELS(...)                                                                                  \
  extern "C" FLUIDBED_PLUGIN_EXPORT int fluidbed_plugin_entry(const fluidbed_host* host, uint32_t* plugin_abi_major, \
                                                              uint32_t* plugin_abi_minor) {                          \
    return ::fluidbed::sdk::register_models(host, plugin_abi_major, plugin_abi_minor, {__VA_ARGS__});                \
  }
