"""The layout of the Python package (issue 16): each rule calls the entry of its own name through
the one command line, each stage package imports only the core and itself, and no helper is
defined twice.

Measured by reading the sources (ast) and the rule files; nothing runs a solver here."""
from __future__ import annotations

import ast
import collections
import inspect
import re
from pathlib import Path

import pytest

from conftest import ROOT
from slidechain import __main__ as cli

PKG = ROOT / "slidechain"
STAGES = ("mesh", "infiltration", "stability", "runout", "report")
# Stage -> other stages it may import, and why. Everything else goes through slidechain/core.
ALLOWED = {
    "stability": {"mesh"},     # build_section_mesh: verification sections meshed by the mesh stage
    "report": {"runout"},      # the interFoam fields of the run, for the peak speed
}


def _rules() -> dict[str, str]:
    """rule name -> its shell command (the string literal after ``shell:``)."""
    out = {}
    for smk in sorted((ROOT / "workflow" / "rules").glob("*.smk")):
        for m in re.finditer(r"^rule (\w+):(.*?)(?=^rule |\Z)", smk.read_text(), re.M | re.S):
            shell = re.search(r"^\s+shell:\s*\n\s+\"([^\"]*)\"", m.group(2), re.M)
            out[m.group(1)] = shell.group(1) if shell else None
    return out


def test_every_rule_calls_the_entry_of_its_name():
    rules = _rules()
    assert len(rules) >= 15, rules
    for name, shell in rules.items():
        if name in ("all", "write_scene"):     # a target list; the scene written by the Snakefile
            continue
        assert shell is not None, f"rule {name}: no shell command"
        assert shell.startswith(f"{{PY}} -m slidechain {name} "), f"rule {name}: {shell}"
        assert name in cli.ENTRIES, name


@pytest.mark.parametrize("name", sorted(cli.ENTRIES))
def test_entry_is_named_after_itself_and_parses(name):
    fn = cli.entry(name)
    assert fn.__name__ == name and fn.__module__ == cli.ENTRIES[name]
    assert fn.__doc__, f"{name}: no docstring (it is the command's description)"
    ap = cli._parser(name, fn)
    positional = [p for p in inspect.signature(fn).parameters.values() if p.default is p.empty]
    assert len([a for a in ap._actions if not a.option_strings]) == len(positional)


def test_unknown_rule_is_a_usage_error(capsys):
    assert cli.main(["no_such_rule"]) == 2
    assert "mesh_slope" in capsys.readouterr().err


def _imports(path: Path) -> set[str]:
    """The slidechain sub-packages a module imports (relative to slidechain/)."""
    out = set()
    for node in ast.walk(ast.parse(path.read_text())):
        names = []
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("slidechain"):
            names = [node.module]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names if a.name.startswith("slidechain")]
        out |= {n.split(".")[1] for n in names if n.count(".") >= 1}
    return out


@pytest.mark.parametrize("stage", STAGES)
def test_stage_imports_only_the_core_and_itself(stage):
    used = set()
    for f in (PKG / stage).rglob("*.py"):
        used |= _imports(f)
    assert used - {"core", stage} <= ALLOWED.get(stage, set()), used


def test_core_imports_no_stage():
    for f in (PKG / "core").rglob("*.py"):
        assert _imports(f) <= {"core"}, f


def test_no_helper_defined_twice():
    """A function or class of the same name in two modules is allowed only for the verbs each
    module has (build, plot, run, write, ...), never for a shared helper (geometry, laws,
    readers, runners): those live once, in slidechain/core."""
    verbs = {"build", "plot", "run", "write", "prepare", "clear_outputs", "_table"}
    where = collections.defaultdict(list)
    for f in PKG.rglob("*.py"):
        for n in ast.parse(f.read_text()).body:
            if isinstance(n, (ast.FunctionDef, ast.ClassDef)):
                where[n.name].append(str(f.relative_to(PKG)))
    twice = {k: v for k, v in where.items() if len(v) > 1 and k not in verbs}
    assert not twice, twice

