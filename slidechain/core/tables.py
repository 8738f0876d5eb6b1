"""Numeric CSV files with one header line, as the stages write them (sensors, series, deposits,
particles, terrain)."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np


def read_columns(path: str | Path) -> dict[str, np.ndarray]:
    """The columns by header name, as float arrays (empty arrays when there are no rows)."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    head, body = rows[0], rows[1:]
    data = np.array([[float(v) for v in r] for r in body]) if body else np.zeros((0, len(head)))
    return {name: data[:, j] for j, name in enumerate(head)}


def read_array(path: str | Path) -> np.ndarray:
    """The rows as an (n, columns) float array, header skipped."""
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
