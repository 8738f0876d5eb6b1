"""Stability stage driver: finite-element strength reduction (FreeFEM) + Bishop cross-check.

Inputs: a scene dict (validated, SI), ``mesh/mesh.msh`` + ``mesh/tags.json`` of the mesh stage,
optionally a per-vertex field (unit weight, effective pore pressure) for the wet case.
Outputs (in ``outdir``): ``ssr.in`` (FreeFEM input), ``curve.csv`` (SRF, converged,
iterations, residual, max displacement per trial), ``summary.json`` (F_S, bracket, criterion,
Bishop F_S and circle, wall times), ``mechanism.vtu`` (incremental displacement and plastic
shear strain at the smallest non-converged SRF).

Why one FreeFEM run per F_S (not one per trial SRF): a trial costs 0.01-4 s, while starting
FreeFEM, reading the mesh, assembling and factorising the elastic matrix costs 0.5-1 s; in one
process the factorisation is reused by every iteration of every trial. Every trial starts from
the unloaded state (cold start), so F_S does not depend on the order of the trials; a failed
trial runs to the iteration cap (the early divergence and prediction tests are opt-in). See
docs/stability.md.

Entry: ``python -m slidechain solve_ssr_dry SCENE.yaml MESHDIR OUTDIR``.
"""
from __future__ import annotations

import copy
import json
import os
import time
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from slidechain.stability import input as si
from slidechain.core.tools import FREEFEM, ROOT, apply_env, run_tool

SSR_EDP = ROOT / "freefem" / "ssr.edp"


SINGLE_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "MKL_NUM_THREADS",
                      "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")


def run_ssr(mesh: Path, input_file: Path, outdir: Path, numerics: Mapping | None = None,
            extra: Sequence[str] = (), log: Path | None = None, timeout: float = 3600,
            on_line=None) -> dict:
    """Run ``freefem/ssr.edp`` once (search inside); return its summary.json plus the curve.
    ``on_line``: a callable given each output line as it comes (progress); ``log``: the
    command and its output, streamed."""
    apply_env()
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    cmd = [FREEFEM, "-nw", "-ne", str(SSR_EDP), "-ssr.mesh", str(mesh), "-ssr.in", str(input_file),
           "-ssr.out", str(outdir), *si.numerics_flags(numerics), *extra]
    # one SSR process is single-threaded by design (slidechain/stability/fs_time.WORKERS of them run at a time
    # on the two cores); Snakemake sets OMP/BLAS thread counts to the rule's `threads: 2`, which
    # made each of the two processes run two BLAS threads on two cores: twice the wall time
    env = os.environ.copy()
    for var in SINGLE_THREAD_VARS:
        env[var] = "1"
    t0 = time.perf_counter()
    proc = run_tool(cmd, log=log, on_line=on_line, env=env, timeout=timeout)
    wall = time.perf_counter() - t0
    text = proc.stdout
    if proc.returncode != 0 or not (outdir / "summary.json").exists():
        raise RuntimeError(f"ssr.edp failed (exit {proc.returncode}):\n{text[-3000:]}")
    summary = json.loads((outdir / "summary.json").read_text())
    summary["process_wall_s"] = wall
    summary["curve"] = read_curve(outdir / "curve.csv")
    summary["log_tail"] = [l for l in text.splitlines() if l.startswith("ssr:")][-3:]
    return summary


def read_curve(path: Path) -> list[dict]:
    """Trials of curve.csv sorted by SRF (the max-displacement-against-SRF curve)."""
    lines = Path(path).read_text().strip().splitlines()
    keys = lines[0].split(",")
    rows = [dict(zip(keys, map(float, l.split(",")))) for l in lines[1:]]
    return sorted(rows, key=lambda r: r["srf"])


def displacement_jump(curve: Sequence[Mapping]) -> dict:
    """The failure cross-check on the max-displacement-against-SRF curve.

    ``failed_over_elastic``: max|u| of the smallest failed trial (at its iteration cap) over
    max|u| of the lowest-SRF trial (elastic or nearly so); ``converged_over_elastic``: the same
    for the largest converged trial. Both >> 1 when the curve turns up sharply before the first
    non-converged SRF (cohesive slopes); a failed trial stopped early by the divergence test has
    not had the iterations to run away, so its value is a lower bound.
    """
    conv = [r for r in curve if r["converged"] > 0]
    fail = [r for r in curve if r["converged"] == 0]
    if not conv or not fail:
        return {"failed_over_elastic": float("nan"), "converged_over_elastic": float("nan")}
    base = min(curve, key=lambda r: r["srf"])["max_displacement_m"]
    lo = max(conv, key=lambda r: r["srf"])["max_displacement_m"]
    hi = min(fail, key=lambda r: r["srf"])["max_displacement_m"]
    return {"failed_over_elastic": hi / base, "converged_over_elastic": lo / base}


# ------------------------------------------------------------------------ test/benchmark meshes
def build_section_mesh(scene: Mapping, outdir: Path, size: float,
                       surface_size: float | None = None) -> dict:
    """Mesh a (test) scene section with the mesh stage (slidechain/mesh/slope.py) at a given size.

    For verification and benchmark sections given as plain dicts: ``size`` everywhere, or
    ``surface_size`` at the ground surface growing to ``size`` over 5 ``size``. Returns the tag
    table and the node count.
    """
    from slidechain.mesh import slope as mh

    s = copy.deepcopy(dict(scene))
    s.setdefault("scene", {"name": "ssr_test"})
    fine = surface_size is not None and surface_size < size
    s["mesh"] = {"size": size, "surface_size": surface_size if fine else size,
                 "surface_band": 5 * size if fine else 0.0, "algorithm": "frontal_delaunay",
                 "optimize": True}
    summary = mh.build(s, Path(outdir))
    return {"tags": mh.tag_table(s), "nodes": summary["nodes"]}


def bishop_for_scene(scene: Mapping, field_xy: np.ndarray | None = None,
                     gamma: np.ndarray | None = None, p_star: np.ndarray | None = None,
                     min_cohesion: float = 0.0, **search_kw) -> dict:
    """Bishop simplified F and critical circle for the scene (optionally a wet field).

    ``min_cohesion`` (Pa, the SSR's ``stability.min_cohesion``): c' = max(c', min_cohesion) here
    too, so that the cross-check has the strengths the SSR has (on Park's lab slope the 50 Pa floor
    alone raises the dry Bishop F from 1.063 to 1.205: docs/stability.md, "Newton, single load step")."""
    from slidechain.stability import bishop as bp

    if min_cohesion > 0:
        scene = copy.deepcopy(dict(scene))
        for m in scene["materials"].values():
            if m.get("mechanical"):
                m["mechanical"]["cohesion"] = max(float(m["mechanical"]["cohesion"]), float(min_cohesion))
    sec = bp.section_from_scene(scene, g=si.G)
    g_f = bp.field_from_vertices(field_xy, gamma) if gamma is not None else None
    p_f = bp.field_from_vertices(field_xy, p_star) if p_star is not None else None
    t0 = time.perf_counter()
    c = bp.search(sec, gamma=g_f, p_star=p_f, **search_kw)
    return {"factor_of_safety": c.fs, "centre": [c.xc, c.yc], "radius": c.r,
            "x_entry": c.x_entry, "x_exit": c.x_exit, "wall_s": time.perf_counter() - t0,
            "method": "Bishop simplified, circular search (slidechain/stability/bishop.py)"}


def search_start(numerics: Mapping | None, bishop: Mapping | None) -> tuple[dict, dict]:
    """Numerics with the SRF search's start: at the Bishop F when ``srf_start`` is ``bishop``
    (the default) and a Bishop F is given, else at ``srf_initial``.

    From Bishop: first trial at F_Bishop (clamped to [srf_min, srf_max]), bracketing step
    8 srf_tolerance doubled after each bracketing trial, so the bracket is a power of two times
    srf_tolerance wide and bisection ends exactly at srf_tolerance. Trials start from the unloaded
    state, so the start changes the number of trials, not F_S (docs/stability.md).
    """
    n = dict(numerics or {})
    tol = float(n.get("srf_tolerance", 0.005))
    if n.get("srf_start", "bishop") == "bishop" and bishop is not None and bishop.get("factor_of_safety", 0) > 0:
        f = float(bishop["factor_of_safety"])
        f = min(max(f, float(n.get("srf_min", 0.2))), float(n.get("srf_max", 10.0)))
        n["srf_initial"], n["srf_step"] = round(f, 4), 8 * tol
        return n, {"start": "bishop", "srf_first": n["srf_initial"], "step": 8 * tol, "step_growth": 2.0,
                   "extra_flags": ["-ssr.grow", "2"]}
    return n, {"start": "srf_initial", "srf_first": float(n.get("srf_initial", 0.8)),
               "step": float(n.get("srf_step", 0.2)), "step_growth": 1.0, "extra_flags": []}


def analyse(scene: Mapping, mesh_dir: Path, outdir: Path, numerics: Mapping | None = None,
            field: Path | None = None, bishop: bool = True, log: Path | None = None,
            on_line=None) -> dict:
    """Dry (or wet, with ``field``) SSR F_S of a scene on the mesh stage's output + Bishop.

    Writes ``outdir/{ssr.in, curve.csv, summary.json, mechanism.vtu}``; returns the summary.
    """
    mesh_dir, outdir = Path(mesh_dir), Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    tags = json.loads((mesh_dir / "tags.json").read_text())
    inp = si.write_input(outdir / "ssr.in", scene, tags, str(field) if field else None)
    bish = None
    if bishop:
        xy = gam = pst = None
        if field is not None:
            data = np.loadtxt(field, skiprows=1)
            xy, gam, pst = data[:, :2], data[:, 2], data[:, 3]
        bish = bishop_for_scene(scene, xy, gam, pst, min_cohesion=float((numerics or {}).get("min_cohesion", 0.0)))
    numerics, search = search_start(numerics, bish)
    summary = run_ssr(mesh_dir / "mesh.msh", inp, outdir, numerics, extra=search.pop("extra_flags"), log=log,
                      on_line=on_line)
    summary["search"] = search
    summary["displacement_jump"] = displacement_jump(summary["curve"])
    if bish is not None:
        summary["bishop"] = bish
    curve = summary.pop("curve")
    (outdir / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    summary["curve"] = curve
    return summary


def format_fs(summary: Mapping) -> str:
    """One line: F_S with its bracket and the criterion that defines it (printed with every F_S)."""
    c = summary["criterion"]
    head = (f"SSR F_S = {summary['factor_of_safety']:.4f} (converged {summary['srf_last_converged']:.4f}, "
            f"failed {summary['srf_first_failed']:.4f}; ")
    if c.get("method") == "newton" and c.get("loading") == "single":
        n = summary.get("newton", {})
        cap = n.get("cap_stops", 0)
        body = (f"newton, single load step: each trial one solve at the full load from the unloaded state; "
                f"failure = its divergence (max|u| > {c['divergence_factor']:g} x max(its start, the elastic "
                f"max|u|)) before ||R|| <= {c['newton_tolerance']:g} ||F||, bisection to {c['srf_tolerance']:g}; "
                f"{n.get('iterations', 0)} iterations, {n.get('factorisations', 0)} factorisations over "
                f"{summary.get('trials', 0)} trials; "
                + (f"WARNING: {cap} trial(s) stopped at the safety cap of {c['single_max_iterations']} iterations, "
                   "where the F_S hangs on the cap; " if cap else "no trial at the safety cap; ")
                + f"initial guess {c.get('initial_guess', 'zero').replace('_', ' ')}; energy line search)")
    elif c.get("method") == "newton":
        n = summary.get("newton", {})
        body = (f"newton: failure = load step cut below {c['load_step_min']:g} (a step is cut when "
                f"||R|| <= {c['newton_tolerance']:g} ||lambda F|| is not reached in {c['newton_max_iterations']} "
                f"iterations or the line search finds no descent), bisection to {c['srf_tolerance']:g}; "
                f"{n.get('iterations', 0)} iterations, {n.get('load_steps', 0)} load steps, "
                f"{n.get('factorisations', 0)} factorisations over {summary.get('trials', 0)} trials; "
                f"{c.get('start', 'cold')} start; {c.get('line_search', 'residual')} line search)")
    else:
        body = (f"cap {c['max_iterations']} iterations, "
                f"max|dU|/max|U| < {c['tolerance']:g}, ||R||/||F|| < {c['residual_tolerance']:g}, "
                f"bisection to {c['srf_tolerance']:g}"
                + (f"; early failure: divergence test (min max|K^-1 R|/max|U| over {c['diverge_window']} iterations "
                   f"> {c.get('diverge_factor', 1.25):g} x the {c['diverge_window']} before)"
                   if c.get("diverge_window", 0) > 0 and not c.get("shadow", 0) else "")
                + (f"; early failure: predicted beyond the cap (window {c['predict_window']})"
                   if c.get("predict_window", 0) > 0 and not c.get("shadow", 0) else "")
                + f"; {c.get('start', 'warm')} start)")
    s = head + body
    if c.get("flow_rule") == "associated":
        s += "; associated flow (psi = phi)"
    if c.get("min_cohesion", 0) > 0:
        s += f"; cohesion floor {c['min_cohesion']:g} Pa"
    if "bishop" in summary:
        floor = " (same cohesion floor)" if c.get("min_cohesion", 0) > 0 else ""
        s += f"; Bishop F{floor} = {summary['bishop']['factor_of_safety']:.4f}"
    return s
