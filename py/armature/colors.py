"""The kit's display colours by name, without importing build123d.

A node's colour is a build123d ``Color`` name (``"steelblue"``): the 3MF's
base materials, the STEP's, the glTF's and the URDF's all come from it. The
3MF of an export whose symbol meshes are cached is written without build123d
(``import build123d`` alone takes 2 to 4 s), so the names the models use are
listed here as the CSS colours they are (bytes 0..255);
tests/test_colors.py holds every node colour of every model equal to
build123d's ``Color`` of the same name. A name not listed is asked of
build123d.
"""

from __future__ import annotations

CSS = {
    "bisque": (255, 228, 196),
    "dimgray": (105, 105, 105),
    "gold": (255, 215, 0),
    "gray": (128, 128, 128),
    "navy": (0, 0, 128),
    "orange": (255, 165, 0),
    "royalblue": (65, 105, 225),
    "slategray": (112, 128, 144),
    "steelblue": (70, 130, 180),
}
"""Colour name -> (red, green, blue) bytes, the names the models use."""


def rgba(name: str) -> tuple[float, float, float, float]:
    """(red, green, blue, alpha), each 0..1, of a colour name.

    Raises:
        ValueError: a name build123d does not know either.
    """
    if name in CSS:
        return (*(c / 255 for c in CSS[name]), 1.0)
    from build123d import Color

    return tuple(float(c) for c in Color(name))
