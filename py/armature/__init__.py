"""Armature: articulated models written twice, in OpenSCAD and in build123d.

The package is light to import: nothing here loads build123d (about 2 s) or
runs OpenSCAD. Those happen in :mod:`armature.hierarchy.tree`, :mod:`armature.exports.export`
and :mod:`armature.comparison.compare`, on the paths that need them.

Typical use::

    from armature import poses, models
    pose = poses.resolve("humanoid", "wave")
    root = models.get("humanoid").build(pose)     # a tree of Nodes
    from armature.hierarchy.tree import to_assembly
    assembly = to_assembly(root)                  # a labelled build123d Compound
"""

__version__ = "0.1.0"
