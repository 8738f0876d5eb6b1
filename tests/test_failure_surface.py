"""Failure surface and failed mass from the SSR mechanism (scripts/failure_surface.py).

Synthetic mechanisms (a rigid block on a known circle) must give that circle's segment; the S
and pore-pressure statistics must equal hand-computed values for linear fields; and the real
SSR mechanism of Griffiths & Lane's Example 1 (FreeFEM; skips locally without it, fails under
CI=true) must lie on Bishop's critical circle. Meshes: scripts.stability.build_section_mesh.
Run time on 2 shared cores: ~25 s (FreeFEM SSR ~9 s, Bishop search ~8 s, fine gmsh mesh ~3 s).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from scripts import bishop as bp
from scripts import failure_surface as fsu
from scripts import stability as st

REF = json.loads((Path(__file__).parent / "data" / "ssr_references.json").read_text())
EX1 = REF["griffiths_lane_ex1"]["scene"]
SURFACE = np.array(EX1["section"]["surface"], float)
H = 10.0                                   # slope height of Example 1, m
# Tolerances against Bishop's critical circle for the coarse (h = 1 m, 310 vertices) SSR mesh:
# measured RMS 0.74 m (0.074 H), area +11 %, upper exit 1.8 m behind Bishop's entry.
RMS_TOL_H = 0.10                           # RMS distance of the slip polyline from the circle / H
AREA_TOL = 0.20                            # relative area difference to the circular segment
EXIT_TOL_H = 0.25                          # upper exit x against Bishop's entry x, / H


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


def test_rigid_block_step_field_gives_the_circle(fine_mesh):
    """|du| = 1 inside the circle, 0 outside (a rigid block): the 0.5 iso-line cuts each edge
    across the circle at its midpoint, so the polygon is the segment to O(h) locally and its
    area to 1e-2 relative on h = 0.25 m."""
    xc, yc, r = CIRCLE
    p = fine_mesh.points
    du = (np.hypot(p[:, 0] - xc, p[:, 1] - yc) < r).astype(float)
    s = fsu.find_failure_surface(fine_mesh, du, SURFACE)
    ref = segment_area(EX1, xc, yc, r)
    print(f"step field: area {s.area_m2:.3f} m2, segment {ref:.3f} m2, rel {s.area_m2 / ref - 1:+.2e}")
    assert s.area_m2 == pytest.approx(ref, rel=1e-2)
    assert np.max(distance_to_circle(s.slip_polyline, xc, yc, r)) <= 0.25 + 1e-9   # <= h
    assert s.slip_polyline[0, 1] > s.slip_polyline[-1, 1]                           # upper exit first
    assert np.all(fsu.distance_to_polyline(s.slip_polyline[[0, -1]], SURFACE) < 1e-9)
    assert s.slip_polyline[0, 0] == pytest.approx(8.0, abs=0.25)
    poly = s.failed_polygon
    assert np.allclose(poly[0], poly[-1]) and abs(fsu.polygon_area(poly)) == pytest.approx(s.area_m2)


def test_smooth_band_field_gives_the_circle_exactly(fine_mesh):
    """A shear band of width 2 m centred on the circle (|du| linear across it): the iso-line is
    the circle up to the P1 interpolation error (polygon area to 1e-3, points to 1 cm)."""
    xc, yc, r = CIRCLE
    p = fine_mesh.points
    du = np.clip(0.5 + (r - np.hypot(p[:, 0] - xc, p[:, 1] - yc)) / 2.0, 0.0, 1.0)
    s = fsu.find_failure_surface(fine_mesh, du, SURFACE)
    ref = segment_area(EX1, xc, yc, r)
    print(f"band field: area rel {s.area_m2 / ref - 1:+.2e}, max distance "
          f"{distance_to_circle(s.slip_polyline, xc, yc, r).max():.2e} m")
    assert s.area_m2 == pytest.approx(ref, rel=1e-3)
    assert np.max(distance_to_circle(s.slip_polyline, xc, yc, r)) < 0.01
    x_crest = xc - math.sqrt(r * r - (10.0 - yc) ** 2)
    assert s.slip_polyline[0] == pytest.approx([x_crest, 10.0], abs=0.01)


def test_rotation_field_and_second_mechanism(coarse_mesh):
    """A rigid rotation about the centre (|du| = omega * distance inside the circle) plus a
    smaller shallow block elsewhere: the main mass (largest integral of |du|) is chosen."""
    xc, yc, r = CIRCLE
    p = coarse_mesh.points
    d = np.hypot(p[:, 0] - xc, p[:, 1] - yc)
    du = np.where(d < r, d / r, 0.0)
    shallow = np.hypot(p[:, 0] - 2.0, p[:, 1] - 12.0) < 3.0        # a small bowl on the crest
    du[shallow] = 0.9
    s = fsu.find_failure_surface(coarse_mesh, du, SURFACE)
    assert s.candidates == 2
    assert s.area_m2 == pytest.approx(segment_area(EX1, xc, yc, r), rel=0.05)
    assert s.slip_polyline[0, 0] > 6.0


def test_no_mechanism_raises(coarse_mesh):
    with pytest.raises(ValueError):
        fsu.find_failure_surface(coarse_mesh, np.zeros(len(coarse_mesh.points)), SURFACE)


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
    against Bishop's critical circle; failure.json and failed_mass.vtu written."""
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
    assert rms <= RMS_TOL_H * H
    assert abs(rec["area_m2"] / ref - 1.0) <= AREA_TOL
    assert np.all(fsu.distance_to_polyline(line[[0, -1]], SURFACE) < 1e-6)       # exits on the surface
    assert abs(rec["exit_upper"][0] - c.x_entry) <= EXIT_TOL_H * H
    assert rec["exit_upper"][1] > rec["exit_lower"][1]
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
