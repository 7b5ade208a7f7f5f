"""Mass properties from the exact solids: a link's mass, centre of mass and inertia, in SI units.

OCCT's volume properties of a part's build123d solid (never a mesh's), at a
density, in the part's own frame; and the small, valid inertial of a link
with no geometry (between the two turns of a two-axis joint), which
:mod:`armature.robots.robot` gives the URDF's and the MJCF's links.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from build123d import Shape

MM = 0.001
"""Metres in a millimetre: the models are in mm, the robot files in SI units."""

_PROPERTIES: dict[int, tuple[object, tuple[float, np.ndarray, np.ndarray]]] = {}
"""id(shape) -> (shape, (volume mm3, centre mm, inertia tensor mm5)): each solid measured once a process."""


GIMBAL_MASS = 1e-6
"""kg: the mass of a link between the two turns of a two-axis joint (one milligram)."""
GIMBAL_INERTIA = 1e-12
"""kg m^2: each principal moment of such a link (about a 1 mg sphere's of 1.6 mm radius)."""


@dataclass(frozen=True)
class Inertial:
    """A link's mass properties in SI units, in the link's frame.

    Attributes:
        mass: kg.
        com: (3,) float, the centre of mass, metres.
        inertia: (3, 3) float, the inertia tensor about the centre of mass,
            along the link's axes, kg m^2 (off-diagonal entries are
            ``-integral(x y dm)``, as URDF's ``ixy`` and MuJoCo's
            ``fullinertia``).
    """

    mass: float
    com: np.ndarray
    inertia: np.ndarray


def mass_properties(shape: Shape) -> tuple[float, np.ndarray, np.ndarray]:
    """OCCT's volume properties of an exact solid, unit density, in its own frame and units (mm).

    Computed once per shape object in a process (the models build each symbol's solid once).

    Returns:
        (volume mm^3, (3,) float centre of mass mm, (3, 3) float inertia tensor about the centre
        of mass, mm^5: OCCT's ``MatrixOfInertia``, whose off-diagonal entries are ``-integral(x y dV)``).

    Raises:
        ValueError: the shape has no volume (not a solid).
    """
    known = _PROPERTIES.get(id(shape))
    if known is not None and known[0] is shape:
        return known[1]
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps

    props = GProp_GProps()
    BRepGProp.VolumeProperties_s(shape.wrapped, props)
    volume = props.Mass()
    if not volume > 0:
        raise ValueError(f"a shape of volume {volume:g} mm^3 has no mass properties (not a solid)")
    c = props.CentreOfMass()
    m = props.MatrixOfInertia()
    inertia = np.array([[m.Value(i, j) for j in (1, 2, 3)] for i in (1, 2, 3)])
    out = (volume, np.array([c.X(), c.Y(), c.Z()]), (inertia + inertia.T) / 2)
    _PROPERTIES[id(shape)] = (shape, out)
    return out


def inertial(shape: Shape, density: float) -> Inertial:
    """The SI mass properties of an exact solid (mm, its own frame) of ``density`` kg/m^3."""
    volume, com, inertia = mass_properties(shape)
    return Inertial(volume * MM**3 * density, com * MM, inertia * MM**5 * density)


def gimbal_inertial() -> Inertial:
    """The inertial of a link between two turns: :data:`GIMBAL_MASS`, :data:`GIMBAL_INERTIA`, at its origin."""
    return Inertial(GIMBAL_MASS, np.zeros(3), np.eye(3) * GIMBAL_INERTIA)
