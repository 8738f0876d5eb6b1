"""Read OpenFOAM ASCII field files (internalField only): uniform or nonuniform List<scalar>,
List<vector> or List<tensor>. Enough for tests and post-processing; binary is not supported.
"""
from __future__ import annotations

import re
from pathlib import Path

import numpy as np

_NCOMP = {"scalar": 1, "vector": 3, "tensor": 9, "symmTensor": 6}


def read_internal_field(path: str | Path, ncells: int | None = None) -> np.ndarray:
    """The internalField of an ASCII OpenFOAM field file as an (n,) or (n, k) array."""
    text = Path(path).read_text()
    m = re.search(r"internalField\s+uniform\s+([^;]+);", text)
    if m:
        raw = m.group(1).strip()
        vals = np.array([float(v) for v in raw.strip("()").split()])
        if ncells is None:
            raise ValueError(f"{path}: uniform internalField needs ncells")
        return np.tile(vals, (ncells, 1)).squeeze()
    m = re.search(r"internalField\s+nonuniform\s+List<(\w+)>\s*(\d+)\s*\(", text)
    if not m:
        raise ValueError(f"{path}: no ASCII internalField found")
    kind, n = m.group(1), int(m.group(2))
    body_start = m.end()
    k = _NCOMP[kind]
    if k == 1:
        body = text[body_start:body_start + text[body_start:].index(")")]
        vals = np.array(body.split(), dtype=float)
    else:
        end = text.index("\n)", body_start)
        body = text[body_start:end].replace("(", " ").replace(")", " ")
        vals = np.array(body.split(), dtype=float).reshape(n, k)
    if len(vals) != n:
        raise ValueError(f"{path}: expected {n} values, read {len(vals)}")
    return vals
