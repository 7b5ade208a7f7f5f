"""Run by FreeCAD's own Python (``freecadcmd build.py``), not by the kit's.

Builds the posed document that :func:`armature.freecad.plan.plan` describes and
saves it: the ``Pose`` configuration table and the ``Joints`` sheet, the
model's outermost ``App::Part`` with the enumeration ``Pose``, one
``App::Part`` per node (and per extra frame of its chain) nested as the
tree with the joint expressions, the symbols once (importCSG, or a
``Part::Feature`` of a BREP) and an ``App::Link`` per drawn node.

Environment: ``ARMATURE_FCSTD_JOB`` the JSON job (``documents``: the plans,
each with ``out`` the FCStd to write; ``openscad_mod`` where importCSG lives);
``ARMATURE_FCSTD_RESULT`` the JSON file it writes (object counts, seconds).
FreeCAD 0.20's Python: no kit import, no numpy needed.
"""

import json
import os
import re
import sys
import time

import FreeCAD as App


def _placement(frame):
    rows = frame["matrix"]
    if frame.get("axis") is not None:
        base = App.Vector(rows[0][3], rows[1][3], rows[2][3])
        return App.Placement(base, App.Rotation(App.Vector(*frame["axis"]), 0))
    return App.Placement(App.Matrix(*[float(v) for r in rows for v in r]))


def _cell_text(value):
    if value is None:
        return ""
    if isinstance(value, float):
        return repr(value) if value != int(value) else str(int(value))
    if isinstance(value, int):
        return str(value)
    text = str(value)
    try:
        float(text)
        return "'" + text  # a name that reads as a number stays text
    except ValueError:
        return text


def _sheets(doc, job, root):
    header, rows = job["header"], job["rows"]
    sheet = doc.addObject("Spreadsheet::Sheet", job["sheet"])
    sheet.Label = job["sheet"]
    cols = [_column(i) for i in range(len(header))]
    for c, name in zip(cols, header):
        sheet.set(f"{c}1", name)
    for r, row in enumerate(rows, start=3):
        for c, value in zip(cols, row):
            sheet.set(f"{c}{r}", _cell_text(value))
    root.addProperty("App::PropertyEnumeration", "Pose", "Armature", "the pose: a row of the Pose sheet")
    root.setPropertyStatus("Pose", "CopyOnChange")
    last = 2 + len(rows)
    root.setExpression("Pose.Enum", f"{sheet.Name}.cells[<<A3:A{last}>>]")
    doc.recompute()
    ref = f"hiddenref({root.Name}.Pose)"
    sheet.set("A2", f"=hiddenref({root.Name}.Pose.String)")
    # Row 2, B2 to the last column, bound to the same range of the chosen row: tuple(sheet; from; to)
    # (the range's first and last cell; FreeCAD's own two-column recipe reads as one cell each).
    ends = "; ".join(f"<<{c}>> + str({ref} + 3)" for c in (cols[1], cols[-1]))
    sheet.setExpression(f".cells.Bind.{cols[1]}2.{cols[-1]}2", f"tuple(.cells; {ends})")
    doc.recompute()
    aliases = {}
    for c, name in zip(cols[1:], header[1:]):
        for alias in (name, name + "_"):  # FreeCAD refuses a unit's name as an alias: psi (pounds per square inch)
            try:
                sheet.setAlias(f"{c}2", alias)
            except ValueError:
                continue
            aliases[name] = alias
            break
        else:
            raise ValueError(f"the sheet refuses the alias {name!r} for {c}2")
    joints = doc.addObject("Spreadsheet::Sheet", "Joints")
    joints.Label = "Joints"
    for r, row in enumerate(job["joint_rows"], start=1):
        for i, value in enumerate(row):
            joints.set(f"{_column(i)}{r}", _cell_text(value))
    return aliases


def _column(i):
    name = ""
    i += 1
    while i:
        i, r = divmod(i - 1, 26)
        name = chr(ord("A") + r) + name
    return name


def _symbol(doc, sym, group):
    if sym["kind"] == "brep":
        import Part

        shape = Part.Shape()
        shape.read(sym["path"])
        obj = doc.addObject("Part::Feature", f"{sym['name']}_symbol")
        obj.Shape = shape
        obj.Visibility = False  # shown by its links, where the nodes put it
    else:
        import importCSG

        before = {o.Name for o in doc.Objects}
        importCSG.insert(sym["path"], doc.Name)
        new = [o for o in doc.Objects if o.Name not in before]
        tops = [o for o in new if not any(p in new for p in o.InList)]
        if len(tops) == 1:
            obj = tops[0]
        else:
            obj = doc.addObject("Part::MultiFuse", f"{sym['name']}_symbol")
            obj.Shapes = tops
        for o in new:
            if hasattr(o, "Visibility"):
                o.Visibility = False
    obj.Label = f"{sym['name']}_shape"
    obj.addProperty("App::PropertyString", "ArmatureSource", "Armature", "how the symbol was made")
    obj.ArmatureSource = sym["why"]
    group.addObject(obj)
    return obj


ROOT = "Model"
"""The Name of the outermost App::Part (its Label is the model's): not the
model's name, which is also the document's, and ``robot_arm.Pose`` in an
expression would name the document's object Pose, not the part's property."""


def main():
    with open(os.environ["ARMATURE_FCSTD_JOB"]) as f:
        jobs = json.load(f)
    for path in jobs.get("openscad_mod", []):
        if path not in sys.path:
            sys.path.append(path)
    # Labels are unique by construction (the nodes' names, the tests hold it); FreeCAD's own check of every
    # new label against every object's made building a document quadratic in its objects.
    App.ParamGet("User parameter:BaseApp/Preferences/Document").SetBool("DuplicateLabels", True)
    results = {job["out"]: build(job) for job in jobs["documents"]}
    with open(os.environ["ARMATURE_FCSTD_RESULT"], "w") as f:
        json.dump(results, f)


def build(job):
    """Build and save one document; returns what it made (counts, seconds)."""
    started = time.time()
    model = job["model"]
    doc = App.newDocument(job["document"])
    nodes = job["nodes"]
    merged = nodes[0]["name"] == model and len(nodes[0]["frames"]) == 1
    # A scene's root node is named as the model (traffic): it is the outermost part itself.
    root = doc.addObject("App::Part", ROOT)
    root.Label = job["label"]  # plan.outer_label
    aliases = _sheets(doc, job, root)
    renamed = {name: alias for name, alias in aliases.items() if alias != name}
    pattern = re.compile(r"\bPose\.(" + "|".join(map(re.escape, renamed)) + r")\b") if renamed else None
    parts = {None: root}
    for i, node in enumerate(nodes):  # the parts first, so that they get their labels before any symbol's
        parent = parts[node["parent"]]
        for frame in node["frames"]:
            if i == 0 and merged:
                part = root
            else:
                part = doc.addObject("App::Part", frame["label"])
                part.Label = frame["label"]
                parent.addObject(part)
            part.Placement = _placement(frame)
            for path, expr in frame["expressions"].items():
                if pattern is not None:
                    expr = pattern.sub(lambda m: "Pose." + renamed[m.group(1)], expr)
                part.setExpression(path, expr)
            parent = part
        parts[node["name"]] = parent
    group = doc.addObject("App::DocumentObjectGroup", "Symbols")
    group.Label = "Symbols"
    symbols = {s["name"]: _symbol(doc, s, group) for s in job["symbols"]}
    links = 0
    for node in nodes:
        if node["symbol"] is not None:
            link = doc.addObject("App::Link", f"{node['name']}_link")
            link.Label = f"{node['name']}_link"
            link.LinkedObject = symbols[node["symbol"]]
            parts[node["name"]].addObject(link)
            links += 1
    built = time.time()
    doc.recompute()
    doc.saveAs(job["out"])
    shown = [o.Name for o in doc.Objects if o.TypeId in ("App::Part", "App::Link")]
    result = {
        "aliases": aliases,
        "shown": shown,
        "symbols": {name: obj.Name for name, obj in symbols.items()},
        "objects": len(doc.Objects),
        "links": links,
        "build_s": built - started,
        "save_s": time.time() - built,
    }
    App.closeDocument(doc.Name)
    return result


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
