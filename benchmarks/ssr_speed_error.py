"""SSR benchmark: mesh size against F_S error (Griffiths & Lane 1999, Example 1) against wall time.

Not a test (no assertion on time). For each element size h, meshes the Example 1 slope
(tests/data/ssr_references.json), runs one SSR F_S search (freefem/ssr.edp, default numerics:
cap 500 iterations, max|dU|/max|U| < 1e-4, ||R||/||F|| < 1e-2, bisection to 0.005) and records
nodes, P2 dofs, quadrature points, F_S, error against 1.38, trials, iterations and wall time.
Default numerics: cold start, divergence test off, search from srf_initial (0.8, step 0.2;
the tests' path, no Bishop start). The Bishop cross-check is computed once. Writes
benchmarks/results/ssr_speed_error.{csv,json}.

Usage: python benchmarks/ssr_speed_error.py [--predict W] [h ...]   (default h: 2.0 1.0 0.7 0.5 0.36)
``--predict W`` runs the opt-in early-failure mode (-ssr.predict W) and writes
``ssr_speed_error_predict<W>.{csv,json}`` instead.

``python benchmarks/ssr_speed_error.py --park [WT ...]``: the Park scene on its mesh
(results/park/mesh, ``snakemake -j1 results/park/mesh/mesh.msh``), dry and with synthetic
hydrostatic fields from water tables at y = WT (m; default -0.3 -0.2 -0.1 0.0 0.05 0.1 0.13,
below the toe at 0.15 m; van Genuchten theta, chi = S_e) as an F_S(t)-like sequence of 8 F_S,
each through slidechain.stability.ssr.analyse (Bishop start, as fs_time runs it). Writes
``ssr_park_sequence.{csv,json}``.
"""
from __future__ import annotations

import csv
import json
import platform
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from slidechain.stability import bishop as bp  # noqa: E402
from slidechain.stability import ssr as st  # noqa: E402

CASE = "griffiths_lane_ex1"


def park_sequence(tables: list[float]) -> int:
    import numpy as np
    import meshio
    from slidechain.core import scene as sc
    from slidechain.stability import input as si

    scene = sc.load_scene(ROOT / "config" / "scenes" / "park.yaml")
    md = ROOT / "results" / "park" / "mesh"
    tags = json.loads((md / "tags.json").read_text())
    m = meshio.read(md / "mesh.msh", file_format="gmsh")
    mats = si.material_per_vertex(scene, tags, si.vertex_regions(
        m.points, m.get_cells_type("triangle"), m.get_cell_data("gmsh:physical", "triangle")))
    hyd = [mt["hydraulic"] for mt in mats]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for wt in [None] + tables:
            d = Path(tmp) / f"wt{wt}"
            d.mkdir()
            field = None
            if wt is not None:
                psi = wt - m.points[:, 1]
                se = np.array([1.0 if p >= 0 else (1 + (h["alpha"] * -p) ** h["n"]) ** -(1 - 1 / h["n"])
                               for p, h in zip(psi, hyd)])
                theta = np.array([h["theta_r"] + e * (h["theta_s"] - h["theta_r"]) for e, h in zip(se, hyd)])
                field = si.wet_field(scene, tags, md / "mesh.msh", d / "field.txt", psi, theta)
            t0 = time.perf_counter()
            s = st.analyse(scene, md, d / "ssr", scene["stability"], field)
            wall = time.perf_counter() - t0
            curve = s["curve"]
            row = {"water_table_m": "dry" if wt is None else wt, "fs": s["factor_of_safety"],
                   "status": s["status"], "srf_converged": s["srf_last_converged"],
                   "srf_failed": s["srf_first_failed"], "bishop": s["bishop"]["factor_of_safety"],
                   "trials": s["trials"], "iterations": int(sum(r["iterations"] for r in curve)),
                   "stopped_early": int(sum(r["stopped_by"] == 2 for r in curve)),
                   "freefem_cpu_s": s["cpu_s"], "ssr_process_wall_s": s["process_wall_s"],
                   "bishop_wall_s": s["bishop"]["wall_s"], "total_wall_s": wall}
            rows.append(row)
            print(f"water table {row['water_table_m']}: {st.format_fs(s)}; {row['trials']} trials, "
                  f"{row['iterations']} iterations, SSR {row['ssr_process_wall_s']:.1f} s wall, "
                  f"total {wall:.1f} s", flush=True)
    out = ROOT / "benchmarks" / "results"
    with (out / "ssr_park_sequence.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    total = sum(r["total_wall_s"] for r in rows)
    (out / "ssr_park_sequence.json").write_text(json.dumps(
        {"scene": "config/scenes/park.yaml (Park)", "mesh_vertices": s["mesh"]["vertices"], "criterion": s["criterion"],
         "search": s["search"], "rows": rows, "total_wall_s": total,
         "machine": {"platform": platform.platform(),
                     "note": "2 cores shared with other jobs; wall times are upper bounds"}}, indent=2) + "\n")
    print(f"sequence of {len(rows)} F_S: {total:.1f} s wall (SSR + Bishop)")
    return 0


def main(argv: list[str]) -> int:
    if argv[:1] == ["--park"]:
        return park_sequence([float(a) for a in argv[1:]] or [-0.3, -0.2, -0.1, 0.0, 0.05, 0.1, 0.13])
    predict = 0
    if argv[:1] == ["--predict"]:
        predict, argv = int(argv[1]), argv[2:]
    sizes = [float(a) for a in argv] or [2.0, 1.0, 0.7, 0.5, 0.36]
    stem = "ssr_speed_error" + (f"_predict{predict}" if predict else "")
    ref = json.loads((ROOT / "tests" / "data" / "ssr_references.json").read_text())[CASE]
    out = ROOT / "benchmarks" / "results"
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    circle = bp.search(bp.section_from_scene(ref["scene"]))
    bishop = {"factor_of_safety": circle.fs, "error": circle.fs - ref["fs_reference"],
              "wall_s": time.perf_counter() - t0}
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for h in sizes:
            d = Path(tmp) / f"h{h}"
            st.build_section_mesh(ref["scene"], d / "mesh", h)
            s = st.analyse(ref["scene"], d / "mesh", d / "ssr", {"predict_window": predict}, bishop=False)
            curve = s["curve"]
            row = {"h_m": h, "vertices": s["mesh"]["vertices"], "triangles": s["mesh"]["triangles"],
                   "p2_dofs": s["mesh"]["displacement_dofs"], "quadrature_points": s["mesh"]["quadrature_points"],
                   "fs": s["factor_of_safety"], "srf_converged": s["srf_last_converged"],
                   "srf_failed": s["srf_first_failed"], "error": s["factor_of_safety"] - ref["fs_reference"],
                   "trials": s["trials"], "iterations": int(sum(r["iterations"] for r in curve)),
                   "freefem_cpu_s": s["cpu_s"], "process_wall_s": s["process_wall_s"],
                   "cpu_s_per_iteration": s["cpu_s"] / max(sum(r["iterations"] for r in curve), 1)}
            rows.append(row)
            print(f"h = {h:5.2f} m: {row['vertices']:5d} vertices, F_S = {row['fs']:.4f} "
                  f"(error {row['error']:+.4f}), {row['trials']} trials, {row['iterations']} iterations, "
                  f"{row['freefem_cpu_s']:.1f} s CPU, {row['process_wall_s']:.1f} s wall", flush=True)
    with (out / f"{stem}.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    meta = {"case": CASE, "reference": ref["fs_reference"], "source": ref["source"],
            "criterion": s["criterion"], "bishop": bishop, "rows": rows,
            "machine": {"platform": platform.platform(), "processor": platform.processor(),
                        "note": "2 cores shared with other jobs; wall times are upper bounds"}}
    (out / f"{stem}.json").write_text(json.dumps(meta, indent=2) + "\n")
    print(f"Bishop: F = {circle.fs:.4f} (error {bishop['error']:+.4f}), {bishop['wall_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
