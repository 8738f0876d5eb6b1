"""Infiltration figures and the wetting-front check (reads results files only).

Inputs: ``scene.json``, the infiltration folder (``fields_<t>.vtu``, ``sensors.csv``,
``summary.json``). Outputs (into the report folder):
- ``theta_contours.png``: theta over the section at the scene's output times and the end (the
  seed paper's Figure 5 for the Park scene: 180, 220, 260, 300 min); a scene without output
  times: up to eight written times spread over the run;
- ``pore_pressure.png``: pore-water pressure (kPa) at the same times, with the psi = 0 line;
- ``sensors.png``: theta and suction (kPa) against time at every sensor (Figures 6-7 show C;
  a scene without sensors gets a figure saying so), with the scene's ``measurements`` drawn
  over them (circles); ``measured_vs_model.json``: each measured series against the model at
  its sensor (RMS and mean difference at the measured times; [] when the scene has none);
- ``front_speed.json``: the wetting-front depth below the crest against time and its speed,
  beside the kinematic estimate q / (theta_behind - theta_0), with theta_behind the water
  content at which K(theta) = q (unit-gradient flow behind a sharp front).

Entry: ``python -m slidechain plot_infiltration SCENE_JSON INFIL_DIR REPORT_DIR``.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from slidechain.core import scene as sc
from slidechain.core.tables import read_columns
from slidechain.core.physics import GAMMA_W, retention
from slidechain.core.plotstyle import use

KPA_PER_M = GAMMA_W / 1000.0  # pore pressure (kPa) per metre of head



def theta_behind_front(h: dict, q: float) -> float:
    """Water content at which K = q (bisection on log suction)."""
    if q >= h["K_s"]:
        return h["theta_s"]
    lo, hi = -1e4, -1e-8  # psi bounds (m)
    for _ in range(200):
        mid = -np.sqrt(lo * hi)  # geometric mean of suctions
        _, k = retention(h, np.array([mid]))
        if k[0] > q:
            hi = mid
        else:
            lo = mid
    return float(retention(h, np.array([hi]))[0][0])


def read_fields(path: Path):
    """(points, triangles, point data) of a fields_<t>.vtu, boundary lines dropped."""
    import meshio

    m = meshio.read(path)
    data = {k: (v[:, 0] if v.ndim == 2 and v.shape[1] == 1 else v) for k, v in m.point_data.items()}
    return m.points[:, :2], m.get_cells_type("triangle"), data


def output_files(infil: Path) -> list[tuple[float, Path]]:
    """(t, path) of the fields the last infiltration run wrote (its fields.json manifest)."""
    from slidechain.core.fields import read_fields_manifest

    return read_fields_manifest(infil)


def front_depth(scene: dict, pts, tri, theta, x: float, theta_mid: float) -> float:
    """Depth below the surface at abscissa x where theta first falls below theta_mid."""
    import matplotlib.tri as mtri

    interp = mtri.LinearTriInterpolator(mtri.Triangulation(pts[:, 0], pts[:, 1], tri), theta)
    ys = sc.interp(scene["section"]["surface"], x)
    yb = sc.interp(scene["section"]["layers"][-1]["bottom"], x)
    depth = np.linspace(0.0, ys - yb, 2001)[1:-1]
    th = np.ma.filled(interp(np.full_like(depth, x), ys - depth), np.nan)
    below = np.nonzero(th < theta_mid)[0]
    if len(below) == 0:
        return float(ys - yb)
    j = below[0]
    if j == 0:
        return 0.0
    d0, d1, t0, t1 = depth[j - 1], depth[j], th[j - 1], th[j]
    return float(d0 + (theta_mid - t0) * (d1 - d0) / (t1 - t0))


def front_speed(scene: dict, infil: Path) -> dict:
    """Front depth under the crest against time, fitted speed, kinematic estimate."""
    rain = [r for r in scene["rainfall"] if r["intensity"] > 0]
    if not rain:
        return {"note": "no rainfall"}
    surf = scene["section"]["surface"]
    top = max(range(len(surf) - 1), key=lambda j: surf[j][1] + surf[j + 1][1])
    x = 0.5 * (surf[top][0] + surf[top + 1][0])
    layer = sc.layer_at(scene, x, sc.interp(surf, x) - 1e-6)
    h = scene["materials"][scene["section"]["layers"][layer]["material"]]["hydraulic"]
    q = rain[0]["intensity"]
    files = output_files(infil)
    pts, tri, data = read_fields(files[0][1])
    theta0 = float(np.median(data["theta"]))
    th_b = theta_behind_front(h, q)
    mid = 0.5 * (theta0 + th_b)
    rows = []
    for t, p in files:
        if t < rain[0]["start"]:
            continue
        pts, tri, data = read_fields(p)
        rows.append({"t": t, "depth": front_depth(scene, pts, tri, data["theta"], x, mid)})
    fit = None
    moving = [r for r in rows if 0.0 < r["depth"] < 0.9 * (sc.interp(surf, x) - sc.interp(
        scene["section"]["layers"][-1]["bottom"], x))]
    if len(moving) >= 2:
        t = np.array([r["t"] for r in moving])
        d = np.array([r["depth"] for r in moving])
        fit = float(np.polyfit(t, d, 1)[0])
    kin = q / (th_b - theta0)
    return {
        "x": x, "q": q, "theta_0": theta0, "theta_behind": th_b, "theta_threshold": mid,
        "depths": rows, "speed_m_per_h": None if fit is None else fit * 3600.0,
        "kinematic_m_per_h": kin * 3600.0,
        "ratio": None if fit is None else fit / kin,
    }


def figure_times(scene: dict, infil: Path, most: int = 8) -> list[tuple[float, Path]]:
    """The fields to draw: the scene's output times and the end (time.output_times, as
    written); a scene without output times gets up to ``most`` written times spread evenly
    over the run, the first and the end included."""
    files = output_files(infil)
    if not files:
        raise FileNotFoundError(f"{infil}: no fields_<t>.vtu")
    end = float(scene["time"]["end"])
    wanted = sorted({float(t) for t in scene["time"].get("output_times", [])} | {end})
    if len(wanted) > 1:
        pick = [f for f in files if any(abs(f[0] - w) <= 1e-6 * max(1.0, w) for w in wanted)]
        if pick:
            return pick[-most:] if len(pick) > most else pick
    k = sorted(set(np.linspace(0, len(files) - 1, min(most, len(files))).round().astype(int)))
    return [files[i] for i in k]


def _panels(plt, n: int, scene: dict):
    sec = scene["section"]
    width = sec["x_right"] - sec["x_left"]
    height = max(p[1] for p in sec["surface"]) - min(p[1] for p in sec["layers"][-1]["bottom"])
    ncol = 2 if n > 1 else 1
    nrow = int(np.ceil(n / ncol))
    h = max(1.8, 5.5 * height / width + 0.9)
    fig, axes = plt.subplots(nrow, ncol, figsize=(6.5 * ncol, h * nrow), squeeze=False,
                             layout="constrained")
    for ax in axes.flat[n:]:
        ax.set_visible(False)
    return fig, axes


def _label(ax, t: float) -> None:
    ax.set_aspect("equal")
    ax.set_title(f"t = {t / 60:.0f} min ({t:.0f} s)", fontsize=9)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(False)


def plot_contours(scene: dict, infil: Path, out: Path) -> None:
    plt = use()
    files = figure_times(scene, infil)
    fig, axes = _panels(plt, len(files), scene)
    lo = min(m["hydraulic"]["theta_r"] for m in scene["materials"].values())
    hi = max(m["hydraulic"]["theta_s"] for m in scene["materials"].values())
    levels = np.linspace(np.floor(lo * 20) / 20, np.ceil(hi * 20) / 20, 15)
    for ax, (t, p) in zip(axes.flat, files):
        pts, tri, data = read_fields(p)
        cs = ax.tricontourf(pts[:, 0], pts[:, 1], tri, data["theta"], levels=levels, extend="both")
        _label(ax, t)
    cb = fig.colorbar(cs, ax=axes, label="volumetric water content theta (-)", shrink=0.8)
    cb.set_ticks(np.arange(levels[0], levels[-1] + 1e-9, 0.05))
    fig.suptitle(f"{scene['scene']['name']}: volumetric water content")
    fig.savefig(out)
    plt.close(fig)


def plot_pore_pressure(scene: dict, infil: Path, out: Path) -> None:
    """Pore-water pressure u = rho_w g psi (kPa) with the psi = 0 line (the water table)."""
    from matplotlib.colors import TwoSlopeNorm

    plt = use()
    files = figure_times(scene, infil)
    fields = [(t, read_fields(p)) for t, p in files]
    allu = np.concatenate([KPA_PER_M * d["psi"] for _, (_, _, d) in fields])
    lo = min(float(allu.min()), -0.1)
    hi = max(float(allu.max()), 0.1)
    step = 10 ** np.floor(np.log10(max(hi - lo, 1e-3) / 8))
    step *= 5 if (hi - lo) / step > 40 else 2 if (hi - lo) / step > 16 else 1
    levels = np.arange(np.floor(lo / step) * step, np.ceil(hi / step) * step + 0.5 * step, step)
    fig, axes = _panels(plt, len(files), scene)
    norm = TwoSlopeNorm(vmin=levels[0], vcenter=0.0, vmax=levels[-1])
    for ax, (t, (pts, tri, data)) in zip(axes.flat, fields):
        u = KPA_PER_M * data["psi"]
        cs = ax.tricontourf(pts[:, 0], pts[:, 1], tri, u, levels=levels, cmap="RdBu_r", norm=norm,
                            extend="both")
        if u.min() < 0.0 < u.max():
            ax.tricontour(pts[:, 0], pts[:, 1], tri, u, levels=[0.0], colors="k", linewidths=1.2)
        _label(ax, t)
    fig.colorbar(cs, ax=axes, label="pore pressure u (kPa); black: psi = 0", shrink=0.8)
    fig.suptitle(f"{scene['scene']['name']}: pore-water pressure (negative: suction)")
    fig.savefig(out)
    plt.close(fig)


def measured_vs_model(scene: dict, data: dict) -> list[dict]:
    """Every measured series of the scene (``measurements``) against the model at its sensor:
    the model linearly interpolated at the measured times within the modelled period; RMS and
    mean difference (model - measured) in the quantity's unit."""
    out = []
    t = np.asarray(data["t"], float)
    for m in scene.get("measurements", []):
        tm, vm = np.asarray(m["t"], float), np.asarray(m["value"], float)
        keep = (tm >= t[0]) & (tm <= t[-1])
        model = np.interp(tm[keep], t, np.asarray(data[f"{m['sensor']}_{m['quantity']}"], float))
        d = model - vm[keep]
        out.append({"sensor": m["sensor"], "quantity": m["quantity"], "label": m["label"],
                    "points": int(keep.sum()), "points_outside_model_period": int((~keep).sum()),
                    "rms": float(np.sqrt(np.mean(d ** 2))) if keep.any() else None,
                    "mean_difference": float(np.mean(d)) if keep.any() else None,
                    "unit": "-" if m["quantity"] == "theta" else "kPa"})
    return out


def plot_sensors(scene: dict, infil: Path, out: Path) -> None:
    """The sensors figure, with the scene's measured series drawn over the model's."""
    plt = use()
    if not scene["sensors"]:
        fig, ax = plt.subplots(figsize=(6, 1.5))
        ax.axis("off")
        ax.text(0.5, 0.5, f"{scene['scene']['name']}: the scene has no sensors", ha="center", va="center")
        fig.savefig(out)
        plt.close(fig)
        return
    data = read_columns(infil / "sensors.csv")
    t_min = data["t"] / 60.0
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    allsuc = []
    colour = {}
    for name in scene["sensors"]:
        (line,) = a1.plot(t_min, data[f"{name}_theta"], label=name)
        colour[name] = line.get_color()
        a2.plot(t_min, data[f"{name}_suction_kPa"], label=name, color=colour[name])
        allsuc.append(np.asarray(data[f"{name}_suction_kPa"], float))
    for m in scene.get("measurements", []):
        ax = a1 if m["quantity"] == "theta" else a2
        ax.plot(np.asarray(m["t"], float) / 60.0, m["value"], "o", ms=3.5, mfc="none",
                color=colour[m["sensor"]], label=f"{m['sensor']} measured: {m['label']}")
        if m["quantity"] == "suction_kPa":
            allsuc.append(np.asarray(m["value"], float))
    for r in scene["rainfall"]:
        if r["intensity"] > 0:
            for a in (a1, a2):
                a.axvspan(r["start"] / 60, r["end"] / 60, color="tab:blue", alpha=0.06)
    a1.set_ylabel("water content theta (-)")
    a2.set_ylabel("suction (kPa; < 0: pore pressure)")
    suc = np.concatenate(allsuc) if allsuc else np.zeros(1)
    if suc.max() > 20 * max(abs(np.percentile(suc, 5)), 0.5):
        # a wide range: symmetric log with labelled decades, linear within +-1 kPa
        a2.set_yscale("symlog", linthresh=1.0)
        top = int(np.ceil(np.log10(max(suc.max(), 1.0))))
        ticks = [0.0] + [10.0 ** k for k in range(0, top + 1)]
        if suc.min() < 0:
            ticks = [-(10.0 ** k) for k in range(int(np.ceil(np.log10(max(-suc.min(), 1.0)))), -1, -1)] + ticks
        a2.set_yticks(ticks)
        a2.set_yticklabels([f"{v:g}" for v in ticks])
    a2.set_xlabel("t (min); shaded: rainfall")
    a1.set_title(f"{scene['scene']['name']}: sensors"
                 + ("; circles: measured" if scene.get("measurements") else ""))
    a1.legend(fontsize=7)
    if any(m["quantity"] == "suction_kPa" for m in scene.get("measurements", [])):
        a2.legend(fontsize=7)
    fig.savefig(out)
    plt.close(fig)


def plot_all(scene: dict, infil: Path, report: Path) -> None:
    """Every infiltration figure and table of the report into REPORT."""
    report.mkdir(parents=True, exist_ok=True)
    plot_contours(scene, infil, report / "theta_contours.png")
    plot_pore_pressure(scene, infil, report / "pore_pressure.png")
    plot_sensors(scene, infil, report / "sensors.png")
    measured = measured_vs_model(scene, read_columns(infil / "sensors.csv")) if scene["sensors"] else []
    (report / "measured_vs_model.json").write_text(json.dumps(measured, indent=2) + "\n")
    fs = front_speed(scene, infil)
    (report / "front_speed.json").write_text(json.dumps(fs, indent=2) + "\n")
