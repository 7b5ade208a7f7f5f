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
