"""Binary STL and 3MF files with deterministic bytes.

STL comes from trimesh's binary writer (zeroed header, float32 normals and
vertices in the face order of the mesh).  3MF comes from trimesh's writer,
then normalized: trimesh stamps random ``p:UUID`` attributes and the current
time into the zip, so the UUIDs are replaced by name-based ones
(``uuid5`` of the entry and the attribute's rank) and the archive is rewritten
with its entries sorted, a fixed date (1980-01-01) and fixed permissions.
Same meshes in, same bytes out.
"""

from __future__ import annotations

import io
import re
import uuid
import zipfile
from collections.abc import Sequence

import numpy as np
import trimesh
from trimesh.exchange.stl import export_stl
from trimesh.exchange.threemf import export_3MF

from brushdesign.cad.units import to_millimetres

#: Namespace of the name-based UUIDs written into 3MF files.
UUID_NAMESPACE = uuid.UUID("6f2b1c1e-58a4-4b8e-9a8c-6b7d2f0e9a11")
#: Gap between parts laid out on the 3MF build plate, in units of the largest part.
_GAP_FRACTION = 0.15
_UUID = re.compile(rb'(UUID=")[0-9a-fA-F-]{36}(")')
_FIXED_DATE = (1980, 1, 1, 0, 0, 0)


def stl_bytes(mesh: trimesh.Trimesh) -> bytes:
    """Binary STL of a mesh, in the mesh's own units (the parts are in millimetres)."""
    return export_stl(mesh)


def _named_uuids(entry: str, payload: bytes) -> bytes:
    """Replace each ``UUID="..."`` by ``uuid5(entry:rank)``, in order of appearance."""
    pieces, last = [], 0
    for rank, match in enumerate(_UUID.finditer(payload)):
        named = str(uuid.uuid5(UUID_NAMESPACE, f"{entry}:{rank}")).encode()
        pieces += [payload[last : match.start()], match.group(1), named, match.group(2)]
        last = match.end()
    return b"".join([*pieces, payload[last:]])


def _normalize_zip(data: bytes) -> bytes:
    """Rewrite a zip with sorted entries, fixed dates and name-based 3MF UUIDs."""
    source = zipfile.ZipFile(io.BytesIO(data))
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w") as target:
        for name in sorted(source.namelist()):
            payload = source.read(name)
            payload = _named_uuids(name, payload)
            info = zipfile.ZipInfo(name, date_time=_FIXED_DATE)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.create_system = 3
            info.external_attr = 0o644 << 16
            target.writestr(info, payload, compress_type=zipfile.ZIP_DEFLATED, compresslevel=6)
    return out.getvalue()


def threemf_bytes(meshes: Sequence[tuple[str, trimesh.Trimesh, int]], title: str) -> bytes:
    """One 3MF (unit millimetre) holding every part, laid out in a row on the plate.

    Parameters
    ----------
    meshes : sequence of (name, mesh, quantity)
        Millimetre meshes; ``quantity`` copies of each are placed.
    title : str
        Written as the 3MF ``Title`` metadata.
    """
    scene = trimesh.Scene(metadata={"Title": title, "Application": "brushdesign"})
    largest = max(float(np.max(mesh.extents[:2])) for _, mesh, _ in meshes)
    gap = _GAP_FRACTION * largest
    x = 0.0
    for name, mesh, quantity in meshes:
        low, high = mesh.bounds
        for copy in range(quantity):
            transform = np.eye(4)
            transform[:3, 3] = (x - low[0], -0.5 * (low[1] + high[1]), 0.0)
            scene.add_geometry(
                mesh, geom_name=name, node_name=f"{name}-{copy + 1}", transform=transform
            )
            x += float(high[0] - low[0]) + gap
    return _normalize_zip(export_3MF(scene))


def plate_3mf_bytes(
    meshes: dict[str, trimesh.Trimesh], slots: Sequence[object], title: str
) -> bytes:
    """One 3MF (millimetres) of one bed plate: each copy where :mod:`.arrange` put it.

    Parameters
    ----------
    meshes : dict name -> millimetre mesh (flat on the bed, centred on x, y)
    slots : sequence of :class:`~brushdesign.cad.arrange.Slot` (SI positions)
    title : str
    """
    scene = trimesh.Scene(metadata={"Title": title, "Application": "brushdesign"})
    for slot in slots:
        mesh = meshes[slot.name]  # type: ignore[attr-defined]
        low, high = mesh.bounds
        transform = np.eye(4)
        if slot.turned:  # type: ignore[attr-defined]
            transform[:2, :2] = [[0.0, -1.0], [1.0, 0.0]]
        centre = transform[:3, :3] @ (0.5 * (low + high))
        x, y = to_millimetres(slot.x), to_millimetres(slot.y)  # type: ignore[attr-defined]
        transform[:3, 3] = (x - centre[0], y - centre[1], 0.0)
        scene.add_geometry(
            mesh,
            geom_name=slot.name,  # type: ignore[attr-defined]
            node_name=f"{slot.name}-{slot.copy}",
            transform=transform,
        )  # type: ignore[attr-defined]
    return _normalize_zip(export_3MF(scene))
