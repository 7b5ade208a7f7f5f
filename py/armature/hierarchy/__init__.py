"""The lecture's hierarchy: frames, the tree and ``M_world = M_parent * M_local``, the joints and colours a ``.scad`` declares, pose files, scene layouts, animations and the linear model table.

Pure Python and numpy (build123d only where a tree becomes an assembly); imports only the core (:mod:`armature.paths`, :mod:`armature.atomic`).
"""
