"""armature.meshes.canonical: one pose exported twice gives byte-identical files."""

import re
import struct
import zipfile

import numpy as np
import pytest
import trimesh

from armature.comparison.surfaces import union_meshes
from armature.exports import export
from armature.meshes import canonical

from conftest import snapshot


@pytest.fixture(scope="module")
def two_exports(tmp_path_factory):
    (job,) = export.plan("fold", "robot_arm")
    outs = [tmp_path_factory.mktemp(f"run{i}") for i in (1, 2)]
    for out in outs:
        export.export(job, out)
    return outs


def test_exporting_twice_gives_identical_bytes(two_exports):
    first, second = (snapshot(d) for d in two_exports)
    assert len(first) == 4 and first == second


def test_canonical_stl_keeps_the_mesh(two_exports, tmp_path):
    path = two_exports[0] / "robot_arm-fold-openscad.stl"
    data = path.read_bytes()
    assert data[:80] == canonical.STL_HEADER
    (count,) = struct.unpack("<I", data[80:84])
    records = [data[84 + 50 * i : 134 + 50 * i] for i in range(count)]
    assert records == sorted(records)
    floats = np.frombuffer(b"".join(r[:48] for r in records), dtype="<f4")
    assert not np.any(np.signbit(floats) & (floats == 0)), "a -0 in the STL"
    assert canonical.stl_bytes(data) == data
    assert trimesh.load_mesh(path).is_watertight


_COORDINATE = re.compile(rb'\s[xyz]="([^"]+)"')


def negative_zeros(xml: bytes) -> list[bytes]:
    """Every vertex coordinate of a 3MF model that is a zero with a minus sign,
    in whatever form its writer prints it (OpenSCAD ``-0.000000``, lib3mf ``-0``)."""
    return [v for v in _COORDINATE.findall(xml) if v.startswith(b"-") and float(v) == 0]


def test_the_negative_zero_check_sees_both_writers_forms():
    xml = b'<vertex x="-0.000000" y="0" z="-0"/><vertex x="-0.5" y="-0.000001" z="1"/>'
    assert negative_zeros(xml) == [b"-0.000000", b"-0"]


@pytest.mark.parametrize("impl", ["openscad", "build123d"])
def test_canonical_3mf_reads_as_the_same_mesh_without_negative_zeros(two_exports, impl):
    """fold turns the base by 90 degrees: sines and cosines of 0 and 90 give -0s."""
    path = two_exports[0] / f"robot_arm-fold-{impl}.3mf"
    stl = trimesh.load_mesh(two_exports[0] / f"robot_arm-fold-{impl}.stl")
    parts = list(trimesh.load_scene(path).geometry.values())  # one object per part, both writers
    assert len(parts) == 4 and all(p.is_watertight for p in parts)
    assert union_meshes(parts).volume == pytest.approx(stl.volume, rel=1e-4)
    xml = zipfile.ZipFile(path).read("3D/3dmodel.model")
    assert len(_COORDINATE.findall(xml)) > 100
    assert negative_zeros(xml) == []


def test_shuffled_facets_come_back_in_one_order(tmp_path):
    mesh = trimesh.creation.box((1, 2, 3))
    a, b = tmp_path / "a.stl", tmp_path / "b.stl"
    mesh.export(a)
    trimesh.Trimesh(mesh.vertices, mesh.faces[::-1]).export(b)
    assert a.read_bytes() != b.read_bytes()
    assert canonical.rewrite(a).read_bytes() == canonical.rewrite(b).read_bytes()


def test_not_a_binary_stl_is_refused():
    with pytest.raises(ValueError, match="not a binary STL"):
        canonical.stl_bytes(b"solid ascii\n" * 10)


def _unbalanced_entities(text: str) -> list[str]:
    """The DATA section's entities whose parentheses do not balance (strings skipped)."""
    data = text.split("DATA;", 1)[1].rsplit("ENDSEC;", 1)[0]
    bad = []
    for entity in re.sub(r"'[^']*'", "''", data).split(";"):
        if entity.count("(") != entity.count(")"):
            bad.append(entity.strip()[:120])
    return bad


def test_the_canonical_step_keeps_every_entity_well_formed(tmp_path):
    """OCCT wraps a NEXT_ASSEMBLY_USAGE_OCCURRENCE where its width reaches the
    80th column; renumbered and unwrapped, each entity must keep its one
    closing parenthesis (an extra one made OCCT's reader count a syntax
    failure per part, and FreeCAD print it)."""
    from armature import models
    from armature.formats.step import write_step
    from armature.hierarchy import poses

    root = models.get("car").build(poses.resolve("car", "turn_left"))
    path = write_step(root, tmp_path / "car.step")
    text = path.read_text()
    occurrences = re.findall(r"NEXT_ASSEMBLY_USAGE_OCCURRENCE\('(\d+)'", text)
    assert occurrences == [str(i) for i in range(1, len(occurrences) + 1)] and len(occurrences) == 10
    assert _unbalanced_entities(text) == []
    wrapped = (
        "#9 = NEXT_ASSEMBLY_USAGE_OCCURRENCE('7','left_upper_arm','',#27,\n  #156467,$);\n"
        "#10 = NEXT_ASSEMBLY_USAGE_OCCURRENCE('3','head','',#27,#64294,$);\n"
    )
    assert canonical.step_bytes(wrapped.encode()).decode() == (
        "#9 = NEXT_ASSEMBLY_USAGE_OCCURRENCE('1','left_upper_arm','',#27,#156467,$);\n"
        "#10 = NEXT_ASSEMBLY_USAGE_OCCURRENCE('2','head','',#27,#64294,$);\n"
    )
