"""Run by FreeCAD's own Python (``freecadcmd probe.py``), not by the kit's.

Opens FCStd documents as a FreeCAD user would and reports what FreeCAD
computes: for each document its objects (type, label), the model part's
``Pose`` enumeration, and for each pose asked for, after ``root.Pose = pose``
and a recompute, the global placement of every ``App::Part`` (a (4, 4)
matrix, FreeCAD's own nesting and expressions) and of every ``App::Link``
(its part's times its own: where it shows its symbol);
with ``breps``, each symbol's shape written once as BREP (its own frame).

Environment: ``ARMATURE_FCSTD_JOB`` a JSON job ``{"documents": [{"path": ...,
"model": ..., "poses": [...] or null (every pose), "breps": folder or null,
"set": {"<cell>": "<content>"} or null (cells of the Pose sheet to set, then
save)}]}``; ``ARMATURE_FCSTD_RESULT`` the JSON file it writes.
"""

import json
import os
import sys
import time
from typing import Any

import FreeCAD as App


def _matrix(placement):
    m = placement.toMatrix()
    return [list(m.A[4 * i : 4 * i + 4]) for i in range(4)]


def _link_placement(link):
    """Where a link shows its object: its part's global placement times its own."""
    parent = link.getParentGeoFeatureGroup()
    return parent.getGlobalPlacement().multiply(link.Placement) if parent is not None else link.Placement


def _document(spec):
    started = time.time()
    doc = App.openDocument(spec["path"])
    opened = time.time() - started
    root = doc.getObject("Model")  # the outermost part (build.ROOT), labelled with the model
    objects = [
        {
            "name": o.Name,
            "type": o.TypeId,
            "label": o.Label,
            "parent": (o.getParentGeoFeatureGroup().Label if o.getParentGeoFeatureGroup() else None),
        }
        for o in doc.Objects
    ]
    out: dict[str, Any] = {"objects": objects, "open_s": opened, "poses": {}}
    if root is None or not hasattr(root, "Pose"):
        return out
    out["enum"] = list(root.getEnumerationsOfProperty("Pose"))
    if spec.get("set"):
        sheet = doc.getObject("Pose")
        for cell, content in spec["set"].items():
            sheet.set(cell, content)
        doc.recompute()
        doc.save()
    parts = [o for o in doc.Objects if o.TypeId == "App::Part"]
    links = [o for o in doc.Objects if o.TypeId == "App::Link"]
    for o in objects:
        linked = doc.getObject(o["name"]).LinkedObject if o["type"] == "App::Link" else None
        o["linked"] = linked.Label if linked is not None else None
    wanted = spec.get("poses")
    started = time.time()
    for pose in out["enum"] if wanted is None else wanted:
        root.Pose = pose
        doc.recompute()
        out["poses"][pose] = {
            "chosen": root.Pose,
            "world": {o.Label: _matrix(o.getGlobalPlacement()) for o in parts},
            "links": {o.Label: _matrix(_link_placement(o)) for o in links},
        }
    out["poses_s"] = time.time() - started
    if spec.get("breps"):
        group = doc.getObject("Symbols")
        out["breps"] = {}
        for sym in group.Group if group is not None else []:
            path = os.path.join(spec["breps"], f"{sym.Label}.brep")
            sym.Shape.exportBrep(path)
            out["breps"][sym.Label] = {"path": path, "type": sym.TypeId, "source": getattr(sym, "ArmatureSource", "")}
    App.closeDocument(doc.Name)
    return out


def main():
    with open(os.environ["ARMATURE_FCSTD_JOB"]) as f:
        job = json.load(f)
    result = {spec["path"]: _document(spec) for spec in job["documents"]}
    with open(os.environ["ARMATURE_FCSTD_RESULT"], "w") as f:
        json.dump(result, f)


try:
    main()
except BaseException:
    import traceback

    traceback.print_exc()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(1)
sys.stdout.flush()
os._exit(0)  # at once: freecadcmd would otherwise go on to its prompt and save its preferences
