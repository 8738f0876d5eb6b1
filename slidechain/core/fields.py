"""The infiltration field series: the files one run of the infiltration stage wrote, their
manifest, and the reader every later stage uses.

The field files are ``fields/fields_<lround(t)>.vtu`` (point data psi, theta, S) inside the
stage folder; ``fields.json`` (written last, atomically) lists the times, the file names and each
file's size and SHA-256. Readers go through :func:`read_fields_manifest` (or :class:`Snapshots`)
only, never by listing the folder, so an earlier run's files are never mixed in, and a file that
no longer matches its record is refused (slidechain/core/integrity.py).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from slidechain.core import integrity as ig

MANIFEST = "fields.json"
FIELDS = "fields"   # the field files' own folder inside the stage folder (a directory() output)


def field_label(t: float) -> int:
    """The whole second in a field file's name: richards.edp's lround(t) (t >= 0)."""
    return int(math.floor(t + 0.5))


def field_name(t: float, ext: str = "vtu") -> str:
    return f"fields_{field_label(t)}.{ext}"


def write_fields_manifest(outdir: Path, times: list[float], csv_fields: bool = False) -> dict:
    """``fields.json`` for the times this run wrote, after checking each file is there, and
    each ``.vtu`` is complete (read back: psi, theta and S at every point, the same points in
    every file); it records each file's size and SHA-256, checked by every reader. The files
    are in ``outdir/FIELDS/``; the manifest names them relative to ``outdir``."""
    files = [f"{FIELDS}/{field_name(t)}" for t in times]
    for name in files + ([f"{FIELDS}/{field_name(t, 'csv')}" for t in times] if csv_fields else []):
        p = outdir / name
        if not p.is_file() or p.stat().st_size == 0:
            raise RuntimeError(f"{p}: missing or empty after the run (richards.edp writes one "
                               "file per output time; is the disk full?)")
    points = {check_field_file(outdir / name) for name in files}
    if len(points) > 1:
        raise RuntimeError(f"{outdir}: the field files hold different numbers of points "
                           f"({sorted(points)}): some were not written completely")
    rec = {"times": [float(t) for t in times], "files": files,
           "records": [ig.record(outdir / name) for name in files]}
    ig.write_text_atomic(outdir / MANIFEST, json.dumps(rec, indent=2) + "\n")
    from slidechain.core.pvd import write_pvd
    write_pvd(outdir / "fields.pvd", list(zip(rec["times"], files)))   # ParaView, times in s
    return rec


def check_field_file(path: Path) -> int:
    """The number of points of a complete field file; RuntimeError (one line) otherwise."""
    import meshio

    try:
        m = meshio.read(path)
        n = len(m.points)
        ok = n > 0 and all(np.asarray(m.point_data[k]).size == n for k in ("psi", "theta", "S"))
    except Exception as exc:   # meshio raises its own and the XML parser's errors
        raise RuntimeError(f"{path}: not a complete field file ({type(exc).__name__}: "
                           f"{' '.join(str(exc).split())[:120]}; is the disk full?)") from None
    if not ok:
        raise RuntimeError(f"{path}: not a complete field file (psi, theta, S at every point "
                           "expected)")
    return n


def read_fields_manifest(infil: Path) -> list[tuple[float, Path]]:
    """(t, path) of every field file the last run of the folder wrote, in time order."""
    infil = Path(infil)
    try:
        rec = json.loads((infil / MANIFEST).read_text())
    except FileNotFoundError:
        raise FileNotFoundError(f"{infil / MANIFEST}: missing: the infiltration stage writes it "
                                "after a complete run (rerun it)") from None
    records = rec.get("records") or [None] * len(rec["files"])
    out = sorted((float(t), infil / name) for t, name in zip(rec["times"], rec["files"]))
    for name, r in zip(rec["files"], records):
        p = infil / name
        if not p.is_file():
            raise FileNotFoundError(f"{p}: listed in {infil / MANIFEST} but missing")
        if r is None:
            raise ig.DamagedFile(f"{infil / MANIFEST}: records no size or checksum of {name} "
                                 "(written by an older version); rerun make run, which redoes it")
        ig.check(p, r, "the infiltration stage")
    if not out:
        raise FileNotFoundError(f"{infil / MANIFEST}: lists no fields")
    return out


class Snapshots:
    """Infiltration fields on the mesh vertices at the written times, interpolated in time."""

    def __init__(self, infil: Path):
        import meshio

        # Exactly the fields the last infiltration run wrote (its manifest), never a listing of
        # the folder: an earlier run's fields_<t>.vtu at other times must not be mixed in.
        listed = read_fields_manifest(infil)
        self.times: list[float] = [t for t, _ in listed]
        self.files: list[Path] = [p for _, p in listed]
        self._cache: dict[int, dict[str, np.ndarray]] = {}
        self._meshio = meshio

    def _load(self, k: int) -> dict[str, np.ndarray]:
        if k not in self._cache:
            m = self._meshio.read(self.files[k])
            self._cache[k] = {n: np.asarray(m.point_data[n], float).reshape(-1)
                              for n in ("psi", "theta", "S")}
        return self._cache[k]

    def at(self, t: float) -> dict[str, np.ndarray]:
        """psi, theta, S at time t (linear between snapshots, clamped to the written range)."""
        ts = self.times
        if t <= ts[0]:
            return self._load(0)
        if t >= ts[-1]:
            return self._load(len(ts) - 1)
        k = int(np.searchsorted(ts, t)) - 1
        w = (t - ts[k]) / (ts[k + 1] - ts[k])
        a, b = self._load(k), self._load(k + 1)
        return {n: (1 - w) * a[n] + w * b[n] for n in a}
