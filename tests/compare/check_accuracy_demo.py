#!/usr/bin/python3
"""The error budget end to end on the demo (issue 13 item 6; label long, about 5 min on 2 cores):
a sweep with a reference group of three seeds (each its own poured bed) and two knob groups
(a coarser grid, the centroid void-fraction scheme), 0.6 s each, through `fluidbed compare`.
Checks accuracy.json against the runs' own results.h5, read here with h5py: the reference means and
noise of the mean pressure drop, each knob run's deviation in noise units and its within flag, the
speed-up from summary.json, accuracy.md and the Pareto plot.

Usage: check_accuracy_demo.py FLUIDBED SOURCE_DIR WORK_DIR
"""
import json
import math
import os
import pathlib
import shutil
import subprocess
import sys

import h5py
import numpy as np

fluidbed, source, work = os.path.abspath(sys.argv[1]), pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
if work.exists():
    shutil.rmtree(work)
work.mkdir(parents=True)
WINDOW = 0.3
sweep = {
    "name": "demo_accuracy",
    "accuracy": {"window_from_s": WINDOW},
    "set": {"/time/end": 0.6, "/particles/initial/file": str(work / "bed{seed}.h5"),
            "/output/checkpoint_interval": 0.3},
    "groups": [
        {"name": "seeds", "reference": True, "cases": {"demo": str(source / "cases/demo/demo.json")},
         "sets": {"s1": {"/seed": 1}, "s2": {"/seed": 2}, "s3": {"/seed": 3}}},
        {"name": "grid", "cases": {"demo": str(source / "cases/demo/demo.json")},
         "sweep": {"/fluid/cells": [[4, 1, 15]]}},
        {"name": "scheme", "compared_with": "seeds", "cases": {"demo": str(source / "cases/demo/demo.json")},
         "sweep": {"/fluid/void_fraction/scheme": ["centroid"]}},
    ],
}
(work / "sweep.json").write_text(json.dumps(sweep, indent=2))
r = subprocess.run([fluidbed, "compare", str(work / "sweep.json"), "--out", str(work / "out"), "--jobs", "2",
                    "--threads", "1"], capture_output=True, text=True, timeout=1800)
print(r.stderr[-3000:], file=sys.stderr)
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL: " + what, file=sys.stderr)


check(r.returncode == 0, "compare exits 0 (got %d)" % r.returncode)
out = work / "out"
acc = json.loads((out / "accuracy.json").read_text())
runs = out / "runs"


def window_mean(run, name):
    with h5py.File(runs / run / "results.h5", "r") as f:
        t, v = f["series/time"][:], f["series/" + name][:]
    return float(np.mean(v[t >= WINDOW]))


dp = [window_mean("demo_s%d" % k, "pressure_drop") for k in (1, 2, 3)]
mean, s = float(np.mean(dp)), float(np.std(dp, ddof=1))
noise = 2 * s * math.sqrt(1 + 1 / 3)
ref = acc["references"][0]
check(ref["seeds"] == ["demo_s1", "demo_s2", "demo_s3"], "three seeds")
floor = ref["observables"]["pressure_drop_mean_pa"]
check(math.isclose(floor["reference_mean"], mean, rel_tol=1e-9), "reference mean of dp %r vs %r" % (floor["reference_mean"], mean))
check(math.isclose(floor["noise"], noise, rel_tol=1e-6), "noise of dp %r vs %r" % (floor["noise"], noise))
check(s > 0, "the seeds differ (s = %g Pa)" % s)
check("pressure_drop_frequency_hz" not in ref["observables"],
      "no frequency from a 0.3 s window (needs 3 s)")
check("void_fraction_histogram_l1" in ref["observables"], "void-fraction histogram judged")
names = [run["run"] for run in acc["runs"]]
check(names == ["demo_4-1-15", "demo_centroid"], "compared runs %r" % names)
for run in acc["runs"]:
    check(run["reference"] == "seeds", run["run"] + ": reference")
    v = window_mean(run["run"], "pressure_drop")
    o = run["observables"]["pressure_drop_mean_pa"]
    check(math.isclose(o["value"], v, rel_tol=1e-9), run["run"] + ": dp value")
    check(math.isclose(o["deviation"], (v - mean) / noise, rel_tol=1e-6, abs_tol=1e-12), run["run"] + ": deviation")
    check(o["within_noise"] == (abs(o["deviation"]) <= 1), run["run"] + ": within flag")
    summary = json.loads((runs / run["run"] / "summary.json").read_text())
    ref_speed = np.mean([json.loads((runs / ("demo_s%d" % k) / "summary.json").read_text())["wall_time_s"] /
                         json.loads((runs / ("demo_s%d" % k) / "summary.json").read_text())["simulated_time_s"]
                         for k in (1, 2, 3)])
    check(math.isclose(run["speed_up"], ref_speed / (summary["wall_time_s"] / summary["simulated_time_s"]), rel_tol=1e-9),
          run["run"] + ": speed-up")
    check(isinstance(run["worst_deviation"], float), run["run"] + ": worst deviation")
check(acc["runs"][0]["knobs"] == ["/fluid/cells=[4,1,15]"], "knobs %r" % acc["runs"][0]["knobs"])
md = (out / "accuracy.md").read_text()
check("| demo_centroid | `/fluid/void_fraction/scheme=\"centroid\"` | seeds |" in md, "accuracy.md row")
png = out / "plots" / "accuracy_pareto.png"
check(png.is_file() and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", "Pareto plot")
print("accuracy demo: %d failures; dp seeds %s Pa, noise %.1f Pa" % (len(failures), [round(x, 1) for x in dp], noise))
sys.exit(1 if failures else 0)
