#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""phi_J of each group of a volume-fraction scan (shearjam_analysis.phij: the fit and the groups).

usage: phij.py SWEEP_DIR [...] [--by KEY ...]   -> SWEEP_DIR/phij.csv, one row per group
Groups are the points with equal values of every varied key except system.phi (or --by). Points
that shear-jammed, failed, or have eta_r_err = 0 are left out, and so are those whose summary.json
does not say "steady": true, unless --include-unsteady.
"""
import argparse
import csv
import os

from shearjam_analysis import sweeps
from shearjam_analysis.phij import fit_groups

def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--by", nargs="*")
    ap.add_argument("--include-unsteady", action="store_true",
                    help="fit the points that are not in steady state too")
    a = ap.parse_args()
    table = sweeps.read(a.dirs)
    keys, rows = fit_groups(table, a.by, a.include_unsteady)
    path = os.path.join(a.dirs[0], "phij.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys + ["phi_J", "phi_J_err", "chi2_dof", "points",
                                                "left_out", "phi_J_free", "phi_J_free_err",
                                                "amplitude", "chi2_dof_free"])
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(", ".join(f"{k}={r[k]}" for k in keys),
              f"phi_J = {r['phi_J']:.4f} +- {r['phi_J_err']:.4f} (chi2/dof {r['chi2_dof']:.2f}, "
              f"{r['points']} points, {r['left_out']} unsteady left out); free amplitude: "
              f"{r['phi_J_free']:.4f} +- {r['phi_J_free_err']:.4f}, A = {r['amplitude']:.3g}")
    print(path)


if __name__ == "__main__":
    main()
