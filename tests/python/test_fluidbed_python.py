#!/usr/bin/python3
"""Tests of the Python package fluidbed (python/, docs/python.md) against the built `fluidbed` command.

Usage: test_fluidbed_python.py [models|evaluate|errors|results|install ...]   (default: all)
Environment (set by tests/python/CMakeLists.txt): PYTHONPATH=<build>/python, FLUIDBED_BUILD_DIR,
FLUIDBED_SOURCE_DIR.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

import fluidbed

BUILD = os.environ.get("FLUIDBED_BUILD_DIR", os.path.join(os.path.dirname(__file__), "..", "..", "build"))
FLUIDBED = os.path.join(BUILD, "fluidbed")
RHO, MU = 1.2, 1.568e-5
SHAPES = ["sphere:0.0053", "spherocylinder:0.003:0.012"]
# A few states: slip [m/s], axis (not all unit: normalised as the command does), fluid fraction.
SLIP = np.array([[0.3, -0.2, 2.5], [0.0, 0.0, 1.2], [1.5, 0.5, -0.7], [-0.02, 0.01, 0.05]])
AXIS = np.array([[1.0, 0.0, 1.0], [0.0, 0.0, 1.0], [0.3, 0.9, -0.2], [0.0, 1.0, 0.0]])
EPS = np.array([0.6, 0.45, 0.9, 1.0])
# Non-default parameters, to check that params travel the same way (model -> params).
EXTRA_PARAMS = {("drag", "hoelzer_sommerfeld"): {"voidage": "none"}}


def cli(*args):
    """Runs `fluidbed` and returns (exit status, stdout, stderr)."""
    p = subprocess.run([FLUIDBED] + [str(a) for a in args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def text(v):
    return ",".join(repr(float(x)) for x in v)


def closure_eval(family, model, shape, slip, axis, eps, params=None, re=None):
    args = ["closure", "eval", "--family", family, "--model", model, "--shape", shape, "--rho-f", repr(RHO),
            "--mu-f", repr(MU), "--slip", text(slip), "--fluid-fraction", repr(float(eps))]
    if axis is not None:
        args += ["--axis", text(axis)]
    for key, value in (params or {}).items():
        args += ["--param", "%s=%s" % (key, value if isinstance(value, str) else json.dumps(value))]
    if re is not None:
        args += ["--re", repr(float(re))]
    return cli(*args)


def error_tail(stderr):
    """The kernel's message after the command's own prefix: 'error: fluidbed closure eval --model: X' -> X."""
    lines = [l for l in stderr.splitlines() if l.startswith("error: ")]
    return [l.split(": ", 2)[2] if l.count(": ") >= 2 else l for l in lines]


class models(unittest.TestCase):
    def test_lists_the_standard_models(self):
        listed = fluidbed.models()
        names = {(m["family"], m["name"]) for m in listed}
        for expected in [("drag", "hoelzer_sommerfeld"), ("drag", "sanjeevi_padding_sp"), ("drag", "sanjeevi_padding_mp"),
                         ("drag", "gidaspow"), ("voidage", "di_felice"), ("voidage", "none"), ("lift", "zastawny"),
                         ("lift", "sanjeevi_padding_mp"), ("torque", "zastawny"), ("torque", "sanjeevi_padding_mp")]:
            self.assertIn(expected, names)
        status, out, err = cli("models", "--json")
        self.assertEqual(status, 0, err)
        self.assertEqual(listed, json.loads(out))  # the same objects as `fluidbed models --json`
        self.assertEqual([m["name"] for m in fluidbed.models("voidage")],
                         [m["name"] for m in listed if m["family"] == "voidage"])
        self.assertTrue(all(os.path.exists(f) for f in fluidbed.libraries()))
        self.assertEqual("fluidbed " + fluidbed.version(), cli("--version")[1].strip())


class evaluate(unittest.TestCase):
    def compare(self, py, ref, i, what):
        """py: fluidbed.evaluate's dict, ref: the command's JSON for state i; returns (exact, close) counts."""
        exact = close = 0
        self.assertEqual(set(py), set(ref), what)
        for key, expected in ref.items():
            got = py[key]
            if key in ("family", "model", "params", "voidage"):
                self.assertEqual(got, expected, "%s %s" % (what, key))
                continue
            got = np.asarray(got)[i].ravel()
            expected = np.array(expected, dtype=float).ravel()  # null (NaN) -> nan
            for g, e in zip(got, expected):
                if (math.isnan(g) and math.isnan(e)) or g == e:
                    exact += 1
                else:
                    self.assertLessEqual(abs(g - e), 1e-12 * abs(e), "%s %s: %r against %r" % (what, key, g, e))
                    close += 1
        return exact, close

    def test_every_model_against_closure_eval(self):
        exact = close = refused = 0
        for m in fluidbed.models():
            family, name = m["family"], m["name"]
            for shape in SHAPES:
                for params in ([None] + ([EXTRA_PARAMS[(family, name)]] if (family, name) in EXTRA_PARAMS else [])):
                    what = "%s %s %s %s" % (family, name, shape, params)
                    refs = [closure_eval(family, name, shape, SLIP[i], AXIS[i], EPS[i], params) for i in range(len(EPS))]
                    if refs[0][0] != 0:  # the model refuses the shape: the same message, as an InputError
                        self.assertEqual(refs[0][0], 2, refs[0][2])
                        with self.assertRaises(fluidbed.InputError) as raised:
                            fluidbed.evaluate(family, name, shape, RHO, MU, SLIP, AXIS, EPS, params)
                        tail = error_tail(refs[0][2])[0].split("refused: ", 1)[1]
                        self.assertTrue(str(raised.exception).endswith("refused: " + tail), str(raised.exception))
                        refused += 1
                        continue
                    py = fluidbed.evaluate(family, name, shape, RHO, MU, SLIP, AXIS, EPS, params)
                    for i, (status, out, err) in enumerate(refs):
                        self.assertEqual(status, 0, err)
                        e, c = self.compare(py, json.loads(out), i, what)
                        exact, close = exact + e, close + c
        # Spheres without an axis (the command's default (0, 0, 1), angle 0), and voidage at a given Re.
        py = fluidbed.evaluate("drag", "gidaspow", SHAPES[0], RHO, MU, SLIP, None, EPS)
        for i in range(len(EPS)):
            status, out, err = closure_eval("drag", "gidaspow", SHAPES[0], SLIP[i], None, EPS[i])
            self.assertEqual(status, 0, err)
            e, c = self.compare(py, json.loads(out), i, "gidaspow, no axis")
            exact, close = exact + e, close + c
        re = np.array([0.5, 20.0, 800.0, 3000.0])
        py = fluidbed.evaluate("voidage", "di_felice", SHAPES[1], RHO, MU, SLIP, AXIS, EPS, reynolds=re)
        for i in range(len(EPS)):
            status, out, err = closure_eval("voidage", "di_felice", SHAPES[1], SLIP[i], AXIS[i], EPS[i], re=re[i])
            self.assertEqual(status, 0, err)
            e, c = self.compare(py, json.loads(out), i, "di_felice at Re")
            exact, close = exact + e, close + c
        print("evaluate against closure eval: %d numbers equal, %d within rtol 1e-12, %d refusals with the same "
              "message" % (exact, close, refused))
        self.assertGreater(exact + close, 200)

    def test_broadcast_and_shapes(self):
        one = fluidbed.evaluate("drag", "sanjeevi_padding_mp", ("spherocylinder", 0.003, 0.012), RHO, MU,
                                SLIP[0], AXIS[0], 0.6)
        self.assertEqual(one["beta"].shape, (1,))
        self.assertEqual(one["force"].shape, (1, 3))
        many = fluidbed.evaluate("drag", "sanjeevi_padding_mp", "spherocylinder:0.003:0.012", RHO, MU,
                                 np.tile(SLIP[0], (5, 1)), AXIS[0], 0.6)
        self.assertEqual(many["beta"].shape, (5,))
        np.testing.assert_array_equal(many["beta"], one["beta"][0])
        lift = fluidbed.evaluate("lift", "zastawny", "spherocylinder:0.003:0.012", RHO, MU, SLIP, AXIS, EPS)
        self.assertEqual(lift["force"].shape, (len(EPS), 3))
        empty = fluidbed.evaluate("torque", "zastawny", "spherocylinder:0.003:0.012", RHO, MU, np.empty((0, 3)),
                                  np.empty((0, 3)), np.empty(0))
        self.assertEqual(empty["torque"].shape, (0, 3))


class errors(unittest.TestCase):
    def assert_same_error(self, cli_args, call, cli_prefix, py_prefix):
        status, _, err = cli("closure", "eval", *cli_args)
        self.assertEqual(status, 2, err)
        with self.assertRaises(fluidbed.InputError) as raised:
            call()
        message = str(raised.exception)
        expected = [l for l in err.splitlines() if l.startswith("error: ")]
        self.assertEqual(len(raised.exception.lines), len(expected), message)
        for got, line in zip(raised.exception.lines, expected):
            self.assertTrue(line.startswith("error: " + cli_prefix), line)
            self.assertEqual(got, py_prefix + line[len("error: " + cli_prefix):])
        return message

    def test_bad_model_name(self):
        base = ["--shape", "sphere:0.0053", "--rho-f", "1.2", "--mu-f", "1.568e-5", "--slip", "0,0,1",
                "--fluid-fraction", "0.6"]
        message = self.assert_same_error(
            ["--family", "drag", "--model", "gidaspoww"] + base,
            lambda: fluidbed.evaluate("drag", "gidaspoww", "sphere:0.0053", RHO, MU, [0, 0, 1], None, 0.6),
            "fluidbed closure eval --model", "fluidbed.evaluate model")
        self.assertIn("unknown drag model 'gidaspoww' (did you mean 'gidaspow'?)", message)
        self.assertEqual(len(message.splitlines()), 1)

    def test_bad_parameters(self):
        base = ["--family", "drag", "--model", "hoelzer_sommerfeld", "--shape", "sphere:0.0053", "--rho-f", "1.2",
                "--mu-f", "1.568e-5", "--slip", "0,0,1", "--fluid-fraction", "0.6"]
        for key, value in [("voidage", "di_felise"), ("voidag", "none"), ("reynolds", "interstitial_x")]:
            self.assert_same_error(
                base + ["--param", "%s=%s" % (key, value)],
                lambda: fluidbed.evaluate("drag", "hoelzer_sommerfeld", "sphere:0.0053", RHO, MU, [0, 0, 1], None,
                                          0.6, {key: value}),
                "fluidbed closure eval --param %s" % key, "fluidbed.evaluate params['%s']" % key)

    def test_bad_inputs_raise(self):
        call = fluidbed.evaluate
        cases = [
            (lambda: call("dragg", "gidaspow", "sphere:0.0053", RHO, MU, SLIP, None, EPS), "unknown family 'dragg'"),
            (lambda: call("drag", "gidaspow", "cube:0.0053", RHO, MU, SLIP, None, EPS), "shape"),
            (lambda: call("drag", "gidaspow", "spherocylinder:0.003:0.002", RHO, MU, SLIP, AXIS, EPS),
             "must exceed the diameter"),
            (lambda: call("drag", "gidaspow", "spherocylinder:0.003:0.012", RHO, MU, SLIP, None, EPS),
             "axis: required"),
            (lambda: call("drag", "gidaspow", "sphere:0.0053", RHO, MU, SLIP, None, [0.5, 0.5, 1.5, 0.5]),
             "fluid_fraction[2]: must be in (0, 1]"),
            (lambda: call("drag", "gidaspow", "sphere:0.0053", -1.0, MU, SLIP, None, EPS), "rho_f"),
            (lambda: call("drag", "gidaspow", "sphere:0.0053", RHO, MU, [[0, 0, float("nan")]], None, EPS),
             "slip[0]: must be finite"),
            (lambda: call("lift", "zastawny", "spherocylinder:0.003:0.012", RHO, MU, SLIP, [0, 0, 0], EPS),
             "axis[0]: must be a finite non-zero vector"),
            (lambda: call("drag", "gidaspow", "sphere:0.0053", RHO, MU, SLIP, None, EPS[:3]),
             "different numbers of states"),
            (lambda: call("drag", "gidaspow", "sphere:0.0053", RHO, MU, SLIP, None, EPS, reynolds=1.0),
             "reynolds: only for family voidage"),
            (lambda: call("drag", "gidaspow", "sphere:0.0053", RHO, MU, SLIP, None, EPS, params=[1]), "params"),
            (lambda: fluidbed.models("lifft"), "unknown family 'lifft'"),
        ]
        for f, text in cases:
            with self.assertRaises(fluidbed.InputError) as raised:
                f()
            self.assertIn(text, str(raised.exception))
            self.assertIsInstance(raised.exception, ValueError)


def tiny_case(folder):
    """A coupled run of 40 spheres in a small column, a few seconds of wall time at most."""
    positions = [[0.0045 + 0.007 * i, 0.0045 + 0.007 * j, 0.004 + 0.0075 * k]
                 for k in range(4) for j in range(2) for i in range(5)]
    case = {
        "description": "tests/python: a tiny coupled run for fluidbed.read_results",
        "seed": 1,
        "domain": {"size": [0.036, 0.015, 0.12]},
        "time": {"end": 0.02, "dem_step": 5e-5, "cfd_step": 1e-4},
        "particles": {"count": len(positions), "shape": "sphere", "diameter": 0.0053, "density": 1442,
                      "initial": {"list": [{"position": p, "colour": 0 if n < 20 else 1}
                                           for n, p in enumerate(positions)]}},
        "contact": {"normal_stiffness": 2000},
        "fluid": {"cells": [3, 1, 10], "inlet": {"u_mf": 1.58, "u_over_umf": 2.0, "ramp_time": 0.01}},
        "hydrodynamics": {"drag": {"model": "hoelzer_sommerfeld", "params": {"voidage": "di_felice"}}},
        "output": {"snapshot_interval": 0.01, "series_interval": 0.005, "checkpoint_interval": 0.01},
        "analysis": {"mixing": {"grid": [2, 1, 4]}},
    }
    path = os.path.join(folder, "tiny.json")
    with open(path, "w") as f:
        json.dump(case, f)
    return path


class results(unittest.TestCase):
    def test_read_results_of_a_run(self):
        import h5py
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "run")
            status, stdout, stderr = cli("run", tiny_case(tmp), "--out", out, "--threads", "1")
            self.assertEqual(status, 0, stderr[-3000:])
            r = fluidbed.read_results(out)
            self.assertEqual(r.summary["status"], "finished")
            with open(os.path.join(out, "summary.json")) as f:
                self.assertEqual(r.summary, json.load(f))
            self.assertEqual(r.case["particles"]["count"], 40)
            self.assertEqual(r.particles["count"], 40)
            self.assertEqual(r.particles["shape"], "sphere")
            with h5py.File(os.path.join(out, "results.h5"), "r") as f:
                self.assertEqual(set(r.series), set(f["series"]))
                for name in f["series"]:
                    np.testing.assert_array_equal(r.series[name], f["series"][name][()])
                np.testing.assert_array_equal(r.snapshot_times, f["particles/time"][()])
                last = r.snapshot(-1)
                self.assertEqual(last["time"], f["particles/time"][-1])
                for name in ("id", "colour", "position", "velocity", "omega"):
                    np.testing.assert_array_equal(last[name], f["particles/" + name][-1])
                first = r.snapshot(0)
                np.testing.assert_array_equal(first["position"], f["particles/position"][0])
                self.assertNotIn("axis", first)
                fluid = r.fluid_snapshot(-1)
                self.assertEqual(fluid["fluid_fraction"].shape, (10, 1, 3))
                self.assertEqual(fluid["velocity"].shape, (10, 1, 3, 3))
                np.testing.assert_array_equal(fluid["pressure"], f["fluid/pressure"][-1])
            self.assertIn("time", r.series)
            self.assertEqual(r.series_units["time"], "s")
            self.assertAlmostEqual(r.series["time"][-1], 0.02, places=12)
            self.assertEqual(len(r.snapshot_times), 3)  # 0, 0.01, 0.02
            self.assertEqual(r.snapshot(-1)["position"].shape, (40, 3))
            self.assertEqual(r.summary["particle_count"], 40)
            with self.assertRaises(IndexError):
                r.snapshot(3)
            with self.assertRaises(FileNotFoundError):
                fluidbed.read_results(os.path.join(tmp, "none"))
            self.assertEqual(fluidbed.read_results(os.path.join(out, "results.h5")).summary, r.summary)


class install(unittest.TestCase):
    def test_installed_package_finds_the_installed_plugins(self):
        cmake = os.environ.get("FLUIDBED_CMAKE", "cmake")
        with tempfile.TemporaryDirectory() as prefix:
            p = subprocess.run([cmake, "--install", BUILD, "--prefix", prefix], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            site = os.path.join(prefix, os.environ.get("FLUIDBED_PYTHON_INSTALL_DIR", "lib/python3/dist-packages"))
            self.assertTrue(os.path.exists(os.path.join(site, "fluidbed", "libfluidbed_py.so")))
            env = {k: v for k, v in os.environ.items() if not k.startswith("FLUIDBED_PLUGIN_PATH")}
            env["PYTHONPATH"] = site
            code = ("import fluidbed, json; print(json.dumps([fluidbed.__file__, fluidbed.libraries(), "
                    "fluidbed.evaluate('drag', 'gidaspow', 'sphere:0.0053', 1.2, 1.568e-5, [0, 0, 1], None, 0.6)"
                    "['beta'].tolist()]))")
            p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=prefix)
            self.assertEqual(p.returncode, 0, p.stderr)
            where, libraries, beta = json.loads(p.stdout)
            self.assertTrue(os.path.realpath(where).startswith(os.path.realpath(prefix)), where)
            self.assertTrue(libraries, "no plugins loaded")
            for lib in libraries:
                self.assertTrue(os.path.realpath(lib).startswith(os.path.realpath(prefix)), lib)
            ref = fluidbed.evaluate("drag", "gidaspow", "sphere:0.0053", 1.2, 1.568e-5, [0, 0, 1], None, 0.6)
            self.assertEqual(beta, ref["beta"].tolist())
            # The plot scripts, where the installed `fluidbed compare` looks for them; they run from there.
            plots = os.path.join(prefix, "share", "fluidbed", "plots")
            for f in ("fluidbed_plots.py", "plot_run.py", "plot_sweep.py"):
                self.assertTrue(os.path.isfile(os.path.join(plots, f)), f)
            p = subprocess.run([sys.executable, os.path.join(plots, "plot_run.py"), "nowhere"], capture_output=True,
                               text=True, cwd=prefix)
            self.assertEqual(p.returncode, 1, p.stderr)
            self.assertIn("not a readable fluidbed results folder", p.stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[1:], verbosity=2)
