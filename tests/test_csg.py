"""armature.scad.csg: OpenSCAD's evaluated tree read back as world matrices."""

import numpy as np
import pytest

from armature.scad import csg

TREE = """group() {
multmatrix([[1, 0, 0, 5], [0, 1, 0, -2.5], [0, 0, 1, 1e-05], [0, 0, 0, 1]]) {
text(text = "base@base");
multmatrix([[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 10], [0, 0, 0, 1]]) {
text(text = "arm@link");
}
}
}
"""


def test_markers_get_the_product_of_the_matrices_above_them():
    frames = {f.name: f for f in csg.parse_frames(TREE)}
    assert [f.symbol for f in frames.values()] == ["base", "link"]
    np.testing.assert_array_equal(frames["base"].matrix[:3, 3], (5, -2.5, 1e-5))
    np.testing.assert_allclose(frames["arm"].matrix @ (1, 0, 0, 1), (5, -1.5, 10.00001, 1))


@pytest.mark.parametrize(
    "line, message",
    [
        ("multmatrix([[1, 0, 0], [0, 1, 0], [0, 0, 1]]) {", "not 4x4"),
        ("multmatrix([[1, 0, 0, x], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {", "not a number"),
        ("multmatrix([[1, 0, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]) {", "not 4x4"),
    ],
)
def test_a_malformed_multmatrix_is_refused_by_line(line, message):
    with pytest.raises(ValueError, match=rf"csg line 1: multmatrix .*{message}"):
        csg.parse_frames(line + "\n}\n")


def test_unbalanced_braces_are_refused():
    with pytest.raises(ValueError, match="unbalanced"):
        csg.parse_frames("group() {\n")
    with pytest.raises(ValueError, match="unbalanced"):
        csg.parse_frames("}\n")
