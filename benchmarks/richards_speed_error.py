"""Speed against error of freefem/richards.edp on its two references (not a test).

Tracy (2006) 2D Gardner problem (no-flux sides, t = 1e5 s) and the Celia et al. (1990) column
(1 day), each over mesh size x time-step control. Writes
benchmarks/results/richards_speed_error.csv and .json, and a PNG plot (error against wall time).

    .venv/bin/python benchmarks/richards_speed_error.py [--quick]
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))

from richards_helpers import TRACY, layered_rectangle, p1_l2_error, tracy_psi, tracy_top_profile  # noqa: E402
from scripts.infiltration_input import write_freefem_input  # noqa: E402
from scripts.infiltration_post import read_nodal_csv, read_summary, run_richards  # noqa: E402

CELIA_MAT = {"model": "van_genuchten", "K_s": 9.22e-5, "theta_s": 0.368, "theta_r": 0.102,
             "alpha": 3.35, "n": 2.0, "l": 0.5}
CELIA_REF = [(0.0, -0.75), (0.1, -0.769), (0.2, -0.803), (0.3, -0.867), (0.4, -1.005),
             (0.5, -1.43), (0.55, -2.5), (0.6, -10.0), (0.8, -10.0)]


def _bnds(bottom: dict, top: dict) -> list[dict]:
    return [{"name": "bottom", "condition": bottom}, {"name": "top", "condition": top},
            {"name": "left_0", "condition": {"type": "no_flow"}}, {"name": "right_0", "condition": {"type": "no_flow"}}]


def _run(d: Path, scene: dict, tags: dict) -> tuple[dict, Path, float]:
    write_freefem_input(scene, tags, d / "input.txt")
    t0 = time.time()
    proc = run_richards(d / "mesh.msh", d / "input.txt", d / "out", csv_fields=True, verbose=0)
    wall = time.time() - t0
    if proc.returncode != 0:
        raise RuntimeError(proc.stdout[-2000:])
    return read_summary(d / "out"), d / "out", wall


def tracy_case(d: Path, ncell: int, dt_max: float, iter_low: int) -> dict:
    import meshio

    p = TRACY
    tags = layered_rectangle(d / "mesh.msh", p["a"], [0.0, p["L"]], p["L"] / ncell)
    hr, t_end = p["h_r"], 1.0e5
    scene = {"materials": {"g": {"hydraulic": {"model": "gardner", "K_s": p["K_s"], "theta_s": p["theta_s"],
                                               "theta_r": p["theta_r"], "alpha": p["alpha"]}}},
             "section": {"layers": [{"name": "layer_0", "material": "g", "bottom": 0.0}]},
             "boundaries": _bnds({"type": "pressure_head", "value": hr},
                                 {"type": "pressure_head", "value": hr, "profile": {"axis": "x", "points": tracy_top_profile(p)}}),
             "rainfall": [], "initial": {"type": "pressure_head", "value": hr},
             "time": {"end": t_end, "output_times": [t_end]}, "sensors": {},
             "infiltration": {"dt_initial": 10.0, "dt_max": dt_max, "tol_head": 1e-7, "tol_theta": 1e-10,
                              "iter_low": iter_low, "iter_high": 2 * iter_low}}
    s, out, wall = _run(d, scene, tags)
    f = read_nodal_csv(out, t_end)
    m = meshio.read(out / f"fields_{round(t_end)}.vtu")
    tri = np.vstack([c.data for c in m.cells if c.type == "triangle"])
    err, norm = p1_l2_error(np.c_[f["x"], f["y"]], tri, f["psi"], lambda x, z: tracy_psi(x, z, t_end))
    return {"problem": "tracy2006", "h_m": p["L"] / ncell, "nodes": s["nodes"], "dt_max_s": dt_max,
            "iter_low": iter_low, "error": err / norm, "error_kind": "rel_L2_psi", "steps": s["steps"],
            "iterations": s["iterations"], "rejected": s["rejected_steps"], "mass_error": s["mass_error_max"],
            "cpu_s": s["cpu_time_s"], "wall_s": wall}


def celia_case(d: Path, dz: float, dt_max: float, iter_low: int) -> dict:
    tags = layered_rectangle(d / "mesh.msh", 0.01, [0.0, 1.0], dz, nx=1)
    day = 86400.0
    scene = {"materials": {"c": {"hydraulic": CELIA_MAT}},
             "section": {"layers": [{"name": "layer_0", "material": "c", "bottom": 0.0}]},
             "boundaries": _bnds({"type": "pressure_head", "value": -10.0}, {"type": "pressure_head", "value": -0.75}),
             "rainfall": [], "initial": {"type": "pressure_head", "value": -10.0},
             "time": {"end": day, "output_times": [day]}, "sensors": {},
             "infiltration": {"dt_initial": 1.0, "dt_max": dt_max, "tol_head": 1e-5, "tol_theta": 1e-8,
                              "iter_low": iter_low, "iter_high": 2 * iter_low}}
    s, out, wall = _run(d, scene, tags)
    f = read_nodal_csv(out, day)
    sel = f["x"] < 1e-9
    o = np.argsort(f["y"][sel])
    y, psi = f["y"][sel][o], f["psi"][sel][o]
    rel = [abs(np.interp(1 - z, y, psi) - h) / abs(h) for z, h in CELIA_REF]
    return {"problem": "celia1990", "h_m": dz, "nodes": s["nodes"], "dt_max_s": dt_max, "iter_low": iter_low,
            "error": float(max(rel)), "error_kind": "max_rel_head_at_tabulated_depths", "steps": s["steps"],
            "iterations": s["iterations"], "rejected": s["rejected_steps"], "mass_error": s["mass_error_max"],
            "cpu_s": s["cpu_time_s"], "wall_s": wall}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="fewer cases")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results"))
    args = ap.parse_args()
    outdir = Path(args.out)
    outdir.mkdir(parents=True, exist_ok=True)
    tracy = [(10, 250.0, 7), (20, 250.0, 7), (40, 250.0, 7), (20, 1000.0, 7), (40, 1000.0, 7), (40, 250.0, 5)]
    celia = [(0.01, 900.0, 7), (0.005, 900.0, 7), (0.0025, 900.0, 7), (0.005, 120.0, 5), (0.01, 60.0, 5)]
    if args.quick:
        tracy, celia = tracy[:2], celia[:2]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, (n, dtm, il) in enumerate(tracy):
            d = Path(tmp) / f"t{k}"
            d.mkdir()
            rows.append(tracy_case(d, n, dtm, il))
            print(json.dumps(rows[-1]), flush=True)
        for k, (dz, dtm, il) in enumerate(celia):
            d = Path(tmp) / f"c{k}"
            d.mkdir()
            rows.append(celia_case(d, dz, dtm, il))
            print(json.dumps(rows[-1]), flush=True)
    with open(outdir / "richards_speed_error.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    tr = {r["h_m"]: r["error"] for r in rows if r["problem"] == "tracy2006" and r["dt_max_s"] == 250.0 and r["iter_low"] == 7}
    hs = sorted(tr, reverse=True)
    orders = [float(np.log(tr[a] / tr[b]) / np.log(a / b)) for a, b in zip(hs, hs[1:])]
    (outdir / "richards_speed_error.json").write_text(json.dumps({"cases": rows, "tracy_observed_order": orders}, indent=1))
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(1, 2, figsize=(10, 4))
        for ax, prob in zip(axes, ("tracy2006", "celia1990")):
            for r in rows:
                if r["problem"] != prob:
                    continue
                ax.loglog(r["wall_s"], r["error"], "o")
                ax.annotate(f"h={r['h_m']:.3g} dt<={r['dt_max_s']:.0f} il={r['iter_low']}", (r["wall_s"], r["error"]), fontsize=7)
            ax.set_xlabel("wall time (s)")
            ax.set_ylabel(rows[0]["error_kind"] if prob == "tracy2006" else "max rel. head error")
            ax.set_title(prob)
        fig.tight_layout()
        fig.savefig(outdir / "richards_speed_error.png", dpi=120)
    except ImportError:
        pass
    print("Tracy observed order:", orders)


if __name__ == "__main__":
    main()
