"""One report per scene: did it fail, when, how much, how far (reads results files only).

Inputs (what the scene's stages wrote; a stage the scene turns off is left out): ``scene.json``
and the scene's YAML file (its ``# CHOICE`` comments), ``infiltration/summary.json``,
``stability/fs_vs_time.csv``, ``schedule.json``, ``failure.json`` (or ``stability/dry/summary.json``),
``runout/transition.json``, ``runout/sph_<law>/`` (metrics.json, series.csv, frames) and
``runout/foam_<law>/`` (metrics.json, series.csv, case time folders), the figures in
``report/``, the rule timings ``benchmarks/<scene>/<rule>.tsv`` of the scene's chain.

Outputs (``report/``): ``summary.json`` (every number the page shows, as read or computed),
``summary.md`` (its first table is the headline that ``make run`` prints) and ``summary.html``
(the same page, self-contained: the figures embedded as base64 PNG, no external reference).

Definitions used on the page:
- front tip: the position beyond which the transition's front_mass_fraction (1 %) of the mass
  lies, the same definition for both solvers (slidechain/runout/transition.py FRONT_MASS_FRACTION); the
  SPH's farthest particle is given beside it;
- runout L: horizontal distance from the top of the scarp (the upper exit of the slip surface)
  to the front tip at the end; front travel: how far the front tip moved; centroid travel: the
  distance the mass centroid moved;
- travel angle (fahrboeschung) H/L: drop from the top of the scarp to the front tip at the end
  (the tip taken on the post-failure terrain) over the horizontal distance between them; the
  centroid's H/L (drop of the centroid over its horizontal travel) is given beside it;
- stop time: the first time after the kinetic-energy peak from which KE stays below
  STOP_FRACTION of its peak to the end (none: still moving at the end of the run);
- peak velocity: SPH, the largest speed over the frames (every runout.frame_interval) of the
  particles over the bed the run used (``sph_<law>/terrain.csv``): one that ran off the bed's end
  falls freely until it leaves the domain, and its speed is not the flow's;
  interFoam, the largest |U| in cells with alpha > 0.5 over the written times.

Entry: ``python -m slidechain write_report SCENE_JSON SCENE_YAML RESULTS_DIR REPORT_DIR [BENCH_TSV ...]``;
``python -m slidechain headline [SCENE_YAML]`` prints the headline table of a scene
that has run (the scene file as the workflow finds it: SLIDECHAIN_SCENE_FILE, else
config/config.yaml).
"""
from __future__ import annotations

import base64
import csv
import html
import json
import math
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np

from slidechain.core import scene as sc
from slidechain.core.physics import RHO_WATER
from slidechain.core.tables import read_array, read_columns
from slidechain.core.tools import ROOT

STOP_FRACTION = 0.01   # KE below this fraction of its peak (to the end) counts as stopped
THIN_LAYERS = 2        # a deposit at most this many particle spacings thick is not resolved


# ---------------------------------------------------------------- reading
def _read_json(path: Path) -> dict | None:
    return json.loads(path.read_text()) if path.exists() else None


def choices(yaml_text: str) -> list[str]:
    """Every ``# CHOICE`` comment of a scene file with its continuation lines (the comment
    lines right after it that do not start another CHOICE), joined into one paragraph each."""
    out: list[str] = []
    current: list[str] | None = None
    for raw in yaml_text.splitlines():
        line = raw.strip()
        m = re.match(r"#\s?(.*)$", line)
        text = m.group(1).strip() if m else None
        if text is not None and text.startswith("CHOICE"):
            if current:
                out.append(" ".join(current))
            current = [text]
        elif text is not None and current is not None and text:
            current.append(text)
        else:
            if current:
                out.append(" ".join(current))
            current = None
    if current:
        out.append(" ".join(current))
    return out


def fs_history(stability: Path) -> dict:
    """F_S at t = 0, its minimum and when, from fs_vs_time.csv (SSR; Bishop beside it)."""
    with open(stability / "fs_vs_time.csv") as fh:
        rows = list(csv.DictReader(fh))
    t = [float(r["t_s"]) for r in rows]
    fs = [float(r["fs_ssr"]) for r in rows]
    bishop = [float(r["fs_bishop"]) if r["fs_bishop"] else float("nan") for r in rows]
    k0 = t.index(min(t))
    k = int(np.argmin(fs))
    return {"t_s": t, "fs_ssr": fs, "fs_bishop": bishop,
            "fs_initial": fs[k0], "fs_initial_bishop": bishop[k0],
            "fs_min": fs[k], "fs_min_time_s": t[k], "fs_min_bishop": bishop[k],
            "fs_min_source_t_s": float(rows[k]["source_t_s"]),
            "bishop_min": float(np.nanmin(bishop)) if np.isfinite(bishop).any() else None}


def failed_mass(scene: dict, failure: dict, transition: dict | None) -> dict:
    """Area, in-situ mass per metre (dry density + theta rho_w of the failed layer), mean S,
    and the SPH particles' mass (eq. 16) beside it."""
    poly = np.asarray(failure["failed_polygon"], float)
    cx, cy = poly.mean(axis=0)
    layer = sc.layer_at(scene, cx, cy)
    mat = scene["section"]["layers"][0 if layer is None else layer]["material"]
    rho_d = scene["materials"][mat]["mechanical"]["dry_density"]
    out = {"area_m2": failure["area_m2"], "mean_S": failure["mean_S"],
           "mean_theta": failure["mean_theta"], "material": mat,
           "mass_in_situ_kg_per_m": failure["area_m2"] * (rho_d + failure["mean_theta"] * RHO_WATER),
           "mean_pore_pressure_Pa": failure.get("mean_pore_pressure_Pa"),
           "saturated_area_fraction": failure.get("saturated_area_fraction")}
    if transition and transition.get("status") == "ok":
        out.update(sph_particles=transition["particles"],
                   sph_mass_kg_per_m=transition["mass_kg_per_m"],
                   sph_area_fraction_kept=transition["particle_area_m2"] / failure["area_m2"])
    return out


def _terrain_y(terrain: np.ndarray, x: float) -> float:
    return float(np.interp(x, terrain[:, 0], terrain[:, 1]))


def stop_time(t: np.ndarray, ke: np.ndarray, fraction: float = STOP_FRACTION) -> float | None:
    """First time after the KE peak from which KE stays below fraction x peak to the end."""
    if len(ke) == 0 or ke.max() <= 0:
        return None
    k = int(np.argmax(ke))
    below = ke[k:] < fraction * ke.max()
    if not below[-1]:
        return None
    # last index (after the peak) at or above the threshold; the stop is the next sample
    above = np.nonzero(~below)[0]
    j = k + (above[-1] + 1 if len(above) else 0)
    return float(t[j])


def travel_angles(top: tuple[float, float], tip: tuple[float, float],
                  c0: tuple[float, float], c1: tuple[float, float]) -> dict:
    """H/L from the top of the scarp to the front tip, and of the centroid."""
    def ratio(a, b):
        dx = abs(b[0] - a[0])
        return (a[1] - b[1]) / dx if dx > 0 else None
    hl = ratio(top, tip)
    hlc = ratio(c0, c1)
    return {"H_over_L": hl, "travel_angle_deg": None if hl is None else math.degrees(math.atan(hl)),
            "H_m": top[1] - tip[1], "L_m": abs(tip[0] - top[0]),
            "centroid_H_over_L": hlc,
            "centroid_travel_angle_deg": None if hlc is None else math.degrees(math.atan(hlc))}


def sph_runout(d: Path, top: tuple[float, float], terrain: np.ndarray) -> dict:
    """Per-rheology SPH numbers from metrics.json, series.csv and the frames it lists."""
    import meshio

    m = json.loads((d / "metrics.json").read_text())
    if m.get("status") != "ok":
        return {"status": m.get("status"), "reason": m.get("reason")}
    s = read_columns(d / "series.csv")
    k = int(np.argmax(s["kinetic_energy"]))
    from slidechain.runout.sph import over_bed

    bed = read_array(d / "terrain.csv") if (d / "terrain.csv").exists() else terrain
    speeds, times, cent = [], [], []
    for f in m["frames"]:
        fr = meshio.read(d / f)
        v = np.asarray(fr.point_data["velocity"], float)[:, :2]
        on = over_bed(np.asarray(fr.points, float)[:, 0], bed)
        speeds.append(float(np.max(np.hypot(v[on, 0], v[on, 1]))) if on.any() else 0.0)
        times.append(float(np.asarray(fr.field_data.get("TimeValue", [np.nan])).ravel()[0]))
        cent.append(np.asarray(fr.points, float)[:, :2].mean(axis=0))
    kp = int(np.argmax(speeds))
    tip = (m["front_final"], _terrain_y(terrain, m["front_final"]))
    out = {"status": "ok", "solver": "SPH", "t_end": m["t_end"], "stop_reason": m["stop_reason"],
           "front_initial": m["front_initial"], "front_final": m["front_final"],
           "front_travel_m": abs(m["front_final"] - m["front_initial"]),
           "runout_L_m": abs(m["front_final"] - top[0]),
           "front_mass_fraction": m.get("front_mass_fraction", 0.0),
           "farthest_particle_L_m": abs(m.get("front_farthest_final", m["front_final"]) - top[0]),
           "wall_corrections": m.get("wall_corrections", 0),
           "centroid_travel_m": float(np.hypot(*(cent[-1] - cent[0]))),
           "peak_ke_J_per_m": m["peak_ke"], "peak_ke_time_s": float(s["t"][k]),
           "final_ke_J_per_m": m["final_ke"],
           "peak_velocity_m_s": speeds[kp], "peak_velocity_time_s": times[kp],
           "velocity_sampled_at": f"{len(times)} frames",
           "stop_time_s": (m["t_end"] if m["stop_reason"] == "ke_below_fraction"
                           else stop_time(s["t"], s["kinetic_energy"])),
           "mass_error": 0.0,
           "mass_error_note": "particle masses are constant",
           "lost": m["removed_particles"], "lost_fraction": m["removed_particles"] / max(m["particles"], 1),
           "lost_unit": "particles", "wall_time_s": m["wall_time_s"], "steps": m["steps"]}
    out.update(travel_angles(top, tip, tuple(cent[0]), tuple(cent[-1])))
    out.update(thin_deposit(d))
    from slidechain.runout.sph import stop_state

    x_last = np.asarray(fr.points, float)[on, 0]
    case = json.loads((d / "case.json").read_text())
    downslope = case["output"]["front_direction"]
    # the pair viscosity of the viscous term (slidechain-sph viscosity_mean; its default where unset)
    out["viscosity_mean"] = case.get("viscosity_mean", "arithmetic")
    out["at_stop"] = stop_state(x_last, np.hypot(v[on, 0], v[on, 1]), s["t"], s["front"],
                                m["front_initial"], m.get("front_mass_fraction", 0.0), downslope) if on.any() else None
    return out


def thin_deposit(d: Path) -> dict:
    """How much of an SPH deposit is a sheet of at most THIN_LAYERS particles: the fraction of
    the particles in deposit.csv bins no thicker than THIN_LAYERS dx, and the length those bins
    cover. Such a sheet has no resolved velocity profile over its depth, so its basal friction and
    where it stops are set by the discretisation more than by the rheology (sph/README.md,
    "Density floor")."""
    case = json.loads((d / "case.json").read_text())
    dx = float(case["dx"])
    width = float(case.get("output", {}).get("deposit_bin") or dx)
    dep = read_columns(d / "deposit.csv")
    count = dep["count"]
    if not count.sum():
        return {}
    thin = dep["thickness"] <= THIN_LAYERS * dx * (1 + 1e-9)
    return {"thin_layers": THIN_LAYERS, "dx_m": dx,
            "thin_particle_fraction": float(count[thin].sum() / count.sum()),
            "thin_length_m": float(thin.sum() * width), "deposit_length_m": float(len(count) * width),
            "deposit_max_thickness_m": float(dep["thickness"].max())}


def foam_runout(d: Path, top: tuple[float, float], terrain: np.ndarray) -> dict:
    """Per-rheology interFoam numbers from metrics.json, series.csv and the case's fields."""
    from slidechain.runout.interfoam import case as fc
    from slidechain.runout.interfoam import io as foam_io

    m = json.loads((d / "metrics.json").read_text())
    if m.get("status") != "ok":
        return {"status": m.get("status"), "reason": m.get("reason")}
    s = read_columns(d / "series.csv")
    k = int(np.argmax(s["kinetic_energy"]))
    case = d / "case"
    peak_u, peak_t = float("nan"), float("nan")
    if (case / "0" / "C").exists():
        # the cell centres (always a nonuniform list; V is `uniform` on a mesh of equal cells)
        n = len(foam_io.read_internal_field(case / "0" / "C"))
        for name in fc.time_dirs(case):
            a = foam_io.read_internal_field(case / name / "alpha.slide", n)
            U = foam_io.read_internal_field(case / name / "U", n)
            wet = a > 0.5
            if wet.any():
                u = float(np.max(np.linalg.norm(U[wet, :2], axis=1)))
                if not u <= peak_u:
                    peak_u, peak_t = u, float(name)
    tip = (m["front_final"], _terrain_y(terrain, m["front_final"]))
    lost = m["volume_out_m2"] if abs(m["volume_out_m2"]) > 1e-12 * m["volume_initial_m2"] else 0.0
    out = {"status": "ok", "solver": "interFoam", "t_end": m["t_end"], "stop_reason": "end_time",
           "front_initial": m["front_initial"], "front_final": m["front_final"],
           "front_travel_m": abs(m["front_final"] - m["front_initial"]),
           "runout_L_m": abs(m["front_final"] - top[0]),
           "centroid_travel_m": m["centroid_travel"],
           "peak_ke_J_per_m": m["peak_ke"], "peak_ke_time_s": float(s["t"][k]),
           "final_ke_J_per_m": m["final_ke"],
           "peak_velocity_m_s": peak_u, "peak_velocity_time_s": peak_t,
           "velocity_sampled_at": f"{len(s['t']) - 1} written times",
           "stop_time_s": stop_time(s["t"], s["kinetic_energy"]),
           "mass_error": m["volume_change"],
           "mass_error_note": "(final + out - initial) / initial slide volume",
           # outflow below 1e-12 of the slide is round-off (it reads -1e-87 m2 when none left)
           "lost": lost, "lost_fraction": lost / m["volume_initial_m2"],
           "lost_unit": "m2 left the mesh", "wall_time_s": m["wall_time_s"], "steps": m["steps"]}
    c0 = (float(s["centroid_x"][0]), float(s["centroid_y"][0]))
    c1 = (float(s["centroid_x"][-1]), float(s["centroid_y"][-1]))
    out.update(travel_angles(top, tip, c0, c1))
    return out


def wall_times(bench: Path | list[Path]) -> list[dict]:
    """Per-rule wall time (s) and peak memory (MB) from Snakemake's benchmark files: the files
    given (the rule passes those of the scene's chain, its declared inputs) or every one in a
    folder."""
    out = []
    files = sorted(Path(f) for f in bench) if isinstance(bench, list) else sorted(bench.glob("*.tsv"))
    for f in files:
        with open(f) as fh:
            rows = list(csv.DictReader(fh, delimiter="\t"))
        if rows:
            out.append({"rule": f.stem, "wall_s": float(rows[-1]["s"]),
                        "max_rss_MB": (float(rows[-1]["max_rss"])
                                       if rows[-1].get("max_rss") not in (None, "", "-") else None)})
    return out


def _first_line(cmd: list[str]) -> str | None:
    if shutil.which(cmd[0]) is None:
        return None
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=20, stdin=subprocess.DEVNULL)
    except (OSError, subprocess.TimeoutExpired):
        return None
    lines = (p.stdout + p.stderr).strip().splitlines()
    return lines[0].strip() if lines else None


def tool_versions() -> dict[str, str]:
    """FreeFEM, gmsh, OpenFOAM, Snakemake, Python packages and the SPH build, as installed."""
    from importlib import metadata

    v: dict[str, str] = {}
    ff = _first_line(["FreeFem++-nw"])
    v["FreeFEM"] = ff or "not found"
    try:
        import gmsh
        v["gmsh"] = gmsh.__version__
    except ImportError:
        v["gmsh"] = "not found"
    foam = None
    bashrc = Path(os.environ.get("WM_PROJECT_DIR", "/usr/share/openfoam")) / "etc" / "bashrc"
    if bashrc.exists():
        m = re.search(r"WM_PROJECT_VERSION=(\S+)", bashrc.read_text())
        foam = m.group(1) if m else None
    deb = _first_line(["dpkg-query", "-W", "-f=${Version}", "openfoam"])
    v["OpenFOAM"] = " ".join(x for x in (foam, f"(Debian {deb})" if deb and "no packages" not in deb
                                          else None) if x) or "not found"
    for pkg in ("snakemake", "numpy", "meshio", "matplotlib"):
        try:
            v[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            v[pkg] = "not found"
    exe = ROOT / "build" / "sph" / "slidechain-sph"
    if exe.exists():
        cache = ROOT / "build" / "sph" / "CMakeCache.txt"
        bt = re.search(r"CMAKE_BUILD_TYPE:\w+=(\S*)", cache.read_text()) if cache.exists() else None
        commit = _first_line(["git", "-C", str(ROOT), "log", "-1", "--format=%h %cs", "--", "sph"])
        v["SPH (slidechain-sph)"] = (f"build/sph, {bt.group(1) if bt else 'unknown'} build; "
                                     f"sources last changed in {commit or 'unknown'}")
    else:
        v["SPH (slidechain-sph)"] = "not built"
    return v


# ---------------------------------------------------------------- solver verification
# The granular verification of the SPH solver (sph/README.md, "Column collapse"): the stored
# benchmark results the report quotes beside a runout (workflow/rules/report.smk declares them).
VERIFICATION = ROOT / "benchmarks" / "results"
CONVERGED = 0.02       # issue 14: a front travel that moves by less between the two finest spacings
# The stored studies of the scene's failed mass (benchmarks/ruedlingen_sph_runout.py), each quoted
# only for the run it contains (its unperturbed run or row has this run's front travel to 1e-6 m),
# the first that does in each list. Perturbation studies (--perturb N [--dx D], one or both laws):
PERTURB_FILES = ("ruedlingen_sph_perturb.json", "ruedlingen_sph_perturb_dx0.075.json",
                 "ruedlingen_sph_perturb_dx0.15.json",
                 # the harmonic pair viscosity at the cap 1e5 Pa s (sph/README.md, "The viscosity cap")
                 "ruedlingen_sph_perturb_cap100000_harmonic_dx0.1_power_law.json",
                 "ruedlingen_sph_perturb_cap100000_harmonic_dx0.075_power_law.json",
                 "ruedlingen_sph_perturb_cap100000_harmonic_dx0.1_bingham.json",
                 "ruedlingen_sph_perturb_cap100000_harmonic_dx0.075_bingham.json")
# spacing studies (--dx D ...):
SPACING_FILES = ("ruedlingen_sph_spacing.json", "ruedlingen_sph_spacing_cap100000_harmonic.json")
# perturbation studies at other viscosity caps of the power law (--perturb N --cap A B ... --dx D):
# the median front travel against runout.viscosity_cap, for the same mass and pair viscosity
CAP_FILES = ("ruedlingen_sph_perturb_cap_dx0.1.json", "ruedlingen_sph_perturb_harmonic_dx0.1.json")
VERIFICATION_FILES = ("sph_column_collapse.json", "sph_column_collapse.png",
                      "sph_granular_collapse.json", "sph_granular_collapse.png",
                      *PERTURB_FILES, *SPACING_FILES, *CAP_FILES)


def sph_verification(report: Path, src: Path = VERIFICATION) -> dict | None:
    """The saturated column's fronts per law and the dry collapse-law table, from the stored
    benchmark results; their figures copied beside the page. None when they are missing."""
    col, gran = _read_json(src / "sph_column_collapse.json"), _read_json(src / "sph_granular_collapse.json")
    if col is None or gran is None:
        return None
    saturated = []
    for law, v in col["laws"].items():
        f = v["final"]
        saturated.append({"rheology": law, "fronts_m": [p["front_m"] for p in v["profiles"]],
                          "times_s": [p["t_target"] for p in v["profiles"]],
                          "runout_X_inf_m": f["runout_X_inf_m"], "t_end_s": f["t_end_s"],
                          "stop_reason": f["stop_reason"], "peak_ke_J_per_m": f["peak_ke_J_per_m"]})
    ref = gran["reference_laws"]
    dry = []
    for r in gran["runs"]:
        if r["tag"] != "base":
            continue
        dry.append({"a": r["a"], "runout_norm": r["runout_norm"], "t_stop_over_tau": r["t_stop_front_over_tau"],
                    "plateau_over_L0": r["top_plateau_over_L0"], **r["reference"]})  # each law's value at a
    for name in ("sph_column_collapse.png", "sph_granular_collapse.png"):
        shutil.copyfile(src / name, report / f"verification_{name}")
    labels = {k: f"{law['small_a'][0]:g} a / {law['large_a'][0]:g} a^(2/3)" for k, law in ref.items()}
    return {"case": col["case"], "saturated": saturated, "dry": dry, "references": labels,
            "sensitivity": {k: v["change_vs_base_pct"] for k, v in gran["sensitivity"].items()},
            "figures": [f"verification_{n}" for n in ("sph_column_collapse.png", "sph_granular_collapse.png")]}


def _scene_study(src: Path, name: str, scene: str) -> dict | None:
    """A stored study of benchmarks/results, if it is of this scene."""
    d = _read_json(src / name)
    return d if d is not None and d.get("scene") == scene else None


def _sph_runs(rep: dict) -> list[dict]:
    """The SPH runs of the report that ran."""
    return [r for r in rep.get("runout", []) if r.get("solver") == "SPH" and r.get("status") == "ok"]


def _unperturbed(d: dict, law: str) -> dict | None:
    """A perturbation study's unperturbed run (seed 0) of ``law``, unless it failed."""
    return next((x for x in d.get("rows", []) if x.get("rheology") == law and x.get("perturbation_seed") == 0
                 and x.get("stop_reason") != "failed"), None)


def _perturbed(src: Path, scene: str, law: str, front: float) -> tuple[str, dict] | None:
    """The first perturbation study of PERTURB_FILES whose unperturbed run of ``law`` has the front
    travel ``front`` (to 1e-6 m) and that gives the spread of its front travel: (file, study)."""
    for name in PERTURB_FILES:
        d = _scene_study(src, name, scene)
        base = _unperturbed(d, law) if d is not None else None
        if (base and "runout_m" in d.get("spread", {}).get(law, {})
                and abs(base["runout_m"] - front) <= 1e-6):
            return name, d
    return None


def runout_spread(rep: dict, src: Path = VERIFICATION) -> dict | None:
    """The spread of the SPH front travel of this failed mass when every particle is moved by
    +-1 um (benchmarks/ruedlingen_sph_perturb*.json, sph/README.md "Sensitivity to the last
    digit"), per rheology: quoted only from a stored study whose unperturbed run is this run
    (the same front travel to 1e-6 m), so an edited scene is never given another mass's spread."""
    out = {}
    for r in _sph_runs(rep):
        got = _perturbed(src, rep["scene"], r["rheology"], r["front_travel_m"])
        if got:
            out[r["rheology"]] = got[1]["spread"][r["rheology"]]
    return out or None


def perturbed_median(src: Path, scene_name: str, law: str, row: dict) -> dict | None:
    """The front travel over the perturbed runs (median, min, max, runs, range_over_median) at the
    spacing of ``row`` (a row of the spacing study), from the perturbation study whose unperturbed
    run of ``law`` is that row (the same front travel to 1e-6 m; PERTURB_FILES). None where no
    study matches."""
    got = _perturbed(src, scene_name, law, row["runout_m"])
    if not got:
        return None
    sp = got[1]["spread"][law]
    # the medians of the 5 % front's travel and of the peak KE, where the study gives them
    return {"file": got[0], **sp["runout_m"], "front5_median_m": sp.get("front5_travel_m", {}).get("median"),
            "peak_ke_median_J_per_m": sp.get("peak_ke_J_per_m", {}).get("median")}


def runout_spacing(rep: dict, src: Path = VERIFICATION) -> dict | None:
    """The SPH front travel of this failed mass against the particle spacing (the stored studies
    SPACING_FILES, sph/README.md "Pressure floor"), per rheology: quoted only from the first
    study one of whose rows is this run (the same front travel to 1e-6 m). Gives the rows
    (spacing, front travel, stop time, peak KE, wall time; failed runs with their error), the
    change of the front travel between the two finest spacings that ran, whether it is below
    CONVERGED, and how far this run's front travel is from the finest one's. Converged needs
    more than a small change: a single run's front spreads when its particles are moved by 1 um
    (runout_spread, rep["runout_spread"]), so the change counts only where that spread is known
    and below CONVERGED too; "within_spread" says when the change is below CONVERGED but the
    spread is not. Where both finest spacings have a perturbation study (perturbed_median), the
    answer is the medians': "medians" gives them, their runs and ranges, and their change, and
    converged is that change below CONVERGED (a single run's spread is then quoted beside it)."""
    studies = [d for d in (_scene_study(src, n, rep["scene"]) for n in SPACING_FILES) if d is not None]
    out = {}
    for r in _sph_runs(rep):
        for d in studies:
            rows = sorted((x for x in d.get("rows", []) if x.get("rheology") == r["rheology"]), key=lambda x: -x["dx_m"])
            ok = [x for x in rows if x.get("stop_reason") != "failed"]
            this = [x for x in ok if abs(x["runout_m"] - r["front_travel_m"]) <= 1e-6]
            if this and len(ok) >= 2:
                break
        else:
            continue
        a, b = ok[-2], ok[-1]
        change = (b["runout_m"] - a["runout_m"]) / b["runout_m"]
        sp = (rep.get("runout_spread") or {}).get(r["rheology"], {}).get("runout_m", {}).get("range_over_median")
        small = abs(change) < CONVERGED
        ma, mb = (perturbed_median(src, rep["scene"], r["rheology"], x) for x in (a, b))
        med = None
        if ma and mb:
            med = {"dx_m": [a["dx_m"], b["dx_m"]], "median_m": [ma["median"], mb["median"]],
                   "runs": [ma["runs"], mb["runs"]], "range_over_median": [ma["range_over_median"], mb["range_over_median"]],
                   "files": [ma["file"], mb["file"]], "change": (mb["median"] - ma["median"]) / mb["median"],
                   "this_vs_finest": (r["front_travel_m"] - mb["median"]) / mb["median"]}
            for k, ch in (("front5_median_m", "front5_change"), ("peak_ke_median_J_per_m", "peak_ke_change")):
                if ma[k] and mb[k]:   # the bulk of the mass beside its tip
                    med[k], med[ch] = [ma[k], mb[k]], (mb[k] - ma[k]) / mb[k]
        out[r["rheology"]] = {
            "rows": [{"dx_m": x["dx_m"], "particles": x.get("particles"), "stop_reason": x["stop_reason"],
                      "runout_m": x.get("runout_m"), "t_end_s": x.get("t_end_s"),
                      "peak_ke_J_per_m": x.get("peak_ke_J_per_m"), "wall_time_s": x.get("wall_time_s"),
                      "error": x.get("error")} for x in rows],
            "this_dx_m": this[0]["dx_m"], "finest_pair_dx_m": [a["dx_m"], b["dx_m"]],
            "finest_pair_change": change, "spread": sp,
            "medians": med,
            "converged": (abs(med["change"]) < CONVERGED) if med else (small and sp is not None and sp < CONVERGED),
            "within_spread": False if med else (small and (sp is None or sp >= CONVERGED)),
            "this_vs_finest": (r["front_travel_m"] - b["runout_m"]) / b["runout_m"], "command": d.get("command")}
    return out or None


def runout_cap(rep: dict, src: Path = VERIFICATION) -> dict | None:
    """The SPH front travel of this failed mass against the viscosity cap of its law, per
    rheology: the median over the perturbed runs at this run's cap (the study of PERTURB_FILES
    whose unperturbed run is this run, to 1e-6 m) beside the medians at other caps from the first
    study of CAP_FILES with rows of the same mass (scene, spacing, particle count and pressure
    floor) and the same pair viscosity (the study's viscosity_mean, arithmetic where it names none,
    as the run's case). Gives per cap (ascending) the median, range and runs of the front travel
    and the median peak KE; "largest_change" is the largest |median(cap) - median(this cap)| /
    median(this cap) over the other caps, and converged is that below CONVERGED: raising (or
    lowering) the cap moves the median front travel by less."""
    out = {}
    for r in _sph_runs(rep):
        law = r["rheology"]
        got = _perturbed(src, rep["scene"], law, r["front_travel_m"])
        if not got:
            continue
        b, sp = _unperturbed(got[1], law), got[1]["spread"][law]
        pair = r.get("viscosity_mean", "arithmetic")
        for name in CAP_FILES:
            c = _scene_study(src, name, rep["scene"])
            if c is None or c.get("viscosity_mean", "arithmetic") != pair:
                continue
            same = [x for x in c.get("rows", []) if x.get("rheology") == law and x.get("dx_m") == b["dx_m"]
                    and x.get("particles") == b.get("particles") and x.get("p_min_Pa") == b.get("p_min_Pa")]
            caps = sorted({x["viscosity_cap_Pa_s"] for x in same} - {b["viscosity_cap_Pa_s"]})
            rows = [{"cap_Pa_s": b["viscosity_cap_Pa_s"], "this_run": True, **_cap_row(sp)}]
            for cap in caps:
                v = c.get("spread_by_value", {}).get(f"{cap:g}", {}).get(law, {})
                if "runout_m" in v:
                    rows.append({"cap_Pa_s": cap, "this_run": False, **_cap_row(v)})
            if len(rows) >= 2:
                break
        else:
            continue
        rows.sort(key=lambda x: x["cap_Pa_s"])
        m0 = rows[[x["this_run"] for x in rows].index(True)]["median_m"]
        big = max((abs(x["median_m"] - m0) / m0 for x in rows if not x["this_run"]))
        out[law] = {"rows": rows, "cap_Pa_s": b["viscosity_cap_Pa_s"], "dx_m": b["dx_m"], "viscosity_mean": pair,
                    "largest_change": big, "converged": big < CONVERGED, "command": c.get("command")}
    return out or None


def interfoam_resolution(rep: dict, src: Path = VERIFICATION) -> dict | None:
    """The interFoam cross-check of this failed mass against its cell size (the stored study
    benchmarks/interfoam_runout_resolution_<scene>.json, openfoam_case/README.md): quoted only
    where one of its rows is this run (the same kinetic energy at the end, to 1e-9 of it). Gives
    the rows (cell size, cells, wall time, KE at the end, centroid travel, front travel, the
    differences to the SPH run), the changes of the KE, the centroid travel and the front travel
    between the two finest cell sizes, converged (per quantity: the change within CONVERGED), and
    how far this run is from the finest."""
    d = _read_json(src / f"interfoam_runout_resolution_{rep['scene']}.json")
    if d is None or not d.get("rows"):
        return None
    law = d.get("rheology")
    runs = [r for r in rep.get("runout", []) if r.get("solver") == "interFoam" and r.get("status") == "ok"
            and r.get("rheology") == law]
    rows = sorted(d["rows"], key=lambda x: -x["cell_size_m"])
    if not runs or len(rows) < 2:
        return None
    ke = runs[0]["final_ke_J_per_m"]
    this = [x for x in rows if abs(x["final_ke"] - ke) <= 1e-9 * abs(ke)]
    if not this:
        return None
    a, b = rows[-2], rows[-1]

    def rel(x: float, y: float) -> float:
        return (y - x) / y
    ch = {"ke": rel(a["final_ke"], b["final_ke"]), "centroid": rel(a["centroid_travel_m"], b["centroid_travel_m"]),
          "front": rel(a["runout_m"], b["runout_m"])}
    t = this[0]
    return {"rheology": law, "t_end_s": b["t_end_s"], "this_cell_m": t["cell_size_m"],
            "finest_pair_cell_m": [a["cell_size_m"], b["cell_size_m"]], "finest_pair_change": ch,
            "converged": {k: abs(c) < CONVERGED for k, c in ch.items()},
            "this_vs_finest": {"ke": (t["final_ke"] - b["final_ke"]) / b["final_ke"],
                               "centroid": (t["centroid_travel_m"] - b["centroid_travel_m"]) / b["centroid_travel_m"]},
            "finest_vs_sph": {"specific_ke": b["final_specific_ke_difference"],
                              "centroid": b["centroid_travel_difference"]},
            "rows": [{k: x.get(k) for k in ("cell_size_m", "cells", "wall_time_s", "final_ke", "centroid_travel_m",
                                            "runout_m", "final_specific_ke_difference", "centroid_travel_difference")}
                     for x in rows],
            "command": d.get("command")}


def _cap_row(v: dict) -> dict:
    """The columns of runout_cap's row from a perturbation study's spread of one law."""
    f = v["runout_m"]
    return {"median_m": f["median"], "min_m": f["min"], "max_m": f["max"], "runs": f["runs"],
            "range_over_median": f["range_over_median"], "failed_runs": v.get("failed_runs", 0),
            "peak_ke_median_J_per_m": v.get("peak_ke_J_per_m", {}).get("median")}


# ---------------------------------------------------------------- gathering
def gather(scene: dict, scene_yaml_text: str, results: Path, bench: Path | list[Path], report: Path,
           versions: dict | None = None) -> dict:
    """Every number of the page, from the scene's results folder."""
    stages = scene["stages"]
    rep: dict = {"scene": scene["scene"]["name"], "description": scene["scene"].get("description", ""),
                 "stages": stages}
    st = results / "stability"
    failure = _read_json(st / "failure.json")
    if stages["infiltration"] and stages["stability"] and failure is not None:
        rep["fs"] = fs_history(st)
        sched = _read_json(st / "schedule.json") or {}
        rep["status"] = failure["status"]
        rep["message"] = failure.get("message")
        rep["rain_onset_s"] = sched.get("rain_onset_s")
        rep["failure_time_s"] = failure.get("time") if failure["status"] == "failed" else None
        rep["bracket_s"] = sched.get("bracket_s")
    elif stages["stability"] and (st / "dry" / "summary.json").exists():
        dry = json.loads((st / "dry" / "summary.json").read_text())
        rep["status"] = "dry"
        rep["fs"] = {"fs_initial": dry.get("factor_of_safety"),
                     "fs_initial_bishop": dry.get("bishop", {}).get("factor_of_safety"),
                     "fs_min": dry.get("factor_of_safety"), "fs_min_time_s": 0.0,
                     "fs_min_bishop": dry.get("bishop", {}).get("factor_of_safety")}
        rep["message"] = "dry scene: one strength reduction, no time history"
        rep["failure_time_s"] = None
    else:
        rep["status"] = "not_analysed"
        rep["message"] = "the scene turns the stability stage off"
        rep["failure_time_s"] = None
    refs = []
    for r in scene["stability"].get("reported_failures", []):
        e = {"label": r["label"], "time_s": r["time"]}
        if rep["failure_time_s"] is not None:
            e["difference_s"] = rep["failure_time_s"] - r["time"]
        refs.append(e)
    rep["references"] = refs
    transition = _read_json(results / "runout" / "transition.json")
    if rep["status"] == "failed":
        rep["failed_mass"] = failed_mass(scene, failure, transition)
        if stages["runout"] and transition and transition.get("status") == "ok":
            slip = np.asarray(failure["slip_polyline"], float)
            top_i = int(np.argmax(slip[:, 1]))
            top = (float(slip[top_i, 0]), float(slip[top_i, 1]))
            terrain = read_array(results / "runout" / transition["terrain_file"])
            rows = []
            for law in scene["runout"]["rheologies"]:
                d = results / "runout" / f"sph_{law}"
                if (d / "metrics.json").exists():
                    rows.append({"rheology": law, **sph_runout(d, top, terrain)})
                d = results / "runout" / f"foam_{law}"
                if scene["runout"]["interfoam"] and (d / "metrics.json").exists():
                    rows.append({"rheology": law, **foam_runout(d, top, terrain)})
            rep["runout"] = rows
            rep["scarp_top"] = list(top)
            rep["bed_friction_angle_deg"] = transition.get("bed_friction_angle_deg")
    infil = _read_json(results / "infiltration" / "summary.json")
    if infil:
        rep["mass_balance"] = {k: infil.get(k) for k in (
            "rain", "infiltration", "runoff", "drainage", "seepage", "head_inflow",
            "storage_initial", "storage_final", "mass_error_abs_final", "mass_error_final",
            "mass_error_max")}
        rep["mass_balance"]["storage_change"] = infil["storage_final"] - infil["storage_initial"]
    measured = _read_json(report / "measured_vs_model.json")
    if measured:
        rep["measured_vs_model"] = measured
    rep["wall_times"] = wall_times(bench)
    rep["choices"] = choices(scene_yaml_text)
    rep["versions"] = versions if versions is not None else tool_versions()
    rep["figures"] = figures(rep, results, report)
    if rep.get("runout") and any(r.get("solver") == "SPH" for r in rep["runout"]):
        rep["sph_verification"] = sph_verification(report)
        rep["runout_spread"] = runout_spread(rep)
        rep["runout_spacing"] = runout_spacing(rep)
        rep["runout_cap"] = runout_cap(rep)
        rep["interfoam_resolution"] = interfoam_resolution(rep)
        if rep["sph_verification"]:
            rep["figures"] += rep["sph_verification"]["figures"]
    return rep


FIGURES = ("mesh", "theta_contours", "pore_pressure", "sensors", "fs_vs_time", "slip_surface",
           "failure_surface", "runout_snapshots", "runout_deposit", "runout_series",
           "runout_comparison")


def figures(rep: dict, results: Path, report: Path) -> list[str]:
    """The figures of this run, in reading order: those of the failure and the runout only
    when this run failed (a figure left from an earlier run of the scene is not shown)."""
    failed = rep["status"] == "failed"
    comparison = _read_json(report / "runout_comparison.json") or {}
    out = []
    for name in FIGURES:
        if name == "failure_surface" and not failed:
            continue
        if name.startswith("runout_") and not (failed and rep.get("runout")):
            continue
        if name == "runout_comparison" and comparison.get("status") != "ok":
            continue
        if (report / f"{name}.png").exists():
            out.append(f"{name}.png")
    return out


# ---------------------------------------------------------------- writing
def fmt(x, digits: int = 4) -> str:
    """A number as the page prints it (significant digits; '-' for none or NaN)."""
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if isinstance(x, int):
        return str(x)
    if 1e4 <= abs(x) < 1e9:
        return f"{x:.0f}"
    return f"{x:.{digits}g}"


def _t(s: float | None) -> str:
    return "-" if s is None else f"{fmt(s)} s ({s / 60:.1f} min)"


def headline_table(rep: dict) -> tuple[str, list[tuple[str, str]]]:
    """First line of the page and the headline table (quantity, value)."""
    name = rep["scene"]
    fs = rep.get("fs", {})
    rows: list[tuple[str, str]] = []
    if rep["status"] == "failed":
        at = None
        if fs.get("t_s") and rep.get("failure_time_s") is not None:
            k = min(range(len(fs["t_s"])), key=lambda i: abs(fs["t_s"][i] - rep["failure_time_s"]))
            at = fs["fs_ssr"][k]
        first = (f"{name}: FAILED at t = {_t(rep['failure_time_s'])}, F_S there {fmt(at)}"
                 + ("" if rep.get("stages", {}).get("runout", True)
                    else "; runout stage off for this scene (stages.runout: false)"))
    elif rep["status"] == "stable":
        first = (f"{name}: DID NOT FAIL ({rep.get('message') or 'no failure within the simulated period'}); "
                 f"F_S min {fmt(fs.get('fs_min'))} at t = {_t(fs.get('fs_min_time_s'))}")
    elif rep["status"] == "unstable_initially":
        first = f"{name}: UNSTABLE BEFORE ANY RAIN (F_S at t = 0 is {fmt(fs.get('fs_initial'))})"
    elif rep["status"] == "dry":
        first = f"{name}: dry scene, F_S = {fmt(fs.get('fs_initial'))}; no time history, no runout"
    else:
        first = f"{name}: {rep.get('message')}"
    rows.append(("status", rep["status"] + (f" ({rep['message']})" if rep.get("message") else "")))
    if fs:
        rows.append(("F_S at t = 0 (SSR; Bishop)",
                     f"{fmt(fs.get('fs_initial'))}; {fmt(fs.get('fs_initial_bishop'))}"))
        rows.append(("F_S minimum (SSR; Bishop there) and when",
                     f"{fmt(fs.get('fs_min'))}; {fmt(fs.get('fs_min_bishop'))} at t = {_t(fs.get('fs_min_time_s'))}"))
    if rep["status"] == "failed":
        onset = rep.get("rain_onset_s")
        rows.append(("failure time", _t(rep["failure_time_s"])
                     + (f", {(rep['failure_time_s'] - onset) / 60:.1f} min after rain onset" if onset is not None else "")
                     + (f"; bracket {fmt(rep['bracket_s'][0])}-{fmt(rep['bracket_s'][1])} s" if rep.get("bracket_s") else "")))
        for r in rep["references"]:
            rows.append((f"reference: {r['label']}", f"{_t(r['time_s'])}; ours - reference = "
                         f"{r['difference_s'] / 60:+.1f} min"))
        if not rep["references"]:
            rows.append(("references", "none declared (stability.reported_failures)"))
        fm = rep["failed_mass"]
        rows.append(("failed area; mean S", f"{fmt(fm['area_m2'])} m2; {fmt(fm['mean_S'])}"))
        rows.append(("failed mass (in situ; SPH particles)",
                     f"{fmt(fm['mass_in_situ_kg_per_m'])} kg/m; {fmt(fm.get('sph_mass_kg_per_m'))} kg/m"))
        runs = [r for r in rep.get("runout", []) if r.get("status") == "ok"]
        t_sph = max([r["t_end"] for r in runs if r["solver"] == "SPH"], default=0.0)
        for r in runs:
            # a cross-check that ran the sliding phase only is not a runout: say where it stopped
            part = (f"; to t = {fmt(r['t_end'], 3)} s only, the sliding phase"
                    if r["solver"] != "SPH" and r["t_end"] < t_sph * (1 - 1e-6)
                    else f"; stopped at {fmt(r['t_end'], 3)} s" if r.get("stop_reason") == "ke_below_fraction"
                    else f"; to t = {fmt(r['t_end'], 3)} s")
            rows.append((f"runout L, {r['solver']} {r['rheology']}",
                         f"{fmt(r['runout_L_m'])} m (front travel {fmt(r['front_travel_m'])} m, "
                         f"H/L {fmt(r['H_over_L'], 3)}, peak v {fmt(r['peak_velocity_m_s'], 3)} m/s{part})"))
    else:
        for r in rep["references"]:
            rows.append((f"reference: {r['label']}", f"{_t(r['time_s'])} (not reproduced: no failure)"))
        if rep["status"] in ("stable", "unstable_initially", "dry"):
            rows.append(("runout", "skipped: no failure"))
    # the stages that compute (plots and the report itself are in the page's table)
    heavy = [w for w in rep.get("wall_times", []) if not w["rule"].startswith(("plot_", "write_"))]
    if heavy:
        rows.append(("wall time per stage (s)",
                     ", ".join(f"{w['rule']} {fmt(w['wall_s'], 3)}" for w in heavy)
                     + f"; total {fmt(sum(w['wall_s'] for w in heavy), 3)} (summed; stages run two at a time)"))
    return first, rows


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c).replace("|", "/") for c in r) + " |" for r in rows]
    return out


def bed_sentence(phi: float | None) -> str:
    """What the SPH bed of the failed mass is (slidechain/runout/transition.py, BED_FRICTION)."""
    if phi:
        return (f"SPH bed: a Coulomb contact of friction angle {fmt(phi, 3)} deg (tan {fmt(np.tan(np.radians(phi)), 3)}; "
                "runout.bed_friction_angle), the rheology acting inside the mass; interFoam: the rheology at a "
                "no-slip bed.")
    if phi is None:
        return ""
    return "SPH bed: the rheology's own shear through the Navier slip length (runout.bed_friction_angle 0)."


def markdown_medians(v: dict) -> str:
    """The spacing paragraph's clause on the medians of the perturbed runs at the finest pair."""
    m = v["medians"]
    (a, _), (ma, mb), (na, nb), (ra, rb) = m["dx_m"], m["median_m"], m["runs"], m["range_over_median"]
    return (f" in one run each; the medians of {na} / {nb} runs moved by 1 um are {fmt(ma)} / {fmt(mb)} m "
            f"(ranges {100 * ra:.1f} / {100 * rb:.1f} % of them), a change of {100 * m['change']:+.1f} %, so the "
            "median front travel is " + ("" if v["converged"] else "not ") + f"converged within {100 * CONVERGED:g} % "
            f"at dx {fmt(a)} m, and this run (dx {fmt(v['this_dx_m'])} m) is {100 * m['this_vs_finest']:+.1f} % "
            "from the finest median"
            + "".join(f"; the medians of {what} are {' / '.join(fmt(x / scale, 4) for x in m[k])} {unit} "
                      f"({100 * m[ch]:+.1f} %)"
                      for k, ch, what, scale, unit in (
                          ("front5_median_m", "front5_change",
                           "the 5 % front (beyond which 5 % of the particles lie)", 1.0, "m"),
                          ("peak_ke_median_J_per_m", "peak_ke_change", "the peak kinetic energy", 1e6, "MJ/m"))
                      if k in m))


def markdown_runout_spacing(rep: dict) -> str:
    """The report's paragraph on the SPH front travel against the particle spacing (runout_spacing)."""
    conv = rep.get("runout_spacing")
    if not conv:
        return ""
    parts = []
    for law, v in conv.items():
        ran = [x for x in v["rows"] if x["stop_reason"] != "failed"]
        failed = [x for x in v["rows"] if x["stop_reason"] == "failed"]
        a, b = v["finest_pair_dx_m"]
        parts.append(
            f"{law}: {' / '.join(fmt(x['runout_m']) for x in ran)} m at dx "
            f"{' / '.join(fmt(x['dx_m']) for x in ran)} m (wall {' / '.join(fmt(x['wall_time_s'], 3) for x in ran)} s)"
            + (f"; at {', '.join(fmt(x['dx_m']) for x in failed)} m the run failed" if failed else "")
            + f"; from {fmt(a)} to {fmt(b)} m it moves by {100 * v['finest_pair_change']:+.1f} %"
            + (markdown_medians(v) if v.get("medians") else
               ", " + (f"within {100 * CONVERGED:g} %, but one run spreads by "
                       + (f"{100 * v['spread']:.0f} %" if v["spread"] is not None else "an unmeasured amount")
                       + " when its particles are moved by 1 um (above), so the pair shows no convergence"
                       if v["within_spread"] else
                       "so it is " + ("" if v["converged"] else "not ") + f"converged within {100 * CONVERGED:g} %")
               + f", and this run (dx {fmt(v['this_dx_m'])} m) is {100 * v['this_vs_finest']:+.0f} % from the finest"))
    return ("How far the SPH front travel is converged in particle spacing (`benchmarks/ruedlingen_sph_runout.py "
            "--dx`; sph/README.md, \"Pressure floor\"): " + "; ".join(parts) + ".")


def markdown_runout_cap(rep: dict) -> str:
    """The report's paragraph on the SPH front travel against the viscosity cap (runout_cap)."""
    caps = rep.get("runout_cap")
    if not caps:
        return ""
    parts = []
    for law, v in caps.items():
        rows = v["rows"]
        ranges = " / ".join(f"{100 * x['range_over_median']:.1f}" for x in rows)
        kes = " / ".join(fmt(x["peak_ke_median_J_per_m"] / 1e6, 3) if x["peak_ke_median_J_per_m"] else "-"
                         for x in rows)
        cap_list = " / ".join(f"{x['cap_Pa_s']:.0e}" for x in rows)
        parts.append(
            f"{law}: medians of {' / '.join(str(x['runs']) for x in rows)} runs moved by 1 um "
            f"{' / '.join(fmt(x['median_m']) for x in rows)} m (ranges {ranges} % of them; peak KE medians "
            f"{kes} MJ/m) at caps {cap_list} Pa s, dx {fmt(v['dx_m'])} m, {v.get('viscosity_mean', 'arithmetic')} "
            "pair viscosity; at most "
            f"{100 * v['largest_change']:.1f} % from the median at this run's cap ({v['cap_Pa_s']:.0e} Pa s), so "
            "the median front travel is " + ("" if v["converged"] else "not ")
            + f"converged within {100 * CONVERGED:g} % in the cap")
    return ("How far the SPH front travel depends on the viscosity cap of the law (runout.viscosity_cap, "
            "mu -> infinity as I -> 0; `benchmarks/ruedlingen_sph_runout.py --perturb 4 --cap`; sph/README.md, "
            "\"The viscosity cap of the power law\"): " + "; ".join(parts) + ".")


def _converged_clause(conv: dict) -> str:
    """'the kinetic energy and the centroid travel are converged within 2 %, the front not' from
    {"ke": True, "centroid": True, "front": False}."""
    names = {"ke": "the kinetic energy", "centroid": "the centroid travel", "front": "the front"}

    def join(keys: list[str]) -> str:
        words = [names[k] for k in keys]
        return words[0] if len(words) == 1 else ", ".join(words[:-1]) + " and " + words[-1]
    yes = [k for k in names if conv.get(k)]
    no = [k for k in names if k in conv and not conv[k]]
    within = f"converged within {100 * CONVERGED:g} %"
    if not no:
        return f"all three are {within}"
    if not yes:
        return f"none of the three is {within}"
    return f"{join(yes)} {'is' if len(yes) == 1 else 'are'} {within}, {join(no)} not"


def markdown_interfoam_resolution(rep: dict) -> str:
    """The report's paragraph on the interFoam cross-check against its cell size (interfoam_resolution)."""
    v = rep.get("interfoam_resolution")
    if not v:
        return ""
    rows, ch, (a, b) = v["rows"], v["finest_pair_change"], v["finest_pair_cell_m"]

    def j(key: str, scale: float = 1.0, digits: int = 4) -> str:
        return " / ".join(fmt(x[key] / scale, digits) for x in rows)
    walls = " / ".join(f"{x['wall_time_s']:.0f}" for x in rows)
    return (f"How far the interFoam cross-check is converged in cell size (`benchmarks/interfoam_runout_resolution.py`; "
            f"openfoam_case/README.md; {v['rheology']}, at {fmt(v['t_end_s'])} s): kinetic energy {j('final_ke', 1e6, 3)} MJ/m, "
            f"centroid travel {j('centroid_travel_m', 1.0, 3)} m, front travel {j('runout_m', 1.0, 3)} m at cells "
            f"{j('cell_size_m')} m (wall {walls} s); from {fmt(a)} to {fmt(b)} m the kinetic energy moves by "
            f"{100 * ch['ke']:+.1f} %, the centroid travel by {100 * ch['centroid']:+.1f} % and the front by "
            f"{100 * ch['front']:+.1f} %, so " + _converged_clause(v["converged"])
            + f"; this run ({fmt(v['this_cell_m'])} m cells) is {100 * v['this_vs_finest']['ke']:+.0f} % in kinetic energy and "
            f"{100 * v['this_vs_finest']['centroid']:+.0f} % in centroid travel from the finest, and the finest differs from "
            f"the SPH by {100 * v['finest_vs_sph']['specific_ke']:+.1f} % in kinetic energy per unit mass and "
            f"{100 * v['finest_vs_sph']['centroid']:+.1f} % in centroid travel.")


def markdown(rep: dict) -> str:
    first, rows = headline_table(rep)
    md = [f"# {first}", "", rep["description"], ""]
    md += _table(["quantity", "value"], [list(r) for r in rows]) + [""]
    if rep["status"] == "failed" and rep.get("runout"):
        md += ["## Runout per rheology and solver", "",
               "Runout L: top of the scarp (upper exit of the slip surface, "
               f"x = {fmt(rep['scarp_top'][0])} m, y = {fmt(rep['scarp_top'][1])} m) to the front "
               "tip at the end, horizontally. Travel angle (fahrboeschung) H/L: drop from the top "
               "of the scarp to the front tip (on the post-failure terrain) over that distance; "
               "the centroid's H/L beside it. Stop time: KE below "
               f"{100 * STOP_FRACTION:g} % of its peak to the end ('-': still moving at the end). "
               + bed_sentence(rep.get("bed_friction_angle_deg")), ""]
        hdr = ["solver", "rheology", "runout L (m)", "front travel (m)", "centroid travel (m)",
               "peak KE (J/m) at t (s)", "peak v (m/s) at t (s)", "H/L scarp-tip (deg)",
               "H/L centroid", "stop time (s)", "t end (s)", "mass error", "lost", "wall (s)"]
        body = []
        for r in rep["runout"]:
            if r.get("status") != "ok":
                body.append([r.get("solver", "?"), r["rheology"], f"{r.get('status')}: {r.get('reason')}"]
                            + ["-"] * (len(hdr) - 3))
                continue
            far = (f" (farthest particle {fmt(r['farthest_particle_L_m'])})"
                   if "farthest_particle_L_m" in r else "")
            body.append([r["solver"], r["rheology"], fmt(r["runout_L_m"]) + far, fmt(r["front_travel_m"]),
                         fmt(r["centroid_travel_m"]),
                         f"{fmt(r['peak_ke_J_per_m'])} at {fmt(r['peak_ke_time_s'], 3)}",
                         f"{fmt(r['peak_velocity_m_s'], 3)} at {fmt(r['peak_velocity_time_s'], 3)} "
                         f"({r['velocity_sampled_at']})",
                         f"{fmt(r['H_over_L'], 3)} ({fmt(r['travel_angle_deg'], 3)})",
                         fmt(r["centroid_H_over_L"], 3), fmt(r["stop_time_s"]), fmt(r["t_end"]),
                         f"{fmt(r['mass_error'], 2)} ({r['mass_error_note']})",
                         f"{fmt(r['lost'])} {r['lost_unit']} ({100 * r['lost_fraction']:.2g} %)",
                         fmt(r["wall_time_s"], 3)])
        md += _table(hdr, body) + [""]
        thin = [r for r in rep["runout"] if r.get("status") == "ok" and "thin_particle_fraction" in r]
        if thin:
            md += [f"How far the SPH deposit is resolved: the share of the particles that lie where the "
                   f"deposit is at most {thin[0]['thin_layers']} particle spacings thick "
                   f"({fmt(thin[0]['thin_layers'] * thin[0]['dx_m'], 3)} m), with the length of bed "
                   "it covers: " + "; ".join(
                       f"{r['rheology']}: {100 * r['thin_particle_fraction']:.0f} % over "
                       f"{fmt(r['thin_length_m'], 3)} m of the {fmt(r['deposit_length_m'], 3)} m the "
                       f"particles occupy (thickest {fmt(r['deposit_max_thickness_m'], 3)} m)" for r in thin)
                   + ". Such a sheet has no velocity profile over its depth and carries no SPH pressure: "
                   + ("the bed's Coulomb friction brakes it, not the rheology (sph/README.md, \"Bed friction\")."
                      if rep.get("bed_friction_angle_deg") else
                      "a law of I sees there only its pressure floor (by default the weight of half a "
                      "particle layer, runout.pressure_floor), so its basal friction, and so how far the "
                      "front runs, hang on the spacing more than the body's do (sph/README.md, \"Pressure floor\")."), ""]
        stops = [r for r in rep["runout"] if r.get("status") == "ok" and r.get("at_stop")]
        if stops:
            md += [f"What was still moving when the SPH run stopped (last frame; faster than "
                   f"{fmt(stops[0]['at_stop']['rest_speed_m_s'])} m/s): " + "; ".join(
                       f"{r['rheology']}: {100 * a['moving_share']:.1f} % of the particles (up to "
                       f"{fmt(a['fastest_m_s'], 3)} m/s) with {100 * a['moving_ke_share']:.0f} % of the "
                       f"kinetic energy left, the front tip moving at {fmt(a['front_speed_m_s'], 3)} m/s over "
                       f"the last {fmt(a['front_speed_window_s'])} s"
                       + (f"; the deposit at rest (the other particles) has its front tip "
                          f"{fmt(a['rest_front_travel_m'])} m from the initial one (front travel "
                          f"{fmt(r['front_travel_m'])} m)" if "rest_front_travel_m" in a else "")
                       for r in stops for a in [r["at_stop"]])
                   + ". The kinetic-energy stop (below " f"{100 * STOP_FRACTION:g} % of the peak) can come "
                   "while a few particles still glide; where they carry the front tip, the front travel "
                   "is theirs, not the deposit's (issue 14).", ""]
        spread = rep.get("runout_spread")
        if spread:
            md += ["How far the SPH front travel is a number: the same failed mass run again with every "
                   "particle moved by +-1 um (`benchmarks/ruedlingen_sph_runout.py --perturb`; sph/README.md, "
                   "\"Sensitivity to the last digit\"): " + "; ".join(
                       f"{law}: {v['failed_runs']} of {v['failed_runs'] + v['runout_m']['runs']} runs blew up, "
                       f"front travel of the others median {fmt(v['runout_m']['median'])} m, range "
                       f"{fmt(v['runout_m']['min'])}-{fmt(v['runout_m']['max'])} m "
                       f"({100 * v['runout_m']['range_over_median']:.0f} % of the median), peak KE range "
                       f"{100 * v['peak_ke_J_per_m']['range_over_median']:.1f} %"
                       for law, v in spread.items()) + ".", ""]
        for para in (markdown_runout_spacing(rep), markdown_runout_cap(rep), markdown_interfoam_resolution(rep)):
            if para:
                md += [para, ""]
    if rep["status"] == "failed":
        fm = rep["failed_mass"]
        md += ["## Failed mass", ""]
        md += _table(["quantity", "value"], [
            ["material", fm["material"]], ["area", f"{fmt(fm['area_m2'])} m2"],
            ["mean S; mean theta", f"{fmt(fm['mean_S'])}; {fmt(fm['mean_theta'])}"],
            ["mass per metre, in situ (dry density + theta rho_w)", f"{fmt(fm['mass_in_situ_kg_per_m'])} kg/m"],
            ["SPH particles; their mass (eq. 16); area kept",
             f"{fmt(fm.get('sph_particles'))}; {fmt(fm.get('sph_mass_kg_per_m'))} kg/m; "
             f"{fmt(100 * fm['sph_area_fraction_kept'], 3) if 'sph_area_fraction_kept' in fm else '-'} %"],
            ["mean pore pressure; saturated fraction",
             f"{fmt(fm['mean_pore_pressure_Pa'])} Pa; {fmt(fm['saturated_area_fraction'])}"]]) + [""]
    if rep.get("mass_balance"):
        mb = rep["mass_balance"]
        md += ["## Infiltration mass balance (m3 per metre of width)", ""]
        md += _table(["rain", "infiltration", "runoff", "drainage", "seepage", "storage change",
                      "error (abs; relative; max relative)"],
                     [[fmt(mb["rain"]), fmt(mb["infiltration"]), fmt(mb["runoff"]), fmt(mb["drainage"]),
                       fmt(mb["seepage"]), fmt(mb["storage_change"]),
                       f"{fmt(mb['mass_error_abs_final'], 3)}; {fmt(mb['mass_error_final'], 3)}; "
                       f"{fmt(mb['mass_error_max'], 3)}"]]) + [""]
    if rep.get("measured_vs_model"):
        md += ["## Sensors against the measurements the scene declares (model - measured)", ""]
        md += _table(["sensor", "quantity", "measured", "points", "RMS", "mean"],
                     [[m["sensor"], m["quantity"], m["label"],
                       f"{m['points']}" + (f" (+{m['points_outside_model_period']} outside the modelled period)"
                                           if m["points_outside_model_period"] else ""),
                       f"{fmt(m['rms'], 3)} {m['unit']}", f"{fmt(m['mean_difference'], 3)} {m['unit']}"]
                      for m in rep["measured_vs_model"]]) + [""]
    if rep["references"]:
        md += ["## Failure time against the references the scene declares", ""]
        md += _table(["reference", "time", "ours - reference (min)"],
                     [[r["label"], _t(r["time_s"]),
                       f"{r['difference_s'] / 60:+.1f}" if "difference_s" in r else "no failure"]
                      for r in rep["references"]]) + [""]
    ver = rep.get("sph_verification")
    if ver:
        c = ver["case"]
        md += ["## How far the SPH solver can be trusted: granular column collapses", "",
               "Stored results of `benchmarks/sph_column_collapse.py` and `benchmarks/sph_granular_collapse.py` "
               "(sph/README.md, \"Column collapse\"). Saturated column of the seed paper's Sec. 3.3 "
               f"(L0 {fmt(c['L0_m'])} m, H0 {fmt(c['H0_m'])} m, dx {fmt(c['dx_m'])} m, slip length "
               f"{fmt(c['slip_length_m'])} m): the front (m from the wall) at the paper's profile times.", ""]
        times = ver["saturated"][0]["times_s"]
        md += _table(["rheology"] + [f"front at {fmt(t, 3)} s" for t in times]
                     + ["final X_inf (m)", "stopped at (s)", "peak KE (J/m)"],
                     [[r["rheology"]] + [fmt(x, 3) for x in r["fronts_m"]]
                      + [fmt(r["runout_X_inf_m"], 3), f"{fmt(r['t_end_s'], 3)} ({r['stop_reason']})",
                         fmt(r["peak_ke_J_per_m"], 3)] for r in ver["saturated"]]) + [""]
        md += ["Dry mu(I) columns (Jop et al. 2006 glass beads, rough floor): runout (L_inf - L0)/L0 "
               "against the published laws (sources and their caveats in the README), stop time over "
               "sqrt(H0/g), undisturbed plateau.", ""]
        md += _table(["a = H0/L0", "(L_inf - L0)/L0"] + [f"law {v}" for v in ver["references"].values()]
                     + ["stop / sqrt(H0/g)", "plateau / L0"],
                     [[fmt(r["a"]), fmt(r["runout_norm"], 3)]
                      + [f"{fmt(r[k], 3)} ({100 * (r['runout_norm'] / r[k] - 1):+.0f} %)" for k in ver["references"]]
                      + [fmt(r["t_stop_over_tau"], 3), fmt(r["plateau_over_L0"], 2)] for r in ver["dry"]]) + [""]
        md += ["Regularisation varied 10x, and resolution (particles=N), change of the runout: " + "; ".join(
            f"{k} {v:+.1f} %" for k, v in ver["sensitivity"].items()) + ".", ""]
    md += ["## Wall time per stage", ""]
    md += _table(["rule", "wall (s)", "peak memory (MB)"],
                 [[w["rule"], fmt(w["wall_s"], 3), fmt(w["max_rss_MB"], 3)] for w in rep["wall_times"]]
                 + [["total", fmt(sum(w["wall_s"] for w in rep["wall_times"]), 3), ""]]) + [""]
    md += ["## Choices the scene made where its sources are silent", ""]
    md += ([f"- {c}" for c in rep["choices"]] or ["- none written in the scene file (no `# CHOICE` comment)"]) + [""]
    md += ["## Tool versions", ""]
    md += _table(["tool", "version"], [[k, v] for k, v in rep["versions"].items()]) + [""]
    md += ["## Figures", ""]
    for f in rep["figures"]:
        md += [f"- [{f}]({f})", "", f"![{f}]({f})", ""]
    return "\n".join(md) + "\n"


def _inline(text: str) -> str:
    t = html.escape(text)
    t = re.sub(r"`([^`]+)`", r"<code>\1</code>", t)
    return re.sub(r"\[([^\]]+)\]\(([^)]+)\)", r'<a href="#fig-\2">\1</a>', t)


def to_html(md: str, report: Path, title: str) -> str:
    """The page as one HTML file: the markdown subset markdown() writes, figures embedded."""
    out = ["<!DOCTYPE html>", "<html><head><meta charset=\"utf-8\">",
           f"<title>{html.escape(title)}</title>",
           "<style>body{font-family:sans-serif;max-width:1100px;margin:1em auto;padding:0 1em}"
           "table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #bbb;padding:2px 6px;"
           "font-size:90%;text-align:left}img{max-width:100%}h1{font-size:150%}</style>",
           "</head><body>"]
    lines = md.splitlines()
    i = 0
    while i < len(lines):
        line = lines[i]
        if line.startswith("|"):
            block = []
            while i < len(lines) and lines[i].startswith("|"):
                block.append([c.strip() for c in lines[i].strip().strip("|").split("|")])
                i += 1
            out.append("<table>")
            out.append("<tr>" + "".join(f"<th>{_inline(c)}</th>" for c in block[0]) + "</tr>")
            for r in block[2:]:
                out.append("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>")
            out.append("</table>")
            continue
        m = re.match(r"!\[([^\]]*)\]\(([^)]+)\)$", line)
        if m:
            png = report / m.group(2)
            data = base64.b64encode(png.read_bytes()).decode("ascii")
            out.append(f'<figure id="fig-{html.escape(m.group(2))}"><img alt="{html.escape(m.group(1))}" '
                       f'src="data:image/png;base64,{data}"><figcaption>{html.escape(m.group(1))}'
                       "</figcaption></figure>")
        elif line.startswith("## "):
            out.append(f"<h2>{_inline(line[3:])}</h2>")
        elif line.startswith("# "):
            out.append(f"<h1>{_inline(line[2:])}</h1>")
        elif line.startswith("- "):
            out.append(f"<ul><li>{_inline(line[2:])}</li></ul>")
        elif line.strip():
            out.append(f"<p>{_inline(line)}</p>")
        i += 1
    out.append("</body></html>")
    return "\n".join(out) + "\n"


def write(scene: dict, scene_yaml: Path, results: Path, bench: Path | list[Path], report: Path,
          versions: dict | None = None) -> dict:
    report.mkdir(parents=True, exist_ok=True)
    rep = gather(scene, scene_yaml.read_text(), results, bench, report, versions)
    (report / "summary.json").write_text(json.dumps(rep, indent=2, default=float) + "\n")
    md = markdown(rep)
    (report / "summary.md").write_text(md)
    (report / "summary.html").write_text(to_html(md, report, f"slidechain: {rep['scene']}"))
    return rep


def headline_text(md: str) -> str:
    """The first line and the first table of summary.md (what `make run` prints)."""
    lines = md.splitlines()
    out = [lines[0].lstrip("# ")]
    k = next((i for i, l in enumerate(lines) if l.startswith("|")), None)
    if k is not None:
        while k < len(lines) and lines[k].startswith("|"):
            out.append(lines[k])
            k += 1
    return "\n".join(out)


def print_headline(scene_file: Path | None) -> int:
    path = scene_file or sc.scene_file_from({}, [], os.environ)
    name = sc.load_scene(path)["scene"]["name"]
    md = ROOT / "results" / name / "report" / "summary.md"
    if not md.exists():
        raise FileNotFoundError(2, "missing (the run did not reach the report)", str(md))
    print(headline_text(md.read_text()))
    print(f"full report: {md.relative_to(ROOT)} and summary.html")
    return 0
