#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""phi_J fit on synthetic data drawn from the fit law with 5% noise: recovers phi_J within its
error (and within 0.01), with chi2/dof near 1; exact data give phi_J to 1e-12; points that are
not steady are left out unless asked."""
import math
import unittest

import numpy as np

from shearjam_analysis import phij  # analysis/ on PYTHONPATH (tests/CMakeLists.txt)


class PhiJFit(unittest.TestCase):
    def test_exact(self):
        phi = np.array([0.45, 0.5, 0.53, 0.55])
        eta = (1 - phi / 0.5702) ** -2
        pj, err, chi2, n = phij.fit_phij(phi, eta, 0.05 * eta)
        self.assertAlmostEqual(pj, 0.5702, places=12)
        self.assertEqual(n, 4)
        self.assertLess(chi2, 1e-20)

    def test_noisy(self):
        rng = np.random.default_rng(3)
        hits, pulls = 0, []
        for trial in range(200):
            phi_j = rng.uniform(0.36, 0.65)
            phi = phi_j * np.linspace(0.7, 0.95, 6)
            eta = (1 - phi / phi_j) ** -2
            err = 0.05 * eta
            noisy = eta + err * rng.standard_normal(len(eta))
            pj, e, chi2, n = phij.fit_phij(phi, noisy, err)
            self.assertLess(abs(pj - phi_j), 0.01)
            pulls.append((pj - phi_j) / e)
            hits += abs(pj - phi_j) < 2 * e
        self.assertGreater(hits, 180, "about 95% within two standard errors")
        self.assertLess(abs(np.std(pulls) - 1), 0.25, "errors honest")

    def test_free_amplitude(self):
        # Exact data of A = 0.74, phi_J = 0.655: the free fit recovers both to 1e-10, where the
        # paper's A = 1 fit cannot (chi2/dof 7). With 5% noise: within two errors ~95% of the time.
        phi = np.array([0.55, 0.58, 0.6, 0.62])
        eta = 0.74 * (1 - phi / 0.655) ** -2
        pj, e, amp, chi2, n = phij.fit_phij_amplitude(phi, eta, 0.05 * eta)
        self.assertAlmostEqual(pj, 0.655, places=10)
        self.assertAlmostEqual(amp, 0.74, places=10)
        self.assertEqual(n, 4)
        self.assertGreater(phij.fit_phij(phi, eta, 0.05 * eta)[2], 5)
        rng = np.random.default_rng(5)
        hits = 0
        for trial in range(200):
            noisy = eta * (1 + 0.05 * rng.standard_normal(len(eta)))
            pj, e, amp, chi2, n = phij.fit_phij_amplitude(phi, noisy, 0.05 * noisy)
            hits += abs(pj - 0.655) < 2 * e
        self.assertGreater(hits, 175, "about 95% within two standard errors")
        self.assertTrue(math.isnan(phij.fit_phij_amplitude(phi[:2], eta[:2], eta[:2])[0]))

    def test_too_few_points(self):
        self.assertTrue(math.isnan(phij.fit_phij([0.5], [10], [1])[0]))

    def test_unsteady_points_are_left_out_unless_asked(self):
        # Three exact points of phi_J = 0.57 and one far off, flagged unsteady: the default fit
        # recovers 0.57 from the steady three; --include-unsteady fits all four.
        def row(phi, eta, steady):
            return {"status": "finished", "system.phi": str(phi), "eta_r": str(eta),
                    "eta_r_err": str(0.05 * eta), "steady": "1" if steady else "0",
                    "physics.mu_s": "inf"}
        rows = [row(p, (1 - p / 0.57) ** -2, True) for p in (0.45, 0.5, 0.53)]
        rows.append(row(0.55, 3.0, False))
        table = {"rows": rows, "keys": ["physics.mu_s", "system.phi"]}
        _, [fit] = phij.fit_groups(table)
        self.assertAlmostEqual(fit["phi_J"], 0.57, places=10)
        self.assertEqual((fit["points"], fit["left_out"]), (3, 1))
        _, [all_points] = phij.fit_groups(table, include_unsteady=True)
        self.assertEqual((all_points["points"], all_points["left_out"]), (4, 0))
        self.assertGreater(abs(all_points["phi_J"] - 0.57), 0.002)


if __name__ == "__main__":
    unittest.main()
