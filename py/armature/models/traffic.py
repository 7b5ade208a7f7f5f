"""A traffic queue in build123d: the twin of ``scad/traffic.scad``.

::

    M_car<i>         = T(i * spacing * QUEUE_AXIS)
    M_car<i>_chassis = M_car<i> * R_z(heading) * T(distance, 0, 0)

The lecture's linear array of one symbol, the car of
:mod:`armature.models.car`: ``count`` cars in a queue along -X (``car0``
leads), every one driven by the same joints, every node name prefixed
``car<i>_``. The cars are built by :func:`armature.models.car.car` (no copy
of the car's geometry here), and the whole scene instances two shapes: one
chassis and one wheel, built once and shared by every car.
"""

from __future__ import annotations

from collections.abc import Mapping

from armature.hierarchy import frames
from armature.hierarchy.tree import Node, instance_array
from armature.models import Model
from armature.models import car as _car

NAME = "traffic"

QUEUE_AXIS = (-1, 0, 0)

INSTANCES = {
    "count": "count",
    "name": ["car", {"formula": "i"}],
    "place": [["*", "i", "spacing", float(c)] for c in QUEUE_AXIS],
}
"""The layout as formulas for the browser page (:mod:`armature.view.description`): ``count`` cars,
``car<i>`` at ``i * spacing * QUEUE_AXIS``, as :func:`traffic` places them (the description is checked
against the tree)."""


def build(pose: Mapping[str, float]) -> Node:
    """The posed queue: ``traffic(count, spacing, distance, steer, heading)``.

    Args:
        pose: parameter -> value, with ``count`` and ``spacing`` (mm) of the
            scene and the car's joints ``distance`` (mm), ``steer`` and
            ``heading`` (degrees) (:func:`armature.hierarchy.poses.resolve` gives a
            checked one).

    Returns:
        The root node, ``traffic``.
    """
    return traffic(int(pose["count"]), pose["spacing"], pose["distance"], pose["steer"], pose["heading"])


def traffic(count: int, spacing: float, distance: float = 0, steer: float = 0, heading: float = 0) -> Node:
    """Node ``traffic``, the scene's frame, and ``count`` cars in a linear array.

    Node ``car<i>`` (symbol ``car``, no geometry) is the i-th instance
    transform, ``i * spacing`` along :data:`QUEUE_AXIS`, like
    ``linear_array`` of the lib; the car hangs from it.

    Args:
        count: number of cars (at least 1).
        spacing: distance between neighbouring cars, mm.
        distance: distance every car has driven along its heading, mm.
        steer: front wheel steering of every car, degrees; positive turns left.
        heading: turn of every car about Z at its place, degrees.

    Returns:
        The root node, ``traffic``.

    Raises:
        ValueError: ``count`` below 1.
    """
    return instance_array(
        "traffic",
        "car",
        count,
        lambda i: frames.translate(tuple(i * spacing * c for c in QUEUE_AXIS)),
        lambda i, prefix: _car.car(distance, steer, heading, prefix=prefix),
    )


MODEL = Model(NAME, build, instances=INSTANCES)
"""What the kit reads of this model (:class:`armature.models.Model`)."""
