"""Checks on a part's mesh before anything is written.

All checks run on the very mesh that is exported (millimetres); results are
given back in SI.

* **Topology**: watertight, consistent winding, positive volume, the intended
  number of bodies, lowest point on the bed.
* **Thinnest wall**, measured the way an FDM slicer sees the part:

  - *in-layer walls*: the part is sliced at every layer (height
    ``nozzle / 2``); in each slice the distance between every pair of
    boundary rings (outline and holes) is a wall;
  - *floors and roofs*: vertical rays on a grid (``nozzle`` spacing) give the
    solid runs along ``z``; each run is a floor/roof thickness.  Runs that
    begin or end on an inclined hole's faces are left out: where a hole meets
    a face at the acute angle ``a`` its lip thins to zero, a lip the slicer
    builds as an overhang across layers rather than as a wall.

  The thinnest wall is the smaller of the two; below ``min_wall`` the part
  fails.
* **Minimum feature**: every slice polygon, eroded by ``nozzle / 2``, must
  survive and not split (no solid narrower than one extrusion line).
* **Hole axes**: the faces of each hole (found by the manifold3d original id
  of its cutter) have normals orthogonal to the axis, so the axis is the
  eigenvector of the smallest eigenvalue of ``sum(area n n^T)``; its angle
  with the bed plane must equal the designed one within ``AXIS_TOLERANCE``.
* **Mass** = volume * the spec's print density; bounding box.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import shapely
import trimesh

from brushdesign.cad import units
from brushdesign.cad.solids import Part
from brushdesign.errors import GeometryError
from brushdesign.spec.model import Cad

#: Largest allowed difference between a measured and a designed hole axis [rad].
AXIS_TOLERANCE = math.radians(0.5)
#: Fractional offsets of the slice heights and ray grid, off any designed face.
_OFFSET = 0.3819660112501051


@dataclass(frozen=True)
class PartCheck:
    """What the checks measured on one part (SI).

    Attributes
    ----------
    volume : float  [m^3]
    mass : float  [kg]           volume * print density
    bounding_box : ndarray (2, 3) [m]   lowest and highest corner
    thinnest_wall : float  [m]
    thinnest_wall_kind : str     ``"in-layer"`` or ``"floor/roof"``
    thinnest_wall_height : float [m]  height of the slice or run where it is
    min_feature_ok : bool
    bodies : int
    hole_inclinations : tuple of float [rad]   measured axis angles with the bed plane
    hole_axis_error : float [rad]   largest |measured - designed|
    triangles : int
    """

    volume: float
    mass: float
    bounding_box: np.ndarray
    thinnest_wall: float
    thinnest_wall_kind: str
    thinnest_wall_height: float
    min_feature_ok: bool
    bodies: int
    hole_inclinations: tuple[float, ...]
    hole_axis_error: float
    triangles: int


def hole_axis(mesh: trimesh.Trimesh, faces: np.ndarray) -> np.ndarray:
    """Unit axis of a cylindrical hole from its faces' normals; shape (3,).

    The area-weighted scatter ``sum(a n n^T)`` of the normals of a cylinder is
    rank two, the axis spans its null space.
    """
    normals = mesh.face_normals[faces]
    weights = mesh.area_faces[faces]
    scatter = (normals * weights[:, None]).T @ normals
    _, vectors = np.linalg.eigh(scatter)
    axis = vectors[:, 0]
    return axis if axis[2] >= 0 else -axis


def _ring_distances(rings: list[shapely.LinearRing]) -> float:
    if len(rings) < 2:
        return math.inf
    first, second = np.triu_indices(len(rings), 1)
    array = np.array(rings, dtype=object)
    return float(np.min(shapely.distance(array[first], array[second])))


def layer_walls(
    mesh: trimesh.Trimesh, layer_mm: float, erosion_mm: float
) -> tuple[float, float, bool]:
    """Thinnest in-layer wall [mm], its height [mm], and whether every feature survives.

    Parameters
    ----------
    mesh : trimesh.Trimesh  in millimetres
    layer_mm : float        slice spacing [mm]
    erosion_mm : float      erosion radius of the minimum-feature test [mm]
    """
    top = float(mesh.bounds[1, 2])
    heights = np.arange((0.5 + 0.1 * _OFFSET) * layer_mm, top, layer_mm)
    sections = mesh.section_multiplane(
        plane_origin=[0.0, 0.0, 0.0], plane_normal=[0.0, 0.0, 1.0], heights=heights
    )
    thinnest, where, features_ok = math.inf, 0.0, True
    for height, section in zip(heights, sections, strict=True):
        if section is None:
            continue
        loops = [polygon for polygon in section.polygons_closed if polygon is not None]
        if not loops:
            continue
        distance = _ring_distances([loop.exterior for loop in loops])
        if distance < thinnest:
            thinnest, where = distance, float(height)
        solid = shapely.make_valid(functools.reduce(shapely.symmetric_difference, loops))
        for polygon in getattr(solid, "geoms", [solid]):
            if not isinstance(polygon, shapely.Polygon) or polygon.area == 0.0:
                continue
            eroded = polygon.buffer(-erosion_mm)
            if eroded.is_empty or len(getattr(eroded, "geoms", [eroded])) > 1:
                features_ok = False
    return thinnest, where, features_ok


def vertical_runs(
    mesh: trimesh.Trimesh, spacing_mm: float, excluded: np.ndarray
) -> tuple[float, float]:
    """Thinnest solid run along ``z`` [mm] and its lower end [mm].

    Vertical rays on a grid of ``spacing_mm``; runs bounded by a face in
    ``excluded`` (boolean per face) are left out.
    """
    triangles = mesh.triangles
    normal_z = mesh.face_normals[:, 2]
    usable = np.abs(normal_z) > 1e-9
    low_corner = mesh.bounds[0, :2] + _OFFSET * spacing_mm
    columns = np.ceil((mesh.bounds[1, :2] - low_corner) / spacing_mm).astype(int) + 1
    xy = triangles[:, :, :2]
    first = np.ceil((xy.min(1) - low_corner) / spacing_mm).astype(int)
    last = np.floor((xy.max(1) - low_corner) / spacing_mm).astype(int)
    counts = np.clip(last - first + 1, 0, None)
    per_face = np.where(usable, counts[:, 0] * counts[:, 1], 0)
    face = np.repeat(np.arange(len(triangles)), per_face)
    local = np.arange(len(face)) - np.repeat(np.cumsum(per_face) - per_face, per_face)
    ix = first[face, 0] + local // counts[face, 1]
    iy = first[face, 1] + local % counts[face, 1]
    point = low_corner + np.stack([ix, iy], 1) * spacing_mm
    a, b, c = (triangles[face, k] for k in range(3))
    u, v, w = b[:, :2] - a[:, :2], c[:, :2] - a[:, :2], point - a[:, :2]
    det = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
    s = (w[:, 0] * v[:, 1] - w[:, 1] * v[:, 0]) / det
    t = (u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]) / det
    inside = (s >= 0) & (t >= 0) & (s + t <= 1)
    z = a[:, 2] + s * (b[:, 2] - a[:, 2]) + t * (c[:, 2] - a[:, 2])
    ray = (ix * columns[1] + iy)[inside]
    z, face = z[inside], face[inside]
    order = np.lexsort((z, ray))
    ray, z, face = ray[order], z[order], face[order]
    starts = np.flatnonzero(np.r_[True, ray[1:] != ray[:-1]])
    counts = np.diff(np.r_[starts, len(ray)])
    # a ray through an edge or vertex has an odd hit count: parity unknown, skip it
    position = np.arange(len(ray)) - np.repeat(starts, counts)
    valid = np.repeat(counts % 2 == 0, counts)
    enter = np.flatnonzero(valid & (position % 2 == 0))
    leave = enter + 1
    runs = z[leave] - z[enter]
    keep = ~(excluded[face[enter]] | excluded[face[leave]]) & (runs > 1e-6)
    if not np.any(keep):
        return math.inf, 0.0
    k = int(np.argmin(np.where(keep, runs, np.inf)))
    thinnest, where = float(runs[k]), float(z[enter[k]])
    return thinnest, where


def check_part(part: Part, cad: Cad) -> tuple[PartCheck, trimesh.Trimesh]:
    """Run every check on a part; return the measurements and its millimetre mesh.

    Raises
    ------
    GeometryError
        Naming the part and what failed.
    """
    mesh, original_ids = units.mesh_in_millimetres(part.solid)
    name = part.name
    if len(mesh.faces) == 0:
        raise GeometryError(name, "geometry", "the solid is empty")
    if not mesh.is_watertight:
        raise GeometryError(name, "geometry", "the mesh is not watertight")
    if not mesh.is_winding_consistent:
        raise GeometryError(name, "geometry", "the face winding is inconsistent")
    if not mesh.volume > 0:
        raise GeometryError(name, "geometry", f"volume {mesh.volume:.3g} mm^3 is not positive")
    bodies = int(mesh.body_count)
    if bodies != part.bodies:
        raise GeometryError(name, "geometry", f"{bodies} separate bodies, {part.bodies} intended")
    if abs(mesh.bounds[0, 2]) > 1e-6:
        raise GeometryError(name, "geometry", "the part does not sit on the bed")
    inclinations, axis_error = [], 0.0
    hole_faces = np.zeros(len(mesh.faces), dtype=bool)
    for hole in part.holes:
        faces = np.flatnonzero(original_ids == hole.original_id)
        if len(faces) < 3:
            raise GeometryError(name, hole.label, "the hole is missing from the mesh")
        if abs(hole.inclination - 0.5 * math.pi) > 1e-9:
            hole_faces[faces] = True
        axis = hole_axis(mesh, faces)
        measured = math.asin(min(1.0, abs(float(axis[2]))))
        inclinations.append(measured)
        axis_error = max(axis_error, abs(measured - hole.inclination))
    if axis_error > AXIS_TOLERANCE:
        raise GeometryError(
            name,
            "brush.inclination",
            f"a hole axis is off by {math.degrees(axis_error):.3g} deg from the design",
        )
    layer_mm = units.to_millimetres(0.5 * cad.nozzle)
    in_layer, in_layer_z, features_ok = layer_walls(
        mesh, layer_mm, units.to_millimetres(0.5 * cad.nozzle)
    )
    vertical, vertical_z = vertical_runs(mesh, units.to_millimetres(cad.nozzle), hole_faces)
    if in_layer <= vertical:
        thinnest, kind, height = in_layer, "in-layer", in_layer_z
    else:
        thinnest, kind, height = vertical, "floor/roof", vertical_z
    thinnest_m = units.from_millimetres(thinnest)
    if not thinnest_m >= cad.min_wall * (1.0 - 1e-6):
        raise GeometryError(
            name,
            "cad.min_wall",
            f"thinnest {kind} wall {thinnest_m:.3g} m at "
            f"z = {units.from_millimetres(height):.3g} m is below "
            f"{cad.min_wall:.3g} m",
        )
    if not features_ok:
        raise GeometryError(name, "cad.nozzle", "a feature is narrower than the nozzle")
    volume = units.volume_from_cubic_millimetres(mesh.volume)
    check = PartCheck(
        volume=volume,
        mass=volume * cad.density,
        bounding_box=units.lengths_from_millimetres(mesh.bounds),
        thinnest_wall=thinnest_m,
        thinnest_wall_kind=kind,
        thinnest_wall_height=units.from_millimetres(height),
        min_feature_ok=features_ok,
        bodies=bodies,
        hole_inclinations=tuple(inclinations),
        hole_axis_error=axis_error,
        triangles=len(mesh.faces),
    )
    return check, mesh
