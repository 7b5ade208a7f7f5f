"""Meshes on plain arrays: OpenSCAD's faceting rule, OCCT's tessellation face by face, symbol meshes placed and unioned (manifold3d), and the canonical bytes of the files they go out as.

Imports the core and :mod:`armature.hierarchy`.
"""
