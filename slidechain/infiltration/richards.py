"""Run ``freefem/richards.edp`` and read what it writes.

Inputs: a mesh (MSH 2.2), the input file of :mod:`slidechain.infiltration.input`, an output folder.
Outputs read back: ``summary.json``, ``mass_balance.csv``, ``sensors.csv``, ``fields_<t>.vtu``
and (with ``csv=True``) ``fields_<t>.csv``. Nothing runs at import.
"""
from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np

from slidechain.core.tools import ROOT  # noqa: E402
SCRIPT = ROOT / "freefem" / "richards.edp"
FREEFEM = "FreeFem++-nw"


def freefem_available() -> bool:
    return shutil.which(FREEFEM) is not None


def run_richards(mesh: Path, input_file: Path, outdir: Path, *, csv_fields: bool = False,
                 verbose: int = 1, timeout: float | None = None,
                 extra_args: tuple[str, ...] = (), stream_log: Path | None = None,
                 on_line=None) -> subprocess.CompletedProcess:
    """Run the solver; returns the completed process (its return code is not checked here).
    ``extra_args``: further ``-rich.*`` flags (tests: ``("-rich.release", "0")``). With
    ``stream_log``, the solver's output goes into that file as it runs (and to ``on_line``, a
    callable taking each line), not only at the end."""
    from slidechain.core.tools import apply_env

    apply_env()
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    for stale in ("summary.json", "failure.json"):
        (outdir / stale).unlink(missing_ok=True)
    cmd = [FREEFEM, "-nw", "-ne", str(SCRIPT), "-rich.mesh", str(mesh), "-rich.in", str(input_file),
           "-rich.out", str(outdir), "-rich.csv", "1" if csv_fields else "0", "-rich.verbose", str(verbose), *extra_args]
    if stream_log is None:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, env=os.environ.copy())
    lines: list[str] = []
    with open(stream_log, "w") as log, subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                                         text=True, bufsize=1, env=os.environ.copy()) as p:
        try:
            for line in p.stdout:
                log.write(line)
                log.flush()
                lines.append(line)
                if on_line is not None:
                    on_line(line)
        except BaseException:   # a full disk, Ctrl-C: never leave the solver blocked on its pipe
            p.kill()
            raise
    return subprocess.CompletedProcess(cmd, p.returncode, "".join(lines), "")


def read_summary(outdir: Path) -> dict:
    return json.loads((Path(outdir) / "summary.json").read_text())


def read_csv(path: Path) -> dict[str, np.ndarray]:
    """Columns of a numeric CSV with a header line, as float arrays."""
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    head, body = rows[0], rows[1:]
    data = np.array([[float(v) for v in r] for r in body]) if body else np.zeros((0, len(head)))
    return {name: data[:, j] for j, name in enumerate(head)}


def read_nodal_csv(outdir: Path, t: float) -> dict[str, np.ndarray]:
    return read_csv(Path(outdir) / f"fields_{round(t)}.csv")


def read_vtu(outdir: Path, t: float):
    """The fields at output time ``t`` as a meshio mesh (triangles only; boundary lines dropped)."""
    import meshio

    m = meshio.read(Path(outdir) / f"fields_{round(t)}.vtu")
    return m
