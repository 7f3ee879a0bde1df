# SPDX-License-Identifier: BSD-3-Clause
"""The CSV and JSON files of runs, sweeps and reference data, read one way. In CSV files, blank
lines and lines starting with '#' (the reference data's provenance) are skipped; CRLF is read."""
import csv
import json
import os

import numpy as np


def read_rows(path):
    """The rows as dicts of strings."""
    with open(path, newline="") as f:
        lines = [line for line in f.read().splitlines() if line and not line.startswith("#")]
    return list(csv.DictReader(lines))


def read_numbers(path):
    """The rows as dicts of floats."""
    return [{k: float(v) for k, v in row.items()} for row in read_rows(path)]


def read_columns(path, missing_ok=False):
    """One numpy array per column ({} when the file has no rows, or is missing and missing_ok)."""
    if missing_ok and not os.path.exists(path):
        return {}
    rows = read_numbers(path)
    return {k: np.array([r[k] for r in rows]) for k in rows[0]} if rows else {}


def read_json(path, missing_ok=False):
    """The parsed file ({} when it is missing and missing_ok)."""
    if missing_ok and not os.path.exists(path):
        return {}
    with open(path) as f:
        return json.load(f)
