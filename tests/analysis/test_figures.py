#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Figure scripts on sweeps whose points are all unsteady (a quick sweep): Fig. 2d, phi_J
against mu_r, has nothing to fit and must still be drawn, saying so, with its table of NaN fits
(it crashed inside matplotlib before). Sweeps that set {mu_s, mu_r} for all their points (no
column for them) are grouped by each point's resolved input, so several such sweeps make one
figure with a fit per pair."""
import json
import csv
import math
import os
import tempfile
import unittest

import figures  # analysis/ on PYTHONPATH (tests/CMakeLists.txt)
from shearjam_analysis import sweeps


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


class SetKeys(unittest.TestCase):
    def test_pairs_from_the_points_inputs(self):
        with tempfile.TemporaryDirectory() as root:
            dirs = []
            for mus, mur, phij in [(0.0, 0.0, 0.65), ("inf", "inf", 0.37)]:
                d = os.path.join(root, f"sweep_{mus}")
                dirs.append(d)
                os.makedirs(d)
                with open(os.path.join(d, "sweep.csv"), "w", newline="") as f:
                    w = csv.writer(f)
                    w.writerow(["point", "system.phi", "status", "steady", "eta_r", "eta_r_err"])
                    for x in [0.8, 0.85, 0.9]:
                        phi = round(x * phij, 4)
                        point = f"system.phi={phi}"
                        w.writerow([point, phi, "finished", "1", (1 - x) ** -2, 0.05 * (1 - x) ** -2])
                        os.makedirs(os.path.join(d, point))
                        with open(os.path.join(d, point, "summary.json"), "w") as g:
                            json.dump({"input": {"physics": {"mu_s": mus, "mu_r": mur}}}, g)
            table = sweeps.read(dirs)
            self.assertEqual(sweeps.value(table["rows"][0], "physics.mu_s"), "0")
            self.assertEqual(sweeps.value(table["rows"][3], "physics.mu_r"), "inf")
            self.assertEqual(sweeps.value(table["rows"][0], "physics.kn"), "")
            figures.make("fig1", dirs, root, title="two set pairs")
            with open(os.path.join(root, "fig1_phij.csv")) as f:
                fits = {(r["physics.mu_s"], r["physics.mu_r"]): r for r in csv.DictReader(f)}
            self.assertEqual(set(fits), {("0", "0"), ("inf", "inf")})
            self.assertAlmostEqual(float(fits[("0", "0")]["phi_J"]), 0.65, delta=1e-3)
            self.assertAlmostEqual(float(fits[("inf", "inf")]["phi_J"]), 0.37, delta=1e-3)


class Experiment(unittest.TestCase):
    """fig3's overlay of a measured flow curve: eta in Pa s becomes eta_r through the points'
    solvent viscosity; a file without the columns is refused, naming the file and the columns."""

    def sweep(self, d):
        with open(os.path.join(d, "sweep.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["point", "shear.stress", "status", "steady", "eta_r", "eta_r_err",
                        "shear_stress_Pa"])
            for s in [1, 10]:
                point = f"shear.stress={s}"
                w.writerow([point, s, "finished", "1", 20 * s, 1, 53.05 * s])
                os.makedirs(os.path.join(d, point))
                with open(os.path.join(d, point, "summary.json"), "w") as g:
                    json.dump({"input": {"physics": {"mu_s": 1, "mu_r": 0},
                                         "units": {"viscosity_Pas": 0.002}}}, g)

    def measured(self, d, name, text):
        path = os.path.join(d, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_eta_in_pascal_seconds_becomes_eta_r(self):
        with tempfile.TemporaryDirectory() as d:
            self.sweep(d)
            path = self.measured(d, "measured.csv", "sigma_Pa,eta_Pas\n10,0.04\n100,1.0\n")
            figures.make("fig3", [d], d, experiments=[path])
            with open(os.path.join(d, "fig3_experiment.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual([float(r["sigma_Pa"]) for r in rows], [10, 100])
            self.assertAlmostEqual(float(rows[0]["eta_r"]), 20.0, places=12)
            self.assertAlmostEqual(float(rows[1]["eta_r"]), 500.0, places=12)
            self.assertTrue(os.path.getsize(os.path.join(d, "fig3.png")) > 0)

    def test_a_file_without_the_columns_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            self.sweep(d)
            path = self.measured(d, "bad.csv", "stress,viscosity\n10,0.04\n")
            with self.assertRaises(SystemExit) as e:
                figures.make("fig3", [d], d, experiments=[path])
            self.assertIn("bad.csv", str(e.exception))
            self.assertIn("sigma_Pa", str(e.exception))
            self.assertFalse(os.path.exists(os.path.join(d, "fig3_experiment.csv")))


class Fig4(unittest.TestCase):
    """Fig. 4 compares the pairs at one stress: the largest both have finished (a pair that
    jammed at 1000 does not move the panels off 500); --xi draws correlation.py's block errors
    and refuses rows of runs outside the sweeps."""

    def sweep(self, d, mur, stresses):
        os.makedirs(d)
        with open(os.path.join(d, "sweep.csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["point", "shear.stress", "status", "steady", "eta_r", "eta_r_err",
                        "correlation_length", "correlation_alpha", "xi_over_2a"])
            for s, status in stresses:
                point = f"shear.stress={s}"
                w.writerow([point, s, status, "1", 10, 1, 1.5, 2.0, 0.75])
                os.makedirs(os.path.join(d, point))
                with open(os.path.join(d, point, "summary.json"), "w") as g:
                    json.dump({"input": {"physics": {"mu_s": 1, "mu_r": mur}}}, g)
                with open(os.path.join(d, point, "correlation.csv"), "w") as g:
                    g.write("r,r_over_Lz,c,pairs\n")
                    for r in (1.875, 2.125, 2.375):
                        g.write(f"{r},{r / 30},{2.0 * math.exp(-r / 1.5)},100\n")

    def test_the_common_stress_and_block_errors(self):
        with tempfile.TemporaryDirectory() as root:
            roll, slide = os.path.join(root, "roll"), os.path.join(root, "slide")
            self.sweep(roll, 0.5, [(1000, "jammed"), (500, "finished"), (10, "finished")])
            self.sweep(slide, 0, [(500, "finished"), (10, "finished")])
            table = sweeps.read([roll, slide])
            self.assertEqual(figures.network_stress(sweeps.group(table, list(figures.PAIRS))), 500)
            xi = os.path.join(root, "xi.csv")
            with open(xi, "w") as f:
                f.write("run,interval_strain,xi,xi_err\n")
                for d in (roll, slide):
                    for s in (10, 500):
                        f.write(f"{d}/shear.stress={s},0.1,1.5,0.1\n")
            figures.make("fig4", [roll, slide], root, xi_csv=[xi])
            with open(os.path.join(root, "fig4_correlation.csv")) as f:
                rows = list(csv.DictReader(f))
            self.assertEqual({r["sigma"] for r in rows}, {"500.0"})
            self.assertEqual(len(rows), 6)
            with open(xi, "a") as f:
                f.write(f"{root}/elsewhere,0.1,1.5,0.1\n")
            with self.assertRaises(SystemExit) as e:
                figures.make("fig4", [roll, slide], root, xi_csv=[xi])
            self.assertIn("elsewhere", str(e.exception))


if __name__ == "__main__":
    unittest.main()
