"""Shared test setup: the tools' environment, and tool requirements that skip locally but fail
in CI (CI=true): a test that claims to run a solver must never pass silently without it."""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from scripts.toolenv import apply_env  # noqa: E402

apply_env()
IN_CI = os.environ.get("CI", "").lower() == "true"


def require(tool: str) -> str:
    """Path of an executable; skip the test when it is missing, except under CI=true."""
    path = shutil.which(tool)
    if path is None:
        if IN_CI:
            pytest.fail(f"{tool} is required in CI but not found on PATH")
        pytest.skip(f"{tool} not installed")
    return path


@pytest.fixture
def freefem() -> str:
    return require("FreeFem++-nw")
