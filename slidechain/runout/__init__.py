"""Stages 2 and 3, transition and propagation: rules ``prepare_runout`` (failed mass -> particles
and cases), ``run_sph`` (the in-repo SPH solver), ``compare_runout`` and ``plot_runout``; the
interFoam cross-check is ``slidechain.runout.interfoam``."""
from __future__ import annotations

from pathlib import Path


def prepare_runout(scene: Path, stability_dir: Path, outdir: Path) -> int:
    """Particles of the failed mass with S and eq. 16 density, one case per rheology."""
    from slidechain.core.scene import read_scene
    from slidechain.runout.transition import build

    rec = build(read_scene(scene), stability_dir, outdir)
    print(f"transition: {rec['status']}"
          + (f", {rec['particles']} particles, mean S {rec['mean_S_particles']:.3f}"
             if rec["status"] == "ok" else f" ({rec['message']})"))
    return 0


def run_sph(transition: Path, rheology: str, outdir: Path) -> int:
    """Run the SPH solver on the case of RHEOLOGY to its stop criterion (bed extended as needed)."""
    from slidechain.runout.sph import run

    m = run(transition, rheology, outdir)
    print(f"sph {rheology}: {m['status']}" + (
        f", runout {m['runout']:.3f} m, {m['steps']} steps, {m['wall_time_s']:.1f} s, stopped by "
        f"{m['stopped_by']} at t = {m['t_end']:.3f} s ({len(m['attempts'])} run(s))" if m["status"] == "ok" else ""))
    return 0


def compare_runout(runout_dir: Path, report_dir: Path) -> int:
    """SPH against interFoam per rheology: runout, kinetic energy, centroid travel."""
    from slidechain.runout.compare import compare

    try:
        out = compare(runout_dir, report_dir)
    except KeyError as exc:
        raise ValueError(f"a metrics file lacks the key {exc}") from exc
    if out["status"] != "ok":
        print(f"compare_runout: skipped ({out['reason']})")
        return 0
    for law, r in out["rheologies"].items():
        print(f"{law}: runout SPH {r['sph']['runout']:.3f} m, interFoam {r['interfoam']['runout']:.3f} m "
              f"({100 * r['runout_difference']:+.1f} %); final KE SPH {r['sph']['final_ke']:.4g}, "
              f"interFoam {r['interfoam']['final_ke']:.4g} J/m ({100 * r['final_ke_difference']:+.1f} %; "
              f"per unit mass {100 * r['final_specific_ke_difference']:+.1f} %); "
              f"KE(t) RMS {100 * r['ke_rms_over_sph_peak']:.1f} % of the SPH peak; centroid travel SPH "
              f"{r['centroid_travel']['sph']:.3f} m, interFoam {r['centroid_travel']['interfoam']:.3f} m "
              f"({100 * r['centroid_travel_difference']:+.1f} %)"
              + (f"\n  WARNING: {r['warning']}" if r["warning"] else ""))
    return 0


def plot_runout(scene: Path, stability_dir: Path, runout_dir: Path, report_dir: Path) -> int:
    """Snapshots, deposits and KE/front/speed series of every runout (Figs. 12-14 of the paper)."""
    from slidechain.core.scene import read_scene
    from slidechain.runout.plot import plot

    plot(read_scene(scene), stability_dir, runout_dir, report_dir)
    return 0
