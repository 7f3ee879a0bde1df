#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""A dynamic LF_DEM run against shearjam runs of the same configuration, in one strain window.

    analysis/lfdem_dynamic.py LFDEM_CSV RUN [RUN ...] [--from STRAIN] [--to STRAIN]

LFDEM_CSV: LF_DEM's data rows as CSV ('#' lines are comments) with the columns strain, shear_rate, eta_r, N1,
N2, pressure, contact_number (e.g. docs/validation/lfdem/dynamic/lfdem_B_data.csv). LF_DEM's rows
are instantaneous values at the output strain; shearjam's series.csv rows are averages over each
output interval of every step (contacts_per_particle alone is instantaneous, at the row's end).
The window is the same strain for all: LF_DEM's rows with FROM < strain <= TO, shearjam's rows
whose interval lies in [FROM, TO]. FROM defaults to the first run's run.transient_strain, TO to
the shortest run's end. Errors are blocked standard errors (shearjam_analysis.statistics.blocked_error:
the largest over power-of-2 block sizes that leave >= 8 blocks). The differences from LF_DEM are
in combined sigmas, sqrt(err_a^2 + err_b^2). Where a run has LF_DEM's row count in the window,
the row-by-row difference (run - LF_DEM) and its blocked error are given too ("paired"): the right
test when both codes follow one trajectory (same configuration, same scheme), since then their
fluctuations are shared; the sampling difference (instant vs interval average) only adds noise to
it. Prints a Markdown table."""
import argparse
import json
import math
import os

import numpy as np

from shearjam_analysis.statistics import blocked_error
from shearjam_analysis.tables import read_numbers as read_csv

# quantity: (LF_DEM column, shearjam series.csv column)
QUANTITIES = {
    "eta_r": ("eta_r", "eta_r"),
    "shear rate": ("shear_rate", "shear_rate"),
    "N1": ("N1", "N1"),
    "N2": ("N2", "N2"),
    "pressure": ("pressure", "pressure"),
    "contacts/particle": ("contact_number", "contacts_per_particle"),
}


def spacing(strains):
    return float(np.median(np.diff(strains)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("lfdem")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--from", dest="start", type=float)
    ap.add_argument("--to", dest="end", type=float)
    args = ap.parse_args()

    lf = read_csv(args.lfdem)
    runs = [read_csv(os.path.join(r, "series.csv")) for r in args.runs]
    start = args.start
    if start is None:
        with open(os.path.join(args.runs[0], "summary.json")) as f:
            start = json.load(f)["transient_strain"]
    end = args.end
    if end is None:
        end = min([lf[-1]["strain"]] + [r[-1]["strain"] for r in runs])

    s = np.array([r["strain"] for r in lf])
    tol = 0.5 * spacing(s)
    # integer multiples of the output strain: LF_DEM's rows are at them, shearjam's just past them
    end = round(end / (2 * tol)) * 2 * tol
    sel = [r for r, x in zip(lf, s) if start + tol < x <= end + tol]
    series = {"LF_DEM": {q: np.array([r[c] for r in sel]) for q, (c, _) in QUANTITIES.items()}}
    for path, rows in zip(args.runs, runs):
        t = np.array([r["strain"] for r in rows])
        tol_r = 0.5 * spacing(t)
        prev = np.concatenate([[0.0], t[:-1]])
        keep = [k for k in range(len(rows)) if prev[k] >= start - tol_r and t[k] <= end + tol_r]
        series[os.path.basename(os.path.normpath(path))] = {
            q: np.array([rows[k][c] for k in keep]) for q, (_, c) in QUANTITIES.items()}

    names = list(series)
    n = {k: len(v["eta_r"]) for k, v in series.items()}
    print(f"Window: strain {start:g} to {end:g}; rows: "
          + ", ".join(f"{k} {n[k]}" for k in names) + "\n")
    pair = [k for k in names[1:] if n[k] == n["LF_DEM"]]
    head = (["quantity"] + names + [f"{k} - LF_DEM [sigma]" for k in names[1:]]
            + [f"{k} - LF_DEM paired [sigma]" for k in pair])
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for q in QUANTITIES:
        stats = {k: (series[k][q].mean(), blocked_error(series[k][q])) for k in names}
        m0, e0 = stats["LF_DEM"]
        cells = [q] + [f"{m:.4g} ± {e:.2g}" for m, e in stats.values()]
        for k in names[1:]:
            m, e = stats[k]
            c = math.hypot(e, e0)
            cells.append(f"{m - m0:+.3g} ({(m - m0) / c:+.1f})" if c > 0 else f"{m - m0:+.3g}")
        for k in pair:
            d = series[k][q] - series["LF_DEM"][q]
            e = blocked_error(d)
            cells.append(f"{d.mean():+.3g} ± {e:.2g} ({d.mean() / e:+.1f})" if e > 0
                         else f"{d.mean():+.3g}")
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
