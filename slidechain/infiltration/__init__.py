"""Stage 1b, rainfall infiltration (FreeFEM Richards): rules ``solve_richards``, ``plot_infiltration``."""
from __future__ import annotations

from pathlib import Path


def solve_richards(scene: Path, mesh_dir: Path, outdir: Path) -> int:
    """Run freefem/richards.edp on the scene; fields, sensors and summary.json into OUTDIR."""
    from slidechain.core.scene import read_scene
    from slidechain.infiltration.solve import run

    summary = run(read_scene(scene), mesh_dir, outdir)
    print(f"infiltration: {summary['steps']} steps ({summary['rejected_steps']} rejected), "
          f"min dt {summary['dt_min_used']:.3g} s, mass error max {summary['mass_error_max']:.2e} "
          f"final {summary['mass_error_final']:.2e}, wall {summary['wall_time_s']:.1f} s")
    return 0


def plot_infiltration(scene: Path, infiltration_dir: Path, report_dir: Path) -> int:
    """Water content and pore pressure panels, sensor series, front speed."""
    from slidechain.core.scene import read_scene
    from slidechain.infiltration.plot import plot_all

    plot_all(read_scene(scene), infiltration_dir, report_dir)
    return 0
