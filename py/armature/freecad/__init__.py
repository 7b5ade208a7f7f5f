"""FreeCAD as a third side: the parametric document (its plan, the two scripts FreeCAD's own Python runs, ``build`` and ``probe``), poses read back from its Pose sheet, and its posed parts compared with the tree.

Imports :mod:`armature.comparison` and below; ``build`` and ``probe`` import nothing of the kit.
"""
