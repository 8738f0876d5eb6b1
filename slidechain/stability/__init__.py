"""Stage 1c, stability (FreeFEM strength reduction, Bishop, the slip surface): rules
``solve_ssr_dry``, ``solve_ssr``, ``plot_stability`` and ``plot_slip_surface``; ``trace_slip_surface``
re-traces a stored mechanism."""
from __future__ import annotations

import sys
from pathlib import Path


def solve_ssr_dry(scene: Path, mesh_dir: Path, outdir: Path, field: Path | None = None) -> int:
    """F_S of the scene's slope, dry or with the pore pressures of FIELD."""
    from slidechain.core.integrity import check_mesh
    from slidechain.core.scene import load_scene
    from slidechain.stability.ssr import analyse, format_fs

    sc = load_scene(scene)
    check_mesh(mesh_dir)   # a damaged mesh.msh: one line, before FreeFEM reads it
    summary = analyse(sc, mesh_dir, outdir, sc.get("stability"), field, log=outdir / "ssr.log")
    print(format_fs(summary))
    return 0 if summary["status"] in ("ok", "no_failure_below_srfmax") else 1


def solve_ssr(scene: Path, mesh_dir: Path, infiltration_dir: Path, outdir: Path) -> int:
    """F_S(t) over the infiltration series; the failure time, slip surface and failed mass."""
    from slidechain.core.scene import read_scene
    from slidechain.stability.fs_time import run

    res = run(read_scene(scene), mesh_dir, infiltration_dir, outdir)
    print(f"stability: {res['status']}"
          + (f", failure at t = {res['failure_time_s']:.0f} s" if res["failure_time_s"] else "")
          + f" ({res['ssr_runs']} SSR runs, {res['reused']} reused, {res['elapsed_s']:.0f} s elapsed,"
             f" {res['wall_s']:.0f} s summed over {res['parallel_ssr']} parallel SSR processes)")
    if res["status"] == "unstable_initially":
        print(f"stability: {res['message']}", file=sys.stderr)
        return 1
    return 0


def trace_slip_surface(scene: Path, mesh: Path, mechanism: Path, outdir: Path, fields: Path | None = None,
                    time: float | None = None, summary: Path | None = None) -> int:
    """Trace the slip surface of a stored SSR mechanism (FIELDS: csv with psi, theta, S in mesh
    order; SUMMARY: the SSR summary.json, for F_S and the failed SRF)."""
    import json

    import numpy as np

    from slidechain.core.scene import load_scene
    from slidechain.stability.failure_surface import analyse_failure

    sc = load_scene(scene)
    flds: dict[str, np.ndarray | None] = {"psi": None, "theta": None, "S": None}
    if fields:
        data = np.genfromtxt(fields, delimiter=",", names=True)
        for k in flds:
            if k in data.dtype.names:
                flds[k] = np.asarray(data[k], float)
    fs = srf = None
    if summary:
        summ = json.loads(summary.read_text())
        fs, srf = summ.get("factor_of_safety"), summ.get("srf_first_failed")
    rec = analyse_failure(mechanism, mesh, np.asarray(sc["section"]["surface"], float), outdir,
                          time=time, fs=fs, srf_failed=srf, **flds)
    up, lo = rec["exit_upper"], rec["exit_lower"]
    print(f"failure surface: exits ({up[0]:.2f}, {up[1]:.2f}) -> ({lo[0]:.2f}, {lo[1]:.2f}) m, "
          f"area {rec['area_m2']:.2f} m2, mean S {rec['mean_S']}; {rec['criterion']}")
    return 0


def plot_stability(scene: Path, stability_dir: Path, report_dir: Path) -> int:
    """F_S(t) against the reported failures; stability.json with the comparison."""
    from slidechain.core.scene import read_scene
    from slidechain.stability.plot import plot

    plot(read_scene(scene), stability_dir, report_dir)
    return 0


def plot_slip_surface(scene: Path, stability_dir: Path, out: Path) -> int:
    """The SSR mechanism with the slip surface and Bishop's circle at the F_S minimum."""
    from slidechain.core.scene import read_scene
    from slidechain.stability.plot_slip import plot

    plot(read_scene(scene), stability_dir, out)
    return 0
