#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Two runs of one trajectory that differ only in what they measure (e.g. physics.stresslet under
rate control): the per-row differences of eta_r, N1, N2 over the rows after the transient, with
blocked standard errors. Paired, the trajectory's own fluctuations cancel, so the difference is
resolved far below either run's error.

    analysis/paired.py RUN_A RUN_B [--transient STRAIN]    # prints a Markdown table (B - A)

The two series must agree in strain and dt row by row (else: not one trajectory, refused)."""
import argparse
import json
import os
import sys

import numpy as np

from shearjam_analysis.statistics import blocked_error
from shearjam_analysis.tables import read_rows

OBSERVABLES = ("eta_r", "N1", "N2")


def rows(run):
    return read_rows(os.path.join(run, "series.csv"))


def paired(a, b, transient):
    ra, rb = rows(a), rows(b)
    if len(ra) != len(rb):
        sys.exit(f"{a}, {b}: {len(ra)} and {len(rb)} rows: not one trajectory")
    for x, y in zip(ra, rb):
        if x["strain"] != y["strain"] or x["dt"] != y["dt"]:
            sys.exit(f"{a}, {b}: rows differ at strain {x['strain']}: not one trajectory")
    keep = [k for k, x in enumerate(ra) if float(x["strain"]) > transient]
    out = {}
    for q in OBSERVABLES:
        va = np.array([float(ra[k][q]) for k in keep])
        vb = np.array([float(rb[k][q]) for k in keep])
        d = vb - va
        out[q] = (va.mean(), blocked_error(va), vb.mean(), blocked_error(vb), d.mean(),
                  blocked_error(d))
    return out, len(keep)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--transient", type=float, help="default: run A's summary.json transient")
    args = ap.parse_args()
    transient = args.transient
    if transient is None:
        with open(os.path.join(args.a, "summary.json")) as f:
            transient = json.load(f)["transient_strain"]
    out, n = paired(args.a, args.b, transient)
    la, lb = os.path.basename(args.a.rstrip("/")), os.path.basename(args.b.rstrip("/"))
    print(f"{n} rows after strain {transient:g}; stresses in eta0*gammadot\n")
    print(f"| | {la} | {lb} | {lb} - {la} (paired) | relative |")
    print("|---|---|---|---|---|")
    for q, (ma, ea, mb, eb, d, ed) in out.items():
        print(f"| {q} | {ma:.4g} ± {ea:.2g} | {mb:.4g} ± {eb:.2g} | {d:+.4g} ± {ed:.2g} "
              f"| {100 * d / ma:+.2f} % |")


if __name__ == "__main__":
    main()
