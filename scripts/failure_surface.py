"""Failure surface and failed mass from the strength-reduction mechanism.

Inputs
- ``mechanism.vtu`` of ``freefem/ssr.edp`` (smallest non-converged SRF): point data
  ``incremental_displacement_magnitude`` |du| (the displacement accumulated over the failed
  trial, i.e. the collapse mechanism), per mesh vertex; cell data ``incremental_shear_strain``
  (used only as a cross-check of where the band lies).
- ``mesh/mesh.msh`` of the mesh stage (exact vertex coordinates, triangles, region tags); the
  infiltration fields are given in its vertex order.
- The ground-surface polyline of the scene (``section.surface``, x increasing).
- Optional per-vertex infiltration fields on that mesh: ``psi`` (pressure head, m), ``theta``
  (volumetric water content), ``S`` (saturation); plus the analysed time and F_S.

Criterion (``THRESHOLD_FRACTION``)
    The moving mass is the region where the piecewise-linear |du| is at least
    ``THRESHOLD_FRACTION`` = 0.5 of its maximum, taking the component that reaches the ground
    surface and carries the largest integral of |du| (the main mechanism). The slip surface is
    the part of that region's boundary that is not ground surface: the |du| = 0.5 max|du|
    iso-line (exact, linear interpolation on each triangle edge), plus any stretch of the base or
    side walls the mass slides along. Why 0.5: across a shear band |du| drops from its value in
    the sliding block to ~0 below; the band's mid-line is where it has fallen by half, and in a
    rotational mechanism |du| is largest at the slip surface (distance R from the centre), so a
    fixed half of the maximum follows the band along its whole length.
    The failed mass is the closed polygon: slip polyline from the upper exit point to the lower
    exit point, then the ground surface back to the upper exit (a sub-threshold island inside it
    still belongs to the mass).

Outputs
- ``failure.json``: time, F_S, the failed SRF, ``slip_polyline`` [[x, y], ...] (m, x
  horizontal, y up, upper exit first), ``failed_polygon`` (closed: last point = first),
  ``area_m2``, area-weighted ``mean_S``, ``S_percentiles``, ``S_histogram``,
  ``mean_pore_pressure_Pa`` (u_w = gamma_w psi, positive where psi > 0), ``mean_suction_Pa``,
  and the ``criterion`` text.
- ``failed_mass.vtu``: the mesh triangles whose centroid lies inside the failed polygon, with
  point data S, psi, theta (when given) and |du|, cell data ``region``.

Integrals over the polygon are exact for piecewise-linear fields: each mesh triangle is clipped
by the polygon (Sutherland-Hodgman against the convex triangle), and a linear field integrates
to area x value at the piece's centroid. Percentiles, the histogram and the nonlinear means
(suction, positive pressure) use 64 sub-triangles per clipped piece (area-weighted samples).

Entry: ``python -m scripts.failure_surface SCENE.yaml MESH.msh MECHANISM.vtu OUTDIR
[--fields FIELDS.csv] [--time T] [--summary summary.json]``.
"""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

THRESHOLD_FRACTION = 0.5
GAMMA_W = 1000.0 * 9.81         # N/m3 (as scripts/stability_input.py)
PERCENTILES = (5, 10, 25, 50, 75, 90, 95)
S_BINS = np.linspace(0.0, 1.0, 11)
CRITERION = ("moving mass: |incremental displacement| of the first non-converged SRF trial >= "
             "{f:g} x its maximum (P1 iso-line), component reaching the ground surface with the "
             "largest integral of |du|; slip surface = its boundary except the ground surface; "
             "failed polygon = slip polyline + ground surface between its exit points")

Node = tuple  # ("v", i) mesh vertex or ("e", i, j) crossing on edge i < j


@dataclass
class Mesh2D:
    """Triangle mesh: points (n, 2) in m, triangles (m, 3), optional region tag per triangle."""
    points: np.ndarray
    triangles: np.ndarray
    regions: np.ndarray | None = None


@dataclass
class FailureSurface:
    """The slip polyline (upper exit first), the closed failed polygon, and the threshold used."""
    slip_polyline: np.ndarray
    failed_polygon: np.ndarray
    threshold: float
    threshold_fraction: float
    area_m2: float
    candidates: int = 1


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


def read_mechanism(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(points (n, 2), |du| (n,)) from ssr.edp's mechanism.vtu (point data)."""
    import meshio

    m = meshio.read(Path(path))
    if "incremental_displacement_magnitude" in m.point_data:
        du = np.asarray(m.point_data["incremental_displacement_magnitude"], float).reshape(len(m.points), -1)[:, 0]
    else:
        du = np.linalg.norm(np.asarray(m.point_data["incremental_displacement"], float)[:, :2], axis=1)
    return np.asarray(m.points[:, :2], float), du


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
def polygon_area(poly: np.ndarray) -> float:
    """Signed shoelace area (positive counter-clockwise); closing point optional."""
    p = np.asarray(poly, float)
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def points_in_polygon(pts: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd ray casting (vectorised over points); boundary points either way."""
    pts, p = np.asarray(pts, float), np.asarray(poly, float)
    if np.allclose(p[0], p[-1]):
        p = p[:-1]
    x, y = pts[:, 0][:, None], pts[:, 1][:, None]
    x0, y0 = p[:, 0][None, :], p[:, 1][None, :]
    x1, y1 = np.roll(p[:, 0], -1)[None, :], np.roll(p[:, 1], -1)[None, :]
    cross = (y0 > y) != (y1 > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        xi = x0 + (y - y0) * (x1 - x0) / (y1 - y0)
    return np.sum(cross & (x < xi), axis=1) % 2 == 1


def distance_to_polyline(pts: np.ndarray, line: np.ndarray) -> np.ndarray:
    """Distance of each point to an open polyline."""
    pts, line = np.asarray(pts, float), np.asarray(line, float)
    a, b = line[:-1][None], line[1:][None]
    ab = b - a
    t = np.clip(np.sum((pts[:, None] - a) * ab, axis=2) / np.maximum(np.sum(ab * ab, axis=2), 1e-300), 0, 1)
    d = pts[:, None] - (a + t[..., None] * ab)
    return np.sqrt(np.min(np.sum(d * d, axis=2), axis=1))


def resample_polyline(line: np.ndarray, n: int = 200) -> np.ndarray:
    """n points equally spaced by arc length along a polyline (for distances and plots)."""
    line = np.asarray(line, float)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])
    t = np.linspace(0.0, s[-1], n)
    return np.column_stack([np.interp(t, s, line[:, 0]), np.interp(t, s, line[:, 1])])


def boundary_edges(triangles: np.ndarray) -> set[tuple[int, int]]:
    """Edges (i < j) that belong to one triangle only."""
    e = np.sort(np.vstack([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]]), axis=1)
    uniq, count = np.unique(e, axis=0, return_counts=True)
    return {(int(a), int(b)) for a, b in uniq[count == 1]}


def ground_edges(points: np.ndarray, triangles: np.ndarray, surface: np.ndarray,
                 rtol: float = 1e-6) -> set[tuple[int, int]]:
    """Boundary edges lying on the ground-surface polyline (ends and midpoint within tolerance)."""
    edges = sorted(boundary_edges(triangles))
    tol = rtol * float(np.ptp(points, axis=0).max()) + 1e-9
    e = np.array(edges)
    mid = 0.5 * (points[e[:, 0]] + points[e[:, 1]])
    on = ((distance_to_polyline(points[e[:, 0]], surface) <= tol)
          & (distance_to_polyline(points[e[:, 1]], surface) <= tol)
          & (distance_to_polyline(mid, surface) <= tol))
    return {edges[k] for k in np.flatnonzero(on)}


def ground_between(surface: np.ndarray, xa: float, xb: float) -> np.ndarray:
    """Ground-surface vertices strictly between x = xa and x = xb, in the order xa -> xb."""
    s = np.asarray(surface, float)
    lo, hi = min(xa, xb), max(xa, xb)
    inner = s[(s[:, 0] > lo) & (s[:, 0] < hi)]
    return inner if xa <= xb else inner[::-1]


# ------------------------------------------------------------------------ moving-mass boundary
def _edge_key(i: int, j: int) -> Node:
    return ("e", min(i, j), max(i, j))


def region_boundary(points: np.ndarray, triangles: np.ndarray, f: np.ndarray, level: float,
                    ground: set[tuple[int, int]]) -> tuple[dict[Node, list[Node]], dict[Node, np.ndarray]]:
    """Boundary of {f >= level} (f linear per triangle) minus its ground-surface stretches.

    Returns the adjacency of the boundary graph (nodes are mesh vertices or iso-line crossings
    on mesh edges, so chaining is exact, with no coordinate tolerance) and node coordinates.
    """
    inside = np.asarray(f) >= level
    bnd = boundary_edges(triangles)
    adj: dict[Node, list[Node]] = {}
    xy: dict[Node, np.ndarray] = {}

    def coord(n: Node) -> np.ndarray:
        if n not in xy:
            if n[0] == "v":
                xy[n] = points[n[1]]
            else:
                i, j = n[1], n[2]
                t = (level - f[i]) / (f[j] - f[i])
                xy[n] = points[i] + t * (points[j] - points[i])
        return xy[n]

    def link(a: Node, b: Node) -> None:
        coord(a), coord(b)
        adj.setdefault(a, []).append(b)
        adj.setdefault(b, []).append(a)

    for tri in triangles:
        ins = inside[tri]
        if not ins.any():
            continue
        cuts = []
        for k in range(3):
            i, j = int(tri[k]), int(tri[(k + 1) % 3])
            if ins[k] != ins[(k + 1) % 3]:
                cuts.append(_edge_key(i, j))
            e = (min(i, j), max(i, j))
            if e in bnd and e not in ground and (ins[k] or ins[(k + 1) % 3]):
                a = ("v", i) if ins[k] else _edge_key(i, j)
                b = ("v", j) if ins[(k + 1) % 3] else _edge_key(i, j)
                link(a, b)
        if len(cuts) == 2:
            link(cuts[0], cuts[1])
    return adj, xy


def chains(adj: Mapping[Node, list[Node]]) -> list[list[Node]]:
    """Open chains of the boundary graph (from one degree-1 node to another); loops are dropped."""
    seen: set[Node] = set()
    out = []
    for start in adj:
        if len(adj[start]) != 1 or start in seen:
            continue
        path, prev, cur = [start], None, start
        seen.add(start)
        while True:
            nxt = [n for n in adj[cur] if n != prev and n not in seen]
            if not nxt:
                break
            prev, cur = cur, nxt[0]
            path.append(cur)
            seen.add(cur)
        out.append(path)
    return out


def close_polygon(slip: np.ndarray, surface: np.ndarray) -> np.ndarray:
    """Slip polyline (upper exit -> lower exit) + ground back to the upper exit, closed."""
    back = ground_between(surface, slip[-1, 0], slip[0, 0])
    return np.vstack([slip, back, slip[:1]])


def mean_in_triangles(points: np.ndarray, triangles: np.ndarray, poly: np.ndarray,
                      f: np.ndarray) -> float:
    """Integral of the vertex field f (triangle means) over triangles whose centroid is in poly."""
    cen = points[triangles].mean(axis=1)
    sel = points_in_polygon(cen, poly)
    p = points[triangles[sel]]
    area = 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                        - (p[:, 2, 0] - p[:, 0, 0]) * (p[:, 1, 1] - p[:, 0, 1]))
    return float(np.sum(area * f[triangles[sel]].mean(axis=1)))


def find_failure_surface(mesh: Mesh2D, du: np.ndarray, surface: np.ndarray,
                         fraction: float = THRESHOLD_FRACTION) -> FailureSurface:
    """Slip polyline and failed polygon from the vertex field |du| (see the module docstring).

    ``du``: |incremental displacement| per mesh vertex; ``surface``: ground polyline (x up).
    Raises ValueError when no thresholded region reaches the ground surface at two points.
    """
    du = np.asarray(du, float)
    surface = np.asarray(surface, float)
    level = fraction * float(du.max())
    if not level > 0:
        raise ValueError("no mechanism: |du| is zero everywhere")
    ground = ground_edges(mesh.points, mesh.triangles, surface)
    adj, xy = region_boundary(mesh.points, mesh.triangles, du, level, ground)
    best = None
    cands = chains(adj)
    for ch in cands:
        line = np.array([xy[n] for n in ch])
        if line[0, 1] < line[-1, 1]:
            line = line[::-1]
        poly = close_polygon(line, surface)
        score = mean_in_triangles(mesh.points, mesh.triangles, poly, du)
        if best is None or score > best[0]:
            best = (score, line, poly)
    if best is None:
        raise ValueError("no mechanism: the region |du| >= threshold does not reach the ground surface")
    _, line, poly = best
    return FailureSurface(line, poly, level, fraction, abs(polygon_area(poly)), len(cands))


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
    inv = points_in_polygon(flat, p).reshape(-1, 3)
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
    return np.flatnonzero(points_in_polygon(mesh.points[mesh.triangles].mean(axis=1), poly))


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
           "threshold_fraction": fs_.threshold_fraction,
           "threshold_m": fs_.threshold,
           "criterion": CRITERION.format(f=fs_.threshold_fraction)}
    return rec


def analyse_failure(mechanism: Path, mesh_path: Path, surface: np.ndarray, outdir: Path,
                    psi: np.ndarray | None = None, theta: np.ndarray | None = None,
                    S: np.ndarray | None = None, time: float | None = None,
                    fs: float | None = None, srf_failed: float | None = None,
                    fraction: float = THRESHOLD_FRACTION) -> dict:
    """mechanism.vtu + mesh.msh (+ per-vertex psi, theta, S in the mesh's vertex order) ->
    ``outdir/failure.json`` and ``outdir/failed_mass.vtu``; returns the failure.json dict."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    mesh = read_mesh(mesh_path)
    mpts, du = read_mechanism(mechanism)
    du = to_mesh_order(mesh.points, mpts, du)
    surf = find_failure_surface(mesh, du, surface, fraction)
    stats = mass_statistics(mesh, surf.failed_polygon, S, psi, theta)
    rec = failure_record(surf, stats, time, fs, srf_failed)
    rec["failed_mass_triangles"] = write_failed_mass_vtu(
        outdir / "failed_mass.vtu", mesh, surf.failed_polygon,
        {"S": S, "psi": psi, "theta": theta, "incremental_displacement_magnitude": du})
    (outdir / "failure.json").write_text(json.dumps(rec, indent=1) + "\n")
    return rec


def main(argv: list[str] | None = None) -> int:
    """CLI (see the module docstring); FIELDS.csv: columns psi, theta, S (header), mesh order."""
    ap = argparse.ArgumentParser(prog="python -m scripts.failure_surface")
    ap.add_argument("scene"), ap.add_argument("mesh"), ap.add_argument("mechanism"), ap.add_argument("outdir")
    ap.add_argument("--fields"), ap.add_argument("--time", type=float)
    ap.add_argument("--summary", help="ssr summary.json (F_S and the failed SRF)")
    a = ap.parse_args(argv)
    from scripts import scene as sc

    try:
        scene = sc.load_scene(a.scene)
    except sc.SceneError as exc:
        print(exc, file=sys.stderr)
        return 1
    flds: dict[str, np.ndarray | None] = {"psi": None, "theta": None, "S": None}
    if a.fields:
        data = np.genfromtxt(a.fields, delimiter=",", names=True)
        for k in flds:
            if k in data.dtype.names:
                flds[k] = np.asarray(data[k], float)
    fs = srf = None
    if a.summary:
        summ = json.loads(Path(a.summary).read_text())
        fs, srf = summ.get("factor_of_safety"), summ.get("srf_first_failed")
    try:
        rec = analyse_failure(Path(a.mechanism), Path(a.mesh), np.asarray(scene["section"]["surface"], float),
                              Path(a.outdir), time=a.time, fs=fs, srf_failed=srf, **flds)
    except ValueError as exc:
        print(f"failure_surface: {exc}", file=sys.stderr)
        return 1
    up, lo = rec["exit_upper"], rec["exit_lower"]
    print(f"failure surface: exits ({up[0]:.2f}, {up[1]:.2f}) -> ({lo[0]:.2f}, {lo[1]:.2f}) m, "
          f"area {rec['area_m2']:.2f} m2, mean S {rec['mean_S']}; {rec['criterion']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
