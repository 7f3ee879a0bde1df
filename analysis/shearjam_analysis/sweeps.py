#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Reads `shearjam sweep` results: DIR/sweep.csv rows as dicts (values as strings), the varied
keys, and grouping helpers. Several directories are concatenated (their keys united)."""
import csv
import json
import os


def read(dirs):
    if isinstance(dirs, str):
        dirs = [dirs]
    rows, keys = [], []
    for d in dirs:
        path = os.path.join(d, "sweep.csv")
        if not os.path.exists(path):
            raise SystemExit(f"{path}: missing (run `shearjam sweep ... --out {d}` first)")
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            cols = reader.fieldnames
            for k in cols[1:cols.index("status")]:
                if k not in keys:
                    keys.append(k)
            for r in reader:
                r["dir"] = os.path.join(d, r["point"])
                rows.append(r)
    return {"rows": rows, "keys": keys}


def value(row, key, default=""):
    """A point's value of KEY: its sweep.csv column, else (a key the sweep set for all its points,
    or another sweep of the table varied) the point's resolved input, from its summary.json."""
    v = row.get(key, "")
    if v in ("", None) and "." in key:
        v = input_value(row, key)
    return default if v in ("", None) else v


_inputs = {}


def inputs(row):
    """The point's resolved input (its summary.json "input"; {} when it has none)."""
    d = row.get("dir", "")
    if d not in _inputs:
        path = os.path.join(d, "summary.json")
        _inputs[d] = {}
        if os.path.exists(path):
            with open(path) as f:
                _inputs[d] = json.load(f).get("input", {})
    return _inputs[d]


def input_value(row, key):
    """KEY ("section.name") of the point's resolved input as sweep.csv writes it, "" if absent."""
    section, name = key.split(".", 1)
    v = inputs(row).get(section, {}).get(name, "")
    return f"{v:g}" if isinstance(v, float) else str(v)


def number(row, key, default=float("nan")):
    v = value(row, key)
    try:
        return float(v)
    except ValueError:
        return default


def steady(row):
    """The point's steady-state verdict (summary.json "steady"); False when it has none."""
    return row.get("status") == "finished" and value(row, "steady") == "1"


def group(table, keys):
    """[(values tuple, rows)] in order of first appearance. Points that name no value of a key
    (no summary yet, and the sweep set the key for all) belong to no group."""
    out = {}
    for r in table["rows"]:
        values = tuple(value(r, k) for k in keys)
        if "" not in values:
            out.setdefault(values, []).append(r)
    return list(out.items())


def label(keys, values):
    short = {"physics.mu_s": "mu_s", "physics.mu_r": "mu_r", "shear.stress": "sigma",
             "system.phi": "phi"}
    return ", ".join(f"{short.get(k, k)}={v}" for k, v in zip(keys, values))
