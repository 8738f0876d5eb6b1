"""Limit-equilibrium cross-check: Bishop's simplified method with a circular-surface search.

Bishop (1955), "The use of the slip circle in the stability analysis of slopes",
Geotechnique 5(1):7-17. For a circle (centre xc, yc; radius R) cutting the ground surface at
x_a < x_b, the sliding mass is cut into n vertical slices of width b; slice i has weight W_i,
base inclination alpha_i (sin alpha_i = (xc - x_i)/R for a slope descending towards +x, or
(x_i - xc)/R for one descending towards -x), base cohesion c_i, friction phi_i and effective
pore pressure p*_i (= S_e u_w; zero when dry) at the base:

    F = sum_i [c_i b + (W_i - p*_i b) tan(phi_i)] / m_i  /  sum_i W_i sin(alpha_i),
    m_i = cos(alpha_i) + sin(alpha_i) tan(phi_i) / F          (fixed-point iteration on F).

Geometry and materials are those of the scene's layered section (the same dict the SSR uses):
the surface and layer-bottom polylines, per-layer c, phi, unit weight; a wet case passes
callables gamma(x, y) and p_star(x, y) built from the same per-vertex field as the SSR.
Circles must stay above the section's base (the lowest polyline) and inside [x_left, x_right];
circles with m_i < M_ALPHA_MIN on any slice are discarded (Whitman & Bailey 1967's caution).

Search: a grid of centres over a box above the slope, and for each centre radii from the
tangent to depth levels between the base and the surface; then the grid is refined twice
around the best circle. Pure functions, numpy only.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

M_ALPHA_MIN = 0.2
Field = Callable[[np.ndarray, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Section:
    """Layered section: polylines[0] is the surface, polylines[i+1] the bottom of layer i."""
    x_left: float
    x_right: float
    polylines: tuple[np.ndarray, ...]
    cohesion: np.ndarray        # Pa, per layer
    tan_phi: np.ndarray         # -, per layer
    unit_weight: np.ndarray     # N/m3, per layer (dry, used when no gamma field is given)

    def y(self, i: int, x: np.ndarray) -> np.ndarray:
        p = self.polylines[i]
        return np.interp(x, p[:, 0], p[:, 1])

    @property
    def facing(self) -> int:
        """+1 when the surface descends towards +x (the mass slides towards +x), else -1."""
        s = self.polylines[0]
        return 1 if s[0, 1] >= s[-1, 1] else -1


def section_from_scene(scene: Mapping, g: float = 9.81) -> Section:
    """The scene's section and per-layer strengths (c in Pa, phi in degrees -> tan phi)."""
    sec = scene["section"]
    polys = [np.asarray(sec["surface"], float)] + [np.asarray(l["bottom"], float) for l in sec["layers"]]
    mech = [scene["materials"][l["material"]]["mechanical"] for l in sec["layers"]]
    return Section(float(sec["x_left"]), float(sec["x_right"]), tuple(polys),
                   np.array([m["cohesion"] for m in mech], float),
                   np.tan(np.radians([m["friction_angle"] for m in mech])),
                   np.array([m["dry_density"] * g for m in mech], float))


@dataclass(frozen=True)
class Circle:
    xc: float
    yc: float
    r: float
    fs: float
    x_entry: float
    x_exit: float


def _surface_interval(sec: Section, xc: float, yc: float, r: float,
                      nsample: int = 200) -> tuple[float, float] | None:
    """The x-range where the circle's lower arc lies below the ground surface (longest run)."""
    x0, x1 = max(sec.x_left, xc - r), min(sec.x_right, xc + r)
    if x1 <= x0:
        return None
    x = np.linspace(x0, x1, nsample)
    arc = yc - np.sqrt(np.maximum(r * r - (x - xc) ** 2, 0.0))
    d = sec.y(0, x) - arc
    inside = d > 0
    if not inside.any():
        return None
    # longest contiguous run of "inside"
    idx = np.flatnonzero(np.diff(np.concatenate([[0], inside.astype(int), [0]])))
    starts, ends = idx[0::2], idx[1::2] - 1
    k = int(np.argmax(ends - starts))
    i0, i1 = starts[k], ends[k]
    if i1 - i0 < 2:
        return None

    def root(ia: int, ib: int) -> float:  # linear interpolation of d = 0 between samples
        da, db = d[ia], d[ib]
        return float(x[ia] + (x[ib] - x[ia]) * da / (da - db)) if da != db else float(x[ia])

    xa = root(i0 - 1, i0) if i0 > 0 else float(x[0])
    xb = root(i1, i1 + 1) if i1 < nsample - 1 else float(x[-1])
    # a circle leaving the section through a side wall is not admissible
    if (i0 == 0 and x[0] > xc - r + 1e-9) or (i1 == nsample - 1 and x[-1] < xc + r - 1e-9):
        return None
    return xa, xb


def _layer_index(sec: Section, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Layer containing each point (x, y); the bottom layer for points below all bottoms."""
    nl = len(sec.polylines) - 1
    k = np.full(x.shape, nl - 1)
    for i in range(nl - 1, -1, -1):
        k = np.where(y >= sec.y(i + 1, x), i, k)
    return np.minimum(k, nl - 1)


def _gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    t, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (t + 1.0), 0.5 * w


def bishop_fs(sec: Section, xc: float, yc: float, r: float, nslices: int = 60,
              gamma: Field | None = None, p_star: Field | None = None,
              tol: float = 1e-6, max_iter: int = 100) -> tuple[float, float, float]:
    """Bishop simplified F for one circle; (F, x_entry, x_exit). F = inf if not admissible."""
    iv = _surface_interval(sec, xc, yc, r)
    if iv is None:
        return math.inf, math.nan, math.nan
    xa, xb = iv
    edges = np.linspace(xa, xb, nslices + 1)
    xm = 0.5 * (edges[:-1] + edges[1:])
    b = edges[1] - edges[0]
    yb = yc - np.sqrt(np.maximum(r * r - (xm - xc) ** 2, 0.0))
    ys = sec.y(0, xm)
    if np.any(yb < sec.y(len(sec.polylines) - 1, xm) - 1e-9):
        return math.inf, xa, xb          # below the base of the model
    h = np.maximum(ys - yb, 0.0)
    if gamma is None:
        w = np.zeros_like(xm)
        for i in range(len(sec.polylines) - 1):
            top = np.minimum(sec.y(i, xm), ys)
            bot = np.maximum(sec.y(i + 1, xm), yb)
            w += sec.unit_weight[i] * np.maximum(top - bot, 0.0)
        w *= b
    else:
        t, wt = _gauss(8)
        yy = yb[:, None] + h[:, None] * t[None, :]
        w = b * h * (gamma(np.repeat(xm, 8).reshape(-1, 8), yy) @ wt)
    k = _layer_index(sec, xm, yb + 1e-9)
    c, tphi = sec.cohesion[k], sec.tan_phi[k]
    u = np.zeros_like(xm) if p_star is None else np.asarray(p_star(xm, yb), float)
    sin_a = sec.facing * (xc - xm) / r
    cos_a = np.sqrt(np.maximum(1.0 - sin_a ** 2, 0.0))
    drive = float(np.sum(w * sin_a))
    if drive <= 0:
        return math.inf, xa, xb
    num = c * b + np.maximum(w - u * b, 0.0) * tphi
    f = 1.0
    for _ in range(max_iter):
        m = cos_a + sin_a * tphi / f
        if np.any(m < M_ALPHA_MIN):
            return math.inf, xa, xb
        fn = float(np.sum(num / m)) / drive
        if abs(fn - f) < tol * fn:
            f = fn
            break
        f = fn
    return f, xa, xb


def search(sec: Section, gamma: Field | None = None, p_star: Field | None = None,
           n_centres: int = 16, n_radii: int = 16, refinements: int = 2,
           min_depth: float = 0.0, nslices: int = 60,
           box: tuple[float, float, float, float] | None = None) -> Circle:
    """Critical circle: grid of centres x radii, then refined around the best one.

    ``box`` = (x0, x1, y0, y1) for the centres; default: over the whole section, from the crest
    lowest surface point up to twice the section height above the crest. Radii: tangent to
    ``n_radii`` levels between ``min_depth`` below the surface under the centre and the base.
    """
    surf = sec.polylines[0]
    base_y = float(np.min(sec.polylines[-1][:, 1]))
    top_y, low_y = float(surf[:, 1].max()), float(surf[:, 1].min())
    height = top_y - base_y
    if box is None:
        box = (sec.x_left, sec.x_right, low_y, top_y + 2.0 * height)
    x0, x1, y0, y1 = box
    best = Circle(math.nan, math.nan, math.nan, math.inf, math.nan, math.nan)
    for level in range(refinements + 1):
        xs = np.linspace(x0, x1, n_centres)
        ys = np.linspace(y0, y1, n_centres)
        for xc in xs:
            for yc in ys:
                ys_here = float(np.interp(xc, surf[:, 0], surf[:, 1]))
                # tangent levels: from just below the surface vertically under the centre
                # down to the base; radius = yc - level
                lv_top = min(ys_here, top_y) - min_depth
                levels = np.linspace(base_y, lv_top, n_radii)
                for lev in levels:
                    r = yc - lev
                    if r <= 0:
                        continue
                    f, xa, xb = bishop_fs(sec, xc, yc, r, nslices, gamma, p_star)
                    if f < best.fs:
                        best = Circle(float(xc), float(yc), float(r), f, xa, xb)
        if not math.isfinite(best.fs):
            break
        hx, hy = (x1 - x0) / max(n_centres - 1, 1), (y1 - y0) / max(n_centres - 1, 1)
        x0, x1 = best.xc - 2.0 * hx, best.xc + 2.0 * hx
        y0, y1 = max(best.yc - 2.0 * hy, low_y), best.yc + 2.0 * hy
    # final radius polish at the best centre
    if math.isfinite(best.fs):
        for r in np.linspace(0.9 * best.r, 1.1 * best.r, 41):
            f, xa, xb = bishop_fs(sec, best.xc, best.yc, float(r), nslices, gamma, p_star)
            if f < best.fs:
                best = Circle(best.xc, best.yc, float(r), f, xa, xb)
    return best


def field_from_vertices(xy: np.ndarray, values: np.ndarray) -> Field:
    """Piecewise-linear interpolant (scipy) of a per-vertex field; nearest value outside."""
    from scipy.interpolate import LinearNDInterpolator, NearestNDInterpolator

    lin = LinearNDInterpolator(xy[:, :2], values)
    near = NearestNDInterpolator(xy[:, :2], values)

    def f(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        v = lin(x, y)
        bad = np.isnan(v)
        if np.any(bad):
            v[bad] = near(np.asarray(x)[bad], np.asarray(y)[bad])
        return v

    return f
