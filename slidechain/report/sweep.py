"""The report of a parameter sweep: failure time, F_S minimum and runout against the swept value.

Inputs: the ``sweep`` block of the base scene (key, values, label) and the ``report/summary.json``
of each variant scene (slidechain/report/summary.py), in the order of the values. Outputs in OUTDIR:
``sweep.json`` (one row per value: variant, status, failure time, F_S at t = 0 and its minimum,
runout L and peak kinetic energy per solver and rheology), ``sweep.csv`` (the same, flat) and
``sweep.png`` (failure time, F_S minimum and runout against the value).

Entry: ``python -m slidechain sweep_report SWEEP_JSON OUTDIR SUMMARY.json [SUMMARY.json ...]`` where
SWEEP_JSON is the scene's ``sweep`` block as a JSON string.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path


def rows_of(sweep: dict, summaries: list[dict]) -> list[dict]:
    rows = []
    for value, s in zip(sweep["values"], summaries):
        fs = s.get("fs") or {}
        row = {"value": value, "scene": s["scene"], "status": s["status"],
               "failure_time_s": s.get("failure_time_s"),
               "fs_initial": fs.get("fs_initial"), "fs_min": fs.get("fs_min"),
               "fs_min_time_s": fs.get("fs_min_time_s"),
               "failed_area_m2": (s.get("failed_mass") or {}).get("area_m2")}
        for r in s.get("runout") or []:
            if r.get("status") != "ok":
                continue
            tag = f"{r['solver']}_{r['rheology']}"
            row[f"runout_L_m_{tag}"] = r.get("runout_L_m")
            row[f"peak_ke_J_per_m_{tag}"] = r.get("peak_ke_J_per_m")
        rows.append(row)
    return rows


def plot(sweep: dict, rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    label = sweep.get("label") or sweep["key"]
    x = [r["value"] for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    tf = [r["failure_time_s"] / 3600.0 if r["failure_time_s"] is not None else float("nan") for r in rows]
    axes[0].plot(x, tf, "o-")
    t_end = max([t for t in tf if t == t] or [1.0])
    for xi, r in zip(x, rows):
        if r["failure_time_s"] is None:
            axes[0].plot([xi], [0.02 * t_end], "kx")
            axes[0].annotate("no failure", (xi, 0.05 * t_end), fontsize=8, rotation=90, va="bottom", ha="center")
    axes[0].set_ylabel("failure time after t = 0 (h)")
    axes[0].set_ylim(bottom=0)
    axes[1].plot(x, [r["fs_min"] for r in rows], "o-", label="F_S minimum")
    axes[1].plot(x, [r["fs_initial"] for r in rows], "s--", label="F_S at t = 0")
    axes[1].axhline(1.0, color="k", lw=0.8)
    axes[1].set_ylabel("factor of safety (-)")
    axes[1].legend(fontsize=8)
    keys = sorted({k for r in rows for k in r if k.startswith("runout_L_m_")})
    for k in keys:
        axes[2].plot(x, [r.get(k, float("nan")) for r in rows], "o-", label=k[len("runout_L_m_"):])
    axes[2].set_ylabel("runout L (m)")
    if keys:
        axes[2].legend(fontsize=7)
    else:
        axes[2].text(0.5, 0.5, "no runout (no failure)", transform=axes[2].transAxes, ha="center")
    pad = 0.05 * (max(x) - min(x))
    for ax in axes:
        ax.set_xlabel(label)
        ax.set_xlim(min(x) - pad, max(x) + pad)
    fig.suptitle(f"sweep of {sweep['key']} ({len(rows)} values)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write(sweep: dict, summaries: list[Path], outdir: Path) -> list[dict]:
    outdir.mkdir(parents=True, exist_ok=True)
    rows = rows_of(sweep, [json.loads(Path(p).read_text()) for p in summaries])
    (outdir / "sweep.json").write_text(json.dumps({"sweep": sweep, "rows": rows}, indent=2) + "\n")
    fields = list(dict.fromkeys(k for r in rows for k in r))
    with open(outdir / "sweep.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    plot(sweep, rows, outdir / "sweep.png")
    return rows
