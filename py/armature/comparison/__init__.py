"""The comparison of the two implementations: each symbol's surfaces against the other's at each face's own tolerance, each node's placement, the whole, a scene by instance pose, an animation's frames, and the reports and pictures of a mismatch.

Imports :mod:`armature.exports` and below.
"""
