"""Frames: OpenSCAD's translate() and rotate() as placements, numpy first.

A Python model's chain reads like its .scad file's::

    translate([0, 0, SHOULDER_HEIGHT]) rotate([0, phi, 0])       // OpenSCAD
    translate((0, 0, SHOULDER_HEIGHT)) * rotate((0, phi, 0))     # Python

Each is a :class:`Place` whose (4, 4) matrix is numpy's, so a tree's frames
need no build123d (a slow import); :meth:`Place.to_location` makes the
build123d Location, factor by factor, where a solid is moved or an assembly
built.

OpenSCAD's ``rotate([x, y, z])`` is extrinsic X, Y, Z (``Rz(z) Ry(y) Rx(x)``);
build123d's ``Rot(x, y, z)`` is intrinsic XYZ, another rotation for the same
numbers, so :func:`rotate` uses ``Extrinsic.XYZ``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from build123d import Location


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(math.radians(a)), math.sin(math.radians(a))
    return np.array([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1.0]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(math.radians(a)), math.sin(math.radians(a))
    return np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(math.radians(a)), math.sin(math.radians(a))
    return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])


def axis_matrix(axis: Sequence[float], degrees: float) -> np.ndarray:
    """(4, 4) float: a turn of ``degrees`` about the unit ``axis`` through the origin (Rodrigues)."""
    k = np.asarray(axis, dtype=float)
    k = k / np.linalg.norm(k)
    a = math.radians(degrees)
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    m = np.eye(4)
    m[:3, :3] = np.eye(3) + math.sin(a) * cross + (1 - math.cos(a)) * cross @ cross
    return m


@dataclass(frozen=True, eq=False)
class Place:
    """A rigid placement: OpenSCAD's ``translate``/``rotate`` (or a product of them).

    Attributes:
        matrix: (4, 4) float, the homogeneous matrix (numpy).
        factors: how build123d makes it: ``("translate", (x, y, z))``,
            ``("rotate", (x, y, z))``, ``("joint", Joint)`` and
            ``("location", Location)`` steps, parent side first
            (:meth:`to_location`).
    """

    matrix: np.ndarray
    factors: tuple[tuple[str, Any], ...] = ()

    def __mul__(self, other: Any) -> Any:
        """``place * place`` is their product; ``place * shape`` the shape moved
        (as build123d's ``Location * Shape``); ``place * [shapes]`` each moved."""
        if isinstance(other, Place):
            return Place(self.matrix @ other.matrix, self.factors + other.factors)
        if isinstance(other, (list, tuple)):
            return [self * s for s in other]
        return other.moved(self.to_location())

    def to_location(self) -> Location:
        """The build123d Location, made by build123d from :attr:`factors`."""
        from build123d import Extrinsic, Location

        out = Location()
        for kind, v in self.factors:
            if kind == "translate":
                out = out * Location(v)
            elif kind == "rotate":
                out = out * Location((0.0, 0.0, 0.0), v, Extrinsic.XYZ)
            elif kind == "location":
                out = out * v
            else:
                out = out * v.location
        return out


IDENTITY = Place(np.eye(4))


def from_location(location: Location) -> Place:
    """A :class:`Place` of a build123d Location (its matrix read from OCCT)."""
    return Place(matrix(location), (("location", location),))


def translate(v: Sequence[float]) -> Place:
    """OpenSCAD's ``translate(v)``: a placement moved by ``v`` = (x, y, z) mm."""
    x, y, z = (float(c) for c in v)
    m = np.eye(4)
    m[:3, 3] = (x, y, z)
    return Place(m, (("translate", (x, y, z)),))


def rotate(a: Sequence[float] | float) -> Place:
    """OpenSCAD's ``rotate(a)``: about X, then Y, then Z (fixed axes), degrees.

    A single number turns about Z, as ``rotate(a)`` does in OpenSCAD.
    """
    if isinstance(a, (int, float)):
        a = (0.0, 0.0, float(a))
    x, y, z = (float(c) for c in a)
    return Place(_rz(z) @ _ry(y) @ _rx(x), (("rotate", (x, y, z)),))


def matrix(location: Place | Location) -> np.ndarray:
    """The (4, 4) float homogeneous matrix (a copy) of a :class:`Place` or a build123d Location."""
    if isinstance(location, Place):
        return location.matrix.copy()
    t = location.wrapped.Transformation()
    m = np.eye(4)
    for i in range(3):
        for j in range(4):
            m[i, j] = t.Value(i + 1, j + 1)
    return m


JOINT_KINDS = ("revolute", "continuous", "prismatic")


@dataclass(frozen=True)
class Joint:
    """A joint's motion, one factor of a node's placement (:class:`armature.hierarchy.tree.Node`'s
    chain): a turn about a unit axis (``revolute``, ``continuous``) or a slide along it (``prismatic``).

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

    Raises:
        ValueError: a kind not in :data:`JOINT_KINDS`, or an axis that is not a unit vector.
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
        if not math.isclose(math.hypot(*self.axis), 1.0, rel_tol=1e-9, abs_tol=1e-8):
            raise ValueError(f"joint {self.name!r}: axis {self.axis} is not a unit vector")
        if not self.parameter:
            object.__setattr__(self, "parameter", self.name)

    @property
    def place(self) -> Place:
        """The joint's motion at its value, as a :class:`Place`."""
        if self.kind == "prismatic":
            m = np.eye(4)
            m[:3, 3] = [float(self.value) * float(c) for c in self.axis]
        else:
            m = axis_matrix(self.axis, self.value)
        return Place(m, (("joint", self),))

    @property
    def location(self) -> Location:
        """The joint's motion at its value, as a build123d Location (OCCT's gp_Trsf)."""
        from build123d import Location
        from OCP.gp import gp_Ax1, gp_Dir, gp_Pnt, gp_Trsf, gp_Vec
        from OCP.TopLoc import TopLoc_Location

        trsf = gp_Trsf()
        if self.kind == "prismatic":
            trsf.SetTranslation(gp_Vec(*(float(self.value) * float(c) for c in self.axis)))
        else:
            trsf.SetRotation(gp_Ax1(gp_Pnt(0, 0, 0), gp_Dir(*map(float, self.axis))), math.radians(self.value))
        return Location(TopLoc_Location(trsf))


def turn(
    name: str, value: float, axis: Sequence[float], *, parameter: str = "", ratio: float = 1.0, continuous: bool = False
) -> Joint:
    """A revolute (or continuous) joint: turn by ``value`` degrees about ``axis``."""
    return Joint(name, "continuous" if continuous else "revolute", _axis(axis), float(value), parameter, ratio)


def slide(name: str, value: float, axis: Sequence[float], *, parameter: str = "") -> Joint:
    """A prismatic joint: slide by ``value`` mm along ``axis``."""
    return Joint(name, "prismatic", _axis(axis), float(value), parameter)


def _axis(axis: Sequence[float]) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in axis)
    return (x, y, z)


def compose(chain: Sequence[Place | Joint]) -> Place:
    """The product of a chain of Places and Joints, parent side first."""
    out = IDENTITY
    for factor in chain:
        out = out * (factor.place if isinstance(factor, Joint) else factor)
    return out
