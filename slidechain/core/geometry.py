"""Plane geometry of sections, slip surfaces and failed masses (point location and distances on
shapely, GEOS).

Points are (n, 2) arrays (x horizontal, y up, m); a polygon is its vertex list, closing point
optional; a polyline is open.
"""
from __future__ import annotations

import numpy as np
import shapely


def polygon_area(poly) -> float:
    """Signed area, positive when the vertices run counter-clockwise (m2): the shoelace sum,
    vectorised. Not shapely's area: the SPH masses scale with this number, and the SPH runout
    of the default scene moves by metres when it changes in the 15th digit (a chaotic flow:
    sph/README.md, "Sensitivity to the last digit"), so its arithmetic is kept as it was."""
    p = np.asarray(poly, float)
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def inside_polygon(pts, poly) -> np.ndarray:
    """True for the points strictly inside the polygon."""
    pts = np.asarray(pts, float)
    return shapely.contains_xy(shapely.polygons(np.asarray(poly, float)), pts[:, 0], pts[:, 1])


def distance_to_polyline(pts, line) -> np.ndarray:
    """Euclidean distance of each point to an open polyline (m)."""
    pts = np.asarray(pts, float)
    return shapely.distance(shapely.points(pts), shapely.linestrings(np.asarray(line, float)))


def fold_back(line) -> float:
    """How far a polyline walked with increasing x turns back: the largest drop of x below the
    largest x reached before it (m); 0 for a graph y(x)."""
    line = np.asarray(line, float)
    x = line[:, 0] if line[0, 0] <= line[-1, 0] else line[::-1, 0]
    return float(np.max(np.maximum.accumulate(x) - x))
