"""SI <-> millimetre conversion: the only place where millimetres appear.

Every part is modelled in SI (metres).  Printers and slicers read STL and 3MF
files in millimetres, so the meshes handed to the checks and the exporters are
scaled here, once, and the measurements taken on them are scaled back here.
"""

from __future__ import annotations

import manifold3d
import numpy as np
import trimesh

#: One millimetre [m].
MILLIMETRE = 1e-3


def to_millimetres(length: float) -> float:
    """A length in millimetres from metres.

    Examples
    --------
    >>> to_millimetres(0.0024)
    2.4
    """
    return float(length) / MILLIMETRE


def from_millimetres(length_mm: float) -> float:
    """A length in metres from millimetres."""
    return float(length_mm) * MILLIMETRE


def lengths_from_millimetres(lengths_mm: np.ndarray) -> np.ndarray:
    """An array of lengths [m] from millimetres."""
    return np.asarray(lengths_mm, dtype=float) * MILLIMETRE


def area_from_square_millimetres(area_mm2: float) -> float:
    """An area [m^2] from square millimetres."""
    return float(area_mm2) * MILLIMETRE**2


def volume_from_cubic_millimetres(volume_mm3: float) -> float:
    """A volume [m^3] from cubic millimetres."""
    return float(volume_mm3) * MILLIMETRE**3


def mesh_in_millimetres(solid: manifold3d.Manifold) -> tuple[trimesh.Trimesh, np.ndarray]:
    """The triangle mesh of an SI solid, scaled to millimetres.

    Parameters
    ----------
    solid : manifold3d.Manifold
        A part modelled in metres.

    Returns
    -------
    mesh : trimesh.Trimesh
        Vertices in millimetres (float64), faces in manifold3d's order; not
        processed beyond merging identical vertices, so face ``k`` is
        triangle ``k`` of the solid.
    original_ids : ndarray of int, shape (faces,)
        The manifold3d original id each face came from (which primitive of
        the CSG made it); used to find the faces of a given hole.
    """
    gl = solid.to_mesh64()
    vertices = np.array(gl.vert_properties, dtype=np.float64)[:, :3] / MILLIMETRE
    faces = np.array(gl.tri_verts, dtype=np.int64)
    original_ids = np.empty(len(faces), dtype=np.int64)
    run_index = np.asarray(gl.run_index, dtype=np.int64) // 3
    for run, original in enumerate(np.asarray(gl.run_original_id, dtype=np.int64)):
        original_ids[run_index[run] : run_index[run + 1]] = original
    mesh = trimesh.Trimesh(vertices=vertices, faces=faces, process=False)
    mesh.merge_vertices(merge_tex=True, merge_norm=True)
    return mesh, original_ids
