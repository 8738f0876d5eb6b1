"""The slip surface over the section at the F_S minimum, for every wet run (failing or not).

Inputs: ``scene.json``, ``stability/fs_vs_time.csv`` (the time of the smallest SSR F_S and the
analysed time it came from), that time's ``ssr/<t>/mechanism.vtu`` (incremental displacement of
the first non-converged trial) and ``ssr/<t>/summary.json`` (Bishop's critical circle and F),
``stability/failure.json`` (the slip polyline, at failure only).
Output: ``slip_surface.png``: |du| of the SSR mechanism over the section, Bishop's circle with
its F, the slip polyline where the scene failed.
Entry: ``python -m slidechain plot_slip_surface SCENE_JSON STABILITY_DIR OUT.png``.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np

from slidechain.core.plotstyle import use


def fs_minimum(stability: Path) -> tuple[float, float, float]:
    """(t, F_S, source t) of the smallest SSR F_S of fs_vs_time.csv."""
    with open(stability / "fs_vs_time.csv") as fh:
        rows = list(csv.DictReader(fh))
    r = min(rows, key=lambda r: float(r["fs_ssr"]))
    return float(r["t_s"]), float(r["fs_ssr"]), float(r["source_t_s"])


def circle_arc(bishop: dict, n: int = 200) -> np.ndarray:
    """The lower arc of Bishop's critical circle between its entry and exit abscissae."""
    (xc, yc), r = bishop["centre"], bishop["radius"]
    x = np.linspace(min(bishop["x_entry"], bishop["x_exit"]), max(bishop["x_entry"], bishop["x_exit"]), n)
    return np.column_stack([x, yc - np.sqrt(np.maximum(r * r - (x - xc) ** 2, 0.0))])


def plot(scene: dict, stability: Path, out: Path) -> None:
    import meshio

    plt = use()
    t, fs, src = fs_minimum(stability)
    from slidechain.stability.fs_time import run_dir

    d = run_dir(stability, src)
    summary = json.loads((d / "summary.json").read_text())
    m = meshio.read(d / "mechanism.vtu")
    tri = m.get_cells_type("triangle")
    du = 1e3 * np.asarray(m.point_data["incremental_displacement_magnitude"], float).reshape(-1)
    sec = scene["section"]
    width = sec["x_right"] - sec["x_left"]
    height = max(p[1] for p in sec["surface"]) - min(p[1] for p in sec["layers"][-1]["bottom"])
    fig, ax = plt.subplots(figsize=(10, max(3.0, 10 * height / width + 1.2)))
    tc = ax.tripcolor(m.points[:, 0], m.points[:, 1], tri, du, shading="gouraud", cmap="magma_r")
    fig.colorbar(tc, ax=ax, label="|du| of the first failed SSR trial (mm)", shrink=0.8)
    ax.plot(*zip(*sec["surface"]), "k-", lw=1)
    for layer in sec["layers"]:
        ax.plot(*zip(*layer["bottom"]), "k-", lw=0.6)
    b = summary.get("bishop")
    if b and "centre" in b:
        arc = circle_arc(b)
        ax.plot(arc[:, 0], arc[:, 1], "C0--", lw=1.8, label=f"Bishop critical circle, F = {b['factor_of_safety']:.3f}")
    failure = json.loads((stability / "failure.json").read_text())
    if failure.get("status") == "failed" and failure.get("slip_polyline"):
        ax.plot(*zip(*failure["slip_polyline"]), "C2-", lw=2, label="slip surface (SSR strain ridge)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{scene['scene']['name']}: {failure['status']}; F_S minimum {fs:.3f} (SSR) at "
                 f"t = {t / 60:.1f} min" + (f" (state of t = {src / 60:.1f} min)" if src != t else ""))
    ax.legend(fontsize=8, loc="lower right")
    fig.savefig(out)
    plt.close(fig)
