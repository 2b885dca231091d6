#!/usr/bin/python3
"""The plots of a `fluidbed compare` folder (docs/study.md), written to OUT/plots/:

  mixing_entropy.png      mixing entropy against time, one panel per case (Fig. 2)
  t95.png                 t95 against U/U_mf, one line per case (Fig. 4)
  void_fraction.png       void-fraction histograms of the cells below z = 0.3 m (Fig. 7; runs with a fluid)
  side_views/<run>.png    side views coloured by initial layer at six instants (Figs. 5, 6)
  <name>.png              each figure of the sweep file's "figures" (e.g. Figs. 3, 7, 8, 9)
  accuracy_pareto.png     speed-up against the worst deviation in noise units (OUT/accuracy.json, docs/accuracy.md)
  stability_map.png       for a `fluidbed stress` folder (OUT/stability.json, docs/stability.md): the map alone

Usage: /usr/bin/python3 tools/plots/plot_sweep.py OUT   (fluidbed compare runs it after the table)
Runs without results.h5 (not started, or failed before the first snapshot) are left out.
Exit status 0, 1 on an error, 3 when numpy, h5py or matplotlib is missing.
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fluidbed_plots as fp  # noqa: E402


def select(runs, spec):
    if "runs" in spec:
        return [r for r in runs if r.name in spec["runs"]]
    chosen = [r for r in runs if "cases" not in spec or r.case in spec["cases"]]
    if "u_over_umf" in spec:
        chosen = [r for r in chosen if r.u is not None and any(abs(r.u - u) <= 1e-9 * max(1.0, abs(u))
                                                                for u in spec["u_over_umf"])]
    if "cases" in spec:  # the cases' order in the figure: the order the figure lists them
        chosen.sort(key=lambda r: spec["cases"].index(r.case))
    return chosen


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", help="the folder of a fluidbed compare (holds compare.json)")
    args = parser.parse_args()
    fp.require_packages()
    index = os.path.join(args.out, "compare.json")
    try:
        with open(index) as f:
            doc = json.load(f)
    except (OSError, ValueError) as e:
        print("error: %s: %s (run fluidbed compare first)" % (index, e), file=sys.stderr)
        return 1
    runs = []
    for row in doc["runs"]:
        if os.path.isfile(os.path.join(row["dir"], "results.h5")):
            runs.append(fp.Run(row["dir"], name=row["run"], case=row["case"], u_over_umf=row.get("u_over_umf"),
                               status=row.get("status")))
    plots = os.path.join(args.out, "plots")
    stability = os.path.join(args.out, "stability.json")
    if os.path.isfile(stability):  # a stress map: its variants' own figures would say nothing
        with open(stability) as f:
            stress = json.load(f)
        fp.stability_figure(stress, os.path.join(plots, "stability_map.png"),
                            title="Stability map of %s" % os.path.basename(stress["case"]))
        return 0
    if not runs:
        print("plots: no run has results yet; nothing to plot", file=sys.stderr)
        return 0
    title = doc["sweep"].get("name")
    fp.entropy_panels(runs, os.path.join(plots, "mixing_entropy.png"), title="%s: mixing entropy" % title)
    fp.t95_figure(runs, os.path.join(plots, "t95.png"))
    fp.void_fraction_figure(runs, os.path.join(plots, "void_fraction.png"))
    for r in runs:
        fp.side_view_figure([r], os.path.join(plots, "side_views", r.name + ".png"))
    accuracy = os.path.join(args.out, "accuracy.json")
    if os.path.isfile(accuracy):
        with open(accuracy) as f:
            fp.pareto_figure(json.load(f), os.path.join(plots, "accuracy_pareto.png"),
                             title="%s: run time against error" % title)
    for name, spec in doc.get("figures", {}).items():
        chosen = select(runs, spec)
        path = os.path.join(plots, name + ".png")
        if not chosen:
            print("figure %s: none of its runs has results yet; not made" % name, file=sys.stderr)
            continue
        kind = spec["kind"]
        if kind == "mixing_entropy":
            fp.entropy_overlay(chosen, path, title=spec.get("title"))
        elif kind == "t95":
            fp.t95_figure(chosen, path, title=spec.get("title"))
        elif kind == "void_fraction":
            fp.void_fraction_figure(chosen, path, title=spec.get("title"), z_max=spec.get("z_max", 0.3),
                                    from_time=spec.get("from_time"), bin_width=spec.get("bin_width", 0.05))
        elif kind == "side_view":
            fp.side_view_figure(chosen, path, times=spec.get("times"), y_slice=spec.get("y_slice"),
                                title=spec.get("title"))
        else:
            print("error: figure %s: unknown kind '%s'" % (name, kind), file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
