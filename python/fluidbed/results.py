"""A results folder (docs/outputs.md) read into numpy arrays: the series, the snapshots, summary.json.

    r = fluidbed.read_results("runs/demo")
    r.series["time"], r.series["mixing_entropy"]        # (S,) arrays; (S, 3) for vector series
    r.snapshot_times                                    # (T,)
    s = r.snapshot(-1)                                  # dict: time, id, colour, position, velocity, omega[, axis]
    r.fluid_snapshot(-1)                                # dict: time, fluid_fraction, pressure, velocity (runs with a fluid)
    r.summary["status"], r.case, r.manifest, r.particles  # dicts

results.h5 is read with h5py (Debian python3-h5py), imported on first use. The file is opened for
each read, so a folder whose run is still going can be read again for its newer snapshots
(read_results again for a newer series and summary).
"""
import json
import os

import numpy as np

__all__ = ["Results", "read_results"]


def _h5py():
    try:
        import h5py
    except ImportError as e:
        raise ImportError("fluidbed.read_results needs h5py (Debian: apt-get install python3-h5py)") from e
    return h5py


def _attrs(obj):
    out = {}
    for key, value in obj.attrs.items():
        if isinstance(value, bytes):
            value = value.decode()
        elif isinstance(value, np.ndarray) and value.dtype.kind in "SO":
            value = [v.decode() if isinstance(v, bytes) else v for v in value.tolist()]
        elif isinstance(value, np.generic):
            value = value.item()
        out[key] = value
    return out


def _read_json(path):
    if not os.path.exists(path):
        return None
    with open(path, encoding="utf-8") as f:
        return json.load(f)


class Results:
    """One results folder. Attributes:

    folder          the folder
    summary         summary.json as a dict (None if absent)
    manifest        manifest.json as a dict (None if absent)
    case            the merged case (results.h5's `case` attribute, as a dict)
    attributes      results.h5's root attributes (format, format_version, fluidbed_version, ...)
    series          dict name -> numpy array, every /series dataset, "time" included
    series_units    dict name -> units
    particles       /particles attributes (shape, diameter, length, density, mass, count, domain_size)
    fluid           /fluid attributes (cells, origin, cell_size), None without a fluid
    snapshot_times  (T,) particle snapshot times [s]
    fluid_times     (Tf,) fluid snapshot times [s], empty without a fluid
    """

    def __init__(self, folder):
        folder = os.fspath(folder)
        if os.path.isfile(folder) and folder.endswith(".h5"):
            folder = os.path.dirname(os.path.abspath(folder))
        self.folder = folder
        self.path = os.path.join(folder, "results.h5")
        if not os.path.isdir(folder):
            raise FileNotFoundError("fluidbed.read_results: no such folder: %s" % folder)
        if not os.path.exists(self.path):
            raise FileNotFoundError("fluidbed.read_results: %s has no results.h5 (written at the first snapshot)"
                                    % folder)
        self.summary = _read_json(os.path.join(folder, "summary.json"))
        self.manifest = _read_json(os.path.join(folder, "manifest.json"))
        h5py = _h5py()
        with h5py.File(self.path, "r") as f:
            if f.attrs.get("format") not in ("fluidbed results", b"fluidbed results"):
                raise ValueError("fluidbed.read_results: %s is not a fluidbed results file (format %r)"
                                 % (self.path, f.attrs.get("format")))
            self.attributes = _attrs(f)
            self.case = json.loads(self.attributes["case"]) if "case" in self.attributes else None
            self.series, self.series_units = {}, {}
            if "series" in f:
                for name, ds in f["series"].items():
                    if isinstance(ds, h5py.Dataset):
                        self.series[name] = ds[()]
                        self.series_units[name] = _attrs(ds).get("units", "")
            self.particles = _attrs(f["particles"]) if "particles" in f else {}
            self.snapshot_times = f["particles/time"][()] if "particles/time" in f else np.empty(0)
            self.fluid = _attrs(f["fluid"]) if "fluid" in f else None
            self.fluid_times = f["fluid/time"][()] if "fluid/time" in f else np.empty(0)

    def __repr__(self):
        return "<fluidbed.Results %s: %d series samples, %d snapshots%s>" % (
            self.folder, len(self.series.get("time", ())), len(self.snapshot_times),
            ", status %s" % self.summary.get("status") if self.summary else "")

    @staticmethod
    def _index(i, count, what):
        j = int(i)
        if j < 0:
            j += count
        if not 0 <= j < count:
            raise IndexError("fluidbed.Results.%s(%d): %d snapshots" % (what, i, count))
        return j

    def _row(self, group, times, i, what):
        j = self._index(i, len(times), what)
        h5py = _h5py()
        out = {"time": float(times[j])}
        with h5py.File(self.path, "r") as f:
            for name, ds in f[group].items():
                if name != "time" and isinstance(ds, h5py.Dataset) and ds.shape and ds.shape[0] == len(times):
                    out[name] = ds[j]
        return out

    def snapshot(self, i):
        """Particle snapshot i (negative counts from the end) as a dict of numpy arrays, rows sorted by
        id: time (a number), id (N,), colour (N,), position, velocity, omega (N, 3), axis (N, 3; rods)."""
        return self._row("particles", self.snapshot_times, i, "snapshot")

    def fluid_snapshot(self, i):
        """Fluid snapshot i as a dict: time, fluid_fraction and pressure (nz, ny, nx), velocity (nz, ny, nx, 3)."""
        if self.fluid is None:
            raise IndexError("fluidbed.Results.fluid_snapshot: %s has no fluid" % self.folder)
        return self._row("fluid", self.fluid_times, i, "fluid_snapshot")


def read_results(folder):
    """Reads a results folder written by `fluidbed run` (the folder, or its results.h5)."""
    return Results(folder)
