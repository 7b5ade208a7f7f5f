"""The symbols as exact build123d solids: the primitives the models are made of (cylinders, boxes, cones, tori, the teapot) and the polyhedra (ellipsoids, geospheres).

Part of the build123d twin: imports :mod:`armature.meshes`, :mod:`armature.hierarchy` and the core, never OpenSCAD.
"""
