"""Scene configuration: load, fill defaults, validate, and the layered-section geometry.

A scene is one YAML file checked against ``workflow/schemas/scene.schema.yaml`` (types, SI
units, defaults, bounds, no unknown keys) and then against the cross-key rules below (the
section is closed and simple, layers neither overlap nor leave gaps, every material used is
defined, sensors lie inside, every piece of the outer boundary carries exactly one named
condition, ...). Any violation raises :class:`SceneError` whose message names the file, the
key path, the value and what is allowed; ``main`` prints it and exits 1 without a traceback.

Geometry model (documented in docs/scene.md): a section between x_left and x_right whose ground
surface and layer bottoms are polylines spanning [x_left, x_right] with strictly increasing x.
Layer i lies between polyline i (0 = surface) and polyline i + 1 (its bottom).

Entry point: ``python -m slidechain check_scene CONFIG.yaml [...]`` checks each file.
"""
from __future__ import annotations

import copy
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping

import jsonschema
import yaml

from slidechain.core.geometry import polygon_area
from slidechain.core.tools import ROOT
SCHEMA_PATH = ROOT / "workflow" / "schemas" / "scene.schema.yaml"

# Numeric tags shared with FreeFEM (labels) and gmsh (physical groups): boundary segment i
# (0-based, in scene order) has curve tag BOUNDARY_TAG0 + i; layer i has surface tag
# REGION_TAG0 + i. Defined here once; slidechain/mesh/slope.py writes them to tags.json / tags.idp.
BOUNDARY_TAG0 = 1
REGION_TAG0 = 101


MAX_DEPTH = 32   # nesting levels of a scene file (the schema needs six)
# Values (scalars, lists, mappings) that aliases (*name) may add to a scene beyond those written
# in the file. An alias is a reference, so parsing stays fast, but the checks and the solvers see
# every copy: nine nested lists of nine aliases (a few hundred bytes, "billion laughs") are
# 9^9 = 387 million values. Honest reuse (a material block, a 10000-point polyline: 30000
# values) stays far below the cap.
MAX_ALIAS_VALUES = 100_000


class AliasBombError(yaml.composer.ComposerError):
    """Aliases that expand a scene beyond MAX_ALIAS_VALUES values, or refer to themselves."""


class _Loader(yaml.SafeLoader):
    """SafeLoader that also reads 1e-4 and 1.0e7 as floats (YAML 1.2), not as strings, refuses
    duplicate keys, stops at MAX_DEPTH levels of nesting (the composer recurses per level), and
    counts what aliases expand to (:data:`MAX_ALIAS_VALUES`; a recursive alias is refused)."""

    _depth = 0

    def compose_node(self, parent, index):
        if self._depth >= MAX_DEPTH:
            raise yaml.composer.ComposerError(None, None, f"nested more than {MAX_DEPTH} levels "
                                              "deep (a scene needs a few)",
                                              self.peek_event().start_mark)
        event = self.peek_event()
        self._depth += 1
        try:
            node = super().compose_node(parent, index)
        finally:
            self._depth -= 1
        return self._count_values(node, event)

    def _count_values(self, node: yaml.Node, event: yaml.Event) -> yaml.Node:
        """Record the expanded size (values, every alias written out) of a composed node; an
        alias adds the size of the node it names to the document's alias total."""
        sizes = self.__dict__.setdefault("_sizes", {})
        if isinstance(event, yaml.AliasEvent):
            size = sizes.get(id(node))
            if size is None:   # the alias names a node that is still being composed: itself
                raise AliasBombError(None, None, f"alias *{event.anchor} refers to a node that "
                                     "contains it (a recursive structure); a scene is a tree of "
                                     "values", event.start_mark)
            self._alias_values = self.__dict__.get("_alias_values", 0) + size
            if self._alias_values > MAX_ALIAS_VALUES:
                raise AliasBombError(None, None, f"alias *{event.anchor}: the aliases expand the "
                                     f"scene by more than {MAX_ALIAS_VALUES} values beyond those "
                                     "written (an alias bomb?); write the values out",
                                     event.start_mark)
            return node
        children = node.value if isinstance(node, yaml.SequenceNode) else \
            [c for kv in node.value for c in kv] if isinstance(node, yaml.MappingNode) else []
        sizes[id(node)] = 1 + sum(sizes[id(c)] for c in children)
        return node


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
    |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
    |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
    |[-+]?\.(?:inf|Inf|INF)
    |\.(?:nan|NaN|NAN))$""", re.X),
    list("-+0123456789."),
)


def _construct_mapping_no_duplicates(loader: yaml.SafeLoader, node: yaml.MappingNode,
                                     deep: bool = False) -> dict:
    """A mapping whose keys are unique: YAML readers keep the last of two equal keys silently."""
    seen: dict[Any, Any] = {}
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        try:
            hash(key)
        except TypeError:
            continue   # an unhashable key: construct_mapping below says so
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r} (first at line {seen[key].line + 1}; YAML "
                "would keep the last one silently): write each key once", key_node.start_mark)
        seen[key] = key_node.start_mark
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG,
                        _construct_mapping_no_duplicates)

# A scene is a few kilobytes; a cap keeps a huge or runaway file from being parsed at all.
MAX_SCENE_BYTES = 4 * 1024 * 1024


def read_yaml(path: str | Path) -> Any:
    """Parse a YAML file with scientific notation read as numbers."""
    with open(path) as fh:
        return yaml.load(fh, Loader=_Loader)


class SceneError(ValueError):
    """A scene file that cannot be used; the message is meant for the user as is."""


def _keypath(parts: Iterable[Any]) -> str:
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(top level)"


def load_schema() -> dict:
    return read_yaml(SCHEMA_PATH)


def _with_defaults(validator_class):
    """A validator class that fills ``default`` values of absent properties while validating."""
    validate_properties = validator_class.VALIDATORS["properties"]

    def set_defaults(validator, properties, instance, schema):
        if isinstance(instance, dict):
            for key, sub in properties.items():
                if isinstance(sub, dict) and "default" in sub and key not in instance:
                    instance[key] = copy.deepcopy(sub["default"])
        yield from validate_properties(validator, properties, instance, schema)

    return jsonschema.validators.extend(validator_class, {"properties": set_defaults})


_DefaultFilling = _with_defaults(jsonschema.Draft202012Validator)


def _describe(err: jsonschema.ValidationError) -> str:
    """What is allowed, in words, for one schema violation."""
    v, s = err.validator, err.validator_value
    if v == "type":
        return f"must be of type {s}"
    if v in ("minimum", "exclusiveMinimum", "maximum", "exclusiveMaximum"):
        op = {"minimum": ">=", "exclusiveMinimum": ">", "maximum": "<=", "exclusiveMaximum": "<"}[v]
        extra = err.schema.get("description", "")
        return f"must be {op} {s}" + (f" ({extra})" if extra else "")
    if v == "enum":
        return "must be one of: " + ", ".join(map(str, s))
    if v == "pattern":
        return err.schema.get("description", f"must match {s}")
    if v in ("minItems", "maxItems"):
        return f"must have {'at least' if v == 'minItems' else 'at most'} {s} items"
    if v == "minProperties":
        return f"must have at least {s} entries"
    if v == "uniqueItems":
        return "items must be unique"
    return err.message


def _non_finite(data: Any, path: tuple = ()) -> Iterable[tuple[tuple, float]]:
    """(key path, value) of every float in the data that is NaN or infinite."""
    if isinstance(data, float) and not math.isfinite(data):
        yield path, data
    elif isinstance(data, dict):
        for k, v in data.items():
            yield from _non_finite(v, path + (k,))
    elif isinstance(data, list):
        for i, v in enumerate(data):
            yield from _non_finite(v, path + (i,))


def _schema_errors(data: dict, schema: dict, with_paths: bool = False) -> list:
    """One line per schema violation; with ``with_paths``, (key path, "key" or "value", line)."""
    validator = _DefaultFilling(schema)
    lines = []
    for err in sorted(validator.iter_errors(data), key=lambda e: list(map(str, e.absolute_path))):
        path = list(err.absolute_path)
        if err.validator == "additionalProperties" and isinstance(err.instance, dict):
            allowed = sorted(err.schema.get("properties", {}))
            for key in sorted(set(err.instance) - set(allowed)):
                if allowed:
                    hint = "allowed keys: " + ", ".join(allowed)
                else:
                    hint = "not a valid entry here"
                lines.append((tuple(path + [key]), "key", f"{_keypath(path + [key])}: unknown key ({hint})"))
            continue
        if err.validator == "required":
            missing = [k for k in err.validator_value if k not in err.instance]
            for key in missing:
                lines.append((tuple(path + [key]), "key", f"{_keypath(path + [key])}: missing (required key)"))
            continue
        if err.validator == "propertyNames":
            lines.append((tuple(path), "key", f"{_keypath(path)}: key {err.instance!r} is not a valid name "
                         "(a letter, then letters, digits or underscores)"))
            continue
        lines.append((tuple(path), "value", f"{_keypath(path)} = {err.instance!r}: {_describe(err)}"))
    return lines if with_paths else [line for _, _, line in lines]


# ---------------------------------------------------------------------------------------------
# Geometry
# ---------------------------------------------------------------------------------------------
def interp(poly: list[list[float]], x: float) -> float:
    """y of a polyline with strictly increasing x at abscissa x (clamped at the ends)."""
    if x <= poly[0][0]:
        return poly[0][1]
    for (x0, y0), (x1, y1) in zip(poly, poly[1:]):
        if x <= x1:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    return poly[-1][1]


@dataclass(frozen=True)
class Piece:
    """One straight piece of the outer boundary."""
    side: str            # surface | base | left | right
    p0: tuple[float, float]
    p1: tuple[float, float]
    layer: str | None    # the layer of a left/right piece


def polylines(scene: dict) -> list[list[list[float]]]:
    """[surface, bottom of layer 0, bottom of layer 1, ...]."""
    sec = scene["section"]
    return [sec["surface"]] + [layer["bottom"] for layer in sec["layers"]]


def breakpoints(scene: dict, side: str) -> list[float]:
    """x of the boundary-segment ends that split the surface or base polyline."""
    xs = []
    for b in scene["boundaries"]:
        if b["side"] == side and "x_range" in b:
            xs.extend(b["x_range"])
    return xs


def refined_polyline(poly: list[list[float]], extra_x: Iterable[float]) -> list[tuple[float, float]]:
    """The polyline with vertices inserted at the given x (kept unique, sorted)."""
    pts = {round(p[0], 12): (p[0], p[1]) for p in poly}
    lo, hi = poly[0][0], poly[-1][0]
    for x in extra_x:
        if lo < x < hi and round(x, 12) not in pts:
            pts[round(x, 12)] = (x, interp(poly, x))
    return [pts[k] for k in sorted(pts)]


def layer_polygon(scene: dict, i: int) -> list[tuple[float, float]]:
    """Counter-clockwise polygon of layer i (bottom left->right, top right->left)."""
    lines = polylines(scene)
    top = lines[i]
    bottom = lines[i + 1]
    if i == 0:
        top = refined_polyline(top, breakpoints(scene, "surface"))
    if i + 1 == len(lines) - 1:
        bottom = refined_polyline(bottom, breakpoints(scene, "base"))
    return [tuple(p) for p in bottom] + [tuple(p) for p in reversed(top)]


def outer_pieces(scene: dict) -> list[Piece]:
    """The outer boundary as straight pieces, split where boundary segments start or end."""
    lines = polylines(scene)
    layers = scene["section"]["layers"]
    surf = refined_polyline(lines[0], breakpoints(scene, "surface"))
    base = refined_polyline(lines[-1], breakpoints(scene, "base"))
    pieces = [Piece("surface", a, b, None) for a, b in zip(surf, surf[1:])]
    pieces += [Piece("base", a, b, None) for a, b in zip(base, base[1:])]
    for i, layer in enumerate(layers):
        top, bot = lines[i], lines[i + 1]
        # A layer may pinch out at a side (zero thickness there): that side has no piece.
        if top[0][1] > bot[0][1]:
            pieces.append(Piece("left", tuple(bot[0]), tuple(top[0]), layer["name"]))
        if top[-1][1] > bot[-1][1]:
            pieces.append(Piece("right", tuple(bot[-1]), tuple(top[-1]), layer["name"]))
    return pieces


def segment_of(scene: dict, piece: Piece) -> list[int]:
    """Indices of the boundary segments that claim a piece (exactly one when valid)."""
    owners = []
    xm = 0.5 * (piece.p0[0] + piece.p1[0])
    for k, b in enumerate(scene["boundaries"]):
        if b["side"] != piece.side:
            continue
        if piece.side in ("surface", "base"):
            x0, x1 = b.get("x_range", [-math.inf, math.inf])
            if not (x0 < xm < x1):
                continue
        elif "layers" in b and piece.layer not in b["layers"]:
            continue
        owners.append(k)
    return owners


def inside(scene: dict, x: float, y: float) -> bool:
    """True when (x, y) lies strictly inside the section."""
    sec = scene["section"]
    if not (sec["x_left"] < x < sec["x_right"]):
        return False
    lines = polylines(scene)
    return interp(lines[-1], x) < y < interp(lines[0], x)


def layer_at(scene: dict, x: float, y: float) -> int | None:
    """Index of the layer containing (x, y), or None outside."""
    if not inside(scene, x, y):
        return None
    lines = polylines(scene)
    for i in range(len(lines) - 1):
        if interp(lines[i + 1], x) <= y:
            return i
    return None


# ---------------------------------------------------------------------------------------------
# Cross-key rules
# ---------------------------------------------------------------------------------------------
def camel(name: str) -> str:
    """``left_wall`` -> ``LeftWall``: a name as FreeFEM's tags.idp spells it (FreeFEM
    identifiers cannot contain underscores; slidechain/mesh/slope.py writes bc<Name>, rg<Name>)."""
    return "".join(part[:1].upper() + part[1:] for part in name.split("_") if part)


def _names(scene: dict) -> Iterable[tuple[str, str]]:
    """(key path, name) of every identifier of the scene."""
    yield "scene.name", scene["scene"]["name"]
    for i, layer in enumerate(scene["section"]["layers"]):
        yield f"section.layers[{i}].name", layer["name"]
        yield f"section.layers[{i}].material", layer["material"]
    for k, b in enumerate(scene["boundaries"]):
        yield f"boundaries[{k}].name", b["name"]
    for name in scene["materials"]:
        yield f"materials.{name}", name
    for name in scene["sensors"]:
        yield f"sensors.{name}", name


def _semantic_errors(scene: dict) -> list[str]:
    errs: list[str] = []
    sec = scene["section"]
    xl, xr = sec["x_left"], sec["x_right"]
    if not xr > xl:
        return [f"section.x_right = {xr!r}: must be > section.x_left ({xl!r})"]
    scale = max(1.0, abs(xl), abs(xr))
    tol = 1e-9 * scale

    # Polylines: closed against the sides, strictly increasing x (no overhang, no self-crossing).
    names = ["section.surface"] + [f"section.layers[{i}].bottom" for i in range(len(sec["layers"]))]
    lines = polylines(scene)
    for name, poly in zip(names, lines):
        if abs(poly[0][0] - xl) > tol or abs(poly[-1][0] - xr) > tol:
            errs.append(f"{name} = {poly!r}: the section is open: the polyline must start at "
                        f"x_left = {xl} and end at x_right = {xr}")
            continue
        for j, (a, b) in enumerate(zip(poly, poly[1:])):
            if not b[0] > a[0]:
                errs.append(f"{name}[{j + 1}] = {b!r}: self-intersecting or overhanging section: "
                            f"x must increase strictly along the polyline (previous x = {a[0]})")
                break
    if errs:
        return errs

    # Layers: each bottom strictly below its top (no overlap, no gap or zero thickness), except
    # that a layer may pinch out at x_left or x_right (a toe on the base, as in Griffiths & Lane).
    for i in range(len(lines) - 1):
        top, bot = lines[i], lines[i + 1]
        xs = sorted({p[0] for p in top} | {p[0] for p in bot})
        for x in xs:
            dy = interp(top, x) - interp(bot, x)
            at_side = abs(x - xl) <= tol or abs(x - xr) <= tol
            if dy < -tol or (dy <= tol and not at_side):
                what = "overlaps the layer above" if dy < -tol else "has zero thickness (a gap)"
                errs.append(f"section.layers[{i}].bottom = {bot!r}: layer "
                            f"'{sec['layers'][i]['name']}' {what} at x = {x:g} (top y = "
                            f"{interp(top, x):g}, bottom y = {interp(bot, x):g}); each bottom must "
                            "lie strictly below the polyline above it")
                break

    # Names: the schema's patterns end in `$`, which Python's re also matches before a final
    # newline ("park\n"); and FreeFEM's tags.idp camel-cases names (left_wall -> bcLeftWall),
    # so two names must differ after that too.
    for where, name in _names(scene):
        if name != name.strip() or any(ch.isspace() for ch in name):
            errs.append(f"{where} = {name!r}: must not contain white space or line breaks")
    for kind, items in (("boundaries", [(f"boundaries[{k}].name", b["name"])
                                        for k, b in enumerate(scene["boundaries"])]),
                        ("section.layers", [(f"section.layers[{i}].name", layer["name"])
                                            for i, layer in enumerate(sec["layers"])])):
        taken: dict[str, str] = {}
        for where, name in items:
            key = camel(name)
            if key in taken and taken[key] != name:
                errs.append(f"{where} = {name!r}: collides with {taken[key]!r} in the FreeFEM tag "
                            f"names (both become {key!r}: underscores are dropped and the next "
                            "letter capitalised); rename one")
            taken.setdefault(key, name)

    # Materials.
    mats = scene["materials"]
    seen: set[str] = set()
    for i, layer in enumerate(sec["layers"]):
        if layer["name"] in seen:
            errs.append(f"section.layers[{i}].name = {layer['name']!r}: duplicate layer name")
        seen.add(layer["name"])
        if layer["material"] not in mats:
            errs.append(f"section.layers[{i}].material = {layer['material']!r}: material used but "
                        f"not defined (defined: {', '.join(sorted(mats))})")
    need_mech = scene["stages"]["stability"]
    for name, m in mats.items():
        h = m["hydraulic"]
        if not h["theta_r"] < h["theta_s"]:
            errs.append(f"materials.{name}.hydraulic.theta_r = {h['theta_r']!r}: must be < "
                        f"theta_s = {h['theta_s']!r}")
        mech = m.get("mechanical")
        used = any(layer["material"] == name for layer in sec["layers"])
        if need_mech and used and mech is None:
            errs.append(f"materials.{name}.mechanical: missing (required when stages.stability "
                        "is true)")
        if mech and mech["dilation_angle"] > mech["friction_angle"]:
            errs.append(f"materials.{name}.mechanical.dilation_angle = {mech['dilation_angle']!r}: "
                        f"must be <= friction_angle = {mech['friction_angle']!r}")

    ss = scene.get("stability", {})
    if ss.get("newton_line_search") == "energy" and ss.get("flow_rule") != "associated":
        errs.append(f"stability.newton_line_search = 'energy': needs stability.flow_rule = 'associated' "
                    f"(not {ss.get('flow_rule')!r}): the energy line search minimises a potential that "
                    "only associated flow has; use 'residual' with the material's flow rule")
    if ss.get("newton_loading") == "single" and (ss.get("method") != "newton" or ss.get("flow_rule") != "associated"
                                                 or ss.get("newton_line_search") != "energy"):
        errs.append(f"stability.newton_loading = 'single': needs stability.method = 'newton', flow_rule = 'associated' "
                    f"and newton_line_search = 'energy' (not {ss.get('method')!r}, {ss.get('flow_rule')!r}, "
                    f"{ss.get('newton_line_search')!r}): one solve at the full load decides a trial only where it is the "
                    "convex minimisation of limit analysis; use 'steps' otherwise")

    # Boundaries: names, side-specific keys, values, full and single coverage.
    bnames: set[str] = set()
    layer_names = {layer["name"] for layer in sec["layers"]}
    for k, b in enumerate(scene["boundaries"]):
        where = f"boundaries[{k}]"
        if b["name"] in bnames:
            errs.append(f"{where}.name = {b['name']!r}: duplicate boundary name")
        bnames.add(b["name"])
        if "x_range" in b:
            x0, x1 = b["x_range"]
            if b["side"] not in ("surface", "base"):
                errs.append(f"{where}.x_range = {b['x_range']!r}: only surface and base segments "
                            "take an x_range")
            elif not (xl - tol <= x0 < x1 <= xr + tol):
                errs.append(f"{where}.x_range = {b['x_range']!r}: must satisfy x_left <= x0 < x1 "
                            f"<= x_right ({xl}, {xr})")
        if "layers" in b:
            if b["side"] not in ("left", "right"):
                errs.append(f"{where}.layers = {b['layers']!r}: only left and right segments take "
                            "layers")
            for ln in b["layers"]:
                if ln not in layer_names:
                    errs.append(f"{where}.layers = {b['layers']!r}: unknown layer {ln!r} "
                                f"(layers: {', '.join(sorted(layer_names))})")
        c = b["condition"]
        if c["type"] in ("pressure_head", "total_head") and "value" not in c and "profile" not in c:
            errs.append(f"{where}.condition.value: missing (required for type {c['type']}, in m)")
        if "profile" in c:
            pts = c["profile"]["points"]
            if c["type"] not in ("pressure_head", "total_head"):
                errs.append(f"{where}.condition.profile: only pressure_head and total_head take a "
                            f"profile (this condition is {c['type']!r}, which would ignore it)")
            elif "value" in c:
                errs.append(f"{where}.condition.value = {c['value']!r}: give a value or a profile, "
                            "not both")
            for j, (a, q) in enumerate(zip(pts, pts[1:])):
                if not q[0] > a[0]:
                    errs.append(f"{where}.condition.profile.points[{j + 1}] = {q!r}: coordinates "
                                f"must increase strictly (previous {a[0]!r})")
                    break
        if "value" in c and c["type"] not in ("pressure_head", "total_head"):
            errs.append(f"{where}.condition.value = {c['value']!r}: only pressure_head and "
                        f"total_head take a value (this condition is {c['type']!r}, which would "
                        "ignore it)")
        if c["type"] == "rainfall" and b["side"] != "surface":
            errs.append(f"{where}.condition.type = 'rainfall': rainfall falls on the surface "
                        f"side only (this segment is on side {b['side']!r})")
        if "rain_factor" in c and c["type"] not in ("rainfall", "inflow"):
            errs.append(f"{where}.condition.rain_factor = {c['rain_factor']!r}: only rainfall and "
                        f"inflow take a rain_factor (this condition is {c['type']!r}, which would "
                        "ignore it)")
        if c["type"] == "inflow":
            if "rain_factor" not in c:
                errs.append(f"{where}.condition.rain_factor: missing (required for type inflow: "
                            "the inflow per unit boundary length is rain_factor x the rainfall "
                            "intensity)")
            if b["side"] == "surface":
                errs.append(f"{where}.condition.type = 'inflow': inflow enters through the base, "
                            "left or right side (on the surface use rainfall with a rain_factor)")
            elif c.get("rain_factor", 0) > 0 and not any(
                    r["intensity"] > 0 for r in scene["rainfall"]):
                errs.append(f"{where}.condition.rain_factor = {c['rain_factor']!r}: the inflow "
                            "follows the rainfall schedule, which has no rain, so it would be "
                            "zero; give rainfall intervals or use no_flow")
    if errs:
        return errs
    claimed: set[int] = set()
    for piece in outer_pieces(scene):
        owners = segment_of(scene, piece)
        claimed.update(owners)
        desc = (f"the {piece.side} piece from ({piece.p0[0]:g}, {piece.p0[1]:g}) to "
                f"({piece.p1[0]:g}, {piece.p1[1]:g})")
        if not owners:
            errs.append(f"boundaries: {desc} has no boundary segment, so no condition; every part "
                        "of the outer boundary needs exactly one")
        elif len(owners) > 1:
            errs.append(f"boundaries: {desc} is claimed by several segments: "
                        + ", ".join(scene["boundaries"][k]["name"] for k in owners))
    for k, b in enumerate(scene["boundaries"]):
        if k not in claimed:
            errs.append(f"boundaries[{k}].name = {b['name']!r}: this segment covers no part of the "
                        f"outer boundary (side {b['side']!r}); remove it or fix its side/x_range/"
                        "layers")

    # Rainfall schedule.
    prev_end = -math.inf
    for k, r in enumerate(scene["rainfall"]):
        if not r["end"] > r["start"]:
            errs.append(f"rainfall[{k}].end = {r['end']!r}: must be > start = {r['start']!r}")
        if r["start"] < prev_end:
            errs.append(f"rainfall[{k}].start = {r['start']!r}: intervals must be sorted and not "
                        f"overlap (previous interval ends at {prev_end!r})")
        prev_end = r["end"]

    # Initial state.
    ini = scene["initial"]
    if ini["type"] in ("pressure_head", "theta") and "value" not in ini:
        errs.append(f"initial.value: missing (required for type {ini['type']})")
    if ini["type"] == "hydrostatic" and "water_table" not in ini:
        errs.append("initial.water_table: missing (required for type hydrostatic, elevation in m)")
    if ini["type"] == "theta" and "value" in ini:
        for i, layer in enumerate(sec["layers"]):
            m = mats.get(layer["material"])
            if m is None:
                continue
            h = m["hydraulic"]
            if not h["theta_r"] < ini["value"] <= h["theta_s"]:
                errs.append(f"initial.value = {ini['value']!r}: must lie in (theta_r, theta_s] = "
                            f"({h['theta_r']}, {h['theta_s']}] of material {layer['material']!r} "
                            "(at theta_r the suction is infinite)")

    # Time and sensors. Fields are written to fields_<t>.vtu, t in whole seconds (lround).
    end = scene["time"]["end"]
    names: dict[int, float] = {math.floor(end + 0.5): end}
    for k, t in enumerate(scene["time"]["output_times"]):
        if t > end:
            errs.append(f"time.output_times[{k}] = {t!r}: must be <= time.end = {end!r}")
            continue
        other = names.setdefault(math.floor(t + 0.5), t)
        if other != t:
            errs.append(f"time.output_times[{k}] = {t!r}: same file as {other!r} s once rounded "
                        f"to whole seconds (fields_{math.floor(t + 0.5)}.vtu); output times must "
                        "differ by at least that")
    for name, (x, y) in scene["sensors"].items():
        if not inside(scene, x, y):
            errs.append(f"sensors.{name} = {[x, y]!r}: outside the section (must lie strictly "
                        "between x_left and x_right, above the base and below the surface)")

    for k, m in enumerate(scene["measurements"]):
        if m["sensor"] not in scene["sensors"]:
            errs.append(f"measurements[{k}].sensor = {m['sensor']!r}: not a sensor of the scene (sensors: "
                        f"{', '.join(scene['sensors']) or 'none'})")
        if len(m["t"]) != len(m["value"]):
            errs.append(f"measurements[{k}]: {len(m['t'])} times but {len(m['value'])} values (one value "
                        "per time)")
        bad = next((i for i in range(1, len(m["t"])) if m["t"][i] < m["t"][i - 1]), None)
        if bad is not None:
            errs.append(f"measurements[{k}].t[{bad}] = {m['t'][bad]!r}: before t[{bad - 1}] = "
                        f"{m['t'][bad - 1]!r} (times must not decrease)")
        if m["quantity"] == "theta" and any(not 0.0 <= v <= 1.0 for v in m["value"]):
            errs.append(f"measurements[{k}].value: a water content outside [0, 1]")

    # Numerics.
    inf = scene["infiltration"]
    if not inf["dt_min"] <= inf["dt_initial"] <= inf["dt_max"]:
        errs.append(f"infiltration.dt_initial = {inf['dt_initial']!r}: must satisfy dt_min <= "
                    f"dt_initial <= dt_max ({inf['dt_min']}, {inf['dt_max']})")
    if not inf["iter_low"] < inf["iter_high"] <= inf["max_iterations"]:
        errs.append(f"infiltration.iter_high = {inf['iter_high']!r}: must satisfy iter_low < "
                    f"iter_high <= max_iterations ({inf['iter_low']}, {inf['max_iterations']})")
    return errs


# ---------------------------------------------------------------------------------------------
# Limits: the work a scene asks for, estimated before anything runs (docs/scene.md, "Limits")
# ---------------------------------------------------------------------------------------------
# gmsh's 2D triangles per area / h^2: 4 / sqrt(3) for equilateral triangles of side h (measured
# on the wet test slope and Park with a uniform size: 2.33-2.36).
TRIANGLES_PER_H2 = 4.0 / math.sqrt(3.0)
# Bounds, each about a day of the 2-core machine at the measured costs (docs/scene.md gives the
# measurements); limits.allow_large: true lifts them.
LIMITS = {
    "triangles": 1_000_000,
    "infiltration_steps": 1_000_000,
    "field_files": 10_000,
    "ssr_runs": 200,
    "particles": 1_000_000,
    "interfoam_cells": 1_000_000,
}


def soil_area(scene: dict) -> float:
    """Area of the section (m2): the sum of the layer polygons."""
    return sum(abs(polygon_area(layer_polygon(scene, i)))
               for i in range(len(scene["section"]["layers"])))


def _triangle_terms(scene: dict) -> list[tuple[str, float, float]]:
    """(key, value, triangles) per size that meshes part of the section: each layer at its own
    size (mesh_size, never coarser than mesh.size), the graded band under the surface at
    mesh.surface_size (the size grows linearly from surface_size s0 to size s1 over the band
    depth b: L b / (s0 s1) triangles per TRIANGLES_PER_H2, less the L b / s1^2 already counted,
    and one row of L / s0 at the surface)."""
    m = scene["mesh"]
    s1 = m["size"]
    terms = []
    for i, layer in enumerate(scene["section"]["layers"]):
        h = min(layer.get("mesh_size", s1), s1)
        key = f"section.layers[{i}].mesh_size" if layer.get("mesh_size", s1) < s1 else "mesh.size"
        area = abs(polygon_area(layer_polygon(scene, i)))
        terms.append((key, layer.get("mesh_size", s1) if key != "mesh.size" else s1,
                      TRIANGLES_PER_H2 * area / h ** 2))
    s0 = min(m["surface_size"], s1)
    if s0 < s1:
        surf = scene["section"]["surface"]
        length = sum(math.dist(a, b) for a, b in zip(surf, surf[1:]))
        band = m["surface_band"]
        n = length * band * (1.0 / (s0 * s1) - 1.0 / s1 ** 2) + length * (1.0 / s0 - s0 / s1 ** 2)
        terms.append(("mesh.surface_size", m["surface_size"], TRIANGLES_PER_H2 * n))
    return terms


def estimate_work(scene: dict) -> dict[str, tuple[str, Any, float, str]]:
    """The work a scene asks for: {limit: (key blamed, its value, estimate, what it counts)},
    only for the stages the scene runs. Estimates, not counts: within a factor of about 1.5 of
    what the tools do (triangles), or a lower bound (steps: time.end / dt_max), or an upper
    bound (particles and cells: the failed mass lies inside the section)."""
    st, out = scene["stages"], {}
    terms = _triangle_terms(scene)
    key, value, _ = max(terms, key=lambda t: t[2])
    triangles = sum(t[2] for t in terms)
    out["triangles"] = (key, value, triangles, "triangles (area / size^2 x 2.31, gmsh)")
    end = scene["time"]["end"]
    if st["infiltration"]:
        dt_max = scene["infiltration"]["dt_max"]
        out["infiltration_steps"] = (
            "infiltration.dt_max", dt_max, end / dt_max,
            f"infiltration time steps at least (time.end = {end:g} s / dt_max)")
    if st["infiltration"] and st["stability"]:
        ss = scene["stability"]
        rain = [r["start"] for r in scene["rainfall"] if r["intensity"] > 0 and r["start"] < end]
        span = end - (min(rain) if rain else 0.0)
        out["field_files"] = (
            "stability.field_interval", ss["field_interval"],
            span / ss["field_interval"] + len(scene["time"]["output_times"]) + 2,
            f"field files (fields_<t>.vtu every field_interval over {span:g} s)")
        bisect = math.ceil(math.log2(max(1.0, span / (ss["scan_times"] - 1) / ss["time_tolerance"])))
        key, value = (("stability.scan_times", ss["scan_times"]) if ss["scan_times"] >= bisect
                      else ("stability.time_tolerance", ss["time_tolerance"]))
        out["ssr_runs"] = (key, value, 1 + ss["scan_times"] + bisect,
                           f"strength-reduction runs (t = 0, {ss['scan_times']} scan times, "
                           f"{bisect} bisections in time)")
    if st["infiltration"] and st["stability"] and st["runout"]:
        ro, area = scene["runout"], soil_area(scene)
        dx = ro["particle_spacing"]
        out["particles"] = ("runout.particle_spacing", dx, area / dx ** 2,
                            f"SPH particles at most (the section's {area:.4g} m2 / spacing^2)")
        if ro["interfoam"]:
            cell = ro["interfoam_cell_size"] or dx
            if ro["interfoam_cell_size"] or area / dx ** 2 <= LIMITS["particles"]:
                out["interfoam_cells"] = (
                    "runout.interfoam_cell_size" if ro["interfoam_cell_size"] else "runout.particle_spacing",
                    cell, area / cell ** 2, f"interFoam cells at least (the section's {area:.4g} m2 / "
                    "cell size^2)")
    return out


def _limit_errors(scene: dict) -> list[str]:
    """One line per estimate above its bound (none with limits.allow_large)."""
    if scene["limits"]["allow_large"]:
        return []
    lines = []
    for name, (key, value, est, what) in estimate_work(scene).items():
        if est > LIMITS[name]:
            about = f"{est:,.0f}" if est < 1e7 else f"{est:.3g}"
            lines.append(f"{key} = {value!r}: about {about} {what}, above the bound of "
                         f"{LIMITS[name]:,} (what a 2-core workstation does in about a day: "
                         "docs/scene.md, Limits); set limits.allow_large: true to run it anyway")
    return lines


def validate_scene(data: Any, source: str = "<scene>") -> dict:
    """Validate a scene (a parsed YAML mapping), fill defaults, and return it.

    Raises SceneError with one line per problem, each prefixed by ``source``.
    """
    if not isinstance(data, dict):
        raise SceneError(f"{source}: (top level) = {type(data).__name__}: a scene must be a "
                         "mapping of keys (scene, section, boundaries, materials, ...)")
    if "__use_yte__" in data:
        raise SceneError(f"{source}: __use_yte__ = {data['__use_yte__']!r}: YTE templates are not "
                         "allowed: a scene is plain YAML data (a template's `?expr` values would "
                         "run as Python); remove the key and write the values out")
    scene = copy.deepcopy(data)
    # Non-finite numbers first: a JSON-Schema bound is false for NaN, so NaN would pass the
    # schema and reach (and be blamed on the neighbour of) a cross-key rule, or a solver.
    schema_lines = _schema_errors(scene, load_schema(), with_paths=True)
    misplaced = [path for path, kind, _ in schema_lines if kind == "key"]
    bad = {path: value for path, value in _non_finite(scene)
           if not any(path[:len(m)] == m for m in misplaced)}   # an unknown key says so itself
    lines = [f"{_keypath(path)} = {value!r}: must be a finite number (no key of a scene takes "
             "NaN or infinity)" for path, value in bad.items()]
    lines += [line for path, _, line in schema_lines if path not in bad]
    if not lines:
        lines = _semantic_errors(scene)
    if not lines:
        lines = _limit_errors(scene)
    if lines:
        raise SceneError("\n".join(f"{source}: {line}" for line in lines))
    # The end of the simulated period is always an output time.
    t = scene["time"]
    t["output_times"] = sorted(set(t["output_times"]) | {t["end"]})
    return scene


def expand_sweep(scene: dict, source: str = "<scene>") -> dict[str, dict]:
    """The variant scenes of a scene's ``sweep`` (name -> checked scene), {} without one.

    Variant i (1-based) is the scene with ``sweep.key`` set to ``sweep.values[i-1]``, named
    ``<name>_s<i>``, without the ``sweep`` block, validated like any scene file (so a value out of
    the key's bounds is refused with the key's own message)."""
    sw = scene.get("sweep")
    if not sw:
        return {}
    parts = sw["key"].split(".")
    node: Any = scene
    for k, part in enumerate(parts[:-1]):
        node = node[int(part)] if isinstance(node, list) and part.isdigit() and int(part) < len(node) \
            else (node.get(part) if isinstance(node, dict) else None)
        if node is None or not isinstance(node, (dict, list)):
            raise SceneError(f"{source}: sweep.key = {sw['key']!r}: {'.'.join(parts[:k + 1])} is not "
                             "a mapping or list of this scene")
    last = parts[-1]
    ok = (isinstance(node, dict) and last in node) or \
         (isinstance(node, list) and last.isdigit() and int(last) < len(node))
    leaf = (node[int(last)] if isinstance(node, list) else node[last]) if ok else None
    if not ok or isinstance(leaf, bool) or not isinstance(leaf, (int, float)):
        raise SceneError(f"{source}: sweep.key = {sw['key']!r}: not a number of this scene (the key "
                         "must name an existing numeric value, list items by index)")
    if len(set(sw["values"])) != len(sw["values"]):
        raise SceneError(f"{source}: sweep.values = {sw['values']!r}: the values must differ")
    if parts[0] in ("scene", "sweep"):
        raise SceneError(f"{source}: sweep.key = {sw['key']!r}: scene and sweep keys cannot be swept")
    out = {}
    for i, value in enumerate(sw["values"], start=1):
        v = copy.deepcopy(scene)
        del v["sweep"]
        name = f"{scene['scene']['name']}_s{i}"
        v["scene"]["name"] = name
        v["scene"]["description"] = (f"{scene['scene'].get('description', '')} "
                                     f"[sweep {sw['key']} = {value:g}]").strip()
        node = v
        for part in parts[:-1]:
            node = node[int(part)] if isinstance(node, list) else node[part]
        if isinstance(node, list):
            node[int(last)] = value
        else:
            node[last] = value
        out[name] = validate_scene(v, f"{source} (sweep value {i}: {sw['key']} = {value:g})")
    return out


def _yaml_problem(exc: yaml.YAMLError) -> str:
    """One line from a PyYAML error: what is wrong and where (line, column)."""
    mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
    what = " ".join(str(x) for x in (getattr(exc, "context", None), getattr(exc, "problem", None))
                    if x) or str(exc)
    where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
    return " ".join(f"{where}{what}".split())


def parse_scene_text(text: str, source: str) -> Any:
    """Parse scene YAML text (plain safe YAML: one document, unique keys), one-line errors."""
    if not text.strip() or all(not ln.strip() or ln.lstrip().startswith("#")
                               for ln in text.splitlines()):
        raise SceneError(f"{source}: (top level): the file is empty; a scene is a mapping of keys "
                         "(scene, section, boundaries, materials, ...)")
    try:
        docs = list(yaml.load_all(text, Loader=_Loader))
    except AliasBombError as exc:
        raise SceneError(f"{source}: {_yaml_problem(exc)}") from None
    except yaml.YAMLError as exc:
        raise SceneError(f"{source}: not valid YAML: {_yaml_problem(exc)}") from None
    except RecursionError:
        raise SceneError(f"{source}: (top level): nested too deeply to be a scene (a scene is a "
                         "few levels of keys and lists)") from None
    if len(docs) != 1:
        raise SceneError(f"{source}: (top level): {len(docs)} YAML documents (separated by "
                         "'---'); a scene file holds exactly one")
    return docs[0]


class View(Mapping):
    """A read-only view of a validated scene: ``v.stability.srf_min`` is
    ``scene["stability"]["srf_min"]``; sections are Views, lists are tuples. The schema has filled
    every default, so a key that is missing is a bug: its KeyError / AttributeError names the whole
    path (``scene.stability.srf_min``). ``v.data`` gives the plain dict underneath (JSON,
    hashing)."""

    __slots__ = ("_data", "_path")

    def __init__(self, data: Mapping, path: str = "scene"):
        object.__setattr__(self, "_data", data)
        object.__setattr__(self, "_path", path)

    @staticmethod
    def _wrap(value: Any, path: str) -> Any:
        if isinstance(value, Mapping):
            return View(value, path)
        if isinstance(value, list):
            return tuple(View._wrap(v, f"{path}[{k}]") for k, v in enumerate(value))
        return value

    def __getitem__(self, key: str) -> Any:
        try:
            value = self._data[key]
        except KeyError:
            raise KeyError(f"{self._path}.{key}: not in the scene") from None
        return self._wrap(value, f"{self._path}.{key}")

    def __getattr__(self, key: str) -> Any:
        try:
            return self[key]
        except KeyError as exc:
            raise AttributeError(exc.args[0]) from None

    def __setattr__(self, key: str, value: Any) -> None:
        raise AttributeError(f"{self._path}: a scene view is read-only")

    def __iter__(self):
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    @property
    def data(self) -> Mapping:
        return self._data

def read_scene(path: str | Path) -> dict:
    """The validated scene a run wrote (``results/<scene>/scene.json``, rule write_scene): every
    default filled, SI units. Stages read this file, never the YAML."""
    import json

    return json.loads(Path(path).read_text())


def load_scene(path: str | Path) -> dict:
    """Read, validate and default-fill a scene YAML file.

    The file is read here only, as plain safe YAML (no tags, no templates), and checked before
    anything else sees it (the Snakefile passes Snakemake the checked result)."""
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_SCENE_BYTES:
            raise SceneError(f"{path}: (file) = {size} bytes: a scene file must be at most "
                             f"{MAX_SCENE_BYTES} bytes")
        with open(path, "rb") as fh:   # bounded: a device or pipe has no size to stat
            raw = fh.read(MAX_SCENE_BYTES + 1)
        if len(raw) > MAX_SCENE_BYTES:
            raise SceneError(f"{path}: (file) = more than {MAX_SCENE_BYTES} bytes: a scene file "
                             f"must be at most {MAX_SCENE_BYTES} bytes")
    except OSError as exc:
        raise SceneError(f"{path}: cannot read the scene file ({exc.strerror or exc})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SceneError(f"{path}: (file): not UTF-8 text (byte {raw[exc.start]:#04x} at offset "
                         f"{exc.start}); a scene is a UTF-8 YAML file") from None
    return validate_scene(parse_scene_text(text, str(path)), str(path))


def scene_file_from(config: dict, configfiles: Iterable[Any], environ: dict) -> str:
    """The scene file a Snakemake call names: ``--config scene_file=FILE``, else the environment's
    ``SLIDECHAIN_SCENE_FILE`` (set by ``make run CONFIG=FILE``), else config/config.yaml.

    ``--configfile`` is refused: Snakemake reads such a file itself, through YTE, before the
    workflow starts (``__use_yte__: true`` makes ``?expr`` values run as Python), so the scene
    would not be checked first. Other ``--config`` keys are refused too: the scene is one file."""
    configfiles = list(configfiles)
    if configfiles:
        names = " ".join(str(f) for f in configfiles)
        raise SceneError(f"{names}: --configfile is not how a scene is given: Snakemake has read "
                         "that file itself, as a YTE template (`?expr` values run as Python), "
                         "before the scene check; use --config scene_file=FILE or make run "
                         "CONFIG=FILE")
    extra = sorted(set(config) - {"scene_file"})
    if extra:
        raise SceneError(f"--config {extra[0]}: unknown entry (the only one is scene_file=FILE; "
                         "every other setting lives in the scene file)")
    if "scene_file" in config:
        value = config["scene_file"]
        if not isinstance(value, str) or not value:
            raise SceneError(f"--config scene_file = {value!r}: must be the path of a scene YAML "
                             "file (Snakemake reads --config values as YAML; for an unusual path "
                             "use make run CONFIG=FILE)")
        return value
    return environ.get("SLIDECHAIN_SCENE_FILE") or str(ROOT / "config" / "config.yaml")


def scene_files(config_dir: str | Path = ROOT / "config") -> list[Path]:
    """Every scene YAML of the project: config.yaml and config/scenes/*.yaml."""
    config_dir = Path(config_dir)
    return [config_dir / "config.yaml"] + sorted((config_dir / "scenes").glob("*.yaml"))


def load_registry(config_dir: str | Path = ROOT / "config") -> dict[str, dict]:
    """All project scenes by scene.name; two files with one name are an error."""
    scenes: dict[str, dict] = {}
    origin: dict[str, Path] = {}
    for path in scene_files(config_dir):
        s = load_scene(path)
        name = s["scene"]["name"]
        if name in scenes:
            raise SceneError(f"{path}: scene.name = {name!r}: already used by {origin[name]}; "
                             "scene names must be unique")
        scenes[name] = s
        origin[name] = path
    return scenes


def check_name_is_its_own(scene: dict, source: str, registry: dict[str, dict],
                          config_dir: str | Path = ROOT / "config") -> None:
    """A scene that takes the name of a shipped scene but is not that scene would overwrite the
    shipped scene's results/<name>/ (and be mixed with them): refused in one line. A file equal
    to the shipped scene (a copy) is allowed: its results are the same."""
    name = scene["scene"]["name"]
    shipped = registry.get(name)
    if shipped is None or shipped == scene:
        return
    where = next((str(p) for p in scene_files(config_dir) if load_scene(p)["scene"]["name"] == name),
                 "a shipped scene")
    raise SceneError(f"{source}: scene.name = {name!r}: the name of the shipped scene {where}, with "
                     f"other values; give this scene its own name (its results would overwrite "
                     f"results/{name}/)")


def check_scene(files: list[Path]) -> int:
    """Check scene files; one line per file: ``FILE: ok`` or the first problem (exit status 1)."""
    status = 0
    for p in files:
        try:
            load_scene(p)
            print(f"{p}: ok")
        except SceneError as exc:
            print(exc, file=sys.stderr)
            status = 1
    return status
