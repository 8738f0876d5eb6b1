"""The SPH runout of the Ruedlingen failed mass, per rheology, with the spread of its deposit.

Not a test (no assertion). Runs the transition and the SPH stage on the default scene's failed
mass (results/ruedlingen, from `make run`) from a copy of scene.json with `runout.end_time` set
to END_TIME, in a temporary folder (results/ stays as it is), and records per rheology: particles, attempts
(the bed is doubled each time the mass reaches its end), stop reason and time, wall time, the
runout of the front beyond which 1 % of the mass lies (what the chain reports) and of the
farthest particle, the spread of the deposit as
percentiles of the particles' x, the thickest deposit,
particles lost, the wall-guard corrections, the lowest rho / rho0 with the density floor's
hits (transition.DENSITY_FLOOR), and what was still moving at the stop (deposit_state: the share
of the particles faster than 0.1 m/s, the front's speed over the last 0.5 s, the front of the
deposit at rest, and the front of the largest set of particles linked within the kernel support).
Writes benchmarks/results/ruedlingen_sph_runout.json.

Usage: python benchmarks/ruedlingen_sph_runout.py [rheology ...] [--dx SPACING ... | --cap MU_MAX ...]
       (default: the scene's runout.rheologies at its particle_spacing; run `make run` first).
       With --dx: one row per rheology and spacing, written to
       benchmarks/results/ruedlingen_sph_spacing.json instead (issue 14's convergence study, which
       the report quotes for the run it contains);
       with --cap: one row per rheology and runout.viscosity_cap (Pa s), written to
       benchmarks/results/ruedlingen_sph_cap.json (--cap CAP ... --dx D: at spacing D, the file's
       name ending in _dxD). A run that fails (blows up) is a row with
       stop_reason "failed" and the solver's last error line.
       With --perturb N: N runs per rheology, run k with every particle moved by +-1 um in x and
       in y (signs drawn with seed k; run 0 unperturbed; 1 um is the last digit particles.csv
       holds), written to benchmarks/results/ruedlingen_sph_perturb.json with the median, min
       and max per rheology: the spread a run carries whatever its resolution. Put it before
       --dx or --cap (--perturb N --dx D: N runs at spacing D, the file's name ending in _dxD;
       --perturb N --cap A B ... --dx D: N runs at each cap, the file's name ending in
       _dxD, the spread per cap under "spread_by_value").
       With --floor F (before any of the above): the transition's density floor is F instead of
       transition.DENSITY_FLOOR, and the output file's name ends in _floorF (issue 14: which floor
       lets the finer spacings run, and what it does to the runout).
       With --pressure-floor PA (before any of the above): runout.pressure_floor is PA, the
       pressure floor of the saturation law and mu(I) in Pa (10: the solvers' own floor, the chain's
       before 2026-12-25; the scene's 0 is the weight of half a particle layer, rho_b g dx / 2), and
       the output file's name ends in _pfloorPA. (The files *_pminlayer1990.json come from the
       option --p-min-layer 1990 of commit c65a2b8: p_min = 1990 g dx / 2, the exploration before
       the layer floor was shipped.)
       With --stop-fraction F (before any of the above): the run stops when its kinetic energy
       stays below F of its peak for the hold time, instead of transition.STOP_KE_FRACTION, and
       the output file's name ends in _stopF (issue 14: how much of the mass still moves at the stop).
       With --viscosity-cap C (before any of the above): runout.viscosity_cap is C (Pa s) for
       every run, e.g. a spacing study at another cap, and the output file's name ends in _capC.
       With --viscosity-mean MEAN (before any of the above): the SPH's pair viscosity is MEAN
       (arithmetic, the default mu_i + mu_j, or harmonic; transition.VISCOSITY_MEAN), and the output
       file's name ends in _MEAN.
       With --bed-friction DEG (before any of the above): runout.bed_friction_angle is DEG (a
       Coulomb bed; the scene's 0 is the Navier slip bed), and the output file's name ends in _bedDEG.
       With --respread FILE ...: the spread of each stored perturbation study FILE recomputed from
       its rows (spread, spread_by_value; no run), e.g. after a quantity was added to spread().
"""
from __future__ import annotations

import json
import os
import platform
import shutil
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from slidechain.core.tables import read_array  # noqa: E402
from slidechain.runout import sph as run_sph
from slidechain.runout import transition  # noqa: E402

SRC = ROOT / "results" / "ruedlingen"
OUT = ROOT / "benchmarks" / "results" / "ruedlingen_sph_runout.json"
END_TIME = 40.0          # s, the scene's cap: the transition's estimate for this mass is 34 s
PERCENTILES = (1, 5, 10, 50, 90)


def respread(paths: list[str]) -> int:
    """The spread (and spread_by_value) of stored perturbation studies, recomputed from their rows."""
    for p in paths:
        f = Path(p)
        doc = json.loads(f.read_text())
        if not any(r.get("perturbation_seed") for r in doc["rows"]):
            print(f"{f}: not a perturbation study (no perturbed run), left as it is", file=sys.stderr)
            return 2
        doc["spread"] = spread(doc["rows"])
        if "spread_by_value" in doc:   # by the key whose value varies over the rows (--cap or --dx)
            key = next(k for k in ("viscosity_cap_Pa_s", "dx_m") if len({r.get(k) for r in doc["rows"]}) > 1)
            vals = dict.fromkeys(r[key] for r in doc["rows"])
            doc["spread_by_value"] = {f"{v:g}": spread([r for r in doc["rows"] if r[key] == v]) for v in vals}
        f.write_text(json.dumps(doc, indent=2) + "\n")
        print(f"rewrote the spread of {f}")
    return 0


def main(argv: list[str]) -> int:
    if "--respread" in argv:
        return respread(argv[argv.index("--respread") + 1:])
    if not (SRC / "stability" / "failure.json").exists():
        print(f"{SRC}/stability/failure.json is missing: run `make run` first", file=sys.stderr)
        return 2
    scene = json.loads((SRC / "scene.json").read_text())
    scene["stages"]["runout"] = True
    scene["runout"]["end_time"] = END_TIME
    key, values, out = "particle_spacing", [float(scene["runout"]["particle_spacing"])], OUT
    perturb = 0
    floor = ""
    ro = scene["runout"]

    def stop_fraction(v: str) -> None:
        transition.STOP_KE_FRACTION = float(v)
        ro["end_time"] = 2 * END_TIME   # a stricter stop comes later
    # the options that change every run (before the study's own flag), in the order of the suffixes
    # they add to the output file's name
    options = (("--floor", "_floor", lambda v: setattr(transition, "DENSITY_FLOOR", float(v))),
               ("--pressure-floor", "_pfloor", lambda v: ro.update(pressure_floor=float(v))),
               ("--stop-fraction", "_stop", stop_fraction),
               ("--viscosity-cap", "_cap", lambda v: ro.update(viscosity_cap=float(v))),
               ("--viscosity-mean", "_", lambda v: setattr(transition, "VISCOSITY_MEAN", v)),
               ("--bed-friction", "_bed", lambda v: ro.update(bed_friction_angle=float(v))))
    for flag, suffix, apply in options:
        if flag in argv:
            k = argv.index(flag)
            apply(argv[k + 1])
            floor += suffix + argv[k + 1]
            argv = argv[:k] + argv[k + 2:]
    for flag, name, stem in (("--dx", "particle_spacing", "spacing"), ("--cap", "viscosity_cap", "cap"),
                             ("--perturb", "perturbation", "perturb")):
        if flag in argv:
            k = argv.index(flag)
            if flag == "--perturb":
                perturb = int(argv[k + 1])
                if key == "particle_spacing" and "--dx" in sys.argv:
                    floor += f"_dx{values[0]:g}"   # --perturb N --dx D: N runs at spacing D
            else:
                if flag == "--cap" and key == "particle_spacing" and len(values) == 1 and "--dx" in sys.argv:
                    scene["runout"]["particle_spacing"] = values[0]   # --cap ... --dx D: at spacing D
                    floor += f"_dx{values[0]:g}"
                key, values = name, [float(v) for v in argv[k + 1:]]
            argv = argv[:k]
            out = OUT.with_name(f"ruedlingen_sph_{stem}.json")
    out = out.with_name(out.stem + floor + ".json")
    laws = argv or list(scene["runout"]["rheologies"])
    rows, by_value = [], {}
    for v in values:
        for seed in range(max(perturb, 1)):
            by_value.setdefault(v, []).extend(study(scene, key, v, laws, seed))
        rows += by_value[v]
    doc = {"what": "SPH runout of the Ruedlingen failed mass, per rheology"
                   + (f" and runout.{key}" if len(values) > 1 else "")
                   + (f", {perturb} runs each with the particles moved by +-1 um" if perturb else ""),
           "command": "python benchmarks/ruedlingen_sph_runout.py " + " ".join(sys.argv[1:]),
           "scene": scene["scene"]["name"],
           "machine": platform.node(), "date": time.strftime("%Y-%m-%d"), "load_1min": os.getloadavg()[0],
           "end_time_cap_s": scene["runout"]["end_time"], "density_floor": transition.DENSITY_FLOOR,
           "stop_ke_fraction": transition.STOP_KE_FRACTION, "viscosity_mean": transition.VISCOSITY_MEAN,
           "pressure_floor": (f"{transition.fixed_pressure_floor(scene['runout']):g} Pa"
                              if transition.fixed_pressure_floor(scene["runout"])
                              else "rho_b g dx / 2 (the weight of half a particle layer)"),
           "bed_friction_angle_deg": scene["runout"].get("bed_friction_angle", 0.0),
           "rows": rows}
    if perturb:
        # one spread per law; with several values of the key (e.g. --perturb N --cap A B), one per
        # value too, under "spread_by_value" (runout.<key> = value)
        doc["spread"] = spread(rows)
        if len(values) > 1:
            doc["spread_by_value"] = {f"{v:g}": spread(r) for v, r in by_value.items()}
        for label, sp_all in ([("", doc["spread"])] if len(values) == 1 else
                              [(f"{key} {v}: ", sp) for v, sp in doc["spread_by_value"].items()]):
            for law, sp in sp_all.items():
                print(f"{label}{law}: {sp['failed_runs']} run(s) blew up; " + ", ".join(
                    f"{k} median {v['median']:.4g} [{v['min']:.4g}, {v['max']:.4g}] ({100 * v['range_over_median']:.1f} %)"
                    for k, v in sp.items() if k != "failed_runs"))
    out.write_text(json.dumps(doc, indent=2) + "\n")
    print(f"wrote {out}")
    return 0


def spread(rows: list[dict]) -> dict:
    """Per rheology: the runs that blew up, and the median, min, max and (max - min) / median of
    the runout (the 1 % front's travel), the travel of the 5 % and 10 % fronts (the 5th and 10th
    percentiles of the particles' x: the mass moves towards -x on this section), stop time, peak
    kinetic energy and median particle x over those that did not."""
    out = {}
    for law in dict.fromkeys(r["rheology"] for r in rows):
        ok = [r for r in rows if r["rheology"] == law and r["stop_reason"] != "failed"]
        failed = sum(1 for r in rows if r["rheology"] == law and r["stop_reason"] == "failed")
        out[law] = {"failed_runs": failed}
        if not ok:
            continue
        for name, get in (("runout_m", lambda r: r["runout_m"]), ("t_end_s", lambda r: r["t_end_s"]),
                          ("peak_ke_J_per_m", lambda r: r["peak_ke_J_per_m"]),
                          ("median_x_m", lambda r: r["x_percentiles_m"]["50"]),
                          ("front5_travel_m", lambda r: r["front_initial_x_m"] - r["x_percentiles_m"]["5"]),
                          ("front10_travel_m", lambda r: r["front_initial_x_m"] - r["x_percentiles_m"]["10"])):
            v = np.array([get(r) for r in ok], float)
            med = float(np.median(v))
            out[law][name] = {"median": med, "min": float(v.min()), "max": float(v.max()), "runs": len(v),
                              "range_over_median": float((v.max() - v.min()) / abs(med))}
    return out


def deposit_state(xy: np.ndarray, speed: np.ndarray, series: np.ndarray, support: float,
                  front_initial: float, mass_fraction: float, downslope: str) -> dict:
    """What the mass is doing when the run stops (slidechain.runout.sph.stop_state: the share
    still moving, the front's speed, the deposit at rest) and how it hangs together: particles
    closer than the kernel support (2h) are linked, the body is the largest linked set."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    out = run_sph.stop_state(xy[:, 0], speed, series[:, 0], series[:, 2], front_initial, mass_fraction,
                             downslope)
    pairs = cKDTree(xy).query_pairs(support, output_type="ndarray")
    g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(xy), len(xy)))
    ncomp, lab = connected_components(g, directed=False)
    big = lab == np.bincount(lab).argmax()
    d = (-1.0 if downslope == "-x" else 1.0) * (xy[big, 0] - front_initial)
    out.update(linked_sets=int(ncomp), body_share=float(big.mean()),
               body_front_travel_m=float(np.quantile(d, 1.0 - mass_fraction)))
    return out


def perturb_particles(path: Path, seed: int, step: float = 1e-6) -> None:
    """Move every particle of particles.csv by +-step in x and in y (signs drawn with seed)."""
    data = read_array(path)
    signs = np.random.default_rng(seed).choice([-1.0, 1.0], size=(len(data), 2))
    data[:, :2] += step * signs
    np.savetxt(path, data, delimiter=",", header="x,y,S", comments="", fmt="%.6f")


def study(scene: dict, key: str, value: float, laws: list[str], seed: int = 0) -> list[dict]:
    """Transition and SPH of every rheology with runout.<key> = value (seed > 0: the particles
    perturbed, perturb_particles)."""
    scene = json.loads(json.dumps(scene))
    scene["runout"][key] = value
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        (work / "scene.json").write_text(json.dumps(scene))
        shutil.copytree(SRC / "stability", work / "stability")
        transition.build(scene, work / "stability", work / "runout")
        rec = json.loads((work / "runout" / "transition.json").read_text())
        if seed:
            perturb_particles(work / "runout" / rec["particles_file"], seed)
        for law in laws:
            t0 = time.perf_counter()
            try:
                m = run_sph.run(work / "runout" / "transition.json", law, work / "runout" / f"sph_{law}")
            except RuntimeError as e:  # a blown-up run is a result of the study: recorded, not fatal
                rows.append({"rheology": law, "particles": rec["particles"], "dx_m": rec["dx"],
                             "perturbation_seed": seed, "viscosity_cap_Pa_s": scene["runout"]["viscosity_cap"],
                             "stop_reason": "failed", "error": str(e).splitlines()[-1],
                             "wall_time_s": time.perf_counter() - t0})
                print(json.dumps(rows[-1]), flush=True)
                continue
            wall = time.perf_counter() - t0
            import meshio

            last = meshio.read(work / "runout" / f"sph_{law}" / m["frames"][-1])
            x = np.asarray(last.points, float)[:, 0]
            dep = np.loadtxt(work / "runout" / f"sph_{law}" / "deposit.csv", delimiter=",", skiprows=1,
                             ndmin=2)
            surf = np.asarray(scene["section"]["surface"], float)
            foot = float(surf[surf[:, 1] <= surf[:, 1].min() + 1e-9, 0].max())  # end of the bench
            v = np.linalg.norm(np.asarray(last.point_data["velocity"], float)[:, :2], axis=1)
            series = read_array(work / "runout" / f"sph_{law}" / "series.csv")
            case = json.loads((work / "runout" / f"sph_{law}" / "case.json").read_text())
            rows.append({
                "rheology": law, "particles": rec["particles"], "dx_m": rec["dx"], "perturbation_seed": seed,
                "viscosity_cap_Pa_s": scene["runout"]["viscosity_cap"], "p_min_Pa": rec["pressure_floor_Pa"],
                "attempts": len(m["attempts"]), "bed_end_x_m": m["bed_end_x"],
                "stop_reason": m["stop_reason"], "t_end_s": m["t_end"], "wall_time_s": wall,
                "front_initial_x_m": m["front_initial"], "front_final_x_m": m["front_final"],
                "front_mass_fraction": m["front_mass_fraction"], "runout_m": m["runout"],
                "front_farthest_final_x_m": m["front_farthest_final"],
                "runout_farthest_particle_m": abs(m["front_farthest_final"] - m["front_initial"]),
                "x_percentiles_m": {str(p): float(np.percentile(x, p)) for p in PERCENTILES},
                "slope_foot_x_m": foot,
                "max_deposit_thickness_m": float(dep[:, 3].max()),
                "removed_particles": m["removed_particles"], "wall_corrections": m["wall_corrections"],
                "bed_friction_angle_deg": rec.get("bed_friction_angle_deg"),
                "density_ratio_min": m.get("density_ratio_min"), "density_floor_hits": m.get("density_floor_hits"),
                "peak_ke_J_per_m": m["peak_ke"], "final_ke_J_per_m": m["final_ke"],
                **deposit_state(np.asarray(last.points, float)[:, :2], v, series,
                                2 * float(case.get("h_factor", 1.5)) * rec["dx"], m["front_initial"],
                                m["front_mass_fraction"], case["output"]["front_direction"]),
            })
            print(json.dumps(rows[-1]), flush=True)
    return rows


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
