"""fluidbed from Python: the registered closure models, closures evaluated on numpy arrays of
particle states, and results folders read into numpy arrays (docs/python.md).

    import fluidbed
    fluidbed.models()                                   # as `fluidbed models --json`
    out = fluidbed.evaluate("drag", "sanjeevi_padding_mp", "spherocylinder:0.003:0.012",
                            1.2, 1.568e-5, slip, axis, fluid_fraction)
    out["beta"], out["force"], out["re"]                # as `fluidbed closure eval`, one row per state
    r = fluidbed.read_results("runs/demo")
    r.series["time"], r.series["mixing_entropy"], r.snapshot(-1)["position"], r.summary["t95_s"]

The closures run in the kernel itself, through libfluidbed_py.so (python/fluidbed_py.cpp), a small
C-ABI shim over the kernel's model registry, called with ctypes.
"""
import ctypes
import json

import numpy as np

from ._native import Error, InputError, RunError, json_call, library, raise_last
from .results import Results, read_results

__all__ = ["Error", "InputError", "RunError", "Results", "evaluate", "families", "libraries", "models",
           "read_results", "version"]

_FAMILIES = ("drag", "lift", "torque", "voidage")
_SPHERE, _SPHEROCYLINDER = 0, 1


def version():
    """The kernel's version, e.g. "0.1.0"."""
    return library().fluidbed_py_version().decode()


def families():
    """The closure families: ("drag", "lift", "torque", "voidage")."""
    return _FAMILIES


def models(family=None):
    """The registered models as `fluidbed models --json` lists them: dicts with family, name, origin,
    version, summary, citation, validity, needs and parameters (the schema). `family` selects one family."""
    out = json_call(library().fluidbed_py_models)
    if family is not None:
        if family not in _FAMILIES:
            raise InputError("fluidbed.models family: unknown family '%s'; valid: %s" % (family, ", ".join(_FAMILIES)))
        out = [m for m in out if m["family"] == family]
    return out


def libraries():
    """The plugin files loaded, in load order."""
    return json_call(library().fluidbed_py_libraries)


def _shape(shape):
    """(kind, diameter, length) from "sphere:D", "spherocylinder:D:L", ("sphere", D) or ("spherocylinder", D, L)."""
    usage = "expected 'sphere:D' or 'spherocylinder:D:L' (or a tuple), D and L in metres, got %r" % (shape,)
    parts = shape.split(":") if isinstance(shape, str) else list(shape) if isinstance(shape, (tuple, list)) else None
    if not parts:
        raise InputError("fluidbed.evaluate shape: " + usage)
    try:
        if parts[0] == "sphere" and len(parts) == 2:
            d = float(parts[1])
            return _SPHERE, d, d
        if parts[0] == "spherocylinder" and len(parts) == 3:
            return _SPHEROCYLINDER, float(parts[1]), float(parts[2])
    except (TypeError, ValueError):
        pass
    raise InputError("fluidbed.evaluate shape: " + usage)


def _states(name, value, width):
    """A C-contiguous float64 array of shape (N, width) (or (N,) for width 0) from an array or one state."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as e:
        raise InputError("fluidbed.evaluate %s: not an array of numbers (%s)" % (name, e)) from None
    if width:
        if a.ndim == 1:
            a = a.reshape(1, -1)
        if a.ndim != 2 or a.shape[1] != width:
            raise InputError("fluidbed.evaluate %s: expected shape (N, %d) or (%d,), got %s"
                             % (name, width, width, a.shape))
    else:
        a = a.reshape(1) if a.ndim == 0 else a
        if a.ndim != 1:
            raise InputError("fluidbed.evaluate %s: expected shape (N,) or a number, got %s" % (name, a.shape))
    return a


def _pointer(a):
    return None if a is None else a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def evaluate(family, model, shape, rho_f, mu_f, slip, axis, fluid_fraction, params=None, reynolds=None):
    """Evaluates one closure on N particle states, exactly as `fluidbed closure eval` evaluates one.

    family:          "drag", "lift", "torque" or "voidage"
    model:           the registry name (see models())
    shape:           "sphere:D" or "spherocylinder:D:L" (metres; L the total length), or a tuple
    rho_f, mu_f:     fluid density [kg/m^3] and viscosity [Pa s], numbers
    slip:            w = v_f - v_p [m/s], shape (N, 3) (or (3,): one state, or the same for all)
    axis:            unit particle axis, (N, 3) or (3,); None for spheres ((0, 0, 1), angle 0)
    fluid_fraction:  eps_f in (0, 1], shape (N,) or a number
    params:          the model's parameters as a dict (defaults filled, checked against the schema)
    reynolds:        voidage only: the Re to evaluate at, (N,) or a number (default: computed, as --re)

    Arrays of one state (or numbers) are broadcast against the others. Returns a dict with the keys
    of `fluidbed closure eval`'s JSON: "family", "model", "params" (the resolved parameters) and
    numpy arrays, one row per state: "re" (N,), "angle_deg" (N,), and
      drag:    "beta" (N,) [kg/s], "force" (N, 3) = beta w [N], "voidage" (the composed model's name or None)
      lift:    "force" (N, 3) [N]
      torque:  "torque" (N, 3) [N m]
      voidage: "factor" (N,)
    A bad family, model, parameter, shape or state raises InputError with the kernel's message (a
    plugin's failure or a non-finite result RunError).
    """
    kind, diameter, length = _shape(shape)
    w = _states("slip", slip, 3)
    u = None if axis is None else _states("axis", axis, 3)
    eps = _states("fluid_fraction", fluid_fraction, 0)
    re_in = None if reynolds is None else _states("reynolds", reynolds, 0)
    sizes = {len(a) for a in (w, u, eps, re_in) if a is not None} - {1}
    if len(sizes) > 1:
        raise InputError("fluidbed.evaluate: slip, axis, fluid_fraction and reynolds have different numbers of "
                         "states (%s); give N each, or one state to use for all"
                         % ", ".join(str(len(a)) for a in (w, u, eps, re_in) if a is not None))
    n = sizes.pop() if sizes else 1

    def full(a, width):
        if a is None:
            return None
        if len(a) != n:
            a = np.broadcast_to(a, (n, width) if width else (n,))
        return np.ascontiguousarray(a, dtype=np.float64)

    w, u, eps, re_in = full(w, 3), full(u, 3), full(eps, 0), full(re_in, 0)
    try:
        rho, mu = float(rho_f), float(mu_f)
    except (TypeError, ValueError):
        raise InputError("fluidbed.evaluate rho_f, mu_f: must be numbers, got %r, %r" % (rho_f, mu_f)) from None
    if params is not None and not isinstance(params, dict):
        raise InputError("fluidbed.evaluate params: expected a dict of parameters, got %r" % (params,))
    try:
        params_text = json.dumps({} if params is None else params, allow_nan=False)
    except (TypeError, ValueError) as e:
        raise InputError("fluidbed.evaluate params: not JSON (%s)" % e) from None

    vector = family in ("lift", "torque")
    value = np.empty((n, 3) if vector else n)
    re = np.empty(n)
    angle = np.empty(n)
    info = ctypes.c_char_p()
    status = library().fluidbed_py_evaluate(
        str(family).encode(), str(model).encode(), params_text.encode(), b"fluidbed.evaluate",
        kind, diameter, length, rho, mu, n, _pointer(w), _pointer(u), _pointer(eps), _pointer(re_in),
        _pointer(value), _pointer(re), _pointer(angle), ctypes.byref(info))
    if status != 0:
        raise_last(status)
    extra = json.loads(info.value.decode())
    out = {"family": family, "model": model, "re": re, "angle_deg": angle}
    if family == "drag":
        out["beta"] = value
        out["force"] = value[:, None] * w
        out["voidage"] = extra["voidage"]
    elif family == "voidage":
        out["factor"] = value
    else:
        out["force" if family == "lift" else "torque"] = value
    out["params"] = extra["params"]
    return out
