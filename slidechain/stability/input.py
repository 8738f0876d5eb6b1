"""Stability stage input: scene dict (+ optional infiltration field) -> FreeFEM ``ssr.edp`` input.

FreeFEM never reads the YAML. This module writes the plain-text file that ``freefem/ssr.edp``
reads through ``-ssr.in`` (format below, also in docs/stability.md), and optionally a per-vertex
field file for the wet case.

Input file (whitespace separated, one record per line)::

    slidechain_ssr_input 1
    field none | field PATH
    regions N
    TAG  c(Pa)  phi(deg)  psi(deg)  E(Pa)  nu(-)  gamma(N/m3)      # N lines, one per region tag
    fixity M
    LABEL  FIX_X(0/1)  FIX_Y(0/1)                                 # M lines, one per boundary label

Field file (wet case; replaces the region unit weights)::

    NV
    x  y  gamma(N/m3)  p_star(Pa)                                 # NV lines, FreeFEM vertex order

with ``p_star = chi * u_w`` the effective pore pressure entering sigma = sigma' - p_star I
(tension positive): chi = 1 where u_w >= 0 (Terzaghi); in suction chi is chosen by the scene's
``stability.suction_stress``: S_e (default; Bishop's chi = S_e, equivalently Lu & Likos' suction
stress sigma_s = -S_e s), S = theta / theta_s, or 0. Unit weight gamma = (rho_d + theta
rho_w) g. Displacement fixity follows from each boundary's ``side``: base fixed in x and y,
left/right fixed in x (rollers), surface free.
"""
from __future__ import annotations

from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from slidechain.core.physics import GAMMA_W, G, RHO_WATER


FIXITY = {"base": (1, 1), "left": (1, 0), "right": (1, 0), "surface": (0, 0)}


def region_materials(scene: Mapping, tags: Mapping) -> list[dict]:
    """One dict per region tag: c (Pa), phi, psi (deg), E (Pa), nu, gamma (N/m3, dry)."""
    rows = []
    for layer in scene["section"]["layers"]:
        mech = scene["materials"][layer["material"]]["mechanical"]
        rows.append({
            "tag": int(tags["regions"][layer["name"]]),
            "cohesion": float(mech["cohesion"]),
            "friction_angle": float(mech["friction_angle"]),
            "dilation_angle": float(mech.get("dilation_angle", 0.0)),
            "youngs_modulus": float(mech.get("youngs_modulus", 1.0e7)),
            "poisson_ratio": float(mech.get("poisson_ratio", 0.3)),
            "unit_weight": float(mech["dry_density"]) * G,
        })
    return rows


def fixity(scene: Mapping, tags: Mapping) -> list[tuple[int, int, int]]:
    """(label, fix_x, fix_y) per boundary segment, from its side."""
    return [(int(tags["boundaries"][b["name"]]), *FIXITY[b["side"]]) for b in scene["boundaries"]]


def input_text(scene: Mapping, tags: Mapping, field_path: str | None = None) -> str:
    """The text of the ``-ssr.in`` file."""
    if field_path is not None and any(c.isspace() for c in str(field_path)):
        raise ValueError(f"field path {field_path!r} must not contain white space")
    regs = region_materials(scene, tags)
    fix = fixity(scene, tags)
    lines = ["slidechain_ssr_input 1", f"field {field_path or 'none'}", f"regions {len(regs)}"]
    for r in regs:
        lines.append(f"{r['tag']} {r['cohesion']:.10g} {r['friction_angle']:.10g} "
                     f"{r['dilation_angle']:.10g} {r['youngs_modulus']:.10g} "
                     f"{r['poisson_ratio']:.10g} {r['unit_weight']:.10g}")
    lines.append(f"fixity {len(fix)}")
    lines += [f"{lab} {fx} {fy}" for lab, fx, fy in fix]
    return "\n".join(lines) + "\n"


def write_input(path: Path, scene: Mapping, tags: Mapping, field_path: str | None = None) -> Path:
    """Write the ``-ssr.in`` file; return its path."""
    path = Path(path)
    path.write_text(input_text(scene, tags, field_path))
    return path


def unit_weight(dry_density: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Total unit weight (N/m3) = (rho_d + theta rho_w) g."""
    return (np.asarray(dry_density, float) + np.asarray(theta, float) * RHO_WATER) * G


SUCTION_STRESS = ("effective_saturation", "saturation", "none")


def effective_pore_pressure(psi: np.ndarray, chi_suction: np.ndarray | float) -> np.ndarray:
    """p* = chi u_w (Pa), u_w = gamma_w psi: chi = 1 where psi >= 0, ``chi_suction`` (clipped to
    [0, 1]) where psi < 0 (S_e, S or 0 by ``stability.suction_stress``, see :func:`suction_chi`)."""
    psi = np.asarray(psi, float)
    chi_s = np.broadcast_to(np.clip(np.asarray(chi_suction, float), 0.0, 1.0), psi.shape)
    chi = np.where(psi >= 0.0, 1.0, chi_s)
    return chi * GAMMA_W * psi


def suction_chi(law: str, theta: np.ndarray, theta_r: np.ndarray, theta_s: np.ndarray) -> np.ndarray:
    """Bishop's chi in suction: S_e = (theta - theta_r) / (theta_s - theta_r), S = theta / theta_s, or 0."""
    theta = np.asarray(theta, float)
    if law == "effective_saturation":
        return np.clip((theta - theta_r) / (np.asarray(theta_s) - theta_r), 0.0, 1.0)
    if law == "saturation":
        return np.clip(theta / np.asarray(theta_s, float), 0.0, 1.0)
    if law == "none":
        return np.zeros_like(theta)
    raise ValueError(f"stability.suction_stress = {law!r}: must be one of {', '.join(SUCTION_STRESS)}")


def write_field(path: Path, xy: np.ndarray, gamma: np.ndarray, p_star: np.ndarray) -> Path:
    """Write the per-vertex field file (x, y, gamma, p*) in the mesh's vertex order."""
    xy = np.asarray(xy, float)
    data = np.column_stack([xy[:, 0], xy[:, 1], np.asarray(gamma, float), np.asarray(p_star, float)])
    path = Path(path)
    with path.open("w") as f:
        f.write(f"{len(data)}\n")
        np.savetxt(f, data, fmt="%.12g")
    return path


def vertex_regions(points: np.ndarray, triangles: np.ndarray, regions: Sequence[int]) -> np.ndarray:
    """Region tag per vertex; at a layer interface the upper layer (smaller tag) wins."""
    reg = np.full(len(points), np.iinfo(np.int64).max, dtype=np.int64)
    for tri, r in zip(np.asarray(triangles), np.asarray(regions, dtype=np.int64)):
        reg[tri] = np.minimum(reg[tri], r)
    return reg


def material_per_vertex(scene: Mapping, tags: Mapping, vreg: np.ndarray) -> list[dict]:
    """The scene material (dict with 'mechanical', 'hydraulic') of each vertex's region."""
    by_tag = {int(tags["regions"][l["name"]]): scene["materials"][l["material"]]
              for l in scene["section"]["layers"]}
    return [by_tag[int(r)] for r in vreg]


def wet_field(scene: Mapping, tags: Mapping, mesh_path: Path, out_path: Path,
              psi: np.ndarray, theta: np.ndarray) -> Path:
    """Field file for ``ssr.edp`` from per-vertex infiltration results (FreeFEM vertex order).

    gamma = (rho_d + theta rho_w) g; p* = chi gamma_w psi with chi = 1 where psi >= 0 and, where
    psi < 0, chi by the scene's ``stability.suction_stress`` (default S_e = (theta - theta_r) /
    (theta_s - theta_r) of the vertex's material; or S = theta / theta_s; or 0).
    """
    import meshio

    m = meshio.read(mesh_path, file_format="gmsh")
    tri = m.get_cells_type("triangle")
    reg = m.get_cell_data("gmsh:physical", "triangle")
    mats = material_per_vertex(scene, tags, vertex_regions(m.points, tri, reg))
    rho_d = np.array([mt["mechanical"]["dry_density"] for mt in mats], float)
    th_r = np.array([mt["hydraulic"]["theta_r"] for mt in mats], float)
    th_s = np.array([mt["hydraulic"]["theta_s"] for mt in mats], float)
    theta = np.asarray(theta, float)
    law = scene.get("stability", {}).get("suction_stress", "effective_saturation")
    chi = suction_chi(law, theta, th_r, th_s)
    return write_field(out_path, m.points, unit_weight(rho_d, theta), effective_pore_pressure(psi, chi))


def numerics_flags(numerics: Mapping | None) -> list[str]:
    """FreeFEM flags from the scene's ``stability`` block (schema keys -> -ssr.* flags)."""
    n = dict(numerics or {})
    mapping = {"srf_initial": "-ssr.srf0", "srf_step": "-ssr.step", "srf_tolerance": "-ssr.srftol",
               "max_iterations": "-ssr.maxit", "tolerance": "-ssr.tol",
               "residual_tolerance": "-ssr.rtol", "srf_min": "-ssr.srfmin", "srf_max": "-ssr.srfmax",
               "predict_window": "-ssr.predict", "diverge_window": "-ssr.diverge", "method": "-ssr.method"}
    flags: list[str] = []
    for key, flag in mapping.items():
        if key in n:
            flags += [flag, repr(n[key]) if isinstance(n[key], float) else str(n[key])]
    if "flow_rule" in n:
        flags += ["-ssr.assoc", "1" if n["flow_rule"] == "associated" else "0"]
    if "min_cohesion" in n:
        flags += ["-ssr.cmin", repr(float(n["min_cohesion"]))]
    if "newton_line_search" in n:
        flags += ["-ssr.lsenergy", "1" if n["newton_line_search"] == "energy" else "0"]
    if n.get("newton_loading") == "single":   # the divergence factor and the safety cap belong to single loading only
        flags += ["-ssr.single", "1", "-ssr.ndivu", repr(float(n.get("newton_divergence_factor", 1000.0))),
                  "-ssr.nmaxit1", str(int(n.get("newton_single_max_iterations", 200)))]
    return flags
