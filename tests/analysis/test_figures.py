#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Figure scripts on sweeps whose points are all unsteady (a quick sweep): Fig. 2d, phi_J
against mu_r, has nothing to fit and must still be drawn, saying so, with its table of NaN fits
(it crashed inside matplotlib before)."""
import csv
import math
import os
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "analysis"))
import figures  # noqa: E402
import sweeps  # noqa: E402


class UnsteadySweep(unittest.TestCase):
    def test_fig2d_without_steady_points(self):
        with tempfile.TemporaryDirectory() as d:
            keys = ["physics.mu_s", "physics.mu_r", "system.phi"]
            with open(os.path.join(d, "sweep.csv"), "w", newline="") as f:
                w = csv.writer(f)
                w.writerow(["point"] + keys + ["status", "steady", "eta_r", "eta_r_err"])
                for mur in ["0", "0.5"]:
                    for phi in ["0.5", "0.52"]:
                        w.writerow([f"mu_r={mur},phi={phi}", "1", mur, phi, "finished", "0",
                                    "40", "4"])
            figures.fig2d(sweeps.read(d), d, False)
            self.assertTrue(os.path.getsize(os.path.join(d, "fig2d.png")) > 0)
            with open(os.path.join(d, "fig2d.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual(len(rows), 2)
            for r in rows:
                self.assertTrue(math.isnan(float(r["phi_J"])), r)
                self.assertEqual(r["left_out"], "2")


if __name__ == "__main__":
    unittest.main()
