#!/usr/bin/python3
"""Height and solid fraction of a settled bed (a fluidbed particle-state HDF5 file).

Usage: tools/bed_report.py BED.h5 [BED2.h5 ...] [--column LX,LY] [--slab LO,HI] [--dz DZ] [--json]

  --column LX,LY  column cross-section [m] (default 0.15,0.15, the paper's column)
  --slab LO,HI    the bulk slab as fractions of the bed height H (default 0.25,0.75)
  --dz DZ         bin width of the solid-fraction profile [m] (default 2.5e-4)

Reported per file:
  height_max      the highest particle point [m] (as dem::measure_bed)
  height_half     the highest height at which the solid-fraction profile, averaged over one
                  particle diameter, still is at least half the slab value [m] (a surface less
                  sensitive to a single particle on top)
  phi_mean_max / phi_mean_half   N V_p / (LX LY H) with H = height_max / height_half
  phi_slab        solid volume inside LO H < z < HI H (H = height_max) over the slab volume,
                  with the particles cut exactly by the slab planes (spheres: spherical caps;
                  spherocylinders: a fixed quadrature of 0.1 d points, weighted to the exact volume)
  phi_slab_centres  the same slab by counting particle centres (dem::measure_bed's estimate)
The settle friction and the rest of the provenance come from the file's info attribute.
"""
import json
import sys

import h5py
import numpy as np


def fail(message):
    sys.stderr.write("bed_report: " + message + "\n")
    sys.exit(2)


def parse_pair(text, what):
    try:
        a, b = (float(v) for v in text.split(","))
    except ValueError:
        fail("%s: expected two numbers 'A,B', got '%s'" % (what, text))
    return a, b


def reference_points(d, length, spacing):
    """Points of a grid of pitch `spacing` inside a spherocylinder along z (centred at 0)."""
    r, a = 0.5 * d, 0.5 * (length - d)
    g = np.arange(-r - a, r + a + spacing, spacing)
    h = np.arange(-r, r + spacing, spacing)
    x, y, z = np.meshgrid(h, h, g, indexing="ij")
    p = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1)
    zc = np.clip(p[:, 2], -a, a)
    inside = p[:, 0] ** 2 + p[:, 1] ** 2 + (p[:, 2] - zc) ** 2 <= r * r
    return p[inside]


def sphere_below(z, centre, r):
    """Volume of a sphere (centre height, radius r) below the plane at height z."""
    h = np.clip(z - (centre - r), 0.0, 2.0 * r)
    return np.pi * h * h * (3.0 * r - h) / 3.0


def solid_profile(z, axis, shape, d, length, volume, edges):
    """Solid volume per bin between `edges` (exact for spheres, quadrature for rods)."""
    profile = np.zeros(len(edges) - 1)
    if shape == "sphere":
        r = 0.5 * d
        below = np.zeros(len(edges))
        for chunk in range(0, len(z), 2000):
            zc = z[chunk:chunk + 2000, None]
            below += sphere_below(edges[None, :], zc, r).sum(axis=0)
        return np.diff(below)
    points = reference_points(d, length, d / 10.0)
    weight = volume / len(points)
    # z-coordinate of a reference point p in a rod with unit axis u: z_c + p_z u_z + (component of
    # the transverse offset along z); build an orthonormal frame (e1, e2, u) per rod
    for chunk in range(0, len(z), 500):
        u = axis[chunk:chunk + 500]
        helper = np.where(np.abs(u[:, 2:3]) < 0.9, np.array([[0.0, 0.0, 1.0]]), np.array([[1.0, 0.0, 0.0]]))
        e1 = np.cross(u, helper)
        e1 /= np.linalg.norm(e1, axis=1, keepdims=True)
        e2 = np.cross(u, e1)
        zz = (z[chunk:chunk + 500, None] + points[None, :, 0] * e1[:, 2:3] + points[None, :, 1] * e2[:, 2:3] +
              points[None, :, 2] * u[:, 2:3])
        profile += np.histogram(zz.ravel(), bins=edges)[0] * weight
    return profile


def report(path, column, slab, dz):
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        fail("%s: cannot open (%s)" % (path, e))
    with f:
        if "particles" not in f:
            fail("%s: not a fluidbed particle-state file (no /particles group)" % path)
        g = f["particles"]
        shape = g.attrs["shape"]
        shape = shape.decode() if isinstance(shape, bytes) else str(shape)
        d, length, volume = float(g.attrs["diameter"]), float(g.attrs["length"]), float(g.attrs["volume"])
        x = np.asarray(g["position"])
        axis = np.asarray(g["axis"]) if shape == "spherocylinder" else None
        info = f.attrs.get("info", "{}")
        info = json.loads(info.decode() if isinstance(info, bytes) else info)
    n = len(x)
    area = column[0] * column[1]
    r, a = 0.5 * d, 0.5 * (length - d)
    top = x[:, 2] + r + (a * np.abs(axis[:, 2]) if axis is not None else 0.0)
    h_max = float(top.max())
    edges = np.arange(0.0, h_max + dz, dz)
    profile = solid_profile(x[:, 2], axis, shape, d, length, volume, edges) / (area * dz)
    mids = 0.5 * (edges[1:] + edges[:-1])
    lo, hi = slab[0] * h_max, slab[1] * h_max
    cut = (edges[:-1] >= lo) & (edges[1:] <= hi)  # whole bins inside the slab
    phi_slab = float(profile[cut].mean())
    centres = np.count_nonzero((x[:, 2] > lo) & (x[:, 2] < hi))
    width = max(1, int(round(d / dz)))
    smooth = np.convolve(profile, np.ones(width) / width, mode="same")
    dense = np.nonzero(smooth >= 0.5 * phi_slab)[0]
    h_half = float(mids[dense[-1]]) if len(dense) else float("nan")
    bed = info.get("bed", info)
    out = {
        "file": path,
        "shape": shape,
        "particles": n,
        "diameter_m": d,
        "length_m": length,
        "settle_friction": bed.get("settle_friction"),
        "height_max_m": h_max,
        "height_half_m": h_half,
        "phi_mean_max": n * volume / (area * h_max),
        "phi_mean_half": n * volume / (area * h_half),
        "phi_slab": phi_slab,
        "phi_slab_centres": centres * volume / (area * (hi - lo)),
        "slab_m": [lo, hi],
        "centre_of_mass_z_m": float(x[:, 2].mean()),
        "solid_height_m": n * volume / area,
    }
    return out


def main(argv):
    paths, column, slab, dz, as_json = [], (0.15, 0.15), (0.25, 0.75), 2.5e-4, False
    k = 0
    while k < len(argv):
        arg = argv[k]
        if arg in ("--column", "--slab", "--dz"):
            if k + 1 >= len(argv):
                fail("%s needs a value" % arg)
            value = argv[k + 1]
            if arg == "--column":
                column = parse_pair(value, "--column")
            elif arg == "--slab":
                slab = parse_pair(value, "--slab")
                if not 0.0 <= slab[0] < slab[1] <= 1.0:
                    fail("--slab: need 0 <= LO < HI <= 1, got %s" % value)
            else:
                try:
                    dz = float(value)
                except ValueError:
                    fail("--dz: expected a number, got '%s'" % value)
            k += 2
        elif arg == "--json":
            as_json = True
            k += 1
        elif arg in ("-h", "--help"):
            print(__doc__)
            return 0
        elif arg.startswith("--"):
            fail("unknown option '%s'; valid: --column, --slab, --dz, --json" % arg)
        else:
            paths.append(arg)
            k += 1
    if not paths:
        fail("no bed file given; usage: tools/bed_report.py BED.h5 [...] [--column LX,LY] [--slab LO,HI] [--json]")
    rows = [report(p, column, slab, dz) for p in paths]
    if as_json:
        print(json.dumps(rows if len(rows) > 1 else rows[0], indent=1))
        return 0
    print("| file | shape | N | settle mu | H_max [m] | H_half [m] | phi N V/(A H_max) | phi N V/(A H_half) | phi slab | phi slab (centres) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %s | %d | %s | %.4f | %.4f | %.4f | %.4f | %.4f | %.4f |" % (
            r["file"], r["shape"], r["particles"], r["settle_friction"], r["height_max_m"], r["height_half_m"],
            r["phi_mean_max"], r["phi_mean_half"], r["phi_slab"], r["phi_slab_centres"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
