#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The paper's figures from sweep results: one command per figure, one for all.

  figures.py fig1  SWEEP_DIR [...]   eta_r(phi) with phi_J fits, Z(phi) with isostatic lines
  figures.py fig2a SWEEP_DIR [...]   flow curves eta_r(sigma/sigma0), DST slope eta_r ~ sigma
  figures.py fig2b SWEEP_DIR [...]   eta_r(phi) at imposed rate, phi_J fits per pair
  figures.py fig2c SWEEP_DIR [...]   N1/sigma and N2/sigma vs sigma/sigma0
  figures.py fig2d SWEEP_DIR [...]   phi_J(mu_s, mu_r): lines of phi_J vs mu_r, one per mu_s
  figures.py fig3  SWEEP_DIR [...]   flow curves near phi = 0.56, vs sigma/sigma0 and sigma [Pa];
                                     --experiment CSV overlays measured (sigma_Pa, eta) on the Pa panel
  figures.py fig4  SWEEP_DIR [...]   force networks at the largest stress both pairs have (a, b), c(r) (c),
                                     xi/2a (d; --xi CSV: with block errors from correlation.py)
  figures.py all   RUNS_DIR [--quick] every figure from RUNS_DIR/f1[_quick], f2a..., into --out

Each writes FIG.csv (the plotted numbers) and FIG.png into --out (default: the first SWEEP_DIR).
Points whose summary.json does not say "steady": true are drawn hollow and left out of the phi_J
fits (--include-unsteady fits them too); the titles count them.
Needs Debian's python3-numpy, python3-matplotlib (and h5py for fig4's networks).
"""
import argparse
import csv
import math
import os

import numpy as np

from shearjam_analysis import overlays, phij, plot_style, sweeps  # plot_style: matplotlib with Agg
from shearjam_analysis.plot_style import plt
from shearjam_analysis.sweeps import number

PAIRS = ("physics.mu_s", "physics.mu_r")
ISOSTATIC = {("0", "0"): 6.0, ("inf", "0"): 4.0, ("inf", "inf"): 2.4}


def write_csv(path, rows, fields):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    print(path)


def finished(rows):
    return [r for r in rows if r["status"] == "finished"]


def errorbars(ax, x, y, err, rows, fmt, **kw):
    """plot_style.points: steady points filled, unsteady ones hollow, in one colour; returns
    that colour. A line in fmt ("o-") joins all the points in their order, steady or not."""
    marker = fmt.rstrip("-:.")
    return plot_style.points(ax, list(map(float, x)), list(map(float, y)),
                             list(map(float, err)), [sweeps.steady(r) for r in rows],
                             [r["status"] == "jammed" for r in rows], fmt=marker,
                             line=fmt[len(marker):], **kw)


def parameters(table, also_varied=()):
    """The defining parameters every finished point shares, less the sweep's varied keys, and
    the strain averaged: what a title says besides the figure's own words."""
    ok = finished(table["rows"])
    flat = plot_style.common([plot_style.flatten(sweeps.inputs(r)) for r in ok])
    text = plot_style.describe(flat, skip=list(table["keys"]) + list(also_varied))
    strain = plot_style.span([number(r, "strain_averaged") for r in ok], "strain averaged")
    return ", ".join(x for x in (text, strain) if x)


def titled(ax, table, title, also_varied=PAIRS):
    """The figure's words, then the parameters (plot_style conventions), then the unsteady count."""
    extra = parameters(table, also_varied)
    ax.set_title(PREVIEW + title + (f"\n{extra}" if extra else "") + unsteady_note(table["rows"]),
                 fontsize=8)


def save(fig, out, name):
    fig.tight_layout()
    path = os.path.join(out, name + ".png")
    plot_style.save(fig, path)
    print(path)


# "quick preview (unconverged)" in front of every title when the sweeps are the *_quick ones.
PREVIEW = ""


def unsteady_note(rows):
    """How many finished points are unsteady (hollow), how many jammed (x)."""
    rows = [r for r in rows if r["status"] in ("finished", "jammed")]
    return plot_style.status_note([sweeps.steady(r) for r in rows],
                                  [r["status"] == "jammed" for r in rows])


def pair_label(values):
    return "{" + ", ".join(values) + "}"


def table_rows(table, extra):
    out = []
    for r in table["rows"]:
        row = {k: r.get(k, "") for k in table["keys"]}
        row["status"] = r["status"]
        for k in extra:
            row[k] = r.get(k, "")
        out.append(row)
    return out


def phi_scan(table, out, name, title, z_panel, include_unsteady):
    """eta_r(phi) per {mu_s, mu_r} with the fits (fig1, fig2b); Z(phi) as a second panel."""
    keys, fits = phij.fit_groups(table, list(PAIRS), include_unsteady)
    if not include_unsteady and any(f["left_out"] for f in fits):
        title += " (unsteady points not fitted)"
    fig, axes = plt.subplots(1, 2 if z_panel else 1, figsize=(10 if z_panel else 5.5, 4.5),
                             squeeze=False)
    ax = axes[0][0]
    for (values, rows), fit in zip(sweeps.group(table, list(PAIRS)), fits):
        ok = finished(rows)
        phi = np.array([number(r, "system.phi") for r in ok])
        eta = np.array([number(r, "eta_r") for r in ok])
        err = np.array([number(r, "eta_r_err") for r in ok])
        lab = pair_label(values)
        if math.isfinite(fit["phi_J"]):
            lab += f": phi_J = {fit['phi_J']:.3f} +- {fit['phi_J_err']:.3f}"
        colour = errorbars(ax, phi, eta, err, ok, "o", label=lab)
        jam = [number(r, "system.phi") for r in rows if r["status"] == "jammed"]
        if jam:
            ax.plot(jam, [ax.get_ylim()[1]] * len(jam), "x", color=colour)
        if math.isfinite(fit["phi_J"]) and len(phi):
            x = np.linspace(min(phi) * 0.95, fit["phi_J"] * 0.995, 200)
            ax.plot(x, (1 - x / fit["phi_J"]) ** -2, "-", color=colour)
        if z_panel:
            errorbars(axes[0][1], phi, [number(r, "Z") for r in ok],
                      [number(r, "Z_err", 0) for r in ok], ok, "o", color=colour,
                      label=pair_label(values))
            iso = ISOSTATIC.get(tuple(values))
            if iso:
                axes[0][1].axhline(iso, ls="--", color=colour, lw=0.8)
            if math.isfinite(fit["phi_J"]):
                axes[0][1].axvline(fit["phi_J"], ls=":", color=colour, lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("phi")
    ax.set_ylabel("eta_r")
    titled(ax, {"rows": table["rows"], "keys": table["keys"]}, title)
    plot_style.finish(ax)
    if z_panel:
        axes[0][1].set_xlabel("phi")
        axes[0][1].set_ylabel("Z (non-rattlers)")
        plot_style.finish(axes[0][1])
    save(fig, out, name)
    write_csv(os.path.join(out, name + ".csv"),
              table_rows(table, ["eta_r", "eta_r_err", "Z", "Z_err", "strain_averaged", "kn",
                                 "steady"]),
              table["keys"] + ["status", "steady", "eta_r", "eta_r_err", "Z", "Z_err",
                               "strain_averaged", "kn"])
    write_csv(os.path.join(out, name + "_phij.csv"), fits,
              keys + ["phi_J", "phi_J_err", "chi2_dof", "points", "left_out"])


def flow_curves(table, out, name, y, ylabel, title, physical=False, dst_line=False,
                experiments=()):
    fig, axes = plt.subplots(1, 2 if physical else 1, figsize=(10 if physical else 5.5, 4.5),
                             squeeze=False)
    for values, rows in sweeps.group(table, list(PAIRS)):
        # Jammed points too, where the sweep has their values: an x (plot_style.points).
        ok = sorted((r for r in rows if r["status"] == "finished" or
                     (r["status"] == "jammed" and math.isfinite(number(r, y[0])))),
                    key=lambda r: number(r, "shear.stress"))
        s = np.array([number(r, "shear.stress") for r in ok])
        lab = pair_label(values)
        for k, ax in enumerate(axes[0]):
            x = s if k == 0 else np.array([number(r, "shear_stress_Pa") for r in ok])
            for col, style in zip(y, ("o-", "s--")):
                v = np.array([number(r, col) for r in ok])
                if col.startswith("N"):
                    v = v / s
                err = np.array([number(r, col + "_err", 0) for r in ok])
                if col.startswith("N"):
                    err = err / s
                errorbars(ax, x, v, err, ok, style, label=f"{lab} {col}" if len(y) > 1 else lab)
    for k, ax in enumerate(axes[0]):
        ax.set_xscale("log")
        if ylabel == "eta_r":
            ax.set_yscale("log")
        ax.set_xlabel("sigma/sigma0" if k == 0 else "sigma [Pa]")
        ax.set_ylabel(ylabel)
        titled(ax, table, title)
    if dst_line:
        plot_style.dst_line(axes[0][0])
    measured = [row for path in experiments for row in overlays.experiment(path, table)]
    for source in dict.fromkeys(r["source"] for r in measured):
        pts = [r for r in measured if r["source"] == source]
        axes[0][-1].plot([r["sigma_Pa"] for r in pts], [r["eta_r"] for r in pts], "k^:",
                         ms=4, mfc="none", label=f"experiment: {source}")
    for ax in axes[0]:
        plot_style.finish(ax)
    save(fig, out, name)
    if measured:
        write_csv(os.path.join(out, name + "_experiment.csv"), measured,
                  ["source", "sigma_Pa", "eta_r"])
    cols = ["eta_r", "eta_r_err", "shear_rate", "N1", "N1_err", "N2", "N2_err", "Z",
            "frictional_fraction", "xi_over_2a", "shear_stress_Pa", "strain_averaged", "steady"]
    write_csv(os.path.join(out, name + ".csv"), table_rows(table, cols),
              table["keys"] + ["status"] + cols)


# (mu_r, phi_J) for mu_s = inf from the paper's text: Fig. 1's 0.5702 at mu_r = 0 (drawn at 1e-4),
# and "the change in mu_r from 1e-3 to 10 decreases phi_J from 0.57 to 0.36".
PAPER_PHIJ_MUS_INF = [(1e-4, 0.5702), (1e-3, 0.57), (10.0, 0.36)]


def fig2d(table, out, include_unsteady):
    keys, fits = phij.fit_groups(table, list(PAIRS), include_unsteady)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    by_mus = {}
    for f in fits:
        by_mus.setdefault(f["physics.mu_s"], []).append(f)
    for mus, rows in by_mus.items():
        # A type without steady points has no fit (NaN): nothing to draw for it.
        rows = sorted((f for f in rows if math.isfinite(f["phi_J"])),
                      key=lambda f: float(f["physics.mu_r"]))
        if not rows:
            continue
        mur = np.array([float(f["physics.mu_r"]) for f in rows])
        x = np.where(mur > 0, mur, 1e-4)  # mu_r = 0 drawn at the left edge
        ax.errorbar(x, [f["phi_J"] for f in rows], yerr=[f["phi_J_err"] for f in rows], fmt="o-",
                    label=f"mu_s = {mus}")
    if not ax.lines:
        ax.text(0.5, 0.5, "no steady points to fit", transform=ax.transAxes, ha="center")
    # The values the paper's text gives for mu_s = inf (mu_r = 0 at the left edge, as above).
    ax.plot(*zip(*PAPER_PHIJ_MUS_INF), "k*", ms=9, mfc="none", label="paper's text, mu_s = inf")
    ax.set_xscale("log")
    titled(ax, table, "phi_J(mu_s, mu_r), steady points only", PAIRS + ("system.phi",))
    ax.set_xlabel("mu_r (0 drawn at 1e-4)")
    ax.set_ylabel("phi_J")
    plot_style.finish(ax)
    save(fig, out, "fig2d")
    write_csv(os.path.join(out, "fig2d.csv"), fits,
              keys + ["phi_J", "phi_J_err", "chi2_dof", "points", "left_out"])


def network_stress(groups):
    """The largest stress at which every pair has a finished point: the networks and c(r) of
    panels (a-c) compare the pairs at one stress (the paper's 500)."""
    common = None
    for _, rows in groups:
        have = {number(r, "shear.stress") for r in finished(rows)}
        common = have if common is None else common & have
    return max(common) if common else None


def fig4(table, out, xi_csv=None):
    import plot_network  # the network panels (analysis/plot_network.py)
    from shearjam_analysis import runs
    groups = sweeps.group(table, list(PAIRS))[:2]
    top = network_stress(groups)
    blocks = overlays.block_xi(xi_csv, table) if xi_csv else {}
    fig, axes = plt.subplots(2, 2, figsize=(10, 9))
    corr_rows = []
    # The networks first: the two panels share one force scale, so that they compare.
    snaps = [[r for r in finished(rows) if number(r, "shear.stress") == top] for _, rows in groups]
    networks = {}
    for k, snap in enumerate(snaps):
        if snap and os.path.exists(os.path.join(snap[0]["dir"], "trajectory.h5")):
            run = runs.load(snap[0]["dir"])
            networks[k] = (run,) + plot_network.network(run, run.frames - 1)
    scale = plot_network.common_scale([f for _, _, f in networks.values()])
    # Each pair's N in its labels: the two sweeps may differ in it (Fig. 4's provisional
    # comparison does), and a title lists only what all points share.
    label = {k: pair_label(values) + "".join(f", N = {n}" for n in
                                             {sweeps.value(r, "system.N") for r in rows} if n)
             for k, (values, rows) in enumerate(groups)}
    for k, ((values, rows), snap) in enumerate(zip(groups, snaps)):
        ax = axes[0][k]
        if k in networks:
            run, seg, force = networks[k]
            plot_network.draw(ax, run, seg, force, scale)
            ax.set_title(f"{PREVIEW}{label[k]}, sigma/sigma0 = {top:g}\n{len(force)} frictional "
                         f"contacts, max |F| {force.max() if len(force) else 0:.3g} "
                         f"(scale {scale:.3g})", fontsize=8)
        else:
            ax.text(0.5, 0.5, f"{pair_label(values)}: no trajectory at sigma/sigma0 = {top}\n"
                    "(trajectories are not committed: rerun the point)", ha="center",
                    transform=ax.transAxes, fontsize=8)
        path = os.path.join(snap[0]["dir"], "correlation.csv") if snap else ""
        if path and os.path.exists(path):
            c = np.genfromtxt(path, delimiter=",", names=True)
            # Divided by the fit's alpha: the pairs flow at different rates, so their c differ
            # in scale (velocity squared); the shapes, exp(-r/xi), are what the panel compares.
            xi, alpha = number(snap[0], "correlation_length"), number(snap[0], "correlation_alpha")
            h = axes[1][0].plot(c["r_over_Lz"], c["c"] / alpha, "o", ms=3,
                                label=f"{label[k]}, sigma/sigma0 = {top:g}, "
                                      f"xi/2a = {xi / 2:.2f}")
            r = c["r"]
            Lz = r[0] / c["r_over_Lz"][0]
            axes[1][0].plot(r / Lz, np.exp(-r / xi), "-", color=h[0].get_color())
            for row in c:
                corr_rows.append({"mu_s": values[0], "mu_r": values[1], "sigma": top,
                                  "r": row["r"], "r_over_Lz": row["r_over_Lz"], "c": row["c"]})
        ok = sorted(finished(rows), key=lambda r: number(r, "shear.stress"))
        if blocks:
            by_interval = {}
            for r in ok:
                for b in blocks.get(r["dir"], []):
                    by_interval.setdefault(float(b["interval_strain"]), []).append(
                        (number(r, "shear.stress"), float(b["xi"]) / 2, float(b["xi_err"]) / 2))
            for j, (iv, pts) in enumerate(sorted(by_interval.items())):
                x, y, e = zip(*pts)
                axes[1][1].errorbar(x, y, yerr=e, fmt="o" + ("-", "--", ":", "-.")[j % 4],
                                    color=f"C{k}", label=f"{label[k]}, interval {iv:g}")
        else:
            axes[1][1].errorbar([number(r, "shear.stress") for r in ok],
                                [number(r, "xi_over_2a") for r in ok],
                                yerr=[number(r, "correlation_length_err", 0) / 2 for r in ok],
                                fmt="o-", label=label[k])
    axes[1][0].set_xlabel("r/L_z")
    axes[1][0].set_ylabel("c(r) / alpha")
    axes[1][0].set_yscale("log")
    axes[1][1].set_xscale("log")
    axes[1][1].set_xlabel("sigma/sigma0")
    axes[1][1].set_ylabel("xi/2a")
    titled(axes[1][1], table, "xi/2a against stress" +
           (" (errors from blocks; interval in strain)" if blocks else ""))
    for ax in axes[1]:
        plot_style.finish(ax)
    save(fig, out, "fig4")
    write_csv(os.path.join(out, "fig4_correlation.csv"), corr_rows,
              ["mu_s", "mu_r", "sigma", "r", "r_over_Lz", "c"])
    cols = ["eta_r", "xi_over_2a", "correlation_length", "correlation_length_err",
            "correlation_alpha", "frictional_fraction", "strain_averaged"]
    write_csv(os.path.join(out, "fig4.csv"), table_rows(table, cols),
              table["keys"] + ["status"] + cols)


def make(fig, dirs, out, include_unsteady=False, title=None, leave_out=(), experiments=(),
         xi_csv=None):
    """Draws FIG from the sweeps in DIRS into OUT; TITLE replaces the default title (fig1-fig3).
    Points whose directory names contain a LEAVE_OUT string are drawn hollow and left out of the
    fits, as unsteady ones are (e.g. a point shown not rigid by a run at another k_n).
    EXPERIMENTS: CSV files of measured flow curves for fig3; XI_CSV: CSV files of fig4's xi with
    block errors from analysis/correlation.py (both read by shearjam_analysis.overlays)."""
    global PREVIEW
    quick = any(os.path.basename(os.path.normpath(d)).endswith("_quick") for d in dirs)
    PREVIEW = "quick preview (unconverged): " if quick else ""
    table = sweeps.read(dirs)
    for r in table["rows"]:
        if any(s in r["point"] for s in leave_out):
            r["steady"] = "0"
            print(f"left out of the fits: {r['dir']}")
    os.makedirs(out, exist_ok=True)
    def t(default):
        return title or default

    if fig == "fig1":
        phi_scan(table, out, "fig1", t("rate control, F0 = 0"), True, include_unsteady)
    elif fig == "fig2b":
        phi_scan(table, out, "fig2b", t("rate control, F0 = 0"), False, include_unsteady)
    elif fig == "fig2a":
        flow_curves(table, out, "fig2a", ["eta_r"], "eta_r", t("flow curves"), dst_line=True)
    elif fig == "fig2c":
        flow_curves(table, out, "fig2c", ["N1", "N2"], "N/sigma",
                    t("normal stress differences"))
    elif fig == "fig2d":
        fig2d(table, out, include_unsteady)
    elif fig == "fig3":
        flow_curves(table, out, "fig3", ["eta_r"], "eta_r", t("flow curves, sigma/sigma0 and Pa"),
                    physical=True, experiments=experiments)
    elif fig == "fig4":
        fig4(table, out, xi_csv)
    else:
        raise SystemExit(f"unknown figure {fig}")


ALL = {"fig1": ["f1"], "fig2a": ["f2a"], "fig2b": ["f2b", "f1"], "fig2c": ["f2a"],
       "fig2d": ["f2d"], "fig3": ["f3"], "fig4": ["f4"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("figure")
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--out")
    ap.add_argument("--quick", action="store_true", help="all: use the *_quick sweeps")
    ap.add_argument("--include-unsteady", action="store_true",
                    help="fit phi_J to the points that are not in steady state too")
    ap.add_argument("--title", help="one figure: its title instead of the default (fig1-fig3)")
    ap.add_argument("--leave-out", action="append", default=[], metavar="TEXT",
                    help="draw hollow and fit without the points whose names contain TEXT")
    ap.add_argument("--experiment", action="append", default=[], metavar="CSV",
                    help="fig3: overlay a measured flow curve (columns sigma_Pa and eta_r, or "
                         "eta_Pas) on the Pa panel")
    ap.add_argument("--xi", metavar="CSV", action="append", default=[],
                    help="fig4 (repeatable): xi/2a with block errors per averaging interval, "
                         "from analysis/correlation.py --out CSV on the sweeps' points")
    a = ap.parse_args()
    if a.xi and a.figure != "fig4":
        raise SystemExit("--xi: only fig4 draws xi")
    if a.experiment and a.figure != "fig3":
        raise SystemExit("--experiment: only fig3 has a panel in Pa")
    if a.figure != "all":
        make(a.figure, a.dirs, a.out or a.dirs[0], a.include_unsteady, a.title, a.leave_out,
             a.experiment, a.xi)
        return
    root, out = a.dirs[0], a.out or a.dirs[0]
    for fig, names in ALL.items():
        dirs = [os.path.join(root, n + ("_quick" if a.quick else "")) for n in names]
        dirs = [d for d in dirs if os.path.exists(os.path.join(d, "sweep.csv"))]
        if not dirs:
            print(f"{fig}: no sweep found ({', '.join(names)}); skipped")
            continue
        make(fig, dirs, out, a.include_unsteady)


if __name__ == "__main__":
    main()
