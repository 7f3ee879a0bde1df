#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Issue 22's table: one sweep of step rules on the same case (inputs/step_control_*.toml).

For every finished point: steps (and redone steps) per unit strain over the whole run and over
the averaged window, the CG iterations per unit strain (the work, whatever the steps' stage
count), and eta_r, N1, N2, Z, the frictional fraction with their block-averaged
errors, each against the baseline (integrator.step = "displacement" at disp_max 1e-3, or
--baseline-disp-max) in units of the combined error. Prints a Markdown table; --out FILE also
writes it.

  /usr/bin/python3 analysis/step_control.py docs/validation/step_control/reference
"""
import argparse
import json
import math
import os
import sys

from shearjam_analysis.tables import read_numbers

OBSERVABLES = ["eta_r", "N1", "N2", "Z", "frictional_fraction"]


def window_steps_per_strain(series_path, transient):
    """Steps per strain after the transient: each row's time over its mean dt."""
    steps = strain = 0.0
    last_strain = last_time = None
    for row in read_numbers(series_path):
        s, t, dt = row["strain"], row["time"], row["dt"]
        if last_strain is not None and last_strain >= transient and dt > 0:
            steps += (t - last_time) / dt
            strain += s - last_strain
        last_strain, last_time = s, t
    return steps / strain if strain > 0 else float("nan")


def label(inp):
    g = inp["integrator"]
    method = f"rkc {g['stages']} stages" if g["method"] == "rkc" else g["method"]
    # The PCG tolerance when it is not the 1e-8 that every row before session 31 ran with.
    pcg = inp.get("solver", {}).get("tolerance", 1e-8)
    solve = f", PCG to {pcg:g}" if not math.isclose(pcg, 1e-8) else ""
    if g["step"] == "displacement":
        return f"{method}, displacement, disp_max {g['disp_max']:g}{solve}"
    em = g.get("error_model", "smooth")
    model = f", {em} error model" if em != "smooth" else ""
    # Every row before session 32 ran "free" (the key did not exist).
    # "touches" (session 34) also bounds the steps past approaching pairs' predicted touches.
    onset = {"bounded": ", onset steps bounded",
             "touches": ", onset and touch steps bounded"}.get(g.get("spring_onset", "free"), "")
    # ... and every row before session 33 "free" releases.
    release = ", release steps bounded" if g.get("spring_release", "free") == "bounded" else ""
    return (f"{method}, error, tol {g['tolerance']:g}, disp_max {g['disp_max']:g}{model}{solve}"
            f"{onset}{release}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep", help="the sweep's output directory")
    ap.add_argument("--out", help="also write the table here")
    ap.add_argument("--baseline-disp-max", type=float, default=1e-3,
                    help="disp_max of the displacement-rule point to compare with (1e-3: the "
                         "issue's baseline)")
    ap.add_argument("--baseline-point", help="compare with this point instead (its directory "
                    "name in the sweep, e.g. today's default)")
    args = ap.parse_args()
    points = []
    for name in sorted(os.listdir(args.sweep)):
        path = os.path.join(args.sweep, name, "summary.json")
        if not os.path.isfile(path):
            continue
        with open(path) as f:
            s = json.load(f)
        s["label"] = label(s["input"])
        s["dir"] = name
        s["per_strain"] = s["steps"] / s["strain"]
        s["rejected_per_strain"] = s.get("rejected_steps", 0) / s["strain"]
        # The work: CG iterations of every solve (redone steps' included) per unit strain.
        s["cg_per_strain"] = s["steps"] * s["cg_iterations_mean"] / s["strain"]
        s["window_per_strain"] = window_steps_per_strain(
            os.path.join(args.sweep, name, "series.csv"), s["transient_strain"])
        points.append(s)
    if args.baseline_point:
        base = next((p for p in points if p["dir"] == args.baseline_point), None)
        if base is None:
            sys.exit(f"{args.sweep}: no finished point {args.baseline_point}")
    else:
        base = next((p for p in points if p["input"]["integrator"]["step"] == "displacement" and
                     math.isclose(p["input"]["integrator"]["disp_max"], args.baseline_disp_max)),
                    None)
    if base is None:
        sys.exit(f"{args.sweep}: no finished displacement-rule point at disp_max "
                 f"{args.baseline_disp_max:g} to compare with")
    points.sort(key=lambda p: (p is not base, -p["per_strain"]))

    head = ["step rule", "steps/strain (all, window)", "redone/strain", "fewer steps",
            "CG iterations/strain", "less CG work", "strain avg", "steady"] + OBSERVABLES
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for p in points:
        cells = [p["label"], f"{p['per_strain']:.0f}, {p['window_per_strain']:.0f}",
                 f"{p['rejected_per_strain']:.0f}",
                 f"{base['window_per_strain'] / p['window_per_strain']:.2f}x",
                 f"{p['cg_per_strain']:.3g}", f"{base['cg_per_strain'] / p['cg_per_strain']:.2f}x",
                 f"{p['strain_averaged']:.2f}", "yes" if p["steady"] else "no"]
        for o in OBSERVABLES:
            v, e = p[o], p[o + "_err"]
            cell = f"{v:.4g} ± {e:.2g}"
            if p.get(o + "_err_converged") is False:
                cell += "*"  # its blocking found no plateau: the error is a lower bound
            if p is not base:
                combined = math.hypot(e, base[o + "_err"])
                cell += f" ({(v - base[o]) / combined:+.1f}σ)" if combined > 0 else ""
            cells.append(cell)
        lines.append("| " + " | ".join(cells) + " |")
    n = base["input"]["system"]["N"]
    lines.append("")
    lines.append(f"N = {n}; σ: difference from the baseline over the combined standard error; "
                 "window: the averaged strain after the transient; *: an error whose blocking "
                 "found no plateau (a lower bound; runs since session 26 say so).")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
