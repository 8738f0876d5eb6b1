"""SSR benchmark: mesh size against F_S error (Griffiths & Lane 1999, Example 1) against wall time.

Not a test (no assertion on time). For each element size h, meshes the Example 1 slope
(tests/data/ssr_references.json), runs one SSR F_S search (freefem/ssr.edp, default numerics:
cap 500 iterations, max|dU|/max|U| < 1e-4, ||R||/||F|| < 1e-2, bisection to 0.005) and records
nodes, P2 dofs, quadrature points, F_S, error against 1.38, trials, iterations and wall time.
The Bishop cross-check is computed once. Writes benchmarks/results/ssr_speed_error.{csv,json}.

Usage: python benchmarks/ssr_speed_error.py [--predict W] [h ...]   (default h: 2.0 1.0 0.7 0.5 0.36)
``--predict W`` runs the opt-in early-failure mode (-ssr.predict W) and writes
``ssr_speed_error_predict<W>.{csv,json}`` instead.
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

from scripts import bishop as bp  # noqa: E402
from scripts import stability as st  # noqa: E402

CASE = "griffiths_lane_ex1"


def main(argv: list[str]) -> int:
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
