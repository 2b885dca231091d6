/* SPDX-License-Identifier: MIT
 *
 * fluidbed plugin ABI: the only header that crosses a plugin's shared-library boundary.
 * Plain C: no exception, std::string, nlohmann::json or Eigen object crosses it (docs/design.md §2).
 *
 * A plugin exports exactly one symbol, fluidbed_plugin_entry. The host calls it once, right after
 * dlopen(RTLD_NOW | RTLD_LOCAL), with a host table. The plugin writes the ABI it was built for into
 * *plugin_abi_major / *plugin_abi_minor, and, if host->abi_major equals its own major, registers its
 * models through host->register_model. The host refuses a library whose major differs (it names
 * both versions) and discards whatever it registered. A newer minor on either side is accepted:
 * fields are only ever appended to the structs below, and struct_size says what a side provides.
 *
 * Units are SI throughout. Vectors are 3 consecutive doubles; every array pointer comes with a
 * stride counted in doubles (a particle i reads p[i * stride], p[i * stride + 1], p[i * stride + 2]).
 */
#ifndef FLUIDBED_PLUGIN_ABI_H
#define FLUIDBED_PLUGIN_ABI_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FLUIDBED_ABI_MAJOR 1u
#define FLUIDBED_ABI_MINOR 0u

#define FLUIDBED_PLUGIN_EXPORT __attribute__((visibility("default")))

/* Return codes of every function of the ABI. */
enum fluidbed_status {
  FLUIDBED_OK = 0,
  FLUIDBED_ERROR = 1,       /* see the message buffer */
  FLUIDBED_ABI_MISMATCH = 2 /* entry: the host's major ABI version is not the plugin's */
};

enum fluidbed_log_level {
  FLUIDBED_LOG_DEBUG = 1,
  FLUIDBED_LOG_INFO = 2,
  FLUIDBED_LOG_WARN = 3,
  FLUIDBED_LOG_ERROR = 4
};

/* Error report: a plugin writes one NUL-terminated line (what went wrong, and the valid choices). */
#define FLUIDBED_ERROR_MESSAGE_SIZE 512
typedef struct fluidbed_error {
  char message[FLUIDBED_ERROR_MESSAGE_SIZE];
} fluidbed_error;

/* What a model needs from the particle state (bit mask in fluidbed_model_desc.needs). The host
 * fills only what some model of the run needs: spheres carry no axis, a drag-only run no lift. */
enum fluidbed_needs {
  FLUIDBED_NEEDS_AXIS = 1u << 0,           /* batch.axis: unit particle axis */
  FLUIDBED_NEEDS_FLUID_FRACTION = 1u << 1, /* batch.fluid_fraction: eps_f at the particle */
  FLUIDBED_NEEDS_REYNOLDS = 1u << 2,       /* batch.reynolds: Re from the drag model (voidage family) */
  FLUIDBED_NEEDS_VOIDAGE_MODEL = 1u << 3   /* drag: isolated-particle law; the host multiplies beta by
                                              the voidage model named in the string parameter "voidage" */
};

/* One entry of a model's parameter schema. */
typedef struct fluidbed_param_desc {
  const char *name;         /* snake_case key inside "params" */
  const char *type;         /* "number", "integer", "boolean", "string" or "object" */
  const char *default_json; /* the default as JSON text: "0.8", "\"superficial\"", "{}" */
  const char *units;        /* SI units, "" when dimensionless or not a number */
  double minimum;           /* numbers: allowed range, inclusive; -HUGE_VAL / HUGE_VAL when open */
  double maximum;
  const char *choices; /* strings: allowed values separated by '|', NULL when free */
  const char *doc;     /* one line */
} fluidbed_param_desc;

enum fluidbed_shape_kind { FLUIDBED_SHAPE_SPHERE = 0, FLUIDBED_SHAPE_SPHEROCYLINDER = 1 };

/* Particle shape, fixed for a model instance. diameter: sphere diameter, or the cylinder diameter
 * of a spherocylinder [m]; length: total tip-to-tip length [m] (equal to diameter for a sphere). */
typedef struct fluidbed_shape {
  int32_t kind;
  double diameter;
  double length;
} fluidbed_shape;

/* Inputs of one batched evaluation (structure-of-arrays views into the host's particle store). */
typedef struct fluidbed_batch {
  size_t count;
  double fluid_density;   /* rho_f [kg/m^3] */
  double fluid_viscosity; /* mu_f [Pa s] */
  const double *slip;     /* w = v_f - v_p [m/s], 3 per particle */
  size_t slip_stride;
  const double *axis; /* unit axis u [-], 3 per particle; NULL unless FLUIDBED_NEEDS_AXIS */
  size_t axis_stride;
  const double *fluid_fraction; /* eps_f [-]; NULL unless FLUIDBED_NEEDS_FLUID_FRACTION */
  size_t fluid_fraction_stride;
  const double *reynolds; /* Re [-] as the drag model computed it; NULL unless FLUIDBED_NEEDS_REYNOLDS */
  size_t reynolds_stride;
} fluidbed_batch;

/* Outputs of one batched evaluation.
 *   drag:    value = beta [kg/s], 1 per particle, with F_D = beta * w; reynolds = the Re it used
 *            (the voidage model's input; the host passes NULL when it does not need it)
 *   lift:    value = F_L [N], 3 per particle
 *   torque:  value = T [N m], 3 per particle
 *   voidage: value = f [-], 1 per particle (beta_total = beta_isolated * f)
 * outside_validity: the plugin adds the number of particles whose inputs (Re, eps_s, shape) lie
 * outside the fitted range; they are evaluated as the formula gives and never clamped. */
typedef struct fluidbed_result {
  double *value;
  size_t value_stride;
  double *reynolds;
  size_t reynolds_stride;
  uint64_t outside_validity;
} fluidbed_result;

/* A model: one closure of one family, with its schema and its three functions. Every function
 * catches everything and reports through its status and fluidbed_error; none may throw. */
typedef struct fluidbed_model_desc {
  uint32_t struct_size; /* sizeof(fluidbed_model_desc) as the plugin was built */
  const char *family;   /* "drag", "lift", "torque" or "voidage" */
  const char *name;     /* snake_case, unique within its family */
  const char *version;  /* the model's own version, e.g. "1.0.0" */
  const char *summary;  /* one line */
  const char *citation; /* reference of the correlation */
  const char *validity; /* one line, e.g. "0.1 <= Re <= 1000, 0.1 <= eps_s <= 0.5, AR-4 spherocylinder" */
  const fluidbed_param_desc *params;
  size_t param_count;
  uint32_t needs; /* fluidbed_needs bits */
  /* Builds an instance for one particle shape from the "params" object as JSON text (the host has
   * already filled defaults and checked types and ranges against the schema). A model that cannot
   * handle the shape refuses here with a message. */
  int (*create)(const char *params_json, const fluidbed_shape *shape, void **instance, fluidbed_error *error);
  void (*destroy)(void *instance);
  /* Evaluates the whole batch. Must be safe to call concurrently on one instance from several
   * threads on disjoint batches. */
  int (*evaluate)(void *instance, const fluidbed_batch *batch, fluidbed_result *result, fluidbed_error *error);
} fluidbed_model_desc;

/* The host table handed to fluidbed_plugin_entry. */
typedef struct fluidbed_host {
  uint32_t abi_major;
  uint32_t abi_minor;
  uint32_t struct_size; /* sizeof(fluidbed_host) as the host was built */
  void *context;        /* opaque, passed back to the callbacks */
  void (*log)(void *context, int level, const char *message);
  /* Registers a model. The descriptor and everything it points to must live as long as the
   * library stays loaded (static storage). Returns FLUIDBED_OK or FLUIDBED_ERROR (e.g. a
   * duplicate name), in which case the host remembers the message and the load fails. */
  int (*register_model)(void *context, const fluidbed_model_desc *model);
} fluidbed_host;

typedef int (*fluidbed_plugin_entry_fn)(const fluidbed_host *host, uint32_t *plugin_abi_major,
                                        uint32_t *plugin_abi_minor);

#define FLUIDBED_PLUGIN_ENTRY_SYMBOL "fluidbed_plugin_entry"

/* Declared here so that a plugin's definition is checked against it. */
FLUIDBED_PLUGIN_EXPORT int fluidbed_plugin_entry(const fluidbed_host *host, uint32_t *plugin_abi_major,
                                                 uint32_t *plugin_abi_minor);

#ifdef __cplusplus
}
#endif

#endif /* FLUIDBED_PLUGIN_ABI_H */
