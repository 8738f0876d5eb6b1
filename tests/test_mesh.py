"""Mesh stage (gmsh): region areas, boundary tagging, tags shared with FreeFEM, determinism.

Reference values are exact: the area of each layer is the shoelace area of its polygon, and
the tagged boundary must be the whole outer boundary of the triangulation (tolerance 1e-9
relative: the mesh reproduces straight-sided polygons exactly, so only rounding remains).
"""
from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import meshio
import numpy as np
import pytest

from slidechain.mesh import slope as mh
from slidechain.core import scene as sc
from slidechain.core.geometry import polygon_area

ROOT = Path(__file__).resolve().parent.parent
SCENES = {p.stem if p.parent.name == "scenes" else "config": p for p in sc.scene_files()}


@pytest.fixture(scope="module")
def meshes(tmp_path_factory):
    out = {}
    for key, path in SCENES.items():
        scene = sc.load_scene(path)
        d = tmp_path_factory.mktemp(key)
        summary = mh.build(scene, d)
        out[key] = (scene, d, summary)
    return out


@pytest.mark.parametrize("key", sorted(SCENES))
def test_region_areas_equal_polygon_areas(meshes, key):
    scene, d, summary = meshes[key]
    m = meshio.read(d / "mesh.msh", file_format="gmsh")
    tri = m.get_cells_type("triangle")
    region = m.get_cell_data("gmsh:physical", "triangle")
    area, _ = mh.triangle_quality(m.points, tri)
    for i, layer in enumerate(scene["section"]["layers"]):
        exact = abs(polygon_area(sc.layer_polygon(scene, i)))
        got = area[region == sc.REGION_TAG0 + i].sum()
        assert got == pytest.approx(exact, rel=1e-9), layer["name"]
        assert summary["regions"][layer["name"]]["area"] == pytest.approx(exact, rel=1e-9)
    assert set(np.unique(region)) == {sc.REGION_TAG0 + i for i in range(len(scene["section"]["layers"]))}


def _boundary_edges(tri: np.ndarray) -> set[tuple[int, int]]:
    edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    uniq, count = np.unique(edges, axis=0, return_counts=True)
    return {tuple(e) for e in uniq[count == 1]}


@pytest.mark.parametrize("key", sorted(SCENES))
def test_tagged_boundary_covers_the_whole_boundary(meshes, key):
    scene, d, summary = meshes[key]
    m = meshio.read(d / "mesh.msh", file_format="gmsh")
    topo = _boundary_edges(m.get_cells_type("triangle"))
    lines = m.get_cells_type("line")
    ltag = m.get_cell_data("gmsh:physical", "line")
    tagged = {tuple(sorted(e)) for e in lines}
    assert tagged == topo  # every boundary edge tagged, no interior edge tagged
    assert len(tagged) == len(lines)  # and each exactly once
    # each segment has edges, and its length equals the length of the pieces it claims
    for k, b in enumerate(scene["boundaries"]):
        tag = sc.BOUNDARY_TAG0 + k
        exact = sum(np.hypot(p.p1[0] - p.p0[0], p.p1[1] - p.p0[1])
                    for p in sc.outer_pieces(scene) if sc.segment_of(scene, p) == [k])
        got = summary["boundaries"][b["name"]]["length"]
        assert np.sum(ltag == tag) > 0
        assert got == pytest.approx(exact, rel=1e-9), b["name"]


def test_tags_match_the_freefem_include(meshes):
    scene, d, _ = meshes["config"]
    tags = json.loads((d / "tags.json").read_text())
    assert tags == mh.tag_table(scene)
    idp = (d / "tags.idp").read_text()
    for name, tag in tags["boundaries"].items():
        assert re.search(rf"^int bc{sc.camel(name)} = {tag};$", idp, re.M)
    for name, tag in tags["regions"].items():
        assert re.search(rf"^int rg{sc.camel(name)} = {tag};$", idp, re.M)
    labels = re.search(r"boundaryLabels = \[(.*)\]", idp).group(1)
    assert [int(v) for v in labels.split(",")] == list(tags["boundaries"].values())


@pytest.mark.parametrize("key", ["config", "griffiths_lane_ex1"])
def test_freefem_reads_labels_and_regions(meshes, key, freefem):
    scene, d, summary = meshes[key]
    env_inc = f"{ROOT / 'freefem' / 'include'};{d}"
    r = subprocess.run([freefem, "-nw", "-ne", str(ROOT / "freefem" / "check_mesh.edp"),
                        "-mesh.dir", str(d)], capture_output=True, text=True,
                       env={**__import__("os").environ, "FF_INCLUDEPATH": env_inc})
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    vals = {}
    for line in r.stdout.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0] in ("label", "region"):
            vals[(parts[0], int(parts[1]))] = float(parts[2])
        elif len(parts) == 2 and parts[0] in ("nodes", "triangles", "untagged_edges"):
            vals[parts[0]] = int(parts[1])
    assert vals["nodes"] == summary["nodes"]
    assert vals["triangles"] == summary["triangles"]
    assert vals["untagged_edges"] == 0
    for name, b in summary["boundaries"].items():
        assert vals[("label", b["tag"])] == pytest.approx(b["length"], rel=1e-5), name
    for name, reg in summary["regions"].items():
        assert vals[("region", reg["tag"])] == pytest.approx(reg["polygon_area"], rel=1e-5), name


def test_mesh_is_deterministic(meshes, tmp_path):
    scene, d, _ = meshes["config"]
    mh.build(scene, tmp_path)
    assert (tmp_path / "mesh.msh").read_bytes() == (d / "mesh.msh").read_bytes()


def test_park_mesh_is_of_the_papers_order(meshes):
    # Seed paper, section 3.1: 3777 triangles and 2005 nodes for the Park section
    # (config/scenes/park.yaml; the default scene is Ruedlingen). Same order: within 25 %.
    _, d, summary = meshes["park"]
    assert summary["triangles"] == pytest.approx(3777, rel=0.25)
    assert summary["nodes"] == pytest.approx(2005, rel=0.25)
    assert summary["min_angle_deg"] > 15.0
    head = (d / "mesh.msh").read_text()[:60]
    assert head.startswith("$MeshFormat\n2.2 0 8")


def test_park_mesh_is_refined_at_the_surface(meshes):
    scene, d, _ = meshes["park"]
    m = meshio.read(d / "mesh.msh", file_format="gmsh")
    tri = m.get_cells_type("triangle")
    area, _ = mh.triangle_quality(m.points, tri)
    centre = m.points[tri].mean(axis=1)
    region = m.get_cell_data("gmsh:physical", "triangle")
    depth = np.array([sc.interp(scene["section"]["surface"], x) - y for x, y, _ in centre])
    sand = region == sc.REGION_TAG0
    near = np.median(area[sand & (depth < 0.03)])
    deep = np.median(area[sand & (depth > 0.3)])
    assert near < 0.6 * deep
