"""SSR benchmark: Newton (consistent tangent, line search, load steps) against the initial-stiffness
iteration on every SSR verification case (issue 15). Not a test: no assertion, times are reported.

Cases (tests/data/ssr_references.json, the test meshes of tests/test_ssr.py): Griffiths & Lane
Example 1 and 2, the dry cohesionless slope; for each, one F_S search per method and setting,
search from srf_initial (the tests' path). F_S band of a method = the spread of its F_S over a
change of its tolerance (initial stiffness: cap 500 -> 1000; Newton: ||R|| tolerance 1e-6 ->
1e-8). The Park wet state (tests/data/park_wet_field_t13886.txt.gz on the Park scene's mesh):
the initial-stiffness search (Bishop start, the scene's numerics) and single Newton trials at
SRF 1.2 and 1.5, both below the initial-stiffness F_S and Bishop's F (a full Newton search
there would only repeat failed trials: docs/stability.md, "Newton"). Path independence: Example 1,
Newton, two search orders, cold start and continuation (-ssr.warm 1).

Writes benchmarks/results/ssr_newton.{json,csv}, with the load average before and after each run
(benchmarks/results/ssr_newton_nmaxit12.* is the same run with the first default -ssr.nmaxit 12).
Usage: python benchmarks/ssr_newton.py [--quick]   (--quick: no tolerance variants, no Park)
       python benchmarks/ssr_newton.py --apex   (only the apex study below)
       python benchmarks/ssr_newton.py --single   (the same with single loading: one Newton solve a trial, failure =
           its divergence; under the divergence factor, the tolerance, the initial guess, the search order;
           benchmarks/results/ssr_newton_single.json)
       python benchmarks/ssr_newton.py --single-mesh   (single loading on finer meshes of the three cases;
           benchmarks/results/ssr_newton_single_mesh.json)
       python benchmarks/ssr_newton.py --associated   (Newton with associated flow, the energy line
           search and a 50 Pa cohesion floor on every case and the Park wet search, under a change of
           the Newton tolerance and of the cutting; benchmarks/results/ssr_newton_associated.json)

Apex study (--apex, benchmarks/results/ssr_newton_apex.json): why Newton stalls where c' = 0. One
Newton trial at SRF 1.45 (below the analytic 1.586) on the cohesionless slope's mesh with the
cohesion and the dilation changed: c' in {0, 500 Pa} x psi in {0, phi}. With c' = 0 the apex of the
yield surface is at zero stress, where the returned stress and its tangent vanish (points near the
ground surface); 500 Pa (c' / (gamma H) = 0.003) moves the apex to p = c' cot(phi) > 0. Then the
associated c' = 0 trial with a stiffer apex tangent (-ssr.reg 1e-2, 1e-1, 1), and the c' = 0
searches, associated at ntol 1e-4 and 1e-5 and with psi = 0 at 1e-3 and 1e-4: whether the F_S
moves with the tolerance.
"""
from __future__ import annotations

import csv
import gzip
import json
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from slidechain.stability import ssr as st  # noqa: E402
from slidechain.stability import input as si  # noqa: E402

REF = json.loads((ROOT / "tests" / "data" / "ssr_references.json").read_text())
# the meshes and per-case numerics of tests/test_ssr.py
MESH = {"griffiths_lane_ex1": (1.0, None), "griffiths_lane_ex2": (1.0, None), "infinite_slope": (1.5, 0.4)}
CASE_NUMERICS = {"infinite_slope": {"srf_initial": 1.4, "srf_step": 0.1, "residual_tolerance": 1e-3}}
# (method, setting label, numerics, extra flags); the first of each method is its default
SETTINGS = [("initial_stiffness", "cap 500", {}, []),
            ("initial_stiffness", "cap 1000", {"max_iterations": 1000}, []),
            ("newton", "ntol 1e-6", {"method": "newton"}, []),
            ("newton", "ntol 1e-8", {"method": "newton"}, ["-ssr.ntol", "1e-8"])]


def reference(key: str) -> tuple[float, float]:
    """(Bishop/analytic reference F, tolerance of the existing SSR test)."""
    case = REF[key]
    tol = case.get("tolerance_ssr", case.get("tolerance_relative", 0.0) * case["fs_reference"])
    return case["fs_reference"], tol


def row_of(key: str, method: str, setting: str, s: dict, load0: float) -> dict:
    ref, tol = reference(key)
    curve = s["curve"]
    nw = s.get("newton", {})
    return {"case": key, "method": method, "setting": setting, "fs": s["factor_of_safety"], "status": s["status"],
            "srf_converged": s["srf_last_converged"], "srf_failed": s["srf_first_failed"],
            "reference": ref, "error": s["factor_of_safety"] - ref, "test_tolerance": tol,
            "within_test_tolerance": abs(s["factor_of_safety"] - ref) <= tol,
            "trials": s["trials"], "iterations": int(sum(r["iterations"] for r in curve)),
            "load_steps": nw.get("load_steps", 0) if method.startswith("newton") else "",
            "load_cuts": nw.get("load_cuts", 0) if method.startswith("newton") else "",
            "factorisations": nw.get("factorisations", 0) if method.startswith("newton") else 1,
            "wall_s": s["process_wall_s"], "cpu_s": s["cpu_s"], "loadavg_before": load0, "loadavg_after": os.getloadavg()[0]}


def case_input(tmp: Path, key: str) -> tuple[Path, Path]:
    """A verification case's test mesh (its folder) and SSR input file under tmp/key."""
    size, surface = MESH[key]
    md = tmp / key / "mesh"
    info = st.build_section_mesh(REF[key]["scene"], md, size, surface)
    return md, si.write_input(tmp / key / "ssr.in", REF[key]["scene"], info["tags"])


def verification(tmp: Path, quick: bool) -> list[dict]:
    rows = []
    for key in MESH:
        md, inp = case_input(tmp, key)
        seen = set()
        for method, setting, num, extra in SETTINGS:
            if quick and method in seen:
                continue
            seen.add(method)
            load0 = os.getloadavg()[0]
            out = tmp / key / f"{method}_{setting.replace(' ', '_')}"
            s = st.run_ssr(md / "mesh.msh", inp, out, {**CASE_NUMERICS.get(key, {}), **num}, extra=["-ssr.vtk", "0", *extra])
            rows.append(row_of(key, method, setting, s, load0))
            r = rows[-1]
            print(f"{key} {method} ({setting}): F_S {r['fs']:.4f} (reference {r['reference']:.4f}, error {r['error']:+.4f}, "
                  f"test tolerance {r['test_tolerance']:.3f}); {r['trials']} trials, {r['iterations']} iterations, "
                  f"{r['load_steps']} load steps, {r['factorisations']} factorisations; {r['wall_s']:.1f} s wall, "
                  f"load {load0:.2f}", flush=True)
    return rows


def park(tmp: Path) -> dict:
    scene, md, field = park_wet_state(tmp)
    load0 = os.getloadavg()[0]
    t0 = time.perf_counter()
    s = st.analyse(scene, md, tmp / "park" / "is", scene["stability"], field)
    out = {"state": "Park scene, t = 13886 s (tests/data/park_wet_field_t13886.txt.gz)",
           "bishop": s["bishop"]["factor_of_safety"],
           "initial_stiffness": {"fs": s["factor_of_safety"], "trials": s["trials"],
                                 "iterations": int(sum(r["iterations"] for r in s["curve"])),
                                 "wall_s": time.perf_counter() - t0, "loadavg_before": load0, "loadavg_after": os.getloadavg()[0],
                                 "error_vs_bishop_relative": s["factor_of_safety"] / s["bishop"]["factor_of_safety"] - 1},
           "newton_trials": []}
    print(f"Park wet: initial stiffness {st.format_fs(s)}; {out['initial_stiffness']['wall_s']:.1f} s", flush=True)
    inp = tmp / "park" / "is" / "ssr.in"
    for srf in (1.2, 1.5):
        load0 = os.getloadavg()[0]
        t = st.run_ssr(md / "mesh.msh", inp, tmp / "park" / f"newton_{srf}", {"method": "newton"},
                       extra=["-ssr.srf", str(srf), "-ssr.vtk", "0"])
        r = t["curve"][0]
        out["newton_trials"].append({"srf": srf, "converged": int(r["converged"]), "load_factor_reached": r["load_factor"],
                                     "iterations": int(r["iterations"]), "load_cuts": int(r["load_cuts"]),
                                     "factorisations": int(r["factorisations"]), "residual": r["residual"],
                                     "plastic_points": int(r["plastic_points"]), "wall_s": t["process_wall_s"],
                                     "loadavg_before": load0, "loadavg_after": os.getloadavg()[0]})
        print(f"Park wet: newton trial SRF {srf}: {t['log_tail'][0]}", flush=True)
    return out


def path_independence(tmp: Path) -> list[dict]:
    """Example 1, Newton, two search orders (0.8 + 0.2; 1.378 + 0.04 doubling), cold and continued
    (-ssr.warm 1: each trial from the highest converged SRF's state)."""
    key = "griffiths_lane_ex1"
    md = tmp / key / "mesh"
    inp = tmp / key / "ssr.in"
    out = []
    for warm in (0, 1):
        for label, num, extra in (("0.8 + 0.2", {}, []), ("1.378 + 0.04 doubling", {"srf_initial": 1.378, "srf_step": 0.04},
                                                          ["-ssr.grow", "2"])):
            load0 = os.getloadavg()[0]
            s = st.run_ssr(md / "mesh.msh", inp, tmp / key / f"path_{warm}_{len(out)}", {"method": "newton", **num},
                           extra=["-ssr.vtk", "0", "-ssr.warm", str(warm), *extra])
            out.append({"start": "continued" if warm else "cold", "order": label, "fs": s["factor_of_safety"],
                        "trials": s["trials"], "factorisations": s["newton"]["factorisations"],
                        "wall_s": s["process_wall_s"], "loadavg_before": load0, "loadavg_after": os.getloadavg()[0]})
            print(f"path: newton {out[-1]['start']} {label}: F_S {s['factor_of_safety']:.4f}, {s['trials']} trials, "
                  f"{s['process_wall_s']:.1f} s, load {load0:.2f}", flush=True)
    return out


def full_load_residuals(log: Path) -> list[float]:
    """|R|/|F| after each Newton iteration at full load (lambda = 1), from a -ssr.verbose 1 log."""
    import re

    return [float(m.group(1)) for m in re.finditer(r"newton lambda 1 it \d+ \|R\|/\|F\| \S+ -> (\S+)", log.read_text())]


def apex_study(tmp: Path) -> list[dict]:
    """One Newton trial at SRF 1.45 on the cohesionless slope for c' in (0, 500) Pa and psi in
    (0, phi): converged or not, iterations, load cuts, the residuals |R|/|F| of the iterations at full load (lambda = 1)."""
    import copy

    key, srf = "infinite_slope", 1.45
    size, surface = MESH[key]
    rows = []
    for coh in (0.0, 500.0):
        for assoc in (False, True):
            scene = copy.deepcopy(REF[key]["scene"])
            for mat in scene["materials"].values():
                mech = mat["mechanical"]
                mech["cohesion"] = coh
                mech["dilation_angle"] = mech["friction_angle"] if assoc else 0.0
            d = tmp / f"apex_{int(coh)}_{int(assoc)}"
            info = st.build_section_mesh(scene, d / "mesh", size, surface)
            inp = si.write_input(d / "ssr.in", scene, info["tags"])
            load0 = os.getloadavg()[0]
            t = st.run_ssr(d / "mesh" / "mesh.msh", inp, d / "out", {**CASE_NUMERICS[key], "method": "newton"},
                           extra=["-ssr.srf", str(srf), "-ssr.vtk", "0", "-ssr.verbose", "1"], log=d / "log.txt")
            r = t["curve"][0]
            hist = full_load_residuals(d / "log.txt")
            rows.append({"cohesion_Pa": coh, "dilation": "phi" if assoc else "0", "srf": srf,
                         "converged": int(r["converged"]), "load_factor_reached": r["load_factor"],
                         "iterations": int(r["iterations"]), "load_cuts": int(r["load_cuts"]),
                         "plastic_points": int(r["plastic_points"]), "residuals_at_full_load": hist,
                         "last_residual_at_full_load": hist[-1] if hist else None,
                         "wall_s": t["process_wall_s"], "loadavg_before": load0})
            print(f"apex: c' {coh:g} Pa, psi {rows[-1]['dilation']}: converged {rows[-1]['converged']}, "
                  f"{rows[-1]['iterations']} iterations, {rows[-1]['load_cuts']} cuts, last iteration at full load: "
                  f"|R|/|F| {rows[-1]['last_residual_at_full_load']:.3g} ({len(hist)} iterations at full load), "
                  f"{t['process_wall_s']:.1f} s", flush=True)
    # c' = 0, associated: the same trial with a stiffer apex tangent (-ssr.reg, fraction of D)
    d = tmp / "apex_0_1"
    for reg in ("1e-2", "1e-1", "1"):
        t = st.run_ssr(d / "mesh" / "mesh.msh", d / "ssr.in", d / f"reg_{reg}", {**CASE_NUMERICS[key], "method": "newton"},
                       extra=["-ssr.srf", str(srf), "-ssr.vtk", "0", "-ssr.verbose", "1", "-ssr.reg", reg],
                       log=d / f"reg_{reg}.txt")
        hist = full_load_residuals(d / f"reg_{reg}.txt")
        rows.append({"cohesion_Pa": 0.0, "dilation": "phi", "srf": srf, "apex_regularisation": float(reg),
                     "converged": int(t["curve"][0]["converged"]), "residuals_at_full_load": hist,
                     "last_residual_at_full_load": hist[-1] if hist else None, "wall_s": t["process_wall_s"]})
        print(f"apex: c' 0, psi phi, -ssr.reg {reg}: converged {rows[-1]['converged']}, last |R|/|F| at full load "
              f"{rows[-1]['last_residual_at_full_load']:.3g} ({len(hist)} iterations)", flush=True)
    # searches: does the F_S move with the tolerance? (c' = 0; associated and psi = 0)
    for assoc, ntols in ((True, ("1e-4", "1e-5")), (False, ("1e-3", "1e-4"))):
        d = tmp / f"apex_0_{int(assoc)}"
        for ntol in ntols:
            load0 = os.getloadavg()[0]
            s = st.run_ssr(d / "mesh" / "mesh.msh", d / "ssr.in", d / f"search_{ntol}",
                           {**CASE_NUMERICS[key], "method": "newton"}, extra=["-ssr.vtk", "0", "-ssr.ntol", ntol])
            rows.append({"cohesion_Pa": 0.0, "dilation": "phi" if assoc else "0", "search_ntol": float(ntol),
                         "fs": s["factor_of_safety"], "trials": s["trials"],
                         "iterations": int(sum(r["iterations"] for r in s["curve"])),
                         "wall_s": s["process_wall_s"], "loadavg_before": load0})
            print(f"apex: c' 0, psi {rows[-1]['dilation']}, search with ntol {ntol}: F_S {s['factor_of_safety']:.4f}, "
                  f"{s['trials']} trials, {s['process_wall_s']:.1f} s", flush=True)
    return rows


ASSOC = {"method": "newton", "flow_rule": "associated", "newton_line_search": "energy", "min_cohesion": 50.0}
ASSOC_SETTINGS = [("ntol 1e-6", []), ("ntol 1e-8", ["-ssr.ntol", "1e-8"]),
                  ("nmaxit 15, dlammin 1/16", ["-ssr.nmaxit", "15", "-ssr.dlammin", "0.0625"])]


def park_wet_state(tmp: Path) -> tuple[dict, Path, Path]:
    """The Park scene, its mesh folder (tmp/park/mesh) and the stored wet field at t = 13886 s."""
    from slidechain.mesh import slope as mh
    from slidechain.core import scene as sc
    scene = sc.load_scene(ROOT / "config" / "scenes" / "park.yaml")
    md = tmp / "park" / "mesh"
    mh.build(scene, md)
    field = tmp / "park" / "field.txt"
    field.write_bytes(gzip.decompress((ROOT / "tests" / "data" / "park_wet_field_t13886.txt.gz").read_bytes()))
    return scene, md, field


def associated(tmp: Path) -> list[dict]:
    """Newton with associated flow, the energy line search and a 50 Pa cohesion floor (schema
    stability.flow_rule / newton_line_search / min_cohesion) on every case, under a change of the
    Newton tolerance and of the cutting (iterations a step, load-step floor): the F_S band."""
    rows = []
    for key in MESH:
        md, inp = case_input(tmp, key)
        floors = (50.0, 100.0) if key == "infinite_slope" else (50.0,)
        for cmin in floors:
            for setting, extra in (ASSOC_SETTINGS if cmin == 50.0 else ASSOC_SETTINGS[:1]):
                load0 = os.getloadavg()[0]
                out = tmp / key / f"assoc_{cmin:g}_{len(rows)}"
                s = st.run_ssr(md / "mesh.msh", inp, out, {**CASE_NUMERICS.get(key, {}), **ASSOC, "min_cohesion": cmin},
                               extra=["-ssr.vtk", "0", *extra])
                rows.append({**row_of(key, "newton_associated", setting, s, load0), "min_cohesion_Pa": cmin,
                             "line_search_steps": s["newton"]["line_search_steps"]})
                r = rows[-1]
                print(f"{key} associated, c' floor {cmin:g} Pa ({setting}): F_S {r['fs']:.4f} (reference "
                      f"{r['reference']:.4f}, error {r['error']:+.4f}); {r['trials']} trials, {r['iterations']} iterations, "
                      f"{r['factorisations']} factorisations; {r['wall_s']:.1f} s wall, load {load0:.2f}", flush=True)
    # the Park wet state: the scene's search (from Bishop), Newton associated
    scene, md, field = park_wet_state(tmp)
    park_bishop = None
    for setting, extra in (ASSOC_SETTINGS[0], ASSOC_SETTINGS[2]):
        load0 = os.getloadavg()[0]
        t0 = time.perf_counter()
        numerics = {**scene["stability"], **ASSOC}
        s = st.analyse(scene, md, tmp / "park" / f"assoc_{len(rows)}", numerics, field) if not extra else None
        if extra:   # the same search with the cheaper cutting: Bishop start as analyse() does it
            bish = park_bishop
            n, search = st.search_start(numerics, {"factor_of_safety": bish})
            s = st.run_ssr(md / "mesh.msh", tmp / "park" / f"assoc_{len(rows) - 1}" / "ssr.in", tmp / "park" / f"assoc_{len(rows)}",
                           n, extra=["-ssr.vtk", "0", *search["extra_flags"], *extra])
            s["bishop"] = {"factor_of_safety": bish}
        else:
            park_bishop = s["bishop"]["factor_of_safety"]
        ref = s["bishop"]["factor_of_safety"]
        curve = s["curve"]
        rows.append({"case": "park_wet_t13886", "method": "newton_associated", "setting": setting, "fs": s["factor_of_safety"],
                     "status": s["status"], "srf_converged": s["srf_last_converged"], "srf_failed": s["srf_first_failed"],
                     "reference": ref, "error": s["factor_of_safety"] - ref, "test_tolerance": 0.02 * ref,
                     "within_test_tolerance": abs(s["factor_of_safety"] - ref) <= 0.02 * ref, "trials": s["trials"],
                     "iterations": int(sum(r["iterations"] for r in curve)), "load_steps": s["newton"]["load_steps"],
                     "load_cuts": s["newton"]["load_cuts"], "factorisations": s["newton"]["factorisations"],
                     "wall_s": time.perf_counter() - t0, "cpu_s": s["cpu_s"], "loadavg_before": load0,
                     "loadavg_after": os.getloadavg()[0], "min_cohesion_Pa": 50.0,
                     "line_search_steps": s["newton"]["line_search_steps"],
                     "trial_seconds": [round(float(r["cpu_s"]), 2) for r in curve],
                     "trial_converged": [int(r["converged"]) for r in curve]})
        r = rows[-1]
        print(f"Park wet associated ({setting}): F_S {r['fs']:.4f} (Bishop {ref:.4f}, {r['error'] / ref:+.1%}); {r['trials']} "
              f"trials, {r['iterations']} iterations; {r['wall_s']:.1f} s wall, load {load0:.2f}", flush=True)
    return rows


SINGLE = {**ASSOC, "newton_loading": "single", "newton_divergence_factor": 1000.0, "newton_single_max_iterations": 200}
# (label, numerics changed, extra flags): the F_S band of single loading over the divergence factor
# (two decades), the Newton tolerance, the initial guess, the tangent's assembly and solver (the
# compiled SSRTangent against FreeFEM's varf + UMFPACK: same iterations, the time per iteration) and
# (Park) the search order
SINGLE_SETTINGS = [("factor 1000", {}, []), ("factor 100", {"newton_divergence_factor": 100.0}, []),
                   ("factor 10000", {"newton_divergence_factor": 10000.0}, []),
                   ("ntol 1e-8", {}, ["-ssr.ntol", "1e-8"]), ("no initial guess", {}, ["-ssr.guess", "0"]),
                   ("FreeFEM tangent (varf, UMFPACK LU)", {}, ["-ssr.tsolver", "UMFPACKNR"])]


def single_row(case: str, setting: str, s: dict, ref: float, tol: float, wall: float, load0: float) -> dict:
    curve = s["curve"]
    return {"case": case, "method": "newton_single", "setting": setting, "fs": s["factor_of_safety"],
            "status": s["status"], "srf_converged": s["srf_last_converged"], "srf_failed": s["srf_first_failed"],
            "reference": ref, "error": s["factor_of_safety"] - ref, "error_relative": s["factor_of_safety"] / ref - 1,
            "test_tolerance": tol, "within_test_tolerance": abs(s["factor_of_safety"] - ref) <= tol,
            "trials": s["trials"], "iterations": int(sum(r["iterations"] for r in curve)),
            "factorisations": s["newton"]["factorisations"], "line_search_steps": s["newton"]["line_search_steps"],
            "cap_stops": s["newton"]["cap_stops"], "wall_s": wall, "cpu_s": s["cpu_s"],
            "loadavg_before": load0, "loadavg_after": os.getloadavg()[0],
            "trials_srf_converged_iterations_s": [(round(r["srf"], 5), int(r["converged"]), int(r["iterations"]),
                                                   round(float(r["cpu_s"]), 2)) for r in curve]}


def single(tmp: Path) -> list[dict]:
    """Newton with single loading (schema stability.newton_loading: single): every case's search and
    the Park wet search (from Bishop, and from srf 1.5 in steps of 0.1) under SINGLE_SETTINGS."""
    rows = []
    for key in MESH:
        md, inp = case_input(tmp, key)
        ref, tol = reference(key)
        for setting, num, extra in SINGLE_SETTINGS:
            load0 = os.getloadavg()[0]
            s = st.run_ssr(md / "mesh.msh", inp, tmp / key / f"single_{len(rows)}",
                           {**CASE_NUMERICS.get(key, {}), **SINGLE, **num}, extra=["-ssr.vtk", "0", *extra])
            rows.append(single_row(key, setting, s, ref, tol, s["process_wall_s"], load0))
            r = rows[-1]
            print(f"{key} single ({setting}): F_S {r['fs']:.4f} (reference {ref:.4f}, {r['error_relative']:+.1%}); "
                  f"{r['trials']} trials, {r['iterations']} iterations, {r['cap_stops']} at the cap; "
                  f"{r['wall_s']:.1f} s wall, load {load0:.2f}", flush=True)
    scene, md, field = park_wet_state(tmp)
    bish = None   # Bishop's F with the cohesion floor, from the first (default) search
    data = np.loadtxt(field, skiprows=1)
    bish0 = st.bishop_for_scene(scene, data[:, :2], data[:, 2], data[:, 3])["factor_of_safety"]   # without the floor
    fine = {"srf_tolerance": 0.001}   # the band below the default bisection tolerance (0.005)
    park = [*SINGLE_SETTINGS, ("search from 1.5, step 0.1", {"srf_start": "srf_initial", "srf_initial": 1.5, "srf_step": 0.1}, []),
            ("srftol 0.001", fine, []), ("srftol 0.001, ntol 1e-8", fine, ["-ssr.ntol", "1e-8"]),
            ("srftol 0.001, FreeFEM tangent (varf, UMFPACK LU)", fine, ["-ssr.tsolver", "UMFPACKNR"]),
            ("srftol 0.001, search from 1.5, step 0.1", {**fine, "srf_start": "srf_initial", "srf_initial": 1.5, "srf_step": 0.1}, [])]
    for setting, num, extra in park:
        load0 = os.getloadavg()[0]
        t0 = time.perf_counter()
        out = tmp / "park" / f"single_{len(rows)}"
        if extra:   # analyse() takes no extra flags: the Bishop start by hand, as analyse() does it
            n, search = st.search_start({**scene["stability"], **SINGLE, **num}, {"factor_of_safety": bish})
            s = st.run_ssr(md / "mesh.msh", tmp / "park" / "single_park_in" / "ssr.in", out, n,
                           extra=["-ssr.vtk", "0", *search["extra_flags"], *extra])
        else:
            s = st.analyse(scene, md, out, {**scene["stability"], **SINGLE, **num}, field)
            if setting == "factor 1000":
                bish = s["bishop"]["factor_of_safety"]
                (tmp / "park" / "single_park_in").mkdir()
                (tmp / "park" / "single_park_in" / "ssr.in").write_bytes((out / "ssr.in").read_bytes())
        rows.append({**single_row("park_wet_t13886", setting, s, bish, 0.02 * bish, time.perf_counter() - t0, load0),
                     "reference_is": "Bishop with the same 50 Pa cohesion floor", "bishop_without_floor": bish0})
        r = rows[-1]
        print(f"Park wet single ({setting}): F_S {r['fs']:.4f} (Bishop {bish:.4f}, {r['error_relative']:+.1%}); "
              f"{r['trials']} trials, {r['iterations']} iterations, {r['cap_stops']} at the cap; {r['wall_s']:.1f} s wall "
              f"(Bishop included), load {load0:.2f}", flush=True)
    return rows


# mesh sizes (m) of the refinement study of single loading; the surface size scales with the size
SINGLE_MESHES = {"griffiths_lane_ex1": (1.0, 0.5, 0.25), "griffiths_lane_ex2": (1.0, 0.5), "infinite_slope": (1.5, 0.75)}


def single_mesh(tmp: Path) -> list[dict]:
    """Single loading on the verification cases under mesh refinement: how much of the error
    against the reference is the mesh (associated flow on the 1 m test mesh of Ex. 1: +0.047)."""
    rows = []
    for key, sizes in SINGLE_MESHES.items():
        ref, tol = reference(key)
        size0, surface0 = MESH[key]
        for h in sizes:
            md = tmp / key / f"mesh_{h:g}"
            info = st.build_section_mesh(REF[key]["scene"], md, h, surface0 * h / size0 if surface0 else None)
            inp = si.write_input(tmp / key / f"ssr_{h:g}.in", REF[key]["scene"], info["tags"])
            load0 = os.getloadavg()[0]
            s = st.run_ssr(md / "mesh.msh", inp, tmp / key / f"single_{h:g}", {**CASE_NUMERICS.get(key, {}), **SINGLE},
                           extra=["-ssr.vtk", "0"])
            rows.append({**single_row(key, f"mesh {h:g} m", s, ref, tol, s["process_wall_s"], load0),
                         "mesh_size_m": h, "mesh": s["mesh"]})
            r = rows[-1]
            print(f"{key} single, mesh {h:g} m ({s['mesh']['vertices']} vertices): F_S {r['fs']:.4f} (reference {ref:.4f}, "
                  f"{r['error']:+.4f}, test tolerance {tol:.3f}); {r['iterations']} iterations; {r['wall_s']:.1f} s", flush=True)
    return rows


def bands(rows: list[dict]) -> list[dict]:
    out = []
    for key in MESH:
        for method in ("initial_stiffness", "newton"):
            fs = [r["fs"] for r in rows if r["case"] == key and r["method"] == method]
            if len(fs) > 1:
                out.append({"case": key, "method": method, "fs": fs, "band": max(fs) - min(fs)})
    return out


def band_of(key: str, fs: list[float], **extra) -> dict:
    """The F_S band (max - min) of one case over a set of settings, printed."""
    b = {"case": key, "fs": fs, "band": max(fs) - min(fs), **extra}
    print(f"band {key}{''.join(f', {k} {v}' for k, v in extra.items())}: {b['band']:.4f} ({', '.join(f'{f:.4f}' for f in fs)})")
    return b


def write_result(name: str, about: str, settings: dict, rows: list[dict], bnd: list[dict]) -> int:
    dest = ROOT / "benchmarks" / "results" / name
    dest.write_text(json.dumps({"about": about, "host": platform.node(), "cores": os.cpu_count(), "settings": settings,
                                "rows": rows, "bands": bnd, "date": time.strftime("%Y-%m-%d %H:%M")}, indent=2) + "\n")
    print(f"wrote {dest}")
    return 0


def main(argv: list[str]) -> int:
    quick = "--quick" in argv
    if "--associated" in argv:
        with tempfile.TemporaryDirectory() as tmpd:
            rows = associated(Path(tmpd))
        bnd = [band_of(key, [r["fs"] for r in rows if r["case"] == key and r["min_cohesion_Pa"] == 50.0])
               for key in (*MESH, "park_wet_t13886")]
        return write_result("ssr_newton_associated.json", "Newton, associated flow, energy line search, 50 Pa cohesion "
                            "floor (benchmarks/ssr_newton.py --associated)", ASSOC, rows, bnd)
    if "--single-mesh" in argv:
        with tempfile.TemporaryDirectory() as tmpd:
            rows = single_mesh(Path(tmpd))
        return write_result("ssr_newton_single_mesh.json", "Newton, single load step, under mesh refinement "
                            "(benchmarks/ssr_newton.py --single-mesh)", SINGLE, rows, [])
    if "--single" in argv:
        with tempfile.TemporaryDirectory() as tmpd:
            rows = single(Path(tmpd))
        steps = {r["case"]: r["fs"] for r in json.loads((ROOT / "benchmarks" / "results" / "ssr_newton_associated.json")
                                                        .read_text())["rows"] if r["setting"] == "ntol 1e-6" and r.get("min_cohesion_Pa") == 50.0}
        bnd = []
        for key in (*MESH, "park_wet_t13886"):
            bnd.append(band_of(key, [r["fs"] for r in rows if r["case"] == key and "srftol" not in r["setting"]],
                               fs_load_steps=steps.get(key)))
            fine = [r["fs"] for r in rows if r["case"] == key and "srftol 0.001" in r["setting"]]
            if fine:
                bnd.append(band_of(key, fine, srf_tolerance=0.001))
        return write_result("ssr_newton_single.json", "Newton, single load step (associated flow, energy line search, "
                            "50 Pa cohesion floor; benchmarks/ssr_newton.py --single)", SINGLE, rows, bnd)
    if "--apex" in argv:
        with tempfile.TemporaryDirectory() as tmpd:
            rows = apex_study(Path(tmpd))
        dest = ROOT / "benchmarks" / "results" / "ssr_newton_apex.json"
        dest.write_text(json.dumps({"about": "Newton at SRF 1.45 on the cohesionless slope, c' and psi changed "
                                             "(benchmarks/ssr_newton.py --apex)", "host": platform.node(),
                                    "cores": os.cpu_count(), "rows": rows, "date": time.strftime("%Y-%m-%d %H:%M")},
                                   indent=2) + "\n")
        print(f"wrote {dest}")
        return 0
    with tempfile.TemporaryDirectory() as tmpd:
        tmp = Path(tmpd)
        rows = verification(tmp, quick)
        park_res = None if quick else park(tmp)
        path = None if quick else path_independence(tmp)
    res = {"about": __doc__.strip().splitlines()[0], "host": platform.node(), "cores": os.cpu_count(),
           "rows": rows, "bands": bands(rows), "park_wet": park_res, "path_independence": path,
           "park_fs_time_curve": "not measured with newton: Newton fails at every Park wet SRF tried (park_wet.newton_trials)",
           "date": time.strftime("%Y-%m-%d %H:%M")}
    dest = ROOT / "benchmarks" / "results"
    dest.mkdir(parents=True, exist_ok=True)
    name = "ssr_newton_quick" if quick else "ssr_newton"
    (dest / f"{name}.json").write_text(json.dumps(res, indent=2) + "\n")
    with open(dest / f"{name}.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for b in res["bands"]:
        print(f"band {b['case']} {b['method']}: {b['band']:.4f} ({', '.join(f'{f:.4f}' for f in b['fs'])})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
