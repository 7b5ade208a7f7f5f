"""Poses by target: inverse kinematics over a model's tree (the chain of a node, the solver) and the animations whose keyframes name targets, solved frame by frame.

Imports :mod:`armature.models` (to build a tree), :mod:`armature.hierarchy` and the core; the formats, OpenSCAD and everything above import it.
"""
