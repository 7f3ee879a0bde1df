#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The force network of Fig. 4(a,b): frictional contacts of one frame projected on the
flow-gradient (x-y) plane, line width and darkness proportional to the contact force.

usage: plot_network.py RUN_DIR [RUN_DIR ...] [--frame K] [--out PNG] [--label NAME ...] [--common-scale]
One panel per run (e.g. mu_r = 0 and mu_r = 0.5 at the same stress); frame K (default: the last).
--common-scale draws every panel against the largest force of all, so they compare.
Lines go from each particle to the Lees-Edwards nearest image of its partner, so bonds across
the boundary stick out of the box as in the paper's pictures. Needs numpy, h5py, matplotlib.
"""
import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from shearjam_analysis import runs  # noqa: E402


def network(run, frame):
    """Segments (C x 2 x 2, x-y) and force magnitudes of the frictional contacts of a frame."""
    c = run.contacts(frame)
    frictional = (c["state"] & runs.FRICTION_ACTIVE) != 0
    start = run.position[frame][c["pair"][frictional, 0]]
    end = start + c["branch"][frictional]
    force = np.hypot(c["normal_force"][frictional],
                     np.linalg.norm(c["tangential_force"][frictional], axis=1))
    return np.stack([start[:, :2], end[:, :2]], axis=1), force


def common_scale(forces):
    """One force scale for networks that are to be compared: the largest force of them all."""
    return max((f.max() for f in forces if len(f)), default=1.0)


def draw(ax, run, seg, force, scale=None):
    """Draws one network into ax: width and darkness proportional to |F|/scale, scale the
    network's largest force unless given (one scale for panels that are to be compared)."""
    if scale is None:
        scale = force.max() if len(force) else 1.0
    w = np.minimum(force / scale, 1.0)
    ax.add_collection(LineCollection(seg, linewidths=0.3 + 3.0 * w,
                                     colors=plt.cm.Greys(0.25 + 0.75 * w)))
    L = run.box
    ax.add_patch(plt.Rectangle((0, 0), L[0], L[1], fill=False, lw=0.5, ls="--"))
    ax.set_xlim(-0.1 * L[0], 1.1 * L[0])
    ax.set_ylim(-0.1 * L[1], 1.1 * L[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x (flow) / a")
    ax.set_ylabel("y (gradient) / a")
    return scale


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--frame", type=int, default=-1)
    ap.add_argument("--out", help="PNG (default: network.png in the first run directory)")
    ap.add_argument("--label", nargs="*", default=[])
    ap.add_argument("--common-scale", action="store_true",
                    help="one force scale for all panels (the largest force of them all), so "
                         "that widths and darkness compare across runs")
    a = ap.parse_args()
    fig, axes = plt.subplots(1, len(a.runs), figsize=(5 * len(a.runs), 5), squeeze=False)
    loaded = []
    for d in a.runs:
        run = runs.load(d)
        if run.frames == 0:
            sys.exit(f"{d}: no trajectory frames")
        frame = a.frame % run.frames
        loaded.append((d, run, frame) + network(run, frame))
    common = common_scale([f for *_, f in loaded]) if a.common_scale else None
    for k, ((d, run, frame, seg, force), ax) in enumerate(zip(loaded, axes[0])):
        scale = draw(ax, run, seg, force, common)
        label = a.label[k] if k < len(a.label) else os.path.basename(os.path.normpath(d))
        ax.set_title(f"{label}\nstrain {run.strain[frame]:.3g}: {len(force)} frictional "
                     f"contacts, max |F| {force.max() if len(force) else 0:.3g}"
                     + (f" (scale {scale:.3g})" if common else ""), fontsize=9)
    out = a.out or os.path.join(a.runs[0], "network.png")
    fig.tight_layout()
    fig.savefig(out, dpi=150)
    print(out)


if __name__ == "__main__":
    main()
