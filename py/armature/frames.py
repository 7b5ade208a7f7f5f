"""Frames: OpenSCAD's translate() and rotate() as build123d Locations.

A model's chain is written with these two, so that each line of a Python
model reads like the line of its .scad file::

    translate([0, 0, SHOULDER_HEIGHT]) rotate([0, phi, 0])       // OpenSCAD
    translate((0, 0, SHOULDER_HEIGHT)) * rotate((0, phi, 0))     # Python

The classic trap (reference.md): OpenSCAD's ``rotate([x, y, z])`` is extrinsic
X then Y then Z, the matrix ``Rz(z) Ry(y) Rx(x)``; build123d's ``Rot(x, y, z)``
defaults to intrinsic XYZ, ``Rx Ry Rz``, a different rotation for the same
numbers. :func:`rotate` uses ``Extrinsic.XYZ``, which equals OpenSCAD's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from build123d import Extrinsic, Location


def translate(v: Sequence[float]) -> Location:
    """OpenSCAD's ``translate(v)``: a Location moved by ``v`` = (x, y, z) mm."""
    x, y, z = (float(c) for c in v)
    return Location((x, y, z))


def rotate(a: Sequence[float] | float) -> Location:
    """OpenSCAD's ``rotate(a)``: about X, then Y, then Z (fixed axes), degrees.

    A single number turns about Z, as ``rotate(a)`` does in OpenSCAD.
    """
    if isinstance(a, (int, float)):
        a = (0.0, 0.0, float(a))
    x, y, z = (float(c) for c in a)
    return Location((0.0, 0.0, 0.0), (x, y, z), Extrinsic.XYZ)


def matrix(location: Location) -> np.ndarray:
    """The 4x4 homogeneous matrix of a Location.

    Returns:
        (4, 4) float array; the last row is (0, 0, 0, 1).
    """
    t = location.wrapped.Transformation()
    m = np.eye(4)
    for i in range(3):
        for j in range(4):
            m[i, j] = t.Value(i + 1, j + 1)
    return m


JOINT_KINDS = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class Joint:
    """A joint's motion, one factor of a node's placement: a turn about a unit
    axis (``revolute``, ``continuous``) or a slide along it (``prismatic``).

    A model writes a node's placement as a chain of Locations and Joints
    (``(translate((0, 0, 56)), Joint("phi", "revolute", (0, 1, 0), phi))``);
    the node's local matrix is their product (:class:`armature.tree.Node`),
    and the URDF (:mod:`armature.urdf`) takes its joints, origins and axes
    from the same chain.

    Attributes:
        name: the joint's name; the Customizer parameter's where it drives
            this one joint (``phi``), else ``<node>_<what>``.
        kind: ``"revolute"``, ``"continuous"`` or ``"prismatic"``.
        axis: the unit axis, in the frame the joint acts in (after the
            factors before it): ``(0, -1, 0)`` turns about -Y.
        value: degrees (a turn) or millimetres (a slide).
        parameter: the Customizer parameter whose value drives it; default
            ``name``.
        ratio: ``value = ratio * parameter's value`` (the car's wheel spin:
            degrees per millimetre driven); 1 for a joint the parameter
            drives directly.
    """

    name: str
    kind: str
    axis: tuple[float, float, float]
    value: float
    parameter: str = ""
    ratio: float = 1.0

    def __post_init__(self) -> None:
        if self.kind not in JOINT_KINDS:
            raise ValueError(f"joint {self.name!r}: kind {self.kind!r} is not one of {', '.join(JOINT_KINDS)}")
        if not np.isclose(np.linalg.norm(self.axis), 1.0):
            raise ValueError(f"joint {self.name!r}: axis {self.axis} is not a unit vector")
        if not self.parameter:
            object.__setattr__(self, "parameter", self.name)

    @property
    def location(self) -> Location:
        """The joint's motion at its value, as a Location."""
        from OCP.gp import gp_Ax1, gp_Dir, gp_Pnt, gp_Trsf, gp_Vec
        from OCP.TopLoc import TopLoc_Location

        trsf = gp_Trsf()
        if self.kind == "prismatic":
            trsf.SetTranslation(gp_Vec(*(float(self.value) * float(c) for c in self.axis)))
        else:
            trsf.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(*map(float, self.axis))), math.radians(self.value))
        return Location(TopLoc_Location(trsf))


def turn(name: str, value: float, axis: Sequence[float], *, parameter: str = "", ratio: float = 1.0,
         continuous: bool = False) -> Joint:
    """A revolute (or continuous) joint: turn by ``value`` degrees about ``axis``."""
    return Joint(name, "continuous" if continuous else "revolute", tuple(float(c) for c in axis), float(value),
                 parameter, ratio)


def slide(name: str, value: float, axis: Sequence[float], *, parameter: str = "") -> Joint:
    """A prismatic joint: slide by ``value`` mm along ``axis``."""
    return Joint(name, "prismatic", tuple(float(c) for c in axis), float(value), parameter)


def compose(chain: Sequence[Location | Joint]) -> Location:
    """The product of a chain of Locations and Joints, parent side first."""
    out = Location()
    for factor in chain:
        out = out * (factor.location if isinstance(factor, Joint) else factor)
    return out
