"""Failure surface and failed mass from the SSR mechanism (slidechain/stability/failure_surface.py).

The rule (the ridge of incremental shear strain, traced by dynamic programming over columns) is
checked on synthetic mechanisms (a rigid rotation of a circle's interior must give that circle),
on a random strain field (the path is monotone in x and both exits lie on the ground, whatever
the field), and on real FreeFEM mechanisms (skip locally without FreeFEM, fail under CI=true):
Griffiths & Lane's Example 1 against Bishop's critical circle, the cohesionless slope (a shallow
slab parallel to the face), a soil layer on a strong base with a perched water table (the
surface runs along the contact). The steep_bedrock storm variant that gave the lens is checked
on its stored mechanism (tests/data/steep_storm_mechanism.npz): one surface, and a mass the
transition accepts. The S and pore-pressure statistics equal hand-computed values for linear
fields. Meshes: slidechain.stability.ssr.build_section_mesh.
Run time on 2 shared cores: ~35 s (FreeFEM SSR ~4 + 3 + 9 s, Bishop search ~8 s, meshes ~4 s).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from slidechain.stability import bishop as bp
from slidechain.stability import failure_surface as fsu
from slidechain.stability import ssr as st

REF = json.loads((Path(__file__).parent / "data" / "ssr_references.json").read_text())
EX1 = REF["griffiths_lane_ex1"]["scene"]
SURFACE = np.array(EX1["section"]["surface"], float)
H = 10.0                                   # slope height of Example 1, m
# Griffiths & Lane Ex. 1 on the coarse test mesh (h = 1 m, 312 vertices) against Bishop's critical
# circle. Measured 2026-12-14 on the same mechanism: old half-maximum |du| rule RMS 0.743 m, area
# +11.6 %, exits (7.62, 10) -> (30.55, 0.72); this ridge rule RMS 0.739 m, area +15.8 %, exits
# (6.95, 10) -> (31.77, 0.12); Bishop's entry/exit x 9.45 / 31.70 (docs/stability.md, table).
RMS_TOL_M = 0.75                           # RMS distance from the circle: no worse than the old rule's 0.743 m
AREA_TOL = 0.20                            # relative area difference to the circular segment (as before)
ENTRY_TOL_H = 0.26                         # upper exit x against Bishop's entry x, / H (measured 0.250)
EXIT_TOL_M = 0.5                           # lower exit x against Bishop's exit x, m (measured 0.07; old rule 1.15)


def segment_area(scene: dict, xc: float, yc: float, r: float, n: int = 400001) -> float:
    """Area between the ground surface and a circle's lower arc (above the base y = 0), by dense
    trapezoidal quadrature (error ~1e-8 relative)."""
    surf = np.array(scene["section"]["surface"], float)
    x = np.linspace(surf[0, 0], surf[-1, 0], n)
    low = np.full_like(x, np.inf)
    ok = np.abs(x - xc) < r
    low[ok] = yc - np.sqrt(r * r - (x[ok] - xc) ** 2)
    h = np.maximum(np.interp(x, surf[:, 0], surf[:, 1]) - np.maximum(low, 0.0), 0.0)
    return float(np.trapezoid(h, x))


def distance_to_circle(line: np.ndarray, xc: float, yc: float, r: float) -> np.ndarray:
    return np.abs(np.hypot(line[:, 0] - xc, line[:, 1] - yc) - r)


@pytest.fixture(scope="module")
def fine_mesh(tmp_path_factory) -> fsu.Mesh2D:
    d = tmp_path_factory.mktemp("fine")
    st.build_section_mesh(EX1, d, 0.25)
    return fsu.read_mesh(d / "mesh.msh")


@pytest.fixture(scope="module")
def coarse_mesh(tmp_path_factory) -> fsu.Mesh2D:
    d = tmp_path_factory.mktemp("coarse")
    st.build_section_mesh(EX1, d, 1.0)
    return fsu.read_mesh(d / "mesh.msh")


# ----------------------------------------------------------------------- synthetic mechanisms
CIRCLE = (24.0, 22.0, 20.0)    # exits on the crest (x = 8) and on the slope face, above the base
# the circle meets the face y = 16 - x / 2 at 1.25 x^2 - 42 x + 212 = 0: x = (42 + sqrt(704)) / 2.5
FACE_EXIT = ((42.0 + math.sqrt(704.0)) / 2.5, 16.0 - 0.5 * (42.0 + math.sqrt(704.0)) / 2.5)


def rotation_strain(mesh: fsu.Mesh2D, circle=CIRCLE, omega: float = 0.01) -> np.ndarray:
    """Incremental shear strain of a rigid rotation of the circle's interior (zero outside): zero
    in every triangle except those the circle cuts, i.e. a band one element wide on the circle."""
    xc, yc, r = circle
    p = mesh.points
    inside = np.hypot(p[:, 0] - xc, p[:, 1] - yc) < r
    disp = np.zeros_like(p)
    disp[inside] = omega * np.column_stack([-(p[inside, 1] - yc), p[inside, 0] - xc])
    return fsu.shear_strain(p, mesh.triangles, disp)


def test_shear_strain_of_linear_fields():
    """Simple shear u = (g y, 0) has engineering shear strain g; a rigid rotation has none."""
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [0.3, 0.8]])
    tri = np.array([[0, 1, 2]])
    assert fsu.shear_strain(pts, tri, np.column_stack([0.02 * pts[:, 1], 0 * pts[:, 0]]))[0] == pytest.approx(0.02)
    rot = np.column_stack([-pts[:, 1], pts[:, 0]]) * 1e-3
    assert fsu.shear_strain(pts, tri, rot)[0] == pytest.approx(0.0, abs=1e-15)


def test_rigid_rotation_gives_the_circle(fine_mesh):
    """The strain band of a rigidly rotating circular block (h = 0.25 m): its ridge is the circle
    to within half an element (RMS; measured 0.055 m), one element at worst (0.17 m), the area to
    1 % of the segment (measured -0.15 %), the exits within one element of the exact ones."""
    xc, yc, r = CIRCLE
    s = fsu.find_failure_surface(fine_mesh, rotation_strain(fine_mesh), SURFACE)
    ref = segment_area(EX1, xc, yc, r)
    dist = distance_to_circle(fsu.resample_polyline(s.slip_polyline), xc, yc, r)
    print(f"rigid rotation: area {s.area_m2:.3f} m2, segment {ref:.3f} m2 ({s.area_m2 / ref - 1:+.2e}), "
          f"RMS {np.sqrt(np.mean(dist ** 2)):.3f} m, max {dist.max():.3f} m")
    assert s.area_m2 == pytest.approx(ref, rel=1e-2)
    assert np.sqrt(np.mean(dist ** 2)) <= 0.125 and dist.max() <= 0.25
    assert s.slip_polyline[0] == pytest.approx([8.0, 10.0], abs=0.25)             # upper exit first
    assert s.slip_polyline[-1] == pytest.approx(FACE_EXIT, abs=0.25)
    assert np.all(fsu.distance_to_polyline(s.slip_polyline[[0, -1]], SURFACE) < 1e-9)
    assert fsu.fold_back(s.slip_polyline) == 0.0
    poly = s.failed_polygon
    assert np.allclose(poly[0], poly[-1]) and abs(fsu.polygon_area(poly)) == pytest.approx(s.area_m2)


def test_main_mechanism_chosen_over_a_second_one(coarse_mesh):
    """The rotating block plus a smaller block translating on the crest (a 3 m bowl): one
    excursion only, along the main band (area within 10 % of the segment on h = 1 m)."""
    p = coarse_mesh.points
    g = rotation_strain(coarse_mesh)
    bowl = np.hypot(p[:, 0] - 2.0, p[:, 1] - 12.0) < 3.0
    disp = np.where(bowl[:, None], [0.05, -0.02], 0.0)
    g = g + fsu.shear_strain(p, coarse_mesh.triangles, disp)
    s = fsu.find_failure_surface(coarse_mesh, g, SURFACE)
    assert s.area_m2 == pytest.approx(segment_area(EX1, *CIRCLE), rel=0.10)
    assert s.slip_polyline[0, 0] > 6.0


def test_any_field_gives_one_monotone_surface_between_ground_points(coarse_mesh):
    """Whatever the strain field (here random), the rule yields one slip polyline with x strictly
    monotone (no fold), both exits on the ground and every other vertex below it."""
    rng = np.random.default_rng(12)
    for _ in range(3):
        g = rng.random(len(coarse_mesh.triangles))
        s = fsu.find_failure_surface(coarse_mesh, g, SURFACE)
        line = s.slip_polyline
        dx = np.diff(line[:, 0]) * np.sign(line[-1, 0] - line[0, 0])
        assert np.all(dx > 0) and fsu.fold_back(line) == 0.0
        assert np.all(fsu.distance_to_polyline(line[[0, -1]], SURFACE) < 1e-9)
        assert np.all(line[1:-1, 1] < np.interp(line[1:-1, 0], SURFACE[:, 0], SURFACE[:, 1]))
        assert s.area_m2 > 0


def test_no_mechanism_raises(coarse_mesh):
    with pytest.raises(ValueError):
        fsu.find_failure_surface(coarse_mesh, np.zeros(len(coarse_mesh.triangles)), SURFACE)


# ------------------------------------------------------------------------------- statistics
def test_statistics_of_linear_fields_equal_hand_values(coarse_mesh):
    """Triangle (4, 1), (10, 1), (7, 7) (apex up, area 18 m2); S = 0.1 + 0.1 y, psi = 5 - y.
    Hand values: mean S = S(centroid y = 3) = 0.4; the area below y is 1 - (1 - (y - 1)/6)^2 of
    the total, so the p-th percentile of S is 0.1 + 0.1 (1 + 6 (1 - sqrt(1 - p))); mean u_w =
    gamma_w (5 - 3); suction only above y = 5: a similar triangle of area 1/9 whose mean y - 5
    is 2/3, so mean suction = gamma_w / 9 * 2/3 and the saturated fraction 8/9."""
    poly = np.array([[4.0, 1.0], [10.0, 1.0], [7.0, 7.0], [4.0, 1.0]])
    y = coarse_mesh.points[:, 1]
    S, psi, theta = 0.1 + 0.1 * y, 5.0 - y, 0.05 + 0.02 * y
    out = fsu.mass_statistics(coarse_mesh, poly, S=S, psi=psi, theta=theta)
    gw = fsu.GAMMA_W
    assert out["area_m2"] == pytest.approx(18.0, rel=1e-12)
    assert out["mean_S"] == pytest.approx(0.4, rel=1e-12)
    assert out["mean_theta"] == pytest.approx(0.05 + 0.02 * 3.0, rel=1e-12)
    assert out["mean_pore_pressure_Pa"] == pytest.approx(gw * 2.0, rel=1e-12)
    suction = gw / 9.0 * 2.0 / 3.0
    assert out["mean_suction_Pa"] == pytest.approx(suction, rel=1e-2)
    assert out["mean_positive_pore_pressure_Pa"] == pytest.approx(gw * 2.0 + suction, rel=1e-3)
    assert out["saturated_area_fraction"] == pytest.approx(8.0 / 9.0, abs=5e-3)
    for q in fsu.PERCENTILES:
        hand = 0.1 + 0.1 * (1.0 + 6.0 * (1.0 - math.sqrt(1.0 - q / 100.0)))
        assert out["S_percentiles"][f"p{q:g}"] == pytest.approx(hand, abs=5e-3), q
    hist = out["S_histogram"]
    assert sum(hist["area_fraction"]) == pytest.approx(1.0)
    # bin [0.7, 0.8): y in [6, 7): the top triangle of height 1, area fraction (1/6)^2
    assert hist["area_fraction"][7] == pytest.approx(1.0 / 36.0, abs=5e-3)


def test_statistics_without_fields(coarse_mesh):
    out = fsu.mass_statistics(coarse_mesh, np.array([[4.0, 1.0], [10.0, 1.0], [7.0, 7.0]]))
    assert out["area_m2"] == pytest.approx(18.0) and out["mean_S"] is None
    assert out["mean_pore_pressure_Pa"] is None


# ------------------------------------------------------------------------------ FreeFEM SSR
def test_ssr_mechanism_lies_on_bishop_circle(freefem, tmp_path):
    """Example 1 on the coarse test mesh (h = 1 m): the failure surface from the real mechanism
    against Bishop's critical circle (tolerances and the measured values at the top of the file);
    failure.json and failed_mass.vtu written."""
    import meshio

    st.build_section_mesh(EX1, tmp_path / "mesh", 1.0)
    s = st.analyse(EX1, tmp_path / "mesh", tmp_path / "ssr", None, bishop=False)
    assert s["status"] == "ok"
    mesh = fsu.read_mesh(tmp_path / "mesh" / "mesh.msh")
    y = mesh.points[:, 1]
    S, psi = 0.2 + 0.05 * y, 4.0 - y
    rec = fsu.analyse_failure(tmp_path / "ssr" / "mechanism.vtu", tmp_path / "mesh" / "mesh.msh", SURFACE,
                              tmp_path / "out", psi=psi, S=S, time=600.0,
                              fs=s["factor_of_safety"], srf_failed=s["srf_first_failed"])
    c = bp.search(bp.section_from_scene(EX1))
    line = np.array(rec["slip_polyline"])
    dist = distance_to_circle(fsu.resample_polyline(line, 200), c.xc, c.yc, c.r)
    rms = float(np.sqrt(np.mean(dist ** 2)))
    ref = segment_area(EX1, c.xc, c.yc, c.r)
    print(f"slip surface: RMS distance to Bishop's circle {rms:.3f} m ({rms / H:.3f} H), max {dist.max():.2f} m; "
          f"area {rec['area_m2']:.2f} m2 vs segment {ref:.2f} m2 ({rec['area_m2'] / ref - 1:+.1%}); "
          f"exits {rec['exit_upper']} -> {rec['exit_lower']}, Bishop x {c.x_entry:.2f} -> {c.x_exit:.2f}")
    assert rms <= RMS_TOL_M
    assert abs(rec["area_m2"] / ref - 1.0) <= AREA_TOL
    assert np.all(fsu.distance_to_polyline(line[[0, -1]], SURFACE) < 1e-6)       # exits on the surface
    assert abs(rec["exit_upper"][0] - c.x_entry) <= ENTRY_TOL_H * H
    assert abs(rec["exit_lower"][0] - c.x_exit) <= EXIT_TOL_M
    assert rec["exit_upper"][1] > rec["exit_lower"][1]
    assert rec["fold_back_m"] == 0.0
    # the output files
    js = json.loads((tmp_path / "out" / "failure.json").read_text())
    for key in ("time", "fs", "srf_failed", "slip_polyline", "failed_polygon", "area_m2", "mean_S",
                "S_percentiles", "mean_pore_pressure_Pa", "mean_suction_Pa", "criterion"):
        assert key in js, key
    assert js["time"] == 600.0 and js["fs"] == s["factor_of_safety"]
    assert js["failed_polygon"][0] == js["failed_polygon"][-1]
    # linear fields on the real polygon: the means are the values at its centroid
    poly = np.array(js["failed_polygon"])[:-1]
    a6 = np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    cy = np.sum((poly[:, 1] + np.roll(poly[:, 1], -1))
                * (poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])) / (3.0 * a6)
    assert js["mean_S"] == pytest.approx(0.2 + 0.05 * cy, rel=1e-6)     # polygon rounded to 1 um
    assert js["mean_pore_pressure_Pa"] == pytest.approx(fsu.GAMMA_W * (4.0 - cy), rel=1e-6)
    m = meshio.read(tmp_path / "out" / "failed_mass.vtu")
    tri = m.get_cells_type("triangle")
    p = m.points[tri]
    area = 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                        - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1])).sum()
    assert len(tri) == js["failed_mass_triangles"] > 0
    assert area == pytest.approx(js["area_m2"], rel=0.15)
    assert {"S", "psi"} <= set(m.point_data)
    assert np.allclose(m.point_data["S"], 0.2 + 0.05 * m.points[:, 1])


# --------------------------------------------------------------- cohesionless slope: a shallow slab
def test_cohesionless_slope_gives_a_shallow_slab_parallel_to_the_face(freefem, tmp_path):
    """The infinite-slope case of tests/test_ssr.py (beta = 20 deg, c = 0, phi = 30 deg; same mesh
    1.5 m / 0.4 m at the surface and numerics): a c = 0 slope fails by translation of a slab of
    vanishing depth (infinite-slope limit; Duncan, Wright & Brandon 2014, ch. 6), which the FE
    band resolves to about two surface elements. Asserted over the middle 80 % of the face: depth
    normal to the face <= 1.0 m = 0.1 H everywhere (measured 0.12-0.91 m, mean 0.55 m), the
    least-squares line of the slip surface parallel to the face within 2.5 deg (measured 1.5 deg);
    and the slab covers >= 90 % of the face (measured 96 %; the old half-maximum rule: 47 %)."""
    case = json.loads((Path(__file__).parent / "data" / "ssr_references.json").read_text())["infinite_slope"]
    scene = case["scene"]
    surf = np.array(scene["section"]["surface"], float)
    st.build_section_mesh(scene, tmp_path / "mesh", 1.5, 0.4)
    s = st.analyse(scene, tmp_path / "mesh", tmp_path / "ssr",
                   {"srf_initial": 1.4, "srf_step": 0.1, "residual_tolerance": 1e-3}, bishop=False)
    mesh = fsu.read_mesh(tmp_path / "mesh" / "mesh.msh")
    mech = fsu.read_mechanism(tmp_path / "ssr" / "mechanism.vtu")
    line = fsu.find_failure_surface(mesh, fsu.mechanism_strain(mesh, mech), surf).slip_polyline
    (xa, ya), (xb, yb) = surf[1], surf[2]                   # crest edge, toe of the face
    beta = math.atan2(ya - yb, xb - xa)
    normal = np.array([math.sin(beta), math.cos(beta)])     # outward normal of the face
    run = xb - xa
    mid = (line[:, 0] > xa + 0.1 * run) & (line[:, 0] < xb - 0.1 * run)
    depth = -((line[mid] - surf[1]) @ normal)
    slope = np.polyfit(line[mid, 0], line[mid, 1], 1)[0]
    angle = abs(math.degrees(math.atan(-slope) - beta))
    cover = (min(line[:, 0].max(), xb) - max(line[:, 0].min(), xa)) / run
    print(f"slab: F_S {s['factor_of_safety']:.4f}, depth {depth.min():.2f}-{depth.max():.2f} m (mean "
          f"{depth.mean():.2f}), {angle:.2f} deg off the face, covers {cover:.0%} of it")
    assert mid.sum() >= 20
    assert depth.max() <= 1.0 and depth.min() > 0.0
    assert angle <= 2.5
    assert cover >= 0.9


# ------------------------------------------------------ perched water table on a low-permeability base
BETA_P, H_P, T_P, HW_P = 30.0, 6.0, 1.5, 1.0    # slope (deg), height, soil thickness, water above contact (m)


def perched_scene() -> dict:
    """30 deg slope 6 m high, 1.5 m of soil (c' 4 kPa, phi' 32 deg) on a strong, low-permeability
    base (c' 100 kPa, phi' 38 deg); synthetic state, not a benchmark."""
    run = H_P / math.tan(math.radians(BETA_P))
    surface = [[0.0, H_P], [4.0, H_P], [4.0 + run, 0.0], [10.0 + run, 0.0]]
    contact = [[x, y - T_P] for x, y in surface]
    xr = surface[-1][0]
    return {"section": {"x_left": 0.0, "x_right": xr, "surface": surface,
                        "layers": [{"name": "soil", "material": "soil", "bottom": contact},
                                   {"name": "base", "material": "base", "bottom": [[0.0, -4.0], [xr, -4.0]],
                                    "mesh_size": 0.8}]},
            "boundaries": [{"name": "ground", "side": "surface"}, {"name": "left_side", "side": "left"},
                           {"name": "right_side", "side": "right"}, {"name": "base", "side": "base"}],
            "materials": {
                "soil": {"mechanical": {"cohesion": 4.0e3, "friction_angle": 32.0, "dilation_angle": 0.0,
                                        "youngs_modulus": 2.0e7, "poisson_ratio": 0.3, "dry_density": 1800.0}},
                "base": {"mechanical": {"cohesion": 1.0e5, "friction_angle": 38.0, "dilation_angle": 0.0,
                                        "youngs_modulus": 1.0e9, "poisson_ratio": 0.25, "dry_density": 2200.0}}}}


def test_perched_water_table_surface_runs_along_the_contact(freefem, tmp_path):
    """A water table perched HW_P = 1 m above the soil-base contact (synthetic pore pressure:
    u = gamma_w (HW_P - z) cos^2 beta in the soil, z above the contact, parallel seepage on the
    face; zero in the base, which the water has not entered; unit weight + 0.3 gamma_w where
    saturated). The soil slides on the contact: asserted, >= 60 % of the slip surface under the
    face lies within 0.5 h below to 0.5 h + 0.25 m above the contact (h = 0.4 m the mesh size;
    measured 81 %, median 0.14 m above), and no point of it lies deeper than 0.5 h below the contact
    (measured 0.03 m below at the lowest): it runs in the wet soil along the contact, not through the intact
    base (38 deg, 100 kPa), and breaks out through the soil near the toe."""
    import meshio
    from slidechain.stability import input as si

    scene = perched_scene()
    surface = np.array(scene["section"]["surface"], float)
    contact = np.array(scene["section"]["layers"][0]["bottom"], float)
    h = 0.4
    st.build_section_mesh(scene, tmp_path / "mesh", h)
    p = meshio.read(tmp_path / "mesh" / "mesh.msh", file_format="gmsh").points[:, :2]
    z = p[:, 1] - np.interp(p[:, 0], contact[:, 0], contact[:, 1])
    soil = z >= -1e-9
    on_face = (p[:, 0] > surface[1, 0]) & (p[:, 0] < surface[2, 0])
    cos2 = np.where(on_face, math.cos(math.radians(BETA_P)) ** 2, 1.0)
    u = np.where(soil, np.maximum(HW_P - z, 0.0) * si.GAMMA_W * cos2, 0.0)
    gam = np.where(soil, 1800.0 * 9.81 + np.where(z < HW_P, 0.3 * si.GAMMA_W, 0.0), 2200.0 * 9.81)
    field = si.write_field(tmp_path / "field.txt", p, gam, u)
    s = st.analyse(scene, tmp_path / "mesh", tmp_path / "ssr", None, field=field, bishop=False)
    mesh = fsu.read_mesh(tmp_path / "mesh" / "mesh.msh")
    mech = fsu.read_mechanism(tmp_path / "ssr" / "mechanism.vtu")
    line = fsu.find_failure_surface(mesh, fsu.mechanism_strain(mesh, mech), surface).slip_polyline
    xa, xb = surface[1, 0], surface[2, 0]
    fine = fsu.resample_polyline(line, 400)
    face = fine[(fine[:, 0] > xa) & (fine[:, 0] < xb)]
    above = face[:, 1] - np.interp(face[:, 0], contact[:, 0], contact[:, 1])
    along = np.mean((above >= -0.5 * h) & (above <= 0.5 * h + 0.25))
    below = float(np.min(line[:, 1] - np.interp(line[:, 0], contact[:, 0], contact[:, 1])))
    print(f"perched: F_S {s['factor_of_safety']:.4f}, on the face {along:.0%} of the slip surface within "
          f"the band along the contact ({np.percentile(above, 10):.2f}-{np.percentile(above, 50):.2f} m above it "
          f"at the 10th-50th percentile), lowest {below:.2f} m; exits {line[0].round(2)} -> {line[-1].round(2)}")
    assert len(face) >= 100
    assert along >= 0.6
    assert below >= -0.5 * h
    assert fsu.fold_back(line) == 0.0


# ------------------------------------------- steep_bedrock storm variant: the mechanism of the lens
def test_steep_storm_mechanism_gives_one_surface_the_transition_accepts(tmp_path):
    """config/scenes/steep_bedrock.yaml with c' = 2 kPa under 40 mm/h for 12 h (run to 16 h,
    2026-12-14: F_S = 0.9976 < 1 at t = 44711 s); its SSR mechanism (incremental shear strain per
    triangle) and the infiltration state at failure are stored in tests/data/
    steep_storm_mechanism.npz (the mesh stage's 1734 vertices, 3238 triangles). The half-maximum
    rule gave a lens whose slip polyline folded back by 0.94 m and the transition stopped; the
    ridge rule gives one surface with no fold (exact: x monotone), from a scarp at (4.73, 3.35) to
    the toe (3.07, 2.06), area 0.69 m2, max vertical depth 0.89 m (asserted: area 0.5-0.9 m2,
    depth <= the 1.5 m soil layer), and transition.build accepts it."""
    from slidechain.core import scene as sc
    from slidechain.runout import transition as tr

    data = np.load(Path(__file__).parent / "data" / "steep_storm_mechanism.npz")
    scene = sc.load_scene(Path(__file__).parent.parent / "config" / "scenes" / "steep_bedrock.yaml")
    scene["materials"]["silty_sand"]["mechanical"]["cohesion"] = 2.0e3
    scene["rainfall"] = [{"start": 0.0, "end": 43200.0, "intensity": 1.1111e-5}]
    surface = np.array(scene["section"]["surface"], float)
    mesh = fsu.Mesh2D(data["points"], data["triangles"].astype(int), data["regions"].astype(int))
    surf = fsu.find_failure_surface(mesh, data["incremental_shear_strain"], surface)
    line = surf.slip_polyline
    depth = np.interp(line[:, 0], surface[:, 0], surface[:, 1]) - line[:, 1]
    print(f"steep storm: exits {line[0].round(2)} -> {line[-1].round(2)}, area {surf.area_m2:.3f} m2, "
          f"max depth {depth.max():.2f} m, fold {fsu.fold_back(line):.3f} m")
    assert fsu.fold_back(line) == 0.0
    assert np.all(fsu.distance_to_polyline(line[[0, -1]], surface) < 1e-9)
    assert 0.5 <= surf.area_m2 <= 0.9
    assert 0.0 < depth.max() <= 1.5
    # failure.json + failed_mass.vtu as the stability stage writes them, then the transition
    stab = tmp_path / "stability"
    stab.mkdir()
    S, psi, theta = data["S"], data["psi"], data["theta"]
    stats = fsu.mass_statistics(mesh, surf.failed_polygon, S, psi, theta)
    rec = fsu.failure_record(surf, stats, float(data["time"]), float(data["fs"]), float(data["srf_failed"]))
    rec["status"] = "failed"
    rec["failed_mass_vtu"] = "failed_mass.vtu"
    fsu.write_failed_mass_vtu(stab / "failed_mass.vtu", mesh, surf.failed_polygon, {"S": S, "psi": psi})
    (stab / "failure.json").write_text(json.dumps(rec))
    out = tr.build(scene, stab, tmp_path / "runout")
    print(f"transition: {out['particles']} particles, {out['particle_area_m2']:.3f} m2 of "
          f"{out['polygon_area_m2']:.3f} m2, mean S {out['mean_S_particles']:.3f}")
    assert out["status"] == "ok" and out["particles"] >= 10
    assert out["polygon_area_m2"] == pytest.approx(surf.area_m2, rel=1e-4)
