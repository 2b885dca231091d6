#!/usr/bin/python3
"""tools/emulsion_voidage.py, tools/umf_defluidisation.py and tools/long_run_report.py on synthetic
results folders whose answer is known by construction: a bubbling bed of a given dense-phase
voidage, a defluidisation descent with a given U_mf, a long run with a given drift (ctest tools:*)."""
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


class long_run_report(unittest.TestCase):
    def folder(self, tmp, slope, nan_at=None):
        """20 s of series every 0.01 s: Δp = 1600 Pa + slope t + a 1 Hz slugging of 500 Pa and
        2 % noise; the overlap series NaN before 5 s (an earlier build's part of a resumed run) and,
        if `nan_at`, not finite from there."""
        t = np.round(np.arange(0.0, 20.0 + 1e-9, 0.01), 6)
        rng = np.random.default_rng(5)
        dp = 1600.0 + slope * t + 500.0 * np.sin(2 * np.pi * t) + rng.normal(0.0, 32.0, t.size)
        overlap = np.where(t < 5.0, np.nan, 0.01 + 0.001 * np.sin(t))
        if nan_at is not None:
            overlap[t >= nan_at] = np.inf
        with h5py.File(os.path.join(tmp, "results.h5"), "w") as f:
            for k, v in {"time": t, "pressure_drop": dp, "bed_height": np.full(t.size, 0.6),
                         "particles_outside": np.zeros(t.size), "max_overlap_over_d": overlap,
                         "max_speed": np.full(t.size, 3.0), "lid_contact_starts": np.floor(10 * t)}.items():
                f["series/" + k] = v
        json.dump({"bed_weight_pressure_pa": 1600.0, "status": "finished"}, open(os.path.join(tmp, "summary.json"), "w"))
        return tmp

    def test_no_drift_is_found_within_its_error_and_a_drift_is_found(self):
        for slope, drifts in ((0.0, False), (20.0, True)):
            with tempfile.TemporaryDirectory() as tmp:
                out = os.path.join(tmp, "r.json")
                rc, stdout, stderr = tool("long_run_report.py", self.folder(tmp, slope), "--json", out)
                self.assertEqual(rc, 0, stderr)
                r = json.load(open(out))
                self.assertEqual(len(r["blocks"]), 18)  # 2-3, ..., 19-20 s
                self.assertAlmostEqual(r["pressure_drop_slope_pa_per_s"], slope, delta=3.0)
                self.assertEqual(r["pressure_drop_drift_within_2_se"], not drifts)
                self.assertEqual(r["series_recorded_from_s"], {"max_overlap_over_d": 5.0})
                self.assertEqual(r["series_not_finite"], [])
                self.assertAlmostEqual(r["blocks"][0]["lid_contact_starts_per_s"], 10.0, delta=0.2)
                self.assertAlmostEqual(r["max_overlap_over_d_max"], 0.011, delta=1e-4)

    def test_a_series_that_stops_being_finite_is_named_with_the_time(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "r.json")
            rc, _, stderr = tool("long_run_report.py", self.folder(tmp, 0.0, nan_at=12.5), "--json", out)
            self.assertEqual(rc, 0, stderr)
            self.assertEqual(json.load(open(out))["series_not_finite"], [["max_overlap_over_d", 12.5]])

    def test_a_window_without_a_block_is_refused_with_a_line(self):
        with tempfile.TemporaryDirectory() as tmp:
            rc, _, stderr = tool("long_run_report.py", self.folder(tmp, 0.0), "--from", "19.5")
            self.assertEqual(rc, 1)
            self.assertIn("long_run_report: no block of 1 s", stderr)


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]] + sys.argv[1:], verbosity=2)
