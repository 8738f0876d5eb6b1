"""Transition stage: the failed mass becomes an SPH case that carries its saturation.

Inputs: ``scene.json``; ``stability/failure.json`` (slip polyline, failed polygon, status) and
the ``failed_mass.vtu`` it names (``failed_mass_vtu``, in the failing time's ``ssr/<t>/``: the
failed triangles with point data S at the failure time).
Outputs (into ``runout/``): ``transition.json`` and the folder ``transition/`` (the rule's
``directory()`` output; empty when the scene did not fail) with the files below, which
``transition.json`` names relative to ``runout/`` (``particles_file``, ``terrain_file``, ``cases``):
- ``particles.csv``: x, y, S on a square lattice of spacing ``runout.particle_spacing`` inside
  the failed polygon; S is the P1 interpolant of the infiltration field at failure. Lattice
  points closer than dx/2 to the slip surface are dropped (the SPH walls need that gap; 7 % of
  the area on Ruedlingen at dx 0.15 m), so N dx^2 falls short of the polygon's area A. The
  particles carry the whole failed mass: the SPH case scales every density by
  ``mass_scale`` = A / (N dx^2) and every stress-like rheology coefficient (rho_p, p_min,
  mu_max, mu_B, tau_y, mu) by the same factor. The SPH equations of motion per unit mass are
  invariant under that scaling (pressure, EOS and every law's stress scale with it; the
  inertial number I = gd d_p / sqrt(sigma / rho_p) does not change), so the motion is that of the
  lattice body while the mass and the kinetic energy are those of the polygon (A x eq. 16).
  ``transition.json`` reports both the area ratio and the scale.
- ``terrain.csv``: the post-failure ground: the ground surface with the failed mass removed,
  i.e. the surface up to the lower exit, the slip surface, the surface beyond the upper exit;
  ordered so that the material lies on the left of travel (the SPH convention); extended
  horizontally beyond the section's downslope end to the travel bound below when the section is
  shorter (``bed_end_x``).
- Travel bound and end time (CHOICE): the mass's centroid cannot travel further horizontally
  than its drop height to the lowest terrain point downslope over a minimal friction
  coefficient, L = H / MU_MIN (energy line; MU_MIN = 0.1, below the Heim ratio H/L of ~0.2-0.6
  of small debris slides); the bed reaches H / BED_MU_MIN + the mass's half-length beyond the
  centroid, BED_MU_MIN = 0.05: the front, the position beyond which 1 % of the mass lies, is not
  the centroid, and a thin front sheet runs past the centroid's energy line (on the default
  Ruedlingen mass at dx 0.15 m the saturation law's front ran to H/L 0.082 from the scarp top, and
  the bed sized with 0.1 had to be doubled twice, each time repeating the run from t = 0: 117 of
  its 205 s in `make run`, 2026-12-21). The
  end time is T = min(runout.end_time, END_FACTOR x L_path / sqrt(2 g H)), L_path the path
  length (H and L), END_FACTOR = 4: the time to cover the bound at a quarter of the frictionless
  speed from the drop height. Propagation stops earlier by the kinetic-energy criterion
  (``stop``: KE below STOP_KE_FRACTION = 1 % of its peak for STOP_HOLD_TIME = 0.5 s;
  the SPH's own ``stop`` block); slidechain/runout/sph.py extends the bed and the end time when a run
  ends otherwise.
- ``case_<rheology>.json`` for each rheology of ``runout.rheologies``: bulk density per
  particle from eq. 16 (rho_b = (1 - kappa) rho_p + kappa S rho_w, grain properties of the
  failed layer's material), the rheology coefficients (Table 1 law: d_p, rho_p, the pressure
  floor p_min (PRESSURE_FLOOR below); Bingham eq. 17:
  tau_y, mu_B, M), the viscosity cap, the Navier slip length l_s at the bed, the front
  direction (downslope), and a domain of the section widened by its own width on each side
  (material leaving it is removed and counted by the solver).
- ``transition.json``: particle count, mean S of the particles against the failed mass's,
  ``lattice_area_ratio`` (N dx^2 / A), ``mass_scale``, the mass (A x eq. 16 through the
  particles), material, ``drop_height_m``, ``travel_bound_m``, ``bed_end_x``, ``end_time_s``.
A scene whose stability stage found no failure writes ``transition.json`` with
``"status": "no_failure"`` and no case: propagation is skipped.

Entry: ``python -m slidechain prepare_runout SCENE_JSON STABILITY_DIR OUTDIR``.
"""
from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path

import numpy as np

from slidechain.core import scene as sc
from slidechain.core.geometry import distance_to_polyline, fold_back, inside_polygon, polygon_area
from slidechain.core.physics import G, RHO_WATER, bulk_density

# CHOICEs of the stop and of the bed (module docstring)
MU_MIN = 0.1             # minimal friction coefficient of the energy line (travel bound H / MU_MIN)
BED_MU_MIN = 0.05        # the same for the front: the bed reaches H / BED_MU_MIN beyond the centroid
END_FACTOR = 4.0         # end time = END_FACTOR x path / sqrt(2 g H)
STOP_KE_FRACTION = 0.01  # stop when KE < 1 % of its peak ...
STOP_HOLD_TIME = 0.5     # ... for 0.5 s
# The front (and so the runout) of both solvers: the position beyond which 1 % of the mass lies.
# The farthest particle is not a deposit: on the Ruedlingen mass (saturation law) a few isolated
# particles glide ~300 m beyond the start while half of the mass lies within 23 m of the slope
# foot and 10 % beyond 140 m (2026-12-16, benchmarks/results/ruedlingen_sph_runout.json); the
# farthest particle is still reported.
FRONT_MASS_FRACTION = 0.01
# CHOICE: the density floor of every failed-mass case (slidechain-sph density_floor, fraction of
# each particle's rho0): 0.25, the density a particle has by SPH summation when it has no
# neighbour at all, m W(0) = rho0 dx^2 7 / (4 pi h^2) = 0.2476 rho0 (Wendland C2, h = 1.5 dx),
# rounded up. A stretching cohesionless sheet (tension cut-off) loses density through the
# continuity equation where the kernel is truncated at its free surface, and no kernel estimate
# goes below that of a lone particle; below it the neighbours' volumes m / rho grow without bound
# and the continuity update overshoots past 0: on the Ruedlingen mass at dx 0.1 m with the
# earlier floor of 0.05, particle 2286 fell to -0.0014 rho0 in one update at t = 3.31 s; with
# 0.25 the run reaches its deposit (sph/README.md, "Density floor"). At the default spacing
# (0.15 m) the floor acts on 5493 particle-updates and moves the 1 % front by +8.5 %, inside the
# spread of runs whose particles are moved by 1 um (14 % with 0.05, 33 % with 0.25). The bound of
# a soil that does not dilate, 1.0, is a model change (+60 % runout, measured), not a guard.
DENSITY_FLOOR = 0.25
# The viscosity of a particle pair in the SPH's viscous term (slidechain-sph viscosity_mean):
# "arithmetic", mu_i + mu_j (Morris et al. 1997), or "harmonic", 4 mu_i mu_j / (mu_i + mu_j).
# They agree where the viscosity is smooth; where a plug at the viscosity cap meets a sheared
# layer the arithmetic pair carries half the cap, the harmonic one at most twice the smaller
# viscosity (sph/README.md, "The viscosity cap").
VISCOSITY_MEAN = "arithmetic"
# The bed of the failed mass (BED_FRICTION): by default (runout.bed_friction_angle 0) the paper's,
# the rheology's own shear at the wall through the Navier slip length runout.slip_length. With
# bed_friction_angle phi_b > 0 it is a Coulomb contact instead (slidechain-sph walls.friction
# tan(phi_b) on free-slip walls): the tangential reaction of the terrain on a particle is at most
# tan(phi_b) times its normal reaction (the dummy particles' pressure force and the wall guard's
# impact), and the rheology acts inside the mass. It brakes the cohesionless sheet one or two
# particles thick that carries no pressure (tension cut-off) and so feels no shear from the
# rheology (on Ruedlingen it glides ~200 m over the guard), but it does not make the runout
# converge in spacing: the friction acts on the particles next to the bed, and what the mass above
# them feels of it is limited by the rheology's shear between them (sph/README.md, "Bed friction").
# rheology coefficients that are stresses or densities (scaled with the mass, module docstring)
SCALED_COEFFS = ("rho_p", "p_min", "mu_max", "mu_B", "tau_y", "mu")
P_MIN_DEFAULT = 10.0     # the solvers' own pressure floor (Pa): interFoam's in the chain (below)
# CHOICE (PRESSURE_FLOOR, issue 14): the normal stress of the laws of I (saturation_power_law, mu_i)
# is sigma = max(p, p_min). By default (runout.pressure_floor 0) the SPH's p_min is the weight of
# half a particle layer of the mass's mean bulk density, rho_b g dx / 2: the hydrostatic pressure
# at the centre of a particle of the top layer, which the SPH pressure does not carry there (its
# kernel is truncated at the free surface, and the tension cut-off sets a stretching sheet one or
# two particles thick to p = 0 although every particle rests on the bed under its own weight). It
# tends to 0 with the spacing, so the continuum law is kept. With the solvers' 10 Pa instead, the
# law saw 10 Pa in those particles (I large, mu ~0.3 Pa s at 20 m/s), sheets and lone particles
# glided for 12 s and the 1 % front of one 0.15 m run spread by 34 % when its particles were moved
# by 1 um; with the layer floor four such runs spread by 13 % at 0.15 m and 3.1 % at 0.1 m, where the
# median front is within 1.3 % of the one at 0.075 m (sph/README.md, "Pressure floor").
# interFoam keeps P_MIN_DEFAULT: its cell-centred pressure already holds the weight of the material
# above a cell's centre (no truncated kernel, no cut-off). runout.pressure_floor > 0 sets p_min
# (Pa) for both solvers.


def lattice(poly: np.ndarray, slip: np.ndarray, dx: float) -> tuple[np.ndarray, float]:
    """Lattice points inside the polygon at least dx/2 from the slip surface; fraction kept."""
    lo, hi = poly.min(axis=0), poly.max(axis=0)
    xs = np.arange(np.floor(lo[0] / dx), np.ceil(hi[0] / dx)) * dx + 0.5 * dx
    ys = np.arange(np.floor(lo[1] / dx), np.ceil(hi[1] / dx)) * dx + 0.5 * dx
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    pts = np.column_stack([gx.ravel(), gy.ravel()])
    pts = pts[inside_polygon(pts, poly)]
    keep = distance_to_polyline(pts, slip) >= 0.5 * dx
    return pts[keep], float(keep.mean()) if len(keep) else 0.0


def post_failure_terrain(surface: np.ndarray, slip: np.ndarray) -> np.ndarray:
    """Ground surface with the failed mass removed, left to right (material on the left of
    travel for a surface walked with increasing x, as the SPH walls expect)."""
    a, b = slip[0], slip[-1]
    s = slip if a[0] <= b[0] else slip[::-1]
    x0, x1 = s[0][0], s[-1][0]
    left = surface[surface[:, 0] < x0 - 1e-9]
    right = surface[surface[:, 0] > x1 + 1e-9]
    return np.vstack([left, s, right])


def sample_S(failed_mass_vtu: Path, pts: np.ndarray) -> np.ndarray:
    """P1 interpolation of S from the failed-mass triangles (nearest vertex where outside)."""
    import matplotlib.tri as mtri
    import meshio

    m = meshio.read(failed_mass_vtu)
    tri = m.get_cells_type("triangle")
    S = np.asarray(m.point_data["S"], float).reshape(-1)
    t = mtri.Triangulation(m.points[:, 0], m.points[:, 1], tri)
    vals = np.ma.filled(mtri.LinearTriInterpolator(t, S)(pts[:, 0], pts[:, 1]), np.nan)
    miss = ~np.isfinite(vals)
    if miss.any():
        used = np.unique(tri)
        d = np.linalg.norm(pts[miss, None, :] - m.points[None, used, :2], axis=2)
        vals[miss] = S[used[np.argmin(d, axis=1)]]
    return np.clip(vals, 0.0, 1.0)


def fixed_pressure_floor(runout: dict) -> float:
    """runout.pressure_floor (Pa): > 0 a floor for both solvers, 0 the PRESSURE_FLOOR rule."""
    return float(runout.get("pressure_floor", 0.0) or 0.0)


def pressure_floor(runout: dict, rho_b: float, dx: float) -> float:
    """The SPH's pressure floor p_min (Pa, unscaled) of the laws of I: runout.pressure_floor when
    > 0, else rho_b g dx / 2 (PRESSURE_FLOOR CHOICE above; rho_b the mass's mean bulk density)."""
    return fixed_pressure_floor(runout) or rho_b * G * dx / 2.0


def interfoam_pressure_floor(runout: dict) -> float:
    """interFoam's pressure floor (Pa): runout.pressure_floor when > 0, else P_MIN_DEFAULT."""
    return fixed_pressure_floor(runout) or P_MIN_DEFAULT


def rheology_coeffs(law: str, runout: dict, grain: dict, p_min: float = P_MIN_DEFAULT) -> dict:
    """The case's rheology_coeffs of one law. runout.viscosity_cap bounds the laws whose viscosity
    has no bound of its own (the Table 1 power law and mu(I): mu -> infinity as I -> 0). The
    bi-viscous Bingham law is bounded by its unyielded branch, M mu_B (eq. 17), and a Newtonian
    fluid by mu: for those mu_max is at least that bound, so the cap never clips the law
    (with the schema's cap 1e3 and M mu_B = 1e4 it did until 2026-12-25: below the yield shear rate
    the unyielded branch was 1e3 Pa s instead of eq. 17's 1e4, issue 14)."""
    cap = float(runout["viscosity_cap"])
    c = {"mu_max": cap}
    if law in ("saturation_power_law", "mu_i"):
        c.update(d_p=grain["diameter"], rho_p=grain["particle_density"], p_min=float(p_min))
    if law == "bingham_biviscous":
        c.update(mu_B=runout["bingham_viscosity"], tau_y=runout["bingham_yield_stress"],
                 M=runout["bingham_M"])
        c["mu_max"] = max(cap, float(c["M"]) * float(c["mu_B"]))
    if law == "newtonian":
        c.update(mu=runout["bingham_viscosity"])
        c["mu_max"] = max(cap, float(c["mu"]))
    return c


def scale_coeffs(coeffs: dict, scale: float) -> dict:
    """The rheology coefficients with every stress or density multiplied by ``scale``."""
    return {k: (v * scale if k in SCALED_COEFFS else v) for k, v in coeffs.items()}


def extend_bed(terrain: np.ndarray, downslope: str, bed_end_x: float) -> np.ndarray:
    """The terrain with a horizontal bed from its downslope end to ``bed_end_x`` (unchanged
    when it already reaches that far)."""
    t = terrain.copy()
    if downslope == "-x" and bed_end_x < t[0, 0]:
        if t[0, 1] == t[1, 1]:          # a horizontal end segment is lengthened (no collinear vertex)
            t[0, 0] = bed_end_x
            return t
        return np.vstack([[bed_end_x, t[0, 1]], t])
    if downslope == "+x" and bed_end_x > t[-1, 0]:
        if t[-1, 1] == t[-2, 1]:
            t[-1, 0] = bed_end_x
            return t
        return np.vstack([t, [bed_end_x, t[-1, 1]]])
    return t


def travel_bound(poly: np.ndarray, pts: np.ndarray, terrain: np.ndarray, downslope: str) -> dict:
    """Drop height H of the centroid to the lowest terrain point downslope, the energy-line
    bound of the centroid's horizontal travel L = H / MU_MIN, the bed end (H / BED_MU_MIN beyond
    the centroid, and half the mass's length) and the end time (module docstring)."""
    c = pts.mean(axis=0)   # the centroid of the particles (of the mass)
    sign = -1.0 if downslope == "-x" else 1.0
    down = terrain[sign * (terrain[:, 0] - c[0]) >= 0]
    H = max(float(c[1] - down[:, 1].min()), 1e-3)
    L = H / MU_MIN
    half = 0.5 * float(poly[:, 0].max() - poly[:, 0].min())
    bed_end = float(c[0] + sign * (H / BED_MU_MIN + half))
    T = END_FACTOR * float(np.hypot(H, L)) / np.sqrt(2 * G * H)
    return {"drop_height_m": H, "travel_bound_m": L, "bed_end_x": bed_end, "end_time_estimate_s": T}


def frame_interval(runout: dict) -> float:
    """SPH frame interval: runout.frame_interval, adjusted to land on runout.interfoam_end_time
    when that is set (compare_runout takes the SPH frame at the interFoam end time)."""
    fi = float(runout.get("frame_interval", 0.0))
    ie = float(runout.get("interfoam_end_time") or 0.0)
    if ie <= 0.0:
        return fi
    if fi <= 0.0:
        return ie
    return ie / max(1, round(ie / fi))


CASE_DIR = "transition"   # the particles, terrain and SPH cases, inside the output folder


def build(scene: dict, stability: Path, outdir: Path) -> dict:
    outdir.mkdir(parents=True, exist_ok=True)
    cdir = outdir / CASE_DIR
    shutil.rmtree(cdir, ignore_errors=True)
    cdir.mkdir()
    failure = json.loads((stability / "failure.json").read_text())
    if failure.get("status") != "failed":
        rec = {"status": "no_failure", "message": failure.get("message", "no failure"),
               "stability_status": failure.get("status")}
        (outdir / "transition.json").write_text(json.dumps(rec, indent=2) + "\n")
        return rec
    ro = scene["runout"]
    dx = ro["particle_spacing"]
    poly = np.asarray(failure["failed_polygon"], float)
    slip = np.asarray(failure["slip_polyline"], float)
    fold = fold_back(slip)
    if fold > dx:
        raise ValueError(
            f"the slip polyline of {stability / 'failure.json'} folds back by {fold:.3f} m in x "
            f"(more than runout.particle_spacing = {dx} m): the failed polygon is a lens whose top "
            "is not the ground surface, so the post-failure terrain would overhang (the stability "
            "stage's ridge rule cannot give one: a failure.json from elsewhere?); propagation needs a slip "
            "surface that is a graph y(x) between its exits (docs/stability.md, failure surface)")
    pts, kept = lattice(poly, slip, dx)
    if len(pts) < 10:
        raise ValueError(f"the failed mass holds {len(pts)} particles at runout.particle_spacing "
                         f"= {dx} m: choose a smaller spacing")
    S = sample_S(stability / failure["failed_mass_vtu"], pts)
    cx, cy = poly.mean(axis=0)
    layer = sc.layer_at(scene, cx, cy)
    if layer is None:
        layer = 0
    mat_name = scene["section"]["layers"][layer]["material"]
    grain = scene["materials"][mat_name].get("grain") or {
        "particle_density": 2650.0, "porosity": 0.4, "diameter": 5.0e-4}
    bed_phi = float(ro.get("bed_friction_angle", 0.0))
    bed_mu = float(np.tan(np.radians(bed_phi)))
    with open(cdir / "particles.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["x", "y", "S"])
        for (x, y), s in zip(pts, S):
            w.writerow([f"{x:.6f}", f"{y:.6f}", f"{s:.6f}"])
    downslope = "-x" if slip[-1][0] < slip[0][0] else "+x"  # slip runs upper -> lower exit
    terrain = post_failure_terrain(np.asarray(scene["section"]["surface"], float), slip)
    bound = travel_bound(poly, pts, terrain, downslope)
    terrain = extend_bed(terrain, downslope, bound["bed_end_x"])
    end_time = min(float(ro["end_time"]), bound["end_time_estimate_s"])
    area = abs(polygon_area(poly))
    scale = area / (len(pts) * dx * dx)
    with open(cdir / "terrain.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["x", "y"])
        for x, y in terrain:
            w.writerow([f"{x:.6f}", f"{y:.6f}"])
    sec = scene["section"]
    width = sec["x_right"] - sec["x_left"]
    ys = [p[1] for p in sec["surface"]] + [p[1] for p in sec["layers"][-1]["bottom"]]
    x_lo, x_hi = min(sec["x_left"], float(terrain[:, 0].min())), max(sec["x_right"], float(terrain[:, 0].max()))
    porosity, rho_p = grain["porosity"], grain["particle_density"]
    rho_b = bulk_density(S, porosity, rho_p)
    p_min = pressure_floor(ro, float(rho_b.mean()), dx)
    cases = {}
    for law in ro["rheologies"]:
        case = {
            "dx": dx,
            "end_time": end_time,
            "particles": "particles.csv",
            "rheology": law,
            "rheology_coeffs": scale_coeffs(rheology_coeffs(law, ro, grain, p_min), scale),
            "density": {"model": "bulk_eq16", "rho_p": grain["particle_density"] * scale,
                        "rho_water": RHO_WATER * scale, "porosity": grain["porosity"]},
            "stop": {"ke_fraction": STOP_KE_FRACTION, "hold_time": STOP_HOLD_TIME, "min_time": 0.0},
            # the failed mass is a remoulded, cohesionless soil: it carries no tension. Without the
            # cut-off the stretching sheet builds -0.1 to -1 MPa of acoustic tension (Ruedlingen,
            # 2026-12-16), which pulls particles into the bed and, with the wall guard, blew up.
            "tension_cutoff": True,
            "density_floor": DENSITY_FLOOR,
            "viscosity_mean": VISCOSITY_MEAN,
            # the bed: a Coulomb contact (bed_mu > 0, the rheology acting inside the mass), else
            # the rheology's own shear through the Navier slip length (BED_FRICTION CHOICE above)
            "walls": ({"boundary": "free_slip", "friction": bed_mu, "terrain": "terrain.csv"} if bed_mu > 0
                      else {"boundary": "navier_slip", "slip_length": ro["slip_length"], "terrain": "terrain.csv"}),
            "output": {"front_direction": downslope, "frame_interval": frame_interval(ro),
                       "front_mass_fraction": FRONT_MASS_FRACTION},
            "domain": [x_lo - width, x_hi + width,
                       min(ys) - 0.5 * width, max(ys) + 0.5 * width],
        }
        name = f"case_{law}.json"
        (cdir / name).write_text(json.dumps(case, indent=2) + "\n")
        cases[law] = f"{CASE_DIR}/{name}"
    rec = {
        "status": "ok",
        "particles": int(len(pts)),
        "dx": dx,
        "lattice_fraction_kept": kept,
        "mass_kg_per_m": float(np.sum(rho_b) * dx * dx * scale),
        "polygon_area_m2": area,
        "particle_area_m2": float(len(pts) * dx * dx),
        "lattice_area_ratio": float(len(pts) * dx * dx / area),
        "mass_scale": scale,
        "scaled_coefficients": list(SCALED_COEFFS),
        "mean_S_particles": float(S.mean()),
        "mean_S_failed_mass": failure.get("mean_S"),
        "material": mat_name,
        "bed_friction_angle_deg": float(bed_phi),
        "mean_bulk_density_kg_m3": float(rho_b.mean()),
        # the SPH's pressure floor of the laws of I (unscaled; the case holds it times mass_scale)
        "pressure_floor_Pa": p_min,
        "pressure_floor_rule": ("runout.pressure_floor" if fixed_pressure_floor(ro)
                                else "rho_b g dx / 2 (half a particle layer)"),
        "front_direction": downslope,
        "cases": cases,
        "particles_file": f"{CASE_DIR}/particles.csv",
        "terrain_file": f"{CASE_DIR}/terrain.csv",
        "failure_time_s": failure.get("time"),
        **bound,
        "end_time_s": end_time,
        "end_time_cap_s": float(ro["end_time"]),
        "interfoam_end_time_s": float(ro.get("interfoam_end_time") or 0.0) or end_time,
        "stop": {"ke_fraction": STOP_KE_FRACTION, "hold_time": STOP_HOLD_TIME},
    }
    (outdir / "transition.json").write_text(json.dumps(rec, indent=2) + "\n")
    return rec
