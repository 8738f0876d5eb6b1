"""Scene configuration: every project scene validates; bad input stops with one clean message
naming the file, the key path, the value and what is allowed, before any solver runs."""
from __future__ import annotations

import copy
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from slidechain.core import scene as sc

ROOT = Path(__file__).resolve().parent.parent
DEFAULT = ROOT / "config" / "config.yaml"   # the default scene (Ruedlingen)
# the mutation cases below edit the Park scene (its sand, drain, ...)
PARK = ROOT / "config" / "scenes" / "park.yaml"


@pytest.mark.parametrize("path", sc.scene_files(), ids=lambda p: p.name)
def test_every_project_scene_validates(path):
    s = sc.load_scene(path)
    # defaults are filled for every numerics block
    assert s["infiltration"]["dt_min"] > 0 and s["stability"]["srf_tolerance"] > 0
    assert s["mesh"]["algorithm"] in ("frontal_delaunay", "delaunay", "meshadapt")


def test_scene_names_are_unique():
    names = [sc.read_yaml(p)["scene"]["name"] for p in sc.scene_files()]
    assert len(names) == len(set(names))
    assert {"park", "ruedlingen"} <= set(names)
    # the default scene is the Ruedlingen field case (issue 12: a scene that fails)
    assert sc.read_yaml(DEFAULT)["scene"]["name"] == "ruedlingen"


def test_scientific_notation_is_read_as_numbers(tmp_path):
    # PyYAML's YAML 1.1 reads "1.0e7" as a string; scenes must not depend on the sign.
    raw = sc.read_yaml(PARK)
    raw["materials"]["sand"]["mechanical"]["youngs_modulus"] = "__E__"
    text = yaml.safe_dump(raw).replace("__E__", "1.0e7")
    p = tmp_path / "s.yaml"
    p.write_text(text)
    assert sc.load_scene(p)["materials"]["sand"]["mechanical"]["youngs_modulus"] == 1.0e7


def _set(d, path, value):
    *head, last = path
    for k in head:
        d = d[k]
    if value is DELETE:
        del d[last]
    else:
        d[last] = value


DELETE = object()
SAND = ["materials", "sand"]
BAD = [
    # (id, [(key path, new value)], expected key path in message, expected words)
    ("wrong_type", [(SAND + ["hydraulic", "K_s"], "fast")],
     "materials.sand.hydraulic.K_s = 'fast'", "must be of type number"),
    ("n_le_1", [(SAND + ["hydraulic", "n"], 1.0)],
     "materials.sand.hydraulic.n = 1.0", "must be > 1"),
    ("theta_r_ge_theta_s", [(SAND + ["hydraulic", "theta_r"], 0.4)],
     "materials.sand.hydraulic.theta_r = 0.4", "must be < theta_s"),
    ("K_s_zero", [(SAND + ["hydraulic", "K_s"], 0.0)],
     "materials.sand.hydraulic.K_s = 0.0", "must be > 0"),
    ("negative_intensity", [(["rainfall", 0, "intensity"], -1e-6)],
     "rainfall[0].intensity = -1e-06", "must be >= 0"),
    ("unknown_key", [(SAND + ["hydraulic", "Ks"], 1e-4)],
     "materials.sand.hydraulic.Ks: unknown key", "allowed keys: K_s"),
    ("unknown_choice", [(["runout", "rheologies"], ["saturation_power_law", "plastic"])],
     "runout.rheologies[1] = 'plastic'", "must be one of: saturation_power_law"),
    ("bed_friction_angle_too_steep", [(["runout", "bed_friction_angle"], 75.0)],
     "runout.bed_friction_angle = 75.0", "must be <= 60"),
    ("negative_pressure_floor", [(["runout", "pressure_floor"], -5.0)],
     "runout.pressure_floor = -5.0", "must be >= 0"),
    ("material_not_defined", [(["section", "layers", 0, "material"], "clay")],
     "section.layers[0].material = 'clay'", "material used but not defined"),
    ("open_section", [(["section", "surface"], [[0.0, 0.15], [0.5, 0.15], [1.62, 0.85], [2.3, 0.85]])],
     "section.surface = ", "the section is open"),
    ("self_intersecting", [(["section", "surface"], [[0.0, 0.15], [1.7, 0.15], [1.62, 0.85], [2.4, 0.85]])],
     "section.surface[2] = [1.62, 0.85]", "self-intersecting"),
    ("overlap", [(["section", "layers", 0, "bottom"], [[0.0, 0.05], [1.0, 0.5], [2.4, 0.05]])],
     "section.layers[0].bottom = ", "overlaps the layer above at x = 0.5"),
    ("gap_zero_thickness", [(["section", "layers", 1, "bottom"], [[0.0, 0.0], [1.0, 0.05], [2.4, 0.0]])],
     "section.layers[1].bottom = ", "has zero thickness"),
    ("sensor_outside", [(["sensors", "C"], [0.85, 0.5])],
     "sensors.C = [0.85, 0.5]", "outside the section"),
    ("uncovered_boundary", [(["boundaries"], "DROP_DRAIN")],
     "boundaries: the base piece from (0, 0) to (2.4, 0)", "has no boundary segment, so no condition"),
    ("segment_without_condition", [(["boundaries", 3, "condition"], DELETE)],
     "boundaries[3].condition: missing", "required key"),
    ("head_without_value", [(["boundaries", 3, "condition"], {"type": "pressure_head"})],
     "boundaries[3].condition.value: missing", "required for type pressure_head"),
    ("rain_overlap", [(["rainfall"], [{"start": 0, "end": 100, "intensity": 1e-6},
                                       {"start": 50, "end": 200, "intensity": 1e-6}])],
     "rainfall[1].start = 50", "must be sorted and not overlap"),
    ("initial_theta_at_residual", [(["initial"], {"type": "theta", "value": 0.05})],
     "initial.value = 0.05", "must lie in (theta_r, theta_s]"),
    ("output_after_end", [(["time", "output_times"], [30000.0])],
     "time.output_times[0] = 30000.0", "must be <= time.end"),
    ("dilation_gt_friction", [(SAND + ["mechanical", "dilation_angle"], 40.0)],
     "materials.sand.mechanical.dilation_angle = 40.0", "must be <= friction_angle"),
    ("energy_line_search_non_associated", [(["stability", "method"], "newton"),
                                           (["stability", "newton_line_search"], "energy")],
     "stability.newton_line_search = 'energy'", "needs stability.flow_rule = 'associated'"),
    ("single_loading_non_associated", [(["stability", "method"], "newton"), (["stability", "newton_loading"], "single")],
     "stability.newton_loading = 'single'", "needs stability.method = 'newton', flow_rule = 'associated'"),
    ("divergence_factor_below_2", [(["stability", "newton_divergence_factor"], 1.5)],
     "stability.newton_divergence_factor = 1.5", "must be >= 2"),
    # rain along the surface and inflow through a side (issue 12)
    ("rain_factor_on_no_flow", [(["boundaries", 1, "condition"], {"type": "no_flow", "rain_factor": 2.0})],
     "boundaries[1].condition.rain_factor = 2.0", "only rainfall and inflow take a rain_factor"),
    ("negative_rain_factor", [(["boundaries", 0, "condition"], {"type": "rainfall", "rain_factor": -1.0})],
     "boundaries[0].condition.rain_factor = -1.0", "must be >= 0"),
    ("inflow_without_factor", [(["boundaries", 3, "condition"], {"type": "inflow"})],
     "boundaries[3].condition.rain_factor: missing", "required for type inflow"),
    ("inflow_on_surface", [(["boundaries", 0, "condition"], {"type": "inflow", "rain_factor": 1.0})],
     "boundaries[0].condition.type = 'inflow'", "inflow enters through the base, left or right"),
    # measured series at a sensor (issue 13)
    ("measurement_unknown_sensor", [(["measurements"], [{"sensor": "Z", "quantity": "theta", "label": "x",
                                                         "t": [0.0], "value": [0.1]}])],
     "measurements[0].sensor = 'Z'", "not a sensor of the scene (sensors: "),
    ("measurement_lengths", [(["measurements"], [{"sensor": "C", "quantity": "theta", "label": "x",
                                                  "t": [0.0, 60.0], "value": [0.1]}])],
     "measurements[0]: 2 times but 1 values", "one value per time"),
    ("measurement_time_back", [(["measurements"], [{"sensor": "C", "quantity": "suction_kPa", "label": "x",
                                                    "t": [0.0, 60.0, 30.0], "value": [1.0, 2.0, 3.0]}])],
     "measurements[0].t[2] = 30.0", "times must not decrease"),
    ("measurement_theta_range", [(["measurements"], [{"sensor": "C", "quantity": "theta", "label": "x",
                                                      "t": [0.0], "value": [1.5]}])],
     "measurements[0].value", "a water content outside [0, 1]"),
    ("measurement_quantity", [(["measurements"], [{"sensor": "C", "quantity": "head", "label": "x",
                                                   "t": [0.0], "value": [1.0]}])],
     "measurements[0].quantity = 'head'", "must be one of: theta, suction_kPa"),
    ("inflow_without_rain", [(["boundaries", 3, "condition"], {"type": "inflow", "rain_factor": 1.0}),
                             (["rainfall"], [])],
     "boundaries[3].condition.rain_factor = 1.0", "which has no rain"),
]


def _bad_scene(mutations):
    raw = copy.deepcopy(sc.read_yaml(PARK))
    for path, value in mutations:
        if value == "DROP_DRAIN":
            raw["boundaries"] = [b for b in raw["boundaries"] if b["name"] != "drain"]
        else:
            _set(raw, path, value)
    return raw


@pytest.mark.parametrize("case", BAD, ids=[c[0] for c in BAD])
def test_bad_scene_is_rejected_with_a_clear_message(case, tmp_path):
    _, mutations, where, words = case
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(_bad_scene(mutations), sort_keys=False))
    with pytest.raises(sc.SceneError) as info:
        sc.load_scene(p)
    msg = str(info.value)
    line = next((l for l in msg.splitlines() if where in l), None)
    assert line is not None, f"expected {where!r} in:\n{msg}"
    assert line.startswith(f"{p}: "), line
    assert words in line, line


def test_cli_reports_without_traceback(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(_bad_scene(BAD[1][1])))
    r = subprocess.run([sys.executable, "-m", "slidechain", "check_scene", str(p)], cwd=ROOT,
                       capture_output=True, text=True)
    assert r.returncode == 1
    assert "Traceback" not in r.stderr
    assert f"{p}: materials.sand.hydraulic.n = 1.0: must be > 1" in r.stderr


def test_unreadable_and_non_mapping_files(tmp_path):
    with pytest.raises(sc.SceneError, match="cannot read the scene file"):
        sc.load_scene(tmp_path / "missing.yaml")
    p = tmp_path / "list.yaml"
    p.write_text("- 1\n- 2\n")
    with pytest.raises(sc.SceneError, match="a scene must be a mapping"):
        sc.load_scene(p)


def _snakemake(*args, cwd=ROOT):
    exe = Path(sys.executable).with_name("snakemake")
    return subprocess.run([str(exe), *args], cwd=cwd, capture_output=True, text=True)


def test_snakemake_plans_the_default_scene():
    r = _snakemake("-n", "--quiet", "rules")
    assert r.returncode == 0, r.stderr
    r = _snakemake("-n", "--forceall")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "mesh_slope" in r.stdout
    assert "results/ruedlingen/mesh/mesh.msh" in r.stdout


def test_snakemake_stops_on_bad_scene_before_any_rule(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text(yaml.safe_dump(_bad_scene(BAD[4][1])))
    r = _snakemake("-n", "--config", f"scene_file={p}")
    assert r.returncode != 0
    out = r.stdout + r.stderr
    assert f"{p}: rainfall[0].intensity = -1e-06: must be >= 0" in out
    assert "Traceback" not in out
    assert "mesh_slope" not in r.stdout


def _walk(schema, path="", required=()):
    """Yield (key path, sub-schema, required?) for every property of the schema."""
    for key, sub in schema.get("properties", {}).items():
        yield f"{path}.{key}".lstrip("."), sub, key in required
        yield from _walk(sub, f"{path}.{key}", sub.get("required", ()))
    if isinstance(schema.get("additionalProperties"), dict):
        sub = schema["additionalProperties"]
        yield from _walk(sub, f"{path}.<name>", sub.get("required", ()))
    if isinstance(schema.get("items"), dict):
        sub = schema["items"]
        yield from _walk(sub, f"{path}[]", sub.get("required", ()))


def test_schema_gives_every_key_a_type_bounds_description_and_default():
    schema = sc.load_schema()
    problems = []

    def closed(s):
        return s.get("additionalProperties") is False or "propertyNames" in s

    def check_objects(s, where):
        if s.get("type") == "object" and "properties" in s and not closed(s):
            problems.append(f"{where}: object without additionalProperties: false")
        for k, sub in s.get("properties", {}).items():
            check_objects(sub, f"{where}.{k}")
        for k in ("additionalProperties", "items"):
            if isinstance(s.get(k), dict):
                check_objects(s[k], f"{where}.{k}")

    check_objects(schema, "(top)")
    for path, sub, req in _walk(schema, "", schema.get("required", ())):
        if "$ref" in sub:
            continue
        if "type" not in sub:
            problems.append(f"{path}: no type")
        if not sub.get("description") and sub.get("type") not in ("object", "array"):
            problems.append(f"{path}: no description (unit)")
        if not req and "default" not in sub and not path.endswith(
                ("x_range", "layers", "mesh_size", "value", "profile", "water_table", "mechanical", "grain",
                 "description", "rain_factor", "sweep")):
            problems.append(f"{path}: optional key without a default")
        if sub.get("type") in ("number", "integer"):
            lo = "minimum" in sub or "exclusiveMinimum" in sub
            hi = "maximum" in sub or "exclusiveMaximum" in sub
            if not (lo and hi):
                problems.append(f"{path}: number without both bounds")
    assert not problems, "\n".join(problems)
