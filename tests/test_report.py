"""The scene report (slidechain/report/summary.py): built from the wet test slope's chain (the session
fixture of tests/conftest.py, shared with tests/test_fs_time.py: no second chain run) it states
the failure time, the F_S minimum and the runout of each rheology and solver, each equal to the
number in the file it came from; the HTML page is self-contained; a scene that did not fail says
so on the first line and has no runout section."""
from __future__ import annotations

import copy
import csv
import json
import re

import numpy as np
import pytest

from slidechain.core.tables import read_columns
from slidechain.report import summary as rp

VERSIONS = {"FreeFEM": "test"}   # tool_versions() is checked once, on its own


@pytest.fixture(scope="module")
def wet_report(foam_runout, tmp_path_factory):
    from slidechain.stability import plot_slip

    scene, d, _, _, _, _ = foam_runout
    scene = copy.deepcopy(scene)
    # a declared reference (stability.reported_failures) to compare with
    scene["stability"]["reported_failures"] = [{"label": "test reference", "time": 20000.0}]
    yaml_text = "# CHOICE (test): a stated choice\n#   on two lines.\nscene: {name: wet_slope}\n"
    src = tmp_path_factory.mktemp("src") / "scene.yaml"
    src.write_text(yaml_text)
    report = d / "report"
    plot_slip.plot(scene, d / "stability", report / "slip_surface.png")
    rep = rp.write(scene, src, d, d / "benchmarks", report, versions=VERSIONS)
    return scene, d, rep, (report / "summary.md").read_text(), (report / "summary.html").read_text()


def test_report_states_the_failure_and_matches_its_sources(wet_report):
    scene, d, rep, md, _ = wet_report
    failure = json.loads((d / "stability" / "failure.json").read_text())
    with open(d / "stability" / "fs_vs_time.csv") as fh:
        fs = [float(r["fs_ssr"]) for r in csv.DictReader(fh)]
    assert rep["status"] == "failed" and rep["failure_time_s"] == failure["time"]
    assert rep["fs"]["fs_min"] == min(fs) and rep["fs"]["fs_initial"] == fs[0]
    first = md.splitlines()[0]
    m = re.match(r"# wet_slope: FAILED at t = (\S+) s \(([\d.]+) min\), F_S there (\S+)$", first)
    assert m, first
    assert float(m.group(1)) == failure["time"]
    with open(d / "stability" / "fs_vs_time.csv") as fh:     # F_S at the failure time, 4 digits
        at = [float(r["fs_ssr"]) for r in csv.DictReader(fh) if float(r["t_s"]) == failure["time"]]
    assert float(m.group(3)) == pytest.approx(at[0], abs=5e-5)
    assert rep["failed_mass"]["area_m2"] == failure["area_m2"]
    assert rep["failed_mass"]["mean_S"] == failure["mean_S"]
    assert f"| failed area; mean S | {rp.fmt(failure['area_m2'])} m2; {rp.fmt(failure['mean_S'])} |" in md
    ref = rep["references"][0]
    assert ref["difference_s"] == failure["time"] - 20000.0
    assert f"| reference: test reference | 20000 s (333.3 min); ours - reference = " \
           f"{(failure['time'] - 20000.0) / 60:+.1f} min |" in md
    assert rep["choices"] == ["CHOICE (test): a stated choice on two lines."]
    assert "- CHOICE (test): a stated choice on two lines." in md


def test_report_gives_the_runout_of_every_rheology_and_solver(wet_report):
    scene, d, rep, md, _ = wet_report
    rows = {(r["solver"], r["rheology"]): r for r in rep["runout"]}
    assert set(rows) == {(s, law) for s in ("SPH", "interFoam") for law in scene["runout"]["rheologies"]}
    slip = json.loads((d / "stability" / "failure.json").read_text())["slip_polyline"]
    top_x = max(slip, key=lambda p: p[1])[0]
    for (solver, law), r in rows.items():
        folder = d / "runout" / f"{'sph' if solver == 'SPH' else 'foam'}_{law}"
        m = json.loads((folder / "metrics.json").read_text())
        assert r["front_travel_m"] == abs(m["front_final"] - m["front_initial"])
        assert r["runout_L_m"] == abs(m["front_final"] - top_x)
        assert r["peak_ke_J_per_m"] == m["peak_ke"] and r["t_end"] == m["t_end"]
        assert 0 < r["peak_velocity_m_s"] < 9.81 * m["t_end"]        # below free fall
        assert 0 < r["H_over_L"] < 2 and 0 < r["centroid_H_over_L"] < 2
        if solver == "SPH":
            assert r["lost"] == m["removed_particles"] == 0
        else:
            assert r["mass_error"] == m["volume_change"]
        far = (f" (farthest particle {rp.fmt(abs(m['front_farthest_final'] - top_x))})"
               if solver == "SPH" else "")
        line = f"| {solver} | {law} | {rp.fmt(r['runout_L_m'])}{far} | {rp.fmt(r['front_travel_m'])} |"
        assert line in md, line
        assert f"runout L, {solver} {law} | {rp.fmt(r['runout_L_m'])} m" in md
    # the SPH's peak KE time read back from its series
    s = read_columns(d / "runout" / f"sph_{scene['runout']['rheologies'][0]}" / "series.csv")
    r = rows[("SPH", scene["runout"]["rheologies"][0])]
    assert r["peak_ke_time_s"] == float(s["t"][s["kinetic_energy"].argmax()])


def test_report_mass_balance_and_figures(wet_report):
    _, d, rep, md, page = wet_report
    infil = json.loads((d / "infiltration" / "summary.json").read_text())
    for k in ("rain", "infiltration", "runoff", "drainage", "mass_error_abs_final"):
        assert rep["mass_balance"][k] == infil[k]
    assert "slip_surface.png" in rep["figures"]
    assert "[slip_surface.png](slip_surface.png)" in md
    # self-contained: every image is embedded, nothing is fetched
    assert not re.search(r"""(src|href)\s*=\s*["']?\s*(https?:|//)""", page, re.I)
    assert page.count('src="data:image/png;base64,') == len(rep["figures"])
    assert rp.headline_text(md).splitlines()[0].startswith("wet_slope: FAILED")


def _stable_results(tmp_path, scene):
    """The files a wet scene that stood leaves (stability stage, no-failure transition)."""
    st = tmp_path / "stability"
    st.mkdir(parents=True)
    with open(st / "fs_vs_time.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["t_s", "t_min", "fs_ssr", "fs_bishop", "ssr_status", "computed", "source_t_s", "wall_s"])
        w.writerow([0.0, 0.0, 1.09, 1.1, "ok", 1, 0.0, 1.0])
        w.writerow([600.0, 10.0, 1.64, 1.69, "ok", 1, 600.0, 1.0])
        w.writerow([1200.0, 20.0, 1.5, 1.6, "ok", 1, 1200.0, 1.0])
    msg = "no failure within the simulated period"
    (st / "failure.json").write_text(json.dumps({"status": "stable", "message": msg, "time": None}))
    (st / "schedule.json").write_text(json.dumps({"status": "stable", "rain_onset_s": 0.0}))
    (tmp_path / "runout").mkdir()
    (tmp_path / "runout" / "transition.json").write_text(json.dumps({"status": "no_failure", "message": msg}))
    return tmp_path


def test_a_scene_that_did_not_fail_says_so_first(tmp_path):
    from slidechain.core import scene as sc

    scene = sc.load_scene(sc.ROOT / "tests" / "data" / "wet_slope.yaml")
    scene["stability"]["reported_failures"] = [{"label": "Park 2020", "time": 8400.0}]
    results = _stable_results(tmp_path / "results", scene)
    src = tmp_path / "scene.yaml"
    src.write_text("scene: {name: wet_slope}\n")
    (results / "report").mkdir()
    (results / "report" / "runout_snapshots.png").write_bytes(b"stale")   # from an earlier run
    rep = rp.write(scene, src, results, tmp_path / "none", results / "report", versions=VERSIONS)
    md = (results / "report" / "summary.md").read_text()
    first = md.splitlines()[0]
    assert first.startswith("# wet_slope: DID NOT FAIL (no failure within the simulated period)")
    assert "F_S min 1.09 at t = 0 s" in first
    assert "| runout | skipped: no failure |" in md
    assert "Runout per rheology" not in md and "runout" not in rep
    assert "| reference: Park 2020 | 8400 s (140.0 min) (not reproduced: no failure) |" in md
    assert rep["figures"] == [] and "DID NOT FAIL" in (results / "report" / "summary.html").read_text()


def test_choices_are_read_from_the_scene_file_text():
    text = ("# header, not a choice\nscene: x\n  # CHOICE (a): first\n  # continued\n  key: 1\n"
            "# CHOICE: second\n# CHOICE: third\n")
    assert rp.choices(text) == ["CHOICE (a): first continued", "CHOICE: second", "CHOICE: third"]


def test_tool_versions_name_every_tool():
    v = rp.tool_versions()
    assert {"FreeFEM", "gmsh", "OpenFOAM", "snakemake", "SPH (slidechain-sph)"} <= set(v)
    assert all(isinstance(x, str) and x for x in v.values())


def test_pvd_collections_list_each_file_with_its_time(tmp_path):
    from slidechain.core import pvd
    from slidechain.runout import sph as run_sph

    f = tmp_path / "frames" / "frame_00003.vtu"
    f.parent.mkdir()
    f.write_text('<?xml version="1.0"?>\n<VTKFile><UnstructuredGrid><FieldData><DataArray '
                 'type="Float64" Name="TimeValue" NumberOfTuples="1" format="ascii">0.15</DataArray>'
                 "</FieldData></UnstructuredGrid></VTKFile>\n")
    assert run_sph.frame_time(f) == 0.15
    out = pvd.write_pvd(tmp_path / "frames.pvd", [(0.3, "frames/b.vtu"), (0.15, "frames/frame_00003.vtu")])
    text = out.read_text()
    assert re.findall(r'timestep="([^"]+)"[^>]*file="([^"]+)"', text) == [
        ("0.15", "frames/frame_00003.vtu"), ("0.3", "frames/b.vtu")]


def test_measured_series_are_drawn_and_compared_at_their_sensor(tmp_path):
    """A scene's measurements against the model at the measured times (linear interpolation of
    sensors.csv), by hand: model theta = 0.1 + 1e-4 t and suction = 10 - 0.01 t; the
    'measurements' are the model + 0.02 and - 0.5 kPa, one point after the modelled period
    (counted, not compared)."""
    from slidechain.infiltration import plot as pi

    t = np.linspace(0.0, 600.0, 7)
    with open(tmp_path / "sensors.csv", "w") as fh:
        fh.write("t,C_psi,C_theta,C_suction_kPa\n")
        for v in t:
            fh.write(f"{v},{-(10 - 0.01 * v) / 9.81},{0.1 + 1e-4 * v},{10 - 0.01 * v}\n")
    tm = np.array([30.0, 250.0, 590.0])
    scene = {"scene": {"name": "measured"}, "sensors": {"C": [0.0, 0.0]},
             "rainfall": [{"start": 0.0, "end": 600.0, "intensity": 1e-5}],
             "measurements": [
                 {"sensor": "C", "quantity": "theta", "label": "probe", "t": list(tm),
                  "value": list(0.1 + 1e-4 * tm - 0.02)},
                 {"sensor": "C", "quantity": "suction_kPa", "label": "tensiometer", "t": list(tm) + [900.0],
                  "value": list(10 - 0.01 * tm + 0.5) + [3.0]}]}
    pi.plot_sensors(scene, tmp_path, tmp_path / "sensors.png")
    assert (tmp_path / "sensors.png").stat().st_size > 0
    out = pi.measured_vs_model(scene, pi.read_columns(tmp_path / "sensors.csv"))
    assert [m["label"] for m in out] == ["probe", "tensiometer"]
    assert out[0]["rms"] == pytest.approx(0.02, abs=1e-12) and out[0]["mean_difference"] == pytest.approx(0.02, abs=1e-12)
    assert out[1]["rms"] == pytest.approx(0.5, abs=1e-9) and out[1]["mean_difference"] == pytest.approx(-0.5, abs=1e-9)
    assert out[1]["points"] == 3 and out[1]["points_outside_model_period"] == 1


def test_report_quotes_the_stored_sph_verification(wet_report):
    """A run with SPH carries the granular verification beside it: the numbers are those of the
    stored benchmark results (benchmarks/results/sph_{column,granular}_collapse.json), the
    figures copied beside the page."""
    _, d, rep, md, _ = wet_report
    ver = rep["sph_verification"]
    col = json.loads((rp.VERIFICATION / "sph_column_collapse.json").read_text())
    gran = json.loads((rp.VERIFICATION / "sph_granular_collapse.json").read_text())
    assert {r["rheology"] for r in ver["saturated"]} == set(col["laws"])
    for r in ver["saturated"]:
        assert r["runout_X_inf_m"] == col["laws"][r["rheology"]]["final"]["runout_X_inf_m"]
    base = {r["a"]: r["runout_norm"] for r in gran["runs"] if r["tag"] == "base"}
    assert {r["a"]: r["runout_norm"] for r in ver["dry"]} == base
    a05 = next(r for r in ver["dry"] if r["a"] == 0.5)
    assert abs(a05["secondary_1.2a"] - 0.6) < 1e-12      # 1.2 a at a = 0.5
    assert "## How far the SPH solver can be trusted: granular column collapses" in md
    for f in ver["figures"]:
        assert f in rep["figures"] and (d / "report" / f).exists()


def test_runout_spread_is_quoted_only_for_the_run_it_was_measured_on(tmp_path):
    """The stored perturbation study names its scene and its unperturbed front travel; the
    report quotes its spread for an SPH run of that scene with that front travel (1e-6 m), not
    for another scene nor for an edited one (other front travel)."""
    spread = {"failed_runs": 1, "runout_m": {"median": 230.0, "min": 220.0, "max": 250.0, "runs": 4, "range_over_median": 30 / 230},
              "peak_ke_J_per_m": {"median": 3.1e6, "min": 3.0e6, "max": 3.2e6, "runs": 4,
                                  "range_over_median": 0.2 / 3.1}}
    (tmp_path / rp.PERTURB_FILES[0]).write_text(json.dumps({
        "scene": "ruedlingen", "spread": {"saturation_power_law": spread},
        "rows": [{"rheology": "saturation_power_law", "perturbation_seed": 0, "runout_m": 224.499178},
                 {"rheology": "saturation_power_law", "perturbation_seed": 1, "runout_m": 250.0}]}))
    run = {"solver": "SPH", "status": "ok", "rheology": "saturation_power_law", "front_travel_m": 224.499178}
    rep = {"scene": "ruedlingen", "runout": [run, {**run, "solver": "interFoam"}]}
    assert rp.runout_spread(rep, tmp_path) == {"saturation_power_law": spread}
    assert rp.runout_spread({**rep, "scene": "park"}, tmp_path) is None
    assert rp.runout_spread({**rep, "runout": [{**run, "front_travel_m": 224.5}]}, tmp_path) is None
    assert rp.runout_spread(rep, tmp_path / "missing") is None


def test_runout_spacing_is_quoted_for_its_run_with_the_change_between_the_finest_spacings(tmp_path):
    """The stored spacing study is quoted for the SPH run it contains (the same front travel, 1e-6
    m), with the change between the two finest spacings that ran, computed here by hand from the
    rows: (167.6 - 156.6) / 167.6 = +6.56 %, not below 2 %; this run (dx 0.15, 243.7 m) is
    (243.7 - 167.6) / 167.6 = +45.4 % from the finest. A failed row is listed, not used; an
    edited run (other front travel), another scene or a missing study give nothing."""
    rows = [{"rheology": "saturation_power_law", "dx_m": dx, "stop_reason": "ke_below_fraction", "runout_m": L,
             "t_end_s": 20.0, "peak_ke_J_per_m": 3.1e6, "wall_time_s": w}
            for dx, L, w in ((0.2, 225.4, 34.0), (0.15, 243.7, 349.0), (0.1, 156.6, 578.0), (0.075, 167.6, 754.0))]
    rows.append({"rheology": "saturation_power_law", "dx_m": 0.05, "stop_reason": "failed", "error": "blew up"})
    (tmp_path / rp.SPACING_FILES[0]).write_text(json.dumps({"scene": "ruedlingen", "rows": rows}))
    run = {"solver": "SPH", "status": "ok", "rheology": "saturation_power_law", "front_travel_m": 243.7}
    rep = {"scene": "ruedlingen", "runout": [run, {**run, "solver": "interFoam"}]}
    got = rp.runout_spacing(rep, tmp_path)["saturation_power_law"]
    assert got["this_dx_m"] == 0.15 and got["finest_pair_dx_m"] == [0.1, 0.075]
    assert got["finest_pair_change"] == pytest.approx((167.6 - 156.6) / 167.6, rel=1e-12)
    assert got["converged"] is False
    assert got["this_vs_finest"] == pytest.approx((243.7 - 167.6) / 167.6, rel=1e-12)
    assert [x["dx_m"] for x in got["rows"]] == [0.2, 0.15, 0.1, 0.075, 0.05]
    assert got["within_spread"] is False
    # the two finest within 2 %: converged only where one run's spread (perturbation study) is
    # below 2 % as well; with the 33 % of the default run, or none measured, it is "within spread"
    rows[3]["runout_m"] = 158.0
    (tmp_path / rp.SPACING_FILES[0]).write_text(json.dumps({"scene": "ruedlingen", "rows": rows}))
    for spread, converged in ((0.015, True), (0.33, False), (None, False)):
        sp = {"saturation_power_law": {"runout_m": {"range_over_median": spread}}} if spread is not None else None
        got = rp.runout_spacing({**rep, "runout_spread": sp}, tmp_path)["saturation_power_law"]
        assert got["converged"] is converged and got["within_spread"] is not converged, spread
        md = rp.markdown_runout_spacing({"runout_spacing": {"saturation_power_law": got}})
        assert ("shows no convergence" in md) is not converged and ("so it is converged within 2 %" in md) is converged
    assert rp.runout_spacing({**rep, "scene": "park"}, tmp_path) is None
    assert rp.runout_spacing({**rep, "runout": [{**run, "front_travel_m": 243.8}]}, tmp_path) is None
    assert rp.runout_spacing(rep, tmp_path / "missing") is None


def test_runout_spacing_judges_the_medians_where_both_finest_spacings_were_perturbed(tmp_path):
    """With a perturbation study at each of the two finest spacings whose unperturbed run is the
    spacing study's row there (front travel to 1e-6 m), the report judges convergence on their
    medians: (121.0 - 120.6) / 121.0 = +0.33 % here, by hand, converged within 2 % although the
    single runs differ by (121.1 - 118.3) / 121.1 = +2.3 %; a study whose unperturbed run is not
    the row (an edited or older run) is not used, and the single-run rule applies again."""
    law = "saturation_power_law"
    rows = [{"rheology": law, "dx_m": dx, "stop_reason": "ke_below_fraction", "runout_m": L, "t_end_s": 11.0,
             "peak_ke_J_per_m": 3.0e6, "wall_time_s": 100.0} for dx, L in ((0.15, 139.7), (0.1, 118.3), (0.075, 121.1))]
    (tmp_path / rp.SPACING_FILES[0]).write_text(json.dumps({"scene": "ruedlingen", "rows": rows}))

    def study(base: float, median: float, lo: float, hi: float, front5: float | None = None) -> dict:
        sp = {"runout_m": {"median": median, "min": lo, "max": hi, "runs": 4, "range_over_median": (hi - lo) / median}}
        if front5:
            sp.update(front5_travel_m={"median": front5}, peak_ke_J_per_m={"median": 30 * front5 * 1e3})
        return {"scene": "ruedlingen", "rows": [{"rheology": law, "perturbation_seed": 0, "runout_m": base,
                                                  "stop_reason": "ke_below_fraction"}],
                "spread": {law: sp}}
    (tmp_path / rp.PERTURB_FILES[0]).write_text(json.dumps(study(118.3, 120.6, 118.3, 122.1)))
    (tmp_path / "ruedlingen_sph_perturb_dx0.075.json").write_text(json.dumps(study(121.1, 121.0, 119.0, 123.0)))
    run = {"solver": "SPH", "status": "ok", "rheology": law, "front_travel_m": 118.3}
    rep = {"scene": "ruedlingen", "runout": [run]}
    got = rp.runout_spacing(rep, tmp_path)[law]
    assert got["finest_pair_change"] == pytest.approx((121.1 - 118.3) / 121.1, rel=1e-12)
    m = got["medians"]
    assert m["dx_m"] == [0.1, 0.075] and m["median_m"] == [120.6, 121.0] and m["runs"] == [4, 4]
    assert m["change"] == pytest.approx((121.0 - 120.6) / 121.0, rel=1e-12)
    assert m["this_vs_finest"] == pytest.approx((118.3 - 121.0) / 121.0, rel=1e-12)
    assert got["converged"] is True and got["within_spread"] is False
    md = rp.markdown_runout_spacing({"runout_spacing": {law: got}})
    assert "the medians of 4 / 4 runs moved by 1 um are 120.6 / 121 m" in md
    assert "a change of +0.3 %, so the median front travel is converged within 2 % at dx 0.1 m" in md
    assert "front5_median_m" not in m and "the 5 % front" not in md   # not in these studies
    # with the 5 % front and the peak KE in both studies: their medians' change, by hand
    # (104.0 - 105.2) / 104.0 = -1.15 %; the KE is 30 kJ/m per metre of that front here
    (tmp_path / rp.PERTURB_FILES[0]).write_text(json.dumps(study(118.3, 120.6, 118.3, 122.1, 105.2)))
    (tmp_path / "ruedlingen_sph_perturb_dx0.075.json").write_text(json.dumps(study(121.1, 121.0, 119.0, 123.0, 104.0)))
    m = rp.runout_spacing(rep, tmp_path)[law]["medians"]
    assert m["front5_median_m"] == [105.2, 104.0]
    assert m["front5_change"] == pytest.approx((104.0 - 105.2) / 104.0, rel=1e-12)
    assert m["peak_ke_change"] == pytest.approx((104.0 - 105.2) / 104.0, rel=1e-12)
    md = rp.markdown_runout_spacing({"runout_spacing": {law: rp.runout_spacing(rep, tmp_path)[law]}})
    assert "the medians of the 5 % front (beyond which 5 % of the particles lie) are 105.2 / 104 m (-1.2 %)" in md
    assert "; the medians of the peak kinetic energy are 3.156 / 3.12 MJ/m (-1.2 %)" in md
    # the 0.075 m study of another run (its unperturbed front is not the row's): medians unused
    (tmp_path / "ruedlingen_sph_perturb_dx0.075.json").write_text(json.dumps(study(121.2, 121.0, 119.0, 123.0)))
    got = rp.runout_spacing(rep, tmp_path)[law]
    assert got["medians"] is None and got["converged"] is False
    assert "the medians" not in rp.markdown_runout_spacing({"runout_spacing": {law: got}})


def test_runout_cap_compares_the_medians_at_other_caps_for_the_same_mass(tmp_path):
    """The median front travel at this run's viscosity cap (the perturbation study whose
    unperturbed run is this run) beside the medians at other caps of the same mass (scene,
    spacing, particles, pressure floor): largest change by hand max(|119.0 - 120.6|, |123.5 -
    120.6|) / 120.6 = 2.40 %, not converged within 2 %; with 1e5 at 121.0 instead it is
    |119.0 - 120.6| / 120.6 = 1.33 %, converged. Rows of another pressure floor are not used,
    and a cap study of another spacing (no file for it) or of another scene gives nothing."""
    law = "saturation_power_law"
    mass = {"rheology": law, "dx_m": 0.1, "particles": 2411, "p_min_Pa": 906.0, "stop_reason": "ke_below_fraction"}

    def spread(median: float, lo: float, hi: float) -> dict:
        return {law: {"failed_runs": 0, "runout_m": {"median": median, "min": lo, "max": hi, "runs": 4,
                                                     "range_over_median": (hi - lo) / median},
                      "peak_ke_J_per_m": {"median": 3.0e6}}}
    (tmp_path / rp.PERTURB_FILES[0]).write_text(json.dumps({
        "scene": "ruedlingen", "spread": spread(120.6, 118.3, 122.1),
        "rows": [{**mass, "perturbation_seed": 0, "viscosity_cap_Pa_s": 1e3, "runout_m": 118.3}]}))

    def caps(m5: float) -> dict:
        rows = [{**mass, "perturbation_seed": k, "viscosity_cap_Pa_s": cap, "runout_m": 120.0}
                for cap in (1e4, 1e5) for k in range(4)]
        rows.append({**mass, "p_min_Pa": 10.0, "viscosity_cap_Pa_s": 1e6, "runout_m": 150.0})
        return {"scene": "ruedlingen", "rows": rows,
                "spread_by_value": {"10000": spread(119.0, 113.4, 123.0), "100000": spread(m5, 110.0, 125.0),
                                    "1e+06": spread(150.0, 150.0, 150.0)}}
    f = tmp_path / "ruedlingen_sph_perturb_cap_dx0.1.json"
    f.write_text(json.dumps(caps(123.5)))
    run = {"solver": "SPH", "status": "ok", "rheology": law, "front_travel_m": 118.3}
    rep = {"scene": "ruedlingen", "runout": [run, {**run, "solver": "interFoam"}]}
    got = rp.runout_cap(rep, tmp_path)[law]
    assert [x["cap_Pa_s"] for x in got["rows"]] == [1e3, 1e4, 1e5]
    assert [x["median_m"] for x in got["rows"]] == [120.6, 119.0, 123.5]
    assert got["largest_change"] == pytest.approx((123.5 - 120.6) / 120.6, rel=1e-12)
    assert got["converged"] is False
    md = rp.markdown_runout_cap({"runout_cap": {law: got}})
    assert "medians of 4 / 4 / 4 runs moved by 1 um 120.6 / 119 / 123.5 m" in md
    assert "at caps 1e+03 / 1e+04 / 1e+05 Pa s" in md and "so the median front travel is not converged" in md
    f.write_text(json.dumps(caps(121.0)))
    got = rp.runout_cap(rep, tmp_path)[law]
    assert got["largest_change"] == pytest.approx((120.6 - 119.0) / 120.6, rel=1e-12) and got["converged"] is True
    assert "is converged within 2 % in the cap" in rp.markdown_runout_cap({"runout_cap": {law: got}})
    assert rp.runout_cap({**rep, "scene": "park"}, tmp_path) is None
    assert rp.runout_cap({**rep, "runout": [{**run, "front_travel_m": 118.4}]}, tmp_path) is None
    # a cap study made with another pair viscosity (the harmonic mean) is not this run's
    f.write_text(json.dumps({**caps(121.0), "viscosity_mean": "harmonic"}))
    assert rp.runout_cap(rep, tmp_path) is None
    # beside the arithmetic study (not converged), the harmonic run reads the harmonic one (converged)
    f.write_text(json.dumps(caps(123.5)))
    h = tmp_path / "ruedlingen_sph_perturb_harmonic_dx0.1.json"
    h.write_text(json.dumps({**caps(121.0), "viscosity_mean": "harmonic"}))
    assert rp.runout_cap(rep, tmp_path)[law]["converged"] is False
    got = rp.runout_cap({**rep, "runout": [{**run, "viscosity_mean": "harmonic"}]}, tmp_path)[law]
    assert got["viscosity_mean"] == "harmonic" and got["converged"] is True
    assert "harmonic pair viscosity" in rp.markdown_runout_cap({"runout_cap": {law: got}})
    h.unlink()
    f.write_text(json.dumps(caps(121.0)))
    f.rename(tmp_path / "ruedlingen_sph_perturb_cap_dx0.15.json")
    assert rp.runout_cap(rep, tmp_path) is None


def test_interfoam_resolution_is_quoted_for_its_run_with_the_changes_between_the_finest_cells(tmp_path):
    """The stored cell-size study of the interFoam cross-check is quoted for the interFoam run it
    contains (the same kinetic energy at the end, to 1e-9 of it), with the changes between the two
    finest cells computed here by hand: KE (3.375 - 3.288) / 3.375 = +2.58 % (not within 2 %),
    centroid (16.45 - 16.33) / 16.45 = +0.73 %, front (18.18 - 18.5) / 18.18 = -1.76 % (both
    within 2 %); this run (0.5 m) is (2.23 - 3.375) / 3.375 = -33.9 % in KE from the finest. Another
    interFoam run (other KE) or a missing study give nothing."""
    law = "saturation_power_law"
    rows = [{"cell_size_m": h, "cells": n, "wall_time_s": w, "final_ke": ke, "centroid_travel_m": c, "runout_m": f,
             "final_specific_ke_difference": dk, "centroid_travel_difference": dc, "t_end_s": 3.0}
            for h, n, w, ke, c, f, dk, dc in ((0.5, 3049, 23.0, 2.23e6, 13.64, 17.5, -0.229, -0.154),
                                              (0.09, 83391, 1059.0, 3.375e6, 16.45, 18.18, 0.193, 0.021),
                                              (0.125, 43750, 445.0, 3.288e6, 16.33, 18.5, 0.16, 0.013))]
    (tmp_path / "interfoam_runout_resolution_ruedlingen.json").write_text(json.dumps({"rheology": law, "rows": rows}))
    run = {"solver": "interFoam", "status": "ok", "rheology": law, "final_ke_J_per_m": 2.23e6}
    rep = {"scene": "ruedlingen", "runout": [{**run, "solver": "SPH", "final_ke_J_per_m": 9.0}, run]}
    got = rp.interfoam_resolution(rep, tmp_path)
    assert got["this_cell_m"] == 0.5 and got["finest_pair_cell_m"] == [0.125, 0.09]
    ch = got["finest_pair_change"]
    assert ch["ke"] == pytest.approx((3.375 - 3.288) / 3.375, rel=1e-12)
    assert ch["centroid"] == pytest.approx((16.45 - 16.33) / 16.45, rel=1e-12)
    assert ch["front"] == pytest.approx((18.18 - 18.5) / 18.18, rel=1e-12)
    assert got["converged"] == {"ke": False, "centroid": True, "front": True}
    assert got["this_vs_finest"]["ke"] == pytest.approx((2.23 - 3.375) / 3.375, rel=1e-12)
    assert got["finest_vs_sph"] == {"specific_ke": 0.193, "centroid": 0.021}
    md = rp.markdown_interfoam_resolution({"interfoam_resolution": got})
    assert "from 0.125 to 0.09 m the kinetic energy moves by +2.6 %, the centroid travel by +0.7 % and the front by -1.8 %" in md
    assert "so the centroid travel and the front are converged within 2 %, the kinetic energy not" in md
    assert rp._converged_clause({"ke": True, "centroid": True, "front": False}) == (
        "the kinetic energy and the centroid travel are converged within 2 %, the front not")
    assert rp._converged_clause({"ke": True, "centroid": True, "front": True}) == "all three are converged within 2 %"
    assert rp._converged_clause({"ke": False, "centroid": False, "front": False}) == "none of the three is converged within 2 %"
    assert rp.interfoam_resolution({**rep, "runout": [{**run, "final_ke_J_per_m": 2.2301e6}]}, tmp_path) is None
    assert rp.interfoam_resolution({**rep, "scene": "park"}, tmp_path) is None


def test_report_says_how_much_of_the_sph_deposit_is_a_thin_sheet(wet_report):
    """The thin-sheet share of the report against the final SPH frame, binned here independently
    (bins of dx in x; a bin's thickness is its highest minus its lowest particle plus dx, as the
    solver's deposit.csv defines it). Tolerance: 1 % of the particles, for the frame's rounded
    coordinates at bin edges."""
    import meshio

    scene, d, rep, md, _ = wet_report
    law = scene["runout"]["rheologies"][0]
    r = next(r for r in rep["runout"] if r["solver"] == "SPH" and r["rheology"] == law)
    folder = d / "runout" / f"sph_{law}"
    m = json.loads((folder / "metrics.json").read_text())
    dx = json.loads((folder / "case.json").read_text())["dx"]
    pts = np.asarray(meshio.read(folder / m["frames"][-1]).points, float)[:, :2]
    bins = np.floor(pts[:, 0] / dx).astype(int)
    thin = 0
    for b in np.unique(bins):
        y = pts[bins == b, 1]
        if y.max() - y.min() + dx <= rp.THIN_LAYERS * dx * (1 + 1e-9):
            thin += len(y)
    assert r["dx_m"] == dx and r["thin_layers"] == rp.THIN_LAYERS
    assert r["thin_particle_fraction"] == pytest.approx(thin / len(pts), abs=0.01)
    assert 0 <= r["thin_length_m"] <= r["deposit_length_m"]
    assert r["deposit_max_thickness_m"] >= rp.THIN_LAYERS * dx or r["thin_particle_fraction"] == 1.0
    assert f"{law}: {100 * r['thin_particle_fraction']:.0f} % over {rp.fmt(r['thin_length_m'], 3)} m" in md


def test_report_says_what_was_still_moving_when_the_sph_run_stopped(wet_report):
    """The report's share of SPH particles still moving at the stop against the last frame,
    counted here (speed over the bed above REST_SPEED), and the front tip's speed against the
    series (front difference over the last 0.5 s). Exact up to the frame's float32 speeds."""
    import meshio

    from slidechain.runout import sph as run_sph

    scene, d, rep, md, _ = wet_report
    law = scene["runout"]["rheologies"][0]
    r = next(r for r in rep["runout"] if r["solver"] == "SPH" and r["rheology"] == law)
    folder = d / "runout" / f"sph_{law}"
    m = json.loads((folder / "metrics.json").read_text())
    fr = meshio.read(folder / m["frames"][-1])
    x = np.asarray(fr.points, float)[:, 0]
    on = run_sph.over_bed(x, np.loadtxt(folder / "terrain.csv", delimiter=",", skiprows=1, ndmin=2))
    speed = np.linalg.norm(np.asarray(fr.point_data["velocity"], float)[on, :2], axis=1)
    a = r["at_stop"]
    assert a["moving_share"] == pytest.approx(np.mean(speed > run_sph.REST_SPEED), abs=1e-12)
    assert a["fastest_m_s"] == pytest.approx(speed.max(), rel=1e-12)
    s = read_columns(folder / "series.csv")
    k = s["t"] >= s["t"][-1] - 0.5
    assert a["front_speed_m_s"] == pytest.approx(abs(s["front"][k][-1] - s["front"][k][0])
                                                 / (s["t"][k][-1] - s["t"][k][0]), rel=1e-12)
    assert f"{law}: {100 * a['moving_share']:.1f} % of the particles" in md


def test_stop_state_on_a_known_deposit():
    """stop_state on a deposit built by hand: 97 particles at rest at travel 0, 1, ..., 96 m from
    an initial front at x = 0 (downslope -x) and 3 gliding beyond at 5 m/s; a front moving at 2 m/s
    in the series. Exact: 3 % moving with all the kinetic energy, front speed 2 m/s, the resting
    deposit's farthest particle at 96 m and its 1 % front where numpy's linear quantile puts it."""
    from slidechain.runout.sph import stop_state

    x = np.concatenate([-np.arange(97.0), [-120.0, -130.0, -140.0]])
    speed = np.concatenate([np.full(97, 0.01), np.full(3, 5.0)])
    t = np.linspace(0.0, 10.0, 101)
    a = stop_state(x, speed, t, -2.0 * t, 0.0, 0.01, "-x")
    assert a["moving_share"] == pytest.approx(0.03, abs=1e-15)
    assert a["moving_ke_share"] == pytest.approx(75.0 / (75.0 + 97e-4), rel=1e-12)
    assert a["front_speed_m_s"] == pytest.approx(2.0, rel=1e-12)
    assert a["rest_farthest_travel_m"] == 96.0
    assert a["rest_front_travel_m"] == pytest.approx(0.99 * 96.0, rel=1e-12)
    assert stop_state(x, np.full(100, 1.0), t, -2.0 * t, 0.0, 0.01, "-x").get("rest_front_travel_m") is None
    # the same deposit mirrored, moving towards +x: the same travel
    assert stop_state(-x, speed, t, 2.0 * t, 0.0, 0.01, "+x")["rest_front_travel_m"] == pytest.approx(0.99 * 96.0)


def test_sph_peak_speed_leaves_out_particles_that_ran_off_the_bed(tmp_path):
    """The report's SPH peak velocity is the flow's: a particle past the end of the bed the run
    used (sph_<law>/terrain.csv) falls freely until it leaves the domain, so its speed (here 30
    m/s) is left out; the fastest particle over the bed (7 m/s, frame 1) is the peak."""
    import meshio

    d = tmp_path / "sph_saturation_power_law"
    (d / "frames").mkdir(parents=True)
    (d / "terrain.csv").write_text("x,y\n-10,0\n10,0\n")
    (d / "case.json").write_text(json.dumps({"dx": 0.5, "output": {"front_direction": "-x"}}))
    (d / "deposit.csv").write_text("x,thickness,count\n0,0.5,2\n")
    (d / "series.csv").write_text("t,kinetic_energy,front\n0,0,1\n1,5,-2\n2,0.01,-5\n")
    frames = []
    for k, (t, x, u) in enumerate(((0.0, [0.0, 1.0], [0.0, 0.0]), (1.0, [-5.0, 2.0], [7.0, 3.0]),
                                   (2.0, [-12.0, 2.0], [30.0, 1.0]))):
        pts = np.array([[x[0], 0.5, 0.0], [x[1], 0.5, 0.0]])
        vel = np.array([[u[0], 0.0, 0.0], [u[1], 0.0, 0.0]])
        name = f"frames/frame_{k:05d}.vtu"
        meshio.write(d / name, meshio.Mesh(pts, [("vertex", np.array([[0], [1]]))], point_data={"velocity": vel},
                                           field_data={"TimeValue": np.array([t])}))
        frames.append(name)
    (d / "metrics.json").write_text(json.dumps({
        "status": "ok", "frames": frames, "t_end": 2.0, "stop_reason": "ke_below_fraction", "front_initial": 1.0,
        "front_final": -5.0, "peak_ke": 5.0, "final_ke": 0.01, "removed_particles": 0, "particles": 2,
        "wall_time_s": 1.0, "steps": 10}))
    r = rp.sph_runout(d, (1.0, 1.0), np.array([[-10.0, 0.0], [10.0, 0.0]]))
    assert r["peak_velocity_m_s"] == 7.0   # frame 1; with the falling particle it would be 30


def test_bed_sentence_names_the_bed_the_transition_wrote():
    """The runout section says which SPH bed ran (transition.json bed_friction_angle_deg): the
    Navier slip bed at 0, a Coulomb contact with its angle and tan otherwise, nothing for a
    transition.json written before the key existed."""
    assert "Navier slip" in rp.bed_sentence(0.0)
    s = rp.bed_sentence(30.0)
    assert "Coulomb contact of friction angle 30 deg (tan 0.577" in s and "Navier" not in s
    assert rp.bed_sentence(None) == ""
