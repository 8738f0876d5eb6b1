"""Failure surface and failed mass from the strength-reduction mechanism.

Inputs
- ``mechanism.vtu`` of ``freefem/ssr.edp`` (smallest non-converged SRF): cell data
  ``incremental_shear_strain`` (engineering maximum shear strain of the displacement accumulated
  over the failed trial, i.e. of the collapse mechanism), per triangle; point data
  ``incremental_displacement`` and its magnitude |du| (kept on the failed mass). Without the cell
  field the strain is computed from the P1 incremental displacement (:func:`shear_strain`).
- ``mesh/mesh.msh`` of the mesh stage (exact vertex coordinates, triangles, region tags); the
  infiltration fields are given in its vertex order.
- The ground-surface polyline of the scene (``section.surface``, x increasing).
- Optional per-vertex infiltration fields on that mesh: ``psi`` (pressure head, m), ``theta``
  (volumetric water content), ``S`` (saturation); plus the analysed time and F_S.

Rule (the ridge of incremental shear strain)
    The slip surface is the one path y(x), monotone in x, that leaves the ground surface at a
    scarp, runs below it and comes back to the ground at the exit, and maximises
    sum over its steps of (mean strain along the step - lambda) x (width of the step in x),
    with lambda = ``LAMBDA_FRACTION`` (0.5) x the mean strain along the path itself (a fixed
    point, found by iterating from lambda = the domain's mean strain; 2-4 iterations here). It
    is found exactly on a graph by dynamic programming: columns every ``step`` (half the median
    mesh edge) plus the ground-surface vertices, nodes every ``step`` below the ground; a step
    goes from one column to the next (at most ``ANGLE_MAX_DEG`` = 80 deg steep between interior
    columns; the first and last step, from and to the ground, may be steeper: the scarp); the
    strain (P0 of ssr.edp, averaged to the vertices, P1, rasterised at step/2) is integrated
    along each step by the trapezoid rule. Each interior node is then moved to the vertex of the
    parabola through the strain at its row and its two neighbours (at most half a row). The
    failed mass is the closed polygon: slip polyline from the upper exit to the lower exit, then
    the ground surface back to the upper exit: everything between the slip surface and the
    ground.
    Why: in a collapse mechanism the moving body slides on a band of concentrated shear; the
    strain of a rigidly moving block is zero whatever its speed, so the band's ridge marks the
    slip surface also where the block's |du| varies (a wet toe that moves more than the soil
    above it, a slab whose |du| grows downslope), where the former half-maximum |du| rule gave a
    lens under the surface or a slab cut short (docs/stability.md, "Failure surface"). The path
    is a graph over x by construction, so it never folds back and the post-failure terrain
    (slidechain/runout/transition.py) never overhangs; one excursion from the ground and back gives one
    surface and one mass. Weighting the steps by their width in x (not their length) stops the
    path from gaining by zigzagging inside a band several rows wide; lambda at half the path's
    own mean strain keeps a step only where the strain is at least half that of the band (the
    band's half-width, as the half-maximum of the former rule), scale-free (no strain unit).

Outputs
- ``failure.json``: time, F_S, the failed SRF, ``slip_polyline`` [[x, y], ...] (m, x
  horizontal, y up, upper exit first), ``failed_polygon`` (closed: last point = first),
  ``area_m2``, area-weighted ``mean_S``, ``S_percentiles``, ``S_histogram``,
  ``mean_pore_pressure_Pa`` (u_w = gamma_w psi, positive where psi > 0), ``mean_suction_Pa``,
  ``fold_back_m`` (0 by construction), ``ridge_fraction``, ``ridge_lambda`` (the fixed-point
  lambda, a fraction of the maximum strain), ``ridge_mean_shear_strain`` (along the surface),
  ``ridge_step_m``, and the ``criterion`` text.
- ``failed_mass.vtu``: the mesh triangles whose centroid lies inside the failed polygon, with
  point data S, psi, theta (when given) and |du|, cell data ``region``.

Integrals over the polygon are exact for piecewise-linear fields: each mesh triangle is clipped
by the polygon (Sutherland-Hodgman against the convex triangle), and a linear field integrates
to area x value at the piece's centroid. Percentiles, the histogram and the nonlinear means
(suction, positive pressure) use 64 sub-triangles per clipped piece (area-weighted samples).

Entry: ``python -m slidechain trace_slip_surface SCENE.yaml MESH.msh MECHANISM.vtu OUTDIR
[--fields FIELDS.csv] [--time T] [--summary summary.json]``.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from slidechain.core.geometry import distance_to_polyline, fold_back, inside_polygon, polygon_area
from slidechain.core.physics import GAMMA_W

LAMBDA_FRACTION = 0.5           # a step belongs to the ridge when its strain exceeds half the path's mean
ANGLE_MAX_DEG = 80.0            # steepest step of the path between two interior columns
PERCENTILES = (5, 10, 25, 50, 75, 90, 95)
S_BINS = np.linspace(0.0, 1.0, 11)
CRITERION = ("slip surface: the ridge of incremental shear strain of the first non-converged SRF "
             "trial, the one path monotone in x from a ground point down into the slope and back "
             "to the ground that maximises the integral of (strain - {f:g} x its own mean strain) "
             "along it (dynamic programming over columns every {step:.3g} m, steps <= "
             "{angle:g} deg between interior columns); failed polygon = slip polyline + ground "
             "surface between its exit points")


@dataclass
class Mesh2D:
    """Triangle mesh: points (n, 2) in m, triangles (m, 3), optional region tag per triangle."""
    points: np.ndarray
    triangles: np.ndarray
    regions: np.ndarray | None = None


@dataclass
class FailureSurface:
    """The slip polyline (upper exit first), the closed failed polygon, and the ridge search:
    ``lam`` the strain (fraction of the maximum) a step must exceed, ``ridge_strain`` the mean
    incremental shear strain along the slip polyline, ``iterations`` of the lam fixed point,
    ``step`` the column spacing (m)."""
    slip_polyline: np.ndarray
    failed_polygon: np.ndarray
    lam: float
    fraction: float
    area_m2: float
    ridge_strain: float
    iterations: int
    step: float


# ------------------------------------------------------------------------------------ reading
def read_mesh(path: Path) -> Mesh2D:
    """Triangles of a mesh file (gmsh .msh or .vtu) with the region tag when present."""
    import meshio

    path = Path(path)
    m = meshio.read(path, file_format="gmsh" if path.suffix == ".msh" else None)
    tri = m.get_cells_type("triangle")
    reg = None
    for key in ("gmsh:physical", "region", "Label"):
        if key in m.cell_data:
            try:
                reg = np.asarray(m.get_cell_data(key, "triangle")).ravel().astype(int)
                break
            except KeyError:
                pass
    return Mesh2D(np.asarray(m.points[:, :2], float), np.asarray(tri, int), reg)


@dataclass
class Mechanism:
    """ssr.edp's mechanism.vtu: points (n, 2), |du| and du (n, 2) per point, triangles, and the
    cell field ``incremental_shear_strain`` when written (None otherwise)."""
    points: np.ndarray
    du_magnitude: np.ndarray
    du: np.ndarray | None
    triangles: np.ndarray
    shear_strain: np.ndarray | None


def read_mechanism(path: Path) -> Mechanism:
    """The collapse mechanism of ``mechanism.vtu`` (point data ``incremental_displacement``,
    ``incremental_displacement_magnitude``; cell data ``incremental_shear_strain``)."""
    import meshio

    m = meshio.read(Path(path))
    n = len(m.points)
    du = None
    if "incremental_displacement" in m.point_data:
        du = np.asarray(m.point_data["incremental_displacement"], float).reshape(n, -1)[:, :2]
    if "incremental_displacement_magnitude" in m.point_data:
        mag = np.asarray(m.point_data["incremental_displacement_magnitude"], float).reshape(n, -1)[:, 0]
    else:
        mag = np.linalg.norm(du, axis=1)
    tri = np.asarray(m.get_cells_type("triangle"), int)
    shear = None
    if "incremental_shear_strain" in m.cell_data:
        shear = np.asarray(m.get_cell_data("incremental_shear_strain", "triangle"), float).reshape(len(tri), -1)[:, 0]
    return Mechanism(np.asarray(m.points[:, :2], float), mag, du, tri, shear)


def mechanism_strain(mesh: Mesh2D, mech: Mechanism, tol: float = 1e-4) -> np.ndarray:
    """Incremental shear strain per mesh triangle: the VTU's cell field matched by triangle
    centroid (within ``tol`` x the mesh extent), or computed from the P1 incremental
    displacement (:func:`shear_strain`) when the cell field is absent."""
    if mech.shear_strain is None:
        if mech.du is None:
            raise ValueError("mechanism.vtu holds neither incremental_shear_strain nor incremental_displacement")
        return shear_strain(mesh.points, mesh.triangles, to_mesh_order(mesh.points, mech.points, mech.du, tol))
    c_mesh = mesh.points[mesh.triangles].mean(axis=1)
    c_vtu = mech.points[mech.triangles].mean(axis=1)
    return to_mesh_order(c_mesh, c_vtu, mech.shear_strain, tol)


def to_mesh_order(mesh_points: np.ndarray, field_points: np.ndarray, values: np.ndarray,
                  tol: float = 1e-4) -> np.ndarray:
    """Values given at ``field_points`` re-ordered to ``mesh_points`` (nearest vertex).

    Identity when the two point sets coincide in order (the usual case: FreeFEM keeps the gmsh
    vertex order; the VTU stores ~7 significant digits). Raises when a vertex has no match
    within ``tol`` x the mesh extent.
    """
    scale = float(np.ptp(mesh_points, axis=0).max())
    if len(mesh_points) == len(field_points) and np.abs(mesh_points - field_points).max() <= tol * scale:
        return np.asarray(values)
    from scipy.spatial import cKDTree

    d, idx = cKDTree(field_points).query(mesh_points)
    if d.max() > tol * scale:
        raise ValueError(f"field points do not match the mesh (max distance {d.max():.3g} m)")
    return np.asarray(values)[idx]


# --------------------------------------------------------------------------------- geometry
def resample_polyline(line: np.ndarray, n: int = 200) -> np.ndarray:
    """n points equally spaced by arc length along a polyline (for distances and plots)."""
    line = np.asarray(line, float)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])
    t = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(t, s, line[:, 0]), np.interp(t, s, line[:, 1])])


def ground_between(surface: np.ndarray, xa: float, xb: float) -> np.ndarray:
    """Ground-surface vertices strictly between x = xa and x = xb, in the order xa -> xb."""
    s = np.asarray(surface, float)
    lo, hi = min(xa, xb), max(xa, xb)
    inner = s[(s[:, 0] > lo) & (s[:, 0] < hi)]
    return inner if xa <= xb else inner[::-1]


# ------------------------------------------------------------------------ the slip surface rule
def shear_strain(points: np.ndarray, triangles: np.ndarray, disp: np.ndarray) -> np.ndarray:
    """Engineering maximum shear strain sqrt((u_x,x - u_y,y)^2 + (u_x,y + u_y,x)^2) per triangle
    of a P1 displacement field ``disp`` (n, 2): ssr.edp's ``incremental_shear_strain`` (there
    from the P2 field), zero for any rigid motion."""
    p, u = points[triangles], np.asarray(disp, float)[triangles]
    x1, y1 = p[:, 1, 0] - p[:, 0, 0], p[:, 1, 1] - p[:, 0, 1]
    x2, y2 = p[:, 2, 0] - p[:, 0, 0], p[:, 2, 1] - p[:, 0, 1]
    det = x1 * y2 - x2 * y1
    d1, d2 = u[:, 1] - u[:, 0], u[:, 2] - u[:, 0]
    ux_x, ux_y = (y2 * d1[:, 0] - y1 * d2[:, 0]) / det, (x1 * d2[:, 0] - x2 * d1[:, 0]) / det
    uy_x, uy_y = (y2 * d1[:, 1] - y1 * d2[:, 1]) / det, (x1 * d2[:, 1] - x2 * d1[:, 1]) / det
    return np.sqrt((ux_x - uy_y) ** 2 + (ux_y + uy_x) ** 2)


def triangle_areas(points: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    p = points[triangles]
    return 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                        - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))


def vertex_average(mesh: Mesh2D, cell: np.ndarray) -> np.ndarray:
    """Area-weighted mean of a per-triangle field over the triangles around each vertex (P1)."""
    area = triangle_areas(mesh.points, mesh.triangles)
    num, den = np.zeros(len(mesh.points)), np.zeros(len(mesh.points))
    for k in range(3):
        np.add.at(num, mesh.triangles[:, k], area * cell)
        np.add.at(den, mesh.triangles[:, k], area)
    return num / np.maximum(den, 1e-300)


@dataclass
class StrainRaster:
    """A P1 field sampled on a regular grid (spacing ``step``), filled outside the mesh by the
    nearest inside value, sampled bilinearly; ``inside`` marks the grid points in the mesh."""
    x0: float
    y0: float
    step: float
    values: np.ndarray          # (nx, ny)
    inside: np.ndarray          # (nx, ny) bool

    def __call__(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        from scipy.ndimage import map_coordinates

        x, y = np.asarray(x, float), np.asarray(y, float)
        c = np.stack([(x.ravel() - self.x0) / self.step, (y.ravel() - self.y0) / self.step])
        return map_coordinates(self.values, c, order=1, mode="nearest").reshape(x.shape)

    def contains(self, x: np.ndarray, y: np.ndarray) -> np.ndarray:
        i = np.rint((np.asarray(x) - self.x0) / self.step).astype(int)
        j = np.rint((np.asarray(y) - self.y0) / self.step).astype(int)
        ok = (i >= 0) & (i < self.inside.shape[0]) & (j >= 0) & (j < self.inside.shape[1])
        out = np.zeros(np.shape(i), bool)
        out[ok] = self.inside[i[ok], j[ok]]
        return out


def strain_raster(mesh: Mesh2D, g_vertex: np.ndarray, step: float) -> StrainRaster:
    """The P1 field on a grid of spacing ``step`` over the mesh's bounding box."""
    import matplotlib.tri as mtri
    from scipy.ndimage import distance_transform_edt

    lo, hi = mesh.points.min(axis=0), mesh.points.max(axis=0)
    nx, ny = int(np.ceil((hi[0] - lo[0]) / step)) + 1, int(np.ceil((hi[1] - lo[1]) / step)) + 1
    gx, gy = np.meshgrid(lo[0] + step * np.arange(nx), lo[1] + step * np.arange(ny), indexing="ij")
    tri = mtri.Triangulation(mesh.points[:, 0], mesh.points[:, 1], mesh.triangles)
    v = np.ma.filled(mtri.LinearTriInterpolator(tri, g_vertex)(gx, gy), np.nan)
    inside = np.isfinite(v)
    if not inside.any():
        raise ValueError("the strain raster holds no point of the mesh")
    idx = distance_transform_edt(~inside, return_distances=False, return_indices=True)
    v = v[tuple(idx)]
    return StrainRaster(float(lo[0]), float(lo[1]), float(step), v, inside)


def _segment_integral(field: StrainRaster, x0, y0, x1, y1, n: int) -> tuple[np.ndarray, np.ndarray]:
    """(mean of the field along each segment (trapezoid rule, n points) x its width x1 - x0,
    that width). Weighting by the horizontal width, not the length, keeps a path from gaining
    by zigzagging inside a band several rows wide."""
    t = np.linspace(0.0, 1.0, n)
    shape = np.broadcast(x0, y0, x1, y1).shape
    x0, y0, x1, y1 = (np.broadcast_to(a, shape)[..., None] for a in (x0, y0, x1, y1))
    v = field(x0 + t * (x1 - x0), y0 + t * (y1 - y0))
    w = np.full(n, 1.0 / (n - 1))
    w[[0, -1]] *= 0.5
    width = (x1 - x0)[..., 0]
    return (v @ w) * width, width


@dataclass
class RidgeGraph:
    """Columns x_i (with the ground y_i), rows y_j, and the integrals of the strain and the
    lengths of every admissible step of a path that is monotone in x."""
    xs: np.ndarray
    ground: np.ndarray
    ys: np.ndarray
    valid: np.ndarray           # (N, M) node (i, j) below the ground and inside the mesh
    k_max: int
    step_g: np.ndarray          # (N-1, M, 2K+1): node (i, j) -> (i+1, j+k)
    step_l: np.ndarray
    step_ok: np.ndarray
    in_g: np.ndarray            # (N-1, M): ground point i -> node (i+1, j)
    in_l: np.ndarray
    out_g: np.ndarray           # (N-1, M): node (i, j) -> ground point i+1
    out_l: np.ndarray
    g_nodes: np.ndarray         # (N, M) field at the nodes


def ridge_graph(field: StrainRaster, surface: np.ndarray, step: float,
                angle_max_deg: float = ANGLE_MAX_DEG) -> RidgeGraph:
    """The column graph of the DP: columns every ``step`` plus the ground-surface vertices (so
    that a chord between two columns on the ground is the ground), rows every ``step``."""
    s = np.asarray(surface, float)
    xs = np.arange(s[0, 0], s[-1, 0] + 0.5 * step, step)
    xs = xs[np.min(np.abs(xs[:, None] - s[None, :, 0]), axis=1) > 0.25 * step]
    xs = np.unique(np.concatenate([xs, s[:, 0]]))
    xs = xs[(xs >= s[0, 0]) & (xs <= s[-1, 0])]
    ground = np.interp(xs, s[:, 0], s[:, 1])
    ylo = field.y0
    ys = ylo + step * (np.arange(int(np.ceil((ground.max() - ylo) / step))) + 0.5)
    gx, gy = np.meshgrid(xs, ys, indexing="ij")
    valid = (gy < ground[:, None] - 0.05 * step) & field.contains(gx, gy)
    dx = np.diff(xs)
    tan = np.tan(np.radians(angle_max_deg))
    k_max = max(1, int(np.floor(dx.max() * tan / step)))
    ks = np.arange(-k_max, k_max + 1)
    x0, x1 = xs[:-1, None, None], xs[1:, None, None]
    y0 = ys[None, :, None]
    y1 = y0 + ks[None, None, :] * step
    step_g, step_l = _segment_integral(field, x0, y0, x1, y1, 5)
    jn = np.arange(len(ys))[:, None] + ks[None, :]
    in_range = (jn >= 0) & (jn < len(ys))
    tgt = np.zeros((len(xs) - 1, len(ys), len(ks)), bool)
    tgt[:, in_range] = valid[1:][:, jn[in_range]]
    step_ok = (valid[:-1, :, None] & tgt
               & ((np.abs(ks)[None, None, :] * step <= dx[:, None, None] * tan) | (np.abs(ks) <= 1)))
    n_in = max(5, int(np.ceil((ground.max() - ylo) / (0.5 * step))) + 1)
    in_g, in_l = _segment_integral(field, xs[:-1, None], ground[:-1, None], xs[1:, None], ys[None, :], n_in)
    out_g, out_l = _segment_integral(field, xs[:-1, None], ys[None, :], xs[1:, None], ground[1:, None], n_in)
    return RidgeGraph(xs, ground, ys, valid, k_max, step_g, step_l, step_ok, in_g, in_l, out_g, out_l,
                      field(gx, gy))


def best_path(g: RidgeGraph, lam: float) -> tuple[float, list[int], int]:
    """The single excursion ground -> nodes -> ground, monotone in x, that maximises
    sum over its steps of (integral of the field - lam x length). Returns (score, rows j of the
    interior nodes, first interior column)."""
    N, M = g.valid.shape
    K = g.k_max
    score = np.full((N, M), -np.inf)
    back = np.full((N, M), -2, int)             # -1: entered from the ground point i - 1
    total_best, end = -np.inf, None
    for i in range(1, N):
        entry = np.where(g.valid[i], g.in_g[i - 1] - lam * g.in_l[i - 1], -np.inf)
        cont = np.full((M, 2 * K + 1), -np.inf)
        gain = np.where(g.step_ok[i - 1], g.step_g[i - 1] - lam * g.step_l[i - 1], -np.inf)
        # node (i-1, j) -> (i, j + k): arrival row jn = j + k
        for kk, k in enumerate(range(-K, K + 1)):
            j0 = slice(max(0, -k), min(M, M - k))
            j1 = slice(max(0, k), min(M, M + k))
            cont[j1, kk] = score[i - 1, j0] + gain[j0, kk]
        kbest = np.argmax(cont, axis=1)
        cbest = cont[np.arange(M), kbest]
        take_entry = entry >= cbest
        score[i] = np.where(take_entry, entry, cbest)
        back[i] = np.where(take_entry, -1, np.arange(M) - (kbest - K))
        score[i, ~g.valid[i]] = -np.inf
        if i < N - 1:
            ex = score[i] + g.out_g[i] - lam * g.out_l[i]
            j = int(np.argmax(ex))
            if ex[j] > total_best:
                total_best, end = float(ex[j]), (i, j)
    if end is None:
        raise ValueError("no mechanism: no path below the ground surface")
    i, j = end
    rows = [j]
    while back[i, j] != -1:
        j = int(back[i, j])
        i -= 1
        rows.append(j)
    return total_best, rows[::-1], i


def _refine(g: RidgeGraph, cols: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Row positions moved to the ridge: the vertex of the parabola through the field at rows
    j - 1, j, j + 1 of the column (at most half a row), where the node is a local maximum."""
    y = g.ys[rows].astype(float)
    M = len(g.ys)
    for n, (i, j) in enumerate(zip(cols, rows)):
        if 0 < j < M - 1 and g.valid[i, j - 1] and g.valid[i, j + 1]:
            a, b, c = g.g_nodes[i, j - 1], g.g_nodes[i, j], g.g_nodes[i, j + 1]
            curv = a - 2 * b + c
            if b >= a and b >= c and curv < 0:
                y[n] += float(np.clip(0.5 * (a - c) / curv, -0.5, 0.5)) * (g.ys[1] - g.ys[0])
        y[n] = min(y[n], g.ground[i] - 0.05 * (g.ys[1] - g.ys[0]))
    return y


def close_polygon(slip: np.ndarray, surface: np.ndarray) -> np.ndarray:
    """Slip polyline (upper exit -> lower exit) + ground back to the upper exit, closed."""
    back = ground_between(surface, slip[-1, 0], slip[0, 0])
    return np.vstack([slip, back, slip[:1]])


def default_step(mesh: Mesh2D, max_cells: int = 400) -> float:
    """Column and row spacing of the path graph: half the median mesh edge, raised until the
    graph has at most ``max_cells`` columns and rows."""
    e = mesh.points[mesh.triangles] - mesh.points[np.roll(mesh.triangles, 1, axis=1)]
    step = 0.5 * float(np.median(np.hypot(e[..., 0], e[..., 1])))
    return max(step, float(np.ptp(mesh.points, axis=0).max()) / max_cells)


def _path_integrals(g: RidgeGraph, i0: int, rows: list[int]) -> tuple[float, float]:
    """(integral of the field, length) of the path entering at ground column i0 - 1."""
    G = g.in_g[i0 - 1, rows[0]]
    L = g.in_l[i0 - 1, rows[0]]
    K = g.k_max
    for n in range(len(rows) - 1):
        k = rows[n + 1] - rows[n]
        G += g.step_g[i0 + n, rows[n], k + K]
        L += g.step_l[i0 + n, rows[n], k + K]
    last = i0 + len(rows) - 1
    G += g.out_g[last, rows[-1]]
    L += g.out_l[last, rows[-1]]
    return float(G), float(L)


def find_failure_surface(mesh: Mesh2D, strain: np.ndarray, surface: np.ndarray,
                         fraction: float = LAMBDA_FRACTION, step: float | None = None,
                         max_iterations: int = 20) -> FailureSurface:
    """Slip polyline and failed polygon from the per-triangle incremental shear strain of the
    collapse mechanism (see the module docstring for the rule).

    ``strain``: per mesh triangle (e.g. ssr.edp's ``incremental_shear_strain`` or
    :func:`shear_strain` of the incremental displacement); ``surface``: ground polyline, x
    increasing. Raises ValueError when the strain is zero everywhere.
    """
    strain = np.asarray(strain, float)
    surface = np.asarray(surface, float)
    gmax = float(strain.max()) if len(strain) else 0.0
    if not gmax > 0:
        raise ValueError("no mechanism: the incremental shear strain is zero everywhere")
    gv = vertex_average(mesh, strain / gmax)
    step = default_step(mesh) if step is None else float(step)
    graph = ridge_graph(strain_raster(mesh, gv, 0.5 * step), surface, step)
    area = triangle_areas(mesh.points, mesh.triangles)
    lam = float(np.sum(area * strain / gmax) / area.sum())      # start: the domain's mean strain
    seen: list[tuple] = []
    for it in range(max_iterations):
        _, rows, i0 = best_path(graph, lam)
        key = (i0, tuple(rows))
        G, L = _path_integrals(graph, i0, rows)
        if key in seen:
            break
        seen.append(key)
        lam = fraction * G / L
    cols = np.arange(i0, i0 + len(rows))
    y = _refine(graph, cols, np.asarray(rows))
    line = np.vstack([[graph.xs[i0 - 1], graph.ground[i0 - 1]],
                      np.column_stack([graph.xs[cols], y]),
                      [graph.xs[cols[-1] + 1], graph.ground[cols[-1] + 1]]])
    if line[0, 1] < line[-1, 1]:
        line = line[::-1]
    poly = close_polygon(line, surface)
    return FailureSurface(line, poly, lam, fraction, abs(polygon_area(poly)), G / L * gmax,
                          len(seen), step)


# ------------------------------------------------------------------------ integrals over the mass
def clip_convex(subject: np.ndarray, clip: np.ndarray) -> np.ndarray:
    """Sutherland-Hodgman: the part of polygon ``subject`` inside convex CCW polygon ``clip``.

    For a non-convex subject the result may carry zero-area bridges; areas and first moments are
    still exact.
    """
    out = np.asarray(subject, float)
    n = len(clip)
    for k in range(n):
        if len(out) == 0:
            break
        a, b = clip[k], clip[(k + 1) % n]
        edge = b - a
        sp = edge[0] * (out[:, 1] - a[1]) - edge[1] * (out[:, 0] - a[0])
        sq = np.roll(sp, -1)
        q = np.roll(out, -1, axis=0)
        keep, cross = sp >= 0, (sp >= 0) != (sq >= 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            x = out + (sp / np.where(cross, sp - sq, 1.0))[:, None] * (q - out)
        cand = np.stack([out, x], axis=1).reshape(-1, 2)          # p_i, then its crossing
        out = cand[np.stack([keep, cross], axis=1).ravel()]
    return out


def _area_centroid(poly: np.ndarray) -> tuple[float, np.ndarray]:
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cr = x * yn - xn * y
    a = 0.5 * cr.sum()
    if abs(a) < 1e-300:
        return 0.0, poly.mean(axis=0)
    return float(a), np.array([np.sum((x + xn) * cr), np.sum((y + yn) * cr)]) / (6.0 * a)


def polygon_pieces(mesh: Mesh2D, poly: np.ndarray) -> list[tuple[int, np.ndarray]]:
    """(triangle index, clipped piece) for every mesh triangle that overlaps the polygon."""
    p = np.asarray(poly, float)
    if np.allclose(p[0], p[-1]):
        p = p[:-1]
    if polygon_area(p) < 0:
        p = p[::-1]
    lo, hi = p.min(axis=0), p.max(axis=0)
    tp = mesh.points[mesh.triangles]
    cand = np.flatnonzero(np.all(tp.max(axis=1) >= lo, axis=1) & np.all(tp.min(axis=1) <= hi, axis=1))
    # a triangle whose vertices are farther from the polygon's boundary than its longest edge
    # contains no boundary point: wholly inside (its own piece) or wholly outside (skipped)
    tc = tp[cand]
    diam = np.max(np.linalg.norm(tc - np.roll(tc, 1, axis=1), axis=2), axis=1)
    flat = tc.reshape(-1, 2)
    inv = inside_polygon(flat, p).reshape(-1, 3)
    far = (distance_to_polyline(flat, np.vstack([p, p[:1]])).reshape(-1, 3).min(axis=1) > diam)
    out = []
    for t, whole, none in zip(cand, inv.all(axis=1) & far, ~inv.any(axis=1) & far):
        if none:
            continue
        tri = tp[t]
        if polygon_area(tri) < 0:
            tri = tri[::-1]
        piece = tri if whole else clip_convex(p, tri)
        if len(piece) >= 3 and abs(polygon_area(piece)) > 0:
            out.append((int(t), piece))
    return out


def _barycentric(tri: np.ndarray, q: np.ndarray) -> np.ndarray:
    a, b, c = tri
    m = np.array([[b[0] - a[0], c[0] - a[0]], [b[1] - a[1], c[1] - a[1]]])
    l12 = np.linalg.solve(m, (q - a).T).T
    return np.column_stack([1 - l12.sum(axis=1), l12])


def _subsample(piece: np.ndarray, n: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Centroids and areas of the n^2 sub-triangles of each fan triangle of a convex piece."""
    up = [(i + 1 / 3, j + 1 / 3) for i in range(n) for j in range(n - i)]
    down = [(i + 2 / 3, j + 2 / 3) for i in range(n) for j in range(n - i) if i + j < n - 1]
    ij = np.array(up + down) / n                                  # (n^2, 2) in (u, v) units
    a = piece[0][None]
    b, c = piece[1:-1], piece[2:]
    area = 0.5 * ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1]))
    pts = a[None] + ij[None, :, :1] * (b - a)[:, None] + ij[None, :, 1:] * (c - a)[:, None]
    wts = np.repeat(area / n ** 2, len(ij))
    return pts.reshape(-1, 2), wts


def weighted_percentiles(values: np.ndarray, weights: np.ndarray, qs: Sequence[float]) -> list[float]:
    """Percentiles (0-100) of an area-weighted sample (midpoint rule on the sorted CDF)."""
    o = np.argsort(values)
    v, w = values[o], weights[o]
    cdf = (np.cumsum(w) - 0.5 * w) / w.sum()
    return [float(np.interp(q / 100.0, cdf, v)) for q in qs]


def mass_statistics(mesh: Mesh2D, poly: np.ndarray, S: np.ndarray | None = None,
                    psi: np.ndarray | None = None, theta: np.ndarray | None = None,
                    gamma_w: float = GAMMA_W, percentiles: Sequence[float] = PERCENTILES,
                    bins: np.ndarray = S_BINS) -> dict:
    """Area and S / pore-pressure statistics of the failed polygon (fields: per mesh vertex).

    Linear means (S, theta, u_w = gamma_w psi) are exact for P1 fields; percentiles, histogram
    (area fraction per S bin), mean suction max(-u_w, 0) and mean positive pressure max(u_w, 0)
    use area-weighted sub-triangle samples of each clipped piece, fanned from its first vertex:
    exact weights when every piece is convex, which holds for the failed polygon (its vertices
    lie on mesh edges, so it crosses each triangle in one straight segment). Fields left out
    give None.
    """
    pieces = polygon_pieces(mesh, poly)
    area = 0.0
    lin = {"S": S, "theta": theta, "psi": psi}
    integ = {k: 0.0 for k in lin}
    samples: dict[str, list[np.ndarray]] = {k: [] for k in lin}
    weights: list[np.ndarray] = []
    for t, piece in pieces:
        a, c = _area_centroid(piece)
        a = abs(a)
        tri = mesh.points[mesh.triangles[t]]
        lam = _barycentric(tri, c[None])[0]
        area += a
        q, w = _subsample(piece if polygon_area(piece) > 0 else piece[::-1])
        lq = _barycentric(tri, q) if len(q) else np.zeros((0, 3))
        weights.append(np.abs(w))
        for k, v in lin.items():
            if v is None:
                continue
            vt = np.asarray(v, float)[mesh.triangles[t]]
            integ[k] += a * float(lam @ vt)
            samples[k].append(lq @ vt)
    out: dict = {"area_m2": area, "mean_S": None, "S_percentiles": None, "S_histogram": None,
                 "mean_theta": None, "mean_psi_m": None, "mean_pore_pressure_Pa": None,
                 "mean_positive_pore_pressure_Pa": None, "mean_suction_Pa": None,
                 "saturated_area_fraction": None}
    if area <= 0:
        return out
    w = np.concatenate(weights) if weights else np.zeros(0)
    if S is not None:
        s = np.concatenate(samples["S"])
        out["mean_S"] = integ["S"] / area
        out["S_percentiles"] = {f"p{q:g}": v for q, v in zip(percentiles, weighted_percentiles(s, w, percentiles))}
        hist, _ = np.histogram(np.clip(s, bins[0], bins[-1]), bins=bins, weights=w)
        out["S_histogram"] = {"bin_edges": [float(b) for b in bins],
                              "area_fraction": [float(h) for h in hist / w.sum()]}
    if theta is not None:
        out["mean_theta"] = integ["theta"] / area
    if psi is not None:
        uw = gamma_w * np.concatenate(samples["psi"])
        out["mean_psi_m"] = integ["psi"] / area
        out["mean_pore_pressure_Pa"] = gamma_w * integ["psi"] / area
        out["mean_positive_pore_pressure_Pa"] = float(np.sum(w * np.maximum(uw, 0)) / w.sum())
        out["mean_suction_Pa"] = float(np.sum(w * np.maximum(-uw, 0)) / w.sum())
        out["saturated_area_fraction"] = float(np.sum(w * (uw > 0)) / w.sum())
    return out


# ---------------------------------------------------------------------------------- outputs
def failed_triangles(mesh: Mesh2D, poly: np.ndarray) -> np.ndarray:
    """Indices of the mesh triangles whose centroid lies inside the polygon."""
    return np.flatnonzero(inside_polygon(mesh.points[mesh.triangles].mean(axis=1), poly))


def write_failed_mass_vtu(path: Path, mesh: Mesh2D, poly: np.ndarray,
                          point_fields: Mapping[str, np.ndarray | None]) -> int:
    """``failed_mass.vtu``: triangles with centroid in the polygon, compacted; returns their count."""
    import meshio

    sel = failed_triangles(mesh, poly)
    tri = mesh.triangles[sel]
    used, inv = np.unique(tri, return_inverse=True)
    pts = np.column_stack([mesh.points[used], np.zeros(len(used))])
    pdata = {k: np.asarray(v, float)[used] for k, v in point_fields.items() if v is not None}
    cdata = {"region": [mesh.regions[sel]]} if mesh.regions is not None else {}
    meshio.write(Path(path), meshio.Mesh(pts, [("triangle", inv.reshape(-1, 3))],
                                         point_data=pdata, cell_data=cdata))
    return int(len(sel))


def failure_record(fs_: FailureSurface, stats: Mapping, time: float | None = None,
                   fs: float | None = None, srf_failed: float | None = None) -> dict:
    """The failure.json dictionary."""
    rec = {"time": time, "fs": fs, "srf_failed": srf_failed,
           "slip_polyline": np.round(fs_.slip_polyline, 6).tolist(),
           "failed_polygon": np.round(fs_.failed_polygon, 6).tolist(),
           "exit_upper": np.round(fs_.slip_polyline[0], 6).tolist(),
           "exit_lower": np.round(fs_.slip_polyline[-1], 6).tolist(),
           **dict(stats),
           "polygon_area_m2": fs_.area_m2,
           "fold_back_m": fold_back(fs_.slip_polyline),
           "ridge_fraction": fs_.fraction,
           "ridge_lambda": fs_.lam,
           "ridge_mean_shear_strain": fs_.ridge_strain,
           "ridge_step_m": fs_.step,
           "criterion": CRITERION.format(f=fs_.fraction, step=fs_.step, angle=ANGLE_MAX_DEG)}
    return rec


def analyse_failure(mechanism: Path, mesh_path: Path, surface: np.ndarray, outdir: Path,
                    psi: np.ndarray | None = None, theta: np.ndarray | None = None,
                    S: np.ndarray | None = None, time: float | None = None,
                    fs: float | None = None, srf_failed: float | None = None,
                    fraction: float = LAMBDA_FRACTION, mass_vtu: Path | None = None) -> dict:
    """mechanism.vtu + mesh.msh (+ per-vertex psi, theta, S in the mesh's vertex order) ->
    ``outdir/failure.json`` and ``mass_vtu`` (default ``outdir/failed_mass.vtu``, inside outdir),
    which failure.json names relative to outdir (``failed_mass_vtu``); returns the failure.json dict."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    mesh = read_mesh(mesh_path)
    mech = read_mechanism(mechanism)
    du = to_mesh_order(mesh.points, mech.points, mech.du_magnitude)
    surf = find_failure_surface(mesh, mechanism_strain(mesh, mech), surface, fraction)
    stats = mass_statistics(mesh, surf.failed_polygon, S, psi, theta)
    rec = failure_record(surf, stats, time, fs, srf_failed)
    mass_vtu = Path(mass_vtu) if mass_vtu is not None else outdir / "failed_mass.vtu"
    rec["failed_mass_triangles"] = write_failed_mass_vtu(
        mass_vtu, mesh, surf.failed_polygon,
        {"S": S, "psi": psi, "theta": theta, "incremental_displacement_magnitude": du})
    rec["failed_mass_vtu"] = str(mass_vtu.relative_to(outdir))
    (outdir / "failure.json").write_text(json.dumps(rec, indent=1) + "\n")
    return rec
