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

import copy
import json
import time
from pathlib import Path

import meshio
import numpy as np
import pytest

from slidechain.core import fields
from slidechain.stability import fs_time
from slidechain.infiltration import solve as ir
from slidechain.core import scene as sc

DATA = Path(__file__).parent / "data"


def _write_fields(folder: Path, t: float, scale: float) -> None:
    pts = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    f = lambda a: np.array([a, 2 * a, 3 * a]) * scale
    (folder / fields.FIELDS).mkdir(exist_ok=True)
    meshio.write(folder / fields.FIELDS / fields.field_name(t), meshio.Mesh(pts, [("triangle", np.array([[0, 1, 2]]))],
                                                         point_data={"psi": f(-1.0), "theta": f(0.1),
                                                                     "S": f(0.2)}))


def test_snapshots_interpolate_linearly_in_time(tmp_path):
    for t in (0.0, 100.0, 300.0):
        _write_fields(tmp_path, t, 1.0 + t / 100.0)
    fields.write_fields_manifest(tmp_path, [0.0, 100.0, 300.0])
    # an earlier run's snapshot at another time: not in the manifest, so never read
    _write_fields(tmp_path, 200.0, 1000.0)
    s = fields.Snapshots(tmp_path)
    assert s.times == [0.0, 100.0, 300.0]
    got = s.at(200.0)
    np.testing.assert_allclose(got["psi"], -np.array([1, 2, 3]) * 3.0, rtol=1e-6)
    np.testing.assert_allclose(s.at(50.0)["theta"], 0.1 * np.array([1, 2, 3]) * 1.5, rtol=1e-6)
    np.testing.assert_allclose(s.at(1e9)["S"], 0.2 * np.array([1, 2, 3]) * 4.0, rtol=1e-6)


def test_snapshot_times_cover_the_rain_for_stability():
    scene = sc.load_scene(DATA / "wet_slope.yaml")
    times = ir.snapshot_times(scene)
    assert times[0] == 0.0 and times[-1] == 21600.0
    assert {3600.0, 5400.0, 7200.0, 19800.0} <= set(times)


def test_snapshots_need_the_manifest(tmp_path):
    _write_fields(tmp_path, 0.0, 1.0)
    with pytest.raises(FileNotFoundError, match="fields.json: missing"):
        fields.Snapshots(tmp_path)
    fields.write_fields_manifest(tmp_path, [0.0])
    (tmp_path / fields.FIELDS / "fields_0.vtu").unlink()
    with pytest.raises(FileNotFoundError, match="listed in .*fields.json but missing"):
        fields.Snapshots(tmp_path)


def test_snapshot_file_names_are_unique():
    scene = sc.load_scene(DATA / "wet_slope.yaml")
    scene["time"]["output_times"] = [3600.3]      # takes fields_3600: the rain onset is left out
    times = ir.snapshot_times(scene)
    assert 3600.3 in times and 3600.0 not in times
    assert len({fields.field_name(t) for t in times}) == len(times)
    scene["time"]["output_times"] = [100.2, 100.4]
    with pytest.raises(ValueError, match="would both be written to fields_100.vtu"):
        ir.snapshot_times(scene)


def test_stability_stage_clears_an_earlier_runs_ssr_folders(tmp_path):
    fs_time.run_dir(tmp_path, 3600.0).mkdir(parents=True)
    (fs_time.run_dir(tmp_path, 3600.0) / "summary.json").write_text("{}")
    (tmp_path / "ssr_5400").mkdir()                 # the layout before ssr/<t>/
    (tmp_path / "ssr_5400" / "summary.json").write_text("{}")
    (tmp_path / "failed_mass.vtu").write_text("old")
    (tmp_path / "dry").mkdir()                    # the dry-scene stage's folder: not ours
    fs_time.clear_outputs(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["dry"]


# The chain fixtures (wet_run, runout, foam_runout) live in tests/conftest.py, session-scoped:
# tests/test_report.py reads the same results folder without a second chain run.
def test_edited_scene_reruns_on_exactly_its_own_fields(wet_run, tmp_path):
    """The issue's reproduction at the stage level: the wet slope's infiltration folder (run
    with stability.field_interval = 1800 s), the scene edited to 3600 s and another K_s, the
    infiltration rerun into the same folder. F_S(t) reads the infiltration folder only through
    Snapshots, so it must see exactly the new run's times and files, as from a clean folder
    (it used to read every fields_*.vtu: failure at 18600 s instead of 17100 s)."""
    import shutil

    scene, d, _, _ = wet_run
    stale = tmp_path / "infiltration"
    shutil.copytree(d / "infiltration", stale)
    old_times = fields.read_fields_manifest(stale)
    edited = copy.deepcopy(scene)
    edited["stability"]["field_interval"] = 3600.0
    edited["materials"]["silt"]["hydraulic"]["K_s"] = 2.0e-5
    new_times = ir.snapshot_times(edited)
    assert set(t for t, _ in old_times) - set(new_times)      # the old run wrote other times
    t0 = time.time()
    ir.run(edited, d / "mesh", stale)
    snaps = fields.Snapshots(stale)
    assert snaps.times == new_times
    assert sorted(p.name for p in (stale / fields.FIELDS).glob("fields_*")) == sorted(fields.field_name(t) for t in new_times)
    assert all(p.stat().st_mtime >= t0 - 1 for p in snaps.files)   # every one written by this run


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


# ---- transition and propagation of the failed mass (slidechain/runout/transition.py, slidechain/runout/sph.py)


def test_transition_carries_the_failed_mass_and_its_saturation(runout):
    from slidechain.runout import transition

    scene, d, rec, _ = runout
    failure = json.loads((d / "stability" / "failure.json").read_text())
    # the lattice loses at most the dx/2 band along the slip: reported, and made up by mass_scale
    assert 0.85 <= rec["lattice_area_ratio"] <= 1.05
    assert rec["mass_scale"] == pytest.approx(1.0 / rec["lattice_area_ratio"], rel=1e-12)
    assert rec["mean_S_particles"] == pytest.approx(failure["mean_S"], abs=0.02)
    # eq. 16 with the silt's default grain properties (rho_p 2650, kappa 0.4): the particles carry
    # the failed polygon's area x its bulk density at the failed mass's mean S within 0.5 % (issue
    # 12; the rest is the P1 sampling of S at the particles against the area mean: 0.02 in S is
    # 8 kg/m3 in 1970, 0.4 %)
    S = np.loadtxt(d / "runout" / rec["particles_file"], delimiter=",", skiprows=1)[:, 2]
    rho_b = 0.6 * 2650.0 + 0.4 * S * 1000.0
    assert rec["mass_kg_per_m"] == pytest.approx(np.sum(rho_b) * rec["dx"] ** 2 * rec["mass_scale"], rel=1e-6)
    polygon_mass = failure["area_m2"] * (0.6 * 2650.0 + 0.4 * failure["mean_S"] * 1000.0)
    assert rec["mass_kg_per_m"] == pytest.approx(polygon_mass, rel=5e-3)
    # the SPH case's densities carry the scale (the SPH's particle mass is rho0 dx^2)
    case = json.loads((d / "runout" / rec["cases"]["saturation_power_law"]).read_text())
    assert case["density"]["rho_p"] == pytest.approx(2650.0 * rec["mass_scale"], rel=1e-12)
    # a slip surface that does not fold back (a graph y(x) between its exits), to 1e-9 m
    assert transition.fold_back(np.asarray(failure["slip_polyline"], float)) < 1e-9
    terrain = np.loadtxt(d / "runout" / rec["terrain_file"], delimiter=",", skiprows=1)
    assert np.all(np.diff(terrain[:, 0]) > 0)
    # the bed reaches the front's energy line (H / BED_MU_MIN beyond the centroid) downslope
    assert terrain[0, 0] == pytest.approx(min(rec["bed_end_x"], scene["section"]["x_left"]))
    assert terrain[-1, 0] == scene["section"]["x_right"]
    assert rec["front_direction"] == "-x"  # this slope faces -x


def test_transition_writes_the_bed_the_scene_asks_for(runout, tmp_path):
    """runout.bed_friction_angle 0 (the schema's default): the paper's Navier slip bed; > 0: a
    Coulomb contact of tan(angle) on free-slip walls (transition.py, BED_FRICTION), the angle in
    transition.json."""
    from slidechain.runout import transition

    scene, d, rec, _ = runout
    assert scene["runout"]["bed_friction_angle"] == 0.0 and rec["bed_friction_angle_deg"] == 0.0
    case = json.loads((d / "runout" / rec["cases"]["saturation_power_law"]).read_text())
    assert case["walls"] == {"boundary": "navier_slip", "slip_length": scene["runout"]["slip_length"],
                             "terrain": "terrain.csv"}
    coulomb = json.loads(json.dumps(scene))
    coulomb["runout"]["bed_friction_angle"] = 30.0
    rec30 = transition.build(coulomb, d / "stability", tmp_path / "runout")
    assert rec30["bed_friction_angle_deg"] == 30.0
    for law in scene["runout"]["rheologies"]:
        case = json.loads((tmp_path / "runout" / rec30["cases"][law]).read_text())
        assert case["walls"]["boundary"] == "free_slip" and "slip_length" not in case["walls"]
        assert case["walls"]["friction"] == pytest.approx(np.tan(np.radians(30.0)), rel=1e-12)


def test_transition_sets_the_pressure_floor_the_scene_asks_for(runout, tmp_path):
    """runout.pressure_floor 0 (the schema's default): the SPH's floor of the laws of I is the
    weight of half a particle layer, rho_b g dx / 2, rho_b the particles' mean bulk density of
    eq. 16 (computed here from particles.csv with the silt's default grain: rho_p 2650, kappa
    0.4), times mass_scale like every stress of the case (transition.py, PRESSURE_FLOOR), to 1e-8
    (particles.csv holds S to 1e-6, the transition used it unrounded); > 0: that value (times
    mass_scale, to 1e-12) in the SPH and in interFoam; Bingham has none."""
    from slidechain.runout import transition

    scene, d, rec, _ = runout
    S = np.loadtxt(d / "runout" / rec["particles_file"], delimiter=",", skiprows=1)[:, 2]
    layer = np.mean(0.6 * 2650.0 + 0.4 * S * 1000.0) * 9.81 * rec["dx"] / 2.0
    assert scene["runout"]["pressure_floor"] == 0.0
    assert rec["pressure_floor_Pa"] == pytest.approx(layer, rel=1e-8)
    case = json.loads((d / "runout" / rec["cases"]["saturation_power_law"]).read_text())
    assert case["rheology_coeffs"]["p_min"] == pytest.approx(rec["pressure_floor_Pa"] * rec["mass_scale"], rel=1e-12)
    bing = json.loads((d / "runout" / rec["cases"]["bingham_biviscous"]).read_text())
    assert "p_min" not in bing["rheology_coeffs"]
    fixed = json.loads(json.dumps(scene))
    fixed["runout"]["pressure_floor"] = 25.0
    fixed["runout"]["rheologies"] = ["saturation_power_law", "mu_i"]
    rec25 = transition.build(fixed, d / "stability", tmp_path / "runout")
    assert rec25["pressure_floor_Pa"] == 25.0
    # interFoam: 10 Pa by default (test_interfoam_keeps_its_own_pressure_floor), the fixed value else
    assert transition.interfoam_pressure_floor(fixed["runout"]) == 25.0
    assert transition.interfoam_pressure_floor(scene["runout"]) == transition.P_MIN_DEFAULT
    for law in fixed["runout"]["rheologies"]:
        case = json.loads((tmp_path / "runout" / rec25["cases"][law]).read_text())
        assert case["rheology_coeffs"]["p_min"] == pytest.approx(25.0 * rec25["mass_scale"], rel=1e-12)


def test_sph_runout_stops_by_kinetic_energy_on_the_bed(runout):
    """The SPH run of the failed mass ends with a deposit: stopped by the kinetic-energy
    criterion (KE below 1 % of its peak for 0.5 s, slidechain/runout/transition.py), not by the end time,
    with the front short of the bed's end and nothing lost; the front travels no further than a
    frictionless block could in that time (its slope distance 0.5 g sin(beta) t^2 bounds the
    horizontal travel too), and the final KE is below 1 % of the peak."""
    scene, d, rec, metrics = runout
    beta = np.arctan2(2.0, 3.0)  # the test slope: 2 m up over 3 m
    for law, m in metrics.items():
        print(f"SPH {law}: stopped by {m['stopped_by']} at {m['t_end']:.3f} s, runout {m['runout']:.3f} m, "
              f"peak KE {m['peak_ke']:.4g}, {m['steps']} steps, {m['wall_time_s']:.1f} s, {len(m['attempts'])} run(s)")
        assert m["status"] == "ok" and m["stopped_by"] == "kinetic_energy", law
        assert m["t_end"] < scene["runout"]["end_time"], law
        assert m["removed_particles"] == 0 and m["particles"] == rec["particles"]
        assert not m["attempts"][-1]["reached_bed_end"]
        assert m["final_ke"] < 0.01 * m["peak_ke"]
        bound = 0.5 * 9.81 * np.sin(beta) * m["t_end"] ** 2  # frictionless block on the slope
        assert 0.0 < m["runout"] <= bound, (law, m["runout"], bound)


# ---- interFoam cross-check of the same failed mass (slidechain/runout/interfoam/run.py) and the report


def test_interfoam_conserves_the_slide_and_moves_it_downslope(foam_runout):
    """MULES keeps the phase fraction conservative and bounded: the slide's volume balance
    (final + outflow - initial) must close to 1e-3 (measured: 2.5e-6); the front moves downslope, no faster than a
    frictionless block on the 2:3 slope."""
    scene, d, rec, _, foam, _ = foam_runout
    t = scene["runout"]["interfoam_end_time"]   # the sliding phase only (tests/data/wet_slope.yaml)
    bound = 0.5 * 9.81 * np.sin(np.arctan2(2.0, 3.0)) * t ** 2
    failure = json.loads((d / "stability" / "failure.json").read_text())
    for law, m in foam.items():
        print(f"interFoam {law}: {m['cells']} cells, {m['steps']} steps, {m['wall_time_s']:.1f} s, "
              f"volume change {m['volume_change']:.1e}, runout {m['runout']:.3f} m, travel {m['centroid_travel']:.3f} m")
        assert m["status"] == "ok" and m["t_end"] == pytest.approx(t)
        assert abs(m["volume_change"]) < 1e-3, law
        # the initial slide fills the failed polygon (cell centres inside it), within one cell row
        assert m["volume_initial_m2"] == pytest.approx(failure["area_m2"], rel=0.05)
        assert m["front_final"] < m["front_initial"]          # this slope faces -x
        assert 0.0 < m["centroid_travel"] <= bound, (law, m["centroid_travel"], bound)


def test_interfoam_keeps_its_own_pressure_floor(foam_runout):
    """The SPH's layer floor (rho_b g dx / 2) does not carry over to interFoam, whose cell-centred
    pressure holds the weight above each cell's centre: the case's transportProperties give the
    library's 10 Pa (transition.P_MIN_DEFAULT), and the other coefficients the SPH case's divided
    by mass_scale (relative 1e-12)."""
    import re

    from slidechain.runout import transition

    _, d, rec, _, _, _ = foam_runout
    text = (d / "runout" / "foam_saturation_power_law" / "case" / "constant" / "transportProperties").read_text()
    block = text[text.index("slidechainRheologyCoeffs"):]

    def value(key: str) -> float:
        return float(re.search(rf"\b{key}\s+([^;\s]+);", block).group(1))

    assert value("p_min") == transition.P_MIN_DEFAULT
    case = json.loads((d / "runout" / rec["cases"]["saturation_power_law"]).read_text())
    for k in ("rho_p", "mu_max"):
        assert value(k) == pytest.approx(case["rheology_coeffs"][k] / rec["mass_scale"], rel=1e-12)
    assert case["rheology_coeffs"]["p_min"] / rec["mass_scale"] > 10 * transition.P_MIN_DEFAULT


def test_sph_and_interfoam_agree_on_the_same_failed_mass(foam_runout):
    """Two independent discretisations of the same mass, law and terrain: SPH particles with a
    Navier-slip wall, interFoam cells on a no-slip staircase bed. Tolerances: kinetic energy per
    unit mass and centroid travel within 20 % (measured -7.8/-9.2 % and -8.8/-9.5 % for the two
    laws; -11.0/-9.2 % since the SPH carries the polygon's mass, 2026-12-16), the kinetic energy
    history within 10 % of the SPH peak in the compared window (RMS; measured 5.4/4.5 %: the same
    ~10 % specific-KE difference; before the particle masses carried the polygon's mass the ~10 %
    mass deficit of the lattice hid it, 0.8/0.5 %, and since interFoam covers only the sliding
    phase the full-run SPH peak would hide it again, 1.6/1.3 %).
    The front itself is compared only through the report: at 0.4 s the mass has moved a few
    spacings, and each solver's front is defined to within one spacing."""
    _, _, _, _, _, comparison = foam_runout
    assert comparison["status"] == "ok"
    for law, r in comparison["rheologies"].items():
        print(law, {k: round(v, 4) for k, v in r.items() if isinstance(v, float)})
        assert abs(r["final_specific_ke_difference"]) < 0.20, law
        assert abs(r["centroid_travel_difference"]) < 0.20, law
        assert r["ke_rms_over_sph_peak"] < 0.10, law
        # all of both masses stayed on the section during the 0.4 s: nothing to warn about
        assert r["warning"] is None and r["fraction_left_the_domain"]["sph"] == 0.0
        assert abs(r["fraction_left_the_domain"]["interfoam"]) < 1e-9


def test_runout_cross_check_is_skipped_when_the_scene_did_not_fail(tmp_path):
    from slidechain.runout import compare as compare_runout
    from slidechain.runout.interfoam import run as run_interfoam

    ro = tmp_path / "runout"
    ro.mkdir()
    (ro / "transition.json").write_text(json.dumps({"status": "no_failure",
                                                    "message": "no failure within the simulated period"}))
    m = run_interfoam.run(ro / "transition.json", "saturation_power_law", ro / "foam_saturation_power_law",
                          tmp_path / "scene.json", tmp_path / "stability" / "failure.json")
    assert m == {"status": "skipped", "reason": "no failure within the simulated period"}
    assert json.loads((ro / "foam_saturation_power_law" / "metrics.json").read_text()) == m
    out = compare_runout.compare(ro, tmp_path / "report")
    assert out["status"] == "skipped"
    # the declared figure exists and is the one-line message figure (plotstyle.message_figure),
    # not a comparison drawn from nothing
    import matplotlib.image as mpimg

    img = mpimg.imread(tmp_path / "report" / "runout_comparison.png")
    assert img.shape[0] < 300                       # the one-line message figure (1.5 in high)


def test_runout_stages_clear_an_earlier_runs_files(tmp_path):
    """An earlier run's frames and series must not survive into this run's folder (the SPH
    frames were read as sorted(frames/*.vtu)[-1] from a folder never cleared)."""
    from slidechain.runout.interfoam import run as run_interfoam
    from slidechain.runout import sph as run_sph

    ro = tmp_path / "runout"
    ro.mkdir()
    (ro / "transition.json").write_text(json.dumps({"status": "no_failure", "message": "stood"}))
    for stage, name in ((run_sph, "sph_newtonian"), (run_interfoam, "foam_newtonian")):
        out = ro / name
        (out / "frames").mkdir(parents=True)
        old = ["series.csv", "deposit.csv", "metrics.json"]
        for f in old + (["frames/frame_00007.vtu", "sph.log"] if stage is run_sph else []):
            (out / f).write_text("old run")
        extra = (tmp_path / "scene.json", tmp_path / "failure.json") if stage is run_interfoam else ()
        m = stage.run(ro / "transition.json", "newtonian", out, *extra)
        assert m["status"] == "skipped"
        assert [str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()] == ["metrics.json"]


def test_sph_centroids_come_from_the_frames_of_this_run(tmp_path):
    from slidechain.runout import compare as compare_runout

    (tmp_path / "frames").mkdir()
    for k, x in ((0, 1.0), (1, 2.0), (9, 50.0)):     # frame 9: left over from a longer run
        pts = np.array([[x, 0.0, 0.0], [x + 1.0, 1.0, 0.0]])
        meshio.write(tmp_path / "frames" / f"frame_{k:05d}.vtu",
                     meshio.Mesh(pts, [("vertex", np.array([[0], [1]]))]))
    c0, c1 = compare_runout.sph_centroids(tmp_path, {"frames": ["frames/frame_00000.vtu",
                                                                "frames/frame_00001.vtu"]})
    np.testing.assert_allclose(c0, [1.5, 0.5])
    np.testing.assert_allclose(c1, [2.5, 0.5])
    with pytest.raises(FileNotFoundError, match="no frames listed"):
        compare_runout.sph_centroids(tmp_path, {})


def test_interfoam_names_a_rheology_without_a_case_before_running(tmp_path):
    from slidechain.runout.interfoam import run as run_interfoam

    (tmp_path / "transition.json").write_text(json.dumps({"status": "ok", "cases": {"bingham_biviscous": "c.json"}}))
    with pytest.raises(ValueError, match="no case for rheology 'mu_i'"):
        run_interfoam.run(tmp_path / "transition.json", "mu_i", tmp_path / "foam_mu_i",
                          tmp_path / "scene.json", tmp_path / "failure.json")
    assert not (tmp_path / "foam_mu_i" / "metrics.json").exists()


def test_transition_refuses_a_slip_surface_that_folds_back(tmp_path):
    """A failed polygon whose top is not the ground surface (a lens under soil that moves less,
    as found on a steep toe under a storm) would give an overhanging post-failure terrain: the
    transition must stop with the measured fold, before any particle or case is written."""
    from slidechain.runout import transition

    assert transition.fold_back(np.array([[0.0, 0.0], [1.0, 0.5], [2.0, 1.0]])) == 0.0
    lens = np.array([[3.5, 2.39], [4.44, 2.49], [4.4, 2.2], [3.1, 2.1]])   # upper exit -> back to the toe
    assert transition.fold_back(lens) == pytest.approx(4.44 - 3.5)
    scene = sc.load_scene(DATA / "wet_slope.yaml")
    st = tmp_path / "stability"
    st.mkdir()
    (st / "failure.json").write_text(json.dumps({"status": "failed", "slip_polyline": lens.tolist(),
                                                 "failed_polygon": lens.tolist()}))
    with pytest.raises(ValueError, match="folds back by 0.940 m"):
        transition.build(scene, st, tmp_path / "runout")
    assert not (tmp_path / "runout" / "transition.json").exists()
