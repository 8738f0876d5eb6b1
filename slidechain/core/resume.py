"""`make run` after an interruption: remove a Snakemake lock that no running Snakemake holds.

Snakemake locks its working folder (``.snakemake/locks/``) while it runs and removes the lock
when it ends, also after Ctrl-C; a run killed outright (SIGKILL, a lost session, a power cut)
leaves the lock, and the next run stops with a LockException. The lock files name no process,
so a lock is taken as stale when no live process runs Snakemake in this folder (a process
whose command line names snakemake and whose working folder is this one); then the lock is
removed, as ``snakemake --unlock`` does. A lock held by a live Snakemake is left alone (that
run stops with its LockException, as it should). The Makefile runs this before
``snakemake --rerun-incomplete``, which redoes the jobs an interruption left incomplete.

Entry: ``python -m slidechain resume [--workdir FOLDER]`` (default: the current folder).
"""
from __future__ import annotations

import os
import sys
from pathlib import Path


def snakemake_pids(workdir: str | Path, proc: Path = Path("/proc")) -> list[int]:
    """Live processes other than this one running Snakemake with ``workdir`` as working folder."""
    workdir = os.path.realpath(workdir)
    found = []
    for d in proc.iterdir():
        if not d.name.isdigit() or int(d.name) == os.getpid():
            continue
        try:
            argv = (d / "cmdline").read_bytes().split(b"\0")
            cwd = os.readlink(d / "cwd")
        except OSError:   # gone meanwhile, or not ours to read
            continue
        if cwd == workdir and any(b"snakemake" in Path(a.decode(errors="replace")).name.encode()
                                  for a in argv[:3] if a):
            found.append(int(d.name))
    return sorted(found)


def unlock_if_stale(workdir: str | Path = ".") -> str | None:
    """Remove the locks of ``workdir/.snakemake/locks`` when no Snakemake runs there; returns
    what was done, in one line (None when there was no lock)."""
    locks = sorted((Path(workdir) / ".snakemake" / "locks").glob("*.lock"))
    if not locks:
        return None
    pids = snakemake_pids(workdir)
    if pids:
        return (f"{Path(workdir).resolve()}: Snakemake is running here (pid "
                f"{', '.join(map(str, pids))}): its lock is left alone")
    for lock in locks:
        lock.unlink(missing_ok=True)
    return (f"{Path(workdir).resolve()}: removed the lock of an interrupted run (no Snakemake "
            "runs here); its unfinished jobs are redone")


def resume(workdir: Path = Path(".")) -> int:
    """Remove a Snakemake lock that no running Snakemake holds (``make run`` after an interruption)."""
    line = unlock_if_stale(workdir)
    if line:
        print(line, file=sys.stderr)
    return 0
