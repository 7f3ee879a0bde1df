#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""analysis/correlation.py against independent computations: the exponential fit recovers an
exact alpha exp(-r/xi); the binned pair sums equal a brute-force search over the 27 sheared
images; interval means weight each frame by its duration. (On a real run, its c(r) at the run's
own interval reproduces the run's correlation_length to 1e-9: perf/NOTES.md, session 37.)"""
import itertools
import unittest

import numpy as np

import correlation  # analysis/ on PYTHONPATH (tests/CMakeLists.txt)


class Fit(unittest.TestCase):
    def test_an_exact_exponential_is_recovered(self):
        r = (np.arange(40) + 0.5) * correlation.BIN
        counts = np.where(r > 1.8, 100.0 + 7 * np.arange(40), 0.0)
        c = 0.3 * np.exp(-r / 2.7)
        c[r > 6] = -1e-3  # the fit stops where c turns non-positive
        xi, alpha, used, rmin, rmax = correlation.fit_exponential(c * counts, counts)
        self.assertAlmostEqual(xi, 2.7, places=10)
        self.assertAlmostEqual(alpha, 0.3, places=10)
        self.assertEqual((rmin, rmax), (r[r > 1.8][0], r[r <= 6][-1]))
        self.assertEqual(used, int(((r > 1.8) & (r <= 6)).sum()))


class PairSums(unittest.TestCase):
    def test_equal_a_search_over_the_sheared_images(self):
        rng = np.random.default_rng(3)
        L = np.array([9.0, 7.0, 8.0])
        offset = 2.3  # the image at y + Ly is shifted by +offset in x
        x = rng.random((60, 3)) * L
        v = rng.normal(size=(60, 3))
        bins = int(0.5 * L.min() / correlation.BIN)
        sums, counts = correlation.pair_sums(x, v, L, offset, bins)
        ref_s, ref_c = np.zeros(bins), np.zeros(bins)
        for i, j in itertools.combinations(range(60), 2):
            d = min(np.linalg.norm(x[j] + [nx * L[0] + ny * offset, ny * L[1], nz * L[2]] - x[i])
                    for nx, ny, nz in itertools.product((-1, 0, 1), repeat=3))
            b = int(d / correlation.BIN)
            if b < bins:
                ref_s[b] += v[i] @ v[j]
                ref_c[b] += 1
        np.testing.assert_array_equal(counts, ref_c)
        np.testing.assert_allclose(sums, ref_s, rtol=0, atol=1e-12)
        self.assertGreater(ref_c.sum(), 100)


class IntervalMeans(unittest.TestCase):
    def test_frames_are_weighted_by_their_duration(self):
        v = np.array([[[1.0, 0, 0]], [[2.0, 0, 0]], [[5.0, 0, 0]], [[7.0, 0, 0]]])
        time = np.array([11.0, 14.0, 15.0, 17.0])
        groups = correlation.interval_means(v, time, 10.0, 2)
        self.assertEqual([last for _, last in groups], [1, 3])
        self.assertAlmostEqual(groups[0][0][0, 0], (1 * 1 + 2 * 3) / 4)
        self.assertAlmostEqual(groups[1][0][0, 0], (5 * 1 + 7 * 2) / 3)
        self.assertEqual(len(correlation.interval_means(v, time, 10.0, 3)), 1)  # a partial group is dropped


if __name__ == "__main__":
    unittest.main()
