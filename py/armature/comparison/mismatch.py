"""Pictures of a mismatch: a part from both implementations overlaid, at its worst point.

:func:`picture` draws a part out of tolerance (``<model>-<pose>-<part>.png``,
docs/comparison.md shows one): both meshes in :data:`COLOURS`, the whole part
and a zoom on its worst point, a caption. OpenSCAD's preview renders a generated
``.scad`` file that imports both meshes, seen across the offset
(:func:`view_direction`); Pillow lays out the views. The report must hold its
meshes (:func:`armature.comparison.compare.compare_pose`, ``keep_meshes=True``).
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from armature import atomic
from armature.comparison.figures import Figure, PartReport, Report
from armature.scad import openscad

COLOURS: dict[str, tuple[float, float, float]] = {
    "openscad": (0.96, 0.47, 0.05),
    "build123d": (0.10, 0.42, 0.92),
    "rest": (0.55, 0.55, 0.55),
    "marker": (0.05, 0.05, 0.05),
}
"""RGB (0..1) of OpenSCAD's part, build123d's part, the rest of the model
(drawn with alpha :data:`REST_ALPHA`) and the worst-point marker."""

COLOUR_NAMES = {"openscad": "orange", "build123d": "blue", "rest": "faint grey"}
"""The colours by name, for captions."""

REST_ALPHA = 0.2
B123D_ALPHA = 0.6
"""build123d's part is drawn a little translucent: OpenSCAD's shows through where it lies behind."""
PANEL = (420, 420)
"""Pixels of each of the two views."""
FOV_DEGREES = 22.5
"""OpenSCAD's default field of view (perspective)."""
NUDGE = 2e-3
"""build123d's mesh is drawn this fraction of the view's radius nearer the eye."""
ISO = np.array([1.0, -0.75, 0.6]) / np.linalg.norm([1.0, -0.75, 0.6])
"""The kit's usual view direction (front right, above), the tie-breaker."""


def picture_name(report: Report, part: str) -> str:
    """``<model>-<pose>-<part>.png``."""
    return f"{report.model}-{report.pose}-{part}.png"


def worst(part: PartReport) -> Figure:
    """The figure a picture shows: of the part's figures that say where
    (``where``), the largest out of tolerance, else the largest.

    Raises:
        ValueError: no figure of the part says where.
    """
    located = [f for f in part.figures if f.where is not None and not math.isnan(f.value)]
    if not located:
        raise ValueError(f"{part.name}: no figure says where it was measured")
    return max(located, key=lambda f: (not f.ok, f.value))


def _nearest(point: np.ndarray, mesh: trimesh.Trimesh) -> np.ndarray:
    """(3,) float: the point of ``mesh``'s surface nearest to ``point``."""
    import igl

    _, _, closest = igl.point_mesh_squared_distance(
        np.asarray([point], dtype=float), np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=np.int64)
    )
    return np.asarray(closest, dtype=float).reshape(3)


def offset(part: PartReport, meshes: tuple[trimesh.Trimesh, trimesh.Trimesh]) -> tuple[np.ndarray, np.ndarray, bool]:
    """Where a part is off, and which way.

    Args:
        part: the part's comparison.
        meshes: (OpenSCAD's mesh, build123d's mesh) of the part.

    Returns:
        ``(worst, other, on_openscad)``: the worst point of the worst figure
        ((3,) float, mm), the nearest point to it on the other mesh, and
        whether the worst point is on OpenSCAD's mesh (the mesh it lies
        nearer to: a vertex lies on its own).
    """
    figure = worst(part)
    point = np.asarray(figure.where, dtype=float)
    if figure.other is not None:  # a placement: the same vertex, placed by build123d's tree and by OpenSCAD's
        return np.asarray(figure.other, dtype=float), point, True
    scad, b123d = meshes
    to_scad, to_b123d = (float(np.linalg.norm(_nearest(point, m) - point)) for m in meshes)
    on_openscad = to_scad <= to_b123d
    return point, _nearest(point, b123d if on_openscad else scad), on_openscad


def rotation_axis(
    meshes: tuple[trimesh.Trimesh, trimesh.Trimesh], iterations: int = 40, limit: int = 3000
) -> tuple[np.ndarray, float]:
    """How build123d's part is turned against OpenSCAD's: the axis and angle of the rigid motion.

    Iterative closest points: OpenSCAD's vertices (at most ``limit``, evenly
    taken) moved ``iterations`` times by the rigid motion (Kabsch) that best
    carries them onto their nearest points of build123d's mesh.

    Args:
        meshes: (OpenSCAD's mesh, build123d's mesh).

    Returns:
        ``(axis, angle)``: (3,) float unit vector and degrees (0 and any
        axis for a pure translation).
    """
    import igl

    scad, b123d = meshes
    source = np.asarray(scad.vertices, dtype=float)[:: max(1, len(scad.vertices) // limit)]
    target_v, target_f = np.asarray(b123d.vertices, dtype=float), np.asarray(b123d.faces, dtype=np.int64)
    rotation, shift = np.eye(3), np.zeros(3)
    centre = source.mean(axis=0)
    for _ in range(iterations):
        _, _, closest = igl.point_mesh_squared_distance(source @ rotation.T + shift, target_v, target_f)
        closest = np.asarray(closest, dtype=float)
        h = (source - centre).T @ (closest - closest.mean(axis=0))
        u, _, vt = np.linalg.svd(h)
        flip = np.diag([1.0, 1.0, np.sign(np.linalg.det(vt.T @ u.T))])
        rotation = vt.T @ flip @ u.T
        shift = closest.mean(axis=0) - rotation @ centre
    angle = math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(rotation) - 1) / 2))))
    axis = np.array([rotation[2, 1] - rotation[1, 2], rotation[0, 2] - rotation[2, 0], rotation[1, 0] - rotation[0, 1]])
    norm = np.linalg.norm(axis)
    return (axis / norm if norm > 1e-12 else np.array([0.0, 0.0, 1.0])), angle


MIN_TURN_DEGREES = 0.1
"""A rigid motion turning less than this is taken for a translation (the view then follows the part's shape)."""


@dataclass(frozen=True)
class Where:
    """Where and how one part is off (:func:`locate`).

    Attributes:
        figure: the worst figure.
        point: (3,) float, its worst vertex, mm.
        other: (3,) float, the nearest point to it on the other mesh.
        vector: (3,) float, build123d's surface relative to OpenSCAD's there.
        axis: (3,) float unit vector, the axis of build123d's part's turn
            against OpenSCAD's (:func:`rotation_axis`).
        angle: degrees of that turn; below :data:`MIN_TURN_DEGREES` the part
            is moved, not turned.
    """

    figure: Figure
    point: np.ndarray
    other: np.ndarray
    vector: np.ndarray
    axis: np.ndarray
    angle: float

    @property
    def turned(self) -> bool:
        return self.angle >= MIN_TURN_DEGREES

    def lines(self) -> list[str]:
        """The offset at the worst point, and the turn if there is one: a line each."""
        v = ", ".join(f"{c:+.2f}" for c in self.vector)
        out = [f"build123d's surface relative to OpenSCAD's at the worst point: ({v}) mm"]
        if self.turned:
            axis = ", ".join(f"{c:+.2f}" for c in self.axis)
            out.append(f"build123d's part is turned {self.angle:.2f}\u00b0 against OpenSCAD's, about the axis ({axis})")
        return out


def locate(report: Report, part: str) -> Where:
    """Where ``part`` of ``report`` is off, and how (needs ``keep_meshes=True``).

    Raises:
        ValueError: the report has no meshes of the part, or no point for it.
    """
    if part not in report.meshes:
        raise ValueError(
            f"{report.model} {report.pose}: no meshes of {part!r} on the report; compare with keep_meshes=True"
        )
    comparison = next(p for p in report.parts if p.name == part)
    point, other, on_openscad = offset(comparison, report.meshes[part])
    axis, angle = rotation_axis(report.meshes[part])
    vector = other - point if on_openscad else point - other  # build123d's relative to OpenSCAD's
    return Where(worst(comparison), point, other, vector, axis, angle)


def view_direction(
    points: np.ndarray, vector: np.ndarray, outward: np.ndarray, turn: np.ndarray | None = None
) -> np.ndarray:
    """The camera's direction (from the scene towards the eye) that shows ``vector``.

    Perpendicular to ``vector``, so that it lies in the image: along ``turn``
    (made perpendicular to ``vector``), so the whole turn shows; for a part
    not turned (``turn`` None, or nearly along ``vector``), along ``vector`` x
    the points' longest principal axis not parallel to it. Seen from the side
    of ``outward``, the tie broken towards :data:`ISO`.

    Args:
        points: (n, 3) float, the part's vertices.
        vector: (3,) float, the offset.
        outward: (3,) float, from the part's centre to the worst point.
        turn: (3,) float, the axis of the turn, or None.

    Returns:
        (3,) float, unit length.
    """
    length = float(np.linalg.norm(vector))
    if not math.isfinite(length) or length < 1e-9:
        return ISO.copy()
    u = vector / length
    d = None
    if turn is not None:
        across = turn - (turn @ u) * u
        if np.linalg.norm(across) > 0.5 * np.linalg.norm(turn):
            d = across / np.linalg.norm(across)
    if d is None:
        centred = points - points.mean(axis=0)
        _, _, axes = np.linalg.svd(centred, full_matrices=False)
        for axis in axes[:2]:
            c = np.cross(u, axis)
            if np.linalg.norm(c) > 0.3:
                d = c / np.linalg.norm(c)
                break
    if d is None:
        d = ISO - ISO.dot(u) * u
        d = d / np.linalg.norm(d) if np.linalg.norm(d) > 1e-6 else np.cross(u, [0.0, 0.0, 1.0])
        d = d / np.linalg.norm(d)
    out = np.linalg.norm(outward)
    score = (d.dot(outward) / out if out > 1e-9 else 0.0) + 0.25 * d.dot(ISO)
    return -d if score < 0 else d


def _vec(v) -> str:
    return "[" + ", ".join(f"{float(c):.6g}" for c in v) + "]"


def _scene(
    folder: Path,
    part: str,
    meshes: tuple[trimesh.Trimesh, trimesh.Trimesh],
    rest: list[trimesh.Trimesh],
    point: np.ndarray,
    other: np.ndarray,
    towards_eye: np.ndarray,
) -> Path:
    """Write the STLs and the ``.scad`` file that draws them; returns the .scad.

    Its parameters: ``marker``, the radius (mm) of the worst-point dot;
    ``nudge``, how far (mm) build123d's mesh is drawn towards the eye (so
    coinciding surfaces are not striped); ``show_rest``, draw the rest of the model.
    """
    meshes[0].export(folder / "openscad.stl")
    meshes[1].export(folder / "build123d.stl")
    rgb = {k: _vec(v) for k, v in COLOURS.items()}
    lines = [
        f"// {part}: OpenSCAD's mesh and build123d's, overlaid (written by armature.comparison.report)",
        "marker = 1;",
        "nudge = 0;",
        "show_rest = true;",
        f'color({rgb["openscad"]}) import("openscad.stl");',
        f"color({_vec((*COLOURS['build123d'], B123D_ALPHA))}) translate(nudge * {_vec(towards_eye)}) "
        'import("build123d.stl");',
        f"color({rgb['marker']}) {{",
        f"    translate({_vec(point)}) sphere(r = marker, $fn = 24);",
        f"    hull() {{ translate({_vec(point)}) sphere(r = marker / 3, $fn = 12);"
        f" translate({_vec(other)}) sphere(r = marker / 3, $fn = 12); }}",
        "}",
    ]
    if rest:
        trimesh.util.concatenate(rest).export(folder / "rest.stl")
        lines.append(f'if (show_rest) color({_vec((*COLOURS["rest"], REST_ALPHA))}) import("rest.stl");')
    scad = folder / "scene.scad"
    scad.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return scad


def _render(
    scad: Path, out: Path, centre: np.ndarray, direction: np.ndarray, radius: float, marker: float, show_rest: bool
) -> Path:
    """OpenSCAD's preview of ``scad``, the eye on ``direction`` from ``centre``,
    framing a sphere of ``radius``."""
    distance = radius / math.tan(math.radians(FOV_DEGREES / 2))
    eye = centre + direction * distance
    camera = ",".join(f"{c:.6f}" for c in (*eye, *centre))
    params = {"marker": marker, "nudge": radius * NUDGE, "show_rest": show_rest}
    openscad.run(
        scad,
        out,
        params,
        extra_args=(f"--camera={camera}", f"--imgsize={PANEL[0]},{PANEL[1]}", "--colorscheme=Tomorrow"),
    )
    return out


def _font(size: int):
    from PIL import ImageFont

    for name in ("DejaVuSans.ttf", "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"):
        try:
            return ImageFont.truetype(name, size)
        except OSError:
            continue
    return ImageFont.load_default(size)


def _rgb255(rgb: tuple[float, float, float]) -> tuple[int, int, int]:
    r, g, b = (round(c * 255) for c in rgb)
    return (r, g, b)


def picture(report: Report, part: str, out: Path | str, where: Where | None = None) -> Path:
    """The picture of one part of ``report``: both meshes overlaid, two views, a caption.

    Args:
        report: a comparison made with ``keep_meshes=True``.
        part: the part's name.
        out: the PNG to write (atomically).
        where: :func:`locate` of the part, if already known.

    Returns:
        ``out``.

    Raises:
        ValueError: the report has no meshes of the part, or no point for it.
        OpenSCADError: OpenSCAD's render failed.
    """
    from PIL import Image, ImageDraw

    out = Path(out)
    where = where or locate(report, part)
    figure, point, other, vector = where.figure, where.point, where.other, where.vector
    meshes = report.meshes[part]
    points = np.vstack([meshes[0].vertices, meshes[1].vertices])
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre = (lo + hi) / 2
    direction = view_direction(points, vector, point - centre, where.axis if where.turned else None)
    radius = float(np.linalg.norm(hi - lo) / 2) * 1.1
    gap = float(np.linalg.norm(vector))
    zoom = max(8 * gap, 2.0)
    rest = [m[0] for name, m in report.meshes.items() if name != part]

    with tempfile.TemporaryDirectory(prefix="armature-report-") as folder:
        work = Path(folder)
        scad = _scene(work, part, meshes, rest, point, other, direction)
        whole = _render(scad, work / "part.png", centre, direction, radius, radius / 40, True)
        near = _render(scad, work / "zoom.png", (point + other) / 2, direction, zoom, max(gap / 8, zoom / 60), False)
        panels = [Image.open(whole).convert("RGB"), Image.open(near).convert("RGB")]

        pad, head, foot = 10, 92, 26
        width = 2 * PANEL[0] + 3 * pad
        canvas = Image.new("RGB", (width, head + PANEL[1] + foot), "white")
        for i, panel in enumerate(panels):
            canvas.paste(panel, (pad + i * (PANEL[0] + pad), head))
        draw = ImageDraw.Draw(canvas)
        big, small = _font(17), _font(13)
        draw.text(
            (pad, 6),
            f"{report.model} {report.pose}: {part} is off by {figure.value:.3f} mm "
            f"(tolerance {figure.tolerance:.3f} mm)",
            fill="black",
            font=big,
        )
        for i, line in enumerate(where.lines()):
            draw.text((pad, 30 + 18 * i), line, fill="black", font=small)
        x = pad
        r, g, b = (
            B123D_ALPHA * b + (1 - B123D_ALPHA) * o * 0.8  # as OpenCSG's shading blends them, roughly
            for b, o in zip(COLOURS["build123d"], COLOURS["openscad"])
        )
        both = (r, g, b)
        for rgb, label in (
            (COLOURS["openscad"], "OpenSCAD"),
            (COLOURS["build123d"], "build123d"),
            (both, "both"),
            (COLOURS["rest"], "rest of the model"),
            (COLOURS["marker"], "worst point, and the way to the other mesh"),
        ):
            draw.rectangle((x, 70, x + 14, 84), fill=_rgb255(rgb))
            x += 20
            draw.text((x, 70), label, fill="black", font=small)
            x += int(draw.textlength(label, font=small)) + 18
        eye = ", ".join(f"{c:+.2f}" for c in direction)
        draw.text((pad, head + PANEL[1] + 6), f"{part}, seen from ({eye})", fill="black", font=small)
        draw.text(
            (2 * pad + PANEL[0], head + PANEL[1] + 6),
            f"zoom: {2 * zoom:.1f} mm across, at ({', '.join(f'{c:.1f}' for c in point)})",
            fill="black",
            font=small,
        )
        with atomic.target(out) as tmp:
            canvas.save(tmp, format="PNG", optimize=True)
    return out


def caption(report: Report, part: str, where: Where) -> str:
    """The Markdown caption of a part's picture: how it is off, what each colour is."""
    return (
        f"*{part}: off by {where.figure.value:.3f} mm (tolerance {where.figure.tolerance:.3f} mm); "
        f"{'; '.join(where.lines())}. OpenSCAD's mesh {COLOUR_NAMES['openscad']}, build123d's {COLOUR_NAMES['build123d']}, "
        f"both, where they overlap, grey-violet (build123d's is drawn translucent); "
        f"the rest of the model {COLOUR_NAMES['rest']}; the black dot is the worst vertex, the rod runs "
        "to the nearest point of the other mesh. Left the part, right a zoom on the worst point.*"
    )
