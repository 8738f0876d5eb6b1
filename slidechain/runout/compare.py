"""Report: SPH (the primary propagation model) against interFoam (the mesh-based cross-check).

For every rheology run on the scene (``runout/sph_<law>/`` from slidechain/runout/sph.py and
``runout/foam_<law>/`` from slidechain/runout/interfoam/run.py), the same failed mass, terrain, bulk
density and law: runout, final and peak kinetic energy (eq. 18, J per metre of width), the
kinetic energy per unit mass (the interFoam slide fills the failed polygon; the SPH lattice
drops the points within dx/2 of the slip surface, ~10 % of the mass), the kinetic energy against
time (the RMS of the difference on the interFoam write times, over the
SPH peak), the travel of the mass's centroid (robust where the runout of a thin front is only a few
spacings), the deposit thickness profile at the end (the RMS of the difference on the SPH's bins,
over the SPH's largest thickness), and each solver's wall time; a warning when more than 1 % of either mass left its domain (then
the figures compare what stayed).

Outputs (``report/``): ``runout_comparison.json`` (one entry per rheology, the relative
differences interFoam - SPH over SPH) and ``runout_comparison.png`` (kinetic energy against time
and the final deposits). A scene that did not fail gets ``{"status": "skipped"}`` and a figure
that says so.

Entry: ``python -m slidechain compare_runout RUNOUT_DIR REPORT_DIR``.
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from slidechain.core.tables import read_columns
from slidechain.core.plotstyle import message_figure

LEFT_WARNING = 0.01   # fraction of the mass leaving the domain above which the report warns


def sph_centroids(sph_dir: Path, metrics: dict, at: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Centroid of the SPH particles (fluid only) in the first and the last frame of the run
    that wrote ``metrics`` (its ``frames`` list: never a listing of the folder, which may hold
    another run's frames)."""
    import meshio

    frames = metrics.get("frames")
    if not frames:
        raise FileNotFoundError(f"{sph_dir / 'metrics.json'}: no frames listed (written by "
                                "slidechain/runout/sph.py; rerun the SPH stage)")
    first = sph_dir / frames[0]
    # the frame nearest to time ``at`` (the interFoam end of a shorter cross-check), else the last
    last = nearest_frame(sph_dir, metrics, at) if at is not None else sph_dir / frames[-1]
    return tuple(np.asarray(meshio.read(f).points, float)[:, :2].mean(axis=0) for f in (first, last))


def nearest_frame(sph_dir: Path, metrics: dict, at: float) -> Path:
    """The frame of this run (``metrics["frames"]``) whose time is nearest to ``at`` (s)."""
    from slidechain.runout.sph import frame_time

    frames = metrics["frames"]
    times = np.array([frame_time(sph_dir / f) for f in frames])
    return sph_dir / frames[int(np.argmin(np.abs(times - at)))]


def sph_profile(sph_dir: Path, metrics: dict, at: float, width: float, area: float) -> tuple[np.ndarray, np.ndarray]:
    """(x, thickness) of the SPH mass in the frame nearest to time ``at``: particles binned in x
    (bins of ``width``), each carrying ``area`` (m2 per metre), as interFoam's deposit.csv
    (sum alpha V per x bin / bin width)."""
    import meshio

    x = np.asarray(meshio.read(nearest_frame(sph_dir, metrics, at)).points, float)[:, 0]
    edges = np.arange(np.floor(x.min() / width) * width, x.max() + 2 * width, width)
    counts, _ = np.histogram(x, edges)
    return 0.5 * (edges[1:] + edges[:-1]), counts * area / width


def compare_one(runout: Path, law: str, m_sph: float) -> dict:
    """One rheology; ``m_sph`` = the SPH mass (transition.json mass_kg_per_m, kg per metre)."""
    sph_dir, foam_dir = runout / f"sph_{law}", runout / f"foam_{law}"
    ms = json.loads((sph_dir / "metrics.json").read_text())
    mf = json.loads((foam_dir / "metrics.json").read_text())
    ss, sf = read_columns(sph_dir / "series.csv"), read_columns(foam_dir / "series.csv")
    ke_sph_on_foam = np.interp(sf["t"], ss["t"], ss["kinetic_energy"])
    # the SPH peak within the window both solvers cover (interFoam may stop at the end of the
    # sliding phase): the peaks and the KE(t) RMS compare the same times
    in_window = ss["t"] <= mf["t_end"] * (1 + 1e-9)
    sph_peak_window = float(np.max(ss["kinetic_energy"][in_window])) if np.any(in_window) else ms["peak_ke"]
    peak = max(sph_peak_window, 1e-30)
    ke_rms = float(np.sqrt(np.mean((sf["kinetic_energy"] - ke_sph_on_foam) ** 2)) / peak)
    # interFoam may stop before the SPH (runout.interfoam_end_time: the sliding phase only): then
    # the SPH is taken at the interFoam end time (series interpolated, the nearest frame) and the
    # deposits are not compared
    short = mf["t_end"] < ms["t_end"] * (1 - 1e-6)
    ms = dict(ms)
    if short:
        ms["t_end_full_run"] = ms["t_end"]
        ms["t_end"] = mf["t_end"]
        ms["front_final"] = float(np.interp(mf["t_end"], ss["t"], ss["front"]))
        ms["final_ke"] = float(np.interp(mf["t_end"], ss["t"], ss["kinetic_energy"]))
        ms["runout"] = abs(ms["front_final"] - ms["front_initial"])
        dep_rms = None
    else:
        ds, df = read_columns(sph_dir / "deposit.csv"), read_columns(foam_dir / "deposit.csv")
        th_foam = np.interp(ds["x"], df["x"], df["thickness"], left=0.0, right=0.0)
        th_max = max(float(np.max(ds["thickness"])), 1e-30)
        dep_rms = float(np.sqrt(np.mean((th_foam - ds["thickness"]) ** 2)) / th_max)

    m_foam = float(mf["mass_kg_per_m"])
    c0, c1 = sph_centroids(sph_dir, ms, mf["t_end"] if short else None)
    sph_travel = float(np.hypot(*(c1 - c0)))

    def rel(a: float, b: float) -> float:
        return (a - b) / b if b != 0 else float("nan")

    left_sph = ms.get("removed_particles", 0) / max(ms["particles"], 1)
    left_foam = mf.get("volume_out_m2", 0.0) / mf["volume_initial_m2"]
    warning = (f"{100 * left_sph:.0f} % of the SPH particles and {100 * left_foam:.0f} % of the "
               "interFoam slide left the domain (SPH: the widened section; interFoam: the section's "
               "ends): runout and energy compare what stayed; extend the section beyond the runout"
               if max(left_sph, left_foam) > LEFT_WARNING else None)
    return {
        "warning": warning,
        "compared_at_s": mf["t_end"],
        "sliding_phase_only": bool(short),
        "sph": {k: ms[k] for k in ("runout", "front_initial", "front_final", "final_ke", "peak_ke",
                                   "t_end", "wall_time_s", "particles")
                if k in ms} | {k: ms[k] for k in ("t_end_full_run", "stopped_by") if k in ms},
        "interfoam": {k: mf[k] for k in ("runout", "front_initial", "front_final", "final_ke",
                                         "peak_ke", "t_end", "wall_time_s", "cells", "volume_change")},
        "centroid_travel": {"sph": sph_travel, "interfoam": mf["centroid_travel"]},
        "centroid_travel_difference": rel(mf["centroid_travel"], sph_travel),
        "mass_kg_per_m": {"sph": m_sph, "interfoam": m_foam},
        "fraction_left_the_domain": {"sph": left_sph, "interfoam": left_foam},
        "final_specific_ke_difference": rel(mf["final_ke"] / m_foam, ms["final_ke"] / m_sph),
        "runout_difference": rel(mf["runout"], ms["runout"]),
        "final_ke_difference": rel(mf["final_ke"], ms["final_ke"]),
        "peak_ke_difference": rel(mf["peak_ke"], sph_peak_window),
        "sph_peak_ke_in_window": sph_peak_window,
        "ke_rms_over_sph_peak": ke_rms,
        "deposit_rms_over_sph_max_thickness": dep_rms,
        "front_note": ("front: the position beyond which the transition's front_mass_fraction of the "
                       "mass lies (SPH: particles +- dx/2; interFoam: alpha V of the cells), or with "
                       "fraction 0 the outermost particle / cell centre with alpha > 0.5; both carry "
                       "an uncertainty of about one spacing"),
    }


def plot(runout: Path, laws: list[str], out: Path) -> None:
    rec = json.loads((runout / "transition.json").read_text())
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))
    for i, law in enumerate(laws):
        c = f"C{i}"
        ss = read_columns(runout / f"sph_{law}" / "series.csv")
        sf = read_columns(runout / f"foam_{law}" / "series.csv")
        a1.plot(ss["t"], ss["kinetic_energy"], "-", color=c, label=f"SPH, {law}")
        a1.plot(sf["t"], sf["kinetic_energy"], "o--", color=c, ms=3, label=f"interFoam, {law}")
        df = read_columns(runout / f"foam_{law}" / "deposit.csv")
        ms = json.loads((runout / f"sph_{law}" / "metrics.json").read_text())
        t_foam = float(sf["t"][-1])
        if t_foam < float(ms["t_end"]) * (1 - 1e-6):
            # interFoam covers the sliding phase only: both masses at its end time
            dx = float(rec["dx"])
            xs, ths = sph_profile(runout / f"sph_{law}", ms, t_foam, 2 * dx,
                                  float(rec["polygon_area_m2"]) / float(rec["particles"]))
            a2.plot(xs, ths, "-", color=c, label=f"SPH, {law}, t = {t_foam:.3g} s")
            a2.plot(df["x"], df["thickness"], "--", color=c, label=f"interFoam, {law}, t = {t_foam:.3g} s")
            ylab = "mass thickness at the interFoam end time (m)"
        else:
            ds = read_columns(runout / f"sph_{law}" / "deposit.csv")
            a2.plot(ds["x"], ds["thickness"], ".", ms=3, color=c, label=f"SPH, {law}")
            a2.plot(df["x"], df["thickness"], "--", color=c, label=f"interFoam, {law}")
            ylab = "deposit thickness at the end (m)"
    a1.set_xlabel("t (s)")
    a1.set_ylabel("kinetic energy (J/m)")
    a1.legend(fontsize=7)
    a2.set_xlabel("x (m)")
    a2.set_ylabel(ylab)
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)


def compare(runout: Path, report: Path) -> dict:
    runout, report = Path(runout), Path(report)
    report.mkdir(parents=True, exist_ok=True)
    rec = json.loads((runout / "transition.json").read_text())
    if rec["status"] != "ok":
        out = {"status": "skipped", "reason": rec.get("message", rec["status"])}
        message_figure(report / "runout_comparison.png", f"no runout to compare ({out['reason']})")
    else:
        laws = list(rec["cases"])
        out = {"status": "ok", "rheologies": {law: compare_one(runout, law, float(rec["mass_kg_per_m"]))
                                                  for law in laws},
               "definitions": "differences are (interFoam - SPH) / SPH; RMS differences over the "
                              "SPH peak kinetic energy within the compared window (interFoam may cover the "
                              "sliding phase only) and the SPH largest deposit thickness"}
        plot(runout, laws, report / "runout_comparison.png")
    (report / "runout_comparison.json").write_text(json.dumps(out, indent=2) + "\n")
    return out
