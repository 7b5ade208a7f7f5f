"""Run by FreeCAD's own Python (``freecadcmd probe.py``), not by the kit's.

Opens FCStd documents as a FreeCAD user would and reports what FreeCAD
computes: for each document its objects (type, label, the frame that holds
it), the model part's ``Pose`` enumeration, which frame shows which symbol
(``shows``: [frame label, symbol label]), and for each pose asked for, after
``root.Pose = pose`` and a recompute (its seconds), the global placement of every frame
(the model's ``App::Part`` and every ``App::LinkGroup``: a (4, 4) matrix,
FreeCAD's own nesting and expressions, ``getSubObject``: a frame shows its
symbol's shape, in the document's coordinates as ``breps`` writes it, at
the frame's placement); with ``breps``, each symbol's shape written once as
BREP (its own placement in it, as the document holds it).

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


CONTAINERS = ("App::Part", "App::LinkGroup")
"""The objects that hold a node's frame: the model's App::Part, the nodes' App::LinkGroups (build.CONTAINER)."""


def _elements(obj):
    if obj.TypeId == "App::Part":
        return list(obj.Group)
    if obj.TypeId == "App::LinkGroup":
        return list(obj.ElementList)
    return []


def _tree(root, symbols):
    """The frames below the root, depth first: (container, its sub-name below the root, its parent's Label),
    and the symbols they show: (container, the symbol, the symbol's sub-name). A LinkGroup shows an element
    at its own placement times the element's: the symbol's shape as the document holds it, moved by the
    frame."""
    frames, shows = [], []
    stack = [(root, "", None)]
    while stack:
        obj, sub, parent = stack.pop()
        if obj is not root:
            frames.append((obj, sub, parent))
        for element in reversed(_elements(obj)):
            path = sub + element.Name + "."
            if element.Name in symbols:
                shows.append((obj, element, path))
            elif element.TypeId in CONTAINERS:
                stack.append((element, path, obj.Label))
    return frames, shows


def _world(root, sub):
    """Where FreeCAD puts what ``sub`` names below the root: its placement composed with every container's
    above it, the root's own included (``getSubObject``: FreeCAD's composition, no kit code)."""
    if not sub:
        return root.getGlobalPlacement()
    return root.getSubObject(sub, 3)


def _document(spec):
    started = time.time()
    doc = App.openDocument(spec["path"])
    opened = time.time() - started
    root = doc.getObject("Model")  # the outermost part (build.ROOT), labelled with the model
    group = doc.getObject("Symbols")
    symbols = {o.Name for o in group.Group} if group is not None else set()
    frames, shows = _tree(root, symbols) if root is not None else ([], [])
    parent_of = {obj.Name: parent for obj, _, parent in frames}
    objects = [
        {"name": o.Name, "type": o.TypeId, "label": o.Label, "parent": parent_of.get(o.Name)} for o in doc.Objects
    ]
    out: dict[str, Any] = {"objects": objects, "open_s": opened, "poses": {}}
    if root is None or not hasattr(root, "Pose"):
        return out
    out["enum"] = list(root.getEnumerationsOfProperty("Pose"))
    out["shows"] = [[o.Label, symbol.Label] for o, symbol, _ in shows]
    if spec.get("set"):
        sheet = doc.getObject("Pose")
        for cell, content in spec["set"].items():
            sheet.set(cell, content)
        doc.recompute()
        doc.save()
    placed = [(root, "")] + [(o, sub) for o, sub, _ in frames]
    wanted = spec.get("poses")
    started = time.time()
    for pose in out["enum"] if wanted is None else wanted:
        chosen = time.time()
        root.Pose = pose
        doc.recompute()
        out["poses"][pose] = {
            "recompute_s": time.time() - chosen,
            "chosen": root.Pose,
            "world": {o.Label: _matrix(_world(root, sub)) for o, sub in placed},
        }
    out["poses_s"] = time.time() - started
    if spec.get("breps"):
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
