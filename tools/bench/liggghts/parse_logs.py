#!/usr/bin/python3
"""Summarise the LIGGGHTS timing logs that run_bench.sh writes (OUT/<case>_np<P>_r<k>.log).

Prints one Markdown row per (case, ranks): median steps/s and us per particle-step (Loop time /
(steps x atoms), summed over the segments of an agitated run), every repetition, the Pair / Neigh /
Comm shares, neighbour-list builds, neighbours per atom, the coordination number (mean of
c_ncavg at the ends of runs), v_rms, the highest centre, the peak RSS summed over ranks and the
process wall time (both from GNU time, OUT/mem_<tag>.<rank>). The table of
docs/liggghts-reference.md was printed by it.

Usage: parse_logs.py [OUT]     (default: out)
"""
import glob
import os
import re
import statistics
import sys

LOOP = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
# thermo line: step atoms ke vrms zmax zcm ncavg cpu (in.bench's thermo_style, 32,500 atoms)
THERMO = re.compile(r"^\s+(\d+)\s+32500\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$", re.M)


def wall_seconds(text):
    parts = [float(x) for x in text.split(":")]
    return parts[-1] + 60 * parts[-2] + (3600 * parts[-3] if len(parts) > 2 else 0)


def read_run(d, path, case, np_, rep):
    txt = open(path).read()
    t = steps = 0.0
    natoms = 0
    for mm in LOOP.finditer(txt):
        t += float(mm.group(1)); steps += int(mm.group(3)); natoms = int(mm.group(4))
    if steps == 0:
        return None
    builds = sum(int(x) for x in re.findall(r"Neighbor list builds = (\d+)", txt))
    neigh = re.findall(r"Ave neighs/atom = ([\d.]+)", txt)
    pair = sum(float(x) for x in re.findall(r"Pair  time \(%\) = ([\d.eE+-]+)", txt))
    nbt = sum(float(x) for x in re.findall(r"Neigh time \(%\) = ([\d.eE+-]+)", txt))
    comm = sum(float(x) for x in re.findall(r"Comm  time \(%\) = ([\d.eE+-]+)", txt))
    th = THERMO.findall(txt)
    last = th[-1] if th else None
    ends = [row for row in th if float(row[6]) > 0]  # lines printed at the end of a run (cpu > 0)
    rss, wall = [], []
    for mf in glob.glob(os.path.join(d, "mem_%s_np%d_r%d.*" % (case, np_, rep))):
        mem = open(mf).read()
        mm = re.search(r"Maximum resident set size \(kbytes\): (\d+)", mem)
        if mm:
            rss.append(int(mm.group(1)) / 1024.0)
        mm = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", mem)
        if mm:
            wall.append(wall_seconds(mm.group(1)))
    return dict(t=t, steps=steps, n=natoms, us=t / steps / natoms * 1e6, sps=steps / t, builds=builds,
                neigh=neigh[-1] if neigh else "?", pair=pair / t, nb=nbt / t, comm=comm / t,
                ncont=statistics.mean(float(r[5]) for r in ends) if ends else float("nan"),
                vrms=statistics.mean(float(r[2]) for r in ends) if ends else float("nan"),
                zmax=last[3] if last else "?", wall=max(wall) if wall else float("nan"), rss=sum(rss))


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else "out"
    rows = {}
    for f in sorted(glob.glob(os.path.join(d, "*_np*_r*.log"))):
        m = re.match(r"(\w+)_np(\d+)_r(\d+)\.log", os.path.basename(f))
        if not m:
            continue
        case, np_, rep = m.group(1), int(m.group(2)), int(m.group(3))
        run = read_run(d, f, case, np_, rep)
        if run:
            rows.setdefault((case, np_), []).append(run)
    print("| case | ranks | runs | steps | median steps/s | median us/particle-step | all us/p-step | Pair % | Neigh % | Comm % "
          "| nbr builds | ave neighs/atom | contacts/particle | vrms [m/s] | zmax end [m] | peak RSS sum over ranks [MiB] "
          "| process wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for (case, np_), rs in sorted(rows.items()):
        r0 = rs[0]
        med = lambda k: statistics.median([r[k] for r in rs])
        # "run ... post no" (agitated) prints no per-phase breakdown
        pct = lambda k: ("%.0f" % (100 * med(k))) if r0["pair"] > 0 else "n/a"
        print("| %s | %d | %d | %d | %.1f | %.4f | %s | %s | %s | %s | %s | %s | %.2f | %.3g | %s | %.0f | %.1f |" % (
            case, np_, len(rs), r0["steps"], med("sps"), med("us"), " ".join("%.4f" % r["us"] for r in rs),
            pct("pair"), pct("nb"), pct("comm"), r0["builds"] if r0["pair"] > 0 else "n/a", r0["neigh"],
            med("ncont"), med("vrms"), r0["zmax"], med("rss"), med("wall")))


if __name__ == "__main__":
    main()
