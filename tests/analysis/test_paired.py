#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Blocked errors: white noise gives sigma/sqrt(n) (within 15%); AR(1) series with r = 0.9 give
the larger sqrt((1+r)/(1-r)) sigma/sqrt(n) (median within 10%, never below 0.85 of it), which
the naive error misses. A paired difference of two series sharing one noise resolves a shift far below
either's error; series that are not one trajectory are refused."""
import csv
import math
import os
import tempfile
import unittest

import numpy as np

import paired  # analysis/ on PYTHONPATH (tests/CMakeLists.txt)
from shearjam_analysis.statistics import blocked_error


def write_run(d, strain, eta, n1, n2, dt):
    os.makedirs(d)
    with open(os.path.join(d, "series.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["strain", "dt", "eta_r", "N1", "N2"])
        for row in zip(strain, dt, eta, n1, n2):
            w.writerow([repr(float(v)) for v in row])


class Blocking(unittest.TestCase):
    def test_white_noise(self):
        x = np.random.default_rng(1).normal(0, 2, 4096)
        self.assertAlmostEqual(blocked_error(x) / (2 / 64), 1, delta=0.15)

    def test_correlated(self):
        # The largest over block sizes is conservative: its few-block estimates are noisy, and
        # the maximum picks the high ones (measured: 0.90-1.61 of the exact error over 12 seeds).
        r, n = 0.9, 2 ** 15
        expected = math.sqrt((1 + r) / (1 - r)) / math.sqrt(1 - r * r) / math.sqrt(n)
        ratios = []
        for seed in range(12):
            noise = np.random.default_rng(seed).normal(size=n)
            x = np.zeros(n)
            for k in range(1, n):
                x[k] = r * x[k - 1] + noise[k]
            ratios.append(blocked_error(x) / expected)
            self.assertLess(x.std() / math.sqrt(n), 0.5 * expected, "the naive error misses it")
        self.assertAlmostEqual(float(np.median(ratios)), 1, delta=0.1)
        self.assertGreater(min(ratios), 0.85)
        self.assertLess(max(ratios), 1.8)

    def test_paired_shift(self):
        rng = np.random.default_rng(3)
        n = 400
        strain = np.linspace(0.05, 20, n)
        common = rng.normal(30, 3, n)
        with tempfile.TemporaryDirectory() as t:
            a, b, c = (os.path.join(t, s) for s in "abc")
            zero, dt = np.zeros(n), np.full(n, 1e-3)
            write_run(a, strain, common, zero, zero, dt)
            write_run(b, strain, common * 0.99 + rng.normal(0, 0.01, n), zero, zero, dt)
            out, kept = paired.paired(a, b, 1.0)
            self.assertEqual(kept, int(np.sum(strain > 1.0)))
            ma, ea, mb, eb, d, ed = out["eta_r"]
            self.assertLess(ed, 0.05 * ea)
            self.assertAlmostEqual(d, -0.01 * ma, delta=3 * ed + 1e-3)
            write_run(c, strain, common, zero, zero, dt * 2)
            with self.assertRaises(SystemExit):
                paired.paired(a, c, 1.0)


if __name__ == "__main__":
    unittest.main()
