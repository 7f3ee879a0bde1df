#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""shearjam's first velocity evaluation of a frozen configuration (`shearjam evaluate`) against
LF_DEM's (tests/data/lfdem/<case>/, its README: LF_DEM 00fa7cc0, the t = 0 output row).

    analysis/lfdem_frozen.py compare EVAL_DIR LFDEM_CASE_DIR
    analysis/lfdem_frozen.py table SHEARJAM_BINARY [--out TABLE.md]

`table` evaluates the five committed cases (inputs/lfdem_frozen_*.toml) in LF_DEM's conventions,
with each convention switched back to shearjam's alone, and in shearjam's, and writes the
differences from LF_DEM (the share of each convention).

LF_DEM's frame has the gradient along z: (x, y, z)_LF = (x, z, y) here, and the swap flips the
sign of pseudovectors (its Omega_inf = +gammadot/2 e_y, ours -gammadot/2 e_z)."""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

from shearjam_analysis.tables import read_json, read_numbers

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def lfdem_case(case_dir):
    """LF_DEM's non-affine U, Omega in shearjam's frame, and its data row."""
    p = read_numbers(os.path.join(case_dir, "particles.csv"))
    U = np.array([[r["derived_na_velocity_x"], r["derived_na_velocity_z"], r["derived_na_velocity_y"]]
                  for r in p])
    W = -np.array([[r["derived_na_angular_velocity_x"], r["derived_na_angular_velocity_z"],
                    r["derived_na_angular_velocity_y"]] for r in p])
    return U, W, read_numbers(os.path.join(case_dir, "data_row.csv"))[0]


def evaluation(eval_dir):
    e = read_json(os.path.join(eval_dir, "evaluation.json"))
    rows = read_numbers(os.path.join(eval_dir, "evaluation.csv"))
    U = np.array([[r["U_" + c] for c in "xyz"] for r in rows])
    W = np.array([[r["Omega_" + c] for c in "xyz"] for r in rows])
    return U, W, e


def compare(eval_dir, case_dir):
    """Relative differences (shearjam - LF_DEM): eta_r and the rate; N1, N2 over eta_r (the stress
    scale: both are small); |dU|/|U| and |dOmega|/|Omega| over all particles."""
    U, W, e = evaluation(eval_dir)
    Ul, Wl, row = lfdem_case(case_dir)
    if U.shape != Ul.shape:
        raise SystemExit(f"{eval_dir}: {len(U)} particles, {case_dir}: {len(Ul)}")
    eta = row["viscosity"]
    rate = e["shear_rate"]
    return {
        "eta_r": e["eta_r"] / eta - 1,
        "rate": rate / row["shear_rate"] - 1,
        "N1": (e["N1"] / rate - row["N1_viscosity"]) / eta,
        "N2": (e["N2"] / rate - row["N2_viscosity"]) / eta,
        "U": float(np.linalg.norm(U - Ul) / np.linalg.norm(Ul)),
        "Omega": float(np.linalg.norm(W - Wl) / np.linalg.norm(Wl)),
        "eta_r_shearjam": e["eta_r"],
        "eta_r_lfdem": eta,
    }


CASES = [  # input, LF_DEM output, what it is
    ("B", "B_t0", "phi 0.55, frictionless, rate, t = 0 (no contacts)"),
    ("A_stress", "A_snapshot/stress_control", "phi 0.50 {1,0} snapshot, 377 contacts, sigma/sigma0 = 10"),
    ("A_rate", "A_snapshot/rate_control", "the same snapshot, rate control"),
    ("R_t0", "R/t0", "phi 0.30, 305 contacts, rate, t = 0"),
    ("R_snapshot", "R/snapshot_strain0.3", "phi 0.30 snapshot at strain 0.3, 219 contacts"),
]
VARIANTS = [  # name, --set options on top of the lfdem inputs
    ("lfdem", []),
    ("one_body_stresslet = einstein", ["physics.one_body_stresslet=einstein"]),
    ("squeeze_log_term = included", ["physics.squeeze_log_term=included"]),
    ("stresslet_lever = separation", ["physics.stresslet_lever=separation", "physics.stresslet=dipole"]),
    ("spring_scaling = none", ["physics.spring_scaling=none"]),
    ("rolling_lever = reduced", ["physics.rolling_lever=reduced"]),
    ("repulsion_scaling = plain", ["physics.repulsion_scaling=plain"]),
    ("shearjam (all)", ["physics.conventions=shearjam"]),
]


def table(binary, out):
    lines = ["| variant | " + " | ".join(c[0] for c in CASES) + " |",
             "|---|" + "---|" * len(CASES)]
    detail = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, sets in VARIANTS:
            cells = []
            for case, data, _ in CASES:
                d = os.path.join(tmp, f"{case}-{len(cells)}-{abs(hash(name))}")
                cmd = [binary, "evaluate", os.path.join(ROOT, "inputs", f"lfdem_frozen_{case}.toml"),
                       "--out", d] + sum((["--set", s] for s in sets), [])
                subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL,
                               env=dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "1")))
                r = compare(d, os.path.join(ROOT, "tests", "data", "lfdem", data))
                cells.append(f"{100 * r['eta_r']:+.3f}% (U {r['U']:.1e})")
                detail.append((name, case, r))
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    text += ("\nEach cell: eta_r of shearjam relative to LF_DEM's, and |dU|/|U| of the non-affine "
             "velocities. Cases: " + "; ".join(f"{c}: {w}" for c, _, w in CASES) + ".\n")
    if out:
        with open(out, "w") as f:
            f.write(text)
    print(text)
    return detail


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    c = sub.add_parser("compare")
    c.add_argument("eval_dir")
    c.add_argument("case_dir")
    t = sub.add_parser("table")
    t.add_argument("binary")
    t.add_argument("--out")
    a = ap.parse_args(argv)
    if a.cmd == "compare":
        r = compare(a.eval_dir, a.case_dir)
        print(f"eta_r {r['eta_r_shearjam']:.6g} (LF_DEM {r['eta_r_lfdem']:.6g}): {r['eta_r']:+.2e}; "
              f"rate {r['rate']:+.2e}; N1 {r['N1']:+.2e}, N2 {r['N2']:+.2e} of eta_r; "
              f"|dU|/|U| {r['U']:.2e}, |dOmega|/|Omega| {r['Omega']:.2e}")
    else:
        table(a.binary, a.out)


if __name__ == "__main__":
    main(sys.argv[1:])
