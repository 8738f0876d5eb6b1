"""The mesh-based cross-check: OpenFOAM interFoam with the slidechain viscosity library; rule
``run_interfoam``."""
from __future__ import annotations

from pathlib import Path


def run_interfoam(transition: Path, rheology: str, outdir: Path, scene: Path, failure: Path) -> int:
    """Run interFoam on the failed mass with RHEOLOGY; metrics.json like the SPH run's."""
    from slidechain.runout.interfoam.run import run

    m = run(transition, rheology, outdir, scene, failure)
    print(f"interfoam {rheology}: {m['status']}" + (
        f", runout {m['runout']:.3f} m, {m['steps']} steps, {m['cells']} cells, {m['wall_time_s']:.1f} s"
        if m["status"] == "ok" else ""))
    return 0
