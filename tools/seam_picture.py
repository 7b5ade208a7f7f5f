"""The picture of docs/comparison.md's seam: where the tray's random pose of
ARMATURE_SEED=3252773483 (example 0) failed its whole.

    .venv/bin/python tools/seam_picture.py [--out docs/pictures/seam-tray.png]

The left lower leg lies across the right upper leg. The picture is a section
through the OpenSCAD sample past its face's own bound that lay farthest from
build123d's whole, across the seam there: each leg's outline as each
implementation meshes it (thin), each whole's outline (thick), the sample
and the rod to build123d's whole; left the two legs, right a zoom on the
crevice. Measured figures go in the caption.
"""

from __future__ import annotations

import argparse
import sys
import zlib
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "py"))

SEED, MODEL, EXAMPLE = 3252773483, "tray", 0
LEGS = ("left_lower_leg", "right_upper_leg")
OPENSCAD, BUILD123D = "#e07020", "#2060d0"


def main() -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import trimesh

    from armature import models
    from armature.comparison import compare, seams, surfaces
    from armature.comparison.whole import PlacedSymbol, union_faced
    from armature.exports.symbols import place
    from armature.hierarchy import poses
    from armature.hierarchy.joints import random_pose
    from armature.hierarchy.tree import world_matrices_recursive

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "pictures" / "seam-tray.png")
    args = parser.parse_args()

    raw = random_pose(MODEL, np.random.default_rng([SEED, zlib.crc32(MODEL.encode()), EXAMPLE]))
    pose = poses.validate(MODEL, "random", raw, "<seed>")
    root = models.get(MODEL).build(pose)
    world = world_matrices_recursive(root)
    placed = [PlacedSymbol(n.name, *compare.symbol_mesh(n.shape), world[n.name]) for n in root.walk() if n.drawn]
    whole = union_faced(placed)
    scad_parts = compare.openscad_parts(MODEL, pose, [p.name for p in placed])
    scad = surfaces.union_meshes([place(m, matrix) for m, matrix in scad_parts.values()])
    a, _ = seams.whole_samples(scad, whole, placed, scad_parts, compare.WHOLE_SAMPLE_SPACING)
    _, tri = surfaces.point_distances(a.points, whole.faced.mesh)
    own, _ = whole.tolerance.at(a.points, whole.faced.face_index[tri])
    w = int(np.argmax(np.where(a.distance > own, a.distance, 0.0)))  # the farthest past its own bound
    p = a.points[w]
    nearest, _, _ = trimesh.proximity.closest_point(whole.faced.mesh, p[None])
    q = nearest[0]

    _, _, facet = trimesh.proximity.closest_point(scad, p[None])
    normal = scad.face_normals[facet[0]]
    u = (q - p) - ((q - p) @ normal) * normal  # along the surface, towards build123d's whole
    u /= np.linalg.norm(u)
    v = normal
    section = np.cross(u, v)  # the section holds the rod and OpenSCAD's normal at the sample

    def outline(mesh):
        segments = trimesh.intersections.mesh_plane(mesh, section, p)
        return np.stack([(segments - p) @ u, (segments - p) @ v], axis=-1)  # (k, 2, 2)

    py = {p_.name: place(p_.faced.mesh, p_.matrix) for p_ in placed}
    sc = {n: place(m, matrix) for n, (m, matrix) in scad_parts.items()}
    fig, axes = plt.subplots(1, 2, figsize=(10, 5.2), dpi=110)
    for ax, half, stretch in zip(axes, (6.0, 0.75), (1.0, 5.0)):
        for name in LEGS:
            for mesh, colour in ((sc[name], OPENSCAD), (py[name], BUILD123D)):
                for s in outline(mesh):
                    ax.plot(s[:, 0], s[:, 1], color=colour, lw=0.7, ls=(0, (3, 2)), alpha=0.8)
        for mesh, colour in ((scad, OPENSCAD), (whole.faced.mesh, BUILD123D)):
            for s in outline(mesh):
                ax.plot(s[:, 0], s[:, 1], color=colour, lw=2.2)
        qq = np.array([(q - p) @ u, (q - p) @ v])
        ax.plot([0, qq[0]], [0, qq[1]], color="black", lw=1.0)
        ax.plot([0], [0], "o", color="black", ms=4)
        ax.set_xlim(-half, half)
        ax.set_ylim(-half / stretch, half / stretch)
        ax.set_aspect(stretch)
        ax.set_xlabel("mm, towards build123d's nearest point")
        ax.tick_params(labelsize=8)
    axes[0].set_title("the two legs where they meet, in section", fontsize=10)
    axes[1].set_title(f"zoom, heights x5: the sample {a.distance[w]:.2f} mm from build123d's whole", fontsize=10)
    handles = [
        plt.Line2D([], [], color=OPENSCAD, lw=2.2, label="OpenSCAD's whole"),
        plt.Line2D([], [], color=BUILD123D, lw=2.2, label="build123d's whole"),
        plt.Line2D([], [], color="grey", lw=0.7, ls=(0, (3, 2)), label="each leg alone, in its side's colour"),
        plt.Line2D([], [], color="black", marker="o", ms=4, lw=1, label="the sample, its rod"),
    ]
    axes[1].legend(handles=handles, loc="lower left", fontsize=8)
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out)
    print(
        f"{args.out}: sample {np.round(p, 2)}, {a.distance[w]:.4f} mm from build123d's whole "
        f"(own bound {own[w]:.4f}); held by the parts {a.value[w]:.4f} <= {a.tolerance[w]:.4f} ({a.kind[w]})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
