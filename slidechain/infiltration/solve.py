"""Workflow entry of the infiltration stage: input file, FreeFEM run, mass-balance check.

Inputs: ``scene.json`` (validated), the mesh folder (``mesh.msh``, ``tags.json``), an output
folder. Steps:
1. output times = the scene's ``time.output_times`` plus, when the stability stage is on,
   t = 0 and a grid every ``stability.field_interval`` seconds from the first rain to the end
   (the snapshots from which F_S(t) is evaluated: slidechain/stability/fs_time.py);
2. ``input.txt`` by slidechain/infiltration/input.py, then ``freefem/richards.edp``;
3. the run fails loudly (exit 1, FreeFEM's diagnostics on stderr, no ``summary.json``) when
   FreeFEM fails: input error, time step below dt_min, NaN, or a final cumulative mass-balance
   error above ``infiltration.mass_tolerance`` (richards.edp exit codes 2-5).

The field files go to their own folder, ``OUTDIR/fields/`` (the rule's ``directory()`` output;
``-rich.fields``). Stale files: the folders are cleared of every ``fields_*.vtu`` / ``fields_*.csv`` and of the
manifest before FreeFEM runs, and ``fields.json`` (written last, atomically, after checking each
file exists and reads back complete) lists the times, file names, sizes and SHA-256 this run
wrote: ``{"times": [...], "files": [...], "records": [{"bytes", "sha256"}, ...]}``; a reader
refuses a file that no longer matches (slidechain/core/integrity.py), and the Snakefile removes such a
manifest before planning so the stage is redone. Readers (slidechain/stability/fs_time.py, slidechain/infiltration/plot.py)
read the fields through :func:`read_fields_manifest` only, never by listing the folder, so a
scene edited between runs (other snapshot times) cannot mix in an earlier run's files.
File names are ``fields_<lround(t)>`` (richards.edp): times are whole seconds apart or refused.

Entry: ``python -m slidechain solve_richards SCENE_JSON MESH_DIR OUTDIR``.
"""
from __future__ import annotations

import copy
import json
import re
import math
from pathlib import Path

import numpy as np

from slidechain.infiltration import input as ii
from slidechain.core import integrity as ig
from slidechain.infiltration import richards as ip


MANIFEST = "fields.json"
FIELDS = "fields"   # the field files' own folder inside the stage folder (a directory() output)


def field_label(t: float) -> int:
    """The whole second in a field file's name: richards.edp's lround(t) (t >= 0)."""
    return int(math.floor(t + 0.5))


def field_name(t: float, ext: str = "vtu") -> str:
    return f"fields_{field_label(t)}.{ext}"


def snapshot_times(scene: dict) -> list[float]:
    """The infiltration output times: the scene's own (and the end), t = 0 and the rain onset
    when the stability stage is on, and its grid every ``stability.field_interval`` s. A time
    whose file name (whole seconds) is taken by a time before it in that order is left out;
    two of the scene's own times sharing a name are refused (ValueError: one file would hold
    both; slidechain/core/scene.py refuses such a scene before anything runs)."""
    end = scene["time"]["end"]
    tiers = [sorted(set(scene["time"]["output_times"]) | {end})]
    if scene["stages"]["stability"]:
        rain = [r["start"] for r in scene["rainfall"] if r["intensity"] > 0 and r["start"] < end]
        start = min(rain) if rain else 0.0
        step = scene["stability"]["field_interval"]
        tiers += [[start, 0.0], sorted(float(t) for t in np.arange(start, end, step))]
    by_label: dict[int, float] = {}
    for k, tier in enumerate(tiers):
        for t in (round(x, 6) for x in tier):
            other = by_label.setdefault(field_label(t), t)
            if k == 0 and other != t:
                raise ValueError(f"time.output_times: {other:g} s and {t:g} s would both be "
                                 f"written to {field_name(t)}: output times must differ once "
                                 "rounded to whole seconds")
    return sorted(by_label.values())


def clear_fields(outdir: Path) -> None:
    """Remove an earlier run's field files (also those of a version that wrote them beside
    the manifest) and manifest from the folder."""
    (outdir / MANIFEST).unlink(missing_ok=True)
    for folder in (outdir, outdir / FIELDS):
        for pattern in ("fields_*.vtu", "fields_*.csv"):
            for p in folder.glob(pattern):
                p.unlink()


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


def run(scene: dict, mesh_dir: Path, outdir: Path) -> dict:
    ig.check_mesh(mesh_dir)
    outdir.mkdir(parents=True, exist_ok=True)
    tags = json.loads((mesh_dir / "tags.json").read_text())
    s = copy.deepcopy(scene)
    times = snapshot_times(scene)
    s["time"]["output_times"] = times
    clear_fields(outdir)
    (outdir / FIELDS).mkdir(exist_ok=True)
    inp = outdir / "input.txt"
    ii.write_freefem_input(s, tags, inp)
    from slidechain.core.progress import Progress

    bar = Progress(f"infiltration {scene['scene']['name']}")
    t_end = float(scene["time"]["end"])
    fmt_t = re.compile(r"richards\.edp: t = (\S+) s, step (\d+), dt (\S+) s")

    def on_line(line: str) -> None:   # one line per output time (rate-limited) on the terminal
        m = fmt_t.match(line)
        if m:
            t = float(m.group(1))
            bar.line(f"t = {t:.0f} / {t_end:.0f} s ({100 * t / t_end:3.0f} %), step {m.group(2)}, "
                     f"dt {float(m.group(3)):.3g} s")

    # the solver's output goes into richards.log as it runs
    proc = ip.run_richards(mesh_dir / "mesh.msh", inp, outdir, stream_log=outdir / "richards.log",
                           on_line=on_line, extra_args=("-rich.fields", str(outdir / FIELDS)))
    bar.close()
    # and once more, whole and atomically (a full disk is then one clear line, slidechain/core/integrity.py)
    ig.write_text_atomic(outdir / "richards.log", proc.stdout + proc.stderr)
    if proc.returncode != 0:
        raise RuntimeError(f"richards.edp failed (exit {proc.returncode}):\n"
                           f"{(proc.stdout + proc.stderr)[-3000:]}")
    try:
        summary = ip.read_summary(outdir)
    except (OSError, ValueError):
        raise RuntimeError(f"{outdir / 'summary.json'}: missing or incomplete after richards.edp "
                           "exited 0 (is the disk full?)") from None
    check_series(outdir, summary)
    write_fields_manifest(outdir, times)
    return summary


def check_series(outdir: Path, summary: dict) -> None:
    """FreeFEM does not check its writes: sensors.csv and mass_balance.csv must be complete
    (every line ended, every row as wide as the header, numbers throughout) and the mass
    balance must hold one row per accepted step, the last at the end time."""
    for name in ("sensors.csv", "mass_balance.csv"):
        p = outdir / name
        text = p.read_text() if p.is_file() else ""
        lines = text.split("\n")
        width = len(lines[0].split(",")) if lines else 0
        try:
            rows = [[float(v) for v in ln.split(",")] for ln in lines[1:-1]]
            ok = text.endswith("\n") and all(len(r) == width for r in rows)
        except ValueError:
            ok = False
        if ok and name == "mass_balance.csv":
            ok = len(rows) == summary["steps"] and abs(rows[-1][1] - summary["t_end"]) < 0.5
        if not ok:
            raise RuntimeError(f"{p}: incomplete after richards.edp exited 0 (is the disk full?)")
