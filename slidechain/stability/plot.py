"""Stability figure (reads results files only): F_S against time with the published failure
times marked (the seed paper's Figure 9). The slip surface and failed mass over the slope (its
Figure 8) are drawn with the SSR mechanism and Bishop's circle by slidechain/stability/plot_slip.py.

Inputs: ``scene.json``, ``stability/fs_vs_time.csv``, ``stability/failure.json``. Outputs:
``fs_vs_time.png``, ``stability.json``
(our failure time and its difference from each published one).
Entry: ``python -m slidechain plot_stability SCENE_JSON STABILITY_DIR REPORT_DIR``.
"""
from __future__ import annotations

import csv
import json
from pathlib import Path

from slidechain.core.plotstyle import use


def plot(scene: dict, st: Path, report: Path) -> None:
    """fs_vs_time.png and stability.json (the failure time against the reported ones) into REPORT."""
    report.mkdir(parents=True, exist_ok=True)
    with open(st / "fs_vs_time.csv") as fh:
        rows = list(csv.DictReader(fh))
    failure = json.loads((st / "failure.json").read_text())
    plt = use()
    fig, ax = plt.subplots(figsize=(7, 4))
    t = [float(r["t_s"]) / 60 for r in rows]
    ax.plot(t, [float(r["fs_ssr"]) for r in rows], "o-", label="SSR (FreeFEM)")
    tb = [(float(r["t_s"]) / 60, float(r["fs_bishop"])) for r in rows if r["fs_bishop"]]
    if tb:
        ax.plot(*zip(*tb), "s--", ms=4, label="Bishop simplified")
    ax.axhline(1.0, color="k", lw=0.8)
    for k, ref in enumerate(scene["stability"]["reported_failures"]):
        ax.axvline(ref["time"] / 60, ls=":", color=f"C{k + 2}", label=f"{ref['label']}")
    if failure.get("time") is not None and failure["status"] == "failed":
        ax.axvline(failure["time"] / 60, color="C3", lw=1.5, label="slidechain failure")
    for r in scene["rainfall"]:
        if r["intensity"] > 0:
            ax.axvspan(r["start"] / 60, r["end"] / 60, color="tab:blue", alpha=0.06)
    ax.set_xlabel("t (min); shaded: rainfall")
    ax.set_ylabel("factor of safety F_S (-)")
    ax.set_title(f"{scene['scene']['name']}: {failure['status']}"
                 + (f" - {failure.get('message')}" if failure.get("message") else ""))
    ax.legend(fontsize=8)
    fig.savefig(report / "fs_vs_time.png")
    plt.close(fig)

    out = {"status": failure["status"], "failure_time_s": failure.get("time"), "compare": []}
    if failure["status"] == "failed":
        onset = failure.get("rain_onset_s") or 0.0
        for ref in scene["stability"]["reported_failures"]:
            out["compare"].append({"label": ref["label"], "time_s": ref["time"],
                                   "difference_min": (failure["time"] - ref["time"]) / 60,
                                   "after_onset_min": (ref["time"] - onset) / 60})
    (report / "stability.json").write_text(json.dumps(out, indent=2) + "\n")
