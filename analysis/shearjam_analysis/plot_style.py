#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The plotting conventions of plot_run.py, plot_flowcurve.py and figures.py, in one place:
  - steady points filled, unsteady ones hollow, shear-jammed ones an "x" (points());
  - plain-number ticks (9.5, 10, 11) on log axes that span little more than a decade;
  - the DST slope eta_r ~ sigma as a dotted reference line (dst_line());
  - titles from the parameters shared by every curve, legends from those that differ
    (describe(), differing());
  - save(): the PNG and a JSON sidecar beside it (PNG.json) with each panel's title, axis labels,
    legend and tick texts and its points (filled, hollow, jammed) as drawn, for tests and scripts.
Needs Debian's python3-matplotlib.
"""
import json
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402,F401  (the callers' pyplot, set to Agg here)
from matplotlib import ticker  # noqa: E402

# A log axis at most NARROW_DECADES wide gets plain-number ticks at 1, 2, 5 (or evenly spaced
# round numbers inside a factor 3): with one decade tick or none it came out as 9.4x10^0.
# Up to PLAIN_DECADES its decades are written plainly too (0.1, 1, 10, not 10^-1, 10^0, 10^1).
NARROW_DECADES = 1.5
PLAIN_DECADES = 4

# The parameters that define a curve, as (input key, how a title writes it).
DEFINING = [
    ("system.phi", "phi = {}"),
    ("physics.mu_s,physics.mu_r", "{{mu_s, mu_r}} = {{{}, {}}}"),
    ("system.N", "N = {}"),
    ("physics.debye_length", "lambda = {} a"),
    ("physics.repulsion_scaling", "repulsion {}"),
]
SHORT = {"physics.mu_s": "mu_s", "physics.mu_r": "mu_r", "system.phi": "phi", "system.N": "N",
         "system.seed": "seed", "physics.debye_length": "lambda", "shear.stress": "sigma",
         "physics.repulsion_scaling": "repulsion", "shear.rate": "gammadot"}


def text(v):
    """A parameter as a title writes it: 0.45, 1e-06, inf, plain."""
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return "inf" if math.isinf(v) else f"{v:g}"
    return str(v)


def flatten(inputs, prefix=""):
    """{"system": {"phi": 0.45}} -> {"system.phi": "0.45"} (values as title text)."""
    out = {}
    for k, v in inputs.items():
        if isinstance(v, dict):
            out.update(flatten(v, prefix + k + "."))
        else:
            out[prefix + k] = text(v)
    return out


def describe(flat, skip=()):
    """The defining parameters present in FLAT (a flattened input), less the keys in SKIP."""
    parts = []
    for keys, form in DEFINING:
        keys = keys.split(",")
        kept = [k for k in keys if k not in skip and k in flat]
        if len(kept) == len(keys):
            parts.append(form.format(*(flat[k] for k in keys)))
        elif kept:  # mu_r differs between the curves, mu_s does not: "mu_s = 1"
            parts += [f"{SHORT.get(k, k)} = {flat[k]}" for k in kept]
    return ", ".join(parts)


def differing(flats, ignore=("shear.stress", "shear.rate")):
    """The keys whose values differ between the flattened inputs FLATS (in input order); the
    imposed stress or rate (a flow curve's x axis) is not a difference between curves."""
    keys = []
    for f in flats:
        keys += [k for k in f if k not in keys]
    return [k for k in keys if k not in ignore and len({f.get(k, "") for f in flats}) > 1]


def common(flats):
    """The entries that every flattened input in FLATS shares."""
    if not flats:
        return {}
    return {k: v for k, v in flats[0].items() if all(f.get(k) == v for f in flats[1:])}


def legend_label(flat, keys):
    return ", ".join(f"{SHORT.get(k, k)} = {flat.get(k, '?')}" for k in keys)


def span(values, what):
    """'strain averaged 0.7' or 'strain averaged 0.68-0.7' over the finite VALUES."""
    v = sorted({float(f"{x:.2g}") for x in values if math.isfinite(x)})
    if not v:
        return ""
    return f"{what} {v[0]:g}" if len(v) == 1 else f"{what} {v[0]:g}-{v[-1]:g}"


def points(ax, x, y, err, steady, jammed=None, fmt="o", line="-", **kw):
    """One curve: a line through all the points in order (when LINE), steady ones filled,
    unsteady ones hollow, jammed ones an 'x' at their value; one colour. Returns the colour."""
    n = len(x)
    jammed = list(jammed) if jammed is not None else [False] * n
    steady = [bool(s) and not j for s, j in zip(steady, jammed)]
    colour = kw.pop("color", None)
    label = curve = kw.pop("label", None)
    if line and n:
        colour = ax.plot(x, y, line, color=colour, lw=1)[0].get_color()
    groups = [(lambda i: steady[i], {}),
              (lambda i: not steady[i] and not jammed[i], {"mfc": "none"}),
              (lambda i: jammed[i], {})]
    for k, (pick, style) in enumerate(groups):
        idx = [i for i in range(n) if pick(i)]
        if not idx:
            continue
        marker = "x" if k == 2 else fmt
        h = ax.errorbar([x[i] for i in idx], [y[i] for i in idx],
                        yerr=None if k == 2 else [err[i] for i in idx], fmt=marker, color=colour,
                        ms=7 if k == 2 else 5, capsize=2, label=label, **style, **kw)
        colour = h[0].get_color()
        h[0].set_gid(curve)  # the sidecar's name for the group; the legend shows it once
        label = None
    return colour


def status_note(steady, jammed):
    """For a title: how many points are unsteady (hollow) and jammed (x), if any."""
    jam = sum(bool(j) for j in jammed)
    unsteady = sum(not s and not j for s, j in zip(steady, jammed))
    notes = ([f"{unsteady} unsteady: hollow"] if unsteady else []) + \
            ([f"{jam} shear-jammed: x"] if jam else [])
    return f" ({'; '.join(notes)})" if notes else ""


def dst_line(ax, label="eta_r ~ sigma (DST slope)"):
    """The slope-1 line of discontinuous shear thickening through the panel's centre."""
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    xc, yc = math.sqrt(x0 * x1), math.sqrt(y0 * y1)
    ax.plot([x0, x1], [yc * x0 / xc, yc * x1 / xc], "k:", lw=0.9, label=label)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)


def plain_log_ticks(ax):
    """Plain numbers on the log axes of AX that span at most PLAIN_DECADES."""
    for axis, lim in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        lo, hi = sorted(lim)
        if axis.get_scale() != "log" or lo <= 0 or math.log10(hi / lo) > PLAIN_DECADES:
            continue
        decades = math.log10(hi / lo)
        if hi / lo < 3:  # no 1-2-5 tick or one: evenly spaced round numbers
            axis.set_major_locator(ticker.MaxNLocator(nbins=4, steps=[1, 2, 2.5, 5, 10]))
        elif decades <= NARROW_DECADES:
            axis.set_major_locator(ticker.LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
        axis.set_major_formatter(ticker.FuncFormatter(lambda v, _: f"{v:g}"))
        axis.set_minor_formatter(ticker.NullFormatter())
        (ax.set_xlim if axis is ax.xaxis else ax.set_ylim)(lim)


def finish(ax, legend=True):
    """Grid, legend (when anything is labelled) and plain ticks: the last call on a panel."""
    ax.grid(True, which="both", alpha=0.3)
    if legend and ax.get_legend_handles_labels()[1]:
        ax.legend(fontsize=7)
    plain_log_ticks(ax)


def _ticks(axis, lim):
    """The major tick texts inside the view, as drawn."""
    lo, hi = sorted(lim)
    return [t.get_text() for t in axis.get_majorticklabels()
            if t.get_text() and lo <= t.get_position()[axis is axis.axes.yaxis] <= hi]


def _panel(ax):
    legend = ax.get_legend()
    curves = []
    for c in ax.containers:  # errorbar groups: their marker line is the first artist
        line = c.lines[0] if hasattr(c, "lines") else None
        if line is None or line.get_marker() in (None, "None", ""):
            continue
        curves.append({"label": line.get_gid() or c.get_label(), "marker": line.get_marker(),
                       "filled": line.get_markerfacecolor() != "none",
                       "n": len(line.get_xdata())})
    return {"title": ax.get_title(), "xlabel": ax.get_xlabel(), "ylabel": ax.get_ylabel(),
            "xscale": ax.get_xscale(), "yscale": ax.get_yscale(),
            "legend": [t.get_text() for t in legend.get_texts()] if legend else [],
            "xticklabels": _ticks(ax.xaxis, ax.get_xlim()),
            "yticklabels": _ticks(ax.yaxis, ax.get_ylim()),
            "points": curves}


def save(fig, png, dpi=130, extra=None):
    """Writes PNG and PNG.json: what each panel shows, read back from the drawn figure."""
    fig.savefig(png, dpi=dpi)  # draws: the tick texts below are those in the picture
    sup = fig._suptitle.get_text() if fig._suptitle is not None else ""
    data = {"png": png, "suptitle": sup, "axes": [_panel(ax) for ax in fig.axes]}
    data.update(extra or {})
    with open(png + ".json", "w") as f:
        json.dump(data, f, indent=1)
    plt.close(fig)
    return data
