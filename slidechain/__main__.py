"""One command line for every rule: ``python -m slidechain RULE ARG ... [--OPTION VALUE]``.

Each Snakemake rule calls the entry of the same name; the entries live in their stage's package
(``slidechain/<stage>/__init__.py``) and take typed arguments. The arguments are read from the
entry's signature: a parameter without a default is positional, one with a default is an option
(``--name``; a ``bool`` one is a flag), ``list[Path]`` takes the remaining words. Errors a user can
act on (a bad scene, a damaged or missing file, a solver that failed) are one line on stderr,
``RULE: message``, exit status 1; usage errors exit 2.
"""
from __future__ import annotations

import argparse
import importlib
import inspect
import sys
from pathlib import Path
from typing import Callable

# entry -> package that defines it (imported only when called: a plot entry loads matplotlib,
# a mesh entry does not)
ENTRIES = {
    "check_scene": "slidechain.core.scene",
    "resume": "slidechain.core.resume",
    "mesh_slope": "slidechain.mesh",
    "plot_mesh": "slidechain.mesh",
    "solve_richards": "slidechain.infiltration",
    "plot_infiltration": "slidechain.infiltration",
    "solve_ssr_dry": "slidechain.stability",
    "solve_ssr": "slidechain.stability",
    "trace_slip_surface": "slidechain.stability",
    "plot_stability": "slidechain.stability",
    "plot_slip_surface": "slidechain.stability",
    "prepare_runout": "slidechain.runout",
    "run_sph": "slidechain.runout",
    "run_interfoam": "slidechain.runout.interfoam",
    "compare_runout": "slidechain.runout",
    "plot_runout": "slidechain.runout",
    "write_report": "slidechain.report",
    "headline": "slidechain.report",
    "sweep_report": "slidechain.report",
}


def entry(name: str) -> Callable[..., int]:
    return getattr(importlib.import_module(ENTRIES[name]), name)


def _parser(name: str, fn: Callable[..., int]) -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog=f"python -m slidechain {name}",
                                 description=(fn.__doc__ or "").strip().splitlines()[0] if fn.__doc__ else None)
    for p in inspect.signature(fn).parameters.values():
        kind = {"Path": Path, "float": float, "int": int, "str": str}.get(str(p.annotation).split(" |")[0])
        if str(p.annotation).startswith("list"):
            ap.add_argument(p.name, nargs="*", type=Path)
        elif p.default is inspect.Parameter.empty:
            ap.add_argument(p.name, type=kind)
        elif str(p.annotation) == "bool":
            ap.add_argument(f"--{p.name}", action="store_true")
        else:
            ap.add_argument(f"--{p.name}", type=kind, default=p.default)
    return ap


def run(name: str, argv: list[str]) -> int:
    """Parse ``argv`` for entry ``name`` and call it; user-facing errors are one stderr line."""
    from slidechain.core.integrity import describe
    from slidechain.core.scene import SceneError

    fn = entry(name)
    args = vars(_parser(name, fn).parse_args(argv))
    try:
        return fn(**args)
    except OSError as exc:
        print(f"{name}: {describe(exc)}", file=sys.stderr)
    except (RuntimeError, ValueError) as exc:   # DamagedFile, FoamError, solver failures
        # a SceneError names its file and key already
        print(exc if isinstance(exc, SceneError) else f"{name}: {exc}", file=sys.stderr)
    return 1


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if not argv or argv[0] not in ENTRIES:
        print("usage: python -m slidechain RULE [ARG ...]; RULE is one of:\n  "
              + "\n  ".join(ENTRIES), file=sys.stderr)
        return 2
    return run(argv[0], argv[1:])


if __name__ == "__main__":
    sys.exit(main())
