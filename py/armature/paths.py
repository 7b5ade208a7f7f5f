"""Where the kit's files live: scad/, poses/ and exports/ of the checkout.

The package is installed editable from ``py/``; the OpenSCAD models and the
pose files stay at the top of the checkout, so the root is found from this
file, or from the ``ARMATURE_ROOT`` environment variable when set.
"""

from __future__ import annotations

import os
from pathlib import Path

ROOT: Path = Path(os.environ.get("ARMATURE_ROOT") or Path(__file__).resolve().parents[2])
SCAD_DIR: Path = ROOT / "scad"
POSES_DIR: Path = ROOT / "poses"
EXPORTS_DIR: Path = ROOT / "exports"


def scad_file(model: str) -> Path:
    """The OpenSCAD entry file of ``model``: ``scad/<model>.scad``."""
    return SCAD_DIR / f"{model}.scad"


def pose_file(model: str) -> Path:
    """The pose file (Customizer parameter sets) of ``model``: ``poses/<model>.json``."""
    return POSES_DIR / f"{model}.json"
