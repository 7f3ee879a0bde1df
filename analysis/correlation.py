#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""c(r) and xi of a run's non-affine velocities over longer averaging intervals, with block errors.

  correlation.py RUN_DIR... [--intervals 0.1,0.5,1] [--blocks 5] [--out CSV]

The run writes c(r) for one interval, its output_strain (docs/paper.md). The paper averages the
velocities "over a time interval corresponding to approximately a single particle displacement due
to mean flow", which this script does not pin to one number: it rebuilds the interval means from
the trajectory's per-frame means (the non-affine displacement adds up, so the mean over k frames
is their dt-weighted mean), bins the pair sums as the run does (0.25a, out to half the shortest
side, positions at each interval's end, the Lees-Edwards minimum image) over the steady window
(the frames that end past the run's transient, as the run takes its samples), and fits c = alpha exp(-r/xi) with the run's rule
(sim/Correlation.cpp: weighted log-linear from the first bin with pairs to the last before c
turns non-positive, weights count*c^2). The error of xi is the scatter of the fits of B
contiguous blocks of the window, divided by sqrt(B). One row per run and interval.
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

from shearjam_analysis import runs

BIN = 0.25  # [a], kCorrelationBin in src/run/CorrelationSampling.hpp


def fit_exponential(sums, counts, width=BIN):
    """(xi, alpha, bins used, r_min, r_max) of ln c = ln alpha - r/xi; xi NaN under 2 bins."""
    sums, counts = np.asarray(sums, float), np.asarray(counts, float)
    nonzero = np.nonzero(counts > 0)[0]
    r, y, w = [], [], []
    for b in range(nonzero[0] if len(nonzero) else len(counts), len(counts)):
        if counts[b] <= 0:
            break
        c = sums[b] / counts[b]
        if not c > 0:
            break
        r.append((b + 0.5) * width), y.append(math.log(c)), w.append(counts[b] * c * c)
    if len(r) < 2:
        return math.nan, math.nan, len(r), math.nan, math.nan
    r, y, w = map(np.array, (r, y, w))
    sw, sx, sy = w.sum(), (w * r).sum(), (w * y).sum()
    sxx, sxy = (w * r * r).sum(), (w * r * y).sum()
    det = sw * sxx - sx * sx
    if not det > 0:
        return math.nan, math.nan, len(r), r[0], r[-1]
    slope = (sw * sxy - sx * sy) / det
    intercept = (sy - slope * sx) / sw
    return -1 / slope, math.exp(intercept), len(r), r[0], r[-1]


def pair_sums(position, velocity, box, offset, bins, width=BIN):
    """Binned sums of v_i.v_j and pair counts over i < j (Lees-Edwards minimum image)."""
    n = len(position)
    sums, counts = np.zeros(bins), np.zeros(bins)
    L = np.asarray(box, float)
    for i in range(n - 1):
        d = position[i + 1:] - position[i]
        up, down = d[:, 1] > 0.5 * L[1], d[:, 1] < -0.5 * L[1]
        d[:, 1] -= L[1] * up - L[1] * down
        d[:, 0] -= offset * up - offset * down
        for a in (0, 2):
            d[:, a] -= L[a] * np.floor(d[:, a] / L[a] + 0.5)
        b = (np.sqrt((d * d).sum(axis=1)) / width).astype(int)
        keep = b < bins
        dots = velocity[i + 1:] @ velocity[i]
        sums += np.bincount(b[keep], weights=dots[keep], minlength=bins)[:bins]
        counts += np.bincount(b[keep], minlength=bins)[:bins]
    return sums, counts


def interval_means(mean_velocity, time, start_time, k):
    """Groups of k consecutive frames: the dt-weighted mean of their interval means, and the index
    of each group's last frame. Frame f's interval runs from time[f-1] (start_time for f = 0)."""
    t0 = np.concatenate(([start_time], time[:-1]))
    dt = time - t0
    out = []
    for last in range(k - 1, len(time), k):
        g = slice(last - k + 1, last + 1)
        w = dt[g]
        out.append(((mean_velocity[g] * w[:, None, None]).sum(axis=0) / w.sum(), last))
    return out


def analyse(run, interval, blocks):
    """One row: xi, alpha and the block error of xi for averaging INTERVAL (in strain)."""
    output = float(run.summary["correlation_window_strain"])
    k = int(round(interval / output))
    if k < 1 or abs(k * output - interval) > 1e-9 * max(1.0, interval):
        raise SystemExit(f"{run.directory}: --intervals {interval:g} is not a multiple of the "
                         f"run's output_strain {output:g}")
    transient = float(run.summary["transient_strain"])
    v = run._file["particles/all/nonaffine_velocity_mean/value"][()]
    # The window, as the run takes its samples (Run.cpp): the frames that end past the transient.
    first = int(np.searchsorted(run.strain, transient, side="right"))
    start = run.time[first - 1] if first > 0 else 0.0
    groups = interval_means(v[first:], run.time[first:], start, k)
    if not groups:
        raise SystemExit(f"{run.directory}: no interval of {interval:g} strain in its window")
    L = run.box
    bins = int(0.5 * L.min() / BIN)
    per = [pair_sums(run.position[first + last], vbar, L, run.offset[first + last], bins)
           for vbar, last in groups]
    total = fit_exponential(sum(s for s, _ in per), sum(c for _, c in per))
    xs = []
    if blocks >= 2 and len(per) >= blocks:
        for part in np.array_split(np.arange(len(per)), blocks):
            xs.append(fit_exponential(sum(per[j][0] for j in part),
                                      sum(per[j][1] for j in part))[0])
    xs = np.array([x for x in xs if math.isfinite(x)])
    err = xs.std(ddof=1) / math.sqrt(len(xs)) if len(xs) >= 2 else math.nan
    return {"run": run.directory, "interval_strain": interval, "samples": len(groups),
            "blocks": len(xs), "xi": total[0], "xi_err": err, "xi_over_2a": total[0] / 2,
            "alpha": total[1], "fit_bins": total[2], "r_min": total[3], "r_max": total[4],
            "L_min": L.min()}


FIELDS = ["run", "interval_strain", "samples", "blocks", "xi", "xi_err", "xi_over_2a", "alpha",
          "fit_bins", "r_min", "r_max", "L_min"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--intervals", default="0.1,0.5,1",
                    help="averaging intervals in strain, multiples of the runs' output_strain")
    ap.add_argument("--blocks", type=int, default=5, help="blocks of the window for xi's error")
    ap.add_argument("--out", help="CSV to write (default: stdout)")
    a = ap.parse_args()
    intervals = [float(x) for x in a.intervals.split(",")]
    rows = []
    for d in a.runs:
        run = runs.load(d)
        if not run.frames or "correlation_window_strain" not in run.summary:
            raise SystemExit(f"{d}: needs trajectory.h5 and a summary.json with "
                             "correlation_window_strain")
        rows += [analyse(run, t, a.blocks) for t in intervals]
    f = open(a.out, "w", newline="") if a.out else sys.stdout
    w = csv.DictWriter(f, fieldnames=FIELDS)
    w.writeheader()
    w.writerows(rows)
    if a.out:
        f.close()
        print(a.out)


if __name__ == "__main__":
    main()
