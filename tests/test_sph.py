"""SPH stage (sph/, C++): the ctest suite, the C++ rheology against slidechain/runout/rheology.py, the
CLI's determinism and its error messages.

- ctest: kernel, neighbour search, hydrostatic tank, Poiseuille (Newtonian, Bingham), dam break,
  rheology, determinism (tolerances are stated in each sph/tests/test_*.cpp).
- Rheology: ``slidechain-sph rheology`` evaluates the library's laws at a table of
  (S, gamma_dot, pressure) points; they must equal the Python reference to 1e-10 relative
  (both are the same closed-form expressions in double precision).
- Determinism: the same case run twice gives a byte-identical series.csv.

Needs cmake, ninja and a C++ compiler: skipped when missing, failed under CI=true.
"""
from __future__ import annotations

import csv
import io
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT, require
from slidechain.core.physics import bulk_density
from slidechain.runout import rheology as rh
from slidechain.runout import transition

BUILD = ROOT / "build" / "sph"
BINARY = BUILD / "slidechain-sph"


@pytest.fixture(scope="module")
def sph_build() -> Path:
    """Configure and build sph/ out of tree (build/sph), as the Makefile does."""
    require("cmake")
    require("ninja")
    require("c++")
    env = {**os.environ, "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS", "2")}
    if not (BUILD / "build.ninja").exists():
        subprocess.run(["cmake", "-S", str(ROOT / "sph"), "-B", str(BUILD), "-DCMAKE_BUILD_TYPE=Release",
                        "-G", "Ninja"], check=True, env=env)
    r = subprocess.run(["cmake", "--build", str(BUILD)], capture_output=True, text=True, env=env)
    if r.returncode != 0:
        pytest.fail(f"sph build failed:\n{r.stdout[-4000:]}\n{r.stderr[-4000:]}")
    assert BINARY.exists()
    return BUILD


def test_ctest_suite_passes(sph_build: Path) -> None:
    env = {**os.environ, "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS", "2")}
    r = subprocess.run(["ctest", "--test-dir", str(sph_build), "--output-on-failure"], capture_output=True,
                       text=True, env=env, timeout=900)
    assert r.returncode == 0, r.stdout[-6000:] + r.stderr[-2000:]


LAW_COEFFS = {
    "newtonian": {"mu": 0.01, "mu_max": 1e3},
    "bingham_biviscous": {"mu_B": 2.0, "tau_y": 50.0, "M": 1e4, "mu_max": 1e6, "gamma_dot_min": 1e-6},
    "saturation_power_law": {"d_p": 2.5e-3, "rho_p": 2625.0, "p_min": 25.0, "mu_max": 800.0},
    "mu_i": {"d_p": 2.5e-3, "rho_p": 2625.0, "p_min": 25.0, "mu_s": 0.32, "mu_2": 0.6, "I0": 0.4,
             "mu_max": 5e3},
}
S_VALUES = [0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.32, 0.342, 0.5, 1.0]
GD_VALUES = [0.0, 1e-7, 1e-3, 0.1, 1.0, 10.0, 300.0]
P_VALUES = [-500.0, 0.0, 10.0, 100.0, 2e3, 5e4]


@pytest.mark.parametrize("law", sorted(LAW_COEFFS))
def test_rheology_matches_python_reference(sph_build: Path, tmp_path: Path, law: str) -> None:
    coeffs = LAW_COEFFS[law]
    case = {"dx": 0.01, "end_time": 1.0, "rheology": law, "rheology_coeffs": coeffs,
            "density": {"model": "bulk_eq16", "rho_p": 2625.0, "rho_water": 1000.0, "porosity": 0.4}}
    (tmp_path / "case.json").write_text(json.dumps(case))
    pts = np.array([(s, g, p) for s in S_VALUES for g in GD_VALUES for p in P_VALUES])
    with open(tmp_path / "points.csv", "w") as f:
        f.write("S,gamma_dot,pressure\n")
        for s, g, p in pts:
            f.write(f"{float(s)!r},{float(g)!r},{float(p)!r}\n")
    r = subprocess.run([str(BINARY), "rheology", str(tmp_path / "case.json"), str(tmp_path / "points.csv")],
                       capture_output=True, text=True, check=True)
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    assert len(rows) == len(pts)
    mu_cpp = np.array([float(row["mu"]) for row in rows])
    rho_cpp = np.array([float(row["bulk_density"]) for row in rows])
    mu_py = rh.apparent_viscosity(law, pts[:, 1], pts[:, 2], pts[:, 0], coeffs)
    np.testing.assert_allclose(mu_cpp, mu_py, rtol=1e-10, atol=0)
    np.testing.assert_allclose(rho_cpp, bulk_density(pts[:, 0], 0.4, 2625.0, 1000.0), rtol=1e-12)
    assert np.all(mu_cpp <= coeffs["mu_max"])


def test_viscosity_cap_never_clips_a_bounded_law(sph_build: Path, tmp_path: Path) -> None:
    """runout.viscosity_cap bounds only the laws without a bound of their own: the transition's
    bi-viscous Bingham coefficients give eq. 17 exactly in the compiled solver, M mu_B below the
    yield shear rate tau_y / (M mu_B) (1e4 Pa s at the schema's defaults, above its cap 1e3), and
    (tau_y + mu_B (gd - gd_y)) / gd above it; the power law keeps the cap (issue 14)."""
    runout = {"viscosity_cap": 1e3, "bingham_viscosity": 1.0, "bingham_yield_stress": 100.0, "bingham_M": 1e4}
    grain = {"diameter": 2e-4, "particle_density": 2650.0}
    bing = transition.rheology_coeffs("bingham_biviscous", runout, grain)
    assert transition.rheology_coeffs("saturation_power_law", runout, grain)["mu_max"] == 1e3
    assert transition.rheology_coeffs("newtonian", {**runout, "bingham_viscosity": 5e3}, grain)["mu_max"] == 5e3
    case = {"dx": 0.01, "end_time": 1.0, "rheology": "bingham_biviscous", "rheology_coeffs": bing,
            "density": {"model": "bulk_eq16", "rho_p": 2650.0, "rho_water": 1000.0, "porosity": 0.4}}
    (tmp_path / "case.json").write_text(json.dumps(case))
    gd = np.array([1e-6, 1e-3, 5e-3, 9.9e-3, 1e-2, 0.1, 1.0, 30.0])
    (tmp_path / "points.csv").write_text("S,gamma_dot,pressure\n" + "".join(f"1.0,{float(g)!r},0.0\n" for g in gd))
    r = subprocess.run([str(BINARY), "rheology", str(tmp_path / "case.json"), str(tmp_path / "points.csv")],
                       capture_output=True, text=True, check=True)
    mu = np.array([float(row["mu"]) for row in csv.DictReader(io.StringIO(r.stdout))])
    gdy = 100.0 / 1e4                     # eq. 17: the yield shear rate tau_y / (M mu_B)
    expected = np.where(gd <= gdy, 1e4, (100.0 + 1.0 * (gd - gdy)) / gd)
    np.testing.assert_allclose(mu, expected, rtol=1e-12)


def _dam_break_case(d: Path, dx: float = 0.1, end_time: float = 0.12) -> Path:
    d.mkdir(parents=True, exist_ok=True)
    with open(d / "particles.csv", "w") as f:
        f.write("x,y,S\n")
        for j in range(round(2.0 / dx)):
            for i in range(round(1.0 / dx)):
                f.write(f"{(i + 0.5) * dx!r},{(j + 0.5) * dx!r},0.3\n")
    case = {"dx": dx, "end_time": end_time, "rheology": "saturation_power_law",
            "rheology_coeffs": {"d_p": 2.5e-3, "rho_p": 2625.0, "mu_max": 50.0},
            "density": {"model": "bulk_eq16", "rho_p": 2625.0, "rho_water": 1000.0, "porosity": 0.4},
            "walls": {"boundary": "navier_slip", "slip_length": 0.009,
                      "polylines": [[[0, 4], [0, 0], [4, 0], [4, 4]]]},
            "output": {"frame_interval": 0.05, "series_interval": 0.005},
            "particles": "particles.csv"}
    (d / "case.json").write_text(json.dumps(case, indent=1))
    return d / "case.json"


def test_same_input_gives_identical_series(sph_build: Path, tmp_path: Path) -> None:
    case = _dam_break_case(tmp_path / "case")
    outs = []
    for k in range(2):
        out = tmp_path / f"run{k}"
        subprocess.run([str(BINARY), "run", str(case), "--out", str(out), "--quiet"], check=True)
        outs.append(out)
    a = (outs[0] / "series.csv").read_bytes()
    assert len(a.splitlines()) > 10
    assert a == (outs[1] / "series.csv").read_bytes()
    m = json.loads((outs[0] / "metrics.json").read_text())
    assert m["stop_reason"] == "end_time" and m["particles"] == 200
    assert len(list((outs[0] / "frames").glob("*.vtu"))) >= 3
    header = (outs[0] / "series.csv").read_text().splitlines()[0]
    assert header == "t,kinetic_energy,front,max_height,dt"


@pytest.mark.parametrize("edit,needle", [
    ({"rheology": "honey"}, "key 'rheology' = 'honey'"),
    ({"dx": -0.1}, "key 'dx' = -0.1"),
    ({"walls": {"boundary": "sticky"}}, "key 'walls.boundary' = 'sticky'"),
    ({"end_time": None}, "key 'end_time' is missing"),
])
def test_bad_input_gives_one_line_error(sph_build: Path, tmp_path: Path, edit: dict, needle: str) -> None:
    case_path = _dam_break_case(tmp_path)
    case = json.loads(case_path.read_text())
    for k, v in edit.items():
        if v is None:
            case.pop(k)
        else:
            case[k] = v
    case_path.write_text(json.dumps(case))
    r = subprocess.run([str(BINARY), "run", str(case_path), "--out", str(tmp_path / "out")],
                       capture_output=True, text=True)
    assert r.returncode == 2
    assert needle in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1


def test_slope_example_runs_on_a_terrain_polyline(sph_build: Path, tmp_path: Path) -> None:
    """The workflow's input shape: terrain polyline file + failed-mass particles with S."""
    src = ROOT / "sph" / "cases" / "slope"
    for name in ("terrain.csv", "particles.csv"):
        (tmp_path / name).write_bytes((src / name).read_bytes())
    case = json.loads((src / "case.json").read_text())
    case["end_time"] = 0.3
    case["output"]["frame_interval"] = 0.1
    (tmp_path / "case.json").write_text(json.dumps(case))
    out = tmp_path / "out"
    r = subprocess.run([str(BINARY), "run", str(tmp_path / "case.json"), "--out", str(out)], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    assert "slidechain-sph: done" in r.stderr
    m = json.loads((out / "metrics.json").read_text())
    assert m["particles"] > 200 and m["wall_particles"] > 300 and m["runout"] > 0
    deposit = np.genfromtxt(out / "deposit.csv", delimiter=",", names=True)
    assert np.all(deposit["thickness"] > 0) and deposit["count"].sum() == m["particles"]
    series = np.genfromtxt(out / "series.csv", delimiter=",", names=True)
    assert np.all(np.isfinite(series["kinetic_energy"])) and series["t"][-1] == pytest.approx(0.3)
    meshio = pytest.importorskip("meshio")
    frames = sorted((out / "frames").glob("*.vtu"))
    assert len(frames) == 4
    mesh = meshio.read(frames[-1])
    assert mesh.points.shape == (m["particles"], 3)
    for name in ("velocity", "pressure", "S", "viscosity"):
        assert name in mesh.point_data
    assert mesh.cells[0].type == "vertex"
    s = mesh.point_data["S"]
    assert set(np.round(s, 6)) <= {0.25, 0.36}
    assert np.all(mesh.point_data["viscosity"] <= case["rheology_coeffs"]["mu_max"])


def test_interfoam_front_is_the_mass_fraction_of_the_sph(sph_build, tmp_path):
    """Both solvers define the front as the position beyond which the transition's
    front_mass_fraction of the mass lies. The interFoam version (alpha V of the cells) against
    the SPH solver itself on the same line of equal masses (cells of width dx centred on the
    particles; the SPH adds dx/2 along the travel direction): x_i = (i + 1/2) dx, 100 of them."""
    from slidechain.runout.interfoam.run import mass_front

    dx, n = 0.1, 100
    x = (np.arange(n) + 0.5) * dx
    parts = tmp_path / "p.csv"
    np.savetxt(parts, np.column_stack([x, np.full(n, 0.05)]), delimiter=",", header="x,y", comments="")
    for direction, sgn in (("+x", 1.0), ("-x", -1.0)):
        for frac in (0.0, 0.01, 0.05, 0.3):
            case = {"dx": dx, "end_time": 1e-6, "particles": str(parts), "rheology": "newtonian",
                    "rheology_coeffs": {"mu": 1.0}, "gravity": [0.0, 0.0], "sound_speed": 10.0,
                    "output": {"front_direction": direction, "front_mass_fraction": frac}}
            (tmp_path / "case.json").write_text(json.dumps(case))
            out = tmp_path / f"o{direction}{frac}"
            subprocess.run([str(sph_build / "slidechain-sph"), "run", str(tmp_path / "case.json"), "--out", str(out)],
                           check=True, capture_output=True)
            sph = json.loads((out / "metrics.json").read_text())["front_initial"]
            foam = mass_front(np.ones(n), np.ones(n), x, direction, frac)
            assert sph == pytest.approx(foam + sgn * 0.5 * dx, abs=1e-9), (direction, frac)
    # volume that already left the mesh counts beyond the front (as the SPH's removed particles):
    # 2 of 102 gone, 5 % = 5.1 -> the fourth cell from the +x end; more than 5 % gone: the farthest
    assert mass_front(np.ones(n), np.ones(n), x, "+x", 0.05, gone=2.0) == pytest.approx(x[96])
    assert mass_front(np.ones(n), np.ones(n), x, "+x", 0.05, gone=6.0) == pytest.approx(x[99])
