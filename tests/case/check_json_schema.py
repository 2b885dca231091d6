#!/usr/bin/env python3
"""`fluidbed check --print-json-schema` is a valid JSON Schema (draft 2020-12) that agrees with
`fluidbed check`: every shipped case file is valid under both or invalid under both, and cases
broken at one key (wrong type, unknown key, out of range, bad choice, wrong length, unknown model
or model parameter) are refused by both. A file with `extends` is a merge patch and may set null.

Usage: check_json_schema.py FLUIDBED SOURCE_DIR WORK_DIR   (ctest case:json_schema; needs
Debian's python3-jsonschema, installed by tools/setup.sh: fails, never skips, without it)."""
import copy
import json
import pathlib
import shutil
import subprocess
import sys

try:
    import jsonschema
except ImportError as e:
    sys.exit(f"check_json_schema: cannot import jsonschema ({e}); install python3-jsonschema (tools/setup.sh)")

fluidbed, source, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


out = subprocess.run([fluidbed, "check", "--print-json-schema"], capture_output=True, text=True)
check(out.returncode == 0, f"--print-json-schema exit {out.returncode}: {out.stderr.strip()}")
schema = json.loads(out.stdout)
check(schema.get("$schema") == "https://json-schema.org/draft/2020-12/schema", "not declared draft 2020-12")
jsonschema.Draft202012Validator.check_schema(schema)  # raises on an invalid schema
validator = jsonschema.Draft202012Validator(schema)


def schema_errors(case):
    return [f"{e.json_path}: {e.message}" for e in validator.iter_errors(case)]


def check_exit(path):
    return subprocess.run([fluidbed, "check", str(path)], capture_output=True, text=True).returncode


# Every shipped case file (not sweep files): both verdicts agree.
shipped = 0
for f in sorted((source / "cases").rglob("*.json")):
    case = json.loads(f.read_text())
    if "groups" in case:
        continue
    shipped += 1
    rc, errs = check_exit(f), schema_errors(case)
    check((rc == 0) == (not errs), f"{f.relative_to(source)}: fluidbed check exit {rc}, schema errors {errs[:2]}")
check(shipped >= 10, f"only {shipped} case files found under {source / 'cases'}")

# Broken at one key: both refuse. The demo is complete; ar4_mp extends a chain (a merge patch).
if work.exists():
    shutil.rmtree(work)
shutil.copytree(source / "cases", work / "cases")
demo = json.loads((source / "cases/demo/demo.json").read_text())


def setp(doc, pointer, value):
    doc = copy.deepcopy(doc)
    keys = pointer.strip("/").split("/")
    node = doc
    for k in keys[:-1]:
        node = node.setdefault(k, {})
    node[keys[-1]] = value
    return doc


broken = {
    "wrong type": ("/fluid/viscosity", "thick"),
    "unknown key": ("/fluid/viscosty", 1.8e-5),
    "below the minimum": ("/fluid/density", -1.0),
    "not a choice": ("/fluid/walls", "sticky"),
    "wrong length": ("/domain/size", [0.1, 0.1]),
    "unknown model": ("/hydrodynamics/drag", {"model": "no_such_drag"}),
    "model not a string": ("/hydrodynamics/drag", {"model": 42}),
    "unknown model parameter": ("/hydrodynamics/drag", {"model": "gidaspow", "params": {"no_such_param": 1}}),
    "integer expected": ("/fluid/pressure/max_iterations", 2.5),
}
for what, (pointer, value) in broken.items():
    case = setp(demo, pointer, value)
    path = work / "cases/demo" / ("broken_" + what.replace(" ", "_") + ".json")
    path.write_text(json.dumps(case))
    rc, errs = check_exit(path), schema_errors(case)
    check(rc == 2, f"demo with {what} at {pointer}: fluidbed check exit {rc}, expected 2")
    check(bool(errs), f"demo with {what} at {pointer}: the JSON Schema accepts it")

# Merge patches: null removes a key; a patch need not repeat required keys; it is still checked.
patches = {
    "null removes the lift": ({"extends": "ar4_mp.json", "hydrodynamics": {"lift": None}}, True),
    "a partial patch": ({"extends": "ar4_mp.json", "fluid": {"inlet": {"u_over_umf": 2.0}}}, True),
    "a bad value in a patch": ({"extends": "ar4_mp.json", "fluid": {"inlet": {"u_over_umf": "fast"}}}, False),
    "an unknown key in a patch": ({"extends": "ar4_mp.json", "fluid": {"inlett": {}}}, False),
}
for what, (case, valid) in patches.items():
    path = work / "cases/mema2020" / ("patch_" + what.replace(" ", "_") + ".json")
    path.write_text(json.dumps(case))
    rc, errs = check_exit(path), schema_errors(case)
    check((rc == 0) == valid, f"{what}: fluidbed check exit {rc}, expected {'0' if valid else '2'}")
    check((not errs) == valid, f"{what}: schema errors {errs[:2]}, expected {'none' if valid else 'some'}")

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print(f"json schema: {shipped} shipped cases, {len(broken)} broken and {len(patches)} patches agree with fluidbed check")
