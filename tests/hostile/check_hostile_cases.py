#!/usr/bin/python3
"""Hostile cases: a small coupled case broken at one key at a time, drawn with a fixed seed from the
case schema (core/case/schema.json): wrong types at every kind of key, values at and just outside
their ranges, NaN and infinite numbers, empty arrays and objects, nulls, unknown choices, huge
counts; and damaged inputs (truncated and corrupted bed files, checkpoints and plugin files).

Each case runs `fluidbed run` for a few steps and must end in one of three ways:
  exit 0  with finite results (summary.json and every series of results.h5),
  exit 1 or 2  with at least one line "error: <where>: <what>" on stderr and no "internal:",
never a crash (a signal), a hang (the time limit), an `internal:` error or a NaN in the outputs.

Usage: check_hostile_cases.py FLUIDBED SOURCE_DIR WORK_DIR [--cases N] [--seed S] [--only K]
(ctest hostile:cases and hostile:damaged_files; h5py from Debian, tools/setup.sh).
"""
import argparse
import copy
import json
import math
import os
import pathlib
import random
import shutil
import subprocess
import sys

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("fluidbed")
ap.add_argument("source")
ap.add_argument("work")
ap.add_argument("--cases", type=int, default=120)
ap.add_argument("--seed", type=int, default=20261217)
ap.add_argument("--only", choices=["cases", "damaged"], default=None)
ap.add_argument("--timeout", type=float, default=60.0)
args = ap.parse_args()
fluidbed = os.path.abspath(args.fluidbed)
source = pathlib.Path(args.source)
work = pathlib.Path(args.work)
if work.exists():
    shutil.rmtree(work)
work.mkdir(parents=True)

INF = "__INF__"  # replaced by 1e999 in the file: parsers read it as infinity
NEG_INF = "__NEG_INF__"
NAN_TEXT = "__NAN__"  # replaced by NaN: not JSON at all

# The base: 300 spheres in a small column with a fluid, 8 coupling steps.
BASE = {
    "description": "hostile-case base",
    "seed": 1,
    "domain": {"size": [0.04, 0.02, 0.2]},
    "time": {"end": 8e-4, "dem_step": 2.5e-5, "cfd_step": 1e-4},
    "particles": {"count": 300, "shape": "sphere", "diameter": 0.004, "density": 1442,
                  "initial": {"file": "bed.h5", "generate": {"method": "lattice", "max_speed": 0.02,
                                                            "max_kinetic_energy": 1e-6}}},
    "contact": {"normal_stiffness": 2000, "restitution": 0.43, "friction": 0.46},
    "fluid": {"cells": [4, 2, 20], "inlet": {"u_mf": 1.2, "u_over_umf": 2.0, "ramp_time": 2e-4}},
    "hydrodynamics": {"drag": {"model": "gidaspow"}},
    "output": {"snapshot_interval": 4e-4, "series_interval": 2e-4, "checkpoint_interval": 4e-4},
    "analysis": {"mixing": {"grid": [2, 1, 5]}},
}


def dump(case):
    text = json.dumps(case, indent=1)
    return (text.replace('"' + INF + '"', "1e999").replace('"' + NEG_INF + '"', "-1e999")
            .replace('"' + NAN_TEXT + '"', "NaN"))


def run(cmd, cwd, env=None, timeout=None):
    try:
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=env,
                           timeout=timeout or args.timeout)
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return "timeout", "", ""


def outputs_finite(out):
    """Every number of summary.json and of results.h5's datasets is finite (NaN/inf are
    allowed only where the format says 'null', which JSON writes as null)."""
    problems = []
    summary = out / "summary.json"
    if summary.exists():
        text = summary.read_text()
        for token in ("NaN", "Infinity"):
            if token in text:
                problems.append(f"summary.json holds {token}")
    results = out / "results.h5"
    if results.exists():
        with h5py.File(results, "r") as f:
            # NaN is allowed only as a documented "no data" value (docs/outputs.md): the time averages
            # at a time with no sample yet and the particle velocity of cells no particle visited; a
            # series column of an analysis that is off. Anything else must be finite, and nothing
            # may be infinite.
            samples = f["averages/samples"][()] if "averages/samples" in f else None

            def visit(name, obj):
                if not (isinstance(obj, h5py.Dataset) and obj.dtype.kind == "f"):
                    return
                data = obj[()]
                if np.any(np.isinf(data)):
                    problems.append(f"results.h5 {name} holds an infinite value")
                if name.startswith("averages/") and name != "averages/time" and samples is not None:
                    data = data[samples > 0]
                    if name == "averages/particle_velocity":
                        return
                # A series column of an analysis that is off is all NaN and says so in its note.
                note = obj.attrs.get("note", b"")
                note = note.decode() if isinstance(note, bytes) else str(note)
                if name.startswith("series/") and " off " in note and np.all(np.isnan(data)):
                    return
                if np.any(np.isnan(data)):
                    problems.append(f"results.h5 {name} holds NaN")
            f.visititems(visit)
    return problems


failures = []


def judge(label, rc, out, err, outdir):
    """The contract for one hostile run; returns a one-word outcome."""
    if rc == "timeout":
        failures.append(f"{label}: no end within {args.timeout} s (a hang)")
        return "hang"
    if rc < 0 or rc > 3:
        failures.append(f"{label}: exit {rc} (a crash?): {err.strip().splitlines()[-1:]}")
        return "crash"
    if "internal:" in err:
        failures.append(f"{label}: an internal error: " + [l for l in err.splitlines() if "internal:" in l][0])
        return "internal"
    if rc in (1, 2):
        errors = [l for l in err.splitlines() if l.startswith("error: ")]
        if not errors:
            failures.append(f"{label}: exit {rc} without an 'error:' line: {err.strip().splitlines()[-3:]}")
            return "silent"
        if any(len(e) < 20 for e in errors):
            failures.append(f"{label}: an error line that says nothing: {errors}")
        if outdir is not None:
            for p in outputs_finite(outdir):
                failures.append(f"{label}: {p}")
        return "error %d" % rc
    for p in outputs_finite(outdir) if outdir is not None else []:
        failures.append(f"{label}: {p}")
    return "finished" if rc == 0 else "stopped"


# --------------------------------------------------------------------------- the schema's keys
schema = json.loads((source / "core/case/schema.json").read_text())


def leaves(node, pointer=""):
    """(pointer, node) for every key of the schema below the root."""
    for key, child in node.get("properties", {}).items():
        p = pointer + "/" + key
        yield p, child
        if "properties" in child:
            yield from leaves(child, p)


keys = [(p, n) for p, n in leaves(schema) if p not in ("/description", "/extends", "/verification")
        and not p.startswith("/verification/")]


def types_of(node):
    t = node.get("type", "any")
    return t if isinstance(t, list) else [t]


def mutations(node):
    """(kind, value) candidates for one key."""
    t = types_of(node)
    out = []
    wrong = {"number": "fast", "integer": "many", "string": 42, "boolean": "yes", "array": {"a": 1},
             "object": [1, 2]}
    for kind in t:
        if kind in wrong:
            out.append(("wrong type", wrong[kind]))
    if "number" in t or "integer" in t:
        out += [("infinite", INF), ("minus infinite", NEG_INF), ("NaN", NAN_TEXT), ("huge", 1e300),
                ("tiny", 1e-300), ("zero", 0), ("negative", -1.0)]
        for bound in ("minimum", "exclusive_minimum"):
            if bound in node:
                b = node[bound]
                out.append(("at " + bound, b))
                out.append(("just below " + bound, b - max(abs(b) * 1e-9, 1e-12)))
        for bound in ("maximum", "exclusive_maximum"):
            if bound in node:
                b = node[bound]
                out.append(("at " + bound, b))
                out.append(("just above " + bound, b + max(abs(b) * 1e-9, 1e-12)))
        if "integer" in t:
            out += [("a fraction", 2.5), ("2^63", 2 ** 63), ("2^40", 2 ** 40)]
    if "string" in t:
        out += [("empty string", ""), ("not a choice", "no_such_choice"), ("odd characters", "a\u0000b/../\u00e9")]
    if "array" in t:
        out += [("empty array", []), ("short array", [1]), ("long array", [1, 2, 3, 4, 5]),
                ("array of strings", ["a", "b", "c"]), ("array with infinity", [1, INF, 1])]
    if "object" in t:
        out += [("empty object", {}), ("unknown key inside", {"no_such_key": 1})]
    if "boolean" in t:
        out.append(("number for a boolean", 1))
    out.append(("null", None))
    return out


def set_pointer(doc, pointer, value):
    parts = pointer.strip("/").split("/")
    node = doc
    for k in parts[:-1]:
        if not isinstance(node.get(k), dict):
            node[k] = {}
        node = node[k]
    node[parts[-1]] = value


# --------------------------------------------------------------------------- drawn cases
def hostile_cases():
    (work / "cases").mkdir()
    base_file = work / "cases" / "base.json"
    base_file.write_text(dump(BASE))
    rc, out, err = run([fluidbed, "run", str(base_file), "--out", str(work / "base_run"), "--threads", "1"],
                       work / "cases", timeout=300)
    if rc != 0:
        failures.append(f"the base case does not run (exit {rc}): {err.strip().splitlines()[-3:]}")
        return
    rng = random.Random(args.seed)
    outcomes = {}
    for i in range(args.cases):
        pointer, node = rng.choice(keys)
        kind, value = rng.choice(mutations(node))
        case = copy.deepcopy(BASE)
        set_pointer(case, pointer, value)
        label = f"case {i}: {pointer} = {kind} ({json.dumps(value)[:40]})"
        f = work / "cases" / f"case{i:03d}.json"
        f.write_text(dump(case))
        outdir = work / "runs" / f"case{i:03d}"
        rc, out, err = run([fluidbed, "run", str(f), "--out", str(outdir), "--threads", "1"], work / "cases")
        outcome = judge(label, rc, out, err, outdir)
        outcomes[outcome] = outcomes.get(outcome, 0) + 1
        first_error = next((l for l in err.splitlines() if l.startswith("error: ")), "")
        print(f"{label}: {outcome}{': ' + first_error[:160] if first_error else ''}", flush=True)
    print("outcomes:", json.dumps(outcomes, sort_keys=True))


# --------------------------------------------------------------------------- damaged files
def damaged_files():
    d = work / "damaged"
    d.mkdir()
    base = copy.deepcopy(BASE)
    base["time"]["end"] = 2e-3
    (d / "base.json").write_text(dump(base))
    rc, _, err = run([fluidbed, "run", "base.json", "--out", "good", "--threads", "1"], d, timeout=300)
    if rc != 0:
        failures.append(f"damaged files: the base case does not run (exit {rc}): {err.strip().splitlines()[-3:]}")
        return
    bed = (d / "bed.h5").read_bytes()
    fixed = copy.deepcopy(base)
    del fixed["particles"]["initial"]["generate"]  # a bed file to load, not to regenerate
    fixed["particles"]["initial"]["file"] = "broken_bed.h5"
    (d / "fixed.json").write_text(dump(fixed))
    rng = random.Random(args.seed + 1)

    def corrupt(data, n):
        b = bytearray(data)
        for _ in range(n):
            b[rng.randrange(len(b))] = rng.randrange(256)
        return bytes(b)

    variants = {
        "bed file truncated to half": bed[: len(bed) // 2],
        "bed file truncated to 100 bytes": bed[:100],
        "bed file empty": b"",
        "bed file with 20 corrupted bytes": corrupt(bed, 20),
        "bed file with 2000 corrupted bytes": corrupt(bed, 2000),
        "bed file that is text": b"this is not HDF5\n",
    }
    for label, data in variants.items():
        (d / "broken_bed.h5").write_bytes(data)
        out = d / ("run_" + label.replace(" ", "_"))
        rc, _, err = run([fluidbed, "run", "fixed.json", "--out", str(out), "--threads", "1"], d)
        print(f"{label}: {judge(label, rc, '', err, out)}: {next((l for l in err.splitlines() if l.startswith('error')), '')[:160]}")

    # Checkpoints: a stopped run whose checkpoint is damaged, then resumed.
    half = copy.deepcopy(base)
    half["time"]["end"] = 1e-3
    (d / "half.json").write_text(dump(half))
    rc, _, err = run([fluidbed, "run", "half.json", "--out", "stopped", "--threads", "1"], d, timeout=300)
    checkpoint = (d / "stopped" / "checkpoint.h5").read_bytes()
    for label, data in {"checkpoint truncated": checkpoint[: len(checkpoint) // 3],
                        "checkpoint empty": b"",
                        "checkpoint with 50 corrupted bytes": corrupt(checkpoint, 50)}.items():
        target = d / ("resume_" + label.replace(" ", "_"))
        shutil.copytree(d / "stopped", target)
        (target / "checkpoint.h5").write_bytes(data)
        rc, _, err = run([fluidbed, "run", "--resume", str(target), "--set", "/time/end=2e-3"], d)
        print(f"{label}: {judge(label, rc, '', err, target)}: {next((l for l in err.splitlines() if l.startswith('error')), '')[:160]}")
    for label, edit in {"summary.json truncated": lambda t: t[: len(t) // 2],
                        "case.json not JSON": None}.items():
        target = d / ("resume_" + label.replace(" ", "_").replace(".", "_"))
        shutil.copytree(d / "stopped", target)
        if edit:
            (target / "summary.json").write_text(edit((target / "summary.json").read_text()))
        else:
            (target / "case.json").write_text("{ not json")
        rc, _, err = run([fluidbed, "run", "--resume", str(target), "--set", "/time/end=2e-3"], d)
        print(f"{label}: {judge(label, rc, '', err, target)}: {next((l for l in err.splitlines() if l.startswith('error')), '')[:160]}")

    # Plugin files: a truncated, a corrupted and a non-library file on the plugin path.
    plugins = sorted((pathlib.Path(fluidbed).parent / "plugins").glob("*.so"))
    if not plugins:
        failures.append("no plugin libraries beside the fluidbed binary (build/plugins/*.so)")
        return
    lib = plugins[0].read_bytes()
    for label, data in {"plugin truncated": lib[: len(lib) // 2], "plugin empty": b"",
                        "plugin with corrupted bytes": corrupt(lib, 200), "plugin that is text": b"#!/bin/sh\n"}.items():
        pdir = d / ("plugins_" + label.replace(" ", "_"))
        pdir.mkdir()
        (pdir / "libbroken.so").write_bytes(data)
        env = dict(os.environ, FLUIDBED_PLUGIN_PATH=str(pdir))
        rc, _, err = run([fluidbed, "run", "base.json", "--out", str(d / ("run_" + pdir.name)), "--threads", "1"],
                         d, env=env)
        print(f"{label}: {judge(label, rc, '', err, None)}: {next((l for l in err.splitlines() if l.startswith('error')), '')[:160]}")
        if rc == 0:
            failures.append(f"{label}: a broken plugin on the path was accepted")


if args.only in (None, "cases"):
    hostile_cases()
if args.only in (None, "damaged"):
    damaged_files()
if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print("hostile: every case ended with finite results or one clear error")
