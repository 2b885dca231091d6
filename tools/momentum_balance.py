#!/usr/bin/python3
"""momentum_balance.py RUN [--from T0] [--to T1] [--json]: the vertical momentum balance of the
particles of a coupled run over a window (issue 12 item 10, docs/study.md "The pressure drop").

Means over the series samples in [T0, T1] (default: the second half of the run) of

  Δp·A                  the bed pressure drop (series pressure_drop) times the cross-section
  M g                   the bed weight
  F_gas                 drag + pressure force (+ lift) of the gas on the particles, z (series)
  F_side, F_floor       the side walls' and the floor's force on the particles, z
  F_lid                 the lid's force on the particles, z (= -lid_force)
  dP/dt                 the particles' momentum change, from the first and last particle snapshot
                        in the window (sum m v_z)

and the residual of  dP/dt = F_gas + F_side + F_floor + F_lid - M g.  The wall forces are sampled
at single DEM steps, so their means carry the sampling noise of the contacts: the report gives the
standard error of each mean. Uses h5py and numpy (Debian's, /usr/bin/python3).
"""
import argparse
import json
import math
import os
import sys

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="a results folder of a coupled run")
    ap.add_argument("--from", dest="t0", type=float, default=None)
    ap.add_argument("--to", dest="t1", type=float, default=None)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    path = os.path.join(a.run, "results.h5")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        print("error: %s: %s" % (path, e), file=sys.stderr)
        return 2
    with f:
        s = f["series"]
        for key in ("side_wall_force", "floor_force", "drag_force", "pressure_force"):
            if key not in s:
                print("error: %s: no series %s (a DEM-only run, or one made before the wall forces were written)"
                      % (path, key), file=sys.stderr)
                return 2
        t = s["time"][:]
        t0 = a.t0 if a.t0 is not None else 0.5 * t[-1]
        t1 = a.t1 if a.t1 is not None else t[-1]
        w = (t >= t0) & (t <= t1)
        if w.sum() < 2:
            print("error: fewer than two series samples in [%g, %g] s" % (t0, t1), file=sys.stderr)
            return 2
        p = f["particles"]
        mass = float(p.attrs["mass"]) if "mass" in p.attrs else None
        count = int(p.attrs["count"])
        L = [float(x) for x in p.attrs["domain_size"]]
        case = json.loads(f.attrs["case"]) if "case" in f.attrs else {}
        g = np.linalg.norm(case.get("gravity", [0, 0, -9.81]))
        area = L[0] * L[1]
        M = mass * count

        def mean(name, col=None, sign=1.0):
            v = s[name][:][w]
            if col is not None:
                v = v[:, col]
            v = sign * v
            return float(np.mean(v)), float(np.std(v, ddof=1) / math.sqrt(len(v)))

        dp, dp_se = mean("pressure_drop")
        drag, drag_se = mean("drag_force", 2)
        press, press_se = mean("pressure_force", 2)
        lift = mean("lift_force", 2)[0] if "lift_force" in s else 0.0
        side, side_se = mean("side_wall_force", 2)
        floor, floor_se = mean("floor_force", 2)
        lid, lid_se = mean("lid_force", None, -1.0) if "lid_force" in s else (0.0, 0.0)
        # particle momentum from the snapshots at the window's ends
        tp = p["time"][:]
        ks = [k for k in range(len(tp)) if t0 <= tp[k] <= t1]
        dPdt = None
        if len(ks) >= 2:
            P = [mass * float(np.sum(p["velocity"][k][:, 2])) for k in (ks[0], ks[-1])]
            dPdt = (P[1] - P[0]) / (tp[ks[-1]] - tp[ks[0]])
        gas = drag + press + lift
        residual = (dPdt or 0.0) - (gas + side + floor + lid - M * g)
    out = {
        "run": a.run, "window_s": [t0, t1], "samples": int(w.sum()),
        "weight_n": M * g, "pressure_drop_times_area_n": dp * area, "pressure_drop_times_area_se_n": dp_se * area,
        "pressure_drop_over_weight": dp * area / (M * g),
        "gas_force_n": gas, "drag_n": drag, "pressure_force_n": press, "lift_n": lift,
        "gas_force_se_n": math.hypot(drag_se, press_se),
        "side_wall_force_n": side, "side_wall_force_se_n": side_se,
        "floor_force_n": floor, "floor_force_se_n": floor_se, "lid_force_on_particles_n": lid,
        "momentum_change_n": dPdt, "residual_n": residual,
    }
    if a.json:
        print(json.dumps(out, indent=2))
        return 0
    W = M * g
    print("momentum balance of %s over %.3g-%.3g s (%d samples), z, in N and as a fraction of M g = %.4g N"
          % (a.run, t0, t1, w.sum(), W))
    rows = [("dp A", dp * area, dp_se * area), ("F_gas (drag + pressure + lift)", gas, math.hypot(drag_se, press_se)),
            ("  drag", drag, drag_se), ("  pressure force", press, press_se),
            ("F_side walls", side, side_se), ("F_floor", floor, floor_se), ("F_lid", lid, lid_se)]
    for name, v, se in rows:
        print("  %-32s %10.4g  (%+.4f M g)  +- %.2g" % (name, v, v / W, se))
    if dPdt is not None:
        print("  %-32s %10.4g  (%+.4f M g)" % ("dP/dt (snapshots)", dPdt, dPdt / W))
    print("  %-32s %10.4g  (%+.4f M g)" % ("residual", residual, residual / W))
    return 0


if __name__ == "__main__":
    sys.exit(main())
