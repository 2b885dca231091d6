#!/usr/bin/python3
"""tools/emulsion_voidage.py and tools/umf_defluidisation.py on synthetic results folders whose
answer is known by construction: a bubbling bed of a given dense-phase voidage, and a defluidisation
descent with a given U_mf (ctest tools:*)."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import h5py
import numpy as np

SOURCE = os.environ.get("FLUIDBED_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))


def tool(name, *args):
    r = subprocess.run(["/usr/bin/python3", os.path.join(SOURCE, "tools", name), *map(str, args)],
                       capture_output=True, text=True, timeout=120)
    return r.returncode, r.stdout, r.stderr


class emulsion_voidage(unittest.TestCase):
    def folder(self, tmp, dense=0.45, surface=0.7):
        """70 x 10 x 10 cells of 15 mm; the bed below 0.3 m at `dense` (+- 0.005) with a 3 x 3 x 4
        bubble at 0.95 and one surface layer at `surface` (a partly filled cell), freeboard 1.0."""
        rng = np.random.default_rng(7)
        snaps = 21
        eps = np.ones((snaps, 70, 10, 10))
        eps[:, :20] = dense + rng.normal(0.0, 0.005, (snaps, 20, 10, 10))
        eps[:, 19] = surface
        eps[:, 5:9, 3:6, 3:6] = 0.95
        with h5py.File(os.path.join(tmp, "results.h5"), "w") as f:
            g = f.create_group("fluid")
            g.attrs["cell_size"] = np.array([0.015, 0.015, 0.015])
            g["time"] = np.linspace(0.0, 2.0, snaps)
            g["fluid_fraction"] = eps
            f["series/time"] = np.linspace(0.0, 2.0, 201)
            f["series/bed_height"] = np.full(201, 0.3)
        return tmp

    def test_dense_peak_mean_and_bubbles(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "e.json")
            rc, stdout, stderr = tool("emulsion_voidage.py", self.folder(tmp), "--from", "0.5", "--json", out)
            self.assertEqual(rc, 0, stderr)
            r = json.load(open(out))
            self.assertEqual(r["snapshots"], 16)  # 0.5, 0.6, ..., 2.0 s
            self.assertAlmostEqual(r["emulsion_voidage_mode"], 0.45, delta=0.0101)  # the dense peak
            # the mean counts the surface layer (1 of 20 layers at 0.7): 0.45 + 0.25 / 20 - a little
            self.assertGreater(r["emulsion_voidage_mean"], 0.455)
            self.assertLess(r["emulsion_voidage_mean"], 0.47)
            self.assertAlmostEqual(r["bubble_fraction_below_h99"], 36 / 2000, delta=1e-9)

    def test_an_unsuitable_folder_is_refused_with_a_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            rc, _, stderr = tool("emulsion_voidage.py", tmp)
            self.assertEqual(rc, 1)
            self.assertIn("emulsion_voidage:", stderr)
            self.folder(tmp)
            rc, _, stderr = tool("emulsion_voidage.py", tmp, "--from", "5")
            self.assertEqual(rc, 1)
            self.assertIn("0 fluid snapshot(s) in [5.0", stderr)


class umf_defluidisation(unittest.TestCase):
    def test_a_synthetic_descent_gives_its_umf(self):
        """The inlet at 3.16 m/s, down to 0.95 m/s from 1.5 s to 4.5 s; the pressure drop the bed
        weight above U_mf = 1.60 m/s, below it a fixed bed's a U + b U^2 through that point, with
        2 % noise: the tool reads U_mf within 0.03 m/s."""
        umf, weight = 1.60, 1600.0
        t = np.arange(0.0, 4.5, 0.002)
        u = np.interp(t, [0.0, 0.5, 1.5, 4.5], [0.0, 3.16, 3.16, 0.95])
        a, b = 600.0, 150.0
        fixed = weight * (a * u + b * u * u) / (a * umf + b * umf * umf)
        rng = np.random.default_rng(3)
        dp = np.where(u >= umf, weight, fixed) + rng.normal(0.0, 0.02 * weight, t.size)
        with tempfile.TemporaryDirectory() as tmp:
            with h5py.File(os.path.join(tmp, "results.h5"), "w") as f:
                f["series/time"], f["series/inlet_velocity"], f["series/pressure_drop"] = t, u, dp
            json.dump({"bed_weight_pressure_pa": weight}, open(os.path.join(tmp, "summary.json"), "w"))
            out = os.path.join(tmp, "u.json")
            rc, stdout, stderr = tool("umf_defluidisation.py", tmp, "--json", out)
            self.assertEqual(rc, 0, stderr)
            self.assertAlmostEqual(json.load(open(out))["u_mf_m_s"], umf, delta=0.03)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[1:], verbosity=2)
