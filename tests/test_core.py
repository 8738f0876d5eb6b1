"""slidechain/core pieces every stage shares: the tool runner and the read-only scene view.

The runner is checked on real processes (the shell): output streamed into the log as it comes,
the exit status handed back, a time-out that kills the tool."""
from __future__ import annotations

import subprocess
import sys
import time

import pytest

from conftest import ROOT
from slidechain.core.scene import View, load_scene
from slidechain.core.tools import run_tool


def test_run_tool_streams_its_output_into_the_log_before_it_ends(tmp_path):
    log = tmp_path / "tool.log"
    seen: list[tuple[str, str]] = []
    # the log must already hold line 1 when line 1 reaches the callback (streamed, not at the end)
    p = run_tool([sys.executable, "-u", "-c", "import time; print('one'); time.sleep(0.3); print('two'); raise SystemExit(3)"],
                 log=log, on_line=lambda line: seen.append((line, log.read_text())))
    assert p.returncode == 3 and p.stdout == "one\ntwo\n"
    assert seen[0][0] == "one\n" and seen[0][1].endswith("one\n")
    assert log.read_text().splitlines()[0].startswith(sys.executable)   # the command line first
    assert log.read_text().splitlines()[1:] == ["one", "two"]


def test_run_tool_kills_a_tool_past_its_time_out(tmp_path):
    t0 = time.perf_counter()
    with pytest.raises(subprocess.TimeoutExpired):
        run_tool(["sleep", "30"], log=tmp_path / "sleep.log", timeout=0.5)
    assert time.perf_counter() - t0 < 10


def test_scene_view_reads_like_the_dict_and_names_a_missing_key():
    scene = load_scene(ROOT / "config" / "config.yaml")
    v = View(scene)
    assert v.stability.srf_min == scene["stability"]["srf_min"]
    assert v.rainfall[0].intensity == scene["rainfall"][0]["intensity"]
    assert isinstance(v.rainfall, tuple) and v.data is scene
    with pytest.raises(AttributeError, match=r"scene\.stability\.no_such_key"):
        v.stability.no_such_key
    with pytest.raises(AttributeError, match="read-only"):
        v.stability.srf_min = 2.0
