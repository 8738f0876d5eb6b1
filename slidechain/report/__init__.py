"""What the user reads at the end: rules ``write_report`` (summary.md/.html/.json of a scene) and
``sweep_report``; ``headline`` prints the headline table of a finished run (``make run``)."""
from __future__ import annotations

from pathlib import Path


def write_report(scene: Path, scene_yaml: Path, results_dir: Path, report_dir: Path,
                 bench: list[Path]) -> int:
    """Gather every stage's outputs of one scene into its report."""
    from slidechain.core.scene import read_scene
    from slidechain.report.summary import headline_table, write

    rep = write(read_scene(scene), scene_yaml, results_dir, bench, report_dir)
    print(headline_table(rep)[0])
    return 0


def headline(scene_file: Path | None = None) -> int:
    """Print the headline table of the scene's finished run (default: the scene `make run` runs)."""
    from slidechain.report.summary import print_headline

    return print_headline(scene_file)


def sweep_report(sweep: str, outdir: Path, summaries: list[Path]) -> int:
    """Gather the summaries of a sweep's variants (SWEEP: the sweep's JSON, as a string)."""
    import json

    from slidechain.report.sweep import write

    spec = json.loads(sweep)
    if len(summaries) != len(spec["values"]):
        raise ValueError(f"{len(summaries)} summaries for {len(spec['values'])} values")
    for r in write(spec, summaries, outdir):
        ft = "no failure" if r["failure_time_s"] is None else f"failure at {r['failure_time_s'] / 3600:.2f} h"
        print(f"sweep: {spec['key']} = {r['value']:g} ({r['scene']}): {ft}, F_S min {r['fs_min']}")
    return 0
