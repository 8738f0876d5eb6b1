"""F_S(t) of a wet scene end to end: gmsh mesh, FreeFEM Richards, FreeFEM SSR at the scheduled
times, Bishop beside each (tests/data/wet_slope.yaml). Checks, against an independent method
and against the schedule's own contract:
- rain removes suction: F_S at the end is below F_S before the rain (SSR and Bishop alike);
- SSR and Bishop agree within 15 % at every analysed time (LEM and SSR differ by method:
  Griffiths & Lane 1999 find a few per cent on homogeneous slopes; suction fields widen it);
- the reported failure time is the first analysed time with F_S < 1 and its bracket is no
  wider than stability.time_tolerance.
Also: interpolation of the snapshots in time is exact for fields linear in time."""
from __future__ import annotations

import csv
import json
from pathlib import Path

import meshio
import numpy as np
import pytest

from scripts import fs_time
from scripts import infiltration_run as ir
from scripts import mesh as mh
from scripts import scene as sc

DATA = Path(__file__).parent / "data"


def test_snapshots_interpolate_linearly_in_time(tmp_path):
    pts = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    for t in (0.0, 100.0, 300.0):
        f = lambda a: np.array([a, 2 * a, 3 * a]) * (1.0 + t / 100.0)
        meshio.write(tmp_path / f"fields_{t:.0f}.vtu",
                     meshio.Mesh(pts, [("triangle", np.array([[0, 1, 2]]))],
                                 point_data={"psi": f(-1.0), "theta": f(0.1), "S": f(0.2)}))
    s = fs_time.Snapshots(tmp_path)
    got = s.at(200.0)
    np.testing.assert_allclose(got["psi"], -np.array([1, 2, 3]) * 3.0, rtol=1e-6)
    np.testing.assert_allclose(s.at(50.0)["theta"], 0.1 * np.array([1, 2, 3]) * 1.5, rtol=1e-6)
    np.testing.assert_allclose(s.at(1e9)["S"], 0.2 * np.array([1, 2, 3]) * 4.0, rtol=1e-6)


def test_snapshot_times_cover_the_rain_for_stability():
    scene = sc.load_scene(DATA / "wet_slope.yaml")
    times = ir.snapshot_times(scene)
    assert times[0] == 0.0 and times[-1] == 21600.0
    assert {3600.0, 5400.0, 7200.0, 19800.0} <= set(times)


@pytest.fixture(scope="module")
def wet_run(tmp_path_factory):
    from tests.conftest import require

    require("FreeFem++-nw")
    d = tmp_path_factory.mktemp("wet")
    scene = sc.load_scene(DATA / "wet_slope.yaml")
    mh.build(scene, d / "mesh")
    ir.run(scene, d / "mesh", d / "infiltration")
    res = fs_time.run(scene, d / "mesh", d / "infiltration", d / "stability")
    with open(d / "stability" / "fs_vs_time.csv") as fh:
        rows = list(csv.DictReader(fh))
    return scene, d, res, rows


def test_rain_lowers_the_factor_of_safety(wet_run):
    scene, d, res, rows = wet_run
    computed = [r for r in rows if r["computed"] == "1"]
    first, last = computed[0], max(computed, key=lambda r: float(r["t_s"]))
    assert float(first["t_s"]) == 0.0
    assert float(last["fs_ssr"]) < float(first["fs_ssr"])
    assert float(last["fs_bishop"]) < float(first["fs_bishop"])


def test_ssr_and_bishop_agree_at_every_analysed_time(wet_run):
    _, _, _, rows = wet_run
    for r in rows:
        if r["computed"] == "1" and r["ssr_status"] == "ok":
            assert float(r["fs_ssr"]) == pytest.approx(float(r["fs_bishop"]), rel=0.15), r


def test_failure_time_contract(wet_run):
    scene, d, res, rows = wet_run
    fs = {float(r["t_s"]): float(r["fs_ssr"]) for r in rows}
    assert json.loads((d / "stability" / "schedule.json").read_text())["status"] == res["status"]
    # the test slope is built to fail within the period (F_S 1.89 dry, 0.99 at 360 min)
    assert res["status"] == "failed"
    lo, hi = res["bracket_s"]
    assert hi - lo <= scene["stability"]["time_tolerance"]
    assert fs[hi] < 1.0 <= fs[lo]
    assert all(v >= 1.0 for t, v in fs.items() if t < hi)
    failure = json.loads((d / "stability" / "failure.json").read_text())
    assert failure["status"] == "failed" and failure["time"] == hi
    assert res["criterion"]["max_iterations"] == scene["stability"]["max_iterations"]


# ---- transition and propagation of the failed mass (scripts/transition.py, scripts/run_sph.py)
@pytest.fixture(scope="module")
def runout(wet_run):
    from scripts import run_sph, transition
    from tests.conftest import IN_CI

    scene, d, res, _ = wet_run
    if res["status"] != "failed":
        pytest.fail("the wet test slope must fail for the runout tests")
    rec = transition.build(scene, d / "stability", d / "runout")
    if not run_sph.SPH.exists():
        if IN_CI:
            pytest.fail(f"{run_sph.SPH} missing in CI: make setup must build it")
        pytest.skip("SPH solver not built")
    metrics = {law: run_sph.run(d / "runout" / "transition.json", law, d / "runout" / f"sph_{law}")
               for law in scene["runout"]["rheologies"]}
    return scene, d, rec, metrics


def test_transition_carries_the_failed_mass_and_its_saturation(runout):
    scene, d, rec, _ = runout
    failure = json.loads((d / "stability" / "failure.json").read_text())
    # particles fill the failed polygon: the lattice loses at most the dx/2 band along the slip
    assert 0.85 <= rec["particle_area_m2"] / failure["area_m2"] <= 1.05
    assert rec["mean_S_particles"] == pytest.approx(failure["mean_S"], abs=0.02)
    # eq. 16 with the silt's default grain properties (rho_p 2650, kappa 0.4)
    S = np.loadtxt(d / "runout" / "particles.csv", delimiter=",", skiprows=1)[:, 2]
    rho_b = 0.6 * 2650.0 + 0.4 * S * 1000.0
    assert rec["mass_kg_per_m"] == pytest.approx(np.sum(rho_b) * rec["dx"] ** 2, rel=1e-6)  # S to 6 digits
    terrain = np.loadtxt(d / "runout" / "terrain.csv", delimiter=",", skiprows=1)
    assert terrain[0, 0] == scene["section"]["x_left"] and terrain[-1, 0] == scene["section"]["x_right"]
    assert rec["front_direction"] == "-x"  # this slope faces -x


def test_sph_moves_the_failed_mass_downslope_and_no_faster_than_free_sliding(runout):
    scene, d, rec, metrics = runout
    t = scene["runout"]["end_time"]
    beta = np.arctan2(2.0, 3.0)  # the test slope: 2 m up over 3 m
    bound = 0.5 * 9.81 * np.sin(beta) * t ** 2  # frictionless block on the slope
    for law, m in metrics.items():
        assert m["status"] == "ok" and m["stop_reason"] != "nan", law
        assert m["removed_particles"] == 0 and m["particles"] == rec["particles"]
        assert 0.0 < m["runout"] <= bound, (law, m["runout"], bound)
