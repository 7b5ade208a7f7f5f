"""armature.colors: the kit's colour table is build123d's Color of every name the models use."""

import pytest
from build123d import Color

from armature import colors, models, poses


@pytest.mark.parametrize("model", models.names())
def test_every_node_colour_is_in_the_table_and_equals_build123ds(model):
    root = models.get(model).build(poses.resolve(model, poses.available(model)[0]))
    for node in root.walk():
        assert node.color in colors.CSS, f"{model}: {node.name}'s colour {node.color!r} is not in colors.CSS"
        assert colors.rgba(node.color) == pytest.approx(tuple(Color(node.color)), abs=1e-6), node.color


def test_a_name_not_in_the_table_is_build123ds_and_an_unknown_one_is_refused():
    assert colors.rgba("red") == pytest.approx((1, 0, 0, 1))
    with pytest.raises(ValueError):
        colors.rgba("not-a-colour")
