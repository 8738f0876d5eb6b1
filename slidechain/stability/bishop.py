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

import functools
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


def _surface_intervals(sec: Section, xc: np.ndarray, yc: np.ndarray, r: np.ndarray,
                       nsample: int = 200) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each circle, the x-range where its lower arc lies below the ground surface (the longest
    run of nsample samples; the first if two are as long), its ends interpolated linearly.
    Returns (ok, x_a, x_b); ok is False where the arc does not cut the ground in at least three
    samples or leaves the section through a side wall."""
    x0, x1 = np.maximum(sec.x_left, xc - r), np.minimum(sec.x_right, xc + r)
    ok = x1 > x0
    step = (x1 - x0) / (nsample - 1)
    x = np.arange(nsample)[None, :] * step[:, None] + x0[:, None]     # = np.linspace per row
    x[:, -1] = x1
    arc = yc[:, None] - np.sqrt(np.maximum(r[:, None] ** 2 - (x - xc[:, None]) ** 2, 0.0))
    d = sec.y(0, x) - arc
    inside = d > 0
    run = np.zeros(len(r), dtype=int)
    best_len = np.zeros(len(r), dtype=int)
    best_end = np.zeros(len(r), dtype=int)
    for j in range(nsample):          # length of the run ending at j; keep the first longest
        run = (run + 1) * inside[:, j]
        longer = run > best_len
        best_len[longer] = run[longer]
        best_end[longer] = j
    i1 = best_end
    i0 = best_end - best_len + 1
    ok &= (best_len > 0) & (i1 - i0 >= 2)
    rows = np.arange(len(r))

    def root(ia: np.ndarray, ib: np.ndarray) -> np.ndarray:   # d = 0 between two samples
        xa_, xb_, da, db = x[rows, ia], x[rows, ib], d[rows, ia], d[rows, ib]
        same = da == db
        return np.where(same, xa_, xa_ + (xb_ - xa_) * da / np.where(same, 1.0, da - db))

    xa = np.where(i0 > 0, root(np.maximum(i0 - 1, 0), i0), x[:, 0])
    xb = np.where(i1 < nsample - 1, root(i1, np.minimum(i1 + 1, nsample - 1)), x[:, -1])
    # a circle leaving the section through a side wall is not admissible
    wall = ((i0 == 0) & (x[:, 0] > xc - r + 1e-9)) | ((i1 == nsample - 1) & (x[:, -1] < xc + r - 1e-9))
    return ok & ~wall, xa, xb


def _layer_index(sec: Section, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Layer containing each point (x, y); the bottom layer for points below all bottoms."""
    nl = len(sec.polylines) - 1
    k = np.full(x.shape, nl - 1)
    for i in range(nl - 1, -1, -1):
        k = np.where(y >= sec.y(i + 1, x), i, k)
    return np.minimum(k, nl - 1)


@functools.lru_cache(maxsize=None)
def _gauss(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gauss-Legendre points and weights on [0, 1] (cached: computing them cost a third of a search)."""
    t, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (t + 1.0), 0.5 * w


def bishop_fs_many(sec: Section, xc: np.ndarray, yc: np.ndarray, r: np.ndarray, nslices: int = 60,
                   gamma: Field | None = None, p_star: Field | None = None,
                   tol: float = 1e-6, max_iter: int = 100) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Bishop simplified F of many circles at once (arrays of centres and radii, evaluated
    together: one circle at a time cost ~0.4 ms of Python overhead each, 12 000 per search).
    Returns (F, x_entry, x_exit); F = inf where the circle is not admissible."""
    xc, yc, r = (np.atleast_1d(np.asarray(a, float)) for a in (xc, yc, r))
    n = len(r)
    fs = np.full(n, math.inf)
    ok, xa_all, xb_all = _surface_intervals(sec, xc, yc, r)
    xa_out, xb_out = np.where(ok, xa_all, math.nan), np.where(ok, xb_all, math.nan)
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return fs, xa_out, xb_out
    xc, yc, r, xa, xb = xc[idx], yc[idx], r[idx], xa_all[idx], xb_all[idx]
    step = (xb - xa) / nslices
    edges = np.arange(nslices + 1)[None, :] * step[:, None] + xa[:, None]   # = np.linspace per row
    edges[:, -1] = xb
    xm = 0.5 * (edges[:, :-1] + edges[:, 1:])
    b = (edges[:, 1] - edges[:, 0])[:, None]
    yb = yc[:, None] - np.sqrt(np.maximum(r[:, None] ** 2 - (xm - xc[:, None]) ** 2, 0.0))
    ys = sec.y(0, xm)
    valid = ~np.any(yb < sec.y(len(sec.polylines) - 1, xm) - 1e-9, axis=1)   # above the model's base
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
        yy = yb[..., None] + h[..., None] * t
        xx = np.broadcast_to(xm[..., None], yy.shape)
        w = b * h * (np.asarray(gamma(xx, yy), float) @ wt)
    k = _layer_index(sec, xm, yb + 1e-9)
    c, tphi = sec.cohesion[k], sec.tan_phi[k]
    u = np.zeros_like(xm) if p_star is None else np.asarray(p_star(xm, yb), float)
    sin_a = sec.facing * (xc[:, None] - xm) / r[:, None]
    cos_a = np.sqrt(np.maximum(1.0 - sin_a ** 2, 0.0))
    drive = np.sum(w * sin_a, axis=1)
    valid &= drive > 0
    num = c * b + np.maximum(w - u * b, 0.0) * tphi
    f = np.ones(len(idx))
    active = valid.copy()
    for _ in range(max_iter):         # fixed point on F, circle by circle until each converges
        if not active.any():
            break
        m = cos_a + sin_a * tphi / f[:, None]
        steep = active & np.any(m < M_ALPHA_MIN, axis=1)
        valid &= ~steep
        active &= ~steep
        fn = np.sum(num / m, axis=1) / np.where(drive > 0, drive, 1.0)
        done = active & (np.abs(fn - f) < tol * fn)
        f = np.where(active, fn, f)
        active &= ~done
    fs[idx] = np.where(valid, f, math.inf)
    return fs, xa_out, xb_out


def bishop_fs(sec: Section, xc: float, yc: float, r: float, nslices: int = 60,
              gamma: Field | None = None, p_star: Field | None = None,
              tol: float = 1e-6, max_iter: int = 100) -> tuple[float, float, float]:
    """Bishop simplified F for one circle; (F, x_entry, x_exit). F = inf if not admissible."""
    f, xa, xb = bishop_fs_many(sec, xc, yc, r, nslices, gamma, p_star, tol, max_iter)
    return float(f[0]), float(xa[0]), float(xb[0])


def _best_of(sec: Section, best: Circle, xc: np.ndarray, yc: np.ndarray, r: np.ndarray,
             nslices: int, gamma: Field | None, p_star: Field | None, chunk: int = 1024) -> Circle:
    """The first circle of the list with the lowest F, if lower than ``best`` (else ``best``)."""
    for s in range(0, len(r), chunk):
        f, xa, xb = bishop_fs_many(sec, xc[s:s + chunk], yc[s:s + chunk], r[s:s + chunk], nslices,
                                   gamma, p_star)
        i = int(np.argmin(f))
        if f[i] < best.fs:
            best = Circle(float(xc[s + i]), float(yc[s + i]), float(r[s + i]), float(f[i]),
                          float(xa[i]), float(xb[i]))
    return best


def search(sec: Section, gamma: Field | None = None, p_star: Field | None = None,
           n_centres: int = 16, n_radii: int = 16, refinements: int = 2,
           min_depth: float = 0.0, nslices: int = 60,
           box: tuple[float, float, float, float] | None = None) -> Circle:
    """Critical circle: grid of centres x radii, then refined around the best one.

    ``box`` = (x0, x1, y0, y1) for the centres; default: over the whole section, from the crest
    lowest surface point up to twice the section height above the crest. Radii: tangent to
    ``n_radii`` levels between ``min_depth`` below the surface under the centre and the base.
    Ties keep the first circle in the order centre x, centre y, radius.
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
        cx, cy, cr = [], [], []
        for xc in np.linspace(x0, x1, n_centres):
            ys_here = float(np.interp(xc, surf[:, 0], surf[:, 1]))
            # tangent levels: from just below the surface vertically under the centre down to
            # the base; radius = yc - level
            levels = np.linspace(base_y, min(ys_here, top_y) - min_depth, n_radii)
            for yc in np.linspace(y0, y1, n_centres):
                r = yc - levels
                r = r[r > 0]
                cx.append(np.full(r.size, xc))
                cy.append(np.full(r.size, yc))
                cr.append(r)
        best = _best_of(sec, best, np.concatenate(cx), np.concatenate(cy), np.concatenate(cr),
                        nslices, gamma, p_star)
        if not math.isfinite(best.fs):
            break
        hx, hy = (x1 - x0) / max(n_centres - 1, 1), (y1 - y0) / max(n_centres - 1, 1)
        x0, x1 = best.xc - 2.0 * hx, best.xc + 2.0 * hx
        y0, y1 = max(best.yc - 2.0 * hy, low_y), best.yc + 2.0 * hy
    # final radius polish at the best centre
    if math.isfinite(best.fs):
        r = np.linspace(0.9 * best.r, 1.1 * best.r, 41)
        best = _best_of(sec, best, np.full(r.size, best.xc), np.full(r.size, best.yc), r,
                        nslices, gamma, p_star)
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
