"""Which infiltration times get a strength-reduction analysis: F_S(t) with as few SSRs as possible.

The failure time is where F_S(t) first drops below 1. An SSR costs seconds, so the schedule is:

1. ``t_start`` (before any rain): if F_S < 1 there the slope is unstable as built; stop.
2. A coarse scan of ``n_scan`` times spread evenly over [t_first_rain, t_end].
3. The first scan interval whose end has F_S < 1 is bisected in time until it is narrower than
   ``time_tolerance``; the failure time is the end of the final bracket (the first analysed
   time with F_S < 1), so it is never reported early.
4. A time whose fields barely changed since an analysed time (``same_state``) reuses its F_S
   instead of running another SSR.

``evaluate(t)`` runs one SSR at time t and returns F_S; ``state(t)`` returns the fields that
drive it (e.g. an array of unit weight and effective pore pressure); both are supplied by the
caller, so the schedule is tested alone with analytic F_S(t) (tests/test_fs_schedule.py).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np


@dataclass
class Schedule:
    """The analysed times and the outcome."""
    times: list[float] = field(default_factory=list)       # every time with an F_S value
    fs: list[float] = field(default_factory=list)
    computed: list[bool] = field(default_factory=list)     # False: reused from an equal state
    source: list[float] = field(default_factory=list)      # the analysed time each F_S comes from
    failure_time: float | None = None
    bracket: tuple[float, float] | None = None
    status: str = "stable"          # stable | failed | unstable_initially

    def table(self) -> list[dict]:
        order = np.argsort(self.times, kind="stable")
        return [{"t": self.times[i], "fs": self.fs[i], "computed": self.computed[i],
                 "source": self.source[i]} for i in order]


def same_state(a: np.ndarray, b: np.ndarray, rtol: float) -> bool:
    """True when two driving states differ by less than rtol (max norm, relative to b's range)."""
    scale = max(float(np.max(np.abs(b))), 1e-30)
    return float(np.max(np.abs(a - b))) <= rtol * scale


def schedule(evaluate: Callable[[float], float], t_start: float, t_first_rain: float,
             t_end: float, n_scan: int, time_tolerance: float,
             state: Callable[[float], np.ndarray] | None = None, state_rtol: float = 1e-4,
             scan_times: Sequence[float] | None = None) -> Schedule:
    """Find the first time F_S < 1 with a coarse scan then bisection; see the module docstring."""
    if not (t_start <= t_first_rain <= t_end):
        raise ValueError("need t_start <= t_first_rain <= t_end")
    if n_scan < 2 or time_tolerance <= 0:
        raise ValueError("need n_scan >= 2 and time_tolerance > 0")
    out = Schedule()
    states: list[tuple[np.ndarray, float, float]] = []

    def fs_at(t: float) -> float:
        if state is not None:
            s = state(t)
            for s_old, fs_old, t_old in states:
                if same_state(s, s_old, state_rtol):
                    out.times.append(t)
                    out.fs.append(fs_old)
                    out.computed.append(False)
                    out.source.append(t_old)
                    return fs_old
        f = float(evaluate(t))
        if not np.isfinite(f):
            raise RuntimeError(f"F_S at t = {t} s is not finite")
        out.times.append(t)
        out.fs.append(f)
        out.computed.append(True)
        out.source.append(t)
        if state is not None:
            states.append((s, f, t))
        return f

    if fs_at(t_start) < 1.0:
        out.status = "unstable_initially"
        out.failure_time = t_start
        return out
    grid = list(scan_times) if scan_times is not None else \
        list(np.linspace(t_first_rain, t_end, n_scan))
    grid = [t for t in grid if t > t_start]
    lo = t_start
    for t in grid:
        if fs_at(t) < 1.0:
            hi = t
            while hi - lo > time_tolerance:
                mid = 0.5 * (lo + hi)
                if fs_at(mid) < 1.0:
                    hi = mid
                else:
                    lo = mid
            out.status = "failed"
            out.failure_time = hi
            out.bracket = (lo, hi)
            return out
        lo = t
    return out
