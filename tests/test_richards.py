"""Tests of the infiltration stage: freefem/richards.edp, slidechain/infiltration/input.py.

Verification against published references (tolerances and sources in tests/data/richards_*):
Celia et al. (1990) column, Tracy (2006) exact 2D solution, a two-layer series-flow check of
the material interface, and the hard cases of issue 3 (dry Park sand, rain at 2 K_s with
ponding, 1000x sand/crushed-stone contrast). Tests that run FreeFEM skip when FreeFem++-nw is
missing and fail instead under CI=true.
"""
from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))
sys.path.insert(0, str(HERE))

from richards_helpers import (TRACY, layered_rectangle, p1_l2_error, polygon_mesh,  # noqa: E402
                              tracy_psi, tracy_top_profile)
from slidechain.core.physics import psi_from_theta  # noqa: E402
from slidechain.infiltration.input import write_freefem_input  # noqa: E402
from slidechain.core.tables import read_columns as read_csv  # noqa: E402
from slidechain.core.tools import freefem_available  # noqa: E402
from slidechain.infiltration.richards import read_nodal_csv, read_summary, run_richards  # noqa: E402

MASS_TOL = 1e-6          # cumulative relative mass-balance error (issue 3, point 3)

PARK_SAND = {"model": "van_genuchten", "K_s": 1.3e-4, "theta_s": 0.38, "theta_r": 0.05,
             "alpha": 5.79, "n": 6.93, "l": 0.452}
# Crushed stone: only K_s = 0.13 m/s is published (seed TABLES.md, Table 2); the retention
# parameters are a stated choice for a clean coarse gravel (air entry ~2 cm).
STONE = {"model": "van_genuchten", "K_s": 0.13, "theta_s": 0.40, "theta_r": 0.01,
         "alpha": 50.0, "n": 3.0, "l": 0.5}


@pytest.fixture(scope="module")
def freefem():
    if not freefem_available():
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("FreeFem++-nw is required under CI=true")
        pytest.skip("FreeFem++-nw not installed")
    return True


def column_boundaries(nlayers: int, bottom: dict, top: dict) -> list[dict]:
    out = [{"name": "bottom", "condition": bottom}, {"name": "top", "condition": top}]
    out += [{"name": f"left_{i}", "condition": {"type": "no_flow"}} for i in range(nlayers)]
    out += [{"name": f"right_{i}", "condition": {"type": "no_flow"}} for i in range(nlayers)]
    return out


def solve(tmp: Path, scene: dict, tags: dict, csv_fields: bool = True):
    write_freefem_input(scene, tags, tmp / "input.txt")
    proc = run_richards(tmp / "mesh.msh", tmp / "input.txt", tmp / "out", csv_fields=csv_fields, timeout=240)
    return proc, tmp / "out"


def solve_ok(tmp: Path, scene: dict, tags: dict) -> tuple[dict, Path]:
    proc, out = solve(tmp, scene, tags)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-2000:]
    summary = read_summary(out)
    print(json.dumps({k: summary[k] for k in ("steps", "rejected_steps", "iterations", "dt_min_used",
                                               "dt_max_used", "mass_error_max", "mass_error_final",
                                               "cpu_time_s", "wall_time_s")}))
    return summary, out


def column_profile(out: Path, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    f = read_nodal_csv(out, t)
    sel = f["x"] < 1e-9
    order = np.argsort(f["y"][sel])
    return f["y"][sel][order], f["psi"][sel][order], f["theta"][sel][order]


def check_physical(out: Path, summary: dict, t_end: float, mats: list[dict]) -> None:
    """theta within [theta_r, theta_s] of its material, no NaN, mass balance."""
    f = read_nodal_csv(out, t_end)
    assert np.all(np.isfinite(f["psi"])) and np.all(np.isfinite(f["theta"]))
    thr = min(m["theta_r"] for m in mats)
    ths = max(m["theta_s"] for m in mats)
    assert f["theta"].min() >= thr - 1e-12 and f["theta"].max() <= ths + 1e-12
    assert -1e-12 <= summary["S_min_final"] and summary["S_max_final"] <= 1 + 1e-12
    assert summary["mass_error_max"] < MASS_TOL
    mb = read_csv(out / "mass_balance.csv")
    assert np.all(np.isfinite(mb["cum_rel_error"])) and mb["cum_rel_error"].max() < MASS_TOL
    assert abs(mb["t"][-1] - t_end) < 1e-6 * t_end


# ---------------------------------------------------------------------------------------------
# input writer (pure Python)
# ---------------------------------------------------------------------------------------------
def test_input_file_format(tmp_path):
    scene = {
        "materials": {"sand": {"hydraulic": PARK_SAND},
                      "g": {"hydraulic": {"model": "gardner", "K_s": 1e-5, "theta_s": 0.45, "theta_r": 0.15, "alpha": 0.3}}},
        "section": {"layers": [{"name": "lower", "material": "g", "bottom": 0.0},
                               {"name": "upper", "material": "sand", "bottom": 1.0}]},
        "boundaries": [{"name": "base", "condition": {"type": "free_drainage"}},
                       {"name": "crest", "condition": {"type": "rainfall"}},
                       {"name": "toe", "condition": {"type": "total_head", "value": 0.5}},
                       {"name": "side", "condition": {"type": "pressure_head", "value": -1.0,
                                                       "profile": {"axis": "y", "points": [[0, -1.0], [2, -3.0]]}}}],
        "rainfall": [{"start": 0, "end": 60, "intensity": 1e-5}, {"start": 120, "end": 180, "intensity": 2e-5}],
        "initial": {"type": "theta", "value": 0.2},
        "time": {"end": 300, "output_times": [0, 300]},
        "sensors": {"C": [0.5, 1.5]},
    }
    write_freefem_input(scene, {}, tmp_path / "in.txt")
    lines = (tmp_path / "in.txt").read_text().splitlines()
    assert lines[0] == "slidechain-richards-input 2"
    assert lines[1] == "regions 2"
    assert lines[2].startswith("region 101 gardner 1e-05 0.45 0.15 0.3 0.0 0.0")
    assert lines[3].startswith("region 102 van_genuchten 0.00013 0.38 0.05 5.79 6.93 0.452")
    assert lines[5] == "boundary 1 free_drainage 0.0 table 0"
    assert lines[7] == "boundary 3 total_head 0.5 table 0"
    assert lines[8] == "boundary 4 pressure_head -1.0 table 2 y 0.0 -1.0 2.0 -3.0"
    # every rain-fed label once: rainfall without a rain_factor gets 1
    assert lines[9:11] == ["rain_factors 1", "rain_factor 2 1.0"]
    assert "interval 120.0 180.0 2e-05" in lines
    init = [ln for ln in lines if ln.startswith("initial")][0].split()
    assert init[:4] == ["initial", "region_pressure_head", "2", "101"]
    # theta -> psi inversion per material, and back
    psi_sand = float(init[6])
    s = (1 + (5.79 * abs(psi_sand)) ** 6.93) ** (-(1 - 1 / 6.93))
    assert 0.05 + 0.33 * s == pytest.approx(0.2, rel=1e-12)
    assert lines[-1] == "end"
    assert "sensor C 0.5 1.5" in lines


def test_input_validation(tmp_path):
    base = {"materials": {"s": {"hydraulic": PARK_SAND}}, "section": {"layers": [{"name": "l", "material": "s", "bottom": 0}]},
            "boundaries": [{"name": "b", "condition": {"type": "no_flow"}}], "rainfall": [],
            "initial": {"type": "pressure_head", "value": -1}, "time": {"end": 10, "output_times": [10]}, "sensors": {}}
    write_freefem_input(base, {}, tmp_path / "ok.txt")
    bad = [
        ("boundaries", [{"name": "b", "condition": {"type": "pressure_head"}}]),
        ("boundaries", [{"name": "b", "condition": {"type": "sink"}}]),
        ("rainfall", [{"start": 10, "end": 5, "intensity": 1e-5}]),
        ("initial", {"type": "theta", "value": 0.05}),               # = theta_r: infinite suction
        ("time", {"end": 10, "output_times": [0.2, 0.4]}),           # same whole-second name
        ("infiltration", {"dt_min": 2.0, "dt_initial": 1.0}),
        ("infiltration", {"element": "P2"}),
        ("infiltration", {"dt_typo": 1.0}),
        ("boundaries", [{"name": "b", "condition": {"type": "inflow"}}]),                 # no rain_factor
        ("boundaries", [{"name": "b", "condition": {"type": "no_flow", "rain_factor": 2.0}}]),
        ("boundaries", [{"name": "b", "condition": {"type": "rainfall", "rain_factor": -1.0}}]),
    ]
    for key, value in bad:
        scene = dict(base)
        scene[key] = value
        with pytest.raises(ValueError):
            write_freefem_input(scene, {}, tmp_path / "bad.txt")
    assert psi_from_theta(PARK_SAND, 0.38) == 0.0


# ---------------------------------------------------------------------------------------------
# verification
# ---------------------------------------------------------------------------------------------
def test_celia_column(freefem, tmp_path):
    """Celia et al. (1990): head at 1 day within 2 % at the tabulated depths (dz = 5 mm)."""
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.01, [0.0, 1.0], 0.005, nx=1)
    mat = {"model": "van_genuchten", "K_s": 9.22e-5, "theta_s": 0.368, "theta_r": 0.102,
           "alpha": 3.35, "n": 2.0, "l": 0.5}
    day = 86400.0
    scene = {"materials": {"celia": {"hydraulic": mat}},
             "section": {"layers": [{"name": "layer_0", "material": "celia", "bottom": 0.0}]},
             "boundaries": column_boundaries(1, {"type": "pressure_head", "value": -10.0},
                                             {"type": "pressure_head", "value": -0.75}),
             "rainfall": [], "initial": {"type": "pressure_head", "value": -10.0},
             "time": {"end": day, "output_times": [day]}, "sensors": {},
             "infiltration": {"dt_initial": 1.0, "dt_max": 900.0, "tol_head": 1e-5, "tol_theta": 1e-8,
                              "iter_low": 7, "iter_high": 14}}
    summary, out = solve_ok(tmp_path, scene, tags)
    rows = [ln for ln in (HERE / "data" / "richards_celia1990.csv").read_text().splitlines()
            if ln and not ln.startswith("#")][1:]
    ref = np.array([[float(v) for v in ln.split(",")] for ln in rows])
    y, psi, _ = column_profile(out, day)
    h = np.interp(1.0 - ref[:, 0], y, psi)
    rel = np.abs(h - ref[:, 1]) / np.abs(ref[:, 1])
    print("Celia depth, h_ref, h, rel:", [(d, r, round(v, 4), round(e, 4)) for d, r, v, e in zip(ref[:, 0], ref[:, 1], h, rel)])
    assert rel.max() <= 0.02
    assert summary["mass_error_max"] < MASS_TOL
    # storage gained = water that entered through the top head boundary (per unit width)
    assert summary["storage_final"] - summary["storage_initial"] == pytest.approx(summary["head_inflow"], rel=1e-6)


def _tracy_run(tmp: Path, ncell: int) -> tuple[float, dict]:
    p = TRACY
    tags = layered_rectangle(tmp / "mesh.msh", p["a"], [0.0, p["L"]], p["L"] / ncell)
    hr = p["h_r"]
    t_end = 1.0e5
    scene = {"materials": {"g": {"hydraulic": {"model": "gardner", "K_s": p["K_s"], "theta_s": p["theta_s"],
                                               "theta_r": p["theta_r"], "alpha": p["alpha"]}}},
             "section": {"layers": [{"name": "layer_0", "material": "g", "bottom": 0.0}]},
             "boundaries": column_boundaries(1, {"type": "pressure_head", "value": hr},
                                             {"type": "pressure_head", "value": hr,
                                              "profile": {"axis": "x", "points": tracy_top_profile(p)}}),
             "rainfall": [], "initial": {"type": "pressure_head", "value": hr},
             "time": {"end": t_end, "output_times": [t_end]}, "sensors": {},
             "infiltration": {"dt_initial": 10.0, "dt_max": 250.0, "tol_head": 1e-7, "tol_theta": 1e-10,
                              "iter_low": 7, "iter_high": 14}}
    summary, out = solve_ok(tmp, scene, tags)
    import meshio

    f = read_nodal_csv(out, t_end)
    m = meshio.read(out / f"fields_{round(t_end)}.vtu")
    tri = np.vstack([c.data for c in m.cells if c.type == "triangle"])
    pts = np.c_[f["x"], f["y"]]
    assert np.allclose(m.points[:, :2], pts, atol=1e-4)   # same node order in VTU and CSV
    err, norm = p1_l2_error(pts, tri, f["psi"], lambda x, z: tracy_psi(x, z, t_end))
    return err / norm, summary


def test_tracy_2d(freefem, tmp_path):
    """Tracy (2006): rel. L2 error of psi < 1 % on the 40x40 mesh; observed order reported (>= 1)."""
    errs = {}
    for n in (10, 20, 40):
        d = tmp_path / f"n{n}"
        d.mkdir()
        errs[n], summary = _tracy_run(d, n)
        assert summary["mass_error_max"] < MASS_TOL
    orders = [math.log(errs[10] / errs[20], 2), math.log(errs[20] / errs[40], 2)]
    report = {"rel_L2": errs, "observed_order": orders}
    print("Tracy 2006:", json.dumps(report))
    (tmp_path / "tracy_report.json").write_text(json.dumps(report))
    assert errs[40] < 0.01
    assert min(orders) >= 1.0


def test_interface_series_flux(freefem, tmp_path):
    """Saturated sand (1 m) over crushed stone (5 cm), K_s ratio 1000: the steady flux must be the
    series (harmonic) value dH / (L1/K1 + L2/K2) in every element of both layers, and the head at
    the interface node the one of two resistances in series. Elements never straddle the
    interface and each uses its own material's K, so the discrete flux is exact here."""
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.02, [0.0, 0.05, 1.05], [0.01, 0.02], nx=1)
    scene = {"materials": {"sand": {"hydraulic": PARK_SAND}, "stone": {"hydraulic": STONE}},
             "section": {"layers": [{"name": "layer_0", "material": "stone", "bottom": 0.0},
                                    {"name": "layer_1", "material": "sand", "bottom": 0.05}]},
             "boundaries": column_boundaries(2, {"type": "pressure_head", "value": 0.5},
                                             {"type": "pressure_head", "value": 1.0}),
             "rainfall": [], "initial": {"type": "hydrostatic", "water_table": 1.6},
             "time": {"end": 100.0, "output_times": [100.0]}, "sensors": {},
             "infiltration": {"dt_initial": 10.0, "dt_max": 50.0}}
    summary, out = solve_ok(tmp_path, scene, tags)
    dh = (1.05 + 1.0) - (0.0 + 0.5)
    q_exact = dh / (1.0 / PARK_SAND["K_s"] + 0.05 / STONE["K_s"])
    import meshio

    m = meshio.read(out / "fields_100.vtu")
    qy = np.concatenate([q[:, 1] for q, c in zip(m.cell_data["q"], m.cells) if c.type == "triangle"])
    assert np.allclose(qy, -q_exact, rtol=1e-4), (qy.min(), qy.max(), -q_exact)
    y, psi, _ = column_profile(out, 100.0)
    h_interface = 0.5 + q_exact * 0.05 / STONE["K_s"]         # total head at y = 0.05
    assert np.interp(0.05, y, psi) + 0.05 == pytest.approx(h_interface, abs=1e-6)
    assert summary["mass_error_max"] < MASS_TOL


# ---------------------------------------------------------------------------------------------
# hard cases (issue 3, point 4)
# ---------------------------------------------------------------------------------------------
def _sand_column(rain: list[dict], t_end: float, ponding: bool = True) -> dict:
    return {"materials": {"sand": {"hydraulic": PARK_SAND}},
            "section": {"layers": [{"name": "layer_0", "material": "sand", "bottom": 0.0}]},
            "boundaries": column_boundaries(1, {"type": "free_drainage"}, {"type": "rainfall"}),
            "rainfall": rain, "initial": {"type": "theta", "value": 0.051},
            "time": {"end": t_end, "output_times": [t_end]}, "sensors": {"mid": [0.005, 0.5]},
            "infiltration": {"dt_initial": 0.1, "dt_min": 1e-4, "dt_max": 60.0, "ponding": ponding}}


def test_hard_dry_sand(freefem, tmp_path):
    """Park sand (n = 6.93) from theta = 0.051 (S = 0.003, psi0 = -0.459 m), rain 30 mm/h for 2 h.
    No overshoot: psi never drops below psi0 nor rises above 0 (bound 1e-9 m); the front speed
    matches the kinematic estimate q / (theta_behind - theta_0) within 10 %."""
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.01, [0.0, 1.0], 0.01, nx=1)
    q = 30e-3 / 3600
    t_end = 7200.0
    scene = _sand_column([{"start": 0.0, "end": t_end, "intensity": q}], t_end)
    scene["time"]["output_times"] = [0.0, t_end]
    summary, out = solve_ok(tmp_path, scene, tags)
    check_physical(out, summary, t_end, [PARK_SAND])
    psi0 = psi_from_theta(PARK_SAND, 0.051)
    assert summary["psi_min"] >= psi0 - 1e-9 and summary["psi_max"] <= 1e-9
    y, psi, theta = column_profile(out, t_end)
    theta_behind = theta[-1]
    front = y[np.argmax(theta > 0.5 * (theta_behind + 0.051))]   # lowest node past mid-front
    speed = (1.0 - front) / t_end
    kinematic = q / (theta_behind - 0.051)
    print(f"dry sand: front depth {1 - front:.3f} m, speed {speed * 3600:.3f} m/h, kinematic {kinematic * 3600:.3f} m/h, "
          f"min dt {summary['dt_min_used']} s, rejected {summary['rejected_steps']}")
    assert speed == pytest.approx(kinematic, rel=0.10)
    assert summary["runoff"] == pytest.approx(0.0, abs=1e-12)
    # output contract: sensors every step, VTU fields, summary keys
    sens = read_csv(out / "sensors.csv")
    mb = read_csv(out / "mass_balance.csv")
    assert len(sens["t"]) == len(mb["t"]) + 1                       # t = 0 and every step
    assert np.allclose(sens["mid_suction_kPa"], np.maximum(-sens["mid_psi"], 0) * 9.81)
    assert sens["mid_theta"][0] == pytest.approx(0.051, abs=1e-9)
    import meshio

    for t in (0.0, t_end):
        m = meshio.read(out / f"fields_{round(t)}.vtu")
        assert {"psi", "theta", "S"} <= set(m.point_data) and {"K", "q"} <= set(m.cell_data)
    for key in ("steps", "rejected_steps", "iterations", "mass_error_max", "mass_error_final",
                "dt_min_used", "wall_time_s", "cpu_time_s"):
        assert key in summary


def test_hard_ponding(freefem, tmp_path):
    """Rain at 2 K_s on the dry sand for 30 min, then 0.1 K_s: ponding starts and stops, runoff
    is counted, the surface head never exceeds 0, mass closes."""
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.01, [0.0, 1.0], 0.01, nx=1)
    ks = PARK_SAND["K_s"]
    rain = [{"start": 0.0, "end": 1800.0, "intensity": 2 * ks}, {"start": 1800.0, "end": 3600.0, "intensity": 0.1 * ks}]
    summary, out = solve_ok(tmp_path, _sand_column(rain, 3600.0), tags)
    check_physical(out, summary, 3600.0, [PARK_SAND])
    print(f"ponding: starts {summary['ponding_starts']}, ends {summary['ponding_ends']}, runoff {summary['runoff']:.4g} m2, "
          f"infiltration {summary['infiltration']:.4g} m2, min dt {summary['dt_min_used']} s, rejected {summary['rejected_steps']}")
    assert summary["ponding_starts"] >= 1 and summary["ponding_ends"] >= 1
    assert summary["runoff"] > 0.1 * summary["rain"]
    assert summary["rain"] == pytest.approx(summary["infiltration"] + summary["runoff"], rel=1e-12)
    assert summary["psi_max"] <= 1e-9
    mb = read_csv(out / "mass_balance.csv")
    late = mb["t"] > 1800.0 + 600.0
    assert np.all(mb["runoff"][late] <= 1e-15)           # no runoff once the light rain is absorbed
    # the infiltration never exceeds the rain, in any step (issue 11: no ponded film is stored, so
    # the supply of a node is its share of the rain; round-off 1e-9 of the step's rain)
    assert_no_invented_water(mb, summary)
    assert summary["ponding_starts"] == summary["ponding_ends"]
    assert summary["dt_min_used"] >= 0.01                 # no collapse (dt_initial 0.1 s)


def assert_no_invented_water(mb: dict, summary: dict) -> None:
    """Per step, infiltration <= rain (relative round-off 1e-9 of the step's rain, 1e-18 m2 absolute),
    and every node's inflow <= its share of the rain (the solver's own guard, column rain_excess)."""
    assert np.all(mb["infiltration"] <= mb["rain"] * (1 + 1e-9) + 1e-18), \
        f"infiltration above rain by up to {np.max(mb['infiltration'] - mb['rain']):.3g} m2"
    assert np.all(mb["runoff"] >= -1e-9 * mb["rain"] - 1e-18)
    assert np.all(mb["rain_excess"] <= 1e-9 * np.maximum(mb["rain"], 1e-9))
    assert summary["rain_excess_max"] <= 1e-9 * summary["rain"]


def _dry_start_column(tmp_path, psi0: float, q: float, t_end: float) -> tuple[dict, dict]:
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.01, [0.0, 1.0], 0.01, nx=1)
    scene = _sand_column([{"start": 0.0, "end": t_end, "intensity": q}], t_end)
    scene["initial"] = {"type": "pressure_head", "value": psi0}
    return scene, tags


def test_park_column_takes_exactly_the_rain(freefem, tmp_path):
    """Issue 11: the Park sand (K_s 1.3e-4 m/s = 468 mm/h) under 30 mm/h from psi0 = -1 m cannot
    pond: it takes exactly the rain (1e-9 relative), with zero ponding starts and zero runoff.
    Before the in-iteration release the first rain step drew water through psi = 0 heads."""
    q, t_end = 30e-3 / 3600, 3600.0
    scene, tags = _dry_start_column(tmp_path, -1.0, q, t_end)
    summary, out = solve_ok(tmp_path, scene, tags)
    check_physical(out, summary, t_end, [PARK_SAND])
    assert summary["rain"] == pytest.approx(q * t_end * 0.01, rel=1e-9)
    assert summary["infiltration"] == pytest.approx(summary["rain"], rel=1e-9)
    assert abs(summary["runoff"]) <= 1e-9 * summary["rain"]
    assert summary["ponding_starts"] == 0
    assert_no_invented_water(read_csv(out / "mass_balance.csv"), summary)


@pytest.mark.parametrize("psi0", [-10.0, -100.0])
@pytest.mark.parametrize("factor", [30e-3 / 3600 / PARK_SAND["K_s"], 2.0])
def test_first_rain_step_from_very_dry_start(freefem, tmp_path, psi0, factor):
    """The switch at the first rain step from a very dry start (psi0 = -10 and -100 m): at 30 mm/h
    (0.064 K_s) nothing ponds and the infiltration is the rain; at 2 K_s the surface ponds, runs
    off, and no step takes more than the rain. Mass closes (1e-6), theta bounded."""
    ks = PARK_SAND["K_s"]
    t_end = 1800.0
    scene, tags = _dry_start_column(tmp_path, psi0, factor * ks, t_end)
    summary, out = solve_ok(tmp_path, scene, tags)
    check_physical(out, summary, t_end, [PARK_SAND])
    mb = read_csv(out / "mass_balance.csv")
    assert_no_invented_water(mb, summary)
    print(f"psi0 {psi0} m, rain {factor:.3f} K_s: ponding starts {summary['ponding_starts']}, runoff "
          f"{summary['runoff'] / summary['rain']:.3f} of the rain, first step infiltration/rain "
          f"{mb['infiltration'][0] / mb['rain'][0]:.6f}, steps {summary['steps']}, rejected {summary['rejected_steps']}")
    if factor < 1:
        assert summary["ponding_starts"] == 0
        assert summary["infiltration"] == pytest.approx(summary["rain"], rel=1e-9)
    else:
        assert summary["ponding_starts"] >= 1 and summary["runoff"] > 0.1 * summary["rain"]


def test_invented_water_guard_fails_the_run(freefem, tmp_path):
    """The guard can fail: with the head -> flux release switched off (-rich.release 0), a node that
    ponded under 2 K_s keeps its psi = 0 head when the rain drops to 0.1 K_s and draws water that
    the rain never gave; the run stops with exit 6, failure.json saying invented_water, and no
    summary.json."""
    ks = PARK_SAND["K_s"]
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.01, [0.0, 1.0], 0.01, nx=1)
    scene = _sand_column([{"start": 0.0, "end": 600.0, "intensity": 2 * ks},
                          {"start": 600.0, "end": 1200.0, "intensity": 0.1 * ks}], 1200.0)
    write_freefem_input(scene, tags, tmp_path / "input.txt")
    proc = run_richards(tmp_path / "mesh.msh", tmp_path / "input.txt", tmp_path / "out", timeout=120,
                        extra_args=("-rich.release", "0"))
    assert proc.returncode == 6, proc.stdout[-2000:]
    assert json.loads((tmp_path / "out" / "failure.json").read_text())["reason"] == "invented_water"
    assert not (tmp_path / "out" / "summary.json").exists()


def _sand_over_stone(rain_end: float, end: float, psi0: float) -> dict:
    """Sand (0.5 m) over 5 cm crushed stone, free-drainage base, rain 0.5 K_s of the sand until
    ``rain_end``, uniform initial head ``psi0``, fields at ``end``."""
    return {"materials": {"sand": {"hydraulic": PARK_SAND}, "stone": {"hydraulic": STONE}},
            "section": {"layers": [{"name": "layer_0", "material": "stone", "bottom": 0.0},
                                   {"name": "layer_1", "material": "sand", "bottom": 0.05}]},
            "boundaries": column_boundaries(2, {"type": "free_drainage"}, {"type": "rainfall"}),
            "rainfall": [{"start": 0.0, "end": rain_end, "intensity": 0.5 * PARK_SAND["K_s"]}],
            "initial": {"type": "pressure_head", "value": psi0},
            "time": {"end": end, "output_times": [end]}, "sensors": {},
            "infiltration": {"dt_initial": 0.1, "dt_min": 1e-4, "dt_max": 60.0}}


def test_compiled_system_matches_freefem_varf(freefem, tmp_path):
    """The compiled assembly + CHOLMOD (freefem/plugins/RichardsP1.cpp, the default) against the
    FreeFEM varf assembly + UMFPACK path (-rich.linear varf), an independent assembly and solver:
    sand over crushed stone (two materials, K_s ratio 1000) on an unstructured mesh, rain then
    drainage. Same steps and iterations, heads within 1e-9 m, storages within 1e-12 relative."""
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.2, [0.0, 0.05, 0.55], [0.01, 0.02], structured=False)
    scene = _sand_over_stone(rain_end=900.0, end=1800.0, psi0=-0.3)
    write_freefem_input(scene, tags, tmp_path / "input.txt")
    res = {}
    for lin in ("cholmod", "varf"):
        proc = run_richards(tmp_path / "mesh.msh", tmp_path / "input.txt", tmp_path / lin, csv_fields=True,
                            timeout=240, extra_args=("-rich.linear", lin))
        assert proc.returncode == 0, proc.stdout[-2000:]
        res[lin] = (read_summary(tmp_path / lin), read_nodal_csv(tmp_path / lin, 1800.0))
    (sc, fc), (sv, fv) = res["cholmod"], res["varf"]
    assert sc["linear_solver"] == "cholmod" and sc["cholmod_fallbacks"] == 0 and sv["linear_solver"] == "varf"
    assert (sc["steps"], sc["iterations"]) == (sv["steps"], sv["iterations"])
    assert np.max(np.abs(fc["psi"] - fv["psi"])) < 1e-9
    assert sc["storage_final"] == pytest.approx(sv["storage_final"], rel=1e-12)
    assert sc["drainage"] == pytest.approx(sv["drainage"], rel=1e-9)


def test_hard_ponding_off(freefem, tmp_path):
    """Without the ponding switch, 2 K_s is forced into the sand: all rain infiltrates (no runoff),
    the surface head rises above 0, mass still closes."""
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.01, [0.0, 1.0], 0.02, nx=1)
    ks = PARK_SAND["K_s"]
    summary, out = solve_ok(tmp_path, _sand_column([{"start": 0.0, "end": 600.0, "intensity": 2 * ks}], 600.0,
                                                   ponding=False), tags)
    check_physical(out, summary, 600.0, [PARK_SAND])
    assert summary["runoff"] == pytest.approx(0.0, abs=1e-12)
    assert summary["ponding_starts"] == 0
    assert summary["psi_max"] > 0.0


def test_hard_contrast(freefem, tmp_path):
    """Sand (0.5 m) over 5 cm crushed stone (K_s ratio 1000), rain 0.5 K_s for 30 min then
    drainage through the free-drainage base: theta bounded, mass closes, the stone passes water."""
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.01, [0.0, 0.05, 0.55], [0.005, 0.01], nx=1)
    scene = _sand_over_stone(rain_end=1800.0, end=3600.0, psi0=-0.02)
    summary, out = solve_ok(tmp_path, scene, tags)
    check_physical(out, summary, 3600.0, [PARK_SAND, STONE])
    print(f"contrast: drainage {summary['drainage']:.4g} m2, min dt {summary['dt_min_used']} s, "
          f"rejected {summary['rejected_steps']}")
    assert summary["drainage"] > 0.5 * summary["rain"]
    assert summary["dt_min_used"] >= 1e-4


def test_seepage_face(freefem, tmp_path):
    """Box 1 m x 1 m, total head 0.8 m on the left, seepage face on the right, no flow top and
    bottom: water leaves only through the lower part of the right face, whose nodes hold psi <= 0;
    at steady state the inflow equals the seepage outflow."""
    tags = layered_rectangle(tmp_path / "mesh.msh", 1.0, [0.0, 1.0], 0.05)
    mat = {"model": "van_genuchten", "K_s": 1e-5, "theta_s": 0.368, "theta_r": 0.102, "alpha": 3.35, "n": 2.0, "l": 0.5}
    scene = {"materials": {"soil": {"hydraulic": mat}},
             "section": {"layers": [{"name": "layer_0", "material": "soil", "bottom": 0.0}]},
             "boundaries": [{"name": "bottom", "condition": {"type": "no_flow"}},
                            {"name": "top", "condition": {"type": "no_flow"}},
                            {"name": "left_0", "condition": {"type": "total_head", "value": 0.8}},
                            {"name": "right_0", "condition": {"type": "seepage_face"}}],
             "rainfall": [], "initial": {"type": "hydrostatic", "water_table": 0.3},
             "time": {"end": 4.0e6, "output_times": [4.0e6]}, "sensors": {},
             "infiltration": {"dt_initial": 10.0, "dt_max": 2.0e5}}
    summary, out = solve_ok(tmp_path, scene, tags)
    f = read_nodal_csv(out, 4.0e6)
    right = np.abs(f["x"] - 1.0) < 1e-9
    assert f["psi"][right].max() <= 1e-9
    wet = right & (np.abs(f["psi"]) < 1e-12)
    assert wet.sum() >= 2 and f["y"][wet].max() < 0.8      # seepage face below the left water level
    assert summary["seepage_starts"] >= 1 and summary["seepage"] > 0
    mb = read_csv(out / "mass_balance.csv")
    last = mb["dt"][-1]
    assert mb["seepage"][-1] / last == pytest.approx(mb["head_inflow"][-1] / last, rel=1e-3)
    assert summary["mass_error_max"] < MASS_TOL


def test_rain_on_slope(freefem, tmp_path):
    """Rain on a sloped surface is per unit horizontal area: over a section 2 m wide the rain
    volume is q T 2 m whatever the slope; ponding-free, mass closes on an unstructured mesh with
    rainfall, seepage face, free drainage and no-flow labels together."""
    pts = [(0.0, 0.0), (2.0, 0.0), (2.0, 0.3), (1.0, 0.8), (0.0, 0.8)]
    names = ["base", "toe", "slope", "crest", "back"]
    tags = polygon_mesh(tmp_path / "mesh.msh", pts, names, 0.05)
    q, t_end = 30e-3 / 3600, 1800.0
    scene = {"materials": {"sand": {"hydraulic": PARK_SAND}},
             "section": {"layers": [{"name": "soil", "material": "sand", "bottom": 0.0}]},
             "boundaries": [{"name": "base", "condition": {"type": "free_drainage"}},
                            {"name": "toe", "condition": {"type": "seepage_face"}},
                            {"name": "slope", "condition": {"type": "rainfall"}},
                            {"name": "crest", "condition": {"type": "rainfall"}},
                            {"name": "back", "condition": {"type": "no_flow"}}],
             "rainfall": [{"start": 0.0, "end": t_end, "intensity": q}],
             "initial": {"type": "theta", "value": 0.051},
             "time": {"end": t_end, "output_times": [t_end]}, "sensors": {"C": [1.5, 0.3]},
             "infiltration": {"dt_initial": 0.1, "dt_min": 1e-4, "dt_max": 60.0}}
    summary, out = solve_ok(tmp_path, scene, tags)
    check_physical(out, summary, t_end, [PARK_SAND])
    assert summary["rain"] == pytest.approx(q * t_end * 2.0, rel=1e-9)
    assert summary["infiltration"] == pytest.approx(summary["rain"], rel=1e-9)


def test_rain_factor_per_segment(freefem, tmp_path):
    """Rain that varies along the surface: each rainfall segment gets rain_factor x the schedule's
    intensity per unit horizontal area, so the rain volume is q T sum_k f_k L_k (L_k horizontal
    length: slope 2 m, crest 1 m; swapping the factors would give 3.3 instead of 5.4 q T m).
    Tolerance 1e-9: the nodal weights int phi_i |n_y| ds sum to L_k exactly (round-off only)."""
    pts = [(0.0, 0.0), (3.0, 0.0), (3.0, 0.3), (1.0, 0.8), (0.0, 0.8)]
    names = ["base", "toe", "slope", "crest", "back"]
    tags = polygon_mesh(tmp_path / "mesh.msh", pts, names, 0.1)
    q, t_end, f_slope, f_crest = 30e-3 / 3600, 600.0, 2.5, 0.4     # 2.5 q = 0.16 K_s: no ponding
    scene = {"materials": {"sand": {"hydraulic": PARK_SAND}},
             "section": {"layers": [{"name": "soil", "material": "sand", "bottom": 0.0}]},
             "boundaries": [{"name": "base", "condition": {"type": "no_flow"}},
                            {"name": "toe", "condition": {"type": "no_flow"}},
                            {"name": "slope", "condition": {"type": "rainfall", "rain_factor": f_slope}},
                            {"name": "crest", "condition": {"type": "rainfall", "rain_factor": f_crest}},
                            {"name": "back", "condition": {"type": "no_flow"}}],
             "rainfall": [{"start": 0.0, "end": t_end, "intensity": q}],
             "initial": {"type": "pressure_head", "value": -0.3},
             "time": {"end": t_end, "output_times": [t_end]}, "sensors": {},
             "infiltration": {"dt_initial": 1.0, "dt_max": 60.0}}
    summary, out = solve_ok(tmp_path, scene, tags)
    check_physical(out, summary, t_end, [PARK_SAND])
    expected = q * t_end * (f_slope * 2.0 + f_crest * 1.0)
    assert summary["rain"] == pytest.approx(expected, rel=1e-9)
    assert summary["infiltration"] == pytest.approx(expected, rel=1e-9)
    assert summary["ponding_starts"] == 0
    # closed box: the storage gains exactly the rain, to the solver's mass tolerance (1e-6)
    gain = summary["storage_final"] - summary["storage_initial"]
    assert gain == pytest.approx(expected, rel=MASS_TOL)


def test_inflow_boundary_flux(freefem, tmp_path):
    """A prescribed inflow (bedrock exfiltration) on an inclined base: rain_factor x the rainfall
    intensity per unit boundary LENGTH (the base is sqrt(1.25) m long, 1 m wide), following the
    schedule (two intervals, a gap, half intensity), with no ponding switch: the head at the base
    rises above 0. Volume exact to 1e-9 (nodal weights sum to the length); storage gain equal to
    it within the solver's mass tolerance (1e-6) in a box closed everywhere else."""
    pts = [(0.0, 0.0), (1.0, 0.5), (1.0, 1.5), (0.0, 1.5)]
    names = ["base", "right", "top", "left"]
    tags = polygon_mesh(tmp_path / "mesh.msh", pts, names, 0.05)
    q, f = 2.0e-5, 2.0                                   # inflow 4e-5 m/s = 0.3 K_s
    rain = [{"start": 0.0, "end": 1200.0, "intensity": q}, {"start": 1800.0, "end": 3600.0, "intensity": 0.5 * q}]
    scene = {"materials": {"sand": {"hydraulic": PARK_SAND}},
             "section": {"layers": [{"name": "soil", "material": "sand", "bottom": 0.0}]},
             "boundaries": [{"name": "base", "condition": {"type": "inflow", "rain_factor": f}},
                            {"name": "right", "condition": {"type": "no_flow"}},
                            {"name": "top", "condition": {"type": "no_flow"}},
                            {"name": "left", "condition": {"type": "no_flow"}}],
             "rainfall": rain, "initial": {"type": "hydrostatic", "water_table": 0.2},
             "time": {"end": 3600.0, "output_times": [3600.0]}, "sensors": {"B": [0.95, 0.5]},
             "infiltration": {"dt_initial": 1.0, "dt_max": 60.0}}
    summary, out = solve_ok(tmp_path, scene, tags)
    check_physical(out, summary, 3600.0, [PARK_SAND])
    length = math.hypot(1.0, 0.5)
    expected = f * length * (q * 1200.0 + 0.5 * q * 1800.0)
    assert summary["rain"] == pytest.approx(expected, rel=1e-9)
    assert summary["infiltration"] == pytest.approx(expected, rel=1e-9)
    gain = summary["storage_final"] - summary["storage_initial"]
    assert gain == pytest.approx(expected, rel=MASS_TOL)
    # the flux does not stop at psi = 0 (no ponding switch, which would hold it at 0 exactly): the
    # upper base corner, at psi = -0.3 m at the start, ends above 0 (0.048 m in the run of
    # 2026-12-15); 0.01 m leaves room for mesh and time-step changes
    fld = read_nodal_csv(out, 3600.0)
    corner = (np.abs(fld["x"] - 1.0) < 1e-9) & (np.abs(fld["y"] - 0.5) < 1e-9)
    assert corner.sum() == 1 and fld["psi"][corner][0] > 0.01
    assert summary["ponding_starts"] == 0 and summary["runoff"] == pytest.approx(0.0, abs=1e-15)


# ---------------------------------------------------------------------------------------------
# failure contract
# ---------------------------------------------------------------------------------------------
def test_dt_floor_exits_nonzero(freefem, tmp_path):
    """A run that cannot converge stops at dt_min with exit code 3, no summary.json, failure.json."""
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.01, [0.0, 1.0], 0.05, nx=1)
    scene = _sand_column([{"start": 0.0, "end": 100.0, "intensity": 1e-5}], 100.0)
    scene["infiltration"].update({"tol_head": 1e-300, "tol_theta": 1e-300, "max_iterations": 3,
                                  "iter_low": 1, "iter_high": 2, "dt_initial": 1.0, "dt_min": 0.1})
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "summary.json").write_text('{"status": "ok"}')     # stale, must go
    proc, out = solve(tmp_path, scene, tags)
    assert proc.returncode == 3
    assert "dt_min" in proc.stdout
    assert not (out / "summary.json").exists()
    fail = json.loads((out / "failure.json").read_text())
    assert fail["status"] == "failed" and fail["reason"] == "dt_min"


def test_mass_tolerance_exits_nonzero(freefem, tmp_path):
    """A loose residual tolerance with an impossible mass_tolerance: exit 5, no summary.json."""
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.01, [0.0, 1.0], 0.05, nx=1)
    scene = _sand_column([{"start": 0.0, "end": 600.0, "intensity": 1e-5}], 600.0)
    scene["infiltration"].update({"tol_theta": 1e-3, "tol_head": 1e-2, "mass_tolerance": 1e-300})
    proc, out = solve(tmp_path, scene, tags)
    assert proc.returncode == 5, proc.stdout[-2000:]
    assert not (out / "summary.json").exists()
    assert json.loads((out / "failure.json").read_text())["reason"] == "mass_balance"


def test_bad_input_exits_nonzero(freefem, tmp_path):
    tags = layered_rectangle(tmp_path / "mesh.msh", 0.01, [0.0, 1.0], 0.1, nx=1)
    scene = _sand_column([], 10.0)
    scene["boundaries"].append({"name": "ghost", "condition": {"type": "no_flow"}})  # label 5: not in mesh
    proc, out = solve(tmp_path, scene, tags)
    assert proc.returncode == 2
    assert "not in the mesh" in proc.stdout
    assert not (out / "summary.json").exists()
