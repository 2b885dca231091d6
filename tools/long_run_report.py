#!/usr/bin/python3
"""What the monitors saw over a long run (docs/stability.md, The long run): per block of simulated
time the mean and spread of the pressure drop, the bed height, and the largest overlap, particle
speed, face CFL number and gas mass-balance error; whether every series stayed finite, whether a
particle left the column, and whether the mean pressure drop drifts (the slope of the block means
against time, with its standard error).

  tools/long_run_report.py RUN [--from T0] [--block B] [--json FILE] [--plot FILE]

--from: the start of the statistics (default 2 s: after the study's start-up); --block: the block
length (default 1 s). A series that a resumed run's earlier build did not write is NaN up to the
resume (docs/outputs.md); it is checked from its first finite sample on, and the report says from
when. Exit 0 with the report, 1 when the folder cannot be read or the window holds no block.
"""
import argparse
import json
import math
import os
import sys

MONITORS = [("max_overlap_over_d", "largest overlap / d"), ("max_speed", "largest speed [m/s]"),
            ("max_cfl", "largest CFL"), ("mass_balance_error", "largest mass-balance error")]


def fit_slope(x, y):
    """Least-squares slope of y on x and its standard error (NaN with fewer than 3 points)."""
    n = len(x)
    if n < 3:
        return float("nan"), float("nan")
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    slope = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sxx
    resid = [b - my - slope * (a - mx) for a, b in zip(x, y)]
    se = math.sqrt(sum(r * r for r in resid) / (n - 2) / sxx)
    return slope, se


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run")
    parser.add_argument("--from", dest="t0", type=float, default=2.0)
    parser.add_argument("--block", type=float, default=1.0)
    parser.add_argument("--json")
    parser.add_argument("--plot")
    a = parser.parse_args()
    try:
        import h5py
        import numpy as np
    except ImportError as e:
        sys.exit("long_run_report: %s (Debian: apt-get install python3-numpy python3-h5py; tools/setup.sh)" % e)
    try:
        with open(os.path.join(a.run, "summary.json")) as f:
            summary = json.load(f)
        with h5py.File(os.path.join(a.run, "results.h5"), "r") as f:
            s = {k: f["series"][k][()] for k in f["series"].keys() if f["series"][k].ndim == 1}
            counts = [f["particles/id"].shape[1]] if "particles/id" in f and f["particles/id"].ndim == 2 else []
            if "particles/time" in f:
                snaps = f["particles/time"][()]
    except (OSError, KeyError, ValueError) as e:
        sys.exit("long_run_report: %s: %s" % (a.run, e))
    t = s["time"]
    weight = summary.get("bed_weight_pressure_pa")
    edges = np.arange(a.t0, t[-1] + 1e-9, a.block)
    if len(edges) < 2:
        sys.exit("long_run_report: no block of %g s in %g..%g s" % (a.block, a.t0, t[-1]))

    # finiteness, from each series' first finite sample on (earlier builds wrote NaN)
    recorded_from, not_finite = {}, []
    for k, v in s.items():
        finite = np.isfinite(v)
        if not finite.any():
            continue
        first = int(np.argmax(finite))
        recorded_from[k] = float(t[first])
        if not finite[first:].all():
            not_finite.append((k, float(t[first + int(np.argmin(finite[first:]))])))

    blocks = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        m = (t > lo + 1e-12) & (t <= hi + 1e-12)
        if not m.any():
            continue
        b = {"from_s": float(lo), "to_s": float(hi), "pressure_drop_mean_pa": float(np.mean(s["pressure_drop"][m])),
             "pressure_drop_std_pa": float(np.std(s["pressure_drop"][m])),
             "bed_height_mean_m": float(np.mean(s["bed_height"][m])),
             "particles_outside_max": int(np.max(s["particles_outside"][m]))}
        if "lid_contact_starts" in s:
            i0 = max(int(np.argmax(m)) - 1, 0)
            i1 = int(np.nonzero(m)[0][-1])
            b["lid_contact_starts_per_s"] = float((s["lid_contact_starts"][i1] - s["lid_contact_starts"][i0]) / (t[i1] - t[i0]))
        for k, _ in MONITORS:
            if k in s and np.isfinite(s[k][m]).any():
                b[k + "_max"] = float(np.nanmax(s[k][m]))
        blocks.append(b)

    x = [0.5 * (b["from_s"] + b["to_s"]) for b in blocks]
    y = [b["pressure_drop_mean_pa"] for b in blocks]
    slope, se = fit_slope(x, y)
    span = x[-1] - x[0] if len(x) > 1 else 0.0
    report = {
        "run": a.run, "simulated_s": float(t[-1]), "status": summary.get("status"), "from_s": a.t0, "block_s": a.block,
        "bed_weight_pressure_pa": weight, "blocks": blocks,
        "pressure_drop_mean_pa": float(np.mean(y)), "pressure_drop_block_std_pa": float(np.std(y, ddof=1)) if len(y) > 1 else None,
        "pressure_drop_slope_pa_per_s": slope, "pressure_drop_slope_standard_error": se,
        "pressure_drop_drift_within_2_se": bool(abs(slope) <= 2 * se) if math.isfinite(se) else None,
        "particles_outside_max": max(b["particles_outside_max"] for b in blocks),
        "particles_per_snapshot": counts, "series_not_finite": not_finite,
        "series_recorded_from_s": {k: v for k, v in recorded_from.items() if v > t[0] + 1e-12},
    }
    for k, _ in MONITORS:
        vals = [b[k + "_max"] for b in blocks if k + "_max" in b]
        if vals:
            report[k + "_max"] = max(vals)

    print("%s: %g s simulated (%s); blocks of %g s from %g s; bed weight M g/A = %s Pa" % (
        a.run, t[-1], summary.get("status"), a.block, a.t0, "%.1f" % weight if weight else "?"))
    cols = [c for c in ("lid_contact_starts_per_s",) if c in blocks[0]] + [k + "_max" for k, _ in MONITORS if k + "_max" in report]
    print("| block [s] | Δp [Pa] | σ Δp [Pa] | Δp / (M g/A) | H99 [m] | outside | " + " | ".join(cols) + " |")
    print("|" + "---|" * (6 + len(cols)))
    for b in blocks:
        print("| %.1f–%.1f | %.1f | %.1f | %s | %.3f | %d | %s |" % (
            b["from_s"], b["to_s"], b["pressure_drop_mean_pa"], b["pressure_drop_std_pa"],
            "%.3f" % (b["pressure_drop_mean_pa"] / weight) if weight else "?", b["bed_height_mean_m"],
            b["particles_outside_max"], " | ".join("%.3g" % b[c] if c in b else "—" for c in cols)))
    print("mean Δp %.1f Pa over %d blocks (block-to-block s %.1f Pa); slope %+.2f ± %.2f Pa/s (%s), %+.1f Pa over %.0f s" % (
        report["pressure_drop_mean_pa"], len(blocks), report["pressure_drop_block_std_pa"] or float("nan"), slope, se,
        "within 2 standard errors of 0" if report["pressure_drop_drift_within_2_se"] else "a drift", slope * span, span))
    print("particles outside at most %d; particles per snapshot: %s; not finite: %s" % (
        report["particles_outside_max"], counts or "?", not_finite or "none"))
    if report["series_recorded_from_s"]:
        print("recorded only from: " + ", ".join("%s %.2f s" % kv for kv in sorted(report["series_recorded_from_s"].items())))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(report, f, indent=1)
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(4, 1, figsize=(8, 9), sharex=True)
        ax[0].plot(t, s["pressure_drop"], lw=0.3, color="0.6")
        ax[0].step([b["from_s"] for b in blocks] + [blocks[-1]["to_s"]], y + [y[-1]], where="post", color="C0", label="block mean")
        if weight:
            ax[0].axhline(weight, color="k", ls="--", lw=0.8, label="M g / A")
        ax[0].set_ylabel("Δp [Pa]")
        ax[0].legend(loc="upper right", fontsize=8)
        ax[1].plot(t, s["bed_height"], lw=0.5)
        ax[1].set_ylabel("H99 [m]")
        if "max_overlap_over_d" in s:
            ax[2].plot(t, s["max_overlap_over_d"], lw=0.5)
        ax[2].set_ylabel("largest overlap / d")
        if "max_speed" in s:
            ax[3].plot(t, s["max_speed"], lw=0.5)
        ax[3].set_ylabel("largest speed [m/s]")
        ax[3].set_xlabel("t [s]")
        fig.suptitle(os.path.basename(os.path.normpath(a.run)))
        fig.tight_layout()
        fig.savefig(a.plot, dpi=110)


if __name__ == "__main__":
    main()
