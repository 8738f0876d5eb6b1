"""Constants and laws that more than one stage uses, defined once (the C++ and FreeFEM codes have
their own copies; the tests check them against these).

- ``G``, ``RHO_WATER``, ``GAMMA_W``: gravity for unit weights and body forces, water density and
  unit weight (docs/stability.md).
- The retention law of a material (van Genuchten-Mualem with pore connectivity l, or Gardner):
  ``retention`` gives theta(psi) and K(psi), ``psi_from_theta`` its inverse.
- Eq. 16 of the seed paper: the bulk density of the wet flowing mass.
"""
from __future__ import annotations

import math
from typing import Any, Mapping

import numpy as np
from numpy.typing import ArrayLike

G = 9.81                    # m/s2
RHO_WATER = 1000.0          # kg/m3
GAMMA_W = RHO_WATER * G     # N/m3


def retention(h: Mapping[str, Any], psi: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """theta(psi) and K(psi) of a van Genuchten-Mualem or Gardner material (psi > 0 counts as 0)."""
    psi = np.minimum(np.asarray(psi, dtype=float), 0.0)
    if h["model"] == "gardner":
        se = np.exp(h["alpha"] * psi)
        return h["theta_r"] + (h["theta_s"] - h["theta_r"]) * se, h["K_s"] * se
    n = h["n"]
    m = 1.0 - 1.0 / n
    x = (h["alpha"] * np.abs(psi)) ** n
    se = (1.0 + x) ** (-m)
    # 1 - Se^(1/m) = x / (1 + x) exactly
    k = h["K_s"] * se ** h["l"] * (1.0 - (x / (1.0 + x)) ** m) ** 2
    return h["theta_r"] + (h["theta_s"] - h["theta_r"]) * se, k


def psi_from_theta(mat: Mapping[str, Any], theta: float) -> float:
    """Pressure head (m) at which the material holds water content ``theta`` (inverse law)."""
    ths, thr, alpha = float(mat["theta_s"]), float(mat["theta_r"]), float(mat["alpha"])
    if not thr < theta <= ths:
        raise ValueError(
            f"initial theta {theta} is outside (theta_r, theta_s] = ({thr}, {ths}]: "
            "at theta_r the suction is infinite; give theta slightly above theta_r or a pressure head")
    s = (theta - thr) / (ths - thr)
    if s >= 1.0:
        return 0.0
    if mat["model"] == "gardner":
        return math.log(s) / alpha
    n = float(mat["n"])
    m = 1.0 - 1.0 / n
    return -((s ** (-1.0 / m) - 1.0) ** (1.0 / n)) / alpha


def bulk_density(S: ArrayLike, porosity: float, rho_p: float, rho_water: float = RHO_WATER) -> np.ndarray:
    """Eq. 16: rho_b = (1 - kappa) rho_p + kappa S rho_w (kg/m3)."""
    return (1.0 - porosity) * rho_p + porosity * np.asarray(S, dtype=float) * rho_water
