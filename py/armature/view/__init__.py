"""The browser page: the joint description it computes from, its server (127.0.0.1 only), saving, a dragged part's
chain solved (reaching), and its static folder.

Imports the layers below it (exports for the symbols' meshes, formats for the glTF, kinematics for the solver,
hierarchy); only ``cli`` imports it.
"""
