"""Speed against error of freefem/richards.edp on its two references and the Park scene (not a test).

Tracy (2006) 2D Gardner problem (no-flux sides, t = 1e5 s) and the Celia et al. (1990) column
(1 day), each over mesh size x time-step control, and the Park scene's infiltration
(config/scenes/park.yaml, or config/config.yaml where that is still Park), each with both linear
systems of richards.edp: ``varf`` (FreeFEM varf assembly per material and a new UMFPACK
factorisation per Picard iteration: the solver before issue 11) and ``cholmod`` (the compiled
assembly and one symbolic Cholesky factorisation per run, freefem/plugins/RichardsP1.cpp).
Park runs ``--repeat`` times per solver (median wall time). Writes
benchmarks/results/richards_speed_error.csv and .json, and a PNG plot (error against wall time).

    .venv/bin/python benchmarks/richards_speed_error.py [--quick] [--repeat 3] [--park-only] [--plot-only]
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
from slidechain.infiltration.input import write_freefem_input  # noqa: E402
from slidechain.infiltration.richards import read_nodal_csv, read_summary, run_richards  # noqa: E402

CELIA_MAT = {"model": "van_genuchten", "K_s": 9.22e-5, "theta_s": 0.368, "theta_r": 0.102,
             "alpha": 3.35, "n": 2.0, "l": 0.5}
CELIA_REF = [(0.0, -0.75), (0.1, -0.769), (0.2, -0.803), (0.3, -0.867), (0.4, -1.005),
             (0.5, -1.43), (0.55, -2.5), (0.6, -10.0), (0.8, -10.0)]


def _bnds(bottom: dict, top: dict) -> list[dict]:
    return [{"name": "bottom", "condition": bottom}, {"name": "top", "condition": top},
            {"name": "left_0", "condition": {"type": "no_flow"}}, {"name": "right_0", "condition": {"type": "no_flow"}}]


LINEAR = "cholmod"   # set per case by main()


def _run(d: Path, scene: dict, tags: dict) -> tuple[dict, Path, float]:
    write_freefem_input(scene, tags, d / "input.txt")
    t0 = time.time()
    proc = run_richards(d / "mesh.msh", d / "input.txt", d / "out", csv_fields=True, verbose=0,
                        extra_args=("-rich.linear", LINEAR))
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
            "cpu_s": s["cpu_time_s"], "wall_s": wall, "linear": LINEAR}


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
            "cpu_s": s["cpu_time_s"], "wall_s": wall, "linear": LINEAR}


def park_scene_file() -> Path:
    for p in (ROOT / "config" / "scenes" / "park.yaml", ROOT / "config" / "config.yaml"):
        if p.exists() and "name: park" in p.read_text():
            return p
    raise FileNotFoundError("no Park scene file (config/scenes/park.yaml)")


def park_case(d: Path) -> dict:
    """The Park scene's infiltration as the workflow runs it (its mesh, its snapshot times)."""
    import copy

    from slidechain.mesh import slope as mesh_stage
    from slidechain.core import scene as sc
    from slidechain.infiltration.solve import snapshot_times

    if not (d / "mesh" / "mesh.msh").exists():
        scene = sc.load_scene(park_scene_file())
        mesh_stage.build(scene, d / "mesh")
        (d / "scene.json").write_text(json.dumps(scene))
    scene = json.loads((d / "scene.json").read_text())
    tags = json.loads((d / "mesh" / "tags.json").read_text())
    s2 = copy.deepcopy(scene)
    s2["time"]["output_times"] = snapshot_times(scene)
    write_freefem_input(s2, tags, d / "input.txt")
    t0 = time.time()
    proc = run_richards(d / "mesh" / "mesh.msh", d / "input.txt", d / "out", verbose=0,
                        extra_args=("-rich.linear", LINEAR))
    wall = time.time() - t0
    if proc.returncode != 0:
        raise RuntimeError(proc.stdout[-2000:])
    s = read_summary(d / "out")
    return {"problem": "park_scene", "h_m": scene["mesh"]["size"], "nodes": s["nodes"],
            "dt_max_s": scene["infiltration"]["dt_max"], "iter_low": scene["infiltration"]["iter_low"],
            "error": s["mass_error_max"], "error_kind": "max_cum_rel_mass_error", "steps": s["steps"],
            "iterations": s["iterations"], "rejected": s["rejected_steps"], "mass_error": s["mass_error_max"],
            "cpu_s": s["cpu_time_s"], "wall_s": wall, "linear": LINEAR,
            "storage_final": s["storage_final"], "infiltration": s["infiltration"], "rain": s["rain"]}


def plot(rows: list[dict], path: Path) -> None:
    """Error against wall time of the Tracy and Celia cases, both linear systems."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, prob in zip(axes, ("tracy2006", "celia1990")):
        for r in rows:
            if r["problem"] != prob:
                continue
            ax.loglog(r["wall_s"], r["error"], "o" if r["linear"] == "cholmod" else "x",
                      color="C0" if r["linear"] == "cholmod" else "C3")
            if r["linear"] == "cholmod":
                ax.annotate(f"h={r['h_m']:.3g} dt<={r['dt_max_s']:.0f} il={r['iter_low']}", (r["wall_s"], r["error"]),
                            fontsize=7, xytext=(4, 4), textcoords="offset points")
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("rel. L2 error of psi" if prob == "tracy2006" else "max rel. head error")
        ax.set_title(f"{prob} (o compiled + CHOLMOD, x varf + UMFPACK)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="fewer cases")
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results"))
    ap.add_argument("--repeat", type=int, default=3, help="Park runs per linear solver (median)")
    ap.add_argument("--park-only", action="store_true",
                    help="only the Park scene, compiled system only (writes richards_park_speed.json)")
    ap.add_argument("--plot-only", action="store_true",
                    help="redraw richards_speed_error.png from the stored richards_speed_error.json")
    args = ap.parse_args()
    global LINEAR
    if args.plot_only:
        rows = json.loads((Path(args.out) / "richards_speed_error.json").read_text())["cases"]
        plot(rows, Path(args.out) / "richards_speed_error.png")
        return
    if args.park_only:
        import os

        with tempfile.TemporaryDirectory() as tmp:
            LINEAR = "cholmod"
            runs = []
            for rep in range(args.repeat):
                r = park_case(Path(tmp))
                r["repeat"], r["load_average_1min"] = rep, os.getloadavg()[0]
                runs.append(r)
                print(json.dumps(r), flush=True)
        med = float(np.median([r["wall_s"] for r in runs]))
        Path(args.out).mkdir(parents=True, exist_ok=True)
        (Path(args.out) / "richards_park_speed.json").write_text(json.dumps(
            {"cases": runs, "park_median_wall_s": med}, indent=1))
        print("Park median wall (s):", med)
        return
    outdir = Path(args.out)
    outdir.mkdir(parents=True, exist_ok=True)
    tracy = [(10, 250.0, 7), (20, 250.0, 7), (40, 250.0, 7), (20, 1000.0, 7), (40, 1000.0, 7), (40, 250.0, 5)]
    celia = [(0.01, 900.0, 7), (0.005, 900.0, 7), (0.0025, 900.0, 7), (0.005, 120.0, 5), (0.01, 60.0, 5)]
    if args.quick:
        tracy, celia = tracy[:2], celia[:2]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for LINEAR in ("varf", "cholmod"):
            for k, (n, dtm, il) in enumerate(tracy):
                d = Path(tmp) / f"t{k}{LINEAR}"
                d.mkdir()
                rows.append(tracy_case(d, n, dtm, il))
                print(json.dumps(rows[-1]), flush=True)
            for k, (dz, dtm, il) in enumerate(celia):
                d = Path(tmp) / f"c{k}{LINEAR}"
                d.mkdir()
                rows.append(celia_case(d, dz, dtm, il))
                print(json.dumps(rows[-1]), flush=True)
        park = Path(tmp) / "park"
        park.mkdir()
        for rep in range(args.repeat):
            for LINEAR in ("varf", "cholmod"):
                rows.append(park_case(park))
                rows[-1]["repeat"] = rep
                print(json.dumps(rows[-1]), flush=True)
    fields = sorted({k for r in rows for k in r}, key=lambda k: (k not in rows[0], k))
    with open(outdir / "richards_speed_error.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    tr = {r["h_m"]: r["error"] for r in rows if r["problem"] == "tracy2006" and r["dt_max_s"] == 250.0
          and r["iter_low"] == 7 and r["linear"] == "cholmod"}
    hs = sorted(tr, reverse=True)
    orders = [float(np.log(tr[a] / tr[b]) / np.log(a / b)) for a, b in zip(hs, hs[1:])]
    park_med = {lin: float(np.median([r["wall_s"] for r in rows if r["problem"] == "park_scene" and r["linear"] == lin]))
                for lin in ("varf", "cholmod")}
    same = {}
    for r in rows:
        if r["linear"] == "cholmod" and r["problem"] != "park_scene":
            ref = next(q for q in rows if q["linear"] == "varf" and all(q[k] == r[k] for k in ("problem", "h_m", "dt_max_s", "iter_low")))
            same[f"{r['problem']} h={r['h_m']:.4g} dt<={r['dt_max_s']:g} il={r['iter_low']}"] = {
                "error_varf": ref["error"], "error_cholmod": r["error"], "wall_varf": ref["wall_s"], "wall_cholmod": r["wall_s"]}
    import os

    (outdir / "richards_speed_error.json").write_text(json.dumps(
        {"cases": rows, "tracy_observed_order": orders, "park_median_wall_s": park_med,
         "park_speedup": park_med["varf"] / park_med["cholmod"], "varf_vs_cholmod": same,
         "load_average_at_end": os.getloadavg()}, indent=1))
    print("Park median wall (s):", park_med)
    plot(rows, outdir / "richards_speed_error.png")
    print("Tracy observed order:", orders)


if __name__ == "__main__":
    main()
