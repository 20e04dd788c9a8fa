"""Printable parts of a design: solids (manifold3d), checks and export (trimesh).

>>> from brushdesign.cad import build_parts, write_parts   # doctest: +SKIP
>>> parts = build_parts(design)                             # doctest: +SKIP
>>> summary = write_parts(spec, OutputDir("cad/my-robot"))  # doctest: +SKIP

Parts are modelled in SI and written in millimetres (``units`` is the only
place millimetres appear).  Every part is checked (:mod:`.checks`) before any
file is written; a part that fails raises
:class:`~brushdesign.errors.GeometryError`.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

from brushdesign.cad import export, slicer
from brushdesign.cad.bodies import differential_body, motor_pocket_size, single_body
from brushdesign.cad.checks import PartCheck, check_part
from brushdesign.cad.mounts import brush_mount
from brushdesign.cad.solids import Part
from brushdesign.cad.stewart_parts import holonomic_parts
from brushdesign.errors import GeometryError
from brushdesign.io import OutputDir
from brushdesign.optimize.buildability import mount_footprint
from brushdesign.spec import Design, Spec

__all__ = ["Part", "PartCheck", "build_parts", "check_parts", "parts_summary", "write_parts"]

#: Format number of parts.json.
PARTS_FORMAT = 1


def build_parts(design: Design) -> list[Part]:
    """The parts of a design's layout (unchecked solids, SI, flat on the bed).

    ``single``: brush mount + body; ``differential``: body + two brush mounts;
    ``holonomic``: Stewart platform, three links, three cranks, main body.  Each
    mount's footprint is :func:`brushdesign.optimize.buildability.mount_footprint`
    (the one the optimizer's margins use).

    Raises
    ------
    GeometryError
        When a part cannot be built (bristles that do not fit, pockets larger
        than the body, ...).
    """
    spec = design.spec
    body = spec.robot.body
    layout = spec.robot.layout
    if layout == "single":
        return [brush_mount(design, *mount_footprint(layout, body.length, body.width),
                            min_width=body.width),
                single_body(design)]
    if layout == "differential":
        track = design.track_width
        if track is None:
            raise GeometryError("body", "robot.track_width", "the differential layout needs it")
        under_motor = motor_pocket_size(design)[1] + 2.0 * spec.cad.min_wall
        return [differential_body(design),
                brush_mount(design, *mount_footprint(layout, body.length, body.width, track),
                            quantity=2, min_width=under_motor)]
    return holonomic_parts(design)


def check_parts(parts: list[Part], spec: Spec) -> list[tuple[Part, PartCheck, object]]:
    """Check every part; ``(part, check, millimetre mesh)`` each (raises on the first failure)."""
    return [(part, *check_part(part, spec.cad)) for part in parts]


def _box(check: PartCheck) -> dict[str, list[float]]:
    low, high = check.bounding_box
    return {"min": [float(v) for v in low], "max": [float(v) for v in high],
            "size": [float(v) for v in high - low]}


def _part_entry(part: Part, check: PartCheck, file: str) -> dict[str, object]:
    return {
        "name": part.name, "file": file, "quantity": part.quantity,
        "description": part.description,
        "volume_m3": check.volume, "mass_kg": check.mass,
        "bounding_box_m": _box(check),
        "thinnest_wall_m": check.thinnest_wall, "thinnest_wall_kind": check.thinnest_wall_kind,
        "thinnest_wall_height_m": check.thinnest_wall_height,
        "min_feature_ok": check.min_feature_ok, "bodies": check.bodies,
        "triangles": check.triangles,
        "holes": {"count": len(part.holes),
                  "designed_inclination_rad": sorted({h.inclination for h in part.holes}),
                  "measured_inclination_rad": [float(v) for v in check.hole_inclinations],
                  "max_axis_error_rad": check.hole_axis_error},
        "layout": part.layout,
        "print_time_s": None,
    }


def parts_summary(spec: Spec, checked: list[tuple[Part, PartCheck, object]],
                  files: dict[str, str]) -> dict[str, object]:
    """The parts.json object (SI; the mesh files are in millimetres)."""
    design = Design.from_spec(spec)
    entries = [_part_entry(part, check, files[part.name]) for part, check, _ in checked]
    return {
        "tool": "brushdesign", "format": PARTS_FORMAT, "name": spec.name,
        "layout": spec.robot.layout,
        "units": {"json": "SI (m, m^3, kg, s, rad)", "mesh_files": "millimetre"},
        "design": design.values(),
        "print_settings": {"nozzle_m": spec.cad.nozzle, "min_wall_m": spec.cad.min_wall,
                           "clearance_m": spec.cad.clearance, "density_kg_m3": spec.cad.density},
        "total_mass_kg": math.fsum(e["mass_kg"] * e["quantity"] for e in entries),  # type: ignore[operator]
        "parts": entries,
        "files": {"3mf": "parts.3mf", "parts": "parts.json"},
        "slicer": None,
    }


def _slice(summary: dict[str, object], meshes: list[tuple[str, object, int]],
           spec: Spec) -> None:
    """Check every STL with PrusaSlicer and record its printing time (in place)."""
    entries = {e["name"]: e for e in summary["parts"]}  # type: ignore[union-attr,index]
    with tempfile.TemporaryDirectory(prefix="brushdesign-parts-") as folder:
        for name, mesh, _ in meshes:
            path = Path(folder) / f"{name}.stl"
            path.write_bytes(export.stl_bytes(mesh))  # type: ignore[arg-type]
            info = slicer.mesh_info(path)
            if not info.manifold or info.parts != 1:
                raise GeometryError(name, "geometry", f"PrusaSlicer reports manifold = "
                                    f"{'yes' if info.manifold else 'no'}, {info.parts} parts")
            entries[name]["print_time_s"] = slicer.slice_part(path, spec.cad)
    summary["slicer"] = {"name": "prusa-slicer", "checked": "manifold = yes, one part",
                         "layer_height_m": 0.5 * spec.cad.nozzle}


def write_parts(spec: Spec, outdir: OutputDir, slice_with_slicer: bool | None = None
                ) -> dict[str, object]:
    """Build, check and write a design's parts; returns the parts.json object.

    Writes ``<part>.stl`` (binary, millimetres) per part, ``parts.3mf`` with
    every part (and its copies) and ``parts.json``.  Nothing is written unless
    every part passes its checks.

    Parameters
    ----------
    spec : Spec
        A spec whose design variables are all fixed.
    outdir : OutputDir
    slice_with_slicer : bool or None
        Check and time each part with PrusaSlicer; None (default) does so when
        the slicer is installed.

    Raises
    ------
    SpecError
        When a design variable is still a range.
    GeometryError
        When a part cannot be built or fails a check.
    """
    design = Design.from_spec(spec)
    checked = check_parts(build_parts(design), spec)
    files = {part.name: f"{part.name}.stl" for part, _, _ in checked}
    summary = parts_summary(spec, checked, files)
    meshes = [(part.name, mesh, part.quantity) for part, _, mesh in checked]
    if slice_with_slicer or (slice_with_slicer is None and slicer.find_slicer()):
        _slice(summary, meshes, spec)
    threemf = export.threemf_bytes(meshes, spec.name)  # type: ignore[arg-type]
    for name, mesh, _ in meshes:
        outdir.write_bytes(files[name], export.stl_bytes(mesh))  # type: ignore[arg-type]
    outdir.write_bytes("parts.3mf", threemf)
    outdir.write_json("parts.json", summary)
    return summary
