"""Why the Park scene (config/scenes/park.yaml) does not fail: a sensitivity study (not a test).

The seed paper reports F_S < 1 at t = 325 min for Park's slope (c' = 0, phi' = 33.6 deg sand,
K_s = 1.3e-4 m/s, 30 mm/h rain, a free-draining 5 cm crushed-stone layer, "maximum saturation
about 99.5 %", i.e. no water table). This script runs the real infiltration stage (gmsh +
FreeFEM, through the workflow) for variants of the Park scene and evaluates the Bishop
simplified F (slidechain/stability/bishop.py, on the same unit weights and effective pore pressures as the
SSR) every 20 minutes of rain:

- slope angle beta (the paper gives no geometry): 32 deg (default), 40, 44;
- the effective-stress law in suction (``stability.suction_stress``): chi = S_e (default),
  chi = S, chi = 0;
- the stone layer's floor: free drainage (default) or sealed (no flow).

It writes benchmarks/results/park_failure_study.csv (variant, t, Bishop F, max psi, max S)
and .json (per variant: initial F, minimum F and when, F < 1 or not, wall times).

    .venv/bin/python benchmarks/park_failure_study.py [--variants NAME ...]
"""
from __future__ import annotations

import argparse
import copy
import csv
import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from slidechain.core import scene as sc  # noqa: E402
from slidechain.stability import ssr as st  # noqa: E402
from slidechain.stability import input as si  # noqa: E402
from slidechain.core.fields import Snapshots  # noqa: E402

OUT = ROOT / "benchmarks" / "results"
# name: (beta deg, suction_stress, drain condition)
VARIANTS = {
    "b32_Se_drained": (32.0, "effective_saturation", "free_drainage"),
    "b32_S_drained": (32.0, "saturation", "free_drainage"),
    "b32_none_drained": (32.0, "none", "free_drainage"),
    "b40_S_drained": (40.0, "saturation", "free_drainage"),
    "b44_S_drained": (44.0, "saturation", "free_drainage"),
    "b32_Se_sealed": (32.0, "effective_saturation", "no_flow"),
}
TOE_X, HEIGHT = 0.5, 0.7   # the Park scene's toe and slope height (config/scenes/park.yaml)


def variant_scene(base: dict, name: str, beta: float, law: str, drain: str) -> dict:
    d = copy.deepcopy(base)
    d["scene"]["name"] = f"park_study_{name.lower()}"
    crest = TOE_X + HEIGHT / math.tan(math.radians(beta))
    d["section"]["surface"] = [[0.0, 0.15], [TOE_X, 0.15], [round(crest, 4), 0.85], [2.4, 0.85]]
    d.setdefault("stability", {})["suction_stress"] = law
    for b in d["boundaries"]:
        if b["name"] == "drain":
            b["condition"] = {"type": drain}
    d["stages"]["runout"] = False
    return d


def run_variant(name: str, base: dict, tmp: Path) -> tuple[list[dict], dict]:
    beta, law, drain = VARIANTS[name]
    scene_file = tmp / f"{name}.yaml"
    scene_file.write_text(yaml.safe_dump(variant_scene(base, name, beta, law, drain), sort_keys=False))
    scene = sc.load_scene(scene_file)
    sname = scene["scene"]["name"]
    target = f"results/{sname}/infiltration/summary.json"
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "snakemake", "-j1", target, "--config", f"scene_file={scene_file}"],
                          cwd=ROOT, capture_output=True, text=True)
    wall_inf = time.perf_counter() - t0
    if proc.returncode != 0:
        raise RuntimeError(f"{name}: infiltration failed:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    mesh = ROOT / "results" / sname / "mesh"
    tags = json.loads((mesh / "tags.json").read_text())
    snaps = Snapshots(ROOT / "results" / sname / "infiltration")
    onset = min(r["start"] for r in scene["rainfall"])
    times = [0.0] + list(np.arange(onset, scene["time"]["end"] + 1.0, 1200.0))
    rows, t_bishop = [], 0.0
    for t in times:
        f = snaps.at(float(t))
        field = si.wet_field(scene, tags, mesh / "mesh.msh", tmp / f"{name}_{t:.0f}.txt", f["psi"], f["theta"])
        data = np.loadtxt(field, skiprows=1)
        b = st.bishop_for_scene(scene, data[:, :2], data[:, 2], data[:, 3])
        t_bishop += b["wall_s"]
        rows.append({"variant": name, "beta_deg": beta, "suction_stress": law, "drain": drain,
                     "t_s": float(t), "minutes_after_rain_onset": (float(t) - onset) / 60.0,
                     "bishop_F": round(b["factor_of_safety"], 4),
                     "max_psi_m": round(float(np.max(f["psi"])), 4),
                     "max_S": round(float(np.max(f["S"])), 4)})
    fs = [r["bishop_F"] for r in rows]
    k = int(np.argmin(fs))
    summ = {"beta_deg": beta, "suction_stress": law, "drain": drain, "F_initial": fs[0],
            "F_min": fs[k], "F_min_minutes_after_onset": rows[k]["minutes_after_rain_onset"],
            "fails": bool(min(fs) < 1.0), "max_psi_m": max(r["max_psi_m"] for r in rows),
            "infiltration_wall_s": round(wall_inf, 1), "bishop_wall_s": round(t_bishop, 1)}
    return rows, summ


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", nargs="*", default=list(VARIANTS), choices=list(VARIANTS))
    args = ap.parse_args()
    base = yaml.safe_load((ROOT / "config" / "scenes" / "park.yaml").read_text())
    all_rows, summary = [], {}
    with tempfile.TemporaryDirectory() as td:
        for name in args.variants:
            rows, s = run_variant(name, base, Path(td))
            all_rows += rows
            summary[name] = s
            print(f"{name}: F {s['F_initial']:.3f} at t = 0, min {s['F_min']:.3f} at "
                  f"{s['F_min_minutes_after_onset']:.0f} min after rain onset, max psi {s['max_psi_m']:.3f} m, "
                  f"{'FAILS' if s['fails'] else 'no failure'}", flush=True)
    OUT.mkdir(parents=True, exist_ok=True)
    with (OUT / "park_failure_study.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(all_rows[0]))
        w.writeheader()
        w.writerows(all_rows)
    (OUT / "park_failure_study.json").write_text(json.dumps(
        {"method": "infiltration stage (FreeFEM) + Bishop simplified circular search on the SSR's "
                   "unit weight and effective pore pressure; every 20 min of rain",
         "variants": summary}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
