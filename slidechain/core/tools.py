"""The tools' environment (FreeFEM plugin path, OpenFOAM project dir, threads).

Reads ``tools.env`` at the repository root, the single place these variables are defined, and
applies them to ``os.environ`` (or returns them). Used by the Snakefile and the tests; the
Makefile includes the same file.
"""
from __future__ import annotations

import os
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]  # the repository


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
