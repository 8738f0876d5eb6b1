"""SPH runout figures (reads results files only), after the seed paper's Figures 12-14.

Inputs: ``scene.json``, ``stability/failure.json`` (slip polyline, failed polygon),
``runout/transition.json`` and the terrain it names, per rheology ``runout/sph_<law>/``
(metrics.json and the frames it lists, series.csv). Outputs (report folder):
- ``runout_snapshots.png``: particles over the post-failure terrain coloured by speed, at up to
  four frames per rheology (Figure 12);
- ``runout_deposit.png``: the initial mass and the slip surface beside the final deposit of each
  rheology (Figure 13);
- ``runout_series.png``: kinetic energy, front position and the largest speed of a particle over
  the bed (at the frames; one that ran off the bed's end falls freely) against time, one line per
  rheology (Figure 14).
A scene that did not fail gets a one-panel figure of each saying so (the rule's outputs exist).
Entry: ``python -m slidechain plot_runout SCENE_JSON STABILITY_DIR RUNOUT_DIR REPORT_DIR``.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from slidechain.core.tables import read_array
from slidechain.core.plotstyle import message_figure, use
from slidechain.runout.sph import over_bed

NAMES = ("runout_snapshots.png", "runout_deposit.png", "runout_series.png")


def _frames(d: Path) -> list[tuple[float, np.ndarray, np.ndarray]]:
    """(t, xy, speed) of every frame the run lists."""
    import meshio

    m = json.loads((d / "metrics.json").read_text())
    out = []
    for f in m["frames"]:
        fr = meshio.read(d / f)
        v = np.asarray(fr.point_data["velocity"], float)[:, :2]
        t = float(np.asarray(fr.field_data["TimeValue"]).ravel()[0])
        out.append((t, np.asarray(fr.points, float)[:, :2], np.hypot(v[:, 0], v[:, 1])))
    return out


def plot(scene: dict, stability: Path, runout: Path, report: Path) -> None:
    plt = use()
    report.mkdir(parents=True, exist_ok=True)
    rec = json.loads((runout / "transition.json").read_text())
    if rec["status"] != "ok":
        for n in NAMES:
            message_figure(report / n, f"{scene['scene']['name']}: no runout "
                                       f"({rec.get('message', rec['status'])})")
        return
    name = scene["scene"]["name"]
    laws = list(rec["cases"])
    terrain = read_array(runout / rec["terrain_file"])
    failure = json.loads((stability / "failure.json").read_text())
    poly = np.asarray(failure["failed_polygon"], float)
    slip = np.asarray(failure["slip_polyline"], float)
    frames = {law: _frames(runout / f"sph_{law}") for law in laws}
    allpts = np.vstack([f[1] for law in laws for f in frames[law]] + [poly])
    # particles that ran off the end of the bed and fall are not part of the picture's frame
    above = allpts[allpts[:, 1] >= np.interp(allpts[:, 0], terrain[:, 0], terrain[:, 1]) - 1.0]
    allpts = np.vstack([above, poly])
    pad = 0.15 * max(np.ptp(allpts[:, 0]), np.ptp(allpts[:, 1]), 1e-6)
    xlim = (allpts[:, 0].min() - pad, allpts[:, 0].max() + pad)
    ypad = 0.15 * max(np.ptp(allpts[:, 1]), 1e-6)
    ylim = (allpts[:, 1].min() - ypad, allpts[:, 1].max() + ypad)
    # a runout many times longer than the drop is drawn with a vertical exaggeration (said so)
    exag = max(1, int(round((xlim[1] - xlim[0]) / (ylim[1] - ylim[0]) / 4.0)))
    long_ = exag > 1
    vex = f" (vertical exaggeration {exag}x)" if long_ else ""
    vmax = max(float(f[2].max()) for law in laws for f in frames[law]) or 1.0
    ms = max(1.0, 6000.0 / max(len(frames[laws[0]][0][1]), 1) ** 1.0)

    # the bed each run used (slidechain/runout/sph.py lengthens it when the mass reaches its end)
    beds = {law: (read_array(runout / f"sph_{law}" / "terrain.csv")
                  if (runout / f"sph_{law}" / "terrain.csv").exists() else terrain) for law in laws}

    def ground(ax, law=None):
        bed = terrain if law is None else beds[law]
        ax.plot(bed[:, 0], bed[:, 1], "k-", lw=1)
        ax.set_xlim(*xlim)
        ax.set_ylim(*ylim)
        ax.set_aspect(exag)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")

    # Figure 12: snapshots coloured by speed
    ncol = min(4, max(len(frames[law]) for law in laws))
    if long_:   # one column per rheology, the times down the page
        fig, axes = plt.subplots(ncol, len(laws), figsize=(7.0 * len(laws), 1.9 * ncol + 1.2), squeeze=False)
        axes = axes.T
    else:
        fig, axes = plt.subplots(len(laws), ncol, figsize=(3.6 * ncol, 2.8 * len(laws)), squeeze=False)
    sc_ = None
    for i, law in enumerate(laws):
        fr = frames[law]
        pick = sorted(set(np.linspace(0, len(fr) - 1, ncol).round().astype(int)))
        for j, ax in enumerate(axes[i]):
            if j >= len(pick):
                ax.set_visible(False)
                continue
            t, xy, sp = fr[pick[j]]
            ground(ax, law)
            sc_ = ax.scatter(xy[:, 0], xy[:, 1], c=sp, s=min(ms, 8), vmin=0, vmax=vmax, cmap="turbo")
            ax.set_title(f"{law}, t = {t:.2f} s", fontsize=9)
    if long_:   # the times run down each column: the x label under the last panel only
        for col in axes:
            for ax in col[:-1]:
                ax.set_xlabel("")
                ax.tick_params(labelbottom=False)
    fig.colorbar(sc_, ax=axes, label="speed (m/s)", shrink=0.8)
    fig.suptitle(f"{name}: SPH particles over the post-failure terrain{vex}")
    fig.savefig(report / NAMES[0])
    plt.close(fig)

    # Figure 13: initial mass and slip surface beside each deposit
    if long_:   # one row per panel
        fig, axes = plt.subplots(len(laws) + 1, 1, figsize=(11.0, 2.2 * (len(laws) + 1) + 1.0), squeeze=False)
        axes = axes.T
    else:
        fig, axes = plt.subplots(1, len(laws) + 1, figsize=(4.2 * (len(laws) + 1), 3.2), squeeze=False)
    ax = axes[0, 0]
    ground(ax)
    ax.plot(*zip(*[(p[0], p[1]) for p in scene["section"]["surface"]]), "k:", lw=0.8, label="ground before")
    ax.fill(poly[:, 0], poly[:, 1], color="C3", alpha=0.3, label="failed mass")
    ax.plot(slip[:, 0], slip[:, 1], "C3-", lw=1.5, label="slip surface")
    t0, xy0, _ = frames[laws[0]][0]
    ax.scatter(xy0[:, 0], xy0[:, 1], s=min(ms, 3), c="k", label="SPH particles")
    ax.set_title(f"at failure (t = {failure['time'] / 60:.0f} min after the start)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    for k, law in enumerate(laws):
        ax = axes[0, k + 1]
        ground(ax, law)
        ax.plot(slip[:, 0], slip[:, 1], "C3:", lw=1)
        t, xy, sp = frames[law][-1]
        ax.scatter(xy[:, 0], xy[:, 1], s=min(ms, 4), c=f"C{k}")
        ax.set_title(f"end of run, {law}, t = {t:.2f} s", fontsize=9)
    if long_:   # panels stacked: the x label once, under the last (else it runs into the next title)
        for ax in axes[0, :-1]:
            ax.set_xlabel("")
            ax.tick_params(labelbottom=False)
    fig.suptitle(f"{name}: failed mass and slip surface beside the mass at the end of each run "
                 f"(deposit once it stops){vex}")
    fig.savefig(report / NAMES[1])
    plt.close(fig)

    # Figure 14: KE, front and peak speed against time
    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
    for k, law in enumerate(laws):
        s = np.genfromtxt(runout / f"sph_{law}" / "series.csv", delimiter=",", names=True)
        a1.plot(s["t"], s["kinetic_energy"], color=f"C{k}", label=law)
        a2.plot(s["t"], s["front"], color=f"C{k}", label=law)
        fr = frames[law]
        # over the bed the run used, as the report's peak velocity
        top = [float(f[2][over_bed(f[1][:, 0], beds[law])].max(initial=0.0)) for f in fr]
        a3.plot([f[0] for f in fr], top, "o-", ms=3, color=f"C{k}", label=law)
    a1.set_ylabel("kinetic energy (J/m)")
    a2.set_ylabel("front tip x (m)")
    a3.set_ylabel("largest particle speed\nover the bed (m/s)")
    a3.set_xlabel("t since failure (s); speed at the frames")
    a1.legend(fontsize=8)
    a1.set_title(f"{name}: SPH kinetic energy, front and peak speed")
    fig.savefig(report / NAMES[2])
    plt.close(fig)
