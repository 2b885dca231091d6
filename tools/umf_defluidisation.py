#!/usr/bin/python3
"""Minimum fluidisation velocity from the defluidisation branch of a run, as experiments take it.

The run fluidises its bed and then lowers the inlet slowly (an /fluid/inlet/schedule that falls
linearly, e.g. [[0, 0], [0.5, 1], [1.5, 1], [4.5, 0.3]]). On the way down the pressure drop stays at
the bed weight while the bed is fluidised and falls with the velocity once it has settled into a
fixed bed. U_mf is where the two branches meet, as experiments read it: the fixed-bed branch (a straight
line dp = a + b U fitted to the points of the descent with dp between FIXED_ABOVE and FIXED_BELOW
x M g/A at the end of the descent) crossed with the fluidised plateau (the mean dp of the points
just before it, up to PLATEAU_SPAN times the velocity of the last fluidised point). The emulsion
voidage of the bubbling bed is not read here (see docs/study.md).

The series of results.h5 is binned in time (default 0.05 s) and each bin's mean inlet velocity
and pressure drop is one point; the gas needs about 0.1 s to follow a change, so the descent must
be slow against that (the rate is printed). On a synthetic descent (the same schedule, a
quadratic fixed-bed curve, noise of 2 % of M g/A, true U_mf 1.60 m/s) it reads 1.607 m/s.

Usage: tools/umf_defluidisation.py RUN_DIR [--from T] [--bin S] [--fixed-above F] [--fixed-below F]
                                    [--plateau-span P] [--json FILE]
"""
import argparse
import json
import os
import sys

import h5py
import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("run")
ap.add_argument("--from", dest="t_from", type=float, default=None,
                help="start of the descent [s] (default: where the inlet starts to fall)")
ap.add_argument("--bin", type=float, default=0.05)
ap.add_argument("--fixed-below", type=float, default=0.9)
ap.add_argument("--fixed-above", type=float, default=0.5)
ap.add_argument("--plateau-span", type=float, default=1.25)
ap.add_argument("--json", default=None)
args = ap.parse_args()

path = os.path.join(args.run, "results.h5")
try:
    f = h5py.File(path, "r")
except OSError as e:
    sys.exit(f"umf_defluidisation: {path}: not a readable results file ({e})")
with f:
    t = f["series/time"][()]
    u = f["series/inlet_velocity"][()]
    dp = f["series/pressure_drop"][()]
summary = json.load(open(os.path.join(args.run, "summary.json")))
weight = summary["bed_weight_pressure_pa"]

peak = np.argmax(u)
falling = np.where((np.arange(len(u)) > peak) & (np.diff(u, prepend=u[0]) < 0))[0]
if args.t_from is None:
    if len(falling) == 0:
        sys.exit("umf_defluidisation: the inlet never falls in this run; give --from")
    args.t_from = t[falling[0]]
sel = t >= args.t_from
if sel.sum() < 10:
    sys.exit(f"umf_defluidisation: fewer than 10 samples after t = {args.t_from} s")
edges = np.arange(args.t_from, t[sel][-1] + 1e-12, args.bin)
points = []
for a, b in zip(edges[:-1], edges[1:]):
    m = (t >= a) & (t < b)
    if m.sum() >= 2:
        points.append((float(np.mean(u[m])), float(np.mean(dp[m])), float(0.5 * (a + b))))
pts = np.array(points)
rate = np.polyfit(t[sel], u[sel], 1)[0]
# The fixed bed is the run of points at the end of the descent that stay below FIXED_BELOW x M g/A
# (a bubbling bed dips below it too, so the points are taken from the end backwards); the plateau
# is the fluidised points just before, with U up to PLATEAU_SPAN times the last fluidised one.
below = pts[:, 1] < args.fixed_below * weight
k = len(pts)
while k > 0 and below[k - 1]:
    k -= 1
if k == 0:
    sys.exit(f"umf_defluidisation: the pressure drop never reaches {args.fixed_below} M g/A in the descent")
tail = pts[k:]
fixed = tail[tail[:, 1] > args.fixed_above * weight]
if len(fixed) < 3:
    sys.exit(f"umf_defluidisation: fewer than 3 points between {args.fixed_above} and {args.fixed_below} M g/A at "
             "the end of the descent: it does not reach the fixed bed")
b, a = np.polyfit(fixed[:, 0], fixed[:, 1], 1)  # dp = a + b U
head = pts[:k]
plateau = head[head[:, 0] <= args.plateau_span * head[-1, 0]]
if len(plateau) < 3:
    sys.exit("umf_defluidisation: fewer than 3 fluidised points before the fixed-bed branch")
dp_plateau = float(np.mean(plateau[:, 1]))
umf = float((dp_plateau - a) / b)
out = {"run": args.run, "descent_from_s": float(args.t_from), "descent_rate_m_s2": float(rate),
       "bed_weight_pressure_pa": weight, "plateau_dp_pa": dp_plateau, "plateau_over_weight": dp_plateau / weight,
       "fixed_bed_line_pa": [float(a), float(b)], "fixed_points": len(fixed), "plateau_points": len(plateau),
       "u_mf_m_s": umf, "points": [{"u_m_s": p[0], "dp_pa": p[1], "t_s": p[2]} for p in points]}
print(f"descent from t = {args.t_from:.3g} s at {rate:.3g} m/s per s; M g/A = {weight:.1f} Pa")
print("    t [s]    U [m/s]    dp [Pa]   dp/(Mg/A)")
for p in points:
    print(f"  {p[2]:7.3f}  {p[0]:9.4f}  {p[1]:9.1f}  {p[1] / weight:9.3f}")
print(f"fluidised plateau {dp_plateau:.1f} Pa ({dp_plateau / weight:.3f} M g/A, {len(plateau)} points); "
      f"fixed-bed branch dp = {a:.1f} + {b:.1f} U ({len(fixed)} points)")
print(f"U_mf (defluidisation) = {umf:.4f} m/s")
if args.json:
    with open(args.json, "w") as fh:
        json.dump(out, fh, indent=1)
