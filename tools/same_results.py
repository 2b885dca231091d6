#!/usr/bin/python3
"""same_results.py [--resumed] RUN_A RUN_B: are two fluidbed results bit for bit the same?

RUN_A and RUN_B are results folders (docs/outputs.md) or two HDF5 files (particle-state files,
checkpoints). Every HDF5 file of the folders (results.h5 with its virtual datasets, snapshots/,
checkpoint.h5) is compared object by object: the same groups, datasets and attributes, every
dataset with the same dtype, shape and bytes (so -0.0 against 0.0 and NaN payloads count as
differences). summary.json, case.json, manifest.json and the XDMF sidecars are compared too.

Ignored, because they differ between two runs of the same computation:
  - wall-clock timings: datasets and JSON keys containing "wall_time", the checkpoint's `timing`
    attribute, `simulated_seconds_per_wall_hour`;
  - timestamps and the machine: `start_time`, `host`, resume entries' `time`, run.log;
  - paths: every string that is an absolute path (case files, beds, output folders), `case_file`,
    `command_line`, `overrides` entries are compared with paths removed;
  - the manifest's build fields: fluidbed_version, git_commit, git_dirty, source_dir, compiler,
    build_type, arch, hdf5_version, plugins (files and hashes of the plugin builds) and the bed
    file's sha256 (its `info` holds the settling wall time);
  - the `fluidbed_version` attribute of results.h5.

With --resumed (RUN_B, or both, resumed with `run --resume`), what describes the sessions rather
than the results is ignored too: the `resumes` of manifest.json and summary.json, the summary's
`*_this_session` counts and the manifest's bed provenance (`source`, `contact_histories`: a run
that generated its bed against one that read it).

Exit status 0 when everything compared is identical, 1 when something differs (the first
differences are listed with the largest absolute difference and the number of differing
elements), 2 for bad arguments. Uses h5py and numpy.
"""
import json
import os
import re
import sys

import h5py
import numpy as np

MAX_LISTED = 20

IGNORED_KEYS = {
    # timings and timestamps
    "timing", "simulated_seconds_per_wall_hour", "start_time", "host",
    # manifest build fields and provenance that depends on the build or the invocation
    "fluidbed_version", "git_commit", "git_dirty", "source_dir", "compiler", "build_type", "arch",
    "hdf5_version", "plugins", "sha256", "case_file", "command_line",
}
JSON_FILES = ("summary.json", "case.json", "manifest.json")
PATH_RE = re.compile(r"(?<![\w.])/[^\s\"',=]+")


SESSION_KEYS = {"resumes", "source", "contact_histories"}
RESUMED = False


def ignored_key(key):
    if RESUMED and (key in SESSION_KEYS or key.endswith("_this_session")):
        return True
    return key in IGNORED_KEYS or "wall_time" in key


def strip_paths(text):
    """Replaces absolute paths of files or folders (those that exist, or whose folder exists);
    JSON pointers such as /time/end are not paths and stay."""
    def path(m):
        p = m.group(0)
        parent = os.path.dirname(p.rstrip("/"))
        return "<path>" if os.path.exists(p) or (parent != "/" and os.path.isdir(parent)) else p
    return PATH_RE.sub(path, text)


def clean_json(value, parent_key=""):
    """The JSON value with ignored keys dropped and absolute paths replaced."""
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if ignored_key(k) or (parent_key == "resumes" and k == "time"):
                continue
            out[k] = clean_json(v, k)
        return out
    if isinstance(value, list):
        return [clean_json(v, parent_key) for v in value]
    if isinstance(value, str):
        return strip_paths(value)
    return value


def json_diff(a, b, where, out):
    """Appends (where, what) for every difference of two cleaned JSON values."""
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                out.append((f"{where}/{k}", "only in " + ("B" if k not in a else "A")))
            else:
                json_diff(a[k], b[k], f"{where}/{k}", out)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b)):
            json_diff(x, y, f"{where}[{i}]", out)
    elif type(a) is not type(b) or a != b:
        if isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b):
            return
        what = f"{a!r} vs {b!r}"
        if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
            what += f" (difference {abs(a - b):.3g})"
        out.append((where, what[:200]))


def as_json(value):
    """Parses a string attribute that holds JSON text (the case, a bed's info), else None."""
    if isinstance(value, bytes):
        value = value.decode("utf-8", "replace")
    if isinstance(value, str) and value[:1] in "{[":
        try:
            return json.loads(value)
        except ValueError:
            return None
    return None


def array_diff(a, b):
    """None if identical bytes, else a description with the largest difference."""
    a = np.asarray(a)
    b = np.asarray(b)
    if a.dtype != b.dtype:
        return f"dtype {a.dtype} vs {b.dtype}"
    if a.shape != b.shape:
        return f"shape {a.shape} vs {b.shape}"
    if a.dtype.kind in "OSUV":
        if a.dtype.kind == "O":
            la = [strip_paths(x.decode() if isinstance(x, bytes) else str(x)) for x in a.ravel()]
            lb = [strip_paths(x.decode() if isinstance(x, bytes) else str(x)) for x in b.ravel()]
            return None if la == lb else "strings differ"
        return None if a.tobytes() == b.tobytes() else "values differ"
    if a.tobytes() == b.tobytes():
        return None
    if a.dtype.kind in "fc":
        av = a.ravel().view(np.uint8).reshape(a.size, -1)
        bv = b.ravel().view(np.uint8).reshape(b.size, -1)
        differ = np.any(av != bv, axis=1)
        fa, fb = a.ravel()[differ], b.ravel()[differ]
        both = np.isfinite(fa) & np.isfinite(fb)
        text = f"{int(differ.sum())} of {a.size} elements differ"
        if both.any():
            d = np.abs(fa[both] - fb[both])
            text += f", max |difference| {d.max():.6g}"
            scale = np.maximum(np.abs(fa[both]), np.abs(fb[both]))
            with np.errstate(divide="ignore", invalid="ignore"):
                rel = np.where(scale > 0, d / scale, 0.0)
            text += f" (relative {rel.max():.3g})"
        if (~both).any():
            text += f", {int((~both).sum())} non-finite in one of them"
        return text
    differ = a.ravel() != b.ravel()
    d = np.abs(a.ravel()[differ].astype(np.float64) - b.ravel()[differ].astype(np.float64))
    return f"{int(differ.sum())} of {a.size} elements differ, max |difference| {d.max():.6g}"


def attrs_diff(oa, ob, where, out):
    ka = {k for k in oa.attrs.keys() if not ignored_key(k)}
    kb = {k for k in ob.attrs.keys() if not ignored_key(k)}
    for k in sorted(ka ^ kb):
        out.append((f"{where}@{k}", "attribute only in " + ("A" if k in ka else "B")))
    for k in sorted(ka & kb):
        va, vb = oa.attrs[k], ob.attrs[k]
        ja, jb = as_json(va), as_json(vb)
        if ja is not None and jb is not None:
            json_diff(clean_json(ja), clean_json(jb), f"{where}@{k}", out)
            continue
        if isinstance(va, (str, bytes)) and isinstance(vb, (str, bytes)):
            sa = va.decode() if isinstance(va, bytes) else va
            sb = vb.decode() if isinstance(vb, bytes) else vb
            if strip_paths(sa) != strip_paths(sb):
                out.append((f"{where}@{k}", f"{sa[:80]!r} vs {sb[:80]!r}"))
            continue
        d = array_diff(va, vb)
        if d:
            out.append((f"{where}@{k}", d))


def h5_diff(pa, pb, label, out):
    with h5py.File(pa, "r") as fa, h5py.File(pb, "r") as fb:
        names_a, names_b = [], []
        fa.visit(names_a.append)
        fb.visit(names_b.append)
        keep = lambda n: not ignored_key(n.rsplit("/", 1)[-1])
        sa, sb = {n for n in names_a if keep(n)}, {n for n in names_b if keep(n)}
        for n in sorted(sa ^ sb):
            out.append((f"{label}:/{n}", "only in " + ("A" if n in sa else "B")))
        attrs_diff(fa, fb, f"{label}:/", out)
        for n in sorted(sa & sb):
            oa, ob = fa[n], fb[n]
            where = f"{label}:/{n}"
            if isinstance(oa, h5py.Dataset) != isinstance(ob, h5py.Dataset):
                out.append((where, "dataset in one, group in the other"))
                continue
            attrs_diff(oa, ob, where, out)
            if isinstance(oa, h5py.Dataset):
                d = array_diff(oa[()], ob[()])
                if d:
                    out.append((where, d))


def files_of(folder):
    found = set()
    for root, _, files in os.walk(folder):
        for f in files:
            rel = os.path.relpath(os.path.join(root, f), folder)
            if f.endswith(".tmp") or f == "run.log":
                continue
            if f.endswith((".h5", ".xdmf")) or f in JSON_FILES:
                found.add(rel)
    return found


def compare(a, b):
    out = []
    if os.path.isfile(a) and os.path.isfile(b):
        h5_diff(a, b, os.path.basename(a), out)
        return out, 1
    fa, fb = files_of(a), files_of(b)
    for f in sorted(fa ^ fb):
        out.append((f, "file only in " + ("A" if f in fa else "B")))
    common = sorted(fa & fb)
    for f in common:
        pa, pb = os.path.join(a, f), os.path.join(b, f)
        if f.endswith(".h5"):
            h5_diff(pa, pb, f, out)
        elif f.endswith(".json"):
            with open(pa) as x, open(pb) as y:
                json_diff(clean_json(json.load(x)), clean_json(json.load(y)), f, out)
        else:
            with open(pa) as x, open(pb) as y:
                if strip_paths(x.read()) != strip_paths(y.read()):
                    out.append((f, "text differs"))
    return out, len(common)


def main(argv):
    global RESUMED
    if len(argv) > 1 and argv[1] == "--resumed":
        RESUMED = True
        argv = argv[:1] + argv[2:]
    if len(argv) != 3 or argv[1] in ("-h", "--help"):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    a, b = argv[1], argv[2]
    for p in (a, b):
        if not os.path.exists(p):
            print(f"same_results: {p}: no such file or folder", file=sys.stderr)
            return 2
    if os.path.isfile(a) != os.path.isfile(b):
        print("same_results: give two folders or two files", file=sys.stderr)
        return 2
    out, files = compare(a, b)
    if not files:
        print(f"same_results: no results files in {a} and {b}", file=sys.stderr)
        return 2
    if not out:
        print(f"identical: {files} files compared ({a} vs {b})")
        return 0
    print(f"DIFFERENT: {len(out)} differences in {files} files compared ({a} vs {b}); the first:")
    for where, what in out[:MAX_LISTED]:
        print(f"  {where}: {what}")
    if len(out) > MAX_LISTED:
        print(f"  ... and {len(out) - MAX_LISTED} more")
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
