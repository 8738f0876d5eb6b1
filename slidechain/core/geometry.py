"""Plane geometry of sections, slip surfaces and failed masses, on shapely (GEOS).

Points are (n, 2) arrays (x horizontal, y up, m); a polygon is its vertex list, closing point
optional; a polyline is open.
"""
from __future__ import annotations

import numpy as np
import shapely


def polygon_area(poly) -> float:
    """Signed area, positive when the vertices run counter-clockwise (m2)."""
    ring = shapely.linearrings(np.asarray(poly, float))
    area = float(shapely.area(shapely.polygons(ring)))
    return area if shapely.is_ccw(ring) else -area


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
