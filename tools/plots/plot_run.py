#!/usr/bin/python3
"""Plots of one fluidbed results folder: mixing entropy against time, side views coloured by
initial layer, and (runs with a fluid) the void-fraction histogram below z = 0.3 m.

Usage: /usr/bin/python3 tools/plots/plot_run.py RESULTS [--out DIR] [--times T ...] [--z-max Z]
Writes DIR/overview.png (side views above the mixing entropy), DIR/mixing_entropy.png,
DIR/side_view.png and DIR/void_fraction.png (DIR defaults to RESULTS/plots) and prints the paths of the PNG files on stdout.
Exit status 0, 1 on an error, 3 when numpy, h5py or matplotlib is missing.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fluidbed_plots as fp  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("results", help="a results folder of fluidbed run")
    parser.add_argument("--out", help="folder for the PNG files (default RESULTS/plots)")
    parser.add_argument("--times", type=float, nargs="+", help="instants of the side views [s] (default: six from 0 to 5 s)")
    parser.add_argument("--z-max", type=float, default=0.3, help="void-fraction histogram: cells below this height [m]")
    args = parser.parse_args()
    fp.require_packages()
    try:
        run = fp.Run(args.results)
    except (OSError, KeyError) as e:
        print("error: %s: not a readable fluidbed results folder: %s" % (args.results, e), file=sys.stderr)
        return 1
    out = args.out or os.path.join(run.dir, "plots")
    made = [fp.run_overview(run, os.path.join(out, "overview.png")),
            fp.entropy_panels([run], os.path.join(out, "mixing_entropy.png"), title=run.name),
            fp.side_view_figure([run], os.path.join(out, "side_view.png"), times=args.times)]
    if run.has_fluid:
        made.append(fp.void_fraction_figure([run], os.path.join(out, "void_fraction.png"), z_max=args.z_max))
    for path in made:
        if path:
            print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
