"""Input file of the infiltration stage (``freefem/richards.edp``), written from the scene.

Inputs: the validated scene as a dict (SI units, keys documented in ``docs/infiltration.md``)
and the mesh tags (``results/{scene}/mesh/tags.json`` read as a dict). Output: one plain-text
file, the only thing besides the mesh and the command-line flags that ``richards.edp`` reads.
FreeFEM never reads the scene YAML.

Format (version 2): whitespace-separated tokens, each value preceded by its keyword; see
``docs/infiltration.md`` for the full grammar. Version 2 added the ``rain_factors`` block (the
rain multiplier of each rainfall segment and the inflow segments' rain_factor).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Mapping, Sequence

from slidechain.core.physics import psi_from_theta

BOUNDARY_TYPES = ("no_flow", "rainfall", "pressure_head", "total_head", "free_drainage", "seepage_face",
                  "inflow")
#: Condition types that take the rainfall schedule times a ``rain_factor`` (rainfall: default 1).
RAIN_FED = ("rainfall", "inflow")
INPUT_VERSION = 2
NEEDS_VALUE = ("pressure_head", "total_head")

def _schema_defaults() -> dict[str, Any]:
    """The ``infiltration`` block's defaults, read from the scene schema (its one definition:
    units, bounds and meaning of each key are there, workflow/schemas/scene.schema.yaml)."""
    from slidechain.core import scene as sc

    props = sc.load_schema()["properties"]["infiltration"]["properties"]
    return {key: sub["default"] for key, sub in props.items()}


#: Numerical settings of the solver, with the defaults used when the scene leaves them out.
NUMERICS_DEFAULTS: dict[str, Any] = _schema_defaults()


def _num(value: Any, what: str) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{what}: not a number: {value!r}") from exc
    if not math.isfinite(out):
        raise ValueError(f"{what}: not finite: {value!r}")
    return out


def _fmt(value: float) -> str:
    return repr(float(value))


def _word(name: str, what: str) -> str:
    if not name or any(c.isspace() for c in name) or "," in name:
        raise ValueError(f"{what}: {name!r} must be a non-empty word without spaces or commas")
    return name


def hydraulic_line(mat: Mapping[str, Any], what: str) -> str:
    """``<model> K_s theta_s theta_r alpha n l`` for one material (n, l are 0 for Gardner)."""
    model = mat.get("model")
    ks = _num(mat.get("K_s"), f"{what}.K_s")
    ths = _num(mat.get("theta_s"), f"{what}.theta_s")
    thr = _num(mat.get("theta_r"), f"{what}.theta_r")
    alpha = _num(mat.get("alpha"), f"{what}.alpha")
    if ks <= 0 or alpha <= 0:
        raise ValueError(f"{what}: K_s and alpha must be > 0")
    if not 0 <= thr < ths <= 1:
        raise ValueError(f"{what}: need 0 <= theta_r < theta_s <= 1")
    if model == "van_genuchten":
        n = _num(mat.get("n"), f"{what}.n")
        ell = _num(mat.get("l", 0.5), f"{what}.l")
        if n <= 1:
            raise ValueError(f"{what}: van Genuchten n must be > 1")
    elif model == "gardner":
        n, ell = 0.0, 0.0
    else:
        raise ValueError(f"{what}: unknown hydraulic model {model!r}")
    return " ".join([model, _fmt(ks), _fmt(ths), _fmt(thr), _fmt(alpha), _fmt(n), _fmt(ell)])


def _table(cond: Mapping[str, Any], what: str) -> list[str]:
    prof = cond.get("profile")
    if prof is None:
        return ["table", "0"]
    axis = prof.get("axis")
    if axis not in ("x", "y"):
        raise ValueError(f"{what}.profile.axis must be 'x' or 'y'")
    pts = [(_num(c, what), _num(v, what)) for c, v in prof["points"]]
    if len(pts) < 2 or any(b[0] <= a[0] for a, b in zip(pts, pts[1:])):
        raise ValueError(f"{what}.profile.points: need >= 2 points with increasing coordinate")
    out = ["table", str(len(pts)), axis]
    for c, v in pts:
        out += [_fmt(c), _fmt(v)]
    return out


def numerics(scene: Mapping[str, Any]) -> dict[str, Any]:
    """The ``infiltration`` settings of the scene completed with :data:`NUMERICS_DEFAULTS`, checked."""
    num = dict(NUMERICS_DEFAULTS)
    num.update(scene.get("infiltration", {}) or {})
    unknown = set(num) - set(NUMERICS_DEFAULTS)
    if unknown:
        raise ValueError(f"infiltration: unknown keys {sorted(unknown)}")
    if num["element"] != "P1":
        raise ValueError("infiltration.element: only P1 is implemented")
    if not 0 < num["dt_min"] <= num["dt_initial"] <= num["dt_max"]:
        raise ValueError("infiltration: need 0 < dt_min <= dt_initial <= dt_max")
    if not (num["dt_grow"] >= 1 and 0 < num["dt_shrink"] < 1):
        raise ValueError("infiltration: need dt_grow >= 1 and 0 < dt_shrink < 1")
    if not 1 <= num["iter_low"] < num["iter_high"] <= num["max_iterations"]:
        raise ValueError("infiltration: need 1 <= iter_low < iter_high <= max_iterations")
    if num["tol_head"] <= 0 or num["tol_theta"] <= 0 or not 0 < num["mass_tolerance"] <= 1:
        raise ValueError("infiltration: tolerances must be > 0 (mass_tolerance in (0, 1])")
    return num


def write_freefem_input(scene: dict, tags: dict, path) -> None:
    """Write the input file of ``freefem/richards.edp`` for ``scene`` on the mesh with ``tags``.

    Region tag of layer i is 101 + i and boundary label of boundary i is i + 1 unless ``tags``
    (``{"boundaries": {name: tag}, "regions": {name: tag}}``) says otherwise. Raises
    ``ValueError`` on anything the solver could not run with.
    """
    materials = scene["materials"]
    layers: Sequence[Mapping[str, Any]] = scene["section"]["layers"]
    reg_tags = (tags or {}).get("regions", {})
    bnd_tags = (tags or {}).get("boundaries", {})
    lines: list[str] = [f"slidechain-richards-input {INPUT_VERSION}"]

    regions: list[tuple[int, Mapping[str, Any]]] = []
    for i, layer in enumerate(layers):
        tag = int(reg_tags.get(layer["name"], 101 + i))
        mat = materials[layer["material"]]["hydraulic"]
        regions.append((tag, mat))
    lines.append(f"regions {len(regions)}")
    for tag, mat in regions:
        lines.append(f"region {tag} " + hydraulic_line(mat, f"material of region {tag}"))

    bnds = scene["boundaries"]
    lines.append(f"boundaries {len(bnds)}")
    factors: list[tuple[int, float]] = []
    for i, bnd in enumerate(bnds):
        label = int(bnd_tags.get(bnd["name"], i + 1))
        cond = bnd["condition"]
        ctype = cond["type"]
        what = f"boundaries[{bnd['name']}]"
        if ctype not in BOUNDARY_TYPES:
            raise ValueError(f"{what}: unknown condition type {ctype!r}")
        if ctype in NEEDS_VALUE:
            if "value" not in cond and "profile" not in cond:
                raise ValueError(f"{what}: {ctype} needs a value")
            value = _num(cond.get("value", 0.0), what)
            table = _table(cond, what)
        else:
            value, table = 0.0, ["table", "0"]
        if "rain_factor" in cond and ctype not in RAIN_FED:
            raise ValueError(f"{what}: only rainfall and inflow take a rain_factor, not {ctype}")
        if ctype in RAIN_FED:
            if ctype == "inflow" and "rain_factor" not in cond:
                raise ValueError(f"{what}: inflow needs a rain_factor")
            f = _num(cond.get("rain_factor", 1.0), f"{what}.rain_factor")
            if f < 0:
                raise ValueError(f"{what}.rain_factor: must be >= 0")
            factors.append((label, f))
        lines.append(" ".join(["boundary", str(label), ctype, _fmt(value)] + table))
    # rain multiplier per rain-fed label (rainfall: per unit horizontal area; inflow: per unit
    # boundary length), every rainfall and inflow label once
    lines.append(f"rain_factors {len(factors)}")
    for label, f in factors:
        lines.append(f"rain_factor {label} {_fmt(f)}")

    rain = scene.get("rainfall", []) or []
    lines.append(f"rainfall {len(rain)}")
    prev_end = -math.inf
    for r in rain:
        t0, t1, q = _num(r["start"], "rainfall.start"), _num(r["end"], "rainfall.end"), _num(r["intensity"], "rainfall.intensity")
        if not (t1 > t0 >= prev_end) or q < 0:
            raise ValueError("rainfall: intervals must be sorted, non-overlapping, with end > start and intensity >= 0")
        prev_end = t1
        lines.append(f"interval {_fmt(t0)} {_fmt(t1)} {_fmt(q)}")

    init = scene["initial"]
    if init["type"] == "hydrostatic":
        lines.append(f"initial hydrostatic {_fmt(_num(init['water_table'], 'initial.water_table'))}")
    elif init["type"] in ("pressure_head", "theta"):
        parts = ["initial", "region_pressure_head", str(len(regions))]
        for tag, mat in regions:
            if init["type"] == "pressure_head":
                p = _num(init["value"], "initial.value")
            else:
                p = psi_from_theta(mat, _num(init["value"], "initial.value"))
            parts += [str(tag), _fmt(p)]
        lines.append(" ".join(parts))
    else:
        raise ValueError(f"initial: unknown type {init['type']!r}")

    t_end = _num(scene["time"]["end"], "time.end")
    if t_end <= 0:
        raise ValueError("time.end must be > 0")
    outs = sorted(_num(t, "time.output_times") for t in scene["time"].get("output_times", []))
    names = [round(t) for t in outs]
    if any(t < 0 or t > t_end for t in outs) or len(set(names)) != len(names):
        raise ValueError("time.output_times: must lie in [0, end] and differ once rounded to whole seconds")
    lines.append(f"time_end {_fmt(t_end)}")
    lines.append(" ".join(["output_times", str(len(outs))] + [_fmt(t) for t in outs]))

    sensors = scene.get("sensors", {}) or {}
    lines.append(f"sensors {len(sensors)}")
    for name, (x, y) in sensors.items():
        lines.append(f"sensor {_word(name, 'sensor name')} {_fmt(_num(x, name))} {_fmt(_num(y, name))}")

    num = numerics(scene)
    for key in ("dt_initial", "dt_min", "dt_max"):
        lines.append(f"{key} {_fmt(_num(num[key], key))}")
    lines.append(f"max_iterations {int(num['max_iterations'])}")
    lines.append(f"tol_head {_fmt(num['tol_head'])}")
    lines.append(f"tol_theta {_fmt(num['tol_theta'])}")
    lines.append(f"dt_grow {_fmt(num['dt_grow'])}")
    lines.append(f"dt_shrink {_fmt(num['dt_shrink'])}")
    lines.append(f"iter_low {int(num['iter_low'])}")
    lines.append(f"iter_high {int(num['iter_high'])}")
    lines.append(f"ponding {1 if num['ponding'] else 0}")
    lines.append(f"mass_tolerance {_fmt(num['mass_tolerance'])}")
    lines.append("end")
    Path(path).write_text("\n".join(lines) + "\n")
