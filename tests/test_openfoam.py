"""OpenFOAM cross-check model: the compiled viscosity library `slidechainRheology` inside a real
interFoam run gives, cell by cell, the apparent viscosity of the Python reference
slidechain/runout/rheology.py (the one rheology definition, also used by the SPH solver).

Method: a column-collapse case runs with a fixed time step, writing every step. interFoam
updates the viscosity (mixture.correct()) at the start of step N from U and p of step N-1, so
nu1 written at t_N must equal rheology(gamma_dot(U_{N-1}), p_{N-1}, S) / rho, with
gamma_dot = sqrt(2) |symm(grad U)| from OpenFOAM's own grad(U) (postProcess). Tolerance:
1e-6 relative (10 significant digits in the ASCII files; the laws are smooth).
"""
from __future__ import annotations

import subprocess

import numpy as np
import pytest

from slidechain.runout.interfoam import case as fc
from slidechain.runout.interfoam import io as foam_io
from slidechain.runout import rheology
from tests.conftest import IN_CI, require

RHO = 2000.0
COEFFS = {"d_p": 5e-4, "rho_p": 2589.0, "p_min": 10.0, "gamma_dot_min": 1e-6, "mu_max": 1000.0,
          "mu": 1e-3, "mu_B": 1.0, "tau_y": 100.0, "M": 1e4, "mu_s": 0.32, "mu_2": 0.6, "I0": 0.4}
CASES = [("saturation_power_law", 1.0), ("saturation_power_law", 0.25),
         ("bingham_biviscous", 1.0), ("mu_i", 1.0)]


@pytest.fixture(scope="module")
def foam():
    require("interFoam")
    if not fc.LIBRARY.exists():
        if IN_CI:
            pytest.fail(f"{fc.LIBRARY} missing in CI: make setup must build it")
        pytest.skip("OpenFOAM library not built (make setup)")


def _strain_rate(grad_u: np.ndarray) -> np.ndarray:
    g = grad_u.reshape(-1, 3, 3)
    d = 0.5 * (g + np.transpose(g, (0, 2, 1)))
    return np.sqrt(2.0) * np.sqrt(np.einsum("nij,nij->n", d, d))


@pytest.mark.parametrize("law,S", CASES, ids=[f"{l}-S{s}" for l, s in CASES])
def test_library_viscosity_equals_reference_in_interfoam(foam, tmp_path, law, S):
    sl = "constant/transportProperties"
    settings = {
        "system/controlDict": {"endTime": "0.004", "deltaT": "2e-4", "adjustTimeStep": "no",
                               "writeControl": "timeStep", "writeInterval": "1", "purgeWrite": "2"},
        sl: {"slide/rho": str(RHO), "slide/slidechainRheologyCoeffs/law": law,
             "slide/slidechainRheologyCoeffs/S": str(S)},
        "0/S": {"internalField": f"uniform {S}",
                "boundaryField/atmosphere/inletValue": f"uniform {S}"},
    }
    settings[sl].update({f"slide/slidechainRheologyCoeffs/{k}": repr(v) for k, v in COEFFS.items()})
    case = fc.prepare(tmp_path / "case", settings)
    fc.run(case)
    log = (case / "log.interFoam").read_text()
    assert "Selecting incompressible transport model slidechainRheology" in log
    t_prev, t_last = fc.time_dirs(case)[-2:]
    r = subprocess.run(["postProcess", "-case", str(case), "-func", "grad(U)", "-time", t_prev],
                       capture_output=True, text=True, env=fc.foam_env())
    assert r.returncode == 0, r.stdout[-1500:]
    nu = foam_io.read_internal_field(case / t_last / "nu1")
    n = len(nu)
    grad_u = foam_io.read_internal_field(case / t_prev / "grad(U)", n)
    p = foam_io.read_internal_field(case / t_prev / "p", n)
    gd = _strain_rate(grad_u)
    expected = rheology.apparent_viscosity(law, gd, p, np.full(n, S), COEFFS) / RHO
    # the collapse has started: the comparison covers sheared cells, not only the rest state
    assert np.max(gd) > 1.0
    # and enough cells below the viscosity cap that the law itself, not the cap, is compared
    assert np.sum(expected < 0.999 * COEFFS["mu_max"] / RHO) >= 20
    np.testing.assert_allclose(nu, expected, rtol=1e-6, atol=0)


def test_bad_law_name_fails_loudly(foam, tmp_path):
    case = fc.prepare(tmp_path / "case", {
        "constant/transportProperties": {"slide/slidechainRheologyCoeffs/law": "plastic"},
        "system/controlDict": {"endTime": "1e-3"}})
    with pytest.raises(fc.FoamError) as info:
        fc.run(case)
    assert "law plastic is not one of saturation_power_law" in str(info.value)
