#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Plot a flow curve: eta_r vs sigma/sigma0 (log-log) and N1/sigma vs sigma/sigma0.

Usage: plot_flowcurve.py DIR/flowcurve.csv [more.csv ...] [--out PNG] [--label NAME ...]
Reads the table written by `shearjam flowcurve` and the input beside it (DIR/input.toml);
writes flowcurve.png (and flowcurve.png.json, what it shows) beside the first CSV. The title
carries the parameters all curves share, the legends those that differ (--label overrides).
Needs only matplotlib (Debian: python3-matplotlib); without it, one line and exit status 3.
"""
import argparse
import os
import sys
import tomllib

try:
    from shearjam_analysis import plot_style
    from shearjam_analysis.plot_style import plt
    from shearjam_analysis.tables import read_numbers
except ImportError as e:  # one line, exit 3: `shearjam flowcurve` goes on without the picture
    print(f"no flowcurve.png: {sys.executable} cannot import matplotlib ({e}); "
          "install python3-matplotlib or set SHEARJAM_PYTHON to a python3 that has it")
    sys.exit(3)


def read(path):
    rows = read_numbers(path)
    if not rows:
        sys.exit(f"{path}: no rows")
    return {k: [r[k] for r in rows] for k in rows[0]}


def read_input(csv_path):
    """The flattened resolved input the flow curve ran ({} when its input.toml is gone)."""
    path = os.path.join(os.path.dirname(os.path.abspath(csv_path)), "input.toml")
    if not os.path.exists(path):
        return {}
    with open(path, "rb") as f:
        return plot_style.flatten(tomllib.load(f))


def labels_and_title(paths, given):
    """Legend labels (from the inputs' differences, else --label or the directories) and the
    title (the defining parameters they share)."""
    flats = [read_input(p) for p in paths]
    differ = plot_style.differing(flats)
    if given:
        labels = given
    elif differ and len(paths) > 1:
        labels = [plot_style.legend_label(f, differ) for f in flats]
    elif len(paths) > 1:  # the same inputs: the directories tell them apart
        labels = [os.path.basename(os.path.dirname(os.path.abspath(p))) for p in paths]
    else:  # one curve: its parameters are the title
        labels = [None]
    shared = plot_style.describe(flats[0], skip=differ)
    return labels, shared


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", nargs="+")
    ap.add_argument("--out", help="PNG path (default: flowcurve.png beside the first CSV)")
    ap.add_argument("--label", nargs="*", help="legend labels, one per CSV")
    a = ap.parse_args()
    labels, shared = labels_and_title(a.csv, a.label)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
    strains, steady_all, jammed_all = [], [], []
    for path, label in zip(a.csv, labels):
        t = read(path)
        steady = [s != 0 for s in t["steady"]]
        jammed = [j != 0 for j in t["jammed"]]
        colour = plot_style.points(ax1, t["sigma"], t["eta_r"], t["eta_r_err"], steady, jammed,
                                   label=label)
        plot_style.points(ax2, t["sigma"], t["N1_over_sigma"], [0] * len(t["sigma"]), steady,
                          jammed, color=colour, label=label)
        strains += t["strain_averaged"]
        steady_all += steady
        jammed_all += jammed
    ax1.set(xscale="log", yscale="log", xlabel=r"$\sigma/\sigma_0$", ylabel=r"$\eta_r$")
    ax2.set(xscale="log", xlabel=r"$\sigma/\sigma_0$", ylabel=r"$N_1/\sigma$")
    ax2.axhline(0, color="0.6", lw=0.8)
    ax1.autoscale_view()
    plot_style.dst_line(ax1)
    for ax in (ax1, ax2):
        plot_style.finish(ax)
    title = ", ".join(x for x in (shared, plot_style.span(strains, "strain averaged")) if x)
    fig.suptitle(title + plot_style.status_note(steady_all, jammed_all), fontsize=9)
    fig.tight_layout()
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.csv[0])), "flowcurve.png")
    plot_style.save(fig, out, dpi=150)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
