# SPDX-License-Identifier: BSD-3-Clause
"""Errors of time series whose samples are correlated."""
import math

import numpy as np


def blocked_error(x):
    """Standard error of the mean of a correlated series: the largest over block sizes (powers of
    2) that leave at least 8 blocks (Flyvbjerg & Petersen 1989)."""
    x = np.asarray(x, dtype=float)
    best, size = 0.0, 1
    while len(x) // size >= 8:
        n = len(x) // size
        means = x[: n * size].reshape(n, size).mean(axis=1)
        best = max(best, means.std(ddof=1) / math.sqrt(n))
        size *= 2
    return best
