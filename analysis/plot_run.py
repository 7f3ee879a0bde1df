#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Draws a run's history: eta_r and Z against strain, the transient shaded, the averaging window
with its mean +- error, the steady verdict in the title.

Usage: plot_run.py RUN_DIR [--out PNG]
Reads RUN_DIR/series.csv and summary.json; writes RUN_DIR/run.png and run.png.json (what the
panels show: plot_style.save). `shearjam run` calls it after every run. Without matplotlib it
prints one line saying so and exits with status 3 (the run's results are not affected).
"""
import argparse
import json
import os
import sys

NO_MATPLOTLIB = 3  # the exit status that says "no picture: matplotlib is missing"

try:
    from shearjam_analysis import plot_style
    from shearjam_analysis.plot_style import plt
    from shearjam_analysis.tables import read_numbers
except ImportError as e:
    print(f"no run.png: {sys.executable} cannot import matplotlib ({e}); "
          "install python3-matplotlib or set SHEARJAM_PYTHON to a python3 that has it")
    sys.exit(NO_MATPLOTLIB)


def read_series(path):
    rows = read_numbers(path)
    return {k: [r[k] for r in rows] for k in (rows[0] if rows else [])}


def title(summary):
    flat = plot_style.flatten(summary.get("input", {}))
    verdict = "steady" if summary["steady"] else "NOT STEADY"
    if summary.get("jammed"):
        verdict = "shear-jammed"
    head = (f"{verdict}: eta_r = {summary['eta_r']:.4g} +- {summary['eta_r_err']:.2g} over "
            f"strain {summary['strain_averaged']:.3g}")
    if summary.get("control") == "stress":
        imposed = f"sigma/sigma0 = {flat.get('shear.stress', '?')}"
    else:
        imposed = f"gammadot = {flat.get('shear.rate', '?')}"
    return (f"{head}\n{plot_style.describe(flat)}, {imposed}, seed {flat.get('system.seed', '?')}"
            f"\n{summary.get('steady_reason', '')}")


def draw(run_dir, out):
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    s = read_series(os.path.join(run_dir, "series.csv"))
    fig, (ax1, ax2) = plt.subplots(2, 1, sharex=True, figsize=(7, 5.6))
    # The window is the last strain_averaged of the run, the transient the stretch before it.
    end = summary["strain"]
    w0 = end - summary["strain_averaged"]
    t0 = w0 - summary["transient_strain"]
    for ax, col, mean, err, label in (
            (ax1, "eta_r", summary["eta_r"], summary["eta_r_err"], "eta_r"),
            (ax2, "Z", summary["Z"], summary["Z_err"], "Z (non-rattlers)")):
        ax.plot(s.get("strain", []), s.get(col, []), "o-", ms=3, lw=1, color="C0",
                label=f"{label} per output interval")
        if summary["transient_strain"] > 0:
            ax.axvspan(t0, w0, color="0.88", lw=0, label="transient (not averaged)")
        ax.hlines(mean, w0, end, colors="C3", lw=1.5,
                  label=f"window mean {mean:.4g} +- {err:.2g}")
        ax.fill_between([w0, end], mean - err, mean + err, color="C3", alpha=0.2, lw=0)
        ax.axvline(w0, color="C3", ls="--", lw=0.8)
        ax.set_ylabel(label)
        plot_style.finish(ax)
    ax2.set_xlabel("strain")
    ax2.set_xlim(min([t0] + s.get("strain", [])), end)
    ax1.set_title(title(summary), fontsize=8)
    fig.tight_layout()
    return plot_style.save(fig, out, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", help="PNG path (default: RUN_DIR/run.png)")
    a = ap.parse_args()
    draw(a.run_dir, a.out or os.path.join(a.run_dir, "run.png"))


if __name__ == "__main__":
    main()
