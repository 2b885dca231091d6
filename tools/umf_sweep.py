#!/usr/bin/python3
"""Minimum fluidisation velocity from the fixed-bed branch (docs/coupling.md, section 6).

The packed bed of a case is frozen (/particles/frozen true: the settled bed, its packed voidage),
the inflow is ramped to each of a set of velocities and held, and the steady pressure drop
(summary.json mean_pressure_drop_pa, plenum below the inlet to the outlet, averaged over the last
half of each run) is compared with the bed weight over the area, M g / A. U_mf is where the
fixed-bed curve reaches M g / A: a fit dp = a U + b U^2 (the Ergun form) through the points, solved
for dp = M g / A, and, as a check, linear interpolation between the two bracketing points. Only
the gas is computed (the particles do not move), so each velocity is a short run.

Usage:
  tools/umf_sweep.py CASE [--fluidbed BIN] [--out DIR] [--u-over-umf 0.9,1.2,...] [--end 0.04]
                     [--ramp 0.01] [--threads 1] [--set /pointer=value ...] [--json FILE]

Example (AR-1, both Reynolds-number bases of docs/closures.md section 9):
  tools/umf_sweep.py cases/mema2020/ar1.json --out runs/umf_ar1_superficial
  tools/umf_sweep.py cases/mema2020/ar1.json --out runs/umf_ar1_interstitial \\
      --set /hydrodynamics/drag/params/reynolds=interstitial

The velocities are multiples of the case's /fluid/inlet/u_mf (the measured U_mf of the paper).
A run that already finished (summary.json with status finished) is reused.
"""
import argparse
import json
import math
import os
import subprocess
import sys


def run_one(args, u_over_umf, folder):
    summary_file = os.path.join(folder, "summary.json")
    if os.path.exists(summary_file):
        with open(summary_file) as f:
            s = json.load(f)
        if s.get("status") == "finished":
            return s
    cmd = [args.fluidbed, "run", args.case, "--out", folder, "--threads", str(args.threads),
           "--set", "/particles/frozen=true",
           "--set", "/time/end=%r" % args.end,
           "--set", "/fluid/inlet/ramp_time=%r" % args.ramp,
           "--set", "/fluid/inlet/u_over_umf=%r" % u_over_umf,
           "--set", "/output/snapshot_interval=%r" % args.end,
           "--set", "/output/checkpoint_interval=%r" % args.end,
           "--set", "/output/series_interval=%r" % (args.end / 20),
           "--set", "/analysis/mixing=null"]
    for s in args.set:
        cmd += ["--set", s]
    log = open(folder + ".log", "w")
    r = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit("umf_sweep: %s failed (exit %d); see %s.log" % (" ".join(cmd), r.returncode, folder))
    with open(summary_file) as f:
        return json.load(f)


def fit_ergun_form(us, dps):
    """Least squares dp = a U + b U^2 (through the origin)."""
    s11 = sum(u * u for u in us)
    s12 = sum(u ** 3 for u in us)
    s22 = sum(u ** 4 for u in us)
    r1 = sum(u * p for u, p in zip(us, dps))
    r2 = sum(u * u * p for u, p in zip(us, dps))
    det = s11 * s22 - s12 * s12
    return (r1 * s22 - r2 * s12) / det, (s11 * r2 - s12 * r1) / det


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("case")
    ap.add_argument("--fluidbed", default=os.environ.get("FLUIDBED", "build/fluidbed"))
    ap.add_argument("--out", default=None)
    ap.add_argument("--u-over-umf", default="0.9,1.2,1.5,1.8,2.1,2.4")
    ap.add_argument("--end", type=float, default=0.04, help="simulated time per velocity [s]")
    ap.add_argument("--ramp", type=float, default=0.01, help="inlet ramp [s]")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--set", action="append", default=[], help="extra /pointer=value overrides")
    ap.add_argument("--json", default=None, help="also write the table as JSON")
    args = ap.parse_args()
    if not os.path.exists(args.fluidbed):
        sys.exit("umf_sweep: --fluidbed %s: no such file (build it, or set FLUIDBED)" % args.fluidbed)
    if args.end <= 2 * args.ramp:
        sys.exit("umf_sweep: --end %g must exceed twice --ramp %g (the mean is over the last half)" % (args.end, args.ramp))
    try:
        ratios = [float(x) for x in args.u_over_umf.split(",")]
    except ValueError:
        sys.exit("umf_sweep: --u-over-umf: expected numbers separated by commas, got '%s'" % args.u_over_umf)
    out = args.out or os.path.join("runs", "umf_" + os.path.splitext(os.path.basename(args.case))[0])
    os.makedirs(out, exist_ok=True)

    rows = []
    for x in ratios:
        s = run_one(args, x, os.path.join(out, "u%.3f" % x))
        rows.append({"u_over_umf": x, "u_m_s": s["inlet_superficial_velocity_m_s"],
                     "pressure_drop_pa": s["mean_pressure_drop_pa"], "bed_weight_pa": s["bed_weight_pressure_pa"],
                     "wall_time_s": s["wall_time_s"], "bed_height_m": s.get("bed_height_m")})
    weight = rows[0]["bed_weight_pa"]
    us = [r["u_m_s"] for r in rows]
    dps = [r["pressure_drop_pa"] for r in rows]
    a, b = fit_ergun_form(us, dps)
    umf_fit = (-a + math.sqrt(a * a + 4 * b * weight)) / (2 * b) if b > 0 else weight / a
    umf_interp = None
    for (u0, p0), (u1, p1) in zip(zip(us, dps), list(zip(us, dps))[1:]):
        if (p0 - weight) * (p1 - weight) <= 0 and p1 != p0:
            umf_interp = u0 + (weight - p0) * (u1 - u0) / (p1 - p0)
    worst_fit = max(abs(a * u + b * u * u - p) / p for u, p in zip(us, dps))

    print("case %s %s" % (args.case, " ".join(args.set)))
    print("bed weight over area M g / A = %.1f Pa; bed height %.4f m" % (weight, rows[0]["bed_height_m"] or float("nan")))
    print("%10s %10s %14s %10s %10s" % ("U/U_mf", "U [m/s]", "dp [Pa]", "dp/(Mg/A)", "wall [s]"))
    for r in rows:
        print("%10.3f %10.4f %14.2f %10.4f %10.1f" % (r["u_over_umf"], r["u_m_s"], r["pressure_drop_pa"],
                                                  r["pressure_drop_pa"] / weight, r["wall_time_s"]))
    print("fit dp = %.5g U + %.5g U^2 (largest misfit %.2g %%)" % (a, b, 100 * worst_fit))
    print("U_mf = %.4f m/s (fit)%s" % (umf_fit, "" if umf_interp is None else ", %.4f m/s (linear between the bracketing points)" % umf_interp))
    if umf_interp is None:
        print("note: no two velocities bracket M g / A; the fit extrapolates")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"case": args.case, "set": args.set, "rows": rows, "bed_weight_pa": weight,
                       "fit": {"a": a, "b": b, "max_relative_misfit": worst_fit},
                       "u_mf_fit_m_s": umf_fit, "u_mf_interpolated_m_s": umf_interp}, f, indent=1)


if __name__ == "__main__":
    main()
