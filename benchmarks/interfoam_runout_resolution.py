"""interFoam cross-check: cell size against wall time and against the SPH run of the same mass.

Not a test (no assertion on time). Runs slidechain/runout/interfoam/run.py on the wet test slope's failed
mass (results/wet_slope/runout, from `snakemake -j2 --config scene_file=tests/data/wet_slope.yaml`) at
several cell sizes (runout.interfoam_cell_size through a copy of the scene), and records cells,
steps, wall time, the volume balance and the differences to the SPH run (0.05 m particles) that
compare_runout reports: kinetic energy per unit mass at the end, centroid travel, KE(t) RMS.
Writes benchmarks/results/interfoam_runout_resolution.{csv,json}.

Usage: python benchmarks/interfoam_runout_resolution.py [--face-viscosity harmonic] [--scene NAME] [h ...]
       (default: the wet test slope, h 0.1 0.05 0.025; with --scene, the failed mass of
       results/NAME (e.g. ruedlingen after `make run`), its interFoam end time, written to
       benchmarks/results/interfoam_runout_resolution_NAME.{csv,json}; with --face-viscosity F,
       the momentum laplacian's face viscosity is F (run.FACE_VISCOSITY; linear by default) and
       the file's name is ..._F_NAME); with --add, the new cell sizes are added to the rows of the
       stored file (a stored row of the same cell size is replaced) instead of replacing it.
"""
from __future__ import annotations

import csv
import json
import platform
import shutil
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from slidechain.runout import compare as compare_runout
from slidechain.runout.interfoam import run as run_interfoam  # noqa: E402
from slidechain.core.tools import apply_env  # noqa: E402

OUT = ROOT / "benchmarks" / "results"
LAW = "saturation_power_law"


def main(argv: list[str]) -> int:
    name, stem = "wet_slope", "interfoam_runout_resolution"
    if "--face-viscosity" in argv:   # the momentum laplacian's face viscosity (run.FACE_VISCOSITY)
        k = argv.index("--face-viscosity")
        run_interfoam.FACE_VISCOSITY = argv[k + 1]
        stem += f"_{argv[k + 1]}"
        argv = argv[:k] + argv[k + 2:]
    if "--scene" in argv:
        k = argv.index("--scene")
        name = argv[k + 1]
        argv = argv[:k] + argv[k + 2:]
        stem = f"{stem}_{name}"
    add = "--add" in argv
    argv = [a for a in argv if a != "--add"]
    SRC = ROOT / "results" / name
    sizes = [float(a) for a in argv] or [0.1, 0.05, 0.025]
    if not (SRC / "runout" / "transition.json").exists():
        print(f"error: {SRC}/runout missing; run `snakemake -j2 --config scene_file=tests/data/wet_slope.yaml`"
              " (or `make run` for the default scene)")
        return 1
    apply_env()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for h in sizes:
            d = Path(tmp) / f"h{h}"
            shutil.copytree(SRC / "stability", d / "stability")
            shutil.copytree(SRC / "runout", d / "runout", ignore=shutil.ignore_patterns("foam_*"))
            scene = json.loads((SRC / "scene.json").read_text())
            scene["runout"]["interfoam_cell_size"] = h
            (d / "scene.json").write_text(json.dumps(scene))
            m = run_interfoam.run(d / "runout" / "transition.json", LAW, d / "runout" / f"foam_{LAW}",
                                  d / "scene.json", d / "stability" / "failure.json")
            rec = json.loads((d / "runout" / "transition.json").read_text())
            r = compare_runout.compare_one(d / "runout", LAW, float(rec["mass_kg_per_m"]))
            row = {"cell_size_m": h, "cells": m["cells"], "steps": m["steps"],
                   "wall_time_s": round(m["wall_time_s"], 2), "volume_change": m["volume_change"],
                   "final_specific_ke_difference": r["final_specific_ke_difference"],
                   "centroid_travel_difference": r["centroid_travel_difference"],
                   "ke_rms_over_sph_peak": r["ke_rms_over_sph_peak"],
                   "centroid_travel_m": m["centroid_travel"], "final_ke": m["final_ke"],
                   "peak_ke": m["peak_ke"], "t_end_s": m["t_end"], "runout_m": m["runout"],
                   "front_final_x_m": m["front_final"]}
            rows.append(row)
            print(f"h = {h:.3f} m: {m['cells']} cells, {m['steps']} steps, {m['wall_time_s']:.1f} s; "
                  f"vs SPH: specific KE {100 * row['final_specific_ke_difference']:+.1f} %, centroid travel "
                  f"{100 * row['centroid_travel_difference']:+.1f} %, KE(t) RMS {100 * row['ke_rms_over_sph_peak']:.1f} %")
    OUT.mkdir(parents=True, exist_ok=True)
    command = "python benchmarks/interfoam_runout_resolution.py " + " ".join(sys.argv[1:])
    if add and (OUT / f"{stem}.json").exists():
        old = json.loads((OUT / f"{stem}.json").read_text())
        new = {r["cell_size_m"] for r in rows}
        rows = sorted([r for r in old["rows"] if r["cell_size_m"] not in new] + rows, key=lambda r: -r["cell_size_m"])
        command = f"{old['command']}; then {command}"
    with open(OUT / f"{stem}.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    scene = json.loads((SRC / "scene.json").read_text())
    (OUT / f"{stem}.json").write_text(json.dumps(
        {"case": f"results/{name} failed mass, interFoam to {rows[0]['t_end_s']:g} s", "rheology": LAW,
         "sph_particle_spacing_m": scene["runout"]["particle_spacing"], "machine": platform.node(),
         "command": command, "rows": rows}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
