"""Figure of a scene's mesh coloured by region, with its sensors.

Inputs: ``mesh/mesh.vtu`` (triangles, cell data ``region``), ``mesh/tags.json``, ``scene.json``.
Output: a PNG. Entry: ``python -m slidechain plot_mesh SCENE_JSON MESH_DIR OUT.png``.
"""
from __future__ import annotations

import json
from pathlib import Path

from slidechain.core.plotstyle import use


def plot(scene: dict, mesh_dir: Path, out: Path) -> None:
    import meshio

    plt = use()
    m = meshio.read(mesh_dir / "mesh.vtu")
    tags = json.loads((mesh_dir / "tags.json").read_text())
    tri = m.get_cells_type("triangle")
    region = m.cell_data["region"][0]
    sec = scene["section"]
    width = sec["x_right"] - sec["x_left"]
    height = max(p[1] for p in sec["surface"]) - min(p[1] for p in sec["layers"][-1]["bottom"])
    fig, ax = plt.subplots(figsize=(10, max(2.5, 10 * height / width + 0.8)))
    ax.tripcolor(m.points[:, 0], m.points[:, 1], tri, facecolors=region.astype(float),
                 edgecolors="0.3", linewidth=0.15, cmap="Pastel1", vmin=100.5, vmax=109.5)
    for name, tag in tags["regions"].items():
        sel = region == tag
        c = m.points[tri[sel]].mean(axis=(0, 1))
        ax.annotate(f"{name} ({tags['materials'][name]})", (c[0], c[1]), ha="center", fontsize=8)
    for name, (x, y) in scene["sensors"].items():
        ax.plot(x, y, "k^", ms=5)
        ax.annotate(name, (x, y), textcoords="offset points", xytext=(4, 4), fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{scene['scene']['name']}: {len(m.points)} nodes, {len(tri)} triangles")
    fig.savefig(out)
    plt.close(fig)
