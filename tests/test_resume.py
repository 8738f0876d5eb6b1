"""Interrupted and damaged runs recover through plain `make run` with the same numbers (issue 17
items 8 and 9).

A copy of the workflow in a temporary folder (the repository's results/ is not touched; .venv
and build are linked) runs the smallest chain with a FreeFEM job: the wet test slope
(tests/data/wet_slope.yaml) with the infiltration stage only, 2 h of it. The reference is the
mesh and infiltration stages run once each by the commands their rules run; then, through
`make run` as a user types it:
- Ctrl-C (SIGINT to the whole foreground process group, as a terminal sends it) while FreeFEM
  runs; the next `make run` redoes only the interrupted job (no IncompleteFilesException);
- a truncated mesh.msh and a truncated fields_<t>.vtu: found before Snakemake plans, both
  steps redone; SIGKILL of every process of that run while FreeFEM runs; the next `make run`
  removes the stale lock and continues (no LockException).
After each, the mesh, the fields, the sensor and mass-balance series and the summary's numbers
are those of the reference, byte for byte. About 30 s."""
from __future__ import annotations

import hashlib
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from slidechain.core.tools import freefem_available

ROOT = Path(__file__).resolve().parent.parent
NAME = "resume_slope"

pytestmark = pytest.mark.skipif(not freefem_available() and os.environ.get("CI") != "true",
                                reason="FreeFEM not installed")


def _env() -> dict:
    """The environment of a user's shell: without what an enclosing `make test` exports."""
    return {k: v for k, v in os.environ.items() if not k.startswith("SLIDECHAIN_")
            and k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES")}


@pytest.fixture(scope="module")
def work(tmp_path_factory) -> Path:
    """A copy of the workflow (mtimes kept: setup.sh rebuilds nothing) and the test scene."""
    d = tmp_path_factory.mktemp("resume")
    for name in ("Snakefile", "Makefile", "tools.env", "matplotlibrc", "requirements.txt"):
        shutil.copy2(ROOT / name, d / name)
    for name in ("slidechain", "tools", "workflow", "freefem", "openfoam_case"):
        shutil.copytree(ROOT / name, d / name, ignore=shutil.ignore_patterns("__pycache__"))
    (d / "config").mkdir()
    shutil.copy2(ROOT / "config" / "config.yaml", d / "config" / "config.yaml")
    for name in (".venv", "build"):
        (d / name).symlink_to(os.path.realpath(ROOT / name))
    scene = yaml.safe_load((ROOT / "tests" / "data" / "wet_slope.yaml").read_text())
    scene["scene"]["name"] = NAME
    scene["stages"] = {"infiltration": True, "stability": False, "runout": False}
    scene["time"]["end"] = 7200.0          # FreeFEM: about 4 s
    scene["rainfall"][0]["end"] = 7200.0
    (d / "scene.yaml").write_text(yaml.safe_dump(scene, sort_keys=False))
    return d


def _make_run(work: Path, interrupt: int | None = None) -> subprocess.CompletedProcess:
    """`make run CONFIG=scene.yaml` in the copy. With ``interrupt``, once FreeFEM has run for half
    a second: SIGINT goes to make's process group, as a terminal's Ctrl-C (Snakemake runs each job
    in a session of its own and stops it itself); SIGKILL goes to every process working in the
    copy (make, Snakemake, the job, FreeFEM: a machine or session that dies)."""
    cmd = ["make", "-s", "run", "CONFIG=scene.yaml"]
    proc = subprocess.Popen(cmd, cwd=work, env=_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True, start_new_session=True)
    if interrupt is not None:
        t0, seen = time.monotonic(), None
        while seen is None or time.monotonic() - seen < 0.5:
            assert proc.poll() is None, "the run ended before FreeFEM was interrupted"
            assert time.monotonic() - t0 < 60
            if seen is None and any(b"FreeFem" in c for _, c in _working_in(work)):
                seen = time.monotonic()
            time.sleep(0.05)
        if interrupt == signal.SIGINT:
            os.killpg(proc.pid, signal.SIGINT)
        else:
            for pid, _ in _working_in(work):
                os.kill(pid, interrupt)
    out, _ = proc.communicate(timeout=180)
    if interrupt == signal.SIGKILL:
        t0 = time.monotonic()
        while _working_in(work) and time.monotonic() - t0 < 10:
            time.sleep(0.05)
    return subprocess.CompletedProcess(cmd, proc.returncode, out, "")


def _working_in(work: Path) -> list[tuple[int, bytes]]:
    """(pid, command line) of the processes whose working folder is the copy."""
    found = []
    for d in Path("/proc").iterdir():
        try:
            if d.name.isdigit() and os.readlink(d / "cwd") == str(work):
                found.append((int(d.name), (d / "cmdline").read_bytes()))
        except OSError:
            continue
    return found


def _jobs(out: str) -> dict[str, int]:
    """Snakemake's job table: {rule: count}."""
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", out, re.M)
            if m.group(1) != "total"}


def _numbers(r: Path) -> dict:
    """What the chain computed in a scene's results folder: file digests and the infiltration
    summary without its timings."""
    files = [r / "mesh" / "mesh.msh", r / "infiltration" / "sensors.csv",
             r / "infiltration" / "mass_balance.csv"] + sorted((r / "infiltration" / "fields").glob("fields_*.vtu"))
    out = {str(p.relative_to(r)): hashlib.sha256(p.read_bytes()).hexdigest() for p in files}
    summary = json.loads((r / "infiltration" / "summary.json").read_text())
    out["summary"] = {k: v for k, v in summary.items() if "wall" not in k and "time_s" not in k}
    return out


def _uninterrupted(work: Path) -> dict:
    """The reference: the two stages run once each, by the commands the rules run."""
    from slidechain.core import scene as sc

    ref = work / "reference"
    scene = sc.load_scene(work / "scene.yaml")
    ref.mkdir()
    (ref / "scene.json").write_text(json.dumps(scene, indent=2, sort_keys=True) + "\n")
    py = str(work / ".venv" / "bin" / "python")
    for args in (["slidechain", "mesh_slope", "scene.yaml", "reference/mesh"],
                 ["slidechain", "solve_richards", "reference/scene.json", "reference/mesh",
                  "reference/infiltration"]):
        subprocess.run([py, "-m", *args], cwd=work, env=_env(), check=True, capture_output=True)
    return _numbers(ref)


def test_interrupted_and_damaged_runs_continue_with_the_same_numbers(work):
    ref = _uninterrupted(work)
    assert len(ref) >= 5 and ref["summary"]["steps"] > 0
    res = work / "results" / NAME

    # Ctrl-C while FreeFEM runs; the next run redoes that job only
    r = _make_run(work, signal.SIGINT)
    assert r.returncode != 0 and _jobs(r.stdout).get("solve_richards") == 1
    r = _make_run(work)
    assert r.returncode == 0, r.stdout[-3000:]
    assert "IncompleteFilesException" not in r.stdout
    jobs = _jobs(r.stdout)
    assert jobs.get("solve_richards") == 1 and "mesh_slope" not in jobs, jobs
    assert _numbers(res) == ref

    # a truncated mesh.msh and a truncated field file: found before Snakemake plans and their
    # steps redone; SIGKILL of the whole run while FreeFEM redoes the infiltration
    msh = res / "mesh" / "mesh.msh"
    vtu = sorted((res / "infiltration" / "fields").glob("fields_*.vtu"))[-1]
    for p, size in ((msh, msh.stat().st_size - 100), (vtu, vtu.stat().st_size // 2)):
        with open(p, "r+b") as fh:
            fh.truncate(size)
    r = _make_run(work, signal.SIGKILL)
    assert r.returncode != 0
    for p in (msh, vtu):
        assert f"{p.relative_to(work)}: " in r.stdout, r.stdout[-3000:]
    assert r.stdout.count("truncated or was overwritten") == 2 and "is redone" in r.stdout
    assert _jobs(r.stdout).get("mesh_slope") == 1
    assert any((work / ".snakemake" / "locks").glob("*.lock"))
    r = _make_run(work)
    assert r.returncode == 0, r.stdout[-3000:]
    assert "LockException" not in r.stdout and "removed the lock of an interrupted run" in r.stdout
    jobs = _jobs(r.stdout)
    assert jobs.get("solve_richards") == 1 and "mesh_slope" not in jobs, jobs
    assert _numbers(res) == ref



def test_a_dry_run_reports_a_damaged_file_and_leaves_it(work):
    msh = work / "results" / NAME / "mesh" / "mesh.msh"
    if not msh.exists():
        assert _make_run(work).returncode == 0
    data = msh.read_bytes()
    msh.write_bytes(data[:-100])
    try:
        r = subprocess.run(["make", "-s", "dry", "CONFIG=scene.yaml"], cwd=work, env=_env(),
                           capture_output=True, text=True, timeout=120)
        assert r.returncode == 0, r.stdout + r.stderr
        assert f"{msh.relative_to(work)}: " in r.stderr and "a run redoes the step" in r.stderr
        assert msh.read_bytes() == data[:-100]   # (the plan itself cannot show the redo)
        assert (msh.parent / "summary.json").exists()
    finally:
        msh.write_bytes(data)

# ---- item 4: a folder that cannot be written and a full disk are one line, not a traceback
def _project_lines(out: str) -> list[str]:
    return [ln for ln in out.splitlines() if ln.strip() and ln != "setup: ok"
            and not re.match(r"make(\[\d+\])?: \*\*\* ", ln)]


@pytest.mark.skipif(shutil.which("setpriv") is None, reason="setpriv (util-linux) missing")
def test_read_only_results_folder_is_one_line_before_anything_runs(work):
    """Really read-only: the run is made without the capabilities that let root write anyway
    (setpriv drops CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER), so the mode counts."""
    results = work / "results"
    results.mkdir(exist_ok=True)
    before = sorted(p.name for p in results.iterdir())
    results.chmod(0o555)
    try:
        r = subprocess.run(["setpriv", "--bounding-set=-dac_override,-dac_read_search,-fowner",
                            "make", "-s", "run", "CONFIG=scene.yaml"], cwd=work, env=_env(),
                           capture_output=True, text=True, timeout=120)
    finally:
        results.chmod(0o755)
    assert r.returncode != 0
    assert _project_lines(r.stdout + r.stderr) == [
        f"results: cannot write there (Permission denied): the workflow writes its files under "
        "results/; make it a writable folder"], r.stdout + r.stderr
    assert sorted(p.name for p in results.iterdir()) == before


def _on_full_disk(folder: Path, size: str, cmd: list[str], cwd: Path) -> subprocess.CompletedProcess:
    """CMD with FOLDER on a tmpfs of SIZE in a mount namespace of its own (nothing else sees it)."""
    folder.mkdir(parents=True, exist_ok=True)
    script = 'mount -t tmpfs -o size="$1" none "$2" || exit 99; shift 2; exec "$@"'
    return subprocess.run(["unshare", "-m", "sh", "-c", script, "sh", size, str(folder), *cmd],
                          cwd=cwd, env=_env(), capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize("stage,rule,size", [("mesh", "mesh_slope", "40k"), ("infiltration", "solve_richards", "30k")])
def test_full_disk_is_one_line(stage, rule, size, work, tmp_path):
    """A real ENOSPC: the stage writes its folder on a tmpfs that fills up."""
    if shutil.which("unshare") is None:
        pytest.skip("unshare (util-linux) missing")
    from slidechain.core import scene as sc

    py = str(work / ".venv" / "bin" / "python")
    mesh = tmp_path / "mesh"
    if stage == "mesh":
        cmd = [py, "-m", "slidechain", "mesh_slope", str(work / "scene.yaml"), str(tmp_path / "full" / "mesh")]
    else:
        subprocess.run([py, "-m", "slidechain", "mesh_slope", str(work / "scene.yaml"), str(mesh)], cwd=work,
                       env=_env(), check=True, capture_output=True)
        (tmp_path / "scene.json").write_text(json.dumps(sc.load_scene(work / "scene.yaml")))
        cmd = [py, "-m", "slidechain", "solve_richards", str(tmp_path / "scene.json"), str(mesh),
               str(tmp_path / "full" / "infiltration")]
    r = _on_full_disk(tmp_path / "full", size, cmd, work)
    if r.returncode == 99:
        pytest.skip(f"cannot mount a tmpfs here: {r.stderr.strip()}")
    assert r.returncode == 1, r.stdout + r.stderr
    lines = r.stderr.splitlines()
    assert len(lines) == 1 and "Traceback" not in r.stderr, r.stderr
    assert lines[0].startswith(f"{rule}: {tmp_path / 'full' / stage}/"), lines[0]
    assert "No space left on device (the disk is full" in lines[0], lines[0]


def test_a_lock_of_a_live_snakemake_is_left_alone(tmp_path):
    from slidechain.core import resume

    locks = tmp_path / ".snakemake" / "locks"
    locks.mkdir(parents=True)
    (locks / "0.input.lock").write_text("x\n")
    fake = tmp_path / "snakemake"   # a live process named snakemake working in the folder
    fake.symlink_to(shutil.which("sleep"))
    proc = subprocess.Popen([str(fake), "30"], cwd=tmp_path)
    try:
        t0 = time.monotonic()   # the exec may still be under way: its command line is empty
        while not Path(f"/proc/{proc.pid}/cmdline").read_bytes() and time.monotonic() - t0 < 5:
            time.sleep(0.01)
        line = resume.unlock_if_stale(tmp_path)
        assert f"Snakemake is running here (pid {proc.pid})" in line
        assert (locks / "0.input.lock").exists()
    finally:
        proc.kill()
        proc.wait()
    assert "removed the lock of an interrupted run" in resume.unlock_if_stale(tmp_path)
    assert not (locks / "0.input.lock").exists() and resume.unlock_if_stale(tmp_path) is None


def test_a_killed_fs_scan_redoes_only_the_unfinished_ssr(wet_run, tmp_path):
    """Issue 17 item 8: a F_S(t) stage killed (SIGKILL of its whole process group) after its first
    SSR searches finished redoes only the others when started again: the finished ones are taken
    from .ssr_done/ (keyed by a hash of all their inputs), and F_S(t) is the same, digit for digit
    (columns t .. source_t_s of fs_vs_time.csv), as the uninterrupted run of the session fixture."""
    import csv
    import signal
    import time

    scene, d, res, rows = wet_run
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    out = tmp_path / "stability"
    cmd = [sys.executable, "-m", "slidechain", "solve_ssr", str(tmp_path / "scene.json"), str(d / "mesh"),
           str(d / "infiltration"), str(out)]
    proc = subprocess.Popen(cmd, cwd=ROOT, env=_env(), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    done = out / ".ssr_done"
    t0 = time.monotonic()
    try:
        while time.monotonic() - t0 < 120:
            if done.is_dir() and any(p.is_dir() and not p.name.endswith(".tmp") for p in done.iterdir()):
                break
            if proc.poll() is not None:
                break
            time.sleep(0.05)
        assert proc.poll() is None, "the scan ended before it could be killed"
        os.killpg(proc.pid, signal.SIGKILL)
    finally:
        proc.wait(timeout=30)
    finished = [p for p in done.iterdir() if p.is_dir() and not p.name.endswith(".tmp")]
    assert finished
    again = subprocess.run(cmd, cwd=ROOT, env=_env(), capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr[-2000:]
    sched = json.loads((out / "schedule.json").read_text())
    assert sched["resumed"] >= len(finished) >= 1
    assert sched["ssr_runs"] == res["ssr_runs"] and sched["failure_time_s"] == res["failure_time_s"]
    assert "resumed: finished before an interruption" in again.stdout
    assert not done.exists()                      # a complete run leaves nothing to resume
    with open(out / "fs_vs_time.csv") as fh:
        got = [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(fh)]
    assert got == [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]
