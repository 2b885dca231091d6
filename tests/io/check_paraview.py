#!/usr/bin/python3
"""Opens a fluidbed run's particles.xdmf and fluid.xdmf with ParaView's own reader, headless, as a
ParaView user does (docs/outputs.md, ParaView), and checks what it sees against results.h5.

Usage: check_paraview.py FLUIDBED WORK_DIR
Makes two tiny coupled runs with FLUIDBED in WORK_DIR (spheres and rods, a few coupling steps, time
averages on) and checks, for each, with ParaView 5.11's Xdmf3ReaderS (the "Xdmf3 Reader (Top Level
Partition)" of the GUI's Open dialog) and Xdmf3ReaderT:
  - particles.xdmf: the time steps; one vertex cell per particle (so the default Surface view shows
    them); positions, velocity, diameter (and, for rods, length, axis, glyph_scale) equal to
    results.h5 (h5py) at a snapshot time;
  - the Glyph settings of docs/outputs.md size the glyphs: spheres of the particle diameter, rods
    (Cylinder along `axis`, scale by components of glyph_scale) of the rod's length and diameter;
  - fluid.xdmf: nx ny nz cells, fluid_fraction, velocity and the mean_* averages equal to results.h5.
Exit 0 if everything holds; 1 with a message otherwise, also where ParaView cannot be imported
(it never passes without checking)."""
import json
import os
import subprocess
import sys



def fail(msg):
    print("paraview check: FAILED: " + msg, file=sys.stderr)
    sys.exit(1)


try:
    import h5py
    import numpy as np
except Exception as e:  # noqa: BLE001
    fail("cannot import h5py and numpy (%s); tools/setup.sh installs them" % e)
try:
    from paraview import servermanager
    from paraview.simple import Glyph, Xdmf3ReaderS, Xdmf3ReaderT
    from vtkmodules.util.numpy_support import vtk_to_numpy
except Exception as e:  # noqa: BLE001 - any import failure means no ParaView
    fail("cannot import ParaView's Python module (%s: %s); install it with `apt-get install -y python3-paraview` "
         "(tools/setup.sh) and run this with /usr/bin/python3" % (type(e).__name__, e))


def make_case(folder, rods):
    os.makedirs(folder, exist_ok=True)
    d, length = (0.003, 0.012) if rods else (0.0053, 0.0053)
    rng = np.random.default_rng(5)
    particles = []
    for k in range(4):
        for j in range(2):
            for i in range(6):
                p = {"position": [0.01 + 0.018 * i, 0.004 + 0.007 * j, 0.008 + 0.014 * k],
                     "velocity": list(rng.uniform(-0.05, 0.05, 3)), "colour": int(k >= 2)}
                if rods:  # near x, the lattice's widest spacing: no rod starts inside another or a wall
                    a = np.array([1.0, 0.0, 0.0]) + 0.2 * rng.normal(size=3)
                    p["axis"] = list(a / np.linalg.norm(a))
                particles.append(p)
    shape = {"count": len(particles), "shape": "spherocylinder" if rods else "sphere", "diameter": d,
             "density": 1442, "initial": {"list": particles}}
    if rods:
        shape["length"] = length
    case = {
        "description": "check_paraview.py: tiny coupled run",
        "seed": 1,
        "domain": {"size": [0.12, 0.015, 0.3]},
        "gravity": [0, 0, -9.81],
        "time": {"end": 0.004, "dem_step": 2e-5, "cfd_step": 1e-4},
        "particles": shape,
        "contact": {"normal_stiffness": 2000, "restitution": 0.43, "friction": 0.46},
        "fluid": {"cells": [8, 1, 20], "inlet": {"u_mf": 1.58, "u_over_umf": 2.5, "ramp_time": 0.1}},
        "hydrodynamics": {"drag": {"model": "hoelzer_sommerfeld", "params": {"voidage": "di_felice"}}},
        "output": {"snapshot_interval": 0.001, "series_interval": 0.001, "checkpoint_interval": 0.002,
                   "averaging": {"start": 0.001, "interval": 0.001}},
        "analysis": {"mixing": {"grid": [4, 1, 10]}},
    }
    path = os.path.join(folder, "case.json")
    with open(path, "w") as f:
        json.dump(case, f, indent=1)
    return path


def point_array(data, name):
    a = data.GetPointData().GetArray(name)
    if a is None:
        fail("ParaView sees no point array %r (arrays: %s)" % (
            name, [data.GetPointData().GetArrayName(i) for i in range(data.GetPointData().GetNumberOfArrays())]))
    return vtk_to_numpy(a)


def cell_array(data, name):
    a = data.GetCellData().GetArray(name)
    if a is None:
        fail("ParaView sees no cell array %r" % name)
    return vtk_to_numpy(a)


def check_particles(out, rods):
    with h5py.File(os.path.join(out, "results.h5"), "r") as f:
        p = f["particles"]
        times = p["time"][...]
        n = int(p.attrs["count"])
        t = len(times) // 2
        want = {name: p[name][t] for name in ("position", "velocity")}
        if rods:
            want["axis"] = p["axis"][t]
        d, length = float(p.attrs["diameter"]), float(p.attrs["length"])
    for reader_class in (Xdmf3ReaderS, Xdmf3ReaderT):
        name = reader_class.__name__
        reader = reader_class(FileName=[os.path.join(out, "particles.xdmf")])
        steps = list(reader.TimestepValues)
        if not np.array_equal(np.array(steps), times):
            fail("%s: particles.xdmf time steps %s, results.h5 %s" % (name, steps, list(times)))
        reader.UpdatePipeline(times[t])
        data = servermanager.Fetch(reader)
        if data.GetNumberOfPoints() != n or data.GetNumberOfCells() != n:
            fail("%s: particles.xdmf has %d points and %d cells, expected %d of each" % (
                name, data.GetNumberOfPoints(), data.GetNumberOfCells(), n))
        kinds = {data.GetCellType(i) for i in range(n)}
        if not kinds <= {1, 2}:  # VTK_VERTEX, VTK_POLY_VERTEX (one point each)
            fail("%s: particle cells of VTK types %s, expected vertices" % (name, kinds))
        x = vtk_to_numpy(data.GetPoints().GetData())
        if not np.array_equal(x, want["position"]):
            fail("%s: positions differ from results.h5 by up to %g m" % (name, np.max(np.abs(x - want["position"]))))
        for key, value in want.items():
            if key != "position" and not np.array_equal(point_array(data, key), value):
                fail("%s: point array %s differs from results.h5" % (name, key))
        if not np.all(point_array(data, "diameter") == d):
            fail("%s: diameter is not %g m at every particle" % (name, d))
        if rods:
            if not np.all(point_array(data, "length") == length):
                fail("%s: length is not %g m at every rod" % (name, length))
            if not np.array_equal(point_array(data, "glyph_scale"), np.tile([length, d, d], (n, 1))):
                fail("%s: glyph_scale is not (length, d, d) at every rod" % name)
    # The Glyph settings of docs/outputs.md (ParaView 5.11), at the first particle only.
    glyph = Glyph(Input=reader, GlyphType="Cylinder" if rods else "Sphere")
    glyph.GlyphMode = "All Points"
    glyph.ScaleFactor = 1.0
    if rods:
        glyph.OrientationArray = ["POINTS", "axis"]
        glyph.ScaleArray = ["POINTS", "glyph_scale"]
        glyph.VectorScaleMode = "Scale by Components"
        glyph.GlyphTransform.Rotate = [0.0, 0.0, -90.0]
        glyph.GlyphType.Resolution = 32
    else:
        glyph.OrientationArray = ["POINTS", "No orientation array"]
        glyph.ScaleArray = ["POINTS", "diameter"]
        glyph.GlyphType.ThetaResolution = 32
        glyph.GlyphType.PhiResolution = 32
    glyph.UpdatePipeline(times[t])
    g = vtk_to_numpy(servermanager.Fetch(glyph).GetPoints().GetData())
    per = len(g) // n
    if per * n != len(g):
        fail("Glyph: %d points for %d particles" % (len(g), n))
    first = g[:per] - want["position"][0]
    if rods:
        a = want["axis"][0]
        along = first @ a
        radial = np.linalg.norm(first - np.outer(along, a), axis=1)
        if abs(along.max() - length / 2) > 1e-6 * length or abs(along.min() + length / 2) > 1e-6 * length:
            fail("Glyph: the rod glyph spans %g..%g m along the axis, expected +-%g" % (along.min(), along.max(),
                                                                                        length / 2))
        if abs(radial.max() - d / 2) > 1e-6 * d:
            fail("Glyph: the rod glyph's radius is %g m, expected %g" % (radial.max(), d / 2))
    else:
        r = np.linalg.norm(first, axis=1)
        if abs(r.max() - d / 2) > 1e-6 * d:
            fail("Glyph: the sphere glyph's radius is %g m, expected %g" % (r.max(), d / 2))


def check_fluid(out):
    with h5py.File(os.path.join(out, "results.h5"), "r") as f:
        fl = f["fluid"]
        nx, ny, nz = (int(v) for v in fl.attrs["cells"])
        times = fl["time"][...]
        t = len(times) - 1
        want = {"fluid_fraction": fl["fluid_fraction"][t].ravel(), "velocity": fl["velocity"][t].reshape(-1, 3)}
        av = f["averages"]
        if int(av["samples"][t]) < 1:
            fail("results.h5: no averaging samples at the last fluid snapshot")
        for name in ("fluid_fraction", "gas_velocity", "particle_velocity", "solids_flux"):
            v = av[name][t]
            want["mean_" + name] = v.ravel() if v.ndim == 3 else v.reshape(-1, 3)
    for reader_class in (Xdmf3ReaderS, Xdmf3ReaderT):
        name = reader_class.__name__
        reader = reader_class(FileName=[os.path.join(out, "fluid.xdmf")])
        if not np.array_equal(np.array(list(reader.TimestepValues)), times):
            fail("%s: fluid.xdmf time steps differ from results.h5" % name)
        reader.UpdatePipeline(times[t])
        data = servermanager.Fetch(reader)
        if data.GetNumberOfCells() != nx * ny * nz or data.GetNumberOfPoints() != (nx + 1) * (ny + 1) * (nz + 1):
            fail("%s: fluid.xdmf has %d cells and %d points, expected %d and %d" % (
                name, data.GetNumberOfCells(), data.GetNumberOfPoints(), nx * ny * nz, (nx + 1) * (ny + 1) * (nz + 1)))
        for key, value in want.items():
            got = cell_array(data, key)
            if not np.array_equal(got, value, equal_nan=True):
                fail("%s: cell array %s differs from results.h5" % (name, key))
        # Cell (i, j, k) of results.h5 [k, j, i] is at x = (i + 1/2) dx: the bounds are the column's.
        b = data.GetBounds()
        with h5py.File(os.path.join(out, "results.h5"), "r") as f:
            h = f["fluid"].attrs["cell_size"]
        if not np.allclose(b, [0, nx * h[0], 0, ny * h[1], 0, nz * h[2]], rtol=1e-12, atol=1e-15):
            fail("%s: fluid grid bounds %s, expected the column [0, %g] x [0, %g] x [0, %g]" % (
                name, b, nx * h[0], ny * h[1], nz * h[2]))


def main(fluidbed, work):
    for rods in (False, True):
        folder = os.path.join(work, "rods" if rods else "spheres")
        case = make_case(folder, rods)
        out = os.path.join(folder, "out")
        if os.path.exists(out):
            subprocess.run(["rm", "-rf", out], check=True)
        run = subprocess.run([fluidbed, "run", case, "--out", out, "--threads", "1"], capture_output=True, text=True)
        if run.returncode != 0:
            fail("fluidbed run %s failed (%d): %s" % (case, run.returncode, run.stderr[-2000:]))
        check_particles(out, rods)
        check_fluid(out)
        print("paraview check: %s: particles.xdmf and fluid.xdmf read by %s as results.h5 holds them" % (
            "rods" if rods else "spheres", servermanager.vtkSMProxyManager.GetParaViewSourceVersion()))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
