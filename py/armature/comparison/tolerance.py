"""A tolerance per face: how far OpenSCAD's mesh may lie from build123d's, where.

For each face of a meshed build123d shape (:func:`surface_tolerance`; the table
is in docs/comparison.md): a plane is held to :data:`FILE_PRECISION`; a curved
face to its faceting bound (:mod:`armature.meshes.faceting`) plus OCCT's
deflection for it, plus the precision; near a curved edge, where OpenSCAD's
facets meet a little off the exact edge, to its two faces' bounds over the sine
of the angle between them (at most :data:`SHALLOW_ANGLE_CAP` times), out to
:data:`ZONE_FACTOR` times that from the edge. Every bound is kept
(:class:`FaceTolerance`, :class:`EdgeZone`), so a report says which held a distance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from armature.meshes import faceting

FILE_PRECISION = 2e-3
"""Allowance (mm) for float32 vertices and OpenSCAD's rounding: what a plane
is held to."""

SHALLOW_ANGLE_CAP = 10.0
"""Largest factor by which two faces meeting at a shallow angle widen the
bound near their edge (``1 / sin(angle)``, at most this)."""

ZONE_FACTOR = 2.0
"""The zone of a curved edge reaches this many times the edge's bound from it."""

NEAREST_ZONES = 8
"""Zone points looked up first for each point of a surface; where all of them
lie within the largest reach, every zone point within it is."""

EDGE_SAMPLES = 16
"""Points per edge at which the angle between its two faces is measured."""


@dataclass(frozen=True)
class FaceTolerance:
    """The bound of one face of a build123d shape.

    Attributes:
        index: the face's index in :func:`armature.meshes.mesh.faces_of` order.
        kind: ``plane`` (a polyhedron's faces too: the geosphere, the
            ellipsoid), ``cylinder``, ``cone``, ``sphere``, ``torus`` or
            ``curved`` (any other surface).
        bound: mm: faceting bound plus OCCT's deflection (0 for a plane).
        area: mm2.
    """

    index: int
    kind: str
    bound: float
    area: float

    @property
    def tolerance(self) -> float:
        """The face's tolerance away from curved edges: bound plus precision."""
        return self.bound + FILE_PRECISION


@dataclass(frozen=True)
class EdgeZone:
    """Points along the curved edges of a shape, each with its edge's bound.

    Attributes:
        points: (k, 3) float, spaced along every curved edge.
        tolerance: (k,) float, mm: the edge's tolerance at each point.
        reach: (k,) float, mm: how far from the edge the tolerance holds.
    """

    points: np.ndarray
    tolerance: np.ndarray
    reach: np.ndarray


@dataclass(frozen=True)
class SurfaceTolerance:
    """The tolerance field over one build123d shape's surface.

    Attributes:
        faces: one :class:`FaceTolerance` per face, by index.
        zones: the curved edges' zones.
    """

    faces: tuple[FaceTolerance, ...]
    zones: EdgeZone

    @property
    def gap_volume(self) -> float:
        """mm3 the two meshes' volumes may differ by: each curved face's area
        times its bound, plus every face's area times half the precision."""
        return float(sum(f.area * (f.bound + FILE_PRECISION / 2) for f in self.faces))

    @property
    def largest(self) -> float:
        """The largest tolerance anywhere on the shape, mm."""
        edge = float(self.zones.tolerance.max(initial=0.0))
        return max(edge, max((f.tolerance for f in self.faces), default=FILE_PRECISION))

    def at(self, points: np.ndarray, face_index: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The tolerance at points of the surface, and what set it.

        Args:
            points: (n, 3) float, on (or next to) the shape's surface.
            face_index: (n,) int, the face each point lies on (or is nearest).

        Returns:
            (tolerance (n,) float mm, kind (n,) object): the kind is the
            face's kind, with `` near curved edge`` where an edge zone set
            the tolerance.
        """
        points = np.asarray(points, dtype=float)
        face_tol = np.array([f.tolerance for f in self.faces])[face_index]
        kinds = np.array([f.kind for f in self.faces], dtype=object)[face_index]
        if len(self.zones.points) == 0 or len(points) == 0:
            return face_tol, kinds
        from scipy.spatial import cKDTree

        tree = cKDTree(self.zones.points)
        reach = float(self.zones.reach.max())
        # Any zone point within its reach raises the tolerance: the nearest few first,
        dist, idx = tree.query(points, k=NEAREST_ZONES, distance_upper_bound=reach, workers=-1)
        dist, idx = dist.reshape(len(points), -1), idx.reshape(len(points), -1)
        valid = idx < len(self.zones.points)
        safe = np.where(valid, idx, 0)
        inside = valid & (dist <= self.zones.reach[safe])
        edge_tol = np.where(inside, self.zones.tolerance[safe], 0.0).max(axis=1)
        # then, where all of those lie within the largest reach, every zone point within it.
        more = np.flatnonzero(valid[:, -1])
        if len(more):
            near = tree.query_ball_point(points[more], r=reach, workers=-1)
            counts = np.array([len(n) for n in near])
            flat = np.concatenate([np.asarray(n, dtype=np.int64) for n in near])
            owner = np.repeat(np.arange(len(more)), counts)
            d = np.linalg.norm(self.zones.points[flat] - points[more][owner], axis=1)
            ok = d <= self.zones.reach[flat]
            best = np.zeros(len(more))
            np.maximum.at(best, owner[ok], self.zones.tolerance[flat[ok]])
            edge_tol[more] = np.maximum(edge_tol[more], best)
        raised = edge_tol > face_tol
        kinds = kinds.copy()
        kinds[raised] = np.array([f"{k} near curved edge" for k in kinds[raised]], dtype=object)
        return np.maximum(face_tol, edge_tol), kinds


def edge_factor(sine):
    """How much two faces meeting at an angle of this sine widen the bound near
    their edge: ``1 / sine``, at most :data:`SHALLOW_ANGLE_CAP`. Floats or arrays."""
    sine = np.asarray(sine, dtype=float)
    return np.minimum(SHALLOW_ANGLE_CAP, 1.0 / np.maximum(sine, 1.0 / SHALLOW_ANGLE_CAP))


def edge_tolerance(bound, factor):
    """The tolerance (mm) near a curved edge: the precision plus ``factor``
    (``1 / sin`` of the angle between its faces, capped) times ``bound`` (the
    sum of its two faces' bounds). Floats or arrays."""
    return FILE_PRECISION + factor * bound


def edge_reach(bound, factor, spacing):
    """How far (mm) from a curved edge its tolerance holds, for zone points
    ``spacing`` apart along it. Floats or arrays."""
    return ZONE_FACTOR * factor * bound + FILE_PRECISION + spacing / 2


def edge_spacing(bound):
    """The spacing (mm) of zone points along an edge of ``bound``."""
    return np.maximum(bound, 0.02)


def _face_bound(face, kind: int) -> tuple[str, float]:
    """(kind name, faceting bound + OCCT deflection) of one meshed face."""
    from OCP.BRepAdaptor import BRepAdaptor_Surface
    from OCP.GeomAbs import GeomAbs_Cone, GeomAbs_Cylinder, GeomAbs_Plane, GeomAbs_Sphere, GeomAbs_Torus

    from armature.meshes.mesh import face_triangulation

    if kind == GeomAbs_Plane:
        return "plane", 0.0
    surface = BRepAdaptor_Surface(face.wrapped)
    deflection, size = face_triangulation(face)
    if kind == GeomAbs_Cylinder:
        return "cylinder", faceting.sagitta(surface.Cylinder().Radius()) + deflection
    if kind == GeomAbs_Sphere:
        return "sphere", faceting.surface_bound(surface.Sphere().Radius()) + deflection
    if kind == GeomAbs_Cone:
        # OpenSCAD facets a cone by its larger radius; the face's own largest
        # radius gives no more fragments, so its sagitta is never smaller.
        return "cone", faceting.sagitta(_largest_radius(face, surface.Cone())) + deflection
    if kind == GeomAbs_Torus:
        torus = surface.Torus()
        return "torus", faceting.torus_bound(torus.MajorRadius(), torus.MinorRadius()) + deflection
    return "curved", faceting.surface_bound(size / 2) + deflection


def _largest_radius(face, cone) -> float:
    """The largest distance of the face's mesh nodes from the cone's axis."""
    from OCP.BRep import BRep_Tool
    from OCP.TopLoc import TopLoc_Location

    loc = TopLoc_Location()
    poly = BRep_Tool.Triangulation_s(face.wrapped, loc)
    trsf = loc.Transformation()
    axis = cone.Axis()
    origin = np.array([axis.Location().X(), axis.Location().Y(), axis.Location().Z()])
    direction = np.array([axis.Direction().X(), axis.Direction().Y(), axis.Direction().Z()])
    nodes = (
        np.array(
            [(p.X(), p.Y(), p.Z()) for p in (poly.Node(i).Transformed(trsf) for i in range(1, poly.NbNodes() + 1))]
        )
        - origin
    )
    radial = nodes - np.outer(nodes @ direction, direction)
    return float(np.linalg.norm(radial, axis=1).max())


def _normal(face, point) -> np.ndarray | None:
    """The unit normal of ``face`` at the surface point nearest ``point``."""
    from OCP.BRep import BRep_Tool
    from OCP.GeomAPI import GeomAPI_ProjectPointOnSurf
    from OCP.GeomLProp import GeomLProp_SLProps

    surface = BRep_Tool.Surface_s(face.wrapped)
    projector = GeomAPI_ProjectPointOnSurf(point, surface)
    if projector.NbPoints() == 0:
        return None
    u, v = projector.LowerDistanceParameters()
    props = GeomLProp_SLProps(surface, u, v, 1, 1e-9)
    if not props.IsNormalDefined():
        return None
    n = props.Normal()
    return np.array([n.X(), n.Y(), n.Z()])


def _edge_points(edge, spacing: float) -> np.ndarray:
    from OCP.BRepAdaptor import BRepAdaptor_Curve
    from OCP.GCPnts import GCPnts_AbscissaPoint

    curve = BRepAdaptor_Curve(edge)
    a, b = curve.FirstParameter(), curve.LastParameter()
    length = GCPnts_AbscissaPoint.Length_s(curve)
    count = max(math.ceil(length / spacing) + 1, 2)
    pts = [curve.Value(a + (b - a) * i / (count - 1)) for i in range(count)]
    return np.array([(p.X(), p.Y(), p.Z()) for p in pts])


def surface_tolerance(shape, faced) -> SurfaceTolerance:
    """The :class:`SurfaceTolerance` of a build123d shape, once it is meshed.

    Args:
        shape: a solid (or compound); faces are indexed in
            :func:`armature.meshes.mesh.faces_of` order.
        faced: its :func:`armature.meshes.mesh.tessellate_faces`, whose triangles
            give the faces' areas (faster than OCCT's, as good for a volume bound).

    Raises:
        ValueError: the shape is not meshed.
    """
    from OCP.BRepAdaptor import BRepAdaptor_Surface
    from OCP.collections import (
        IndexedDataMap_TopoDS_Shape_List_TopoDS_Shape_TopTools_ShapeMapHasher as TopTools_IndexedDataMapOfShapeListOfShape,
    )
    from OCP.collections import IndexedMap_TopoDS_Shape_TopTools_ShapeMapHasher as TopTools_IndexedMapOfShape
    from OCP.gp import gp_Pnt
    from OCP.TopAbs import TopAbs_EDGE, TopAbs_FACE
    from OCP.TopExp import TopExp
    from OCP.TopoDS import TopoDS

    from armature.meshes.mesh import faces_of

    faces = faces_of(shape)
    face_map = TopTools_IndexedMapOfShape()
    TopExp.MapShapes_s(shape.wrapped, TopAbs_FACE, face_map)
    areas = np.bincount(faced.face_index, weights=faced.mesh.area_faces, minlength=len(faces))
    bounds: list[FaceTolerance] = []
    for k, face in enumerate(faces):
        kind, bound = _face_bound(face, BRepAdaptor_Surface(face.wrapped).GetType())
        bounds.append(FaceTolerance(k, kind, bound, float(areas[k])))

    edge_faces = TopTools_IndexedDataMapOfShapeListOfShape()
    TopExp.MapShapesAndAncestors_s(shape.wrapped, TopAbs_EDGE, TopAbs_FACE, edge_faces)
    points, tolerance, reach = [], [], []
    for e in range(1, edge_faces.Extent() + 1):
        edge = TopoDS.Edge(edge_faces.FindKey(e))
        ancestors = edge_faces.FindFromIndex(e)
        if ancestors.Size() != 2:
            continue  # a free or non-manifold edge: no two faces meet on it
        # First()/Last(): iterating an OCCT list from Python is slow.
        around = sorted({face_map.FindIndex(ancestors.First()) - 1, face_map.FindIndex(ancestors.Last()) - 1})
        if len(around) < 2 or around[0] < 0:
            continue  # a seam: the face meets itself
        curved = [bounds[i].bound for i in around if bounds[i].kind != "plane"]
        if not curved:
            continue  # two planes meet on a straight line: both held to the precision
        edge_bound = sum(bounds[i].bound for i in around[:2])
        spacing = float(edge_spacing(edge_bound))
        along = _edge_points(edge, spacing)
        factor = 1.0
        for p in along[np.linspace(0, len(along) - 1, EDGE_SAMPLES).round().astype(int)]:
            at = gp_Pnt(*p)
            n1, n2 = (_normal(faces[i], at) for i in around[:2])
            if n1 is None or n2 is None:
                factor = SHALLOW_ANGLE_CAP
                break
            sine = float(np.linalg.norm(np.cross(n1, n2)))
            factor = max(factor, float(edge_factor(sine)))
        points.append(along)
        tolerance.append(np.full(len(along), edge_tolerance(edge_bound, factor)))
        reach.append(np.full(len(along), edge_reach(edge_bound, factor, spacing)))
    zones = EdgeZone(
        np.vstack(points) if points else np.zeros((0, 3)),
        np.concatenate(tolerance) if tolerance else np.zeros(0),
        np.concatenate(reach) if reach else np.zeros(0),
    )
    return SurfaceTolerance(tuple(bounds), zones)
