"""The external tools: their environment and the one way they are run.

``tools.env`` at the repository root is the single place the tools' variables are defined
(FreeFEM plugin path, OpenFOAM project dir, threads); ``apply_env`` sets them in ``os.environ``.
The Makefile includes the same file.

``run_tool`` runs one solver (FreeFEM, the SPH binary, an OpenFOAM utility) with its output
streamed, line by line as it comes, into its log file and to a callback (progress lines), so a
long run can be followed and a killed one leaves its log.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import threading
from pathlib import Path
from typing import Callable, Mapping, Sequence

ROOT = Path(__file__).resolve().parents[2]  # the repository
FREEFEM = "FreeFem++-nw"   # FreeFEM without graphics (Debian's freefem++ package)


def read_env(path: Path = ROOT / "tools.env") -> dict[str, str]:
    """Return the KEY=VALUE pairs of ``tools.env`` with ``{ROOT}`` expanded."""
    env: dict[str, str] = {}
    for raw in path.read_text().splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        key, _, value = line.partition("=")
        env[key.strip()] = value.strip().replace("{ROOT}", str(ROOT))
    return env


def apply_env() -> dict[str, str]:
    """Set the tools' variables in ``os.environ`` (without overriding the user's) and return them."""
    env = read_env()
    for key, value in env.items():
        os.environ.setdefault(key, value)
    return env


def freefem_available() -> bool:
    """True when the FreeFEM binary is on PATH."""
    return shutil.which(FREEFEM) is not None


def run_tool(cmd: Sequence[str], *, log: Path | None = None, on_line: Callable[[str], None] | None = None,
             env: Mapping[str, str] | None = None, timeout: float | None = None) -> subprocess.CompletedProcess:
    """Run ``cmd`` with stdout and stderr merged. The log file (when given) gets the command line,
    then each output line as it comes (flushed); ``on_line`` is called with each line. Returns the
    completed process with the whole output as ``stdout``; its exit status is the caller's to
    judge. Past ``timeout`` seconds the tool is killed and ``subprocess.TimeoutExpired`` raised;
    any error while reading (a full disk, Ctrl-C) kills it too: a tool is never left blocked on a
    pipe nobody reads."""
    cmd = [str(c) for c in cmd]
    lines: list[str] = []
    fh = open(log, "w") if log is not None else None
    try:
        if fh:
            fh.write(" ".join(cmd) + "\n")
        with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, bufsize=1,
                              stdin=subprocess.DEVNULL, env=dict(env) if env is not None else None) as p:
            timed_out = threading.Event()

            def kill() -> None:
                timed_out.set()
                p.kill()

            timer = threading.Timer(timeout, kill) if timeout else None
            if timer:
                timer.start()
            try:
                for line in p.stdout:
                    lines.append(line)
                    if fh:
                        fh.write(line)
                        fh.flush()
                    if on_line is not None:
                        on_line(line)
            except BaseException:
                p.kill()
                raise
            finally:
                if timer:
                    timer.cancel()
        if timed_out.is_set():
            raise subprocess.TimeoutExpired(cmd, timeout, "".join(lines))
    finally:
        if fh:
            fh.close()
    return subprocess.CompletedProcess(cmd, p.returncode, "".join(lines), "")
