"""Import glb files into Blender (PyPI's bpy, headless) and print what it made, as JSON.

Run by the Blender virtualenv's Python (``.venv-blender/bin/python``), not by
pytest: ``python tests/tools/blender_import.py A.glb [B.glb ...]``. One JSON
line per file: the objects (name, parent), the actions with their frame
ranges, and the scene's frame rate.
"""

import json
import sys

import bpy


def inspect(path: str) -> dict:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = bpy.ops.import_scene.gltf(filepath=path)
    scene = bpy.context.scene
    return {
        "file": path,
        "result": sorted(result),
        "blender": bpy.app.version_string,
        "objects": {o.name: (o.parent.name if o.parent else None) for o in bpy.data.objects},
        "meshes": {o.name: o.data.name for o in bpy.data.objects if o.type == "MESH"},
        "actions": {a.name: list(a.frame_range) for a in bpy.data.actions},
        "fps": scene.render.fps / scene.render.fps_base,
    }


for arg in sys.argv[1:]:
    print(json.dumps(inspect(arg)), flush=True)
