"""The F_S(t) schedule (slidechain/stability/schedule.py) against analytic F_S(t) curves: the crossing
is found within the time tolerance, never early, with far fewer analyses than a scan at the
tolerance, and unchanged states are not recomputed."""
from __future__ import annotations

import numpy as np
import pytest

from slidechain.stability.schedule import schedule


def linear_drop(t_cross, t_rain=10800.0, fs0=1.3):
    def fs(t):
        if t <= t_rain:
            return fs0
        return fs0 - (fs0 - 1.0) * (t - t_rain) / (t_cross - t_rain)
    return fs


@pytest.mark.parametrize("t_cross", [12345.0, 19500.0, 21000.0])
def test_crossing_found_within_tolerance_and_not_early(t_cross):
    calls = []
    f = linear_drop(t_cross)
    s = schedule(lambda t: calls.append(t) or f(t), 0.0, 10800.0, 21600.0, 8, 60.0)
    assert s.status == "failed"
    lo, hi = s.bracket
    assert hi - lo <= 60.0
    assert lo <= t_cross <= hi          # the exact crossing is inside the final bracket
    assert s.failure_time == hi and f(hi) < 1.0
    # a 60 s scan of the 3 h of rain would take 180 SSRs; scan + bisection needs ~ 8 + 6
    assert len(calls) <= 8 + 1 + int(np.ceil(np.log2((21600 - 10800) / 7 / 60))) + 1


def test_stable_scene_scans_only():
    s = schedule(lambda t: 1.2, 0.0, 100.0, 1000.0, 5, 10.0)
    assert s.status == "stable" and s.failure_time is None
    assert len(s.times) == 6


def test_unstable_before_rain_stops_at_once():
    s = schedule(lambda t: 0.9, 0.0, 100.0, 1000.0, 5, 10.0)
    assert s.status == "unstable_initially" and s.times == [0.0]


def test_unchanged_state_is_not_recomputed():
    # the state only starts to change at t = 500: the scan times before reuse F_S(0)
    state = lambda t: np.array([1.0 + max(0.0, t - 500.0) * 1e-3])
    calls = []
    fs = lambda t: calls.append(t) or (1.5 - max(0.0, t - 500.0) * 1e-3)
    s = schedule(fs, 0.0, 0.0, 1000.0, 11, 5.0, state=state, state_rtol=1e-9)
    reused = [r for r in s.table() if not r["computed"]]
    assert {r["t"] for r in reused} >= {100.0, 200.0, 300.0, 400.0, 500.0}
    assert all(t not in calls for t in (100.0, 200.0, 300.0, 400.0))
    assert all(r["source"] in calls and r["fs"] == 1.5 for r in reused)  # F_S(t <= 500) = 1.5
    assert s.status == "stable"            # F_S(1000) = 1.0 exactly: not below 1


def test_non_finite_fs_is_an_error():
    with pytest.raises(RuntimeError, match="not finite"):
        schedule(lambda t: float("nan"), 0.0, 0.0, 10.0, 2, 1.0)
