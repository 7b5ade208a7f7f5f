"""The writers of a posed tree as files other programs read: 3MF (lib3mf), STEP (build123d's exact solids), glTF (nodes, meshes, animations).

Each format alone, none importing another; they import :mod:`armature.models` and below.
"""
