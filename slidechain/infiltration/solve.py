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
read the fields through :func:`slidechain.core.fields.read_fields_manifest` only, never by listing the folder, so a
scene edited between runs (other snapshot times) cannot mix in an earlier run's files.
File names are ``fields_<lround(t)>`` (richards.edp): times are whole seconds apart or refused.

Entry: ``python -m slidechain solve_richards SCENE_JSON MESH_DIR OUTDIR``.
"""
from __future__ import annotations

import copy
import json
import re
from pathlib import Path

import numpy as np

from slidechain.infiltration import input as ii
from slidechain.core import integrity as ig
from slidechain.core.fields import FIELDS, MANIFEST, field_label, field_name, write_fields_manifest
from slidechain.infiltration import richards as ip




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
