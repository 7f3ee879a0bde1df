# SPDX-License-Identifier: BSD-3-Clause
"""CSV files that figures.py draws beside a sweep's points: a user's measured flow curve (fig3's
--experiment) and analysis/correlation.py's xi with block errors (fig4's --xi). Each reader
checks its file against the table of points and stops with the file, line and what it lacks."""
import csv
import os

from . import sweeps


def experiment(path, table):
    """A user's measured flow curve for the Pa panel: CSV columns sigma_Pa and eta_r, or sigma_Pa
    and eta_Pas (divided by the points' units.viscosity_Pas, which must be one value)."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
            cols = rows[0].keys() if rows else []
    except OSError as e:
        raise SystemExit(f"{path}: cannot read the experiment ({e.strerror})")
    if "sigma_Pa" not in cols or not ({"eta_r", "eta_Pas"} & set(cols)):
        raise SystemExit(f"{path}: an experiment needs the columns sigma_Pa and eta_r (or eta_Pas); "
                         f"it has {', '.join(cols) or 'no rows'}")
    scale = 1.0
    if "eta_r" not in cols:
        mu = {sweeps.input_value(r, "units.viscosity_Pas") for r in table["rows"] if r["status"] == "finished"}
        mu.discard("")
        if len(mu) != 1:
            raise SystemExit(f"{path}: eta_Pas needs one solvent viscosity (units.viscosity_Pas) "
                             f"in the points; they have {sorted(mu) or 'none'}")
        scale = 1.0 / float(mu.pop())
    out = []
    for k, r in enumerate(rows, start=2):
        try:
            sigma = float(r["sigma_Pa"])
            eta = float(r["eta_r"]) if "eta_r" in cols else float(r["eta_Pas"]) * scale
        except (TypeError, ValueError):
            raise SystemExit(f"{path}: line {k}: sigma_Pa and eta must be numbers")
        if not (sigma > 0 and eta > 0):
            raise SystemExit(f"{path}: line {k}: sigma_Pa and eta must be > 0 (log axes)")
        out.append({"source": os.path.basename(path), "sigma_Pa": sigma, "eta_r": eta})
    return out


def block_xi(paths, table):
    """correlation.py's rows (xi with block errors per averaging interval) from CSV files, keyed
    by the table's point directories: {dir: [row, ...]}."""
    by_dir = {os.path.realpath(r["dir"]): r["dir"] for r in table["rows"]}
    out = {}
    for path in paths:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                d = by_dir.get(os.path.realpath(row["run"]))
                if d is None:
                    raise SystemExit(f"{path}: run {row['run']} is not a point of the sweeps given")
                out.setdefault(d, []).append(row)
    return out
