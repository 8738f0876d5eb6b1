"""Propagation cross-check with OpenFOAM interFoam (mesh-based, Eulerian) for one rheology.

The same failed mass, terrain, bulk density, saturation and rheology as the SPH run
(slidechain/runout/transition.py), on a finite-volume mesh, through the viscosity library
`slidechainRheology` (openfoam_case/viscosity; the same law definitions as the SPH solver and
slidechain/runout/rheology.py).

Case (copied from openfoam_case/template, entries set with foamDictionary):
- Mesh: square cells of size h = runout.interfoam_cell_size (default 0: particle_spacing, the SPH
  spacing), one cell thick (2D), over the part of the section downslope of the failed mass and
  H behind it (material does not travel upslope), from the terrain's lowest point there to H
  above the highest point of terrain and failed mass, H = 2 x the failed mass's largest thickness above
  the terrain + 4 h; the cells whose centre lies below the post-failure terrain (terrain.csv)
  are removed (subsetMesh), so the bed is a staircase of cell faces. Why not a terrain-following
  mesh: on its slanted cells interFoam's gravity/density-jump balance is not exact and the air
  beside a dense block at rest accelerated to 40 m/s within three steps of 1e-5 s (measured on
  a 34 deg slope, also with non-orthogonal correctors and limited schemes); the orthogonal
  staircase mesh has no such spurious current. Patches: ``bed`` (the terrain, no-slip: the
  SPH's Navier slip length, 0.009 m by default, is a fifth of a cell and is not resolved),
  ``atmosphere`` (the top and the two ends: material may leave; totalPressure),
  ``frontAndBack`` (empty).
- Initial fields: alpha.slide = 1 in the cells whose centre lies in the failed polygon
  (stability/failure.json), S = the saturation of the nearest SPH particle (particles.csv),
  carried by the template's scalarTransport function object.
- slide phase: rho = the particles' mean bulk density of eq. 16 (interFoam has one density per
  phase; the SPH gives each particle its own), rheology law and coefficients from the SPH case,
  except the pressure floor of the laws of I: the library's 10 Pa, not the SPH's layer weight
  (transition.py, PRESSURE_FLOOR), unless runout.pressure_floor sets one for both.
- Run to runout.interfoam_end_time when set (transition.json ``interfoam_end_time_s``: the
  sliding phase only), else to the SPH case's end time (adaptive time step, maxCo 0.5), fields
  written 20 times.

Outputs (``runout/foam_<rheology>/``): the case (``case/``, logs ``case/log.*``), ``series.csv``
(t, kinetic_energy = sum 0.5 rho alpha |U|^2 V per metre, front, volume of slide per metre,
centroid of the slide),
``deposit.csv`` (x, thickness = sum of alpha V per x bin / bin width at the end), and
``metrics.json`` with the SPH's keys where they mean the same (t_end, front_initial, front_final,
runout, final_ke, peak_ke, wall_time_s) plus cells, steps, volume_initial/final, volume_out (left
through the top or the open ends of the mesh: the template's ``outflow`` function object) and
volume_change = (final + out - initial) / initial, the mass-balance error. A scene that did
not fail gets ``{"status": "skipped"}``. A tool failure or a NaN (FoamError), or a mass-balance error above VOLUME_TOLERANCE, exits 1 and writes no
metrics.json.

Entry: ``python -m slidechain run_interfoam TRANSITION_JSON RHEOLOGY OUTDIR SCENE_JSON FAILURE_JSON``
(the rule passes the scene record and the failure, its declared inputs; nothing is read by a
path relative to another file).
"""
from __future__ import annotations

import csv
import json
import re
import time
from pathlib import Path

import numpy as np

from slidechain.core.tables import read_array
from slidechain.runout.interfoam import case as fc
from slidechain.runout.interfoam import io as foam_io
from slidechain.core.tools import apply_env
from slidechain.core.geometry import inside_polygon
from slidechain.core.physics import bulk_density
from slidechain.runout.transition import SCALED_COEFFS, interfoam_pressure_floor

WRITES = 20               # field writes over the run

# The face viscosity of the momentum equation's laplacian(rho nuEff, U): "linear" (the template's
# default, the mean of the two cells) or "harmonic" (bounded by twice the smaller cell's: where a
# plug at the viscosity cap meets a sheared layer; sph/README.md, "The viscosity cap", the same
# choice as the SPH's viscosity_mean).
FACE_VISCOSITY = "linear"
VOLUME_TOLERANCE = 1e-2   # mass-balance error (final + out - initial) / initial that counts as a breach


def box_mesh(x0: float, x1: float, y0: float, y1: float, h: float) -> str:
    """blockMeshDict text of the rectangle [x0, x1] x [y0, y1], x1 and y1 raised to whole
    cells, in square cells of size h (one cell thick; the cell faces lie on x0 + k h, y0 + k h
    whatever the extent); the bottom is ``bed``, the top and the two ends ``atmosphere``."""
    nx, ny = max(int(np.ceil((x1 - x0) / h - 1e-9)), 1), max(int(np.ceil((y1 - y0) / h - 1e-9)), 1)
    x1, y1 = x0 + nx * h, y0 + ny * h
    text = ("FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }\n"
            "// written by slidechain/runout/interfoam/run.py; cells below the terrain are removed by subsetMesh\n"
            f"vertices ( ({x0!r} {y0!r} 0) ({x1!r} {y0!r} 0) ({x1!r} {y1!r} 0) ({x0!r} {y1!r} 0)\n"
            f"           ({x0!r} {y0!r} {h!r}) ({x1!r} {y0!r} {h!r}) ({x1!r} {y1!r} {h!r}) ({x0!r} {y1!r} {h!r}) );\n"
            f"blocks ( hex (0 1 2 3 4 5 6 7) ({nx} {ny} 1) simpleGrading (1 1 1) );\n"
            "boundary\n(\n"
            "    bed { type wall; faces ((0 1 5 4)); }\n"
            "    atmosphere { type patch; faces ((3 7 6 2) (0 4 7 3) (1 2 6 5)); }\n"
            "    frontAndBack { type empty; faces ((0 3 2 1) (4 5 6 7)); }\n"
            ");\n")
    return text


def write_cell_set(case: Path, name: str, cells: np.ndarray) -> None:
    """A cellSet file (constant/polyMesh/sets/NAME) listing the given cell labels."""
    d = case / "constant" / "polyMesh" / "sets"
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_text(
        "FoamFile { version 2.0; format ascii; class cellSet; location \"constant/polyMesh/sets\"; "
        f"object {name}; }}\n{len(cells)}\n(\n" + "\n".join(str(int(c)) for c in cells) + "\n)\n")


def write_internal(path: Path, values: np.ndarray) -> None:
    """Replace the uniform internalField of an ASCII field file by a nonuniform scalar list."""
    text = path.read_text()
    body = "internalField nonuniform List<scalar>\n%d\n(\n%s\n);" % (
        len(values), "\n".join(f"{v:.10g}" for v in values))
    new, k = re.subn(r"internalField\s+uniform\s+[^;]+;", lambda _: body, text, count=1)
    if k != 1:
        raise fc.FoamError(f"{path}: no uniform internalField to replace")
    path.write_text(new)


def mass_thickness(poly: np.ndarray, terrain: np.ndarray) -> float:
    """Largest vertical thickness of the failed polygon above the post-failure terrain."""
    xs = np.linspace(poly[:, 0].min(), poly[:, 0].max(), 200)
    top = np.full(xs.shape, -np.inf)
    for (xa, ya), (xb, yb) in zip(poly, np.roll(poly, -1, axis=0)):
        if xa == xb:
            continue
        t = (xs - xa) / (xb - xa)
        ok = (t >= 0) & (t <= 1)
        top[ok] = np.maximum(top[ok], ya + t[ok] * (yb - ya))
    return float(np.max(top - np.interp(xs, terrain[:, 0], terrain[:, 1])))


def outflow_history(case: Path) -> tuple[np.ndarray, np.ndarray]:
    """(t, slide volume that left through the atmosphere patch by t) (m3 for the one-cell-deep
    mesh): the time integral of the template's ``outflow`` function object (sum of
    alphaPhi0.slide over the patch, every time step)."""
    dat = case / "postProcessing" / "outflow" / "0" / "surfaceFieldValue.dat"
    data = np.loadtxt(dat, comments="#", ndmin=2)
    t, q = data[:, 0], data[:, 1]
    return t, np.cumsum(q * np.diff(np.concatenate([[0.0], t])))



def prepare(transition: Path, rheology: str, outdir: Path, scene_path: Path,
            failure_path: Path) -> tuple[Path, dict]:
    """The interFoam case of one rheology from the transition's case, the scene record and the
    failure it reads (each given: the rule declares them, nothing is found by relative path)."""
    rec = json.loads(transition.read_text())
    case_file = transition.parent / rec["cases"][rheology]
    rdir = case_file.parent   # the case names its particles and terrain relative to itself
    spec = json.loads(case_file.read_text())
    failure = json.loads(failure_path.read_text())
    scene = json.loads(scene_path.read_text())
    terrain = read_array(rdir / spec["walls"]["terrain"])
    parts = read_array(rdir / spec["particles"])
    poly = np.asarray(failure["failed_polygon"], float)
    if np.any(np.diff(terrain[:, 0]) <= 0):
        i = int(np.flatnonzero(np.diff(terrain[:, 0]) <= 0)[0])
        raise ValueError(f"{rdir / spec['walls']['terrain']}: x does not increase at row {i + 2} "
                         f"(x = {terrain[i + 1, 0]:.6g} after {terrain[i, 0]:.6g}); the interFoam "
                         "mesh needs the terrain as a graph y(x)")
    h = float(scene["runout"].get("interfoam_cell_size") or spec["dx"])
    H = 2.0 * mass_thickness(poly, terrain) + 4.0 * h
    sec = scene["section"]
    # the mesh covers the section downslope of the mass, and H behind its upper end (material
    # does not travel upslope): x_left .. max x + H for a mass moving towards -x
    if spec["output"]["front_direction"] == "-x":
        x0, x1 = float(sec["x_left"]), min(float(sec["x_right"]), float(poly[:, 0].max()) + H)
    else:
        x0, x1 = max(float(sec["x_left"]), float(poly[:, 0].min()) - H), float(sec["x_right"])
    # the SPH case scales densities and stresses by mass_scale (slidechain/runout/transition.py: its
    # particles carry the polygon's mass); the interFoam slide fills the polygon: true values
    scale = float(rec.get("mass_scale", 1.0))
    dens = spec["density"]
    rho_b = bulk_density(parts[:, 2], dens["porosity"], dens["rho_p"] / scale)
    rho = float(np.mean(rho_b))
    # runout.interfoam_end_time (transition.json), else the SPH case's end time
    end = float(rec.get("interfoam_end_time_s") or spec["end_time"])
    coeffs = {f"slide/slidechainRheologyCoeffs/{k}": repr(float(v) / scale if k in SCALED_COEFFS else float(v))
              for k, v in spec["rheology_coeffs"].items()}
    if "p_min" in spec["rheology_coeffs"]:
        # the SPH's layer floor does not carry over: a cell-centred pressure holds the weight above
        # the cell's centre (transition.py, PRESSURE_FLOOR); runout.pressure_floor > 0 is for both
        coeffs["slide/slidechainRheologyCoeffs/p_min"] = repr(interfoam_pressure_floor(scene["runout"]))
    settings = {
        "system/controlDict": {"endTime": repr(end), "writeInterval": repr(end / WRITES),
                               "maxDeltaT": "1e-3"},
        "constant/transportProperties": {"slide/rho": repr(rho),
                                         "slide/slidechainRheologyCoeffs/law": rheology, **coeffs},
        "system/fvSchemes": {"laplacianSchemes/laplacian((rho*nuEff),U)": f"Gauss {FACE_VISCOSITY} corrected"},
    }
    case = fc.prepare(outdir / "case", settings)
    tx = np.linspace(x0, x1, 400)
    ty = np.interp(tx, terrain[:, 0], terrain[:, 1])
    y0 = float(ty.min())
    y1 = float(max(ty.max(), poly[:, 1].max())) + H
    (case / "system" / "blockMeshDict").write_text(box_mesh(x0, x1, y0, y1, h))
    fc.run_foam(case, "blockMesh")
    fc.run_foam(case, "postProcess", "-func", "writeCellCentres", "-time", "0")
    c0 = foam_io.read_internal_field(case / "0" / "C")
    keep = np.flatnonzero(c0[:, 1] > np.interp(c0[:, 0], terrain[:, 0], terrain[:, 1]))
    for f in ("C", "Cx", "Cy", "Cz"):
        (case / "0" / f).unlink()
    write_cell_set(case, "aboveTerrain", keep)
    fc.run_foam(case, "subsetMesh", "aboveTerrain", "-patch", "bed", "-overwrite")
    fc.run_foam(case, "postProcess", "-func", "writeCellCentres", "-time", "0")
    fc.run_foam(case, "postProcess", "-func", "writeCellVolumes", "-time", "0")
    ncells = len(keep)
    cx = foam_io.read_internal_field(case / "0" / "C")
    alpha = inside_polygon(cx[:, :2], poly).astype(float)
    if alpha.sum() == 0:
        raise ValueError(f"no cell centre of the {h} m mesh lies in the failed polygon")
    from scipy.spatial import cKDTree
    S = parts[cKDTree(parts[:, :2]).query(cx[:, :2])[1], 2]   # the nearest particle's saturation
    write_internal(case / "0" / "alpha.slide", alpha)
    write_internal(case / "0" / "S", S)
    info = {"cells": ncells, "air_above_m": H, "cell_size_m": h, "rho_slide": rho,
            "front_direction": spec["output"]["front_direction"],
            "front_mass_fraction": float(spec["output"].get("front_mass_fraction", 0.0))}
    return case, info


def mass_front(a: np.ndarray, V: np.ndarray, x: np.ndarray, direction: str, fraction: float,
               gone: float = 0.0) -> float:
    """The x beyond which `fraction` of the slide (alpha V per cell) lies along `direction`, as the
    SPH's front (slidechain/runout/transition.py FRONT_MASS_FRACTION); ``gone``: the volume that already
    left the mesh, counted beyond the front as the SPH counts the particles that left its domain.
    Fraction 0: the outermost cell centre with alpha > 0.5. NaN when there is no slide."""
    sgn = -1.0 if direction == "-x" else 1.0
    if fraction <= 0:
        wet = a > 0.5
        return float(x[wet].min() if sgn < 0 else x[wet].max()) if wet.any() else float("nan")
    av = a * V
    total = float(np.sum(av)) + gone
    if not np.sum(av) > 0:
        return float("nan")
    order = np.argsort(-sgn * x, kind="stable")      # farthest first
    beyond = gone + np.cumsum(av[order])
    if gone > fraction * total:
        return float(x[order[0]])
    return float(x[order[int(np.searchsorted(beyond, fraction * total, side="right"))]])


def run(transition: Path, rheology: str, outdir: Path, scene: Path, failure: Path) -> dict:
    rec = json.loads(transition.read_text())
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    # an earlier run's results go first (the case folder is replaced by foam_case.prepare):
    # compare_runout reads metrics.json, series.csv and deposit.csv, all from this run
    for name in ("metrics.json", "series.csv", "deposit.csv"):
        (outdir / name).unlink(missing_ok=True)
    if rec["status"] != "ok":
        m = {"status": "skipped", "reason": rec.get("message", rec["status"])}
        (outdir / "metrics.json").write_text(json.dumps(m, indent=2) + "\n")
        return m
    if rheology not in rec["cases"]:
        raise ValueError(f"{transition}: no case for rheology {rheology!r} (have {', '.join(rec['cases'])})")
    if not fc.LIBRARY.exists():
        raise FileNotFoundError(f"{fc.LIBRARY} is missing: run `make setup` (tools/build_openfoam_lib.sh)")
    apply_env()
    t0 = time.perf_counter()
    case, info = prepare(transition, rheology, outdir, scene, failure)
    t1 = time.perf_counter()
    fc.run_foam(case, "interFoam")
    wall = time.perf_counter() - t1
    C = foam_io.read_internal_field(case / "0" / "C")
    # V is written `uniform` when every cell has the same volume (a staircase of whole cells)
    V = foam_io.read_internal_field(case / "0" / "V", len(C))
    depth = info["cell_size_m"]                     # the 2D mesh is one cell deep: per metre = / depth
    rows = []
    t_out, v_out = outflow_history(case)
    for name in ["0"] + fc.time_dirs(case):
        a = foam_io.read_internal_field(case / name / "alpha.slide", len(V))
        U = (foam_io.read_internal_field(case / name / "U", len(V)) if name != "0" else np.zeros((len(V), 3)))
        k = int(np.searchsorted(t_out, float(name) * (1 + 1e-9), side="right"))
        gone = float(v_out[k - 1]) if k > 0 else 0.0
        front = mass_front(a, V, C[:, 0], info["front_direction"], info["front_mass_fraction"], gone)
        ke = float(np.sum(0.5 * info["rho_slide"] * a * np.sum(U ** 2, axis=1) * V)) / depth
        av = a * V
        rows.append({"t": float(name), "kinetic_energy": ke, "front": front,
                     "volume_m2": float(np.sum(av)) / depth,
                     "centroid_x": float(np.sum(av * C[:, 0]) / np.sum(av)),
                     "centroid_y": float(np.sum(av * C[:, 1]) / np.sum(av))})
    vol0, vol1 = rows[0]["volume_m2"], rows[-1]["volume_m2"]
    vol_out = (float(v_out[-1]) if len(v_out) else 0.0) / depth   # left through the top or the open ends (m2)
    dvol = (vol1 + vol_out - vol0) / vol0
    if not abs(dvol) <= VOLUME_TOLERANCE:
        raise fc.FoamError(f"slide volume balance off by {100 * dvol:.2f} % (initial {vol0:.6g}, final "
                           f"{vol1:.6g}, out {vol_out:.6g} m2), more than {100 * VOLUME_TOLERANCE:g} %: "
                           "mass balance breached")
    with open(outdir / "series.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["t", "kinetic_energy", "front", "volume_m2", "centroid_x", "centroid_y"])
        w.writeheader()
        w.writerows(rows)
    edges = np.arange(C[:, 0].min() - 0.5 * depth, C[:, 0].max() + depth, depth)
    k = np.clip(np.digitize(C[:, 0], edges) - 1, 0, len(edges) - 2)
    thick = np.bincount(k, weights=a * V / depth, minlength=len(edges) - 1) / depth
    with open(outdir / "deposit.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["x", "thickness"])
        for xa, xb, th in zip(edges[:-1], edges[1:], thick):
            w.writerow([f"{0.5 * (xa + xb):.6f}", f"{th:.6g}"])
    log = (case / "log.interFoam").read_text()
    steps = len(re.findall(r"^Time = ", log, flags=re.M))
    ke = [r["kinetic_energy"] for r in rows]
    travel = float(np.hypot(rows[-1]["centroid_x"] - rows[0]["centroid_x"],
                            rows[-1]["centroid_y"] - rows[0]["centroid_y"]))
    m = {"status": "ok", "solver": "interFoam (OpenFOAM v1912) + slidechainRheology",
         "centroid_travel": travel, "mass_kg_per_m": info["rho_slide"] * vol0,
         "rheology": rheology, "t_end": rows[-1]["t"], "front_initial": rows[0]["front"],
         "front_final": rows[-1]["front"], "runout": abs(rows[-1]["front"] - rows[0]["front"]),
         "final_ke": ke[-1], "peak_ke": max(ke), "wall_time_s": wall,
         "setup_wall_s": t1 - t0, "steps": steps, "volume_initial_m2": vol0, "volume_final_m2": vol1,
         "volume_out_m2": vol_out, "volume_change": dvol, **info}
    (outdir / "metrics.json").write_text(json.dumps(m, indent=2) + "\n")
    return m
