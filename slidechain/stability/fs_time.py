"""Stability stage of a wet scene: F_S(t) from the infiltration snapshots, the failure time.

Inputs: ``scene.json``, the mesh folder, the infiltration folder (the ``fields_<t>.vtu`` listed
in its ``fields.json``, written at the times of slidechain/infiltration/solve.snapshot_times: no
other file of the folder is read), an output folder (cleared of an earlier run's ``ssr/``
and results first). Method:
- the fields (psi, theta) at any time are interpolated linearly in time between the two
  nearest snapshots; the SSR field file follows (unit weight (rho_d + theta rho_w) g and
  effective pore pressure chi gamma_w psi, chi in suction by ``stability.suction_stress``:
  slidechain/stability/input.py);
- the times analysed are chosen by slidechain/stability/schedule.py (t = 0, coarse scan over the rain,
  bisection in time to ``stability.time_tolerance``; unchanged states reuse their F_S);
- each analysed time runs the Bishop cross-check, then one SSR search (FreeFEM) started at the
  Bishop F, in ``ssr/<t>/`` (<t> in whole seconds; curve.csv = displacement against SRF,
  summary.json, mechanism.vtu; ``ssr/`` is the rule's ``directory()`` output);
  two times at a time during the coarse scan (``WORKERS``).

Outputs: ``fs_vs_time.csv`` (t, F_S, Bishop F, computed, wall s), ``schedule.json`` (status,
failure time, bracket, the criterion printed with every F_S), ``failure.json`` (at failure:
the slip polyline, failed polygon, area, S statistics, pore pressure, from
slidechain/stability/failure_surface.py, with ``ssr/<t_f>/failed_mass.vtu`` beside the mechanism it was cut
from; otherwise the status and its message),
and ``status`` one of
``failed``, ``stable`` (no failure within the simulated period) or ``unstable_initially``
(the slope fails before any rain: the run stops with exit status 1 and says so).

Resume: every SSR search that completes is also kept in ``.ssr_done/<key>/`` of the output
folder, the key a SHA-256 of everything its result depends on (the mesh, the time's field file,
the scene, the SSR and Bishop sources). A run that was interrupted (Ctrl-C, a kill) and started
again takes the searches it had finished from there ("resumed" in schedule.json) and redoes only
the rest; any change of an input gives another key, so nothing stale is read. A run that
completes removes ``.ssr_done/``.

Entry: ``python -m slidechain solve_ssr SCENE_JSON MESH_DIR INFIL_DIR OUTDIR``.
"""
from __future__ import annotations

import csv
import hashlib
import json
import os
import shutil
import time
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

import numpy as np

from slidechain.stability import schedule as fs_schedule
from slidechain.core import integrity as ig
from slidechain.core.fields import Snapshots
from slidechain.core.scene import View
from slidechain.stability import ssr as st
from slidechain.stability import input as si

from slidechain.core.tools import ROOT  # noqa: E402

# SSR processes at a time (one SSR is single-threaded: UMFPACK on the reference BLAS, the compiled
# return mapping): during the coarse scan the next scan times start whenever a process is free,
# on the 2-core machines.
WORKERS = 2


RESUME_DIR = ".ssr_done"   # a resume cache beside the outputs, not one (Snakemake leaves it)
SSR_DIR = "ssr"            # one folder per analysed time inside it


def run_dir(outdir: Path, t: float) -> Path:
    """The SSR folder of the analysed time t (s): ``outdir/ssr/<t in whole seconds>``."""
    return Path(outdir) / SSR_DIR / f"{t:.0f}"
# the sources an SSR result depends on (a change of any of them gives another resume key)
RESUME_SOURCES = ("freefem/ssr.edp", "freefem/include/ssr_params.idp", "freefem/include/ssr_mohrcoulomb.idp",
                  "freefem/include/args.idp", "freefem/plugins/SSRMohrCoulomb.cpp",
                  "freefem/plugins/UMFPACKNR.cpp", "slidechain/stability/ssr.py", "slidechain/stability/input.py",
                  "slidechain/stability/bishop.py")


def resume_key(scene: dict, mesh: Path, field: Path) -> str:
    """SHA-256 of the inputs of one SSR search: mesh, field file, scene, sources."""
    h = hashlib.sha256()
    for part in (mesh.read_bytes(), field.read_bytes(), json.dumps(scene, sort_keys=True).encode()):
        h.update(hashlib.sha256(part).digest())
    for rel in RESUME_SOURCES:
        src = ROOT / rel
        h.update(rel.encode())
        h.update(hashlib.sha256(src.read_bytes()).digest() if src.exists() else b"-")
    return h.hexdigest()


def clear_outputs(outdir: Path) -> None:
    """Remove an earlier run's SSR folders and results: only this run's times are in outdir
    (also the ``ssr_<t>/`` folders and ``failed_mass.vtu`` of versions before ``ssr/``)."""
    shutil.rmtree(outdir / SSR_DIR, ignore_errors=True)
    for d in outdir.glob("ssr_*"):
        if d.is_dir():
            shutil.rmtree(d)
    for name in ("fs_vs_time.csv", "schedule.json", "failure.json", "failed_mass.vtu"):
        (outdir / name).unlink(missing_ok=True)


class Analyses:
    """The SSR analyses of one F_S(t) run, one per time that needs its own.

    During the coarse scan ``WORKERS`` SSR processes run at a time (the two cores): a time and
    the next scan times that need their own SSR, each started as soon as a process is free, so
    neither core waits for the slower of a pair. Each time's search depends on its own state
    only (Bishop start, cold trials), so the results do not depend on the order or on which
    finishes first. A time whose search finished in an interrupted run of the same inputs is
    taken from the resume cache (``RESUME_DIR``)."""

    def __init__(self, scene: dict, mesh_dir: Path, outdir: Path, snaps: Snapshots,
                 grid: list[float], pool: ThreadPoolExecutor):
        from slidechain.core.progress import Progress

        self.scene, self.view = scene, View(scene)
        self.mesh_dir, self.outdir, self.snaps, self.grid, self.pool = mesh_dir, outdir, snaps, grid, pool
        self.numerics = self.view.stability
        self.tags = json.loads((mesh_dir / "tags.json").read_text())
        self.rows: dict[float, dict] = {}          # t -> the SSR row of a computed time
        self.pending: dict[float, Future] = {}     # SSRs in flight
        self.resumed: list[float] = []
        self._fields: dict[float, Path] = {}
        self._states: dict[float, np.ndarray] = {}
        self.bar = Progress(f"F_S(t) {self.view.scene.name}")

    def field_file(self, t: float) -> Path:
        """The SSR field file of time t (pore pressures and unit weights), written once."""
        if t not in self._fields:
            f = self.snaps.at(t)
            d = run_dir(self.outdir, t)
            d.mkdir(parents=True, exist_ok=True)
            self._fields[t] = si.wet_field(self.scene, self.tags, self.mesh_dir / "mesh.msh",
                                           d / "field.txt", f["psi"], f["theta"])
        return self._fields[t]

    def state(self, t: float) -> np.ndarray:
        """Unit weight and effective pore pressure at t (the state compared for reuse)."""
        if t not in self._states:
            data = np.loadtxt(self.field_file(t), skiprows=1)
            self._states[t] = np.concatenate([data[:, 2], data[:, 3]])
        return self._states[t]

    def evaluate(self, t: float) -> float:
        """F_S at t (the schedule's callback)."""
        if t not in self.pending:
            self.field_file(t)   # written here, in the main thread, never by two threads at once
            self.pending[t] = self.pool.submit(self.solve, t)
        if t == 0.0 or any(abs(g - t) < 1e-9 for g in self.grid):
            self.look_ahead(t)
        f, self.rows[t] = self.pending.pop(t).result()
        return f

    def look_ahead(self, t: float) -> None:
        """Start the scan times after t that need their own SSR, up to WORKERS runs in flight."""
        tol = self.numerics.state_tolerance
        for g in self.grid:
            if len(self.pending) >= WORKERS:
                return
            if g <= t + 1e-9 or g in self.rows or g in self.pending:
                continue
            if any(fs_schedule.same_state(self.state(g), self.state(u), tol)
                   for u in [t, *self.rows, *self.pending]):
                continue
            self.pending[g] = self.pool.submit(self.solve, g)

    def drain(self) -> None:
        """Wait for the scan times started after the failure (not reported) and remove them."""
        for t_extra, fut in self.pending.items():
            fut.result()
            shutil.rmtree(run_dir(self.outdir, t_extra), ignore_errors=True)

    def solve(self, t: float) -> tuple[float, dict]:
        d = run_dir(self.outdir, t)
        key = resume_key(self.scene, self.mesh_dir / "mesh.msh", self.field_file(t))
        done = self.outdir / RESUME_DIR / key
        if (done / "summary.json").is_file():   # finished by an interrupted run of these inputs
            shutil.copytree(done, d, dirs_exist_ok=True)
            summary = json.loads((d / "summary.json").read_text())
            self.resumed.append(t)
            print(f"t = {t:.0f} s: {st.format_fs(summary)} (resumed: finished before an interruption)",
                  flush=True)
            return self.result(t, d, summary, summary.get("wall_s_recorded", 0.0))
        # Each time runs its own search, started at its Bishop F (stability.srf_start, default)
        # or at stability.srf_initial. Every SSR trial starts from the unloaded state (cold
        # start): no plastic history passes between trials or times (the former warm start moved
        # one Park value from 1.65 to 1.41). Not from a neighbouring time's F_S: near the limit
        # the trial outcome is not monotone in SRF on wet states (docs/stability.md, "Known
        # limit"), so a start that depends on the analysis order would make F_S(t) depend on it.
        t0 = time.perf_counter()

        def on_line(line: str) -> None:   # each SRF trial on the terminal (slidechain/core/progress.py)
            if line.startswith("ssr: trial "):
                words = line.split()
                self.bar.line(f"t = {t:.0f} s ({t / 60:.0f} min): trial {words[2]} SRF {words[4]} "
                              f"{'converged' if words[5] == 'converged' else 'not converged'}")

        summary = st.analyse(self.scene, self.mesh_dir, d, self.numerics.data, self.field_file(t),
                             log=d / "ssr.log", on_line=on_line)
        wall = time.perf_counter() - t0
        print(f"t = {t:.0f} s: {st.format_fs(summary)}", flush=True)
        self.bar.line(f"t = {t:.0f} s: F_S = {summary.get('factor_of_safety', summary['status'])} "
                      f"(Bishop {summary.get('bishop', {}).get('factor_of_safety', float('nan')):.3f})",
                      force=True)
        if summary["status"] in ("ok", "unstable_below_srfmin", "no_failure_below_srfmax"):
            tmp = self.outdir / RESUME_DIR / (key + ".tmp")   # kept for a resume, renamed when complete
            shutil.rmtree(tmp, ignore_errors=True)
            shutil.copytree(d, tmp)
            (tmp / "summary.json").write_text(json.dumps({**summary, "wall_s_recorded": wall}, indent=2) + "\n")
            shutil.rmtree(done, ignore_errors=True)
            os.replace(tmp, done)
        return self.result(t, d, summary, wall)

    def result(self, t: float, d: Path, summary: dict, wall: float) -> tuple[float, dict]:
        """(F_S, row) of one finished search."""
        row = {"bishop": summary.get("bishop", {}).get("factor_of_safety", float("nan")),
               "wall_s": wall, "criterion": summary["criterion"], "status": summary["status"]}
        # Searches that leave the SRF range report its bound: below srf_min (< 1, failed) or
        # above srf_max (> 1, stable); the status column says which.
        if summary["status"] == "unstable_below_srfmin":
            return float(self.numerics.srf_min), row
        if summary["status"] == "no_failure_below_srfmax":
            return float(self.numerics.srf_max), row
        if summary["status"] != "ok":
            raise RuntimeError(f"SSR at t = {t:.0f} s ended with status {summary['status']}; "
                               f"see {d / 'ssr.log'}")
        return summary["factor_of_safety"], row


def write_table(path: Path, sched, rows: dict[float, dict]) -> None:
    """fs_vs_time.csv: every time of the schedule, computed or reused, with its source."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["t_s", "t_min", "fs_ssr", "fs_bishop", "ssr_status", "computed", "source_t_s",
                    "wall_s"])
        for r in sched.table():
            src = rows[r["source"]]
            w.writerow([r["t"], r["t"] / 60.0, r["fs"], src["bishop"], src["status"],
                        int(r["computed"]), r["source"], src["wall_s"] if r["computed"] else 0.0])


def write_failure(path: Path, scene: View, mesh_dir: Path, outdir: Path, snaps: Snapshots, sched,
                  result: dict) -> None:
    """failure.json: the slip surface and failed mass at the failure time, else the status."""
    if sched.status != "failed":
        path.write_text(json.dumps({"status": sched.status, "message": result["message"],
                                    "time": sched.failure_time}, indent=2) + "\n")
        return
    from slidechain.stability import failure_surface as fsu

    t_f = sched.failure_time
    d = run_dir(outdir, t_f)
    ssr = json.loads((d / "summary.json").read_text())
    f = snaps.at(t_f)
    rec = fsu.analyse_failure(d / "mechanism.vtu", mesh_dir / "mesh.msh",
                              np.asarray(scene.section.surface, float), outdir,
                              psi=f["psi"], theta=f["theta"], S=f["S"], time=t_f,
                              fs=sched.fs[sched.times.index(t_f)],
                              srf_failed=ssr.get("srf_first_failed"),
                              mass_vtu=d / "failed_mass.vtu")
    rec["status"] = "failed"
    rec["rain_onset_s"] = result["rain_onset_s"]
    path.write_text(json.dumps(rec, indent=2) + "\n")


def run(scene: dict, mesh_dir: Path, infil: Path, outdir: Path) -> dict:
    """F_S(t) of the scene over its infiltration series (module docstring); returns the
    schedule's summary (also ``schedule.json``)."""
    ig.check_mesh(mesh_dir)
    outdir.mkdir(parents=True, exist_ok=True)
    snaps = Snapshots(infil)
    clear_outputs(outdir)
    v = View(scene)
    num = v.stability
    rain = [r.start for r in v.rainfall if r.intensity > 0]
    t_end = v.time.end
    t_rain = min(rain) if rain else 0.0
    grid = [float(g) for g in np.linspace(min(t_rain, t_end), t_end, num.scan_times)]
    t_run = time.perf_counter()
    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        an = Analyses(scene, mesh_dir, outdir, snaps, grid, pool)
        sched = fs_schedule.schedule(an.evaluate, 0.0, min(t_rain, t_end), t_end,
                                     num.scan_times, num.time_tolerance,
                                     state=an.state, state_rtol=num.state_tolerance,
                                     scan_times=grid)
        an.drain()
    elapsed = time.perf_counter() - t_run
    an.bar.close()
    write_table(outdir / "fs_vs_time.csv", sched, an.rows)
    rows = an.rows
    result = {
        "status": sched.status,
        "failure_time_s": sched.failure_time,
        "bracket_s": sched.bracket,
        "rain_onset_s": t_rain if rain else None,
        "ssr_runs": int(sum(sched.computed)),
        "reused": int(len(sched.computed) - sum(sched.computed)),
        "resumed": len(an.resumed),
        "criterion": next(iter(rows.values()))["criterion"] if rows else None,
        "wall_s": float(sum(r["wall_s"] for r in rows.values())),
        "elapsed_s": elapsed,
        "parallel_ssr": WORKERS,
        "failure_dir": (None if sched.failure_time is None
                        else str(run_dir(outdir, sched.failure_time).relative_to(outdir))),
    }
    if sched.status == "stable":
        result["message"] = "no failure within the simulated period"
    elif sched.status == "unstable_initially":
        result["message"] = ("the slope is unstable before any rain (F_S < 1 at t = 0): check the "
                             "geometry and the strength parameters")
    (outdir / "schedule.json").write_text(json.dumps(result, indent=2) + "\n")
    shutil.rmtree(outdir / RESUME_DIR, ignore_errors=True)   # complete: nothing left to resume
    write_failure(outdir / "failure.json", v, mesh_dir, outdir, snaps, sched, result)
    return result
