"""Prepare and run an interFoam case from the pristine template in openfoam_case/template.

The template is copied (never edited in place) and its entries are set with foamDictionary,
the way OpenFOAM users change a case. ``prepare`` writes the case; ``run`` runs blockMesh,
setFields and interFoam with one log per tool, and raises FoamError (with the log tail) when
a tool fails or the solution holds NaN.
"""
from __future__ import annotations

import os
import shutil
from pathlib import Path

from slidechain.core import tools
from slidechain.core.tools import ROOT
TEMPLATE = ROOT / "openfoam_case" / "template"
LIBRARY = ROOT / "build" / "openfoam" / "libslidechainRheology.so"


class FoamError(RuntimeError):
    """An OpenFOAM tool failed; the message carries the tool, the case and the log tail."""


def foam_env() -> dict[str, str]:
    env = dict(os.environ)
    env.setdefault("WM_PROJECT_DIR", "/usr/share/openfoam")
    return env


def set_entry(case: Path, dictionary: str, entry: str, value: str) -> None:
    """``foamDictionary -entry ENTRY -set VALUE`` on one of the case's dictionaries."""
    r = tools.run_tool(["foamDictionary", "-case", case, "-entry", entry, "-set", value, case / dictionary],
                       env=foam_env())
    if r.returncode != 0:
        raise FoamError(f"foamDictionary {dictionary}/{entry} = {value}: {r.stdout[-800:]}")


def prepare(case: Path, settings: dict[str, dict[str, str]]) -> Path:
    """Copy the template to ``case`` (which must not exist) and apply
    ``settings = {dictionary path: {entry: value}}``; the rheology library path is set too."""
    if case.exists():
        shutil.rmtree(case)
    shutil.copytree(TEMPLATE, case)
    shutil.copytree(case / "0.orig", case / "0")
    set_entry(case, "system/controlDict", "libs", f'("{LIBRARY}")')
    for dictionary, entries in settings.items():
        for entry, value in entries.items():
            set_entry(case, dictionary, entry, value)
    (case / "case.foam").touch()
    return case


def run_foam(case: Path, tool: str, *args: str) -> None:
    """Run an OpenFOAM utility or solver on the case; log.<tool> in the case; FoamError on a
    non-zero exit, FOAM FATAL or a NaN in the solver's time loop."""
    r = tools.run_tool([tool, "-case", case, *args], log=case / f"log.{tool}", env=foam_env())
    text = r.stdout
    if r.returncode != 0 or "FOAM FATAL" in text:
        raise FoamError(f"{tool} failed in {case} (exit {r.returncode}):\n{text[-2000:]}")
    if tool == "interFoam" and ("nan" in text.split("Starting time loop")[-1].lower()):
        raise FoamError(f"interFoam produced NaN in {case}:\n{text[-2000:]}")


def run(case: Path) -> None:
    """blockMesh, setFields, interFoam in the case folder."""
    if not LIBRARY.exists():
        raise FoamError(f"{LIBRARY} is missing: run `make setup` (tools/build_openfoam_lib.sh)")
    for tool in ("blockMesh", "setFields", "interFoam"):
        run_foam(case, tool)


def time_dirs(case: Path) -> list[str]:
    """Names of the case's time folders, in time order (0 excluded)."""
    out = []
    for d in case.iterdir():
        try:
            t = float(d.name)
        except ValueError:
            continue
        if d.is_dir() and t > 0:
            out.append((t, d.name))
    return [name for _, name in sorted(out)]
