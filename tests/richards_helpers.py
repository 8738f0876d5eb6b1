"""Test meshes for the infiltration stage: stacked rectangular layers made with the gmsh API.

Tag convention (as the mesh stage): physical surface 101 + i for layer i (from the bottom),
physical curves 1..N, one per named boundary segment, in the order of ``boundary_names``.
"""
from __future__ import annotations

from pathlib import Path


def layered_rectangle(path: Path, width: float, interfaces: list[float], h: float | list[float],
                      structured: bool = True, nx: int | None = None) -> dict:
    """Mesh the rectangle [0, width] x [interfaces[0], interfaces[-1]] cut at the interfaces.

    Layer i lies between interfaces[i] and interfaces[i+1]. Boundaries: "bottom", "top",
    "left_<i>", "right_<i>". ``h`` is the element size (one per layer or one for all).
    Returns tags {"boundaries": {name: tag}, "regions": {"layer_<i>": tag}}.
    """
    import gmsh

    nl = len(interfaces) - 1
    hs = h if isinstance(h, list) else [h] * nl
    gmsh.initialize(["-noenv"])
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("rect")
        occ = gmsh.model.geo
        pl = [occ.addPoint(0.0, yv, 0.0) for yv in interfaces]
        pr = [occ.addPoint(width, yv, 0.0) for yv in interfaces]
        horiz = [occ.addLine(pl[k], pr[k]) for k in range(nl + 1)]
        left = [occ.addLine(pl[i + 1], pl[i]) for i in range(nl)]
        right = [occ.addLine(pr[i], pr[i + 1]) for i in range(nl)]
        surfs = []
        for i in range(nl):
            loop = occ.addCurveLoop([horiz[i], right[i], -horiz[i + 1], left[i]])
            surfs.append(occ.addPlaneSurface([loop]))
        occ.synchronize()
        ncols = nx if nx is not None else max(1, round(width / min(hs)))
        if structured:
            for k, c in enumerate(horiz):
                gmsh.model.mesh.setTransfiniteCurve(c, ncols + 1)
            for i in range(nl):
                nrows = max(1, round((interfaces[i + 1] - interfaces[i]) / hs[i]))
                gmsh.model.mesh.setTransfiniteCurve(left[i], nrows + 1)
                gmsh.model.mesh.setTransfiniteCurve(right[i], nrows + 1)
                gmsh.model.mesh.setTransfiniteSurface(surfs[i])
        else:
            for i in range(nl):
                for p in (pl[i], pr[i], pl[i + 1], pr[i + 1]):
                    gmsh.model.mesh.setSize([(0, p)], hs[i])
        names = ["bottom", "top"] + [f"left_{i}" for i in range(nl)] + [f"right_{i}" for i in range(nl)]
        curves = [[horiz[0]], [horiz[-1]]] + [[c] for c in left] + [[c] for c in right]
        btags = {}
        for k, (name, cs) in enumerate(zip(names, curves)):
            gmsh.model.addPhysicalGroup(1, cs, k + 1)
            gmsh.model.setPhysicalName(1, k + 1, name)
            btags[name] = k + 1
        rtags = {}
        for i, s in enumerate(surfs):
            gmsh.model.addPhysicalGroup(2, [s], 101 + i)
            gmsh.model.setPhysicalName(2, 101 + i, f"layer_{i}")
            rtags[f"layer_{i}"] = 101 + i
        gmsh.model.mesh.generate(2)
        gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
        gmsh.option.setNumber("Mesh.Binary", 0)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()
    return {"boundaries": btags, "regions": rtags}


# ---------------------------------------------------------------------------------------------
# Tracy (2006) 2D transient solutions for the Gardner model, derived here (not copied):
# K = K_s k, theta = theta_r + (theta_s - theta_r) k, k = exp(alpha psi). Richards' equation
# becomes linear in k:  c dk/dt = lap k + alpha dk/dz,  c = alpha (theta_s - theta_r) / K_s.
# Domain 0 < x < a, 0 < z < L (z up); k = k_r = exp(alpha h_r) at t = 0 and on the bottom.
# A horizontal mode cos or sin(kappa x) times F(z, t; beta), beta^2 = alpha^2/4 + kappa^2, with
# F(0) = 0, F(L) = 1, F(z, 0) = 0:
#   F = F_s + exp(-alpha z/2) sum_j c_j sin(lambda_j z) exp(-(lambda_j^2 + beta^2) t / c)
#   F_s = exp(alpha (L - z)/2) sinh(beta z) / sinh(beta L),   lambda_j = j pi / L,
#   c_j = (2/L) exp(alpha L/2) (-1)^j lambda_j / (lambda_j^2 + beta^2)
# (the sine series of -exp(alpha z/2) F_s). With A = 1 - k_r:
#  "specified_head": sides k = k_r, top k = k_r + A sin(pi x/a);   u = A sin(pi x/a) F(beta_1)
#  "no_flux_sides":  sides no flow, top k = k_r + A (1 - cos(2 pi x/a))/2;
#                    u = (A/2) [F(beta_0) - cos(2 pi x/a) F(beta_2)],  beta_0 = alpha/2.
# The specified-head variant puts a log boundary layer in psi = ln(k)/alpha along the side walls
# (k -> k_r linearly, psi -> -inf like ln x on the scale k_r a / A ~ 1 cm), which no mesh used in
# a test resolves; the no-flux variant keeps that singularity to the two top corners.
TRACY = {"alpha": 0.328, "h_r": -15.24, "a": 15.24, "L": 15.24,
         "theta_r": 0.15, "theta_s": 0.45, "K_s": 1.0e-5}


def _tracy_F(z, t, beta, p, nterms):
    import numpy as np

    al, L = p["alpha"], p["L"]
    c = al * (p["theta_s"] - p["theta_r"]) / p["K_s"]
    # sinh(b z)/sinh(b L) = exp(b (z - L)) (1 - e^{-2bz}) / (1 - e^{-2bL}), no overflow
    fs = np.exp(al * (L - z) / 2.0 + beta * (z - L)) * (1 - np.exp(-2 * beta * z)) / (1 - np.exp(-2 * beta * L))
    j = np.arange(1, nterms + 1)
    lam = j * np.pi / L
    cj = (2.0 / L) * np.exp(al * L / 2.0) * (-1.0) ** j * lam / (lam ** 2 + beta ** 2)
    decay = np.exp(-(lam ** 2 + beta ** 2) * t / c)
    return fs + np.exp(-al * z / 2.0) * (np.sin(np.multiply.outer(z, lam)) @ (cj * decay))


def tracy_psi(x, z, t, p: dict = TRACY, variant: str = "no_flux_sides", nterms: int = 4000):
    """Exact pressure head (m) of a Tracy (2006) 2D problem at (x, z) and time t (s)."""
    import numpy as np

    x = np.asarray(x, float)
    z = np.asarray(z, float)
    al, a = p["alpha"], p["a"]
    kr = np.exp(al * p["h_r"])
    A = 1.0 - kr
    if variant == "specified_head":
        beta = np.sqrt(al * al / 4.0 + (np.pi / a) ** 2)
        u = A * np.sin(np.pi * x / a) * _tracy_F(z, t, beta, p, nterms)
    elif variant == "no_flux_sides":
        b0 = al / 2.0
        b2 = np.sqrt(al * al / 4.0 + (2 * np.pi / a) ** 2)
        u = 0.5 * A * (_tracy_F(z, t, b0, p, nterms) - np.cos(2 * np.pi * x / a) * _tracy_F(z, t, b2, p, nterms))
    else:
        raise ValueError(variant)
    return np.log(np.maximum(kr + u, 1e-300)) / al


def tracy_top_profile(p: dict = TRACY, variant: str = "no_flux_sides", npts: int = 2001) -> list[list[float]]:
    """The top boundary head psi(x) of the variant as an (x, psi) table."""
    import numpy as np

    xs = np.linspace(0.0, p["a"], npts)
    kr = np.exp(p["alpha"] * p["h_r"])
    if variant == "specified_head":
        shape = np.sin(np.pi * xs / p["a"])
    else:
        shape = 0.5 * (1 - np.cos(2 * np.pi * xs / p["a"]))
    k = kr + (1 - kr) * shape
    return [[float(xv), float(np.log(max(kv, kr)) / p["alpha"])] for xv, kv in zip(xs, k)]


def p1_l2_error(points, triangles, psi_h, exact) -> tuple[float, float]:
    """(||psi_h - psi||, ||psi||) in L2 with the edge-midpoint rule (exact for quadratics)."""
    import numpy as np

    P = np.asarray(points)[:, :2]
    T = np.asarray(triangles)
    v = P[T]
    area = 0.5 * np.abs((v[:, 1, 0] - v[:, 0, 0]) * (v[:, 2, 1] - v[:, 0, 1])
                        - (v[:, 2, 0] - v[:, 0, 0]) * (v[:, 1, 1] - v[:, 0, 1]))
    err2 = 0.0
    ref2 = 0.0
    for a_, b_ in ((0, 1), (1, 2), (2, 0)):
        mid = 0.5 * (v[:, a_] + v[:, b_])
        ph = 0.5 * (psi_h[T[:, a_]] + psi_h[T[:, b_]])
        pe = exact(mid[:, 0], mid[:, 1])
        err2 += np.sum(area / 3.0 * (ph - pe) ** 2)
        ref2 += np.sum(area / 3.0 * pe ** 2)
    return float(np.sqrt(err2)), float(np.sqrt(ref2))


def polygon_mesh(path: Path, points: list[tuple[float, float]], names: list[str], h: float) -> dict:
    """One region (tag 101) bounded by the closed polygon ``points``; edge k (points[k] ->
    points[k+1]) is the physical curve k + 1 named names[k]."""
    import gmsh

    gmsh.initialize(["-noenv"])
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("poly")
        geo = gmsh.model.geo
        pts = [geo.addPoint(x, y, 0.0, h) for x, y in points]
        lines = [geo.addLine(pts[k], pts[(k + 1) % len(pts)]) for k in range(len(pts))]
        surf = geo.addPlaneSurface([geo.addCurveLoop(lines)])
        geo.synchronize()
        btags = {}
        for k, (name, ln) in enumerate(zip(names, lines)):
            gmsh.model.addPhysicalGroup(1, [ln], k + 1)
            btags[name] = k + 1
        gmsh.model.addPhysicalGroup(2, [surf], 101)
        gmsh.model.mesh.generate(2)
        gmsh.option.setNumber("Mesh.MshFileVersion", 2.2)
        gmsh.option.setNumber("Mesh.Binary", 0)
        gmsh.write(str(path))
    finally:
        gmsh.finalize()
    return {"boundaries": btags, "regions": {"soil": 101}}
