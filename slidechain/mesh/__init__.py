"""Stage 1a, the slope mesh (gmsh): the entries of rules ``mesh_slope`` and ``plot_mesh``."""
from __future__ import annotations

from pathlib import Path


def mesh_slope(scene: Path, outdir: Path) -> int:
    """Mesh the scene's section into OUTDIR (mesh.msh, tags.json, summary.json)."""
    from slidechain.core.scene import load_scene
    from slidechain.mesh.slope import build

    summary = build(load_scene(scene), outdir)
    print(f"mesh: {summary['nodes']} nodes, {summary['triangles']} triangles, "
          f"min angle {summary['min_angle_deg']:.1f} deg")
    return 0


def plot_mesh(scene: Path, mesh_dir: Path, out: Path) -> int:
    """Draw the mesh with its regions and boundary tags."""
    from slidechain.core.scene import read_scene
    from slidechain.mesh.plot import plot

    plot(read_scene(scene), mesh_dir, out)
    return 0
