"""The view data of a document freecadcmd wrote: the ``GuiDocument.xml`` it cannot write (it has no GUI).

Each symbol's colour from the kit's colour table (its ``ShapeColor``; a node's
LinkGroup shows its elements in theirs), the symbols hidden (the nodes'
LinkGroups show them where the nodes put them), the model's part and the
LinkGroups shown: without it FreeCAD's GUI opened the nodes' groups hidden.
Plain text into the zip; nothing here runs FreeCAD.
"""

from __future__ import annotations

import zipfile
from collections.abc import Mapping
from pathlib import Path
from xml.sax.saxutils import quoteattr

from armature import archives


def packed_colour(rgba: tuple[float, float, float, float] | list[float]) -> int:
    """FreeCAD's packed colour (``App::PropertyColor``): red, green, blue and
    transparency bytes, red first (0 transparency is opaque)."""
    r, g, b, a = (max(0, min(255, round(c * 255))) for c in rgba)
    return (r << 24) | (g << 16) | (b << 8) | (255 - a)


CAMERA = (
    "OrthographicCamera {\n  viewportMapping ADJUST_CAMERA\n  position 0 0 1\n  orientation 0 0 1  0\n"
    "  aspectRatio 1\n  focalDistance 5\n  height 4.1421356\n\n}\n"
)
"""The camera FreeCAD 0.20's GUI writes for a new document (its reader wants one)."""


def add(document: Path, colours: Mapping[str, tuple[float, float, float, float]], shown: list[str]) -> None:
    """Give a document the view data freecadcmd cannot write (it has no GUI):
    a ``GuiDocument.xml`` in the zip with each symbol's colour (its
    ``ShapeColor``; a LinkGroup shows its elements in theirs) from the kit's colour table,
    the symbols hidden (the nodes' LinkGroups show them where the nodes put them) and
    the model's part and the LinkGroups shown (without it the GUI opened the nodes' parts hidden).

    Args:
        document: the FCStd, rewritten in place (before it is put in place).
        colours: symbol object Name -> (red, green, blue, alpha), 0..1.
        shown: the Names of the model's part and of the LinkGroups.
    """

    def visible(on: bool) -> str:
        return (
            f'                <Property name="Visibility" type="App::PropertyBool" status="1">\n'
            f'                    <Bool value="{"true" if on else "false"}"/>\n'
            f"                </Property>\n"
        )

    providers = "".join(
        f'        <ViewProvider name={quoteattr(name)} expanded="0">\n'
        f'            <Properties Count="2" TransientCount="0">\n'
        f'                <Property name="ShapeColor" type="App::PropertyColor" status="1">\n'
        f'                    <PropertyColor value="{packed_colour(rgba)}"/>\n'
        f"                </Property>\n{visible(False)}"
        f"            </Properties>\n"
        f"        </ViewProvider>\n"
        for name, rgba in colours.items()
    )
    providers += "".join(
        f'        <ViewProvider name={quoteattr(name)} expanded="0">\n'
        f'            <Properties Count="1" TransientCount="0">\n{visible(True)}'
        f"            </Properties>\n"
        f"        </ViewProvider>\n"
        for name in shown
    )
    xml = (
        "<?xml version='1.0' encoding='utf-8'?>\n<Document SchemaVersion=\"1\" HasExpansion=\"1\">\n    <Expand />\n"
        f'    <ViewProviderData Count="{len(colours) + len(shown)}">\n{providers}    </ViewProviderData>\n'
        f"    <Camera settings={quoteattr(CAMERA)}/>\n</Document>\n"
    )
    names = [info.filename for info in archives.check(document)]  # FreeCAD's own output, read as any zip is
    with zipfile.ZipFile(document, "a", compression=zipfile.ZIP_DEFLATED) as z:
        if "GuiDocument.xml" not in names:
            z.writestr("GuiDocument.xml", xml)
