"""Speed against error of the slidechain SPH solver (sph/), and PySPH as a peer.

Runs the Martin & Moyce dam break (column a x 2a, a = 1 m, in a 4 m x 4 m tank; the geometry of
PySPH's ``dam_break_2d``) at several particle spacings with ``build/sph/slidechain-sph`` and
reports particles, steps, wall time, particle-steps per second, front RMS error (T <= 3) and
residual-height RMS error against Martin & Moyce (../shared/REFERENCES.md), and the scaling
of the cost per step with the particle count (log-log slope; 1 = linear).

With ``--viscous`` it also measures the viscous time-step trade-off: a Bingham (eq. 17)
Poiseuille case at increasing viscosity ratio M, explicit against split implicit viscous step
(a fixed number of steps each; the projected wall time to t = 8 s is steps/s extrapolated).

PySPH (optional): when ``benchmarks/.venv-pysph/bin/pysph`` exists, ``pysph run dam_break_2d``
is run at the same spacing and end time (``--pysph-dx``, default 0.03) and the wall-time ratio
and both front errors are reported. Create that venv with::

    python3 -m venv benchmarks/.venv-pysph
    benchmarks/.venv-pysph/bin/pip install 'numpy<2' 'cython<3.1' mako cyarray compyle
    benchmarks/.venv-pysph/bin/pip install --no-build-isolation pysph==1.0b2

Outputs: ``benchmarks/results/sph_dam_break.json`` and ``.csv`` (and ``sph_viscous_split.csv``).
Working files go to ``build/sph-bench/``. Not a test: nothing here asserts a wall time.

Usage: ``python benchmarks/sph_dam_break.py [--dx 0.04 0.03 0.02 0.015] [--threads 2]
[--repeats 3] [--viscous] [--pysph] [--pysph-dx 0.03]``

Timings on shared cores are noisy: each spacing runs ``--repeats`` times (median wall time
reported, every repeat listed); the PySPH ratio uses that median.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import platform
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
BINARY = ROOT / "build" / "sph" / "slidechain-sph"
WORK = ROOT / "build" / "sph-bench"
RESULTS = ROOT / "benchmarks" / "results"
PYSPH_VENV = ROOT / "benchmarks" / ".venv-pysph"
G = 9.81
A = 1.0
T_FRONT = [0.832, 1.219, 1.997, 2.547, 3.345, 4.034, 4.418, 5.091, 5.685]
Z_FRONT = [1.217, 1.474, 2.292, 2.995, 4.134, 4.944, 5.881, 6.980, 7.945]
TAU_H = [0.56, 0.93, 1.28, 1.66, 2.00, 2.45, 3.06, 4.20]
H_H = [0.94, 0.83, 0.72, 0.61, 0.50, 0.39, 0.28, 0.17]
T_END = 3.0 / math.sqrt(2 * G / A) * 1.02  # T = 3


def front_errors(t: np.ndarray, front: np.ndarray, height: np.ndarray | None, t_max_T: float = 3.0) -> dict:
    """Relative RMS errors against Martin & Moyce; front shifted so that it starts at x = a."""
    z = (front - front[0] + A) / A
    pts = [(T, Z) for T, Z in zip(T_FRONT, Z_FRONT) if T <= t_max_T and T / math.sqrt(2 * G / A) <= t[-1] + 1e-9]
    ez = [(np.interp(T / math.sqrt(2 * G / A), t, z) - Z) / Z for T, Z in pts]
    out = {"front_rms": float(np.sqrt(np.mean(np.square(ez)))), "front_points": len(pts),
           "front_sim": [float(np.interp(T / math.sqrt(2 * G / A), t, z)) for T, _ in pts]}
    if height is not None:
        hp = [(tau, h) for tau, h in zip(TAU_H, H_H) if tau / math.sqrt(G / A) <= t[-1] + 1e-9]
        eh = [(np.interp(tau / math.sqrt(G / A), t, height) / (2 * A) - h) / h for tau, h in hp]
        out.update(height_rms=float(np.sqrt(np.mean(np.square(eh)))), height_points=len(hp))
    return out


def write_dam_break(d: Path, dx: float, t_end: float) -> Path:
    d.mkdir(parents=True, exist_ok=True)
    nx, ny = round(A / dx), round(2 * A / dx)
    with open(d / "particles.csv", "w") as f:
        f.write("x,y\n")
        for j in range(ny):
            for i in range(nx):
                f.write(f"{(i + 0.5) * dx!r},{(j + 0.5) * dx!r}\n")
    case = {"dx": dx, "end_time": t_end, "rheology": "newtonian", "rheology_coeffs": {"mu": 1e-3},
            "viscous_solver": "explicit",  # water: the viscous limit is far above the acoustic one
            "artificial_viscosity": 0.1,  # Monaghan alpha, as PySPH's dam_break_2d
            "walls": {"boundary": "free_slip", "polylines": [[[0, 4], [0, 0], [4, 0], [4, 4]]]},
            "output": {"frame_interval": 0.0, "series_interval": 0.002}, "particles": "particles.csv"}
    (d / "case.json").write_text(json.dumps(case, indent=1))
    return d / "case.json"


def run_case(case: Path, out: Path, threads: int) -> tuple[dict, dict]:
    if out.exists():
        shutil.rmtree(out)
    env = {**os.environ, "OMP_NUM_THREADS": str(threads)}
    subprocess.run([str(BINARY), "run", str(case), "--out", str(out), "--quiet"], check=True, env=env)
    metrics = json.loads((out / "metrics.json").read_text())
    data = np.genfromtxt(out / "series.csv", delimiter=",", names=True)
    return metrics, {k: data[k] for k in data.dtype.names}


def sph_resolutions(dxs: list[float], threads: int, repeats: int = 1) -> list[dict]:
    """Each spacing ``repeats`` times (the run is deterministic: only the timing varies); the
    row reports the run with the median wall time and lists every repeat's particle-steps/s."""
    rows = []
    for dx in dxs:
        case = write_dam_break(WORK / f"dam_{dx:g}", dx, T_END)
        runs = [run_case(case, WORK / f"dam_{dx:g}" / "out", threads) for _ in range(repeats)]
        order = sorted(range(len(runs)), key=lambda k: runs[k][0]["wall_time_s"])
        m, s = runs[order[len(order) // 2]]
        e = front_errors(s["t"], s["front"], s["max_height"])
        pss = [r[0]["particle_steps_per_s"] for r in runs]
        row = {"code": "slidechain-sph", "dx": dx, "particles": m["particles"], "wall_particles": m["wall_particles"],
               "steps": m["steps"], "wall_time_s": m["wall_time_s"], "particle_steps_per_s": m["particle_steps_per_s"],
               "threads": threads, "t_end": m["t_end"], "repeats": repeats,
               "particle_steps_per_s_all": pss, "wall_time_s_all": [r[0]["wall_time_s"] for r in runs], **e}
        print(f"sph dx={dx:g}: N={row['particles']} steps={row['steps']} wall={row['wall_time_s']:.2f}s (median of "
              f"{repeats}) {row['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s "
              f"[{' '.join(f'{p / 1e6:.2f}' for p in pss)}] front RMS {100 * e['front_rms']:.1f}% "
              f"height RMS {100 * e['height_rms']:.1f}%", flush=True)
        rows.append(row)
    return rows


def scaling_slope(rows: list[dict]) -> float:
    """Slope of log(wall time per step) against log(particles): 1 for linear cost."""
    n = np.log([r["particles"] for r in rows])
    c = np.log([r["wall_time_s"] / r["steps"] for r in rows])
    return float(np.polyfit(n, c, 1)[0])


PYSPH_POST = r"""
import json, sys, glob, numpy as np
from pysph.solver.utils import load, get_files
out = []
for f in get_files(sys.argv[1]):
    d = load(f)
    fl = d['arrays']['fluid']
    out.append((float(d['solver_data']['t']), float(fl.x.max()), float(fl.y.max()), int(fl.get_number_of_particles())))
print(json.dumps(out))
"""


def run_pysph(dx: float, t_end: float, threads: int) -> dict | None:
    exe = PYSPH_VENV / "bin" / "pysph"
    if not exe.exists():
        print("PySPH venv not found (benchmarks/.venv-pysph): skipping the peer comparison")
        return None
    out = WORK / f"pysph_{dx:g}"
    if out.exists():
        shutil.rmtree(out)
    env = {**os.environ, "OMP_NUM_THREADS": str(threads)}
    t0 = time.perf_counter()
    r = subprocess.run([str(exe), "run", "dam_break_2d", "--openmp", "--tf", f"{t_end}", "--dx", f"{dx}",
                        "-d", str(out), "--pfreq", "40"],
                       env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    info_path = out / "dam_break_2d.info"
    info = json.loads(info_path.read_text()) if info_path.exists() else {}
    # PySPH 1.0b2's dam_break_2d post-processing imports matplotlib after the run; a failure
    # there does not invalidate a completed run
    if not info.get("completed"):
        print("PySPH run failed:", r.stderr[-2000:])
        return None
    run_only = info.get("cpu_time")
    setup = None
    log = out / "dam_break_2d.log"
    if log.exists():
        for line in log.read_text().splitlines():
            if "Setup took:" in line:
                setup = float(line.split("Setup took:")[1].split()[0])
    post = subprocess.run([str(PYSPH_VENV / "bin" / "python"), "-c", PYSPH_POST, str(out)], capture_output=True,
                          text=True, env=env)
    if post.returncode != 0:
        print("PySPH post-processing failed:", post.stderr[-2000:])
        return {"code": "pysph", "dx": dx, "wall_time_s": wall, "run_time_s": run_only}
    series = np.array(json.loads(post.stdout))
    t, xmax = series[:, 0], series[:, 1] + 0.5 * dx
    e = front_errors(t, xmax, None)
    steps = None
    files = sorted(out.glob("dam_break_2d_*.npz"))
    if files:
        steps = int(files[-1].stem.split("_")[-1])
    print(f"pysph dx={dx:g}: fluid N={int(series[0, 3])} steps~{steps} wall={wall:.1f}s (run only {run_only:.1f}s, "
          f"setup {setup}s) front RMS {100 * e['front_rms']:.1f}%")
    return {"code": "pysph", "dx": dx, "particles": int(series[0, 3]), "steps": steps, "wall_time_s": wall,
            "run_time_s": run_only, "setup_time_s": setup, "wall_includes": "setup, JIT compile (cached after the first "
            "run), output every 40 steps", **e}


def write_poiseuille(d: Path, M: float, solver: str, max_steps: int) -> Path:
    d.mkdir(parents=True, exist_ok=True)
    dx, W, L = 0.025, 1.0, 0.5
    with open(d / "particles.csv", "w") as f:
        f.write("x,y\n")
        for j in range(round(W / dx)):
            for i in range(round(L / dx)):
                f.write(f"{(i + 0.5) * dx!r},{(j + 0.5) * dx!r}\n")
    case = {"dx": dx, "end_time": 8.0, "max_steps": max_steps, "gravity": [0.08, 0.0], "sound_speed": 1.0,
            "init_hydrostatic": False, "rheology": "bingham_biviscous",
            "rheology_coeffs": {"mu_B": 100.0, "tau_y": 12.0, "M": M, "mu_max": 1e9},
            "viscous_solver": solver, "periodic_x": [0.0, L],
            "walls": {"boundary": "no_slip", "polylines": [[[-1, 0], [L + 1, 0]], [[L + 1, W], [-1, W]]]},
            "output": {"series_interval": 0.0}, "particles": "particles.csv"}
    (d / "case.json").write_text(json.dumps(case, indent=1))
    return d / "case.json"


def viscous_tradeoff(threads: int) -> list[dict]:
    rows = []
    for M in (1e2, 1e3, 1e4):
        for solver in ("explicit", "implicit"):
            d = WORK / f"visc_{solver}_{M:g}"
            m, s = run_case(write_poiseuille(d, M, solver, 400), d / "out", threads)
            dt = float(np.median(s["dt"][1:]))
            per_step = m["wall_time_s"] / m["steps"]
            row = {"M": M, "viscous_solver": solver, "steps": m["steps"], "dt_s": dt, "wall_per_step_s": per_step,
                   "cg_iterations_per_step": m["cg_iterations"] / m["steps"],
                   "projected_steps_to_8s": 8.0 / dt, "projected_wall_to_8s_s": 8.0 / dt * per_step}
            print(f"viscous M={M:g} {solver}: dt={dt:.3e}s wall/step={1e3 * per_step:.2f}ms "
                  f"CG it/step={row['cg_iterations_per_step']:.1f} projected wall to 8 s: "
                  f"{row['projected_wall_to_8s_s']:.1f}s", flush=True)
            rows.append(row)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, nargs="+", default=[0.04, 0.03, 0.02, 0.015])
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--repeats", type=int, default=3, help="runs per spacing; the median wall time is reported")
    ap.add_argument("--viscous", action="store_true", help="also measure the viscous time-step trade-off")
    ap.add_argument("--pysph", action="store_true", help="also run PySPH's dam_break_2d (slow, minutes)")
    ap.add_argument("--pysph-dx", type=float, default=0.03)
    ap.add_argument("--output-name", default="sph_dam_break", help="stem of the result files")
    args = ap.parse_args()
    if not BINARY.exists():
        raise SystemExit(f"{BINARY} missing: build with cmake -S sph -B build/sph -G Ninja && cmake --build build/sph")
    WORK.mkdir(parents=True, exist_ok=True)
    RESULTS.mkdir(parents=True, exist_ok=True)
    load_start = os.getloadavg()
    rows = sph_resolutions(sorted(args.dx, reverse=True), args.threads, args.repeats)
    result = {"machine": platform.node(), "cpus": os.cpu_count(), "threads": args.threads,
              "omp_wait_policy": os.environ.get("OMP_WAIT_POLICY", "PASSIVE (slidechain-sph default)"),
              "load_average_at_start": load_start,
              "t_end_s": T_END, "front_reference": "Martin & Moyce 1952, T <= 3",
              "sph": rows, "scaling_slope_cost_per_step_vs_particles": scaling_slope(rows) if len(rows) > 1 else None}
    if args.pysph:
        peer = run_pysph(args.pysph_dx, T_END, args.threads)
        if peer is not None:
            same = [r for r in rows if abs(r["dx"] - args.pysph_dx) < 1e-12]
            if not same:
                same = sph_resolutions([args.pysph_dx], args.threads, args.repeats)
                rows.extend(same)
            result["pysph"] = peer
            result["wall_time_ratio_pysph_over_sph"] = peer["wall_time_s"] / same[0]["wall_time_s"]
            if peer.get("run_time_s"):
                result["run_time_ratio_pysph_over_sph"] = peer["run_time_s"] / same[0]["wall_time_s"]
            print(f"wall-time ratio PySPH / slidechain-sph at dx={args.pysph_dx:g}: "
                  f"{result['wall_time_ratio_pysph_over_sph']:.1f} (PySPH run only: "
                  f"{result.get('run_time_ratio_pysph_over_sph', float('nan')):.1f})")
    if args.viscous:
        result["viscous_tradeoff"] = viscous_tradeoff(args.threads)
        with open(RESULTS / "sph_viscous_split.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(result["viscous_tradeoff"][0]))
            w.writeheader()
            w.writerows(result["viscous_tradeoff"])
    result["load_average_at_end"] = os.getloadavg()
    (RESULTS / f"{args.output_name}.json").write_text(json.dumps(result, indent=1))
    keys = ["code", "dx", "particles", "wall_particles", "steps", "wall_time_s", "particle_steps_per_s", "threads",
            "front_rms", "height_rms"]
    with open(RESULTS / f"{args.output_name}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    print(f"scaling slope (cost per step vs particles): {result['scaling_slope_cost_per_step_vs_particles']}")
    print(f"wrote {RESULTS / (args.output_name + '.json')}")


if __name__ == "__main__":
    main()
