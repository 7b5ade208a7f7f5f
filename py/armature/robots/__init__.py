"""The robot view of a tree (links, joints, limits, inertials from the exact solids) and its writers, URDF and MJCF, and MuJoCo driven through an animation.

Imports :mod:`armature.exports` and below; independent of :mod:`armature.freecad` and :mod:`armature.comparison`.
"""
