"""What is written is complete, what is read is what was written, and a failed write is one line.

- :func:`atomic_path` / :func:`write_text_atomic`: a file is written under a temporary name in
  its own folder and renamed over the final name only when complete (a kill or a full disk
  leaves the old file or none, never half of one).
- :func:`record` / :func:`check`: a file's size and SHA-256, stored by the stage that wrote it
  (``mesh/summary.json`` for ``mesh.msh``, ``infiltration/fields.json`` for each
  ``fields_<t>.vtu``) and compared by every reader (:class:`DamagedFile`, one line).
- :func:`sweep_damaged`: called by the Snakefile before Snakemake plans: a recorded file whose
  size or checksum no longer matches (truncated, overwritten) is removed together with the
  output that records it, so Snakemake sees that output missing and redoes the step that wrote
  it, and the steps after it.
- :func:`check_writable`: results/, logs/ and benchmarks/ can be written, before anything runs.
- :func:`entry`: a stage's ``main`` with an ``OSError`` (full disk, read-only folder) printed as
  one line naming the file, exit status 1, no traceback.

Nothing runs at import.
"""
from __future__ import annotations

import contextlib
import errno
import hashlib
import json
import os
import tempfile
from pathlib import Path
from typing import Iterator


class DamagedFile(RuntimeError):
    """A file that does not match the record written with it; the message is one line."""


@contextlib.contextmanager
def atomic_path(path: str | Path, suffix: str = ".tmp") -> Iterator[Path]:
    """A temporary path beside ``path`` to write to (ending in ``suffix``: tools that choose
    the format by the extension need the real one); renamed to ``path`` when the block ends
    without an exception, removed otherwise."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=suffix, dir=path.parent)
    os.close(fd)
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(tmp, 0o666 & ~mask)   # mkstemp's 0600 would outlive the rename
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError) and not exc.filename:
            exc.filename = str(path)   # a failed write or flush names no file itself
        raise


def write_text_atomic(path: str | Path, text: str) -> None:
    """Write text to ``path`` through a temporary name, flushed to disk before the rename."""
    with atomic_path(path) as tmp:
        with open(tmp, "w") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())


def sha256(path: str | Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def record(path: str | Path) -> dict:
    """{"bytes": size, "sha256": hex} of a file just written."""
    path = Path(path)
    return {"bytes": path.stat().st_size, "sha256": sha256(path)}


def check(path: str | Path, rec: dict, writer: str) -> None:
    """Raise DamagedFile unless the file has the size and checksum of its record."""
    path = Path(path)
    if not path.is_file():
        raise DamagedFile(f"{path}: missing (written by {writer}); rerun make run, which redoes it")
    size = path.stat().st_size
    if size != rec["bytes"]:
        raise DamagedFile(f"{path}: {size} bytes, but {writer} wrote {rec['bytes']}: the file is "
                          "truncated or was overwritten; rerun make run, which redoes it")
    if sha256(path) != rec["sha256"]:
        raise DamagedFile(f"{path}: its SHA-256 differs from the one {writer} recorded: the file "
                          "was changed after it was written; rerun make run, which redoes it")


# ---- the records of each stage ----------------------------------------------------------------
def mesh_record(mesh_dir: Path) -> dict | None:
    """The record of mesh.msh in mesh/summary.json (None for a summary written before records)."""
    summary = json.loads((Path(mesh_dir) / "summary.json").read_text())
    return summary.get("files", {}).get("mesh.msh")


def check_mesh(mesh_dir: str | Path) -> Path:
    """mesh/mesh.msh, checked against mesh/summary.json; returns its path."""
    mesh_dir = Path(mesh_dir)
    try:
        rec = mesh_record(mesh_dir)
    except (OSError, ValueError):
        raise DamagedFile(f"{mesh_dir / 'summary.json'}: missing or not JSON (written by the mesh "
                          "stage with mesh.msh); rerun make run, which redoes it") from None
    if rec is None:
        raise DamagedFile(f"{mesh_dir / 'summary.json'}: records no size or checksum of mesh.msh "
                          "(written by an older version); rerun make run, which redoes it")
    check(mesh_dir / "mesh.msh", rec, "the mesh stage")
    return mesh_dir / "mesh.msh"


def _recorded_files(scene_dir: Path) -> Iterator[tuple[Path, list[Path], dict | None]]:
    """(file, the outputs to remove when it is damaged, its record) of a scene's results: the
    output holding the record, and the stage's summary.json, which is a target of every run
    (Snakemake does not redo a step for a missing intermediate output alone)."""
    summary = scene_dir / "mesh" / "summary.json"
    if summary.exists():
        try:
            rec = json.loads(summary.read_text()).get("files", {}).get("mesh.msh")
        except ValueError:
            rec = None
        yield scene_dir / "mesh" / "mesh.msh", [summary], rec
    manifest = scene_dir / "infiltration" / "fields.json"
    if manifest.exists():
        outputs = [manifest, manifest.with_name("summary.json")]
        try:
            m = json.loads(manifest.read_text())
            recs = m.get("records") or [None] * len(m["files"])
            items = list(zip(m["files"], recs))
        except (ValueError, KeyError, TypeError):
            items = [("fields.json", None)]
        for name, rec in items:
            yield manifest.parent / name, outputs, rec


def sweep_damaged(results: str | Path, scenes: list[str], dry_run: bool = False) -> list[str]:
    """Find recorded files of the scenes that no longer match their record; unless ``dry_run``,
    remove the file and the outputs that record it (Snakemake then redoes that step and what
    follows). Returns one line per damaged file."""
    lines = []
    for scene in scenes:
        for path, outputs, rec in _recorded_files(Path(results) / scene):
            if rec is None:
                damaged = f"{outputs[0]}: not readable or no record of {path.name}"
            else:
                try:
                    check(path, rec, "its stage")
                    continue
                except DamagedFile as exc:
                    damaged = str(exc).split(";")[0]
            if dry_run:
                lines.append(f"{damaged}: a run redoes the step that wrote it")
                continue
            for p in outputs:
                p.unlink(missing_ok=True)
            if path not in outputs:
                path.unlink(missing_ok=True)
            lines.append(f"{damaged}: removed with {', '.join(str(p) for p in outputs)}, so the "
                         "step that wrote it is redone")
    return lines


# ---- writing at all ---------------------------------------------------------------------------
def check_writable(root: str | Path, folders: tuple[str, ...] = ("results", "logs", "benchmarks")) -> None:
    """Raise RuntimeError (one line) unless each folder under root can be created and written."""
    for name in folders:
        d = Path(root) / name
        try:
            d.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryFile(dir=d) as fh:
                fh.write(b"x")
        except OSError as exc:
            raise RuntimeError(f"{d}: cannot write there ({exc.strerror or exc}): the workflow "
                               f"writes its files under {name}/; make it a writable folder") from None


def describe(exc: OSError) -> str:
    """One line for an OSError: the file, what happened, what to do."""
    where = exc.filename or "(a file)"
    what = exc.strerror or str(exc)
    hint = {errno.ENOSPC: "the disk is full: free space, then make run continues",
            errno.EDQUOT: "the disk quota is used up: free space, then make run continues",
            errno.EROFS: "the file system is read-only",
            errno.EACCES: "no permission to write there"}.get(exc.errno, "")
    return f"{where}: {what}" + (f" ({hint})" if hint else "")
