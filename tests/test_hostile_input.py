"""Hostile and broken scene files (issue 17): each is a small mutation of config/scenes/park.yaml (or a
broken file) that must be refused by slidechain/core/scene.py, the first and only reader of a scene,
with exit status != 0 and exactly one line on stderr naming the file and the key, no traceback,
nothing written under results/, in well under 2 s. Also: no code runs from a scene file (YTE)
or from a CONFIG path, under the real `make dry` and the real `snakemake` entry.

Most cases call the checker's entry in-process (`slidechain.core.scene.main`: the same code as
`python -m slidechain check_scene FILE`, milliseconds each); the injection and file-level cases also go
through `make dry` / `snakemake -n` as a user types them (about a second each)."""
from __future__ import annotations

import copy
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from slidechain.core import scene as sc

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ROOT / "config" / "scenes" / "park.yaml"   # the mutations edit the Park scene
NAN, INF = float("nan"), float("inf")
SAND = ["materials", "sand"]


def _park() -> dict:
    return copy.deepcopy(sc.read_yaml(DEFAULT))


def _set(d: dict, path: list, value) -> None:
    *head, last = path
    for k in head:
        d = d[k]
    d[last] = value


def _write(tmp_path: Path, mutations: list[tuple[list, object]], name: str = "hostile.yaml") -> Path:
    raw = _park()
    for path, value in mutations:
        _set(raw, path, value)
    p = tmp_path / name
    p.write_text(yaml.safe_dump(raw, sort_keys=False))
    return p


def _results_state() -> list[tuple[str, int]]:
    """results/ and its folders two levels down (results/<scene>/<stage>), with mtimes: a file
    written anywhere there changes one of them."""
    top = ROOT / "results"
    if not top.exists():
        return []
    dirs = [top] + [d for d in top.iterdir() if d.is_dir()]
    dirs += [d for s in dirs[1:] for d in s.iterdir() if d.is_dir()]
    return sorted((str(d), d.stat().st_mtime_ns) for d in dirs)


@pytest.fixture(autouse=True)
def nothing_written_under_results():
    before = _results_state()
    yield
    assert _results_state() == before, "a refused scene wrote under results/"


def _refused_in_one_line(path: Path, key: str, capsys, words: str | None = None) -> str:
    """Run the checker's entry on PATH; assert status 1, one stderr line naming file and key."""
    t0 = time.perf_counter()
    status = sc.check_scene([path])
    elapsed = time.perf_counter() - t0
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert status == 1, err
    assert len(lines) == 1, err
    assert lines[0].startswith(f"{path}: "), lines[0]
    assert key in lines[0], (key, lines[0])
    if words is not None:
        assert words in lines[0], lines[0]
    assert "Traceback" not in err
    assert elapsed < 2.0
    return lines[0]


# ---- item 3: NaN and infinity, refused at the key that holds them, before the cross-key rules
NON_FINITE = [
    ("K_s_nan", SAND + ["hydraulic", "K_s"], NAN, "materials.sand.hydraulic.K_s = nan"),
    ("K_s_inf", SAND + ["hydraulic", "K_s"], INF, "materials.sand.hydraulic.K_s = inf"),
    ("n_nan", SAND + ["hydraulic", "n"], NAN, "materials.sand.hydraulic.n = nan"),
    ("alpha_nan", SAND + ["hydraulic", "alpha"], NAN, "materials.sand.hydraulic.alpha = nan"),
    # theta_r < theta_s is a cross-key rule: it must not be blamed on theta_r
    ("theta_s_nan", SAND + ["hydraulic", "theta_s"], NAN, "materials.sand.hydraulic.theta_s = nan"),
    ("friction_nan", SAND + ["mechanical", "friction_angle"], NAN,
     "materials.sand.mechanical.friction_angle = nan"),
    ("cohesion_nan", SAND + ["mechanical", "cohesion"], NAN, "materials.sand.mechanical.cohesion = nan"),
    ("cohesion_minus_inf", SAND + ["mechanical", "cohesion"], -INF,
     "materials.sand.mechanical.cohesion = -inf"),
    ("intensity_nan", ["rainfall", 0, "intensity"], NAN, "rainfall[0].intensity = nan"),
    ("rain_start_nan", ["rainfall", 0, "start"], NAN, "rainfall[0].start = nan"),
    ("time_end_nan", ["time", "end"], NAN, "time.end = nan"),
    ("output_time_nan", ["time", "output_times", 2], NAN, "time.output_times[2] = nan"),
    ("initial_head_nan", ["initial", "value"], NAN, "initial.value = nan"),
    ("tol_head_nan", ["infiltration", "tol_head"], NAN, "infiltration.tol_head = nan"),
    # dt_min <= dt_initial <= dt_max is a cross-key rule naming dt_initial
    ("dt_max_nan", ["infiltration", "dt_max"], NAN, "infiltration.dt_max = nan"),
    ("ssr_tolerance_nan", ["stability", "tolerance"], NAN, "stability.tolerance = nan"),
    ("srf_tolerance_inf", ["stability", "srf_tolerance"], INF, "stability.srf_tolerance = inf"),
    # x_right > x_left is a cross-key rule naming x_right
    ("x_left_nan", ["section", "x_left"], NAN, "section.x_left = nan"),
    ("surface_point_nan", ["section", "surface", 1, 1], NAN, "section.surface[1][1] = nan"),
    ("sensor_nan", ["sensors", "A", 0], NAN, "sensors.A[0] = nan"),
    ("mesh_size_nan", ["mesh", "size"], NAN, "mesh.size = nan"),
    ("reported_failure_nan", ["stability", "reported_failures", 0, "time"], NAN,
     "stability.reported_failures[0].time = nan"),
]


@pytest.mark.parametrize("case", NON_FINITE, ids=[c[0] for c in NON_FINITE])
def test_non_finite_number_is_refused_at_its_own_key(case, tmp_path, capsys):
    _, path, value, where = case
    raw_path = _write(tmp_path, [(path, value)])
    line = _refused_in_one_line(raw_path, where, capsys, "must be a finite number")
    assert line == f"{raw_path}: {where}: must be a finite number (no key of a scene takes NaN or infinity)"


def test_nan_written_in_every_yaml_spelling_is_refused(tmp_path, capsys):
    for spelling in (".nan", ".NaN", ".NAN", ".inf", "-.Inf", "+.INF"):
        p = tmp_path / "spelled.yaml"
        p.write_text(DEFAULT.read_text().replace("K_s: 1.3e-4", f"K_s: {spelling}"))
        _refused_in_one_line(p, "materials.sand.hydraulic.K_s", capsys, "finite")


# ---- item 1: no code from a scene file, no shell from a CONFIG path
PAYLOAD = "?(__import__('pathlib').Path({!r}).touch(), 'x')[1]"


def _yte_scene(tmp_path: Path, marker: Path) -> Path:
    raw = {"__use_yte__": True, **_park()}
    raw["scene"]["name"] = PAYLOAD.format(str(marker))
    raw["scene"]["description"] = "?__import__('os').system('id > " + str(marker) + "_os')"
    p = tmp_path / "yte.yaml"
    p.write_text(yaml.safe_dump(raw, sort_keys=False))
    return p


def test_yte_key_is_refused_by_the_checker(tmp_path, capsys):
    marker = tmp_path / "PWNED"
    p = _yte_scene(tmp_path, marker)
    _refused_in_one_line(p, "__use_yte__ = True", capsys, "YTE templates are not allowed")
    assert not marker.exists()


def _run(cmd: list[str], env: dict | None = None) -> subprocess.CompletedProcess:
    """CMD as a user types it: without the variables an enclosing `make test` exports."""
    full_env = {k: v for k, v in os.environ.items() if not k.startswith("SLIDECHAIN_")
                and k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES")}
    full_env.update(env or {})
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=full_env, timeout=120)


def _project_lines(r: subprocess.CompletedProcess) -> list[str]:
    """stderr without make's own closing line (`make: *** [Makefile:N: dry] Error 1`)."""
    return [ln for ln in r.stderr.splitlines()
            if ln.strip() and not re.match(r"make(\[\d+\])?: \*\*\* ", ln)]


def test_yte_scene_runs_no_code_under_make_dry(tmp_path):
    marker = tmp_path / "PWNED"
    p = _yte_scene(tmp_path, marker)
    r = _run(["make", "-s", "dry", f"CONFIG={p}"])
    assert r.returncode != 0
    assert not marker.exists() and not Path(f"{marker}_os").exists()
    assert _project_lines(r) == [f"{p}: __use_yte__ = True: YTE templates are not allowed: a scene is "
                                 "plain YAML data (a template's `?expr` values would run as Python); "
                                 "remove the key and write the values out"], r.stderr
    assert "Traceback" not in r.stdout + r.stderr


def test_yte_scene_runs_no_code_under_snakemake_config_scene_file(tmp_path):
    marker = tmp_path / "PWNED"
    p = _yte_scene(tmp_path, marker)
    r = _run([str(Path(sys.executable).with_name("snakemake")), "-n", "--config", f"scene_file={p}"])
    assert r.returncode != 0 and not marker.exists()
    assert "__use_yte__" in r.stderr and "Traceback" not in r.stdout + r.stderr


def test_config_path_is_never_parsed_by_a_shell_or_make(tmp_path):
    # ; (the payload), backquotes, $(...) for the shell, $(shell ...) for make itself
    m = [tmp_path / f"PWNED_{i}" for i in range(4)]
    config = f"s;touch {m[0]};`touch {m[1]}`$$(touch {m[2]})$(shell touch {m[3]}).yaml"
    r = _run(["make", "-s", "dry", f"CONFIG={config}"])
    assert r.returncode != 0
    assert not any(x.exists() for x in m), [x for x in m if x.exists()]
    lines = _project_lines(r)
    assert lines == [f"{config}: cannot read the scene file (No such file or directory)"], r.stderr


def test_make_jobs_is_a_number_not_a_command(tmp_path):
    marker = tmp_path / "PWNED"
    r = _run(["make", "-s", "run", f"JOBS=1; touch {marker}"])
    assert r.returncode != 0 and not marker.exists()
    assert _project_lines(r) == [f"make: JOBS = '1; touch {marker}': must be a positive integer"]


def test_config_path_with_a_space_plans(tmp_path):
    d = tmp_path / "my scenes"
    d.mkdir()
    p = d / "wet slope.yaml"
    # a name of its own: the plan must not depend on what an earlier run left in results/
    text = (ROOT / "tests" / "data" / "wet_slope.yaml").read_text()
    assert "name: wet_slope," in text
    p.write_text(text.replace("name: wet_slope,", "name: space_path_probe,", 1))
    r = _run(["make", "-s", "dry", f"CONFIG={p}"])
    assert r.returncode == 0, r.stdout + r.stderr
    assert "results/space_path_probe/mesh/mesh.msh" in r.stdout


def test_configfile_is_refused_with_the_safe_way(tmp_path):
    """--configfile cannot be protected (Snakemake reads it, through YTE, before the workflow):
    the workflow refuses it and names the safe ways."""
    with pytest.raises(sc.SceneError, match="use --config scene_file=FILE or make run CONFIG=FILE"):
        sc.scene_file_from({}, [tmp_path / "s.yaml"], {})
    with pytest.raises(sc.SceneError, match="--config mesh: unknown entry"):
        sc.scene_file_from({"scene_file": "a.yaml", "mesh": 1}, [], {})
    with pytest.raises(sc.SceneError, match=r"--config scene_file = \{'a': 'b'\}: must be the path"):
        sc.scene_file_from({"scene_file": {"a": "b"}}, [], {})
    assert sc.scene_file_from({"scene_file": "a.yaml"}, [], {"SLIDECHAIN_SCENE_FILE": "b"}) == "a.yaml"
    assert sc.scene_file_from({}, [], {"SLIDECHAIN_SCENE_FILE": "b y.yaml"}) == "b y.yaml"
    assert sc.scene_file_from({}, [], {}).endswith("config/config.yaml")


# ---- item 4: broken files: one line naming the file, no traceback
def _deep(n: int) -> str:
    return "scene: " + "[" * n + "]" * n + "\n"


FILES = [
    ("empty", b"", "the file is empty"),
    ("comments_only", b"# nothing here\n\n", "the file is empty"),
    ("open_brace", b"{", "not valid YAML: line 1, column 2"),
    ("tab_indent", b"scene:\n\tname: x\n", "not valid YAML"),
    ("a_list", b"- 1\n- 2\n", "(top level) = list: a scene must be a mapping"),
    ("a_number", b"42\n", "(top level) = int: a scene must be a mapping"),
    ("two_documents", b"scene: {name: a}\n---\nscene: {name: b}\n", "2 YAML documents"),
    ("invalid_utf8", b"scene: {name: \"caf\xe9\"}\n", "not UTF-8 text (byte 0xe9 at offset 18)"),
    ("deep_nesting", _deep(5000).encode(), "nested more than 32 levels deep"),
    ("python_tag", b"scene: !!python/object/apply:os.system ['id']\n", "not valid YAML"),
    ("duplicate_top_key", DEFAULT.read_bytes() + b"\ntime: {end: 60.0}\n",
     "duplicate key 'time' (first at line"),
]


@pytest.mark.parametrize("case", FILES, ids=[c[0] for c in FILES])
def test_broken_file_is_refused_in_one_line(case, tmp_path, capsys):
    _, content, words = case
    p = tmp_path / "broken.yaml"
    p.write_bytes(content)
    _refused_in_one_line(p, words, capsys)


def test_missing_and_directory_config_files(tmp_path, capsys):
    _refused_in_one_line(tmp_path / "missing.yaml", "cannot read the scene file (No such file or directory)",
                         capsys)
    d = tmp_path / "dir.yaml"
    d.mkdir()
    _refused_in_one_line(d, "cannot read the scene file (Is a directory)", capsys)


def test_oversized_file_is_refused_before_parsing(tmp_path, capsys):
    p = tmp_path / "huge.yaml"
    with open(p, "wb") as fh:
        fh.write(b"scene: {name: big}\n")
        fh.truncate(sc.MAX_SCENE_BYTES + 1)
    _refused_in_one_line(p, f"(file) = {sc.MAX_SCENE_BYTES + 1} bytes", capsys, "at most")


def test_file_level_error_keeps_the_file_name_under_make_dry(tmp_path):
    p = tmp_path / "broken.yaml"
    p.write_bytes(b"{")
    words = "not valid YAML: line 1, column 2"
    r = _run(["make", "-s", "dry", f"CONFIG={p}"])
    assert r.returncode != 0
    lines = _project_lines(r)
    assert len(lines) == 1 and lines[0].startswith(f"{p}: ") and words in lines[0], r.stderr
    assert "Traceback" not in r.stdout + r.stderr


# ---- item 7: rules that only a later stage enforced (minutes later), now in the check
HEAD = {"type": "pressure_head", "profile": {"axis": "y", "points": [[0.0, 0.2], [0.05, 0.0]]}}
LATE = [
    ("profile_decreasing", [(["boundaries", 3, "condition"],
                             {"type": "pressure_head", "profile": {"axis": "y", "points": [[0.05, 0.0], [0.0, 0.2]]}})],
     "boundaries[3].condition.profile.points[1] = [0.0, 0.2]", "must increase strictly"),
    ("profile_on_no_flow", [(["boundaries", 1, "condition"], {**HEAD, "type": "no_flow"})],
     "boundaries[1].condition.profile", "only pressure_head and total_head take a profile"),
    ("profile_and_value", [(["boundaries", 3, "condition"], {**HEAD, "value": 0.1})],
     "boundaries[3].condition.value = 0.1", "a value or a profile, not both"),
    ("value_on_free_drainage", [(["boundaries", 3, "condition"], {"type": "free_drainage", "value": 1.0})],
     "boundaries[3].condition.value = 1.0", "only pressure_head and total_head take a value"),
    ("output_times_same_file", [(["time", "output_times"], [10800.0, 10800.4])],
     "time.output_times[1] = 10800.4", "same file as 10800.0 s"),
    ("output_time_rounds_to_end", [(["time", "output_times"], [21599.6])],
     "time.output_times[0] = 21599.6", "fields_21600.vtu"),
    ("mathtext_label", [(["stability", "reported_failures", 0, "label"], "$\\alpha$ test")],
     "stability.reported_failures[0].label = '$\\\\alpha$ test'", "no '$'"),
    ("empty_label", [(["stability", "reported_failures", 0, "label"], "")],
     "stability.reported_failures[0].label = ''", "1 to 80 characters"),
    ("name_trailing_newline", [(["scene", "name"], "park\n")],
     "scene.name = 'park\\n'", "must not contain white space"),
    ("boundary_name_trailing_newline", [(["boundaries", 0, "name"], "ground\n")],
     "boundaries[0].name = 'ground\\n'", "must not contain white space"),
    ("tags_collide_after_camel_case", [(["boundaries", 2, "name"], "leftWall")],
     "boundaries[2].name = 'leftWall'", "collides with 'left_wall' in the FreeFEM tag names"),
    ("layer_tags_collide", [(["section", "layers", 1, "name"], "Sand")],
     "section.layers[1].name = 'Sand'", "collides with 'sand'"),
]


@pytest.mark.parametrize("case", LATE, ids=[c[0] for c in LATE])
def test_late_stage_rule_is_checked_first(case, tmp_path, capsys):
    _, mutations, where, words = case
    _refused_in_one_line(_write(tmp_path, mutations), where, capsys, words)


def test_duplicate_nested_key_names_its_line(tmp_path, capsys):
    text = DEFAULT.read_text().replace("      K_s: 1.3e-4\n", "      K_s: 1.3e-4\n      K_s: 1.3e-3\n")
    p = tmp_path / "dup.yaml"
    p.write_text(text)
    line = _refused_in_one_line(p, "duplicate key 'K_s'", capsys)
    k = text.splitlines().index("      K_s: 1.3e-4") + 1
    assert f"line {k + 1}, column 7: duplicate key 'K_s' (first at line {k};" in line, line


# ---- item 5: hangs: alias bombs and huge files are refused before anything expands or reads them
def _laughs(levels: int = 9) -> str:
    """A flow sequence of nine nested lists of nine aliases each: 9^9 values once expanded."""
    items = ["&a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    items += [f"&a{i} [" + ", ".join([f"*a{i - 1}"] * 9) + "]" for i in range(1, levels)]
    return "[" + ", ".join(items) + "]"


BOMBS = [
    ("description", lambda t: t.replace("  description: >", f"  description: {_laughs()}\n  x_old: >", 1)),
    ("sensor", lambda t: t.replace("  A: [1.45, 0.59]", f"  A: {_laughs()}", 1)),
    ("recursive", lambda t: t + "\nlooped: &r [1, *r]\n"),
]


@pytest.mark.parametrize("case", BOMBS, ids=[c[0] for c in BOMBS])
def test_alias_bomb_is_refused_in_under_a_second(case, tmp_path, capsys):
    name, edit = case
    p = tmp_path / "bomb.yaml"
    p.write_text(edit(DEFAULT.read_text()))
    assert p.stat().st_size < 10_000
    t0 = time.perf_counter()
    words = "recursive structure" if name == "recursive" else \
        f"more than {sc.MAX_ALIAS_VALUES} values beyond those written"
    _refused_in_one_line(p, "alias *", capsys, words)
    assert time.perf_counter() - t0 < 1.0


def test_honest_alias_reads_as_the_written_out_scene(tmp_path):
    """Anchors stay usable: the drainage material takes the sand's mechanical block by alias."""
    raw = _park()
    mech = raw["materials"]["sand"]["mechanical"]
    raw["materials"]["crushed_stone"]["mechanical"] = "__ALIAS__"
    dumped = yaml.safe_dump(raw, sort_keys=False)
    assert dumped.count("    mechanical:\n") == 1
    p = tmp_path / "alias.yaml"
    p.write_text(dumped.replace("    mechanical:\n", "    mechanical: &m\n").replace("__ALIAS__", "*m"))
    via_alias = sc.load_scene(p)
    raw["materials"]["crushed_stone"]["mechanical"] = copy.deepcopy(mech)
    p.write_text(yaml.safe_dump(raw, sort_keys=False))
    assert via_alias == sc.load_scene(p)


def test_200_mib_file_and_endless_device_are_refused_in_under_a_second(tmp_path, capsys):
    p = tmp_path / "huge.yaml"
    with open(p, "wb") as fh:   # sparse: 200 MiB of size, no disk
        fh.write(b"scene: {name: big}\n")
        fh.truncate(200 * 1024 * 1024)
    t0 = time.perf_counter()
    _refused_in_one_line(p, f"(file) = {200 * 1024 * 1024} bytes", capsys, "at most")
    _refused_in_one_line(Path("/dev/zero"), f"(file) = more than {sc.MAX_SCENE_BYTES} bytes", capsys)
    assert time.perf_counter() - t0 < 1.0


# ---- item 6: impossible requests: the work is estimated before anything runs, refused above a bound
IMPOSSIBLE = [
    ("mesh_size", [(["mesh", "size"], 1e-6)], "mesh.size = 1e-06", "triangles"),
    ("layer_mesh_size", [(["section", "layers", 1, "mesh_size"], 1e-9)],
     "section.layers[1].mesh_size = 1e-09", "triangles"),
    ("surface_size", [(["mesh", "surface_size"], 1e-5)], "mesh.surface_size = 1e-05", "triangles"),
    ("particle_spacing", [(["runout", "particle_spacing"], 1e-6)], "runout.particle_spacing = 1e-06",
     "SPH particles at most"),
    ("interfoam_cell_size", [(["runout", "interfoam_cell_size"], 1e-4)],
     "runout.interfoam_cell_size = 0.0001", "interFoam cells"),
    ("end_over_dt_max", [(["time", "end"], 3.2e8), (["infiltration", "dt_max"], 1e-3),
                         (["infiltration", "dt_initial"], 1e-3), (["stability", "field_interval"], 1e6)],
     "infiltration.dt_max = 0.001", "about 3.2e+11 infiltration time steps at least"),
    ("scan_times", [(["stability", "scan_times"], 1000)], "stability.scan_times = 1000",
     "about 1,001 strength-reduction runs"),
    ("time_tolerance", [(["stability", "time_tolerance"], 1e-300)], "stability.time_tolerance = 1e-300",
     "strength-reduction runs"),
    ("field_interval", [(["stability", "field_interval"], 0.5)], "stability.field_interval = 0.5",
     "field files"),
]


@pytest.mark.parametrize("case", IMPOSSIBLE, ids=[c[0] for c in IMPOSSIBLE])
def test_impossible_request_is_refused_with_estimate_and_bound(case, tmp_path, capsys):
    _, mutations, where, words = case
    line = _refused_in_one_line(_write(tmp_path, mutations), where, capsys, words)
    assert "above the bound of" in line and "limits.allow_large: true" in line, line
    # the override: the same scene passes the check
    p = _write(tmp_path, mutations + [(["limits"], {"allow_large": True})], "override.yaml")
    assert sc.load_scene(p)["limits"]["allow_large"] is True


def test_work_estimates_of_the_shipped_scenes_are_close_and_within_bounds():
    park = sc.load_scene(DEFAULT)
    est = sc.estimate_work(park)
    # Park's mesh has 3728 triangles (results/park/mesh/summary.json, gmsh 4.x)
    assert 3000 < est["triangles"][2] < 4500
    assert est["infiltration_steps"][2] == pytest.approx(21600 / 60)
    for path in sc.scene_files():
        for name, (_, _, value, _) in sc.estimate_work(sc.load_scene(path)).items():
            assert value <= sc.LIMITS[name], (path, name, value)


def test_a_shipped_scene_name_with_other_values_is_refused(tmp_path):
    """Issue 17 item 7: reusing a shipped scene's name for another scene would overwrite its
    results/<name>/: refused in one line before anything runs; an unchanged copy is allowed."""
    src = ROOT / "config" / "scenes" / "park.yaml"
    same = tmp_path / "copy.yaml"
    same.write_text(src.read_text())
    other = tmp_path / "other.yaml"
    other.write_text(src.read_text().replace("end: 21600.0", "end: 18000.0", 1))
    assert "end: 18000.0" in other.read_text()
    env = {k: v for k, v in os.environ.items() if not k.startswith("SLIDECHAIN_")
           and k not in ("MAKEFLAGS", "MFLAGS", "MAKELEVEL", "MAKEOVERRIDES")}
    snake = str(ROOT / ".venv" / "bin" / "snakemake")
    ok = subprocess.run([snake, "-n", "--config", f"scene_file={same}"], cwd=ROOT, env=env,
                        capture_output=True, text=True, timeout=120)
    assert ok.returncode == 0, ok.stderr[-2000:]
    bad = subprocess.run([snake, "-n", "--config", f"scene_file={other}"], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode != 0
    lines = [l for l in bad.stderr.splitlines() if "scene.name" in l]
    assert len(lines) == 1 and str(other) in lines[0] and "park" in lines[0] and "own name" in lines[0]
    assert "Traceback" not in bad.stderr
