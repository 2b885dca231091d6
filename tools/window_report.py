#!/usr/bin/python3
"""Averages of one results folder over time windows: pressure drop against the bed weight, bed
height, particles outside, and where the wall time went (DEM, fluid, interpolation, deposition,
closures), from the series of results.h5 (docs/outputs.md).

  tools/window_report.py RUN [--from T0] [--to T1] [--windows W]

--from/--to bound the window (default: the last half of what the run simulated); --windows W
also splits it into W equal sub-windows, to see whether the mean has settled. Last line: the
particles' momentum change over the window, the part of mean(Δp) − M g/A that slugs crossing the
window's ends account for. The bed weight
M g / A comes from summary.json. Pressure drop: the series `pressure_drop` (p' plenum minus
outlet, docs/design.md §5), sampled every series interval; summary.json's mean_pressure_drop_pa
averages every fluid step of the last half instead, so the two differ slightly.
"""
import argparse
import json
import os
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run")
    parser.add_argument("--from", dest="t0", type=float)
    parser.add_argument("--to", dest="t1", type=float)
    parser.add_argument("--windows", type=int, default=1)
    a = parser.parse_args()
    try:
        import h5py
        import numpy as np
    except ImportError as e:
        sys.exit("window_report: %s (Debian: apt-get install python3-numpy python3-h5py; tools/setup.sh)" % e)

    with open(os.path.join(a.run, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(a.run, "case.json")) as f:
        case = json.load(f)
    with h5py.File(os.path.join(a.run, "results.h5"), "r") as f:
        s = {k: f["series"][k][()] for k in f["series"].keys()}
    t = s["time"]
    t0 = a.t0 if a.t0 is not None else 0.5 * t[-1]
    t1 = a.t1 if a.t1 is not None else t[-1]
    if not (t[0] <= t0 < t1 <= t[-1] + 1e-12):
        sys.exit("window_report: window %g..%g s outside the run's series %g..%g s" % (t0, t1, t[0], t[-1]))
    weight = summary.get("bed_weight_pressure_pa")
    stages = [k[len("wall_time_"):] for k in s if k.startswith("wall_time_")]

    print("%s: %g s simulated (%s); bed weight M g/A = %s Pa" % (a.run, t[-1], summary.get("status"),
                                                                  "%.1f" % weight if weight else "?"))
    head = "| window [s] | Δp [Pa] | Δp / (M g/A) − 1 | H (99 %%) [m] | outside | sim s per wall h | non-DEM / DEM | %s |"
    print(head % " | ".join(stages))
    print("|" + "---|" * (7 + len(stages)))
    edges = np.linspace(t0, t1, a.windows + 1) if a.windows > 1 else [t0, t1]
    rows = list(zip(edges[:-1], edges[1:])) + ([(t0, t1)] if a.windows > 1 else [])
    for lo, hi in rows:
        m = (t > lo + 1e-12) & (t <= hi + 1e-12)
        if not m.any():
            continue
        i0 = max(int(np.argmax(m)) - 1, 0)
        i1 = int(np.nonzero(m)[0][-1])
        dp = float(np.mean(s["pressure_drop"][m]))
        rel = "%+.2f %%" % (100 * (dp / weight - 1)) if weight else "?"
        spent = {k: float(s["wall_time_" + k][i1] - s["wall_time_" + k][i0]) for k in stages}
        wall = sum(spent.values())
        rate = 3600 * (t[i1] - t[i0]) / wall if wall > 0 else float("nan")
        non_dem = sum(v for k, v in spent.items() if k in ("fluid", "interpolation", "deposition", "closures"))
        ratio = non_dem / spent["dem"] if spent.get("dem") else float("nan")
        split = " | ".join("%.0f s" % spent[k] for k in stages)
        print("| %.2f–%.2f | %.1f | %s | %.3f | %d | %.2f | %.1f %% | %s |" % (
            lo, hi, dp, rel, float(np.mean(s["bed_height"][m])), int(s["particles_outside"][i1]), rate, 100 * ratio, split))
    # Momentum balance of the particles over the window: mean(Δp) A - M g = [P_z(t1) - P_z(t0)] / T
    # + wall and floor forces (the gas momentum is negligible). The first term, from the particle
    # snapshots at the window ends, says how far a window's mean may differ from M g / A even
    # with nothing wrong: slugs carry momentum across the ends.
    mass = summary.get("total_particle_mass_kg")
    size = case.get("domain", {}).get("size")
    with h5py.File(os.path.join(a.run, "results.h5"), "r") as f:
        if mass and size and weight and "particles" in f and "velocity" in f["particles"]:
            ts = f["particles/time"][()]
            k0, k1 = int(np.argmin(abs(ts - t0))), int(np.argmin(abs(ts - t1)))
            if k1 > k0:
                m = mass / f["particles/velocity"].shape[1]
                pz = [m * float(np.sum(f["particles/velocity"][k, :, 2])) for k in (k0, k1)]
                term = (pz[1] - pz[0]) / (ts[k1] - ts[k0]) / (size[0] * size[1])
                print("particle momentum over %.2f–%.2f s: P_z %.3f -> %.3f kg m/s, (ΔP_z / T) / A = %+.1f Pa (%+.2f %% of M g/A)"
                      % (ts[k0], ts[k1], pz[0], pz[1], term, 100 * term / weight))

if __name__ == "__main__":
    main()
