"""Colours: each model's one table (its .scad file) reaches OpenSCAD's tree, the 3MF and the glTF alike.

For every model (``armature.models.names()``), in its first shipped pose:
OpenSCAD's CSG (``-o x.csg``: ``color([r, g, b, a])`` around each part, and
around each node's marker with ``show_frames``) gives each drawn node a
colour, and the build123d 3MF and the glTF the kit writes (read back from
the files: the 3MF's base materials, the glTF's ``baseColorFactor``) give
the part of the same name the same RGBA, byte for byte (the 3MF holds bytes).
The CSS table (:data:`armature.hierarchy.colors.CSS`) is held equal to build123d's
``Color`` and to OpenSCAD's own ``color()`` for every one of its 147 names.
"""

from __future__ import annotations

import json
import struct
import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest

from armature import models, paths
from armature.exports import export
from armature.hierarchy import colors, poses
from armature.scad import csg

from conftest import LARGE_POSES, format_models, suite_poses, tool

CORE = "{http://schemas.microsoft.com/3dmanufacturing/core/2015/02}"


def first_pose(model: str) -> str:
    return next(p for p in poses.available(model) if (model, p) not in LARGE_POSES)


def as_bytes(rgba) -> tuple[int, ...]:
    """RGBA 0..1 as the four bytes a 3MF holds."""
    return tuple(round(255 * float(v)) for v in rgba)


def threemf_colours(path: Path) -> dict[str, tuple[int, ...]]:
    """Object name -> RGBA bytes of its base material, read from the 3MF's model XML."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("3D/3dmodel.model"))
    resources = root.find(f"{CORE}resources")
    assert resources is not None, f"{path}: no resources"
    groups = {
        g.get("id"): [b.get("displaycolor", "") for b in g.findall(f"{CORE}base")]
        for g in resources.findall(f"{CORE}basematerials")
    }
    out: dict[str, tuple[int, ...]] = {}
    for obj in resources.findall(f"{CORE}object"):
        if obj.get("pid") is None:
            continue
        hex_colour = groups[obj.get("pid")][int(obj.get("pindex", "0"))].lstrip("#")
        if len(hex_colour) == 6:
            hex_colour += "FF"
        out[obj.get("name", "")] = tuple(int(hex_colour[i : i + 2], 16) for i in range(0, 8, 2))
    return out


def gltf_colours(path: Path) -> dict[str, tuple[int, ...]]:
    """Node name -> RGBA bytes of its mesh's material, read from the GLB's JSON chunk."""
    data = path.read_bytes()
    magic, _, _ = struct.unpack_from("<4sII", data, 0)
    assert magic == b"glTF", f"{path} is not a binary glTF"
    length, kind = struct.unpack_from("<I4s", data, 12)
    assert kind == b"JSON"
    doc = json.loads(data[20 : 20 + length])
    out = {}
    for node in doc["nodes"]:
        if "mesh" not in node:
            continue
        primitives = doc["meshes"][node["mesh"]]["primitives"]
        found = {
            as_bytes(doc["materials"][p["material"]]["pbrMetallicRoughness"]["baseColorFactor"]) for p in primitives
        }
        assert len(found) == 1, f"{path}: node {node['name']} has primitives of {len(found)} colours"
        out[node["name"]] = found.pop()
    return out


@pytest.mark.parametrize("model", format_models())
def test_openscad_3mf_and_gltf_give_every_drawn_node_the_same_colour(model, tmp_path):
    pose_name = first_pose(model)
    job = export.plan(pose_name, model, suite_poses(model))[0]
    root = models.get(model).build(job.pose)
    drawn = [n.name for n in root.walk() if n.drawn]

    frames = csg.node_frames(model, job.pose)
    scad = {name: as_bytes(f.color) for name, f in frames.items() if f.color is not None}
    # The parts themselves (no markers) are tinted as their markers are, in the same order.
    tree = csg.evaluated_tree(model, job.pose, show_frames=False)
    assert [as_bytes(c) for c in csg.tints(tree)] == list(scad.values()), (
        f"{model}: OpenSCAD's parts are not tinted as their node markers"
    )

    written = export.export_build123d(job, tmp_path, root, formats=("3mf", "glb"))
    three_mf = threemf_colours(next(p for p in written if p.suffix == ".3mf"))
    gltf = gltf_colours(next(p for p in written if p.suffix == ".glb"))

    assert sorted(scad) == sorted(drawn), f"{model}: OpenSCAD tints {sorted(set(scad) ^ set(drawn))} unlike the tree"
    for name in drawn:
        assert three_mf.get(name) == scad[name], (
            f"{model} {pose_name}: node {name}: OpenSCAD's color() {scad[name]} but the 3MF's {three_mf.get(name)}"
        )
        assert gltf.get(name) == scad[name], (
            f"{model} {pose_name}: node {name}: OpenSCAD's color() {scad[name]} but the glTF's {gltf.get(name)}"
        )


@pytest.mark.parametrize("model", models.names())
def test_every_symbol_of_the_table_is_drawn_and_every_drawn_one_listed(model):
    root = models.get(model).build(poses.resolve(model, first_pose(model)))
    drawn = {n.symbol for n in root.walk() if n.drawn}
    own = colors.table(model)
    # A model that includes another's .scad (a scene of cars, the tray's figure) draws that model's
    # symbols in that model's colours: its own table lists only its own symbols (a scene's none).
    from armature.exports import symbols

    included = [
        p.stem for p in symbols.scad_sources(paths.scad_file(model)) if p.parent == paths.SCAD_DIR and p.stem != model
    ]
    theirs = {s for m in included for s in colors.table(m)}
    assert set(own) <= drawn, f"{paths.scad_file(model)}: {model}_colours() lists {sorted(set(own) - drawn)}, not drawn"
    assert drawn <= set(own) | theirs, (
        f"{paths.scad_file(model)}: drawn {sorted(drawn - set(own) - theirs)} in no table ({model}, {included})"
    )
    for node in root.walk():
        if node.drawn:
            assert node.color in colors.CSS, f"{model}: {node.name}: {node.color!r}"


def test_the_css_table_is_build123ds_and_openscads(tmp_path):
    from build123d import Color

    names = sorted(colors.CSS)
    assert len(names) == 147
    for name in names:
        assert colors.rgba(name) == pytest.approx(tuple(Color(name)), abs=1e-6), name
    scad = tmp_path / "css.scad"
    scad.write_text("".join(f'color("{n}") translate([{i} * 2, 0, 0]) cube(1);\n' for i, n in enumerate(names)))
    out = tmp_path / "css.csg"
    subprocess.run(
        [tool("openscad"), "--hardwarnings", "-o", str(out), str(scad)], check=True, capture_output=True, timeout=60
    )
    seen = [as_bytes(c) for c in csg.tints(out.read_text())]
    assert seen == [as_bytes(colors.rgba(n)) for n in names]


def test_a_name_outside_the_css_table_is_refused():
    assert colors.rgba("red") == (1.0, 0.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="not a CSS colour name"):
        colors.rgba("gray50")  # OCCT knows it, OpenSCAD does not


@pytest.mark.parametrize(
    "line, why",
    [
        ('    ["base", "gray50"],', "'gray50' is not a CSS colour name"),
        ('    ["base" "slategray"],', 'one \\["symbol", "colour"\\] pair'),
        ('    ["lower_arm", "orange"],', "symbol 'lower_arm' is listed twice"),
    ],
)
def test_a_bad_table_line_is_refused_naming_file_and_line(line, why):
    text = 'function robot_arm_colours() = [\n    ["lower_arm", "orange"],\n' + line + "\n];\n"
    with pytest.raises(ValueError, match=rf"^x\.scad:3: robot_arm_colours\(\): .*{why}"):
        colors.parse_table(text, "robot_arm", "x.scad")


def test_a_table_without_its_end_is_refused():
    with pytest.raises(ValueError, match=r"x\.scad:1: .*no closing"):
        colors.parse_table('function car_colours() = [\n    ["wheel", "dimgray"],\n', "car", "x.scad")


CSG = """group() {
\tcolor([0.25, 0.5, 0.75, 1]) {
\t\tmultmatrix([[1, 0, 0, 5], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {
\t\t\ttext(text = "a@a", size = 10);
\t\t\tcolor([1, 0, 0, 1]) {
\t\t\t\ttext(text = "b@b", size = 10);
\t\t\t}
\t\t}
\t}
\ttext(text = "c@c", size = 10);
\tcolor([0, 0, 1, 0.5]) {
\t\tcube(size = [1, 1, 1], center = false);
\t}
}
"""


def test_csg_reads_the_innermost_colour_of_each_marker_and_the_outermost_groups():
    frames = {f.name: f for f in csg.parse_frames(CSG)}
    assert frames["a"].color == (0.25, 0.5, 0.75, 1.0) and frames["a"].matrix[0, 3] == 5
    assert frames["b"].color == (1.0, 0.0, 0.0, 1.0)
    assert frames["c"].color is None
    assert csg.tints(CSG) == [(0.25, 0.5, 0.75, 1.0), (0.0, 0.0, 1.0, 0.5)]


def test_csg_refuses_a_malformed_colour_naming_the_line():
    with pytest.raises(ValueError, match="csg line 2: color is not"):
        csg.parse_frames("group() {\ncolor([1, 0, 0]) {\n}\n}\n")
