#!/usr/bin/python3
"""Plots of fluidbed results folders (docs/study.md, docs/outputs.md for the layout).

The figures of Mema & Padding (2020):
  mixing entropy against time (Figs. 2, 3, 9a)      entropy_panels, entropy_overlay
  t95 against U/U_mf per model (Figs. 4, 9b)        t95_figure
  void-fraction histograms below z = 0.3 m (Fig. 7) void_fraction_figure
  side views coloured by initial layer (Figs. 5, 6, 8)  side_view_figure

Used by plot_sweep.py (a `fluidbed compare` folder) and plot_run.py (one results folder). Run with
/usr/bin/python3 (Debian's numpy, h5py and matplotlib; tools/setup.sh installs them).
"""
import json
import math
import os
import sys

EXIT_MISSING_PACKAGES = 3  # `fluidbed compare` reads this as "plots skipped", not as a failure


def require_packages():
    """Imports numpy, h5py and matplotlib (Agg), or exits with EXIT_MISSING_PACKAGES and one line."""
    missing = []
    for name in ("numpy", "h5py", "matplotlib"):
        try:
            __import__(name)
        except ImportError:
            missing.append(name)
    if missing:
        print("plots skipped: %s lacks %s (Debian: apt-get install %s; tools/setup.sh does it)"
              % (sys.executable, ", ".join(missing), " ".join("python3-" + m for m in missing)), file=sys.stderr)
        sys.exit(EXIT_MISSING_PACKAGES)
    import matplotlib
    matplotlib.use("Agg")


# Colour index 0 is the lower layer of the initial bed, 1 the upper one (colour_by = height).
LAYER_COLOURS = ("#2166ac", "#f28e2b")
LINE_STYLES = ("-", "--", ":", "-.")


class Run:
    """One results folder: results.h5 (series, particle and fluid snapshots), summary.json, case.json."""

    def __init__(self, directory, name=None, case=None, u_over_umf=None, status=None):
        import h5py
        self.dir = os.path.abspath(directory)
        self.file = os.path.join(self.dir, "results.h5")
        if not os.path.isfile(self.file):
            raise FileNotFoundError("%s: no results.h5" % self.dir)
        self.summary = _read_json(os.path.join(self.dir, "summary.json")) or {}
        self.case_json = _read_json(os.path.join(self.dir, "case.json")) or {}
        self.name = name or os.path.basename(self.dir.rstrip("/"))
        self.case = case or self.name
        if u_over_umf is None:
            u_over_umf = ((self.case_json.get("fluid") or {}).get("inlet") or {}).get("u_over_umf")
        self.u = u_over_umf
        self.status = status or self.summary.get("status", "?")
        with h5py.File(self.file, "r") as f:
            p = f["particles"]
            self.shape = _text(p.attrs["shape"])
            self.diameter = float(p.attrs["diameter"])
            self.length = float(p.attrs["length"])
            self.domain = [float(v) for v in p.attrs["domain_size"]]
            self.particle_times = p["time"][:]
            self.fluid_times = f["fluid/time"][:] if "fluid/time" in f else []
            self.has_fluid = "fluid/fluid_fraction" in f and len(self.fluid_times) > 0
            if self.has_fluid:
                g = f["fluid"]
                self.cells = [int(v) for v in g.attrs["cells"]]
                self.origin = [float(v) for v in g.attrs["origin"]]
                self.cell_size = [float(v) for v in g.attrs["cell_size"]]
        self.threshold = self.summary.get("mixing_threshold") or 0.95
        self.end_time = self.summary.get("end_time_s") or (self.case_json.get("time") or {}).get("end")

    def label(self, with_case=False):
        text = ("%g U/U_mf" % self.u) if self.u is not None else self.name
        if with_case:
            text = "%s, %s" % (self.case, text) if self.u is not None else self.name
        if self.status != "finished":
            text += " (%s)" % self.status
        return text

    def series(self, name):
        import h5py
        with h5py.File(self.file, "r") as f:
            if "series/" + name not in f:
                return None, None
            return f["series/time"][:], f["series/" + name][:]

    def snapshot_index(self, t):
        """The particle snapshot nearest to time t."""
        import numpy as np
        return int(np.argmin(np.abs(np.asarray(self.particle_times) - t)))

    def particles(self, index):
        """Positions (N x 3), colours (N) and axes (N x 3, or None for spheres) of one snapshot."""
        import h5py
        with h5py.File(self.file, "r") as f:
            p = f["particles"]
            axis = p["axis"][index] if "axis" in p else None
            return p["position"][index], p["colour"][index], axis

    def fluid_fraction(self, index):
        """Fluid fraction of one fluid snapshot, shape nz x ny x nx."""
        import h5py
        with h5py.File(self.file, "r") as f:
            return f["fluid/fluid_fraction"][index]


def _read_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def _text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def _u_colours(values):
    """One colour per distinct U/U_mf (sorted), from a sequential colour map."""
    import matplotlib
    distinct = sorted({v for v in values if v is not None})
    cmap = matplotlib.colormaps["viridis"]
    n = max(1, len(distinct) - 1)
    return {v: cmap(0.9 * i / n) for i, v in enumerate(distinct)}


def _save(fig, path):
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    fig.savefig(path, dpi=130)
    import matplotlib.pyplot as plt
    plt.close(fig)
    print("wrote %s" % path, file=sys.stderr)
    return path


def _entropy_axes(ax, runs, threshold):
    ax.axhline(threshold, color="0.3", ls="--", lw=0.9)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("mixing entropy S_tot [-]")
    ax.set_ylim(0.0, 1.02)
    ax.grid(alpha=0.3)


# ---------------------------------------------------------------------------------------------
def entropy_panels(runs, path, title=None):
    """Fig. 2: one panel per case, a line per run (colour = U/U_mf), the t95 threshold dashed."""
    import matplotlib.pyplot as plt
    cases = _ordered(r.case for r in runs)
    cols = min(3, len(cases))
    rows = int(math.ceil(len(cases) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.6 * cols, 3.6 * rows), squeeze=False, sharey=True)
    colours = _u_colours(r.u for r in runs)
    for k, case in enumerate(cases):
        ax = axes[k // cols][k % cols]
        members = sorted((r for r in runs if r.case == case), key=lambda r: (r.u is None, r.u, r.name))
        for r in members:
            t, s = r.series("mixing_entropy")
            if t is None:
                continue
            ax.plot(t, s, color=colours.get(r.u), lw=1.2, label=r.label())
        _entropy_axes(ax, members, members[0].threshold if members else 0.95)
        ax.set_title("(%s) %s" % (chr(ord("a") + k), case))
        ax.legend(fontsize=7, loc="lower right")
    for k in range(len(cases), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return _save(fig, path)


def entropy_overlay(runs, path, title=None):
    """Figs. 3 and 9a: every run in one panel, colour = U/U_mf, line style = case; with a single
    U/U_mf the colour is the case too (the lines are otherwise told apart by style alone)."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    cases = _ordered(r.case for r in runs)
    colours = _u_colours(r.u for r in runs)
    one_velocity = len(colours) <= 1
    for r in sorted(runs, key=lambda r: (cases.index(r.case), r.u is None, r.u)):
        t, s = r.series("mixing_entropy")
        if t is None:
            continue
        k = cases.index(r.case)
        ax.plot(t, s, color="C%d" % k if one_velocity else colours.get(r.u), ls=LINE_STYLES[k % len(LINE_STYLES)],
                lw=1.2, label=r.label(with_case=True))
    _entropy_axes(ax, runs, runs[0].threshold if runs else 0.95)
    ax.legend(fontsize=7, loc="lower right", ncol=2 if len(runs) > 6 else 1)
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return _save(fig, path)


def t95_figure(runs, path, title=None):
    """Fig. 4: t95 against U/U_mf, one line per case. Filled markers: S_tot stays above the
    threshold after t95; open markers: it falls below again; a triangle at the run's end time: not
    reached. Without U/U_mf (DEM-only sweeps) the runs are placed by name."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.0, 4.2))
    cases = _ordered(r.case for r in runs)
    categorical = all(r.u is None for r in runs)
    names = [r.name for r in runs]
    markers = ("o", "s", "D", "^", "v", "P", "X")
    for k, case in enumerate(cases):
        members = sorted((r for r in runs if r.case == case), key=lambda r: (r.u is None, r.u, r.name))
        xs, ys = [], []
        colour = "C%d" % k
        for r in members:
            x = names.index(r.name) if categorical else r.u
            if x is None:
                continue
            t95 = r.summary.get("t95_s")
            if t95 is None:
                if r.end_time is not None:
                    ax.plot([x], [r.end_time], marker="^", color=colour, mfc="none", ls="none")
                continue
            xs.append(x)
            ys.append(t95)
            stays = r.summary.get("t95_stays_above")
            ax.plot([x], [t95], marker=markers[k % len(markers)], color=colour, mfc=colour if stays else "none", ls="none")
        ax.plot(xs, ys, color=colour, lw=1.2, label=case)
    if categorical:
        ax.set_xticks(range(len(names)))
        ax.set_xticklabels(names, rotation=30, ha="right", fontsize=7)
        ax.set_xlabel("run")
    else:
        ax.set_xlabel("U / U_mf [-]")
    ax.set_ylabel("mixing time t95 [s]")
    ax.set_ylim(bottom=0.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(title or "t95 (filled: stays above; open: falls below again; triangle: not reached)", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def void_fraction_histogram(run, z_max=0.3, from_time=None, bin_width=0.05):
    """Fraction of fluid cells per void-fraction bin, over the cells whose centre lies below z_max
    and the fluid snapshots at t >= from_time (default: the last half of the run). Returns
    (bin_edges, fractions, cells_per_snapshot, snapshots)."""
    import numpy as np
    times = np.asarray(run.fluid_times)
    if from_time is None:
        from_time = 0.5 * (times[-1] if len(times) else 0.0)
    chosen = [i for i, t in enumerate(times) if t >= from_time - 1e-12]
    nz = run.cells[2]
    z_centres = run.origin[2] + (np.arange(nz) + 0.5) * run.cell_size[2]
    layers = np.nonzero(z_centres < z_max)[0]
    edges = np.linspace(0.0, 1.0, int(round(1.0 / bin_width)) + 1)
    counts = np.zeros(len(edges) - 1)
    for i in chosen:
        eps = run.fluid_fraction(i)[layers].ravel()
        counts += np.histogram(np.clip(eps, 0.0, 1.0), bins=edges)[0]
    total = counts.sum()
    cells = len(layers) * run.cells[0] * run.cells[1]
    return edges, (counts / total if total > 0 else counts), cells, len(chosen)


def void_fraction_figure(runs, path, title=None, z_max=0.3, from_time=None, bin_width=0.05):
    """Fig. 7: one panel per U/U_mf, the histograms of the cases side by side."""
    import matplotlib.pyplot as plt
    import numpy as np
    runs = [r for r in runs if r.has_fluid]
    if not runs:
        print("void fraction: no run has fluid snapshots (DEM-only runs); %s not made" % path, file=sys.stderr)
        return None
    us = _ordered(r.u for r in sorted(runs, key=lambda r: (r.u is None, r.u)))
    cases = _ordered(r.case for r in runs)
    cols = min(2, len(us))
    rows = int(math.ceil(len(us) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(5.2 * cols, 3.4 * rows), squeeze=False, sharey=True)
    for k, u in enumerate(us):
        ax = axes[k // cols][k % cols]
        members = [r for r in runs if r.u == u]
        width = bin_width / (len(cases) + 0.5)
        note = []
        for r in members:
            edges, frac, cells, snaps = void_fraction_histogram(r, z_max, from_time, bin_width)
            j = cases.index(r.case)
            ax.bar(edges[:-1] + (j + 0.25) * width, frac, width=width, align="edge", color="C%d" % j, label=r.case)
            note.append("%s: %d cells x %d snapshots" % (r.case, cells, snaps))
        ax.set_xlim(0.0, 1.0)
        ax.set_xlabel("void fraction [-]")
        ax.set_ylabel("fraction of cells [-]")
        ax.set_title("(%s) %s" % (chr(ord("a") + k), ("%g U/U_mf" % u) if u is not None else members[0].name))
        ax.text(0.02, 0.97, "\n".join(note), transform=ax.transAxes, va="top", fontsize=6)
        ax.legend(fontsize=7, loc="upper center")
        ax.grid(alpha=0.3, axis="y")
    for k in range(len(us), rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    fig.suptitle(title or "void fraction of the cells below z = %g m" % z_max, fontsize=10)
    fig.tight_layout()
    return _save(fig, path)


def default_side_view_times(run, count=6, until=5.0):
    """`count` instants from 0 to min(end, until) s, snapped to snapshots (the early, mixing phase)."""
    times = list(run.particle_times)
    if not times:
        return []
    last = min(times[-1], until)
    wanted = [last * i / (count - 1) for i in range(count)] if count > 1 else [last]
    picked = []
    for t in wanted:
        s = times[run.snapshot_index(t)]
        if s not in picked:
            picked.append(s)
    return picked


def draw_side_view(ax, run, index, y_slice=None, z_top=None):
    """The bed seen from y < 0 (x to the right, z up), particles coloured by colour index, the
    nearest drawn last; spheres as circles and rods as capsules, to scale. y_slice = (y0, y1)
    keeps the particles whose centre lies in that slab (Fig. 8)."""
    import numpy as np
    from matplotlib.collections import EllipseCollection, LineCollection
    pos, colour, axis = run.particles(index)
    keep = np.isfinite(pos).all(axis=1)
    if y_slice is not None:
        keep &= (pos[:, 1] >= y_slice[0]) & (pos[:, 1] <= y_slice[1])
    order = np.argsort(-pos[keep, 1], kind="stable")  # far (large y) first
    pos = pos[keep][order]
    colour = np.asarray(colour)[keep][order]
    faces = np.array([LAYER_COLOURS[min(int(c), 1)] for c in colour]) if len(colour) else []
    Lx, _, Lz = run.domain
    ax.set_xlim(0.0, Lx)
    ax.set_ylim(0.0, z_top or Lz)
    ax.set_aspect("equal")
    ax.set_xticks([0.0, Lx])
    ax.tick_params(labelsize=7)
    if not len(pos):
        return
    if axis is None or run.shape == "sphere":
        d = run.diameter
        circles = EllipseCollection(np.full(len(pos), d), np.full(len(pos), d), np.zeros(len(pos)), units="xy",
                                    offsets=pos[:, [0, 2]], offset_transform=ax.transData, facecolors=faces,
                                    edgecolors="k", linewidths=0.1)
        ax.add_collection(circles)
    else:
        a = np.asarray(axis)[keep][order]
        half = 0.5 * (run.length - run.diameter)
        p0 = pos[:, [0, 2]] - half * a[:, [0, 2]]
        p1 = pos[:, [0, 2]] + half * a[:, [0, 2]]
        # Line width in points for a diameter in metres, from the axes' scale (set above).
        fig = ax.figure
        fig.canvas.draw()
        bbox = ax.get_window_extent()
        points_per_metre = bbox.width / Lx * 72.0 / fig.dpi
        rods = LineCollection(np.stack([p0, p1], axis=1), colors=faces, linewidths=run.diameter * points_per_metre,
                              capstyle="round")
        ax.add_collection(rods)


def side_view_figure(runs, path, times=None, y_slice=None, title=None):
    """Figs. 5, 6 and 8: a row of side views per run at the given times (default
    default_side_view_times), the column cut at 1.3 times the highest bed shown."""
    import matplotlib.pyplot as plt
    import numpy as np
    runs = [r for r in runs if len(r.particle_times)]
    if not runs:
        return None
    rows = []
    for r in runs:
        ts = times if times else default_side_view_times(r)
        rows.append((r, [r.snapshot_index(t) for t in ts]))
    # Height shown: 1.3 x the 99th-percentile particle height over every panel, at most the column.
    top = 0.0
    for r, indices in rows:
        for i in indices:
            pos, _, _ = r.particles(i)
            z = pos[np.isfinite(pos).all(axis=1), 2]
            if len(z):
                top = max(top, float(np.quantile(z, 0.99)))
    z_top = min(max(runs[0].domain[2] * 0.05, 1.3 * top + runs[0].length), max(r.domain[2] for r in runs))
    cols = max(len(indices) for _, indices in rows)
    Lx = runs[0].domain[0]
    panel_w = 1.25
    panel_h = panel_w * z_top / Lx
    fig, axes = plt.subplots(len(rows), cols, figsize=(panel_w * cols + 0.6, (panel_h + 0.45) * len(rows) + 0.4),
                             squeeze=False)
    for k, (r, indices) in enumerate(rows):
        for j in range(cols):
            ax = axes[k][j]
            if j >= len(indices):
                ax.set_visible(False)
                continue
            draw_side_view(ax, r, indices[j], y_slice, z_top)
            ax.set_title("t = %.3g s" % r.particle_times[indices[j]], fontsize=8)
            if j:
                ax.set_yticklabels([])
            else:
                ax.set_ylabel("%s\nz [m]" % r.label(with_case=True), fontsize=7)
    head = title or "side views, colour = initial layer (blue lower, orange upper)"
    if y_slice is not None:
        head += ", %g <= y <= %g m" % tuple(y_slice)
    fig.suptitle(head, fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def run_overview(run, path, count=5):
    """One run at a glance (the demo's plot): side views at `count` instants from 0 to the end
    above, the mixing entropy against time below with those instants marked."""
    import matplotlib.pyplot as plt
    import numpy as np
    times = list(run.particle_times)
    if not times:
        return None
    wanted = [times[-1] * i / (count - 1) for i in range(count)] if count > 1 else [times[-1]]
    indices = []
    for t in wanted:
        i = run.snapshot_index(t)
        if i not in indices:
            indices.append(i)
    top = 0.0
    for i in indices:
        pos, _, _ = run.particles(i)
        z = pos[np.isfinite(pos).all(axis=1), 2]
        if len(z):
            top = max(top, float(np.quantile(z, 0.99)))
    Lx, _, Lz = run.domain
    z_top = min(Lz, max(0.05 * Lz, 1.3 * top + run.length))
    width = 1.6 * len(indices) + 0.8
    views_h = min(6.0, 1.6 * z_top / Lx)
    fig = plt.figure(figsize=(max(width, 6.5), views_h + 3.2))
    grid = fig.add_gridspec(2, len(indices), height_ratios=[views_h, 2.6])
    for j, i in enumerate(indices):
        ax = fig.add_subplot(grid[0, j])
        draw_side_view(ax, run, i, z_top=z_top)
        ax.set_title("t = %.3g s" % run.particle_times[i], fontsize=8)
        if j:
            ax.set_yticklabels([])
        else:
            ax.set_ylabel("z [m]", fontsize=8)
    ax = fig.add_subplot(grid[1, :])
    t, s = run.series("mixing_entropy")
    if t is not None:
        ax.plot(t, s, color="C0", lw=1.4, label="mixing entropy")
    for i in indices:
        ax.axvline(run.particle_times[i], color="0.6", lw=0.7, ls=":")
    _entropy_axes(ax, [run], run.threshold)
    t95 = run.summary.get("t95_s")
    if t95 is not None:
        ax.plot([t95], [run.threshold], "o", color="C3", label="t95 = %.2f s" % t95)
    ceiling = run.summary.get("random_mixture_entropy")
    if ceiling:
        ax.axhline(ceiling, color="C2", lw=0.8, ls="-.", label="random mixture (%.3f)" % ceiling)
    ax.legend(fontsize=7, loc="lower right")
    fig.suptitle("%s: colour = initial layer (blue lower, orange upper)" % run.name, fontsize=9)
    fig.tight_layout()
    return _save(fig, path)


def _ordered(values):
    out = []
    for v in values:
        if v not in out:
            out.append(v)
    return out


def pareto_figure(accuracy, path, title=None):
    """Speed-up against the worst deviation in noise units, one point per compared run of an
    accuracy.json (fluidbed compare with a reference group, docs/accuracy.md), one marker per
    reference; the band |deviation| <= 1 is within the noise. Returns the path, or None when no run
    has both numbers."""
    import matplotlib.pyplot as plt
    points = [r for r in accuracy.get("runs", [])
              if isinstance(r.get("speed_up"), (int, float)) and isinstance(r.get("worst_deviation"), (int, float))]
    if not points:
        print("pareto: no compared run has a speed-up and a deviation yet; %s not made" % path, file=sys.stderr)
        return None
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    ax.axhspan(0.0, 1.0, color="0.9", zorder=0, label="within the noise")
    markers = "osD^v<>pX*"
    refs = sorted({r["reference"] for r in points})
    for i, ref in enumerate(refs):
        chosen = [r for r in points if r["reference"] == ref]
        ax.scatter([r["speed_up"] for r in chosen], [r["worst_deviation"] for r in chosen],
                   marker=markers[i % len(markers)], label=ref, zorder=3)
        for r in chosen:
            knobs = ", ".join(r.get("knobs", [])) or r["run"]
            ax.annotate(knobs if len(knobs) <= 40 else r["run"], (r["speed_up"], r["worst_deviation"]),
                        fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.axvline(1.0, color="0.5", lw=0.8)
    ax.set_xlabel("speed-up over the reference (wall time per simulated second)")
    ax.set_ylabel("worst |deviation| [noise units]")
    ax.set_ylim(bottom=0.0)
    ax.set_title(title or "Run time against error")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


STABILITY_COLOURS = {"stable": "#4daf4a", "guarded": "#ff7f00", "unstable": "#e41a1c", "not run": "#bbbbbb"}


def stability_figure(stability, path, title=None):
    """The map of a stability.json (fluidbed stress, docs/stability.md): one row per knob, one cell
    per level in the order run, coloured by class (stable, guarded by a guard, unstable without one),
    labelled with the level's value."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch
    rows = {}
    for r in stability.get("runs", []):
        rows.setdefault(r["knob"], []).append(r)
    if not rows:
        print("stability: no variants; %s not made" % path, file=sys.stderr)
        return None
    width = max(len(v) for v in rows.values())
    fig, ax = plt.subplots(figsize=(1.6 + 1.3 * width, 0.9 + 0.42 * len(rows)))
    for y, (knob, runs) in enumerate(rows.items()):
        for x, r in enumerate(runs):
            ax.add_patch(plt.Rectangle((x, -y - 1), 0.95, 0.9, color=STABILITY_COLOURS.get(r["class"], "#bbbbbb")))
            label = r["value"] if len(r["value"]) <= 14 else r["value"][:13] + "…"
            ax.text(x + 0.47, -y - 0.55, label, ha="center", va="center", fontsize=6)
    ax.set_xlim(0, width)
    ax.set_ylim(-len(rows), 0)
    ax.set_yticks([-y - 0.55 for y in range(len(rows))])
    ax.set_yticklabels(list(rows.keys()), fontsize=7)
    ax.set_xticks([])
    ax.legend(handles=[Patch(color=c, label=k) for k, c in STABILITY_COLOURS.items()], fontsize=6,
              loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title(title or "Stability map", fontsize=9)
    fig.tight_layout()
    return _save(fig, path)
