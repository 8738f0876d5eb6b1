"""Progress lines on the terminal (slidechain/core/progress.py): the infiltration stage of the wet test
slope run under a pseudo-terminal (util-linux `script`) shows its time reached against the end
time while the stage's own log keeps the solver's output; without a terminal nothing is written."""
from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "tests" / "data"


def _env(**extra) -> dict:
    env = {k: v for k, v in os.environ.items() if not k.startswith("SLIDECHAIN_")
           and k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES")}
    env.update(extra)
    return env


@pytest.fixture(scope="module")
def prepared(tmp_path_factory, freefem_module):
    from slidechain.mesh import slope as mh
    from slidechain.core import scene as sc

    d = tmp_path_factory.mktemp("progress")
    scene = sc.load_scene(DATA / "wet_slope.yaml")
    (d / "scene.json").write_text(json.dumps(scene))
    mh.build(scene, d / "mesh")
    return d


@pytest.fixture(scope="module")
def freefem_module():
    if shutil.which("FreeFem++-nw") is None:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("FreeFem++-nw is required under CI=true")
        pytest.skip("FreeFem++-nw not installed")


def _stage(d: Path, out: str) -> list[str]:
    return [sys.executable, "-m", "slidechain", "solve_richards", str(d / "scene.json"), str(d / "mesh"), str(d / out)]


def test_progress_lines_on_a_terminal(prepared, tmp_path):
    if shutil.which("script") is None:
        pytest.skip("util-linux script missing")
    d = prepared
    cmd = " ".join(_stage(d, "inf_tty")) + f" > {tmp_path / 'stage.log'} 2>&1"
    r = subprocess.run(["script", "-qec", cmd, str(tmp_path / "tty.txt")], cwd=ROOT,
                       env=_env(SLIDECHAIN_PROGRESS_INTERVAL="0"), capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout[-2000:]
    tty = (tmp_path / "tty.txt").read_text().replace("\r", "")
    lines = re.findall(r"^\[infiltration wet_slope\] t = (\d+) / 21600 s .*$", tty, re.M)
    times = [int(t) for t in lines]
    # one line per output time of the stage (snapshots every 1800 s and the end), in order
    assert times == sorted(times) and times[0] == 0 and times[-1] == 21600 and len(times) >= 10
    assert "infiltration: " in (tmp_path / "stage.log").read_text()          # the stage's own summary
    assert "richards.edp: t = 21600 s" in (d / "inf_tty" / "richards.log").read_text()


def test_no_terminal_no_progress(prepared):
    r = subprocess.run(_stage(prepared, "inf_plain"), cwd=ROOT, env=_env(SLIDECHAIN_PROGRESS_INTERVAL="0"),
                       capture_output=True, text=True, timeout=120, start_new_session=True)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "[infiltration" not in r.stdout + r.stderr
