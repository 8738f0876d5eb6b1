"""Workflow entry of the infiltration stage: input file, FreeFEM run, mass-balance check.

Inputs: ``scene.json`` (validated), the mesh folder (``mesh.msh``, ``tags.json``), an output
folder. Steps:
1. output times = the scene's ``time.output_times`` plus, when the stability stage is on,
   t = 0 and a grid every ``stability.field_interval`` seconds from the first rain to the end
   (the snapshots from which F_S(t) is evaluated: scripts/fs_time.py);
2. ``input.txt`` by scripts/infiltration_input.py, then ``freefem/richards.edp``;
3. the run fails loudly (exit 1, FreeFEM's diagnostics on stderr, no ``summary.json``) when
   FreeFEM fails: input error, time step below dt_min, NaN, or a final cumulative mass-balance
   error above ``infiltration.mass_tolerance`` (richards.edp exit codes 2-5).

Entry: ``python -m scripts.infiltration_run SCENE_JSON MESH_DIR OUTDIR``.
"""
from __future__ import annotations

import copy
import json
import sys
from pathlib import Path

import numpy as np

from scripts import infiltration_input as ii
from scripts import infiltration_post as ip


def snapshot_times(scene: dict) -> list[float]:
    """The infiltration output times: the scene's own plus the stability grid."""
    times = set(scene["time"]["output_times"]) | {scene["time"]["end"]}
    if scene["stages"]["stability"]:
        end = scene["time"]["end"]
        rain = [r["start"] for r in scene["rainfall"] if r["intensity"] > 0 and r["start"] < end]
        start = min(rain) if rain else 0.0
        step = scene["stability"]["field_interval"]
        times |= {0.0, start}
        times |= {float(t) for t in np.arange(start, end, step)}
    return sorted(round(t, 6) for t in times)


def run(scene: dict, mesh_dir: Path, outdir: Path) -> dict:
    outdir.mkdir(parents=True, exist_ok=True)
    tags = json.loads((mesh_dir / "tags.json").read_text())
    s = copy.deepcopy(scene)
    s["time"]["output_times"] = snapshot_times(scene)
    inp = outdir / "input.txt"
    ii.write_freefem_input(s, tags, inp)
    proc = ip.run_richards(mesh_dir / "mesh.msh", inp, outdir)
    (outdir / "richards.log").write_text(proc.stdout + proc.stderr)
    if proc.returncode != 0:
        raise RuntimeError(f"richards.edp failed (exit {proc.returncode}):\n"
                           f"{(proc.stdout + proc.stderr)[-3000:]}")
    summary = ip.read_summary(outdir)
    return summary


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 3:
        print("usage: python -m scripts.infiltration_run SCENE_JSON MESH_DIR OUTDIR", file=sys.stderr)
        return 2
    scene = json.loads(Path(argv[0]).read_text())
    try:
        summary = run(scene, Path(argv[1]), Path(argv[2]))
    except (RuntimeError, ValueError) as exc:
        print(f"infiltration: {exc}", file=sys.stderr)
        return 1
    print(f"infiltration: {summary['steps']} steps ({summary['rejected_steps']} rejected), "
          f"min dt {summary['dt_min_used']:.3g} s, mass error max {summary['mass_error_max']:.2e} "
          f"final {summary['mass_error_final']:.2e}, wall {summary['wall_time_s']:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
