"""Run by FreeCAD's own Python (``freecadcmd tests/freecad_step_parts.py``), not pytest.

Imports each STEP file of the job list into a new document, as FreeCAD's STEP
importer does with the preferences docs/freecad.md asks a user to set, and
writes what FreeCAD made: every object's type, label, volume (not a
group's), for a group its elements' labels, and for a link the label of
the object it links to.

Environment: ``ARMATURE_FREECAD_JOBS`` names a JSON file
``[{"step": path, "prefs": {"hSTEP/ReadShapeCompoundMode": false, ...}}, ...]``
(preference paths below ``Preferences/Mod/Import``);
``ARMATURE_FREECAD_OUT`` the JSON file to write, ``{path: [object, ...]}``.
"""

import json
import os

import FreeCAD
import Import

BASE = "User parameter:BaseApp/Preferences/Mod/Import"


GROUPS = ("App::Part", "App::LinkGroup")
"""A node's group: its volume (its whole subtree's, fused) is not asked for; on
a 10-figure crowd it cost FreeCAD twice the reading of the file."""


def _objects(doc):
    out = []
    for obj in doc.Objects:
        shape = None if obj.TypeId in GROUPS else getattr(obj, "Shape", None)
        elements = getattr(obj, "ElementList", None) or getattr(obj, "Group", None) or []
        linked = obj.LinkedObject if obj.TypeId == "App::Link" else None
        out.append(
            {
                "type": obj.TypeId,
                "label": obj.Label,
                "volume": shape.Volume if shape is not None and not shape.isNull() else None,
                "elements": [e.Label for e in elements],
                "linked": linked.Label if linked is not None else None,
            }
        )
    return out


def main():
    with open(os.environ["ARMATURE_FREECAD_JOBS"]) as f:
        jobs = json.load(f)
    result = {}
    for i, job in enumerate(jobs):
        for key, value in job["prefs"].items():
            group, name = (BASE + "/" + key).rsplit("/", 1)
            FreeCAD.ParamGet(group).SetBool(name, bool(value))
        doc = FreeCAD.newDocument(f"armature{i}")
        Import.insert(job["step"], doc.Name)
        doc.recompute()
        result[job["step"]] = _objects(doc)
        FreeCAD.closeDocument(doc.Name)
    with open(os.environ["ARMATURE_FREECAD_OUT"], "w") as f:
        json.dump(result, f)


try:
    main()
except BaseException:
    import traceback

    traceback.print_exc()
    os._exit(1)
os._exit(0)  # at once: freecadcmd would otherwise go on to its prompt and save its preferences
