#!/usr/bin/python3
"""The emulsion voidage of a bubbling bed: the void fraction of its dense phase, from the fluid
snapshots of a run (results.h5, /fluid/fluid_fraction).

Two-phase theory puts the dense (emulsion) phase of a bubbling bed at about the voidage of the bed
at minimum fluidisation, eps_mf, which the defluidised bed of tools/umf_defluidisation.py shows;
docs/study.md compares the two. Over the snapshots in [--from, --to]:

- the cells of the bed: below --z-max (default: the column's height) and with a fluid fraction
  below --bubble (0.8, a common bubble threshold of CFD-DEM bubble detection): bubbles, the
  freeboard and the splash zone above the bed are above it;
- the emulsion voidage: the mean fluid fraction of those cells (each snapshot, then the time mean and
  the standard deviation over snapshots), and the mode of their histogram (bins of 0.01), the
  dense peak, which the partly filled cells at the bed surface and around bubbles do not shift;
- the bubble fraction: the share of cells below the bed's 99 % height (series bed_height) above
  --bubble.

Usage: tools/emulsion_voidage.py RUN_DIR [--from T] [--to T] [--bubble F] [--z-max Z] [--json FILE]
"""
import argparse
import json
import os
import sys

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("run")
ap.add_argument("--from", dest="t_from", type=float, default=1.0, help="start of the window [s] (default 1)")
ap.add_argument("--to", dest="t_to", type=float, default=None, help="end of the window [s] (default: the run's end)")
ap.add_argument("--bubble", type=float, default=0.8, help="fluid fraction above which a cell is bubble or freeboard")
ap.add_argument("--z-max", type=float, default=None, help="cells below this height only [m]")
ap.add_argument("--json", default=None)
args = ap.parse_args()

path = os.path.join(args.run, "results.h5")
try:
    f = h5py.File(path, "r")
except OSError as e:
    sys.exit(f"emulsion_voidage: {path}: {e}")
with f:
    if "fluid" not in f or "fluid_fraction" not in f["fluid"]:
        sys.exit(f"emulsion_voidage: {path} has no fluid snapshots (/fluid/fluid_fraction)")
    t = f["fluid/time"][:]
    eps = f["fluid/fluid_fraction"]  # (snapshots, z, y, x)
    dz = float(f["fluid"].attrs["cell_size"][2])
    nz = eps.shape[1]
    z = (np.arange(nz) + 0.5) * dz
    st, height = f["series/time"][:], f["series/bed_height"][:]
    t_to = t[-1] if args.t_to is None else args.t_to
    keep = np.nonzero((t >= args.t_from - 1e-9) & (t <= t_to + 1e-9))[0]
    if len(keep) < 2:
        sys.exit(f"emulsion_voidage: {len(keep)} fluid snapshot(s) in [{args.t_from}, {t_to}] s; need 2 or more")
    z_max = np.inf if args.z_max is None else args.z_max
    means, bubbles, dense = [], [], []
    for k in keep:
        field = eps[k]
        below = (z < z_max)[:, None, None] & np.ones_like(field, dtype=bool)
        cells = field[below & (field < args.bubble)]
        if cells.size == 0:
            continue
        means.append(cells.mean())
        dense.append(cells)
        h = np.interp(t[k], st, height)  # the bed's 99 % height at the snapshot
        in_bed = field[(z < min(h, z_max))[:, None, None] & np.ones_like(field, dtype=bool)]
        bubbles.append(float(np.mean(in_bed >= args.bubble)) if in_bed.size else np.nan)
means = np.array(means)
hist, edges = np.histogram(np.concatenate(dense), bins=np.arange(0.0, args.bubble + 0.01, 0.01))
mode = 0.5 * (edges[np.argmax(hist)] + edges[np.argmax(hist) + 1])
out = {
    "run": args.run,
    "window_s": [float(t[keep[0]]), float(t[keep[-1]])],
    "snapshots": int(len(means)),
    "bubble_threshold": args.bubble,
    "emulsion_voidage_mean": float(means.mean()),
    "emulsion_voidage_snapshot_sd": float(means.std(ddof=1)) if len(means) > 1 else None,
    "emulsion_voidage_mode": float(mode),
    "bubble_fraction_below_h99": float(np.nanmean(bubbles)),
}
print(f"{args.run}: {out['snapshots']} snapshots in {out['window_s'][0]:.2f}-{out['window_s'][1]:.2f} s; "
      f"emulsion voidage (cells below {args.bubble}): mean {out['emulsion_voidage_mean']:.3f} "
      f"(s over snapshots {out['emulsion_voidage_snapshot_sd']:.3f}), mode {out['emulsion_voidage_mode']:.3f}; "
      f"bubble fraction below H99 {out['bubble_fraction_below_h99']:.3f}")
if args.json:
    tmp = args.json + ".tmp"
    with open(tmp, "w") as o:
        json.dump(out, o, indent=1)
    os.replace(tmp, args.json)
