#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The validation tables (docs/validation/TABLES.md): every point of the Fig. 1 and Fig. 2a/2c
sweeps with its N, strain averaged, steady verdict and errors, and the phi_J fits beside the
paper's values.

usage: validation_report.py [--f1 DIR ...] [--f2a DIR ...] [--out FILE]
Defaults: docs/validation/f1 (and its checks: the stiff-contact series f1_stiffness_*,
f1_size_frictionless, f1_kn_transient), docs/validation/f2a and docs/validation/f2a_lfdem, into
docs/validation/TABLES.md. Missing sweeps are skipped; a sweep's sweep.csv is rewritten by
`shearjam sweep FILE --out DIR --dry-run`.
"""
import argparse
import json
import math
import os

from shearjam_analysis import phij, sweeps
from shearjam_analysis.sweeps import number

here = os.path.dirname(os.path.abspath(__file__))

# Singh et al., Fig. 1: phi_J and the isostatic Z of each constraint type.
PAPER = {("0", "0"): (0.6477, 6.0), ("inf", "0"): (0.5702, 4.0), ("inf", "inf"): (0.3648, 2.4)}
PAIRS = ["physics.mu_s", "physics.mu_r"]


def fmt(v, e=None, digits=3):
    if v is None or not math.isfinite(v):
        return "–"
    if e is None or not math.isfinite(e):
        return f"{v:.{digits}g}"
    return f"{v:.{digits}g} ± {e:.2g}"


def summary(row):
    path = os.path.join(row["dir"], "summary.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)


def verdict(row):
    s = summary(row)
    if row["status"] == "missing" and os.path.exists(os.path.join(row["dir"], "checkpoint.h5")):
        return "unfinished (resumes from its checkpoint)"
    if row["status"] != "finished":
        return row["status"]
    if "steady" not in s:
        return "not judged"
    return "steady" if s["steady"] else "**not steady**: " + s.get("steady_reason", "")


def f1_tables(d, title):
    table = sweeps.read(d)
    out = [f"## {title}\n",
           "| {μs, μr} | φ | N | k_n | η_r | paper's law (1 − φ/φ_J)^−2 | Z | strain averaged | "
           "verdict |", "|---|---|---|---|---|---|---|---|---|"]
    for values, rows in sweeps.group(table, PAIRS):
        pair = ", ".join(values)
        pj = PAPER.get(tuple(pair.split(", ")), (math.nan, math.nan))[0]
        for r in sorted(rows, key=lambda r: number(r, "system.phi")):
            s = summary(r)
            phi = number(r, "system.phi")
            law = (1 - phi / pj) ** -2 if phi < pj else math.nan
            n = s.get("input", {}).get("system", {}).get("N", "–")
            kn = s.get("input", {}).get("physics", {}).get("kn", "–")
            kn = f"{kn:g}" if isinstance(kn, float) else kn
            out.append(f"| {{{pair}}} | {phi:g} | {n} | {kn} | "
                       f"{fmt(number(r, 'eta_r'), number(r, 'eta_r_err'))} | {fmt(law)} | "
                       f"{fmt(number(r, 'Z'), number(r, 'Z_err'))} | "
                       f"{fmt(number(r, 'strain_averaged'))} | {verdict(r)} |")
    out += ["", "φ_J fits (η_r = (1 − φ/φ_J)^−2, weighted, steady points only) against the paper:",
            "", "| {μs, μr} | φ_J here | points fitted | unsteady left out | χ²/dof | "
            "paper φ_J | difference | Z nearest φ_J | paper Z_iso | free amplitude: φ_J, A, "
            "χ²/dof |", "|---|---|---|---|---|---|---|---|---|---|"]
    _, fits = phij.fit_groups(table, PAIRS)
    for (values, rows), f in zip(sweeps.group(table, PAIRS), fits):
        pair = ", ".join(values)
        pj, ziso = PAPER.get(tuple(pair.split(", ")), (math.nan, math.nan))
        steady = [r for r in rows if sweeps.steady(r)]
        top = max(steady, key=lambda r: number(r, "system.phi")) if steady else None
        ztop = (f"{fmt(number(top, 'Z'), number(top, 'Z_err'))} (φ = "
                f"{number(top, 'system.phi'):g})") if top else "–"
        diff = f["phi_J"] - pj
        out.append(f"| {{{pair}}} | {fmt(f['phi_J'], f['phi_J_err'], 4)} | "
                   f"{f['points']} | {f['left_out']} | {fmt(f['chi2_dof'])} | {pj} | "
                   f"{fmt(diff, None, 2) if math.isfinite(diff) else '–'} | {ztop} | {ziso} | "
                   f"{fmt(f['phi_J_free'], f['phi_J_free_err'], 4)}, {fmt(f['amplitude'])}, "
                   f"{fmt(f['chi2_dof_free'])} |")
    return out


def f2a_tables(d, title):
    table = sweeps.read(d)
    out = [f"## {title}\n",
           "| {μs, μr} | σ/σ0 | N | η_r | N1/σ | N2/σ | Z | strain averaged | verdict |",
           "|---|---|---|---|---|---|---|---|---|"]
    for values, rows in sweeps.group(table, PAIRS):
        for r in sorted(rows, key=lambda r: number(r, "shear.stress")):
            s, sigma = summary(r), number(r, "shear.stress")
            n = s.get("input", {}).get("system", {}).get("N", "–")
            out.append(f"| {{{', '.join(values)}}} | {sigma:g} | {n} | "
                       f"{fmt(number(r, 'eta_r'), number(r, 'eta_r_err'))} | "
                       f"{fmt(number(r, 'N1') / sigma, number(r, 'N1_err') / sigma)} | "
                       f"{fmt(number(r, 'N2') / sigma, number(r, 'N2_err') / sigma)} | "
                       f"{fmt(number(r, 'Z'), number(r, 'Z_err'))} | "
                       f"{fmt(number(r, 'strain_averaged'))} | {verdict(r)} |")
    return out


def main():
    root = os.path.join(here, "..", "docs", "validation")
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--f1", nargs="*", default=[
        os.path.join(root, d) for d in ("f1", "f1_stiffness_frictionless", "f1_stiffness_sliding",
                                        "f1_stiffness_rolling", "f1_size_frictionless",
                                        "f1_kn_transient")])
    ap.add_argument("--f2a", nargs="*", default=[os.path.join(root, "f2a"),
                                                 os.path.join(root, "f2a_lfdem")])
    ap.add_argument("--out", default=os.path.join(root, "TABLES.md"))
    a = ap.parse_args()
    lines = ["# Validation tables (generated by analysis/validation_report.py; do not edit)", ""]
    for d in a.f1:
        if os.path.exists(os.path.join(d, "sweep.csv")):
            name = os.path.basename(os.path.normpath(d))
            lines += f1_tables(d, f"Figure 1: rate control, F0 = 0 ({name})") + [""]
    for d in a.f2a:
        if os.path.exists(os.path.join(d, "sweep.csv")):
            name = os.path.basename(os.path.normpath(d))
            lines += f2a_tables(d, f"Figure 2a/2c: stress control, φ = 0.45 ({name})") + [""]
    with open(a.out, "w") as f:
        f.write("\n".join(lines) + "\n")
    print(a.out)


if __name__ == "__main__":
    main()
