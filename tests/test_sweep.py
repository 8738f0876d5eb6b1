"""Parameter sweeps (scene key `sweep`, slidechain/core/scene.py: expand_sweep, rule sweep_report):
the variants are real scenes checked like any file, bad sweeps are refused in one line, and the
workflow plans one chain per value (a dry run through the real Snakemake)."""
from __future__ import annotations

import copy
import os
import subprocess
from pathlib import Path

import pytest

from slidechain.core import scene as sc
from slidechain.report import sweep as swp

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"


def _base() -> dict:
    return sc.load_scene(DATA / "wet_sweep.yaml")


def test_variants_carry_each_value_and_nothing_else_changes():
    base = _base()
    variants = sc.expand_sweep(base, "wet_sweep.yaml")
    assert list(variants) == ["wet_sweep_s1", "wet_sweep_s2", "wet_sweep_s3"]
    for (name, v), value in zip(variants.items(), base["sweep"]["values"]):
        assert v["rainfall"][0]["intensity"] == value and "sweep" not in v
        a, b = copy.deepcopy(v), copy.deepcopy(base)
        del b["sweep"]
        for d in (a, b):
            d["rainfall"][0]["intensity"] = 0.0
            d["scene"] = {}
        assert a == b


@pytest.mark.parametrize("sweep, words", [
    ({"key": "rainfall.5.intensity", "values": [1e-5, 2e-5]}, "rainfall.5 is not a mapping or list"),
    ({"key": "materials.silt.hydraulic.model", "values": [1.0, 2.0]}, "not a number of this scene"),
    ({"key": "rainfall.0.intensity", "values": [1e-5, 1e-5]}, "must differ"),
    ({"key": "materials.silt.hydraulic.K_s", "values": [1e-5, -1.0]}, "materials.silt.hydraulic.K_s"),
    ({"key": "scene.name", "values": [1.0, 2.0]}, "not a number of this scene"),
])
def test_bad_sweeps_are_refused_in_one_line(sweep, words):
    base = _base()
    base["sweep"] = sweep
    with pytest.raises(sc.SceneError) as exc:
        sc.expand_sweep(sc.validate_scene(base, "s.yaml"), "s.yaml")
    msg = str(exc.value)
    assert words in msg and msg.startswith("s.yaml") and "Traceback" not in msg


def test_sweep_schema_bounds():
    base = _base()
    base["sweep"] = {"key": "rainfall.0.intensity", "values": [1e-5]}
    with pytest.raises(sc.SceneError, match="sweep.values"):
        sc.validate_scene(base, "s.yaml")


def test_sweep_rows_from_variant_summaries(tmp_path):
    """The sweep table reads each variant's report summary (failure time, F_S, runout)."""
    import json

    sums = []
    for i, (ft, fsmin) in enumerate([(None, 1.2), (18000.0, 0.98)]):
        p = tmp_path / f"s{i}.json"
        p.write_text(json.dumps({"scene": f"v{i}", "status": "stable" if ft is None else "failed",
                                 "failure_time_s": ft, "fs": {"fs_initial": 1.9, "fs_min": fsmin, "fs_min_time_s": 0.0},
                                 "failed_mass": {"area_m2": 0.5}, "runout": [
                                     {"status": "ok", "solver": "SPH", "rheology": "x", "runout_L_m": 3.0 + i,
                                      "peak_ke_J_per_m": 10.0}]}))
        sums.append(p)
    rows = swp.write({"key": "rainfall.0.intensity", "values": [1e-5, 2e-5]}, sums, tmp_path / "out")
    assert [r["failure_time_s"] for r in rows] == [None, 18000.0]
    assert [r["runout_L_m_SPH_x"] for r in rows] == [3.0, 4.0]
    assert (tmp_path / "out" / "sweep.png").stat().st_size > 0


def test_workflow_plans_one_chain_per_value():
    env = {k: v for k, v in os.environ.items() if not k.startswith("SLIDECHAIN_")
           and k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES")}
    proc = subprocess.run([str(ROOT / ".venv" / "bin" / "snakemake"), "-n", "--forceall", "--config",
                           f"scene_file={DATA / 'wet_sweep.yaml'}"], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    for i in (1, 2, 3):
        assert f"results/wet_sweep_s{i}/stability/failure.json" in out
    assert "results/wet_sweep/sweep/sweep.png" in out
    assert "results/wet_sweep/stability" not in out          # the base scene itself is not run


def test_the_sweep_example_is_the_wet_test_slope():
    """tests/data/wet_sweep.yaml is the wet test slope plus a sweep block: if the two files drift
    apart, the example no longer sweeps the chain that make test verifies."""
    a, b = _base(), sc.load_scene(DATA / "wet_slope.yaml")
    for d in (a, b):
        d.pop("sweep", None)
        d["scene"] = {}
    assert a == b
