"""ctypes bindings of libfluidbed_py.so, the C-ABI shim beside this file (python/fluidbed_py.cpp).

The shim links the kernel's model registry: it loads the closure plugins from the same search
path as the `fluidbed` command (FLUIDBED_PLUGIN_PATH, then the build tree's or the installed
plugin folder) and evaluates them as `fluidbed closure eval` does.
"""
import ctypes
import json
import os

_LIBRARY_NAME = "libfluidbed_py.so"


class Error(Exception):
    """A fluidbed error: the kernel's message, one line per problem (`lines`)."""

    def __init__(self, message):
        super().__init__(message)
        self.lines = message.splitlines()


class InputError(Error, ValueError):
    """Bad input (unknown model or family, a bad parameter, shape or state); the command's exit status 2."""


class RunError(Error, RuntimeError):
    """A failure while evaluating (a plugin error, a non-finite result); the command's exit status 1."""


_lib = None


def library():
    """The loaded shim (loaded on first use)."""
    global _lib
    if _lib is not None:
        return _lib
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), _LIBRARY_NAME)
    if not os.path.exists(path):
        raise ImportError("fluidbed: %s is missing beside %s; build the project (tools/test.sh) or install it "
                          "(cmake --install)" % (_LIBRARY_NAME, __file__))
    lib = ctypes.CDLL(path)
    c_double_p = ctypes.POINTER(ctypes.c_double)
    lib.fluidbed_py_last_error.restype = ctypes.c_char_p
    lib.fluidbed_py_last_error.argtypes = []
    lib.fluidbed_py_version.restype = ctypes.c_char_p
    lib.fluidbed_py_version.argtypes = []
    lib.fluidbed_py_models.restype = ctypes.c_char_p
    lib.fluidbed_py_models.argtypes = []
    lib.fluidbed_py_libraries.restype = ctypes.c_char_p
    lib.fluidbed_py_libraries.argtypes = []
    lib.fluidbed_py_evaluate.restype = ctypes.c_int
    lib.fluidbed_py_evaluate.argtypes = [
        ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p, ctypes.c_char_p,  # family, model, params, where
        ctypes.c_int, ctypes.c_double, ctypes.c_double,  # shape kind, diameter, length
        ctypes.c_double, ctypes.c_double, ctypes.c_size_t,  # rho_f, mu_f, count
        c_double_p, c_double_p, c_double_p, c_double_p,  # slip, axis, fluid_fraction, reynolds
        c_double_p, c_double_p, c_double_p,  # value, re, angle
        ctypes.POINTER(ctypes.c_char_p)]  # info JSON
    _lib = lib
    return lib


def raise_last(status):
    """Raises the error of the last failed shim call (status 2: InputError, else RunError)."""
    message = library().fluidbed_py_last_error().decode("utf-8", "replace")
    raise (InputError if status == 2 else RunError)(message)


def json_call(function):
    """Calls a shim function that returns JSON text (NULL on failure) and parses it."""
    text = function()
    if text is None:
        raise_last(2)
    return json.loads(text.decode("utf-8"))
