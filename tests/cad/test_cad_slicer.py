"""Every generated part of two designs through the real PrusaSlicer command line."""

from __future__ import annotations

import pytest

from brushdesign.cad import slicer, write_parts
from brushdesign.io import OutputDir

pytestmark = [
    pytest.mark.slicer,
    pytest.mark.skipif(
        slicer.find_slicer() is None, reason="prusa-slicer is not installed (CI installs it)"
    ),
]


@pytest.mark.parametrize("fixture", ["head_design", "diffdrive_design", "paper_design"])
@pytest.mark.slow
def test_slicer_accepts_every_part(fixture, request, tmp_path):
    design = request.getfixturevalue(fixture)
    summary = write_parts(design.spec, OutputDir(tmp_path), slice_with_slicer=True)
    assert summary["slicer"]["name"] == "prusa-slicer"
    for entry in summary["parts"]:
        info = slicer.mesh_info(tmp_path / entry["file"])
        assert info.manifold, info.text  # --info, not the exit code: it repairs silently
        assert info.parts == 1
        assert info.facets == entry["triangles"]
        assert info.volume_mm3 * 1e-9 == pytest.approx(entry["volume_m3"], rel=1e-4)
        assert entry["print_time_s"] > 0
    for plate in summary["plates"]:  # each plate's 3MF sliced (exit 0) at the bed size
        assert plate["print_time_s"] > 0
        assert (tmp_path / plate["file"]).is_file()
    # Printed mass, reference: PrusaSlicer's own filament estimate ("filament used [g]")
    # at the same print profile (infill, perimeters, top/bottom layers, layer height,
    # density): the robot's printed mass within 10 %, each part within 15 % (small parts
    # are mostly perimeters and gap fill, which the surface-times-shell estimate counts
    # less exactly).
    model = sum(e["mass_kg"] * e["quantity"] for e in summary["parts"])
    sliced = sum(e["slicer_filament_kg"] * e["quantity"] for e in summary["parts"])
    assert model == pytest.approx(sliced, rel=0.10)
    for entry in summary["parts"]:
        assert entry["mass_kg"] == pytest.approx(entry["slicer_filament_kg"], rel=0.15)
    plate_total = sum(p["slicer_filament_kg"] for p in summary["plates"])
    assert plate_total == pytest.approx(sliced, rel=0.02)


def test_slicer_reports_a_broken_mesh(tmp_path):
    """A box with a face removed: PrusaSlicer must say manifold = no (or repair it)."""
    import trimesh

    mesh = trimesh.creation.box((10, 10, 10))
    mesh.update_faces([i for i in range(len(mesh.faces)) if i != 0])
    path = tmp_path / "open.stl"
    path.write_bytes(trimesh.exchange.stl.export_stl(mesh))
    info = slicer.mesh_info(path)
    assert not info.manifold


def test_parts_spread_over_several_plates_each_slice(head_design, tmp_path):
    """Reference: PrusaSlicer itself, with its bed set to the spec's bed: on a bed that
    holds one part at a time, each part gets its own plate and every plate slices (a part
    off the bed makes PrusaSlicer fail, which write_parts reports)."""
    spec = head_design.spec.with_values({"cad.bed_length": 0.042, "cad.bed_width": 0.026})
    summary = write_parts(spec, OutputDir(tmp_path), slice_with_slicer=True)
    plates = summary["plates"]
    assert len(plates) == sum(e["quantity"] for e in summary["parts"]) >= 2
    for plate in plates:
        assert len(plate["parts"]) == 1
        assert plate["print_time_s"] > 0
        assert (tmp_path / plate["file"]).is_file()
