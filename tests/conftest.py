"""Shared test setup: the tools' environment, and tool requirements that skip locally but fail
in CI (CI=true): a test that claims to run a solver must never pass silently without it."""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from slidechain.core.tools import apply_env  # noqa: E402

apply_env()
IN_CI = os.environ.get("CI", "").lower() == "true"


def require(tool: str) -> str:
    """Path of an executable; skip the test when it is missing, except under CI=true."""
    path = shutil.which(tool)
    if path is None:
        if IN_CI:
            pytest.fail(f"{tool} is required in CI but not found on PATH")
        pytest.skip(f"{tool} not installed")
    return path


@pytest.fixture
def freefem() -> str:
    return require("FreeFem++-nw")


# ---- the wet test slope's chain (tests/data/wet_slope.yaml), run once per session: used by
# tests/test_fs_time.py (stages) and tests/test_report.py (the report of its results folder)
DATA = ROOT / "tests" / "data"


@pytest.fixture(scope="session")
def wet_run(tmp_path_factory):
    import csv

    from slidechain.stability import fs_time
    from slidechain.infiltration import solve as ir
    from slidechain.mesh import slope as mh
    from slidechain.core import scene as sc

    require("FreeFem++-nw")
    d = tmp_path_factory.mktemp("wet")
    scene = sc.load_scene(DATA / "wet_slope.yaml")
    mh.build(scene, d / "mesh")
    ir.run(scene, d / "mesh", d / "infiltration")
    res = fs_time.run(scene, d / "mesh", d / "infiltration", d / "stability")
    with open(d / "stability" / "fs_vs_time.csv") as fh:
        rows = list(csv.DictReader(fh))
    return scene, d, res, rows


@pytest.fixture(scope="session")
def runout(wet_run):
    from slidechain.runout import sph as run_sph
    from slidechain.runout import transition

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


@pytest.fixture(scope="session")
def foam_runout(runout):
    import json

    from slidechain.runout import compare as compare_runout
    from slidechain.runout.interfoam import run as run_interfoam
    from slidechain.runout.interfoam import case as fc

    require("interFoam")
    if not fc.LIBRARY.exists():
        if IN_CI:
            pytest.fail(f"{fc.LIBRARY} missing in CI: make setup must build it")
        pytest.skip("OpenFOAM library not built (make setup)")
    scene, d, rec, sph = runout
    # the scene record the workflow writes and run_interfoam is given
    (d / "scene.json").write_text(json.dumps(scene))
    foam = {law: run_interfoam.run(d / "runout" / "transition.json", law, d / "runout" / f"foam_{law}",
                                   d / "scene.json", d / "stability" / "failure.json")
            for law in scene["runout"]["rheologies"]}
    comparison = compare_runout.compare(d / "runout", d / "report")
    return scene, d, rec, sph, foam, comparison
