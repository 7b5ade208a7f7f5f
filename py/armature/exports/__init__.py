"""What the kit writes for a pose: each symbol's mesh from both kernels, made once and cached (:mod:`~armature.exports.symbols`), the exports planned and written (:mod:`~armature.exports.export`), and removed again (:mod:`~armature.exports.clean`).

Imports :mod:`armature.scad` and below.
"""
