#!/usr/bin/python3
"""What a start-up does to a bed: plug height, lid contacts and pressure-drop overshoot, one table
row per results folder (docs/study.md, Start-up).

  tools/startup_report.py RUN [RUN ...] [--after T]

Per run, from results.h5 and summary.json (docs/outputs.md):
  start-up          the inlet's schedule as the log states it (ramp, hold, schedule)
  H99 max [m]       the largest `bed_height` (99 % quantile of the centre heights) of the series, and when
  top max [m]       the highest particle top (centre + radius, rods + half segment) over the snapshots
  lid starts        lid contacts that began (`lid_contact_starts`): all, and after T (default 1 s)
  lid peak / Mg     the largest upward force on the lid of a DEM step over the bed weight (summary `lid`)
  dp lift / (Mg/A)  the largest series `pressure_drop` over the bed weight per area while the bed rises
                    (up to the time of H99 max: the start-up overshoot), and when
  dp peak / (Mg/A)  the same over the whole run (later peaks: a plug or slug falling back), and when
  outside max       the most particles above the column at a sample (open top)
The series must be dense enough to see the peaks: the runs of docs/study.md sample every 1 ms
(--set /output/series_interval=0.001).
"""
import argparse
import json
import os
import re
import sys


def inlet_text(run):
    try:
        with open(os.path.join(run, "run.log")) as f:
            for line in f:
                m = re.search(r"superficial \((.*?)\)(;|$)", line)
                if "pipeline: every coupling step: fluid:" in line and m:
                    return m.group(1)
    except OSError:
        pass
    return "?"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--after", type=float, default=1.0, help="count lid contacts after this time [s]")
    a = ap.parse_args()
    try:
        import h5py
        import numpy as np
    except ImportError as e:
        sys.exit("startup_report: %s (Debian: apt-get install python3-numpy python3-h5py)" % e)
    print("| run | start-up | H99 max [m] (t [s]) | top max [m] | lid starts (after %g s) | lid peak / M g | "
          "Δp lift / (M g/A) (t [s]) | Δp peak / (M g/A) (t [s]) | outside max | t end [s] |" % a.after)
    print("|---|---|---|---|---|---|---|---|---|---|")
    for run in a.runs:
        with open(os.path.join(run, "summary.json")) as f:
            s = json.load(f)
        with open(os.path.join(run, "case.json")) as f:
            case = json.load(f)
        weight = s.get("bed_weight_pressure_pa")
        with h5py.File(os.path.join(run, "results.h5"), "r") as f:
            ser = f["series"]
            t = ser["time"][()]
            h = ser["bed_height"][()]
            dp = ser["pressure_drop"][()]
            out = ser["particles_outside"][()]
            starts = ser["lid_contact_starts"][()] if "lid_contact_starts" in ser else None
            pos = f["particles/position"]
            radius = 0.5 * case["particles"]["diameter"]
            half = 0.5 * (case["particles"].get("length", 2 * radius) - 2 * radius)
            top = 0.0
            for k in range(pos.shape[0]):
                z = pos[k, :, 2]
                if half > 0:
                    z = z + half * np.abs(f["particles/axis"][k, :, 2])
                top = max(top, float(np.max(z)) + radius)
        ih, idp = int(np.argmax(h)), int(np.nanargmax(dp))
        ilift = int(np.nanargmax(dp[: ih + 1]))
        lid = s.get("lid")
        if starts is not None:
            after = int(starts[-1] - np.interp(a.after, t, starts)) if t[-1] > a.after else 0
            lid_text = "%d (%d)" % (int(starts[-1]), after)
            peak = "%.3f" % lid["peak_force_over_weight"] if lid and lid.get("peak_force_over_weight") is not None else "?"
        else:
            lid_text, peak = "open top", "—"
        ratio = (lambda k: "%.2f" % (dp[k] / weight)) if weight else (lambda k: "?")
        print("| %s | %s | %.3f (%.2f) | %.3f | %s | %s | %s (%.3f) | %s (%.3f) | %d | %g |" % (
            os.path.basename(os.path.normpath(run)), inlet_text(run), h[ih], t[ih], top, lid_text, peak,
            ratio(ilift), t[ilift], ratio(idp), t[idp], int(np.max(out)), t[-1]))


if __name__ == "__main__":
    main()
