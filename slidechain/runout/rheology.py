"""Reference implementation of the slidechain rheology laws (Python, pure functions).

Every law returns the apparent dynamic viscosity ``mu = tau / gamma_dot`` in Pa.s. The C++
SPH solver (``sph/include/slidechain_sph/rheology_laws.hpp``) implements the same definitions; ``tests/test_sph.py``
compares the two at a table of (S, gamma_dot, pressure) points.

Laws
----
- ``newtonian``: ``mu`` constant.
- ``bingham_biviscous`` (seed paper eq. 17): ``tau = M mu_B gd`` below
  ``gd_y = tau_y / (M mu_B)``, else ``tau_y + mu_B (gd - gd_y)``.
- ``saturation_power_law`` (seed paper Table 1): ``mu = A(S) I^-B(S)`` with the inertial
  number ``I = gd d_p / sqrt(sigma / rho_p)``.
- ``mu_i`` (Jop, Forterre & Pouliquen 2006): ``tau = mu(I) sigma``,
  ``mu(I) = mu_s + (mu_2 - mu_s) / (1 + I0 / I)``.

Regularisation (stated choices, identical in C++):
- the shear rate is floored: ``gd = max(gamma_dot, gamma_dot_min)`` (default 1e-6 1/s);
- the normal stress is the SPH pressure floored: ``sigma = max(p, p_min)`` (default 10 Pa);
- the viscosity is capped: ``mu = min(mu, mu_max)`` (default 1e3 Pa.s).

Table 1 interpolation in S: piecewise linear in S of ``log10 A`` and of ``B`` between the
nodes S = 0.10, 0.20, 0.30, 0.342; constant below 0.10 and at and above 0.342.

Bulk density (eq. 16): slidechain/core/physics.py (bulk_density).

Inputs: numbers or numpy arrays. Outputs: numpy arrays (or floats). Nothing runs at import.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

TABLE1_S = np.array([0.10, 0.20, 0.30, 0.342])
TABLE1_A = np.array([9e-4, 4.2e-4, 1.3e-4, 0.17])
TABLE1_B = np.array([2.39, 2.58, 2.84, 0.85])

DEFAULTS: dict[str, float] = {
    "mu": 1e-3,
    "mu_B": 1.0,
    "tau_y": 0.0,
    "M": 1e4,
    "d_p": 2.5e-3,
    "rho_p": 2650.0,
    "mu_s": 0.32,
    "mu_2": 0.60,
    "I0": 0.4,
    "p_min": 10.0,
    "gamma_dot_min": 1e-6,
    "mu_max": 1e3,
}

LAWS = ("newtonian", "bingham_biviscous", "saturation_power_law", "mu_i")


def saturation_coefficients(S: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """A(S) and B(S) of Table 1 with the stated interpolation."""
    s = np.clip(np.asarray(S, dtype=float), TABLE1_S[0], TABLE1_S[-1])
    log_a = np.interp(s, TABLE1_S, np.log10(TABLE1_A))
    b = np.interp(s, TABLE1_S, TABLE1_B)
    return 10.0**log_a, b


def inertial_number(gamma_dot: ArrayLike, pressure: ArrayLike, d_p: float, rho_p: float,
                    p_min: float = DEFAULTS["p_min"],
                    gamma_dot_min: float = DEFAULTS["gamma_dot_min"]) -> np.ndarray:
    """I = gd d_p / sqrt(sigma / rho_p) with gd and sigma floored."""
    gd = np.maximum(np.asarray(gamma_dot, dtype=float), gamma_dot_min)
    sigma = np.maximum(np.asarray(pressure, dtype=float), p_min)
    return gd * d_p / np.sqrt(sigma / rho_p)


def newtonian(gamma_dot: ArrayLike, mu: float, mu_max: float = DEFAULTS["mu_max"]) -> np.ndarray:
    """Constant viscosity (capped like every law)."""
    return np.minimum(np.full_like(np.asarray(gamma_dot, dtype=float), mu), mu_max)


def bingham_biviscous(gamma_dot: ArrayLike, mu_B: float, tau_y: float, M: float = DEFAULTS["M"],
                      gamma_dot_min: float = DEFAULTS["gamma_dot_min"],
                      mu_max: float = DEFAULTS["mu_max"]) -> np.ndarray:
    """Apparent viscosity of the bi-viscous Bingham law (eq. 17)."""
    gd = np.maximum(np.asarray(gamma_dot, dtype=float), gamma_dot_min)
    gd_y = tau_y / (M * mu_B)
    mu = np.where(gd <= gd_y, M * mu_B, (tau_y + mu_B * (gd - gd_y)) / gd)
    return np.minimum(mu, mu_max)


def saturation_power_law(gamma_dot: ArrayLike, pressure: ArrayLike, S: ArrayLike, d_p: float,
                         rho_p: float = DEFAULTS["rho_p"], p_min: float = DEFAULTS["p_min"],
                         gamma_dot_min: float = DEFAULTS["gamma_dot_min"],
                         mu_max: float = DEFAULTS["mu_max"]) -> np.ndarray:
    """mu = A(S) I^-B(S) (Table 1), capped at mu_max."""
    a, b = saturation_coefficients(S)
    i = inertial_number(gamma_dot, pressure, d_p, rho_p, p_min, gamma_dot_min)
    return np.minimum(a * i ** (-b), mu_max)


def mu_i(gamma_dot: ArrayLike, pressure: ArrayLike, d_p: float, rho_p: float = DEFAULTS["rho_p"],
         mu_s: float = DEFAULTS["mu_s"], mu_2: float = DEFAULTS["mu_2"], I0: float = DEFAULTS["I0"],
         p_min: float = DEFAULTS["p_min"], gamma_dot_min: float = DEFAULTS["gamma_dot_min"],
         mu_max: float = DEFAULTS["mu_max"]) -> np.ndarray:
    """Effective viscosity mu(I) sigma / gd of Jop, Forterre & Pouliquen (2006), capped."""
    gd = np.maximum(np.asarray(gamma_dot, dtype=float), gamma_dot_min)
    sigma = np.maximum(np.asarray(pressure, dtype=float), p_min)
    i = inertial_number(gd, sigma, d_p, rho_p, p_min, gamma_dot_min)
    friction = mu_s + (mu_2 - mu_s) / (1.0 + I0 / i)
    return np.minimum(friction * sigma / gd, mu_max)


def apparent_viscosity(law: str, gamma_dot: ArrayLike, pressure: ArrayLike, S: ArrayLike,
                       coeffs: dict[str, Any]) -> np.ndarray:
    """Dispatch on the law name with the case file's ``rheology_coeffs`` (defaults filled in)."""
    c = {**DEFAULTS, **coeffs}
    common = {"gamma_dot_min": c["gamma_dot_min"], "mu_max": c["mu_max"]}
    if law == "newtonian":
        return newtonian(gamma_dot, c["mu"], c["mu_max"])
    if law == "bingham_biviscous":
        return bingham_biviscous(gamma_dot, c["mu_B"], c["tau_y"], c["M"], **common)
    if law == "saturation_power_law":
        return saturation_power_law(gamma_dot, pressure, S, c["d_p"], c["rho_p"], c["p_min"], **common)
    if law == "mu_i":
        return mu_i(gamma_dot, pressure, c["d_p"], c["rho_p"], c["mu_s"], c["mu_2"], c["I0"], c["p_min"],
                    **common)
    raise ValueError(f"unknown rheology '{law}' (expected one of {', '.join(LAWS)})")
