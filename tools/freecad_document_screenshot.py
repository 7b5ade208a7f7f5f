"""docs/freecad-document.md's screenshots (docs/pictures/freecad-document-<pose>.png), as they were taken.

Run by the FreeCAD 0.20 GUI itself under Xvfb, with a throw-away HOME so that
your own FreeCAD preferences are not touched::

    .venv/bin/armature freecad humanoid --out /tmp/fc
    HOME=$(mktemp -d) QTWEBENGINE_DISABLE_SANDBOX=1 FCSTD=/tmp/fc/humanoid.FCStd POSES=wave,cheer \
        PNG=/tmp/fc/shot xvfb-run -a -s "-screen 0 1280x800x24" freecad tools/freecad_document_screenshot.py
    for p in wave cheer; do convert /tmp/fc/shot-$p.png +dither -colors 64 \
        PNG8:docs/pictures/freecad-document-$p.png; done

It opens the document as File > Open does, selects the model's part (the
property view shows its ``Pose``), opens the ``Pose`` sheet beside the 3D
view, and for each pose of ``POSES`` sets ``Pose`` as a user picks it in
the property view, recomputes, and grabs the screen (ImageMagick's
``import``). The ellipsoids' polyhedra (about 1700 planar faces) are shown
"Shaded" with their edges in their own colour, as tools/freecad_screenshot.py
does for the STEP.
"""

import os
import subprocess

import FreeCAD
import FreeCADGui
from PySide2 import QtCore, QtWidgets

FCSTD = os.environ["FCSTD"]
POSES = os.environ.get("POSES", "wave,cheer").split(",")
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
    # The part is selected so that the property view shows its Pose; its green highlight would hide the colours.
    FreeCAD.ParamGet("User parameter:BaseApp/Preferences/View").SetBool("EnableSelection", False)
    window = FreeCADGui.getMainWindow()
    window.showMaximized()
    FreeCADGui.activateWorkbench("PartWorkbench")
    doc = FreeCAD.openDocument(FCSTD)
    for obj in doc.Objects:
        shape = getattr(obj, "Shape", None)
        if obj.TypeId == "Part::Feature" and shape is not None and len(shape.Faces) > MANY_FACES:
            vo = obj.ViewObject
            vo.DisplayMode = "Shaded"
            vo.LineColor = vo.ShapeColor
    FreeCADGui.ActiveDocument.getObject("Pose").doubleClicked()  # the sheet's view, as a double click opens it
    QtCore.QTimer.singleShot(2000, arrange)


@_guarded
def arrange():
    window = FreeCADGui.getMainWindow()
    mdi = window.findChild(QtWidgets.QMdiArea)
    for sub in mdi.subWindowList():
        if "Start page" in sub.windowTitle():
            sub.close()
    mdi.setViewMode(QtWidgets.QMdiArea.SubWindowView)
    mdi.tileSubWindows()
    width, height = mdi.width() - 4, mdi.height() - 4
    for sub in mdi.subWindowList():  # the sheet on the left, the 3D view on the right
        left = sub.windowTitle().startswith("Pose")
        sub.setGeometry(0 if left else width * 2 // 5, 0, width * 2 // 5 if left else width * 3 // 5, height)
    for dock in window.findChildren(QtWidgets.QDockWidget):
        if dock.windowTitle() == "Combo View":
            window.resizeDocks([dock], [330], QtCore.Qt.Horizontal)
            for split in dock.findChildren(QtWidgets.QSplitter):
                split.setSizes([380, 420])
    for tree in window.findChildren(QtWidgets.QTreeWidget):
        tree.expandToDepth(2)
        tree.resizeColumnToContents(0)
    pose(0)


def pose(i):
    @_guarded
    def choose():
        doc = FreeCAD.ActiveDocument
        root = doc.getObject("Model")
        root.Pose = POSES[i]  # what picking it in the property view does
        doc.recompute()
        FreeCADGui.Selection.clearSelection()
        FreeCADGui.Selection.addSelection(doc.Name, root.Name)
        view = next(iter(FreeCADGui.ActiveDocument.mdiViewsOfType("Gui::View3DInventor")))
        view.viewIsometric()
        view.fitAll()
        QtCore.QTimer.singleShot(2500, lambda: shoot(i))

    choose()


def shoot(i):
    try:
        subprocess.run(["import", "-window", "root", f"{PNG}-{POSES[i]}.png"], check=True)
        if i + 1 < len(POSES):
            pose(i + 1)
        else:
            os._exit(0)
    except BaseException:
        import traceback

        traceback.print_exc()
        os._exit(1)


QtCore.QTimer.singleShot(3000, load)
