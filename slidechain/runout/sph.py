"""Propagation with the in-repo SPH solver for one rheology of the transition stage.

Inputs: ``runout/transition.json`` and its ``case_<rheology>.json`` (slidechain/runout/transition.py).
Outputs: ``runout/sph_<rheology>/`` (frames/*.vtu, series.csv, deposit.csv, metrics.json, from
``build/sph/slidechain-sph``; metrics.json gains ``status`` and ``frames``, the frame files of
this run in time order). The folder is cleared of an earlier run's frames and results first,
so nothing stale is read. When the scene did not fail, ``metrics.json`` says
``"status": "skipped"`` with the reason, and nothing else is written. A solver failure (bad
case: exit 2, NaN: exit 3) is passed on with its message.

Stop and bed (issue 12): the transition's case stops by kinetic energy (``stop``: KE below 1 %
of its peak for 0.5 s) within an end time and on a bed sized from the mass
(slidechain/runout/transition.py). This module runs the case as ``case.json`` in OUTDIR and checks how it
ended: when the mass reached the end of the bed (the front, beyond which the case's
front_mass_fraction of the mass lies, within BED_MARGIN spacings of the bed's end: the solver stops
there at once, ``stop.front_limit``; or more of the mass ran off the end than that fraction) the
bed is extended by its own downslope length
(``terrain.csv`` in OUTDIR) and the run repeated; when the run reached its end time still
moving, the end time is doubled up to ``end_time_cap_s`` (runout.end_time) and the run
repeated; at most MAX_ATTEMPTS runs. A run that never stops by kinetic energy raises
(RuntimeError, exit 1) saying why. ``metrics.json`` gains ``stopped_by``
(``kinetic_energy`` | ``end_time`` | the solver's other reasons), ``attempts`` (one record per
run: end time, bed end, stop reason, front, wall time), ``bed_end_x`` and ``end_time_s``.

Entry: ``python -m slidechain run_sph TRANSITION_JSON RHEOLOGY OUTDIR``.
"""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

from slidechain.core.tables import read_array
from slidechain.core.pvd import write_pvd
from slidechain.core.tools import ROOT, apply_env, run_tool
from slidechain.runout.transition import extend_bed

SPH = ROOT / "build" / "sph" / "slidechain-sph"


OUTPUTS = ("metrics.json", "series.csv", "deposit.csv", "sph.log", "frames.pvd", "case.json",
           "terrain.csv")
MAX_ATTEMPTS = 4      # runs of one rheology (the first and up to three extensions)
BED_MARGIN = 3.0      # spacings between the final front and the bed's end that count as "reached"
STOPPED_BY = {"ke_below_fraction": "kinetic_energy", "end_time": "end_time"}


def over_bed(x: np.ndarray, bed: np.ndarray) -> np.ndarray:
    """Which of the particles at x lie over the bed polyline (x, y rows): one past its end falls
    freely until it leaves the domain, so its speed is not the flow's (report, runout figures)."""
    return (x >= bed[:, 0].min()) & (x <= bed[:, 0].max())


REST_SPEED = 0.1      # m/s: a particle slower than this when the run stops is part of the deposit at rest
FRONT_SPEED_WINDOW = 0.5  # s: the front's speed at the stop is taken over the last FRONT_SPEED_WINDOW of series.csv


def stop_state(x: np.ndarray, speed: np.ndarray, t: np.ndarray, front: np.ndarray,
               front_initial: float, mass_fraction: float, downslope: str) -> dict:
    """What the mass was doing when the run stopped (issue 14): the kinetic-energy stop (KE below
    1 % of its peak) can come while a few particles still glide, and the front beyond which
    ``mass_fraction`` of the mass lies is then theirs. From the last frame (particle x and speed)
    and series.csv (t, front): the share of the particles faster than REST_SPEED, their share of
    the kinetic energy left (equal masses assumed), the fastest, the front's mean speed over the
    last FRONT_SPEED_WINDOW s, and the deposit at rest (the other particles): its front beyond
    which ``mass_fraction`` of it lies, as travel from the initial front towards ``downslope``
    (the case's output.front_direction, "-x" or "+x"), and its farthest particle."""
    moving = speed > REST_SPEED
    k = t >= t[-1] - FRONT_SPEED_WINDOW
    span = float(t[k][-1] - t[k][0])
    sign = -1.0 if downslope == "-x" else 1.0
    out = {"rest_speed_m_s": REST_SPEED, "moving_share": float(moving.mean()),
           "moving_ke_share": float((speed[moving] ** 2).sum() / max(float((speed ** 2).sum()), 1e-300)),
           "fastest_m_s": float(speed.max()),
           "front_speed_m_s": float(abs(front[k][-1] - front[k][0]) / span) if span > 0 else 0.0,
           "front_speed_window_s": FRONT_SPEED_WINDOW}
    if (~moving).any():
        d = sign * (x[~moving] - front_initial)
        out.update(rest_front_travel_m=float(np.quantile(d, 1.0 - mass_fraction)),
                   rest_farthest_travel_m=float(d.max()))
    return out


def clear_outputs(outdir: Path) -> None:
    """Remove an earlier run's frames and results, so that the folder holds this run's only."""
    shutil.rmtree(outdir / "frames", ignore_errors=True)
    for name in OUTPUTS:
        (outdir / name).unlink(missing_ok=True)


def run(transition: Path, rheology: str, outdir: Path) -> dict:
    rec = json.loads(transition.read_text())
    outdir.mkdir(parents=True, exist_ok=True)
    clear_outputs(outdir)
    if rec["status"] != "ok":
        m = {"status": "skipped", "reason": rec.get("message", rec["status"])}
        (outdir / "metrics.json").write_text(json.dumps(m, indent=2) + "\n")
        return m
    if rheology not in rec["cases"]:
        raise ValueError(f"{transition}: no case for rheology {rheology!r} "
                         f"(have {', '.join(rec['cases'])})")
    if not SPH.exists():
        raise FileNotFoundError(f"{SPH} is missing: run `make setup`")
    apply_env()
    case_file = transition.parent / rec["cases"][rheology]
    cdir = case_file.parent   # the case names its particles and terrain relative to itself
    case = json.loads(case_file.read_text())
    case["particles"] = str((cdir / case["particles"]).resolve())
    terrain = read_array(cdir / case["walls"]["terrain"])
    cap = float(rec.get("end_time_cap_s", case["end_time"]))
    minus = case["output"]["front_direction"] == "-x"
    attempts = []
    from slidechain.core.progress import Progress

    bar = Progress(f"SPH {rheology}")
    for attempt in range(MAX_ATTEMPTS):
        clear_outputs(outdir)
        np.savetxt(outdir / "terrain.csv", terrain, delimiter=",", header="x,y", comments="", fmt="%.6f")
        case["walls"]["terrain"] = "terrain.csv"
        bed_end = float(terrain[0, 0] if minus else terrain[-1, 0])
        x0, x1 = float(terrain[:, 0].min()), float(terrain[:, 0].max())
        width = x1 - x0
        case["domain"][0] = min(case["domain"][0], x0 - 0.1 * width)
        case["domain"][1] = max(case["domain"][1], x1 + 0.1 * width)
        # stop at once when the front comes within BED_MARGIN spacings of the bed's end (the run
        # is repeated on a longer bed: the rest of this one would be wasted)
        margin = BED_MARGIN * float(case["dx"])
        case.setdefault("stop", {})["front_limit"] = bed_end + margin if minus else bed_end - margin
        (outdir / "case.json").write_text(json.dumps(case, indent=2) + "\n")
        # the solver's progress line (every 2 s of wall time) streams into sph.log and into this
        # stage's log as it runs, not at the end
        def on_line(line: str) -> None:
            print(line, end="", flush=True)
            if line.startswith("slidechain-sph: t = "):
                bar.line(line[len("slidechain-sph: "):].strip())

        p = run_tool([SPH, "run", outdir / "case.json", "--out", outdir], log=outdir / "sph.log", on_line=on_line)
        if p.returncode != 0:
            tail = "".join(p.stdout.splitlines(keepends=True)[-20:])
            raise RuntimeError(f"slidechain-sph failed (exit {p.returncode}): {tail[-2000:]}")
        m = json.loads((outdir / "metrics.json").read_text())
        # particles that ran off the end of the bed: more than the mass beyond the front (the
        # front_mass_fraction, 0: any) means the bed was too short
        lost = m["removed_particles"] / (m["particles"] + m["removed_particles"])
        reached = (m["stop_reason"] == "front_limit"
                   or lost > float(case["output"].get("front_mass_fraction", 0.0))
                   or abs(m["front_final"] - bed_end) < margin)
        attempts.append({"end_time_s": case["end_time"], "bed_end_x": bed_end,
                         "stop_reason": m["stop_reason"], "t_end": m["t_end"],
                         "front_final": m["front_final"], "removed_particles": m["removed_particles"],
                         "reached_bed_end": bool(reached), "wall_time_s": m["wall_time_s"]})
        if reached:
            # the bed's downslope length (from the foot of the slope, i.e. beyond the mass) doubled
            length = abs(bed_end - float(m["front_initial"]))
            terrain = extend_bed(terrain, "-x" if minus else "+x",
                                 bed_end - length if minus else bed_end + length)
            continue
        if m["stop_reason"] == "ke_below_fraction":
            break
        if m["stop_reason"] == "end_time" and case["end_time"] < cap * (1 - 1e-12):
            case["end_time"] = min(2.0 * case["end_time"], cap)
            continue
        break
    bar.close()
    m["stopped_by"] = STOPPED_BY.get(m["stop_reason"], m["stop_reason"])
    m["attempts"] = attempts
    m["bed_end_x"] = attempts[-1]["bed_end_x"]
    m["end_time_s"] = attempts[-1]["end_time_s"]
    (outdir / "metrics.json").write_text(json.dumps(m, indent=2) + "\n")
    if attempts[-1]["reached_bed_end"]:
        raise RuntimeError(f"the {rheology} mass still reached the end of the bed (x = "
                           f"{attempts[-1]['bed_end_x']:.2f} m) after {len(attempts)} runs, each with a "
                           f"longer bed: {attempts}")
    if m["stopped_by"] != "kinetic_energy":
        raise RuntimeError(f"the {rheology} run did not stop by kinetic energy (stop reason "
                           f"{m['stop_reason']} at t = {m['t_end']:.3f} s; KE {m['final_ke']:.4g} against "
                           f"the peak {m['peak_ke']:.4g} J/m) within runout.end_time = {cap:g} s: raise "
                           "runout.end_time")
    m["status"] = "ok"
    # the frames this run wrote (the folder was emptied first), in time order: readers take
    # the first and last frame from here, not from a listing of the folder
    m["frames"] = [f"frames/{f.name}" for f in sorted((outdir / "frames").glob("frame_*.vtu"))]
    if not m["frames"]:
        raise RuntimeError(f"slidechain-sph wrote no frame in {outdir / 'frames'}")
    (outdir / "metrics.json").write_text(json.dumps(m, indent=2) + "\n")
    write_pvd(outdir / "frames.pvd", [(frame_time(outdir / f), f) for f in m["frames"]])
    return m


def frame_time(path: Path) -> float:
    """The TimeValue (s) a slidechain-sph frame carries in its FieldData."""
    import re

    with open(path) as fh:
        head = fh.read(4000)
    hit = re.search(r'Name="TimeValue"[^>]*>\s*([^<\s]+)', head)
    if hit is None:
        raise RuntimeError(f"{path}: no TimeValue in its FieldData")
    return float(hit.group(1))
