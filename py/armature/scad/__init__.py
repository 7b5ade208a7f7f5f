"""Everything that runs OpenSCAD on ``scad/``: the one strict runner, the engines of this machine and the choice among them, OpenSCAD's own world matrices from its CSG tree, and what OpenSCAD renders (pictures, GIFs, the GUI's animation files).

Imports :mod:`armature.formats` and below; nothing of the build123d twin imports it.
"""
