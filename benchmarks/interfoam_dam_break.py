"""An independent Eulerian check of the SPH dam break (issue 5): interFoam (VOF) on the same case.

Our SPH front (benchmarks/sph_dam_break.py) runs ~12-15 % ahead of Martin & Moyce (1952) at every
resolution, and PySPH's WCSPH ~12 %. Hypothesis: the experiment's front is delayed by the gate
removal, so an ideal-fluid simulation should not reproduce it at early times. This script runs a
third method, OpenFOAM's interFoam (algebraic VOF, MULES), on the same geometry:

* water column a x 2a (a = 1 m) at the left wall of a 4 m x 4 m tank (the geometry of
  benchmarks/sph_dam_break.py and of PySPH's dam_break_2d), open top (atmosphere);
* water rho 1000, nu 1e-6; air rho 1, nu 1.48e-5; surface tension 0.07 N/m; laminar;
* walls noSlip (and, with ``--slip``, a slip bottom: left/right walls stay noSlip);
* 2D: one cell thick in z, empty front/back; uniform square cells dx;
* interFoam serial, maxCo 0.5, maxAlphaCo 0.5, adjustable time step, end time
  t_end = 1.02 * 3 / sqrt(2 g / a) (T = 3, the SPH benchmark's T_END).

The alpha.water cell values of the bottom cell row and of the left-wall cell column are sampled
every 0.005 s by a ``sets`` function object (interpolationScheme cell: exact cell values, no
field writes needed). Front = largest x where alpha.water > 0.5 in the bottom row, the 0.5
crossing linearly interpolated between cell centres; residual height = top of the water
connected to the bottom in the wall column, same interpolation.

Reported per resolution: cells, time steps, interFoam wall time, front RMS relative error for
T <= 3 against Martin & Moyce, residual height RMS error (the M&M points with tau <= tau(t_end)),
and the RMS relative difference against our SPH front (slidechain-sph run here through the
functions of benchmarks/sph_dam_break.py at the same spacing, or at the finest SPH spacing run,
``--sph-min-dx``, for finer interFoam meshes). Also: the constant time shift of the experiment
(a gate delay, T_exp = T_sim + dT) that best fits each solver on T <= 3, and the RMS left after
it; this is an interpretation of the experiment, not an error of either solver.

In this 4 m tank the interFoam front reaches the right wall at T ~ 3.05 (t ~ 0.69 s), just after
the last compared time; the M&M points with T <= 3 (up to T = 2.547) are all before it.

Outputs: benchmarks/results/interfoam_dam_break.json and .csv. Cases run in a temporary folder
(``--keep DIR`` keeps them). Not a test: nothing asserts a wall time.

Usage: ``python benchmarks/interfoam_dam_break.py [--dx 0.04 0.02] [--slip] [--slip-dx 0.02]
[--sph-min-dx 0.02] [--threads 2] [--keep DIR]``

Cost on the shared 2-core machine: dx = 0.04 (10^4 cells) ~10 s, dx = 0.02 (4 x 10^4 cells) ~3 min;
dx = 0.01 would be ~4x the cells and ~2x the steps of dx = 0.02 (>= 20 min), hence not a default.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import os
import platform
import re
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from slidechain.runout.interfoam import case as fc  # noqa: E402  (run_tool: log per tool, FoamError on failure/NaN; time_dirs)
from slidechain.core.tools import apply_env  # noqa: E402

import sph_dam_break as sph  # noqa: E402  (write_dam_break, run_case: the SPH benchmark's own case)

RESULTS = ROOT / "benchmarks" / "results"
G = 9.81
A = 1.0                      # column width a (m); column height 2a
L_TANK, H_TANK = 4.0, 4.0    # tank as benchmarks/sph_dam_break.py: walls [[0,4],[0,0],[4,0],[4,4]]
T_END = 3.0 / math.sqrt(2 * G / A) * 1.02  # T = 3 (+2 %), the SPH benchmark's T_END
SAMPLE_DT = 0.005            # s between samples of the bottom row / wall column
RHO_W, NU_W, RHO_A, NU_A, SIGMA = 1000.0, 1e-6, 1.0, 1.48e-5, 0.07

# Martin & Moyce (1952), column height 2 x width a (n^2 = 2), as transcribed in PySPH's
# examples; copied from ../shared/REFERENCES.md ("Propagation"). Front Z = z/a against
# T = t sqrt(2 g / a); residual column height H/(2a) against tau = t sqrt(g / a).
T_FRONT = [0.832, 1.219, 1.997, 2.547, 3.345, 4.034, 4.418, 5.091, 5.685]
Z_FRONT = [1.217, 1.474, 2.292, 2.995, 4.134, 4.944, 5.881, 6.980, 7.945]
TAU_H = [0.56, 0.93, 1.28, 1.66, 2.00, 2.45, 3.06, 4.20]
H_H = [0.94, 0.83, 0.72, 0.61, 0.50, 0.39, 0.28, 0.17]
T_MAX = 3.0                  # fronts compared for T <= 3
TS_FRONT = math.sqrt(2 * G / A)  # T = t * TS_FRONT
TS_H = math.sqrt(G / A)          # tau = t * TS_H

HEADER = "FoamFile { version 2.0; format ascii; class %s; object %s; }\n"


# --------------------------------------------------------------------------------------------
# case files


def _fmt(x: float) -> str:
    return repr(float(x))


def write_case(case: Path, dx: float, bottom: str = "noSlip", sigma: float = SIGMA) -> dict:
    """Write a complete interFoam case for the dam break with uniform square cells dx."""
    nx, ny = round(L_TANK / dx), round(H_TANK / dx)
    if abs(nx * dx - L_TANK) > 1e-9 or abs(round(A / dx) * dx - A) > 1e-9:
        raise ValueError(f"dx = {dx} must divide the tank length and the column width")
    dz = dx
    for sub in ("system", "constant", "0"):
        (case / sub).mkdir(parents=True, exist_ok=True)
    files = {}
    files["system/blockMeshDict"] = HEADER % ("dictionary", "blockMeshDict") + f"""
vertices ( (0 0 0) ({L_TANK} 0 0) ({L_TANK} {H_TANK} 0) (0 {H_TANK} 0)
           (0 0 {dz}) ({L_TANK} 0 {dz}) ({L_TANK} {H_TANK} {dz}) (0 {H_TANK} {dz}) );
blocks ( hex (0 1 2 3 4 5 6 7) ({nx} {ny} 1) simpleGrading (1 1 1) );
boundary
(
    bottom       {{ type wall;  faces ((0 1 5 4)); }}
    sideWalls    {{ type wall;  faces ((0 4 7 3) (1 2 6 5)); }}
    atmosphere   {{ type patch; faces ((3 7 6 2)); }}
    frontAndBack {{ type empty; faces ((0 3 2 1) (4 5 6 7)); }}
);
"""
    zc = 0.5 * dz
    files["system/controlDict"] = HEADER % ("dictionary", "controlDict") + f"""
application     interFoam;
startFrom       startTime;
startTime       0;
stopAt          endTime;
endTime         {_fmt(T_END)};
deltaT          1e-4;
writeControl    adjustableRunTime;
writeInterval   {_fmt(T_END)};
purgeWrite      0;
writeFormat     ascii;
writePrecision  8;
writeCompression off;
timeFormat      general;
timePrecision   8;
runTimeModifiable false;
adjustTimeStep  yes;
maxCo           0.5;
maxAlphaCo      0.5;
maxDeltaT       0.01;
functions
{{
    rows
    {{
        type            sets;
        libs            ("libsampling.so");
        writeControl    adjustableRunTime;
        writeInterval   {SAMPLE_DT};
        interpolationScheme cell;
        setFormat       raw;
        fields          (alpha.water);
        sets
        (
            bottom {{ type uniform; axis x; start ({_fmt(0.5 * dx)} {_fmt(0.5 * dx)} {_fmt(zc)});
                     end ({_fmt(L_TANK - 0.5 * dx)} {_fmt(0.5 * dx)} {_fmt(zc)}); nPoints {nx}; }}
            wall   {{ type uniform; axis y; start ({_fmt(0.5 * dx)} {_fmt(0.5 * dx)} {_fmt(zc)});
                     end ({_fmt(0.5 * dx)} {_fmt(H_TANK - 0.5 * dx)} {_fmt(zc)}); nPoints {ny}; }}
        );
    }}
}}
"""
    # the standard interFoam damBreak numerics
    files["system/fvSchemes"] = HEADER % ("dictionary", "fvSchemes") + """
ddtSchemes      { default Euler; }
gradSchemes     { default Gauss linear; }
divSchemes
{
    div(rhoPhi,U)  Gauss linearUpwind grad(U);
    div(phi,alpha) Gauss vanLeer;
    div(phirb,alpha) Gauss linear;
    div(((rho*nuEff)*dev2(T(grad(U))))) Gauss linear;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes   { default corrected; }
"""
    files["system/fvSolution"] = HEADER % ("dictionary", "fvSolution") + """
solvers
{
    "alpha.water.*" { nAlphaCorr 2; nAlphaSubCycles 1; cAlpha 1; MULESCorr yes; nLimiterIter 3;
                      solver smoothSolver; smoother symGaussSeidel; tolerance 1e-8; relTol 0; }
    "pcorr.*"   { solver PCG; preconditioner DIC; tolerance 1e-5; relTol 0; }
    p_rgh       { solver PCG; preconditioner DIC; tolerance 1e-7; relTol 0.05; }
    p_rghFinal  { $p_rgh; relTol 0; }
    "U.*"       { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-6; relTol 0; }
}
PIMPLE { momentumPredictor no; nOuterCorrectors 1; nCorrectors 3; nNonOrthogonalCorrectors 0; }
relaxationFactors { equations { ".*" 1; } }
"""
    files["system/setFieldsDict"] = HEADER % ("dictionary", "setFieldsDict") + f"""
defaultFieldValues ( volScalarFieldValue alpha.water 0 );
regions
(
    boxToCell {{ box (-1 -1 -1) ({_fmt(A)} {_fmt(2 * A)} 1); fieldValues ( volScalarFieldValue alpha.water 1 ); }}
);
"""
    files["constant/g"] = HEADER % ("uniformDimensionedVectorField", "g") + \
        f"dimensions [0 1 -2 0 0 0 0];\nvalue (0 {-G} 0);\n"
    files["constant/turbulenceProperties"] = HEADER % ("dictionary", "turbulenceProperties") + \
        "simulationType laminar;\n"
    files["constant/transportProperties"] = HEADER % ("dictionary", "transportProperties") + f"""
phases (water air);
water {{ transportModel Newtonian; nu {NU_W}; rho {RHO_W}; }}
air   {{ transportModel Newtonian; nu {NU_A}; rho {RHO_A}; }}
sigma {sigma};
"""
    wall_u = {"noSlip": "type noSlip;", "slip": "type slip;"}[bottom]
    files["0/U"] = HEADER % ("volVectorField", "U") + f"""
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{{
    bottom       {{ {wall_u} }}
    sideWalls    {{ type noSlip; }}
    atmosphere   {{ type pressureInletOutletVelocity; value uniform (0 0 0); }}
    frontAndBack {{ type empty; }}
}}
"""
    files["0/p_rgh"] = HEADER % ("volScalarField", "p_rgh") + """
dimensions [1 -1 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    bottom       { type fixedFluxPressure; value uniform 0; }
    sideWalls    { type fixedFluxPressure; value uniform 0; }
    atmosphere   { type totalPressure; p0 uniform 0; }
    frontAndBack { type empty; }
}
"""
    files["0/alpha.water"] = HEADER % ("volScalarField", "alpha.water") + """
dimensions [0 0 0 0 0 0 0];
internalField uniform 0;
boundaryField
{
    bottom       { type zeroGradient; }
    sideWalls    { type zeroGradient; }
    atmosphere   { type inletOutlet; inletValue uniform 0; value uniform 0; }
    frontAndBack { type empty; }
}
"""
    for name, text in files.items():
        (case / name).write_text(text)
    (case / "case.foam").touch()
    return {"nx": nx, "ny": ny, "cells": nx * ny}


# --------------------------------------------------------------------------------------------
# post-processing


def crossing(coord: np.ndarray, alpha: np.ndarray, last: bool) -> float:
    """Position of the 0.5 crossing of alpha along coord, interpolated linearly between cell
    centres. last=True: after the largest index with alpha > 0.5 (front); last=False: after the
    water connected to index 0 (column height)."""
    wet = alpha > 0.5
    if not wet.any():
        return float("nan")
    if last:
        i = int(np.nonzero(wet)[0][-1])
    else:
        if not wet[0]:
            return float(coord[0])
        dry = np.nonzero(~wet)[0]
        i = int(dry[0] - 1) if len(dry) else len(alpha) - 1
    if i == len(alpha) - 1:
        return float(coord[i])
    a0, a1 = alpha[i], alpha[i + 1]
    return float(coord[i] + (a0 - 0.5) / (a0 - a1) * (coord[i + 1] - coord[i]))


def read_samples(case: Path) -> dict[str, np.ndarray]:
    """Front and residual wall height against time from postProcessing/rows/<t>/*.xy."""
    base = case / "postProcessing" / "rows"
    rows = []
    for name in fc.time_dirs(base):   # t > 0, in time order
        d, t = base / name, float(name)
        b = np.loadtxt(d / "bottom_alpha.water.xy")
        w = np.loadtxt(d / "wall_alpha.water.xy")
        rows.append((t, crossing(b[:, 0], b[:, 1], True), crossing(w[:, 0], w[:, 1], False)))
    # the initial state, exact by construction (setFields box, cells divide a)
    rows.insert(0, (0.0, A, 2 * A))
    arr = np.array(rows)
    return {"t": arr[:, 0], "front": arr[:, 1], "height": arr[:, 2]}


def log_stats(log: Path) -> dict:
    text = log.read_text().split("Starting time loop")[-1]
    steps = len(re.findall(r"^Time = ", text, flags=re.M))
    dts = [float(v) for v in re.findall(r"^deltaT = (\S+)", text, flags=re.M)]
    cos = [float(v) for v in re.findall(r"^Courant Number mean: \S+ max: (\S+)", text, flags=re.M)]
    m = re.findall(r"ExecutionTime = (\S+) s", text)
    return {"steps": steps, "dt_min_s": min(dts) if dts else None, "dt_median_s": float(np.median(dts)) if dts else None,
            "courant_max": max(cos) if cos else None, "execution_time_s": float(m[-1]) if m else None}


def rel_rms(sim_T: np.ndarray, sim_Z: np.ndarray, ref_T, ref_Z, shift: float = 0.0) -> float:
    """RMS of (Z_sim(T_ref - shift) - Z_ref) / Z_ref over the reference points with T <= T_MAX."""
    e = [(np.interp(T - shift, sim_T, sim_Z) - Z) / Z for T, Z in zip(ref_T, ref_Z) if T <= T_MAX]
    return float(np.sqrt(np.mean(np.square(e))))


def mm_points():
    pts = [(T, Z) for T, Z in zip(T_FRONT, Z_FRONT) if T <= T_MAX]
    return [p[0] for p in pts], [p[1] for p in pts]


def fit_shift(sim_T: np.ndarray, sim_Z: np.ndarray) -> tuple[float, float]:
    """Constant delay dT of the experiment (T_exp = T_sim + dT) minimising the relative front RMS
    on the M&M points with T <= 3; returns (dT, RMS after the shift)."""
    from scipy.optimize import minimize_scalar
    Tr, Zr = mm_points()
    r = minimize_scalar(lambda s: rel_rms(sim_T, sim_Z, Tr, Zr, s), bounds=(-0.5, min(Tr) - 1e-6), method="bounded",
                        options={"xatol": 1e-6})
    return float(r.x), float(r.fun)


def height_rms(t: np.ndarray, h: np.ndarray, shift_s: float = 0.0) -> tuple[float, int, list[float]]:
    """Relative RMS of H/(2a) against M&M (points with tau <= tau(t_end)); shift_s delays the
    experiment as in fit_shift (t_exp = t_sim + shift_s)."""
    pts = [(tau, H) for tau, H in zip(TAU_H, H_H) if tau / TS_H <= t[-1] + 1e-9]
    sim = [float(np.interp(tau / TS_H - shift_s, t, h) / (2 * A)) for tau, _ in pts]
    e = [(s - H) / H for s, (_, H) in zip(sim, pts)]
    return float(np.sqrt(np.mean(np.square(e)))), len(pts), sim


def series_diff(Ta: np.ndarray, Za: np.ndarray, Tb: np.ndarray, Zb: np.ndarray) -> tuple[float, float, float]:
    """RMS, max |.| and mean of (Za - Zb) / Zb on a uniform grid 0.05 <= T <= min(T_MAX, ends)."""
    T = np.linspace(0.05, min(T_MAX, Ta[-1], Tb[-1]), 200)
    d = (np.interp(T, Ta, Za) - np.interp(T, Tb, Zb)) / np.interp(T, Tb, Zb)
    return float(np.sqrt(np.mean(d * d))), float(np.max(np.abs(d))), float(np.mean(d))


# --------------------------------------------------------------------------------------------
# runs


def run_foam(work: Path, dx: float, bottom: str) -> dict:
    case = work / f"foam_{bottom}_{dx:g}"
    if case.exists():
        shutil.rmtree(case)
    mesh = write_case(case, dx, bottom)
    walls = {}
    for tool in ("blockMesh", "setFields", "interFoam"):
        t0 = time.perf_counter()
        fc.run_tool(case, tool)
        walls[tool] = time.perf_counter() - t0
    s = read_samples(case)
    st = log_stats(case / "log.interFoam")
    T, Z = s["t"] * TS_FRONT, s["front"] / A
    Tr, Zr = mm_points()
    hr, hn, hsim = height_rms(s["t"], s["height"])
    dT, rms_shift = fit_shift(T, Z)
    row = {"code": "interFoam", "bottom": bottom, "sigma": SIGMA, "dx": dx, **mesh, "steps": st["steps"],
           "wall_time_s": walls["interFoam"], "setup_time_s": walls["blockMesh"] + walls["setFields"],
           "execution_time_s": st["execution_time_s"], "dt_min_s": st["dt_min_s"], "dt_median_s": st["dt_median_s"],
           "courant_max": st["courant_max"], "t_end": float(s["t"][-1]), "front_initial_m": float(s["front"][0]),
           "front_rms": rel_rms(T, Z, Tr, Zr), "front_points": len(Tr),
           "front_sim": [float(np.interp(x, T, Z)) for x in Tr],
           "height_rms": hr, "height_points": hn, "height_sim": hsim,
           "gate_shift_T": dT, "gate_shift_s": dT / TS_FRONT, "front_rms_after_shift": rms_shift,
           "height_rms_after_front_shift": height_rms(s["t"], s["height"], dT / TS_FRONT)[0],
           "series": {"t": s["t"].tolist(), "front": s["front"].tolist(), "height": s["height"].tolist()}}
    print(f"interFoam {bottom} dx={dx:g}: cells={mesh['cells']} steps={st['steps']} wall={walls['interFoam']:.1f}s "
          f"front RMS {100 * row['front_rms']:.1f}% height RMS {100 * hr:.1f}% "
          f"best gate shift dT={dT:.3f} ({1e3 * dT / TS_FRONT:.0f} ms) -> {100 * rms_shift:.1f}% "
          f"(height RMS with that shift {100 * row['height_rms_after_front_shift']:.1f}%)", flush=True)
    return row


def run_sph(work: Path, dx: float, threads: int, binary: Path) -> dict:
    d = work / f"sph_{dx:g}"
    sph.BINARY = binary
    m, s = sph.run_case(sph.write_dam_break(d, dx, T_END), d / "out", threads)
    e = sph.front_errors(s["t"], s["front"], s["max_height"])
    T = s["t"] * TS_FRONT
    Z = (s["front"] - s["front"][0] + A) / A  # as sph_dam_break.front_errors
    dT, rms_shift = fit_shift(T, Z)
    row = {"code": "slidechain-sph", "dx": dx, "particles": m["particles"], "steps": m["steps"],
           "wall_time_s": m["wall_time_s"], "threads": threads, **e, "gate_shift_T": dT,
           "gate_shift_s": dT / TS_FRONT, "front_rms_after_shift": rms_shift,
           "height_rms_after_front_shift": height_rms(s["t"], s["max_height"], dT / TS_FRONT)[0],
           "series": {"T": T.tolist(), "Z": Z.tolist(), "t": s["t"].tolist(), "height": s["max_height"].tolist()}}
    print(f"sph dx={dx:g}: N={m['particles']} steps={m['steps']} wall={m['wall_time_s']:.1f}s "
          f"front RMS {100 * e['front_rms']:.1f}% height RMS {100 * e['height_rms']:.1f}% best gate shift "
          f"dT={dT:.3f} -> {100 * rms_shift:.1f}% (height RMS with that shift "
          f"{100 * row['height_rms_after_front_shift']:.1f}%)", flush=True)
    return row


def common_shift(curves: list[tuple[np.ndarray, np.ndarray]]) -> tuple[float, list[float]]:
    """One experiment delay for several solvers: minimise the mean of their squared RMS."""
    from scipy.optimize import minimize_scalar
    Tr, Zr = mm_points()
    f = lambda s: float(np.mean([rel_rms(T, Z, Tr, Zr, s) ** 2 for T, Z in curves]))  # noqa: E731
    r = minimize_scalar(f, bounds=(-0.5, min(Tr) - 1e-6), method="bounded", options={"xatol": 1e-6})
    return float(r.x), [rel_rms(T, Z, Tr, Zr, float(r.x)) for T, Z in curves]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", type=float, nargs="+", default=[0.04, 0.02])
    ap.add_argument("--slip", action="store_true", help="also run a slip bottom")
    ap.add_argument("--slip-dx", type=float, nargs="+", default=None, help="spacings for --slip (default: --dx)")
    ap.add_argument("--sph-min-dx", type=float, default=0.02,
                    help="finest SPH spacing run; finer interFoam meshes are compared with it")
    ap.add_argument("--no-sph", action="store_true")
    ap.add_argument("--threads", type=int, default=2, help="SPH threads (interFoam runs serial)")
    ap.add_argument("--keep", type=Path, default=None, help="keep the cases in this folder")
    ap.add_argument("--output-name", default="interfoam_dam_break")
    args = ap.parse_args()
    apply_env()
    if shutil.which("interFoam") is None:
        raise SystemExit("interFoam not on PATH (Debian openfoam, see ../shared/TOOLCHAIN.md)")
    RESULTS.mkdir(parents=True, exist_ok=True)
    tmp = None
    if args.keep:
        work = args.keep.resolve()
        work.mkdir(parents=True, exist_ok=True)
    else:
        tmp = tempfile.TemporaryDirectory(prefix="interfoam_dam_")
        work = Path(tmp.name)
    load0 = os.getloadavg()
    t_start = time.perf_counter()
    dxs = sorted(args.dx, reverse=True)
    foam = [run_foam(work, dx, "noSlip") for dx in dxs]
    if args.slip:
        foam += [run_foam(work, dx, "slip") for dx in sorted(args.slip_dx or dxs, reverse=True)]

    sph_rows: list[dict] = []
    if not args.no_sph:
        if not sph.BINARY.exists():
            print(f"{sph.BINARY} missing: no SPH comparison")
        else:
            # a private copy: sph/ is being rebuilt by others while this runs
            binary = work / "slidechain-sph"
            shutil.copy2(sph.BINARY, binary)
            sph_dxs = sorted({dx for dx in dxs if dx >= args.sph_min_dx - 1e-12} or {max(dxs)}, reverse=True)
            sph_rows = [run_sph(work, dx, args.threads, binary) for dx in sph_dxs]
    for r in foam:
        if not sph_rows:
            break
        match = min(sph_rows, key=lambda s: (abs(s["dx"] - r["dx"]), s["dx"]))
        T, Z = np.array(r["series"]["t"]) * TS_FRONT, np.array(r["series"]["front"]) / A
        rms, mx, mean = series_diff(np.array(match["series"]["T"]), np.array(match["series"]["Z"]), T, Z)
        r.update(sph_dx=match["dx"], sph_minus_foam_rms=rms, sph_minus_foam_max=mx, sph_minus_foam_mean=mean,
                 sph_minus_foam_at_mm_points=[a - b for a, b in zip(match["front_sim"], r["front_sim"])])
        print(f"interFoam {r['bottom']} dx={r['dx']:g} vs SPH dx={match['dx']:g}: RMS (Z_sph - Z_foam)/Z_foam "
              f"{100 * rms:.1f}% (max {100 * mx:.1f}%, mean {100 * mean:+.1f}%)")

    # one gate delay for both solvers at their finest noSlip / SPH runs
    shift = None
    if sph_rows:
        ff, ss = foam[len(dxs) - 1], sph_rows[-1]
        curves = [(np.array(ff["series"]["t"]) * TS_FRONT, np.array(ff["series"]["front"]) / A),
                  (np.array(ss["series"]["T"]), np.array(ss["series"]["Z"]))]
        dT, rmss = common_shift(curves)
        hs = [height_rms(np.array(ff["series"]["t"]), np.array(ff["series"]["height"]), dT / TS_FRONT)[0],
              height_rms(np.array(ss["series"]["t"]), np.array(ss["series"]["height"]), dT / TS_FRONT)[0]]
        shift = {"interpretation": "a constant delay of the experiment (gate removal), T_exp = T_sim + dT, fitted on "
                                   "the M&M front points T <= 3; not an error of either solver",
                 "foam_dx": ff["dx"], "sph_dx": ss["dx"], "dT": dT, "dt_s": dT / TS_FRONT,
                 "front_rms_after_shift": {"interFoam": rmss[0], "slidechain-sph": rmss[1]},
                 "both_within_5pct": bool(max(rmss) < 0.05),
                 "height_rms_with_same_shift": {"interFoam": hs[0], "slidechain-sph": hs[1]}}
        print(f"common gate shift dT={dT:.3f} ({1e3 * dT / TS_FRONT:.0f} ms): interFoam {100 * rmss[0]:.1f}%, "
              f"SPH {100 * rmss[1]:.1f}% -> both within 5 %: {shift['both_within_5pct']}; residual height RMS with the "
              f"same shift: interFoam {100 * hs[0]:.1f}%, SPH {100 * hs[1]:.1f}%")

    result = {"machine": platform.node(), "cpus": os.cpu_count(), "load_average_at_start": load0,
              "total_wall_s": time.perf_counter() - t_start, "t_end_s": T_END, "sample_interval_s": SAMPLE_DT,
              "geometry": {"a_m": A, "column_height_m": 2 * A, "tank_m": [L_TANK, H_TANK], "top": "atmosphere"},
              "fluids": {"water": {"rho": RHO_W, "nu": NU_W}, "air": {"rho": RHO_A, "nu": NU_A}, "sigma": SIGMA},
              "solver": "interFoam (OpenFOAM ESI v1912, Debian), serial, maxCo 0.5, maxAlphaCo 0.5, adjustable dt, "
                        "damBreak tutorial schemes (vanLeer alpha, MULESCorr, 3 PISO correctors)",
              "front_definition": "largest x with alpha.water > 0.5 in the bottom cell row, 0.5 crossing linearly "
                                  "interpolated between cell centres; Z = x/a, T = t sqrt(2g/a)",
              "height_definition": "top of the water connected to the bottom in the left-wall cell column, same "
                                   "interpolation; H/(2a) against tau = t sqrt(g/a)",
              "reference": "Martin & Moyce 1952 (n^2 = 2) as transcribed in PySPH's examples, ../shared/REFERENCES.md",
              "front_reference_T": mm_points()[0], "front_reference_Z": mm_points()[1],
              "interfoam": foam, "sph": sph_rows, "common_gate_shift": shift}
    (RESULTS / f"{args.output_name}.json").write_text(json.dumps(result, indent=1))
    keys = ["code", "bottom", "dx", "cells", "steps", "wall_time_s", "front_rms", "height_rms", "sph_dx",
            "sph_minus_foam_rms", "sph_minus_foam_max", "gate_shift_T", "gate_shift_s", "front_rms_after_shift",
            "height_rms_after_front_shift"]
    with open(RESULTS / f"{args.output_name}.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(foam)
        w.writerows([{**r, "bottom": "free_slip (all walls)", "cells": r["particles"]} for r in sph_rows])
    print(f"wrote {RESULTS / (args.output_name + '.json')} (total {result['total_wall_s']:.0f} s)")
    if tmp is not None:
        tmp.cleanup()


if __name__ == "__main__":
    main()
