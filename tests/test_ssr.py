"""Stability stage: FreeFEM strength reduction (freefem/ssr.edp) and the Bishop cross-check
(slidechain/stability/bishop.py) against tests/data/ssr_references.json (sources and tolerances there).

FreeFEM tests skip when FreeFem++-nw is missing and fail under CI=true (conftest.require).
Meshes are made here with slidechain.stability.ssr.build_section_mesh (the mesh stage at a given size).
Run time on 2 shared cores: about 3 minutes (each SSR F_S 2-10 s on meshes of 300-800 nodes; the
Newton tests about 2-3 minutes: the Example 1 search 35-40 s, each single trial 3-40 s).
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from slidechain.stability import bishop as bp
from slidechain.stability import ssr as st
from slidechain.stability import input as si

DATA = Path(__file__).parent / "data" / "ssr_references.json"
REF = json.loads(DATA.read_text())
# The test meshes: (size, surface size) in m; the benchmark refines them further.
MESH = {"griffiths_lane_ex1": (1.0, None), "griffiths_lane_ex2": (1.0, None),
        "infinite_slope": (1.5, 0.4)}


def ssr_case(key: str, tmp: Path, extra: dict | None = None) -> dict:
    case = REF[key]
    size, surface = MESH[key]
    st.build_section_mesh(case["scene"], tmp / "mesh", size, surface)
    return st.analyse(case["scene"], tmp / "mesh", tmp / "ssr", extra, bishop=False)


# ------------------------------------------------------------------------------ pure Python
def test_input_file_format_and_fixity_from_sides():
    case = REF["griffiths_lane_ex2"]["scene"]
    tags = {"boundaries": {b["name"]: 1 + i for i, b in enumerate(case["boundaries"])},
            "regions": {"soil": 101}}
    text = si.input_text(case, tags).splitlines()
    assert text[0] == "slidechain_ssr_input 1" and text[1] == "field none" and text[2] == "regions 1"
    tag, c, phi, psi, e, nu, gam = text[3].split()
    assert (int(tag), float(c), float(phi), float(psi)) == (101, 1e4, 20.0, 0.0)
    assert float(e) == 1e8 and float(nu) == 0.3 and math.isclose(float(gam), 2.0e4, rel_tol=1e-9)
    assert text[4] == "fixity 4"
    fix = {int(l.split()[0]): tuple(map(int, l.split()[1:])) for l in text[5:]}
    # surface free, left/right rollers (x fixed), base fixed in x and y
    assert fix == {1: (0, 0), 2: (1, 0), 3: (1, 0), 4: (1, 1)}


def test_effective_pore_pressure_and_unit_weight():
    psi = np.array([-2.0, -0.5, 0.0, 1.5])
    se = np.array([0.3, 0.8, 1.0, 1.0])
    p = si.effective_pore_pressure(psi, se)
    assert np.allclose(p, [0.3 * -2.0 * si.GAMMA_W, 0.8 * -0.5 * si.GAMMA_W, 0.0, 1.5 * si.GAMMA_W])
    assert np.allclose(si.unit_weight(1600.0, np.array([0.05, 0.38])), [(1600 + 50) * 9.81, (1600 + 380) * 9.81])


def test_suction_stress_laws():
    # stability.suction_stress: chi in suction is S_e, S = theta/theta_s or 0; chi = 1 where psi >= 0.
    theta = np.array([0.05, 0.2, 0.38, 0.38])
    psi = np.array([-1.0, -0.2, -0.01, 0.3])
    th_r, th_s = 0.05, 0.38
    se = si.suction_chi("effective_saturation", theta, th_r, th_s)
    s = si.suction_chi("saturation", theta, th_r, th_s)
    assert np.allclose(se, [0.0, 0.15 / 0.33, 1.0, 1.0]) and np.allclose(s, [0.05 / 0.38, 0.2 / 0.38, 1.0, 1.0])
    assert np.allclose(si.suction_chi("none", theta, th_r, th_s), 0.0)
    # dry sand at theta_r: no suction stress with S_e, S * s = 0.1316 * 9.81 kPa with S
    p_s = si.effective_pore_pressure(psi, s)
    assert math.isclose(p_s[0], -0.05 / 0.38 * si.GAMMA_W, rel_tol=1e-12) and p_s[3] == 0.3 * si.GAMMA_W
    p_none = si.effective_pore_pressure(psi, si.suction_chi("none", theta, th_r, th_s))
    assert np.all(p_none[:3] == 0.0) and p_none[3] == 0.3 * si.GAMMA_W
    with pytest.raises(ValueError, match="suction_stress"):
        si.suction_chi("bishop", theta, th_r, th_s)


def test_numerics_flags_from_schema_keys():
    flags = si.numerics_flags({"srf_initial": 0.8, "max_iterations": 500, "tolerance": 1e-4, "scan_times": 8})
    assert flags == ["-ssr.srf0", "0.8", "-ssr.maxit", "500", "-ssr.tol", "0.0001"]
    assert si.numerics_flags({"method": "newton"}) == ["-ssr.method", "newton"]
    assert si.numerics_flags({"flow_rule": "associated", "min_cohesion": 50.0, "newton_line_search": "energy"}) == [
        "-ssr.assoc", "1", "-ssr.cmin", "50.0", "-ssr.lsenergy", "1"]
    assert si.numerics_flags({"flow_rule": "material", "min_cohesion": 0.0, "newton_line_search": "residual"}) == [
        "-ssr.assoc", "0", "-ssr.cmin", "0.0", "-ssr.lsenergy", "0"]
    # the divergence factor and the safety cap reach FreeFEM with single loading only
    assert si.numerics_flags({"newton_loading": "steps", "newton_divergence_factor": 1000.0,
                              "newton_single_max_iterations": 200}) == []
    assert si.numerics_flags({"newton_loading": "single", "newton_divergence_factor": 100.0,
                              "newton_single_max_iterations": 150}) == [
        "-ssr.single", "1", "-ssr.ndivu", "100.0", "-ssr.nmaxit1", "150"]


def test_bishop_griffiths_lane_example1():
    case = REF["griffiths_lane_ex1"]
    c = bp.search(bp.section_from_scene(case["scene"]))
    print(f"Bishop Example 1: F = {c.fs:.4f} (reference {case['fs_reference']} +- {case['tolerance_bishop']})")
    assert abs(c.fs - case["fs_reference"]) <= case["tolerance_bishop"]
    assert c.x_exit <= 32.0 + 1e-9 and c.yc - c.r >= -1e-9      # a toe circle above the rigid base


def test_bishop_griffiths_lane_example2():
    case = REF["griffiths_lane_ex2"]
    c = bp.search(bp.section_from_scene(case["scene"]))
    print(f"Bishop Example 2: F = {c.fs:.4f} (reference ~{case['fs_reference']} +- {case['tolerance_bishop']})")
    assert abs(c.fs - case["fs_reference"]) <= case["tolerance_bishop"]


def test_bishop_infinite_slope_within_3_percent():
    case = REF["infinite_slope"]
    c = bp.search(bp.section_from_scene(case["scene"]))
    rel = c.fs / case["fs_reference"] - 1.0
    print(f"Bishop cohesionless slope: F = {c.fs:.4f}, analytic {case['fs_reference']:.4f}, {100 * rel:+.2f} %")
    assert abs(rel) <= case["tolerance_relative"]


def test_bishop_single_circle_hand_check():
    """A flat-topped block cut by a circle: F from the formula by hand for phi = 0 (F = c L / W a)."""
    scene = {"section": {"x_left": -10.0, "x_right": 10.0, "surface": [[-10.0, 0.0], [0.0, 0.0], [10.0, -5.0]],
                         "layers": [{"name": "s", "material": "m", "bottom": [[-10.0, -20.0], [10.0, -20.0]]}]},
             "materials": {"m": {"mechanical": {"cohesion": 2.0e4, "friction_angle": 1e-9, "dry_density": 2000.0}}}}
    sec = bp.section_from_scene(scene)
    f, xa, xb = bp.bishop_fs(sec, 0.0, 5.0, 8.0, nslices=4000)
    # phi = 0: F = c * arc length / sum(W sin a); check against direct quadrature
    x = np.linspace(xa, xb, 200001)
    xm = 0.5 * (x[1:] + x[:-1])
    yb = 5.0 - np.sqrt(64.0 - xm ** 2)
    h = np.interp(xm, [-10, 0, 10], [0, 0, -5]) - yb
    w = 2000 * 9.81 * h * np.diff(x)
    arc = 8.0 * (math.asin(xb / 8.0) - math.asin(xa / 8.0))
    f_ref = 2.0e4 * arc / np.sum(w * (0.0 - xm) / 8.0)
    assert f == pytest.approx(f_ref, rel=2e-3)


def test_bishop_pore_pressure_lowers_fs():
    case = REF["griffiths_lane_ex1"]
    sec = bp.section_from_scene(case["scene"])
    dry = bp.bishop_fs(sec, 29.0, 24.1, 24.1)[0]
    wet = bp.bishop_fs(sec, 29.0, 24.1, 24.1, p_star=lambda x, y: 9810.0 * np.maximum(5.0 - y, 0.0))[0]
    suction = bp.bishop_fs(sec, 29.0, 24.1, 24.1, p_star=lambda x, y: -5000.0 + 0.0 * x)[0]
    assert wet < dry < suction


# ------------------------------------------------------------------------------ FreeFEM
def test_return_mapping_selftest(freefem):
    import subprocess
    proc = subprocess.run([freefem, "-nw", "-ne", str(st.SSR_EDP), "-ssr.selftest", "1"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert "selftest passed" in proc.stdout
    # the consistent tangent (ssrReturnMapTangent) against central differences of the return:
    # 8000 random states, psi = 0 and 10 deg; ssr.edp exits 1 above 1e-6 of lambda + 2G (4e-10
    # measured, 2026-12-21) or with more than 1/1000 of the entries beside a branch switch
    line = next(l for l in proc.stdout.splitlines() if "consistent tangent" in l)
    err = float(line.split("(lambda + 2G) = ")[1].split()[0])
    assert err < 1e-6, line


UMFPACKNR_CHECK = """
load "UMFPACKNR"
mesh Th = square(40, 12, [3*x, y]);
fespace Wh(Th, P2);
real lam = 5.8e6, G = 3.8e6;
varf vK11(u, v) = int2d(Th, qft=qf2pT)((lam + 2*G)*dx(u)*dx(v) + G*dy(u)*dy(v)) + on(1, 4, u = 0);
varf vK22(u, v) = int2d(Th, qft=qf2pT)((lam + 2*G)*dy(u)*dy(v) + G*dx(u)*dx(v)) + on(1, u = 0);
varf vK12(u, v) = int2d(Th, qft=qf2pT)(lam*dy(u)*dx(v) + G*dx(u)*dy(v));
varf vK21(u, v) = int2d(Th, qft=qf2pT)(lam*dx(u)*dy(v) + G*dy(u)*dx(v));
matrix K11 = vK11(Wh, Wh), K22 = vK22(Wh, Wh), K12 = vK12(Wh, Wh), K21 = vK21(Wh, Wh);
matrix K = [[K11, K12], [K21, K22]];
matrix Kr = K, K0 = K;
set(K, solver = "UMFPACKNR");
set(Kr, solver = UMFPACK);
real[int] b(2*Wh.ndof);
for (int i = 0; i < b.n; i++) b[i] = (K0(i, i) > 1e20) ? 0. : sin(0.01*i) + 0.3;
real[int] x = K^-1*b, xr = Kr^-1*b;
real[int] d = x - xr, res = K0*x;
res -= b;
for (int i = 0; i < b.n; i++) if (K0(i, i) > 1e20) res[i] = 0;
cout.precision(6);
cout << "check " << d.linfty/xr.linfty << " " << res.l2/b.l2 << endl;
"""


def test_umfpacknr_solver_matches_freefem_umfpack(freefem, tmp_path):
    """The SSR's linear solver (freefem/plugins/UMFPACKNR.cpp: UMFPACK without iterative
    refinement) against FreeFEM's built-in UMFPACK (with refinement) on a P2 plane-strain
    stiffness: same solution to 1e-10 relative (max norm) and residual below 1e-10."""
    import subprocess
    edp = tmp_path / "umfpacknr.edp"
    edp.write_text(UMFPACKNR_CHECK)
    proc = subprocess.run([freefem, "-nw", "-ne", str(edp)], capture_output=True, text=True, timeout=120)
    line = next((l for l in proc.stdout.splitlines() if l.startswith("check ")), None)
    assert proc.returncode == 0 and line is not None, proc.stdout[-2000:]
    diff, res = map(float, line.split()[1:])
    print(f"UMFPACKNR vs UMFPACK: max|dx|/max|x| = {diff:.2e}, ||Kx-b||/||b|| = {res:.2e}")
    assert diff < 1e-10 and res < 1e-10


def test_ssr_griffiths_lane_example1(freefem, tmp_path):
    case = REF["griffiths_lane_ex1"]
    s = ssr_case("griffiths_lane_ex1", tmp_path)
    print(st.format_fs(s))
    assert s["status"] == "ok"
    assert abs(s["factor_of_safety"] - case["fs_reference"]) <= case["tolerance_ssr"]
    assert s["srf_first_failed"] - s["srf_last_converged"] <= 0.005 + 1e-12
    crit = s["criterion"]
    assert crit["max_iterations"] == 500 and crit["tolerance"] == 1e-4
    # cross-check: the max-displacement-against-SRF curve jumps at the first failed SRF
    jump = s["displacement_jump"]
    print("max|u| / elastic max|u|:", jump)
    assert jump["failed_over_elastic"] > 2.0 and jump["converged_over_elastic"] > 2.0
    conv = sorted((r for r in s["curve"] if r["converged"]), key=lambda r: r["srf"])
    assert all(r["iterations"] < crit["max_iterations"] for r in conv)
    u = [r["max_displacement_m"] for r in conv]
    assert all(b >= a * (1 - 1e-6) for a, b in zip(u, u[1:]))      # monotone curve
    # mechanism at the first non-converged SRF
    import meshio
    m = meshio.read(tmp_path / "ssr" / "mechanism.vtu")
    assert {"incremental_displacement", "displacement"} <= set(m.point_data)
    assert {"plastic_shear_strain", "incremental_shear_strain"} <= set(m.cell_data)
    tri = [i for i, c in enumerate(m.cells) if c.type == "triangle"][0]
    gp = m.cell_data["plastic_shear_strain"][tri]
    assert np.max(gp) > 0.0
    # the FE mechanism lies on Bishop's critical circle: the 5 % most sheared cells (incremental
    # shear strain of the failed trial) sit at the circle's radius from its centre (+- 1.5 m)
    c = bp.search(bp.section_from_scene(case["scene"]))
    cen = m.points[m.cells[tri].data, :2].mean(axis=1)
    g = np.asarray(m.cell_data["incremental_shear_strain"][tri]).ravel()
    d = np.hypot(*(cen[g >= np.quantile(g, 0.95)] - [c.xc, c.yc]).T)
    print(f"mechanism: distance to the Bishop centre {d.mean():.2f} +- {d.std():.2f} m, R = {c.r:.2f} m")
    assert abs(d.mean() - c.r) < 1.5 and d.std() < 1.5


def test_ssr_path_independent_and_criterion_recorded(freefem, tmp_path):
    """Cold start: F_S does not depend on where the search starts (default 0.8 + 0.2 steps against
    a Bishop-style start at 1.378 with steps 0.04 doubling), within srf_tolerance; every curve.csv
    row and summary.json state the criterion, early stop included."""
    case = REF["griffiths_lane_ex1"]
    info = st.build_section_mesh(case["scene"], tmp_path / "mesh", 1.0)
    inp = si.write_input(tmp_path / "ssr.in", case["scene"], info["tags"])
    a = st.run_ssr(tmp_path / "mesh" / "mesh.msh", inp, tmp_path / "a", extra=["-ssr.vtk", "0"])
    b = st.run_ssr(tmp_path / "mesh" / "mesh.msh", inp, tmp_path / "b", {"srf_initial": 1.378, "srf_step": 0.04},
                   extra=["-ssr.vtk", "0", "-ssr.grow", "2"])
    print(st.format_fs(a), "|", st.format_fs(b))
    assert abs(a["factor_of_safety"] - b["factor_of_safety"]) <= 0.005 + 1e-9
    for s in (a, b):
        c = s["criterion"]
        # the divergence test is off by default (it cut a wet Park trial that converges in 491
        # iterations: docs/stability.md); the failure is then non-convergence within the cap only
        assert c["start"] == "cold" and c["diverge_window"] == 0 and "diverge_window" not in c["failure"]
        for r in s["curve"]:
            assert r["max_iterations"] == 500 and r["tolerance"] == 1e-4 and r["diverge_window"] == 0
            assert r["start"] == 0 and r["stopped_by"] in (0, 1)
            assert (r["stopped_by"] == 0) == (r["converged"] == 1)


def test_divergence_test_never_cuts_a_converging_trial(freefem, tmp_path):
    """Shadow mode on the cohesionless slope (whose failed trials the test catches): the test is
    evaluated but the trials run to the cap; no trial where it fired converged, and it fired."""
    s = ssr_case("infinite_slope", tmp_path, {"srf_initial": 1.6, "srf_step": 0.04, "diverge_window": 50})
    assert s["status"] == "ok"
    d = tmp_path / "shadow"
    s2 = st.run_ssr(tmp_path / "mesh" / "mesh.msh", tmp_path / "ssr" / "ssr.in", d,
                    {"srf_initial": 1.6, "srf_step": 0.04, "diverge_window": 50},
                    extra=["-ssr.shadow", "1", "-ssr.vtk", "0"])
    fired = [r for r in s2["curve"] if r["early_iteration"] > 0]
    print([(r["srf"], r["early_iteration"], r["converged"], r["iterations"]) for r in s2["curve"]])
    assert fired and not any(r["converged"] for r in fired)
    assert all(r["iterations"] == 500 for r in fired)
    assert s2["factor_of_safety"] == pytest.approx(s["factor_of_safety"], abs=0.005 + 1e-9)


def test_ssr_griffiths_lane_example2(freefem, tmp_path):
    case = REF["griffiths_lane_ex2"]
    s = ssr_case("griffiths_lane_ex2", tmp_path)
    print(st.format_fs(s))
    assert abs(s["factor_of_safety"] - case["fs_reference"]) <= case["tolerance_ssr"]


def test_ssr_infinite_slope(freefem, tmp_path):
    """SSR on the cohesionless slope against tan(phi)/tan(beta), within 3 %, with the residual
    guard at 1e-3 of ||F_ext||. The shallow slab that slides on a c = 0 slope weighs well under
    1 % of the slope, so the default guard (1e-2) lets trials above the analytic F "converge"
    with the slab out of balance: 1.6453 (+3.7 %) on this mesh, on meshes finer at the surface
    (0.25, 0.2 m) and with cap 1000 alike; 1e-3 gives 1.6172 (+1.95 %), 1e-3 with tol 1e-5 and cap
    2000 1.6016 (+0.96 %) (2026-12-13, docs/stability.md "Non-convergence criterion")."""
    case = REF["infinite_slope"]
    s = ssr_case("infinite_slope", tmp_path, {"srf_initial": 1.4, "srf_step": 0.1, "residual_tolerance": 1e-3})
    rel = s["factor_of_safety"] / case["fs_reference"] - 1.0
    print(st.format_fs(s), f"analytic {case['fs_reference']:.4f}, {100 * rel:+.2f} %")
    assert abs(rel) <= case["tolerance_relative"]


def test_ssr_field_file_matches_region_values(freefem, tmp_path):
    """The wet-case path: a per-vertex field equal to the dry region values gives the same
    displacements as the region table (vertex order and coordinates checked by ssr.edp)."""
    import meshio
    case = REF["griffiths_lane_ex1"]
    info = st.build_section_mesh(case["scene"], tmp_path / "mesh", 2.0)
    m = meshio.read(tmp_path / "mesh" / "mesh.msh", file_format="gmsh")
    gam = np.full(len(m.points), 2.0e4)
    field = si.write_field(tmp_path / "field.txt", m.points, gam, np.zeros(len(m.points)))
    out = {}
    for name, fpath in (("dry", None), ("field", field)):
        inp = si.write_input(tmp_path / f"{name}.in", case["scene"], info["tags"], str(fpath) if fpath else None)
        s = st.run_ssr(tmp_path / "mesh" / "mesh.msh", inp, tmp_path / name, extra=["-ssr.srf", "1.2"])
        out[name] = s["curve"][0]
    assert out["dry"]["converged"] == out["field"]["converged"] == 1
    assert out["field"]["max_displacement_m"] == pytest.approx(out["dry"]["max_displacement_m"], rel=1e-9)
    # a positive pore pressure (water table at y = 5 m) weakens the slope: more displacement
    p = si.effective_pore_pressure(np.maximum(5.0 - m.points[:, 1], 0.0), np.ones(len(m.points)))
    wet = si.write_field(tmp_path / "wet.txt", m.points, gam, p)
    inp = si.write_input(tmp_path / "wet.in", case["scene"], info["tags"], str(wet))
    s = st.run_ssr(tmp_path / "mesh" / "mesh.msh", inp, tmp_path / "wet", extra=["-ssr.srf", "1.2"])
    r = s["curve"][0]
    assert r["converged"] == 0 or r["max_displacement_m"] > out["dry"]["max_displacement_m"]


def test_wet_field_from_infiltration(tmp_path):
    """psi, theta per vertex -> (gamma, p*) with S_e from the vertex's material (upper layer at
    an interface); the file is in the mesh's vertex order."""
    scene = json.loads(json.dumps(REF["griffiths_lane_ex1"]["scene"]))
    scene["materials"]["soil"]["hydraulic"] = {"theta_r": 0.05, "theta_s": 0.40}
    info = st.build_section_mesh(scene, tmp_path / "mesh", 3.0)
    import meshio
    pts = meshio.read(tmp_path / "mesh" / "mesh.msh", file_format="gmsh").points
    psi = 4.0 - pts[:, 1]                       # water table at y = 4 m
    theta = np.where(psi >= 0, 0.40, 0.225)     # S_e = 0.5 above the table
    path = si.wet_field(scene, info["tags"], tmp_path / "mesh" / "mesh.msh", tmp_path / "f.txt", psi, theta)
    lines = path.read_text().splitlines()
    assert int(lines[0]) == len(pts)
    data = np.loadtxt(path, skiprows=1)
    assert np.allclose(data[:, :2], pts[:, :2])
    rho_d = 2.0e4 / 9.81
    assert np.allclose(data[:, 2], (rho_d + theta * 1000.0) * 9.81)
    chi = np.where(psi >= 0, 1.0, 0.5)
    assert np.allclose(data[:, 3], chi * 9810.0 * psi)


def park_wet_state(tmp: Path) -> tuple[dict, Path]:
    """The Park scene, its mesh (tmp/mesh) and the stored field of its wet state at t = 13886 s
    (tests/data/park_wet_field_t13886.txt.gz, described below) in tmp/field.txt."""
    import gzip
    from slidechain.mesh import slope as mh
    from slidechain.core import scene as sc
    scene = sc.load_scene(Path(__file__).parent.parent / "config" / "scenes" / "park.yaml")
    mh.build(scene, tmp / "mesh")
    field = tmp / "field.txt"
    field.write_bytes(gzip.decompress((DATA.parent / "park_wet_field_t13886.txt.gz").read_bytes()))
    return scene, field


def park_wet_input(tmp: Path) -> Path:
    """The Park scene's mesh (tmp/mesh) and the SSR input of its wet state at t = 13886 s."""
    from slidechain.mesh import slope as mh
    scene, field = park_wet_state(tmp)
    return si.write_input(tmp / "ssr.in", scene, mh.tag_table(scene), str(field))


def test_ssr_bit_reproducible_on_the_park_mesh(freefem, tmp_path):
    """Same input, same numbers (project standard): one non-converging trial on the Park
    scene's mesh with a wet state (SRF 1.62, 300 iterations) run twice must end with identical
    increments, residuals and displacements. Data: tests/data/park_wet_field_t13886.txt.gz is
    the SSR field (x, y, unit weight, effective pore pressure) of the default scene at t = 13886 s
    (results/park/stability/ssr_13886/field.txt, 2026-12-13). Sequential MUMPS gives different
    results intermittently (3 distinct endings in 3 runs of this trial at times, identical runs at
    others: last-bit differences amplified by the plastic iteration), so this can catch it only
    by chance; UMFPACK (built-in and UMFPACKNR) gave identical digits in every repeat."""
    inp = park_wet_input(tmp_path)
    runs = [st.run_ssr(tmp_path / "mesh" / "mesh.msh", inp, tmp_path / f"r{k}",
                       extra=["-ssr.srf", "1.62", "-ssr.maxit", "300", "-ssr.vtk", "0"])["curve"][0]
            for k in range(2)]
    keys = ("converged", "iterations", "du_rel", "residual", "max_displacement_m", "plastic_points")
    print({k: runs[0][k] for k in keys})
    assert [runs[0][k] for k in keys] == [runs[1][k] for k in keys]


# ------------------------------------------------------------------------------ Newton (-ssr.method newton)
# Newton-Raphson with the consistent tangent, line search and load steps (issue 15; docs/stability.md,
# "Newton (issue 15)"). It holds the tolerances on the cohesive Griffiths & Lane slopes; on the c' = 0
# cases (the cohesionless slope, Park's sand) it stalls far below the collapse SRF with the
# material's flow rule (psi = 0), so the default stays initial_stiffness. The strict xfails state
# what Newton should do there with psi = 0 and measure that it does not yet; one that starts passing
# fails the suite, so whoever fixes Newton updates them. With associated flow, the energy line search
# and a cohesion floor it converges there: the tests at the end of this file.
def test_ssr_newton_griffiths_lane_example1(freefem, tmp_path):
    """Newton on Example 1 (h = 1 m): F_S within the initial-stiffness test's tolerance of the
    reference (1.38 +- 0.04, ssr_references.json; 1.3984 measured with ntol 1e-6 and 1e-8 alike,
    2026-12-21); every converged trial reached the full load with ||R|| <= 1e-6 ||F||, every
    failed one stopped with the load step cut below its floor (1e-3) short of the full load: the
    failure criterion is the floor, never a cap on the trial's iterations."""
    case = REF["griffiths_lane_ex1"]
    s = ssr_case("griffiths_lane_ex1", tmp_path, {"method": "newton"})
    print(st.format_fs(s))
    assert s["status"] == "ok"
    assert abs(s["factor_of_safety"] - case["fs_reference"]) <= case["tolerance_ssr"]
    assert s["srf_first_failed"] - s["srf_last_converged"] <= 0.005 + 1e-12
    c = s["criterion"]
    assert c["method"] == "newton" and c["start"] == "cold" and c["load_step_min"] == 1e-3
    assert "load step" in st.format_fs(s) and "factorisations" in st.format_fs(s)
    for r in s["curve"]:
        assert r["newton"] == 1
        if r["converged"]:
            assert r["load_factor"] == 1.0 and r["residual"] <= 1e-6 * (1 + 1e-9)
        else:
            assert r["load_factor"] < 1.0 and r["load_cuts"] >= 1 and r["stopped_by"] == 4
    assert s["newton"]["factorisations"] == sum(r["factorisations"] for r in s["curve"])


def newton_trial(key: str, srf: float, tmp: Path, extra: tuple = (), numerics: dict | None = None) -> dict:
    """One Newton trial (curve.csv row) of a verification case on its test mesh."""
    case = REF[key]
    size, surface = MESH[key]
    if not (tmp / "mesh" / "mesh.msh").exists():
        st.build_section_mesh(case["scene"], tmp / "mesh", size, surface)
    tags = json.loads((tmp / "mesh" / "tags.json").read_text())
    inp = si.write_input(tmp / "ssr.in", case["scene"], tags)
    r = st.run_ssr(tmp / "mesh" / "mesh.msh", inp, tmp / f"n_{srf}_{len(extra)}", numerics or {"method": "newton"},
                   extra=["-ssr.srf", str(srf), "-ssr.vtk", "0", *extra])["curve"][0]
    print(r)
    return r


def test_ssr_newton_griffiths_lane_example2(freefem, tmp_path):
    """Example 2 brackets its reference (1.4 +- 0.05) with two Newton trials: 1.35 converges,
    1.45 fails by the load-step floor short of the full load (the full search, 200 s here, gives
    1.3672 / 1.3703 with ntol 1e-6 / 1e-8, 2026-12-21: benchmarks/ssr_newton.py)."""
    lo = newton_trial("griffiths_lane_ex2", 1.35, tmp_path / "lo")
    hi = newton_trial("griffiths_lane_ex2", 1.45, tmp_path / "hi")
    assert lo["converged"] == 1 and lo["load_factor"] == 1.0
    assert hi["converged"] == 0 and hi["stopped_by"] == 4 and hi["load_factor"] < 1.0


NEWTON_XFAIL = ("Newton stalls on this c' = 0 case far below the collapse SRF (line search at alpha 0.1-1e-5, "
                "load steps only rescale a c' = 0 problem; docs/stability.md, \"Newton (issue 15)\")")


@pytest.mark.xfail(strict=True, reason=NEWTON_XFAIL)
def test_ssr_newton_infinite_slope_converges_below_collapse(freefem, tmp_path):
    """The cohesionless slope at SRF 1.45, below the lower end of its tolerance (1.586 - 3 %):
    a Newton trial must converge. Measured: the Newton search gives 1.348 (-15 %)."""
    assert newton_trial("infinite_slope", 1.45, tmp_path)["converged"] == 1


@pytest.mark.xfail(strict=True, reason=NEWTON_XFAIL)
def test_ssr_newton_park_wet_converges_below_collapse(freefem, tmp_path):
    """The Park wet state of test_ssr_bit_reproducible_on_the_park_mesh at SRF 1.2, below the
    initial-stiffness F_S (1.607) and Bishop (1.689): a Newton trial must converge. Measured:
    |R|/|F| stalls near 0.14 from the first Newton step on, with the same history at lambda = 1,
    0.5, 0.25 (c' = 0), so the floor is raised to 0.25 here to keep the test short."""
    inp = park_wet_input(tmp_path)
    r = st.run_ssr(tmp_path / "mesh" / "mesh.msh", inp, tmp_path / "n", {"method": "newton"},
                   extra=["-ssr.srf", "1.2", "-ssr.vtk", "0", "-ssr.dlammin", "0.25"])["curve"][0]
    print(r)
    assert r["converged"] == 1


# Newton with associated flow, the energy line search and a cohesion floor (schema stability.flow_rule,
# newton_line_search, min_cohesion; docs/stability.md, "Newton, associated"): what makes the c' = 0
# cases above converge. Failed trials here use the cheaper cutting (15 iterations a step, load-step
# floor 1/16), which gives the same F_S as the default on Example 1 (benchmarks/ssr_newton.py
# --associated, benchmarks/results/ssr_newton_associated.json).
ASSOC = {"method": "newton", "flow_rule": "associated", "newton_line_search": "energy", "min_cohesion": 50.0}
CHEAP_CUTS = ("-ssr.nmaxit", "15", "-ssr.dlammin", "0.0625")


def test_ssr_newton_associated_infinite_slope_brackets_its_reference(freefem, tmp_path):
    """The cohesionless slope (reference tan(phi)/tan(beta) = 1.5863, ssr_references.json, +-3 %):
    with a 50 Pa floor, SRF 1.50 (-5.4 %) converges at the full load with ||R|| <= 1e-6 ||F||
    and SRF 1.70 (+7.2 %) fails by the load-step floor short of the full load (measured: the
    search gives 1.6203, 1.6109 with the cheaper cutting, 2026-12-25). The same trial at 1.50 with
    the material's flow rule (psi = 0) and the residual line search is the strict xfail above."""
    lo = newton_trial("infinite_slope", 1.50, tmp_path, numerics=ASSOC)
    hi = newton_trial("infinite_slope", 1.70, tmp_path, CHEAP_CUTS, numerics=ASSOC)
    assert lo["converged"] == 1 and lo["load_factor"] == 1.0 and lo["residual"] <= 1e-6 * (1 + 1e-9)
    assert hi["converged"] == 0 and hi["stopped_by"] == 4 and hi["load_factor"] < 1.0


def test_ssr_newton_associated_park_wet_brackets_bishop(freefem, tmp_path):
    """The Park wet state (t = 13886 s, Bishop F 1.6892, tests/data/park_wet_field_t13886.txt.gz):
    SRF 1.60 (Bishop - 5 %) converges at the full load, 1.78 (Bishop + 5 %) fails by the load-step
    floor (the search gives 1.7405, +3.0 %, 2026-12-25). Before the energy line search this state
    took 116 Newton iterations at SRF 1.5; with it 12 (docs/stability.md)."""
    inp = park_wet_input(tmp_path)
    rows = []
    for srf, extra in ((1.60, ()), (1.78, CHEAP_CUTS)):
        rows.append(st.run_ssr(tmp_path / "mesh" / "mesh.msh", inp, tmp_path / f"n{srf}", ASSOC,
                               extra=["-ssr.srf", str(srf), "-ssr.vtk", "0", *extra])["curve"][0])
        print(rows[-1])
    assert rows[0]["converged"] == 1 and rows[0]["load_factor"] == 1.0 and rows[0]["iterations"] <= 30
    assert rows[1]["converged"] == 0 and rows[1]["stopped_by"] == 4 and rows[1]["load_factor"] < 1.0


def test_ssr_newton_associated_outcome_does_not_hang_on_the_iterations_a_step(freefem, tmp_path):
    """Sharpness on Example 1 (c' = 10 kPa, floor inactive): the two trials that bracket the
    associated Newton F_S (1.425 converges, 1.42812 fails; the search gives 1.42656 with ntol 1e-6
    and 1e-8, with 30 or 15 iterations a step, or a load-step floor of 1/16, alike; 1.4234 with
    both of the last two, 2026-12-25) keep their outcome when a step may take 15 Newton
    iterations instead of 30. (The initial-stiffness outcome of a trial near the collapse moves
    with its iteration cap: docs/stability.md.)"""
    fewer = ("-ssr.nmaxit", "15")
    out = {}
    for extra in ((), fewer):
        for srf in (1.425, 1.42812):
            out[(srf, extra)] = newton_trial("griffiths_lane_ex1", srf, tmp_path, extra, numerics=ASSOC)["converged"]
    print(out)
    assert out[(1.425, ())] == out[(1.425, fewer)] == 1
    assert out[(1.42812, ())] == out[(1.42812, fewer)] == 0


# Single loading (stability.newton_loading: single; docs/stability.md, "Newton, single load step"):
# with associated flow a trial is one Newton solve at the full load from the unloaded state, the
# convex minimisation of limit analysis, and it fails when that solve runs away (max|u| beyond
# newton_divergence_factor times the elastic one). Checked against the load-stepped trials (an
# independent path to the same limit load), under a change of the divergence factor over two
# decades, and for two search orders (each solve starts from the last converged displacement).
SINGLE = {**ASSOC, "newton_loading": "single", "newton_divergence_factor": 1000.0, "newton_single_max_iterations": 200}


def single_failures_are_divergence(s: dict) -> None:
    """Every failed trial of a single-loading search stopped by the divergence test (stopped_by 5),
    none at the safety cap, every converged one at the full load within the Newton tolerance."""
    assert s["criterion"]["loading"] == "single" and s["newton"]["cap_stops"] == 0
    assert "single load step" in st.format_fs(s)
    for r in s["curve"]:
        if r["converged"]:
            assert r["load_factor"] == 1.0 and r["residual"] <= 1e-6 * (1 + 1e-9) and r["load_steps"] == 1
        else:
            assert r["stopped_by"] == 5 and r["load_cuts"] == 0


def test_ssr_newton_single_loading_example1_matches_the_load_steps(freefem, tmp_path):
    """Example 1: the single-loading search's bracketing trials keep their outcome when the load
    is applied in steps with cutting (the trial at its last converged SRF converges in steps too,
    the one at its first failed SRF fails by the load-step floor); the F_S does not move with the
    divergence factor (100 / 1000 / 10000: 1.42656 each, and with load steps 1.42656, 2026-12-25;
    with 10000 the trial just above the collapse runs to the safety cap instead);
    a second search order (from 1.378, steps 0.04 doubling) brackets the same F_S within the
    bisection tolerance (path independence of the initial guess)."""
    s = ssr_case("griffiths_lane_ex1", tmp_path / "a", SINGLE)
    print(st.format_fs(s))
    single_failures_are_divergence(s)
    lo, hi = s["srf_last_converged"], s["srf_first_failed"]
    assert hi - lo <= 0.005 + 1e-12
    assert newton_trial("griffiths_lane_ex1", lo, tmp_path / "steps", numerics=ASSOC)["converged"] == 1
    r = newton_trial("griffiths_lane_ex1", hi, tmp_path / "steps", CHEAP_CUTS, numerics=ASSOC)
    assert r["converged"] == 0 and r["stopped_by"] == 4
    for factor in (100.0, 10000.0):
        t = ssr_case("griffiths_lane_ex1", tmp_path / f"d{factor:g}", {**SINGLE, "newton_divergence_factor": factor})
        print(factor, [(r["srf"], r["converged"], r["iterations"], r["stopped_by"]) for r in t["curve"]])
        if factor == 100.0:
            single_failures_are_divergence(t)
        # with 10000 the run-away just above the collapse is slow: the trial at 1.42812 reaches the
        # 200-iteration safety cap (stopped_by 6, counted) and fails all the same
        assert (t["srf_last_converged"], t["srf_first_failed"]) == (lo, hi)
    u = ssr_case("griffiths_lane_ex1", tmp_path / "order", {**SINGLE, "srf_initial": 1.378, "srf_step": 0.04})
    single_failures_are_divergence(u)
    assert abs(u["factor_of_safety"] - s["factor_of_safety"]) <= 0.005


def test_ssr_newton_single_loading_infinite_slope_within_reference(freefem, tmp_path):
    """The cohesionless slope (tan(phi)/tan(beta) = 1.5863, +-3 %, ssr_references.json) with a
    50 Pa cohesion floor: the single-loading search lands within the reference's tolerance
    (measured 1.6203, +2.1 %, the same as with load steps, 2026-12-25); every failure a divergence."""
    case = REF["infinite_slope"]
    s = ssr_case("infinite_slope", tmp_path, {"srf_initial": 1.4, "srf_step": 0.1, **SINGLE})
    print(st.format_fs(s))
    single_failures_are_divergence(s)
    assert abs(s["factor_of_safety"] / case["fs_reference"] - 1) <= case["tolerance_relative"]


def test_ssr_newton_single_loading_park_wet_against_bishop(freefem, tmp_path):
    """The Park wet state (t = 13886 s, tests/data/park_wet_field_t13886.txt.gz): the search from
    Bishop's F with single loading lands within the issue's 2 % of Bishop with the same 50 Pa
    cohesion floor (measured 1.7421 against 1.7308, +0.65 %; Bishop 1.6892 without the floor; the
    load-stepped search from that Bishop F gave 1.7405 in 468 s, 2026-12-25), every failure a divergence."""
    scene, field = park_wet_state(tmp_path)
    s = st.analyse(scene, tmp_path / "mesh", tmp_path / "ssr", {**scene["stability"], **SINGLE}, field)
    print(st.format_fs(s))
    single_failures_are_divergence(s)
    assert "(same cohesion floor)" in st.format_fs(s)
    assert abs(s["factor_of_safety"] / s["bishop"]["factor_of_safety"] - 1) <= 0.02
    assert s["search"]["start"] == "bishop"


def test_bishop_takes_the_ssr_cohesion_floor():
    """Bishop with min_cohesion = the same scene with that cohesion written into its materials (the
    cross-check uses the strengths the SSR uses), and a floor of 0 changes nothing."""
    import copy
    from slidechain.core import scene as sc
    scene = sc.load_scene(Path(__file__).parent.parent / "config" / "scenes" / "park.yaml")
    written = copy.deepcopy(scene)
    for m in written["materials"].values():
        m["mechanical"]["cohesion"] = max(m["mechanical"]["cohesion"], 50.0)
    a = st.bishop_for_scene(scene, min_cohesion=50.0)
    b = st.bishop_for_scene(written)
    assert a["factor_of_safety"] == b["factor_of_safety"] and a["x_entry"] == b["x_entry"]
    assert st.bishop_for_scene(scene, min_cohesion=0.0)["factor_of_safety"] == st.bishop_for_scene(scene)["factor_of_safety"]
    assert scene["materials"]["sand"]["mechanical"]["cohesion"] == 0.0   # the scene itself untouched


def test_ssr_compiled_tangent_equals_the_freefem_one(freefem, tmp_path):
    """The compiled tangent (freefem/plugins/SSRTangent.cpp: assembly from the quadrature operators,
    CHOLMOD LDL') gives the Newton step of the FreeFEM-assembled tangent solved by UMFPACK LU
    (independent assembly and factorisation) to 1e-8 of max|dU| at every iteration of a plastic
    trial: two direct solves of one matrix agree to about its condition number times 1e-16, large
    next to the collapse (measured here, SRF 1.42 against F_S 1.4266: up to 1.3e-10 over 17
    iterations; 1.2e-13 - 3.9e-13 on the Park wet state at SRF 1.7, 2026-12-25; -ssr.verbose 2 prints
    the difference), and the same trial converges in the same iterations either way."""
    lines = []
    case = REF["griffiths_lane_ex1"]
    st.build_section_mesh(case["scene"], tmp_path / "mesh", *MESH["griffiths_lane_ex1"])
    inp = si.write_input(tmp_path / "ssr.in", case["scene"], json.loads((tmp_path / "mesh" / "tags.json").read_text()))
    a = st.run_ssr(tmp_path / "mesh" / "mesh.msh", inp, tmp_path / "c", SINGLE,
                   extra=["-ssr.srf", "1.42", "-ssr.vtk", "0", "-ssr.verbose", "2"], on_line=lines.append)
    diffs = [float(l.split()[-1]) for l in lines if "compiled tangent:" in l]
    print(len(diffs), max(diffs))
    assert a["criterion"]["tangent_solver"] == "SSRTangent" and len(diffs) >= 5 and max(diffs) <= 1e-8
    b = st.run_ssr(tmp_path / "mesh" / "mesh.msh", inp, tmp_path / "f", SINGLE,
                   extra=["-ssr.srf", "1.42", "-ssr.vtk", "0", "-ssr.tsolver", "UMFPACKNR"])
    assert b["criterion"]["tangent_solver"] == "UMFPACKNR"
    assert a["curve"][0]["converged"] == b["curve"][0]["converged"] == 1
    assert a["curve"][0]["iterations"] == b["curve"][0]["iterations"]


def test_ssr_newton_single_loading_reports_its_safety_cap(freefem, tmp_path):
    """A trial that reaches newton_single_max_iterations is not converged and is reported: curve.csv
    stopped_by 6, summary.json newton.cap_stops, and a WARNING in the printed F_S (with a cap of 10 the
    Ex. 1 trials next to the collapse, which need 16-25 iterations, stop there)."""
    s = ssr_case("griffiths_lane_ex1", tmp_path, {**SINGLE, "newton_single_max_iterations": 10})
    line = st.format_fs(s)
    print(line)
    capped = [r for r in s["curve"] if r["stopped_by"] == 6]
    assert capped and all(r["converged"] == 0 and r["iterations"] == 10 for r in capped)
    assert s["newton"]["cap_stops"] == len(capped) and "WARNING" in line and "safety cap of 10" in line
