"""The FreeCAD screenshot of docs/freecad.md (docs/pictures/freecad-humanoid.png), as it was taken.

Run by the FreeCAD 0.20 GUI itself under Xvfb, with a throw-away HOME so that
your own FreeCAD preferences are not touched::

    .venv/bin/armature export humanoid wave --only build123d --format step --out /tmp/fc
    HOME=$(mktemp -d) QTWEBENGINE_DISABLE_SANDBOX=1 STEP=/tmp/fc/humanoid-wave-build123d.step \
        PNG=/tmp/fc/shot.png xvfb-run -a -s "-screen 0 1024x768x24" freecad tools/freecad_screenshot.py
    convert /tmp/fc/shot.png -crop 800x480+0+145 +repage +dither -colors 48 \
        PNG8:docs/pictures/freecad-humanoid.png

It unticks the one preference docs/freecad.md names ("Enable STEP Compound
merge"), imports the STEP as File > Import does (``ImportGui.insert``),
expands the tree, and grabs the screen (ImageMagick's ``import``). The
torso's and head's ellipsoids are polyhedra of about 1700 planar faces (as
OpenSCAD facets them, :func:`armature.solids.shapes.ellipsoid`): in FreeCAD's
default "Flat Lines" every face's edges are drawn in black, which made the
head a black ball; solids of more than :data:`MANY_FACES` faces are shown
"Shaded" with their edges in their own colour, as a user would switch them.
"""

import os
import subprocess

import FreeCAD
import FreeCADGui
from PySide2 import QtCore, QtWidgets

STEP = os.environ["STEP"]
PNG = os.environ["PNG"]
MANY_FACES = 100


def _guarded(step):
    def run():
        try:
            step()
        except BaseException:
            import traceback

            traceback.print_exc()
            os._exit(1)

    return run


@_guarded
def load():
    FreeCAD.ParamGet("User parameter:BaseApp/Preferences/Mod/Import/hSTEP").SetBool("ReadShapeCompoundMode", False)
    FreeCADGui.getMainWindow().showMaximized()
    FreeCADGui.activateWorkbench("PartWorkbench")
    import ImportGui

    doc = FreeCAD.newDocument("humanoid_wave")
    ImportGui.insert(STEP, doc.Name)
    doc.recompute()
    QtCore.QTimer.singleShot(3000, arrange)


@_guarded
def arrange():
    view = FreeCADGui.ActiveDocument.ActiveView
    for obj in FreeCAD.ActiveDocument.Objects:
        shape = getattr(obj, "Shape", None)
        view_object = obj.ViewObject
        if obj.TypeId != "Part::Feature" or view_object is None or shape is None:
            continue  # groups and links show their solid's own mode
        if len(shape.Faces) > MANY_FACES:
            view_object.DisplayMode = "Shaded"
            view_object.LineColor = view_object.ShapeColor  # what a link to it draws, too
            view_object.PointColor = view_object.ShapeColor
    view.viewIsometric()
    window = FreeCADGui.getMainWindow()
    for dock in window.findChildren(QtWidgets.QDockWidget):
        if dock.windowTitle() == "Combo View":
            window.resizeDocks([dock], [300], QtCore.Qt.Horizontal)
            for split in dock.findChildren(QtWidgets.QSplitter):
                split.setSizes([1000, 1])
    for tree in window.findChildren(QtWidgets.QTreeWidget):
        tree.expandAll()
        tree.resizeColumnToContents(0)
    view.fitAll()
    QtCore.QTimer.singleShot(3000, shoot)


@_guarded
def shoot():
    subprocess.run(["import", "-window", "root", PNG], check=True)
    os._exit(0)


QtCore.QTimer.singleShot(4000, load)
