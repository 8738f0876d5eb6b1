"""The SLURM profile (profiles/slurm/config.yaml, snakemake-executor-plugin-slurm) plans the wet
test slope: a dry run through the real Snakemake with the real executor plugin (issue 13)."""
from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_slurm_profile_dry_run_plans_the_chain():
    env = {k: v for k, v in os.environ.items() if not k.startswith("SLIDECHAIN_")
           and k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES")}
    proc = subprocess.run([str(ROOT / ".venv" / "bin" / "snakemake"), "-n", "--forceall", "--profile", "profiles/slurm",
                           "--config", "scene_file=tests/data/wet_slope.yaml"],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out[-3000:]
    assert "Using profile profiles/slurm" in out
    # the per-rule resources of the profile reach the jobs (solve_ssr: 2000 MB, 60 min)
    block = out[out.index("rule solve_ssr:"):]
    block = block[:block.index("\n\n") if "\n\n" in block else len(block)]
    assert re.search(r"mem_mb=2000\b", block) and re.search(r"runtime=60\b", block), block
    assert "This was a dry-run" in out


def test_rules_that_run_two_processes_declare_threads():
    """solve_ssr runs two SSR processes (slidechain/stability/fs_time.WORKERS), run_sph two OpenMP threads."""
    from slidechain.stability import fs_time

    text = {p.name: p.read_text() for p in (ROOT / "workflow" / "rules").glob("*.smk")}
    for smk, rule in (("stability.smk", "solve_ssr"), ("runout.smk", "run_sph")):
        body = text[smk].split(f"rule {rule}:", 1)[1].split("\nrule ", 1)[0]
        m = re.search(r"^\s+threads:\s*(\d+)", body, re.M)
        assert m and int(m.group(1)) == 2, rule
    assert fs_time.WORKERS == 2
