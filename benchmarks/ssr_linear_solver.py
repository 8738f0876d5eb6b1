"""SSR linear-solver benchmark: factorisation and solve time of the elastic stiffness K_e, and
run-to-run reproducibility, for the sparse solvers FreeFEM offers here.

The SSR (freefem/ssr.edp) factorises K_e once per search and does one solve per plastic
iteration. Solvers: umfpacknr (UMFPACK without iterative refinement, the repository's plugin
freefem/plugins/UMFPACKNR.cpp: what the SSR uses), umfpack (FreeFEM's built-in UMFPACK, with
UMFPACK's default two refinement steps), MUMPS_seq, SuperLU (plugins), skyline Cholesky. For each solver, two FreeFEM processes
(benchmarks/ssr_linear_solver.edp) assemble K_e on the Park mesh (results/park/mesh/mesh.msh:
``snakemake -j1 results/park/mesh/mesh.msh``), factorise, and time 50 solves (median); the two
checksums of the last solution must agree bit for bit for the solver to count as reproducible,
and the relative residual ||K x - b|| / ||b|| on the free dofs says whether the solve is exact.
Not a test (no assertion on time). Writes benchmarks/results/ssr_linear_solver.{csv,json}.

Usage: python benchmarks/ssr_linear_solver.py [--skyline]   (--skyline adds FreeFEM's skyline
Cholesky: about 3 minutes per factorisation on this mesh)
"""
from __future__ import annotations

import csv
import json
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from slidechain.core import tools as toolenv  # noqa: E402

toolenv.apply_env()

EDP = ROOT / "benchmarks" / "ssr_linear_solver.edp"
MESH = ROOT / "results" / "park" / "mesh" / "mesh.msh"
OUT = ROOT / "benchmarks" / "results"


PLUGIN = {"superlu": 'load "SuperLu"', "mumps": 'load "MUMPS_seq"', "umfpack": "", "skyline": "",
          "umfpacknr": 'load "UMFPACKNR"'}   # UMFPACKNR: freefem/plugins, built by tools/setup.sh


def run(solver: str) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        edp = Path(tmp) / "ssr_linear_solver.edp"
        edp.write_text(EDP.read_text().replace("SOLVERPLUGIN", PLUGIN[solver]))
        cmd = ["FreeFem++-nw", "-nw", "-ne", str(edp), "-mesh", str(MESH), "-solver", solver, "-nsolve", "50"]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    line = next((ln for ln in proc.stdout.splitlines() if ln.startswith("result ")), None)
    if proc.returncode != 0 or line is None:
        raise RuntimeError(f"{solver}: FreeFEM failed (exit {proc.returncode}):\n{proc.stdout[-2000:]}")
    _, factor, solve, dofs, chk, res = line.split()
    return {"factor_s": float(factor), "solve_ms": float(solve), "dofs": int(dofs), "checksum": chk,
            "relative_residual": float(res)}


def main(argv: list[str]) -> int:
    if not MESH.exists():
        print(f"error: {MESH} missing; run `snakemake -j1 results/park/mesh/mesh.msh` first")
        return 1
    solvers = ["umfpacknr", "umfpack", "mumps", "superlu"] + (["skyline"] if "--skyline" in argv else [])
    rows = []
    for s in solvers:
        a, b = run(s), run(s)
        row = {"solver": s, "dofs": a["dofs"], "factor_s": round(min(a["factor_s"], b["factor_s"]), 4),
               "solve_ms_median": round(min(a["solve_ms"], b["solve_ms"]), 3),
               "reproducible": a["checksum"] == b["checksum"], "checksums": [a["checksum"], b["checksum"]],
               "relative_residual": max(a["relative_residual"], b["relative_residual"])}
        rows.append(row)
        print(f"{s:8s} dofs {row['dofs']}  factorise {row['factor_s']:.3f} s  solve {row['solve_ms_median']:.2f} ms"
              f"  reproducible {row['reproducible']}  ||Kx-b||/||b|| {row['relative_residual']:.2e}")
    OUT.mkdir(parents=True, exist_ok=True)
    with open(OUT / "ssr_linear_solver.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["solver", "dofs", "factor_s", "solve_ms_median", "reproducible", "relative_residual"])
        w.writeheader()
        for r in rows:
            w.writerow({k: r[k] for k in w.fieldnames})
    (OUT / "ssr_linear_solver.json").write_text(json.dumps(
        {"mesh": str(MESH.relative_to(ROOT)), "machine": platform.node(), "nsolve": 50,
         "timing": "min over two processes of the median of 50 solves", "rows": rows}, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
