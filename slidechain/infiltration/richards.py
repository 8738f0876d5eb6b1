"""Run ``freefem/richards.edp`` and read what it writes.

Inputs: a mesh (MSH 2.2), the input file of :mod:`slidechain.infiltration.input`, an output folder.
Outputs read back: ``summary.json``, ``mass_balance.csv``, ``sensors.csv``, ``fields_<t>.vtu``
and (with ``csv=True``) ``fields_<t>.csv``. Nothing runs at import.
"""
from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np

from slidechain.core.tables import read_columns
from slidechain.core.tools import ROOT  # noqa: E402
SCRIPT = ROOT / "freefem" / "richards.edp"


def run_richards(mesh: Path, input_file: Path, outdir: Path, *, csv_fields: bool = False,
                 verbose: int = 1, timeout: float | None = None,
                 extra_args: tuple[str, ...] = (), stream_log: Path | None = None,
                 on_line=None) -> subprocess.CompletedProcess:
    """Run the solver; returns the completed process (its return code is not checked here).
    ``extra_args``: further ``-rich.*`` flags (tests: ``("-rich.release", "0")``). With
    ``stream_log``, the solver's output goes into that file as it runs (and to ``on_line``, a
    callable taking each line), not only at the end."""
    from slidechain.core.tools import FREEFEM, apply_env, run_tool

    apply_env()
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    for stale in ("summary.json", "failure.json"):
        (outdir / stale).unlink(missing_ok=True)
    cmd = [FREEFEM, "-nw", "-ne", str(SCRIPT), "-rich.mesh", str(mesh), "-rich.in", str(input_file),
           "-rich.out", str(outdir), "-rich.csv", "1" if csv_fields else "0", "-rich.verbose", str(verbose), *extra_args]
    return run_tool(cmd, log=stream_log, on_line=on_line, timeout=timeout)


def read_summary(outdir: Path) -> dict:
    return json.loads((Path(outdir) / "summary.json").read_text())


def read_nodal_csv(outdir: Path, t: float) -> dict[str, np.ndarray]:
    return read_columns(Path(outdir) / f"fields_{round(t)}.csv")


def read_vtu(outdir: Path, t: float):
    """The fields at output time ``t`` as a meshio mesh (triangles only; boundary lines dropped)."""
    import meshio

    m = meshio.read(Path(outdir) / f"fields_{round(t)}.vtu")
    return m
