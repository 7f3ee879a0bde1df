#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""LF_DEM's data_*.dat (its '#n: name' header, then one row per output) as the CSV that
analysis/lfdem_dynamic.py reads, with a provenance line first.

    analysis/lfdem_data.py DATA.dat --provenance "LF_DEM ... commit, command, files" > OUT.csv

Columns: time, strain, shear_rate, eta_r, eta_contact, eta_dashpot, eta_hydro, N1_viscosity,
N2_viscosity, pressure, pressure_contact, min_gap, contact_number, number_of_interactions,
max_velocity, dt, and N1, N2 as stresses (LF_DEM's N1/N2 viscosities times its rate)."""
import argparse
import re
import sys

# output column: LF_DEM's header name
COLUMNS = [
    ("time", "time"),
    ("strain", "cumulated shear strain"),
    ("shear_rate", "shear rate"),
    ("eta_r", "viscosity"),
    ("eta_contact", "Viscosity(contact)"),
    ("eta_dashpot", "Viscosity(dashpot)"),
    ("eta_hydro", "Viscosity(hydro)"),
    ("N1_viscosity", "N1 viscosity"),
    ("N2_viscosity", "N2 viscosity"),
    ("pressure", "particle pressure"),
    ("pressure_contact", "particle pressure contact"),
    ("min_gap", "min gap"),
    ("contact_number", "contact number"),
    ("number_of_interactions", "number of interaction"),
    ("max_velocity", "max velocity"),
    ("dt", "dt"),
]


def header_columns(lines):
    """{name: 0-based column} from LF_DEM's '#n: name' lines (ranges such as '#28-30:' skipped)."""
    found = {}
    for line in lines:
        m = re.match(r"#(\d+): (.+)$", line.strip())
        if m:
            found[m.group(2).strip()] = int(m.group(1)) - 1
    return found


def convert(text, provenance):
    lines = text.splitlines()
    where = header_columns(lines)
    missing = [name for _, name in COLUMNS if name not in where]
    if missing:
        raise SystemExit(f"LF_DEM data file lacks the columns {missing}")
    out = [f"# {provenance}", ",".join([c for c, _ in COLUMNS] + ["N1", "N2"])]
    for line in lines:
        if not line.strip() or line.startswith("#"):
            continue
        v = line.split()
        row = [v[where[name]] for _, name in COLUMNS]
        rate = float(v[where["shear rate"]])
        row += [repr(float(v[where["N1 viscosity"]]) * rate),
                repr(float(v[where["N2 viscosity"]]) * rate)]
        out.append(",".join(row))
    return "\n".join(out) + "\n"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("data")
    ap.add_argument("--provenance", required=True,
                    help="where the rows come from: LF_DEM's commit, its command, the files")
    a = ap.parse_args(argv)
    with open(a.data) as f:
        sys.stdout.write(convert(f.read(), a.provenance))


if __name__ == "__main__":
    main(sys.argv[1:])
