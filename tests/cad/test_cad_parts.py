"""Parts of the bundled designs: solids, checks, hole axes, mass, failures."""

from __future__ import annotations

import math

import numpy as np
import pytest

from brushdesign.cad import build_parts, check_parts
from brushdesign.cad.checks import check_part
from brushdesign.cad.mounts import mount_layout
from brushdesign.cad.solids import Part, box, cylinder, on_bed
from brushdesign.cad.units import mesh_in_millimetres
from brushdesign.errors import GeometryError
from brushdesign.spec import Design


@pytest.fixture(scope="module")
def checked(head_design, diffdrive_design, paper_design):
    return {
        name: check_parts(build_parts(design), design.spec)
        for name, design in (
            ("head", head_design),
            ("diffdrive", diffdrive_design),
            ("paper", paper_design),
        )
    }


def test_layouts_give_the_intended_parts(checked):
    names = {
        key: [(part.name, part.quantity) for part, _, _ in value] for key, value in checked.items()
    }
    assert names["head"] == [("brush-mount", 1), ("body", 1)]
    assert names["diffdrive"] == [("body", 1), ("brush-mount", 2)]
    assert names["paper"] == [("stewart-platform", 1), ("link", 3), ("crank", 3), ("main-body", 1)]


def test_every_part_is_a_printable_solid(checked):
    for value in checked.values():
        for part, check, mesh in value:
            assert mesh.is_watertight and mesh.is_winding_consistent, part.name
            assert mesh.body_count == 1 and check.volume > 0
            assert mesh.bounds[0, 2] == pytest.approx(0.0, abs=1e-9)
            assert check.thinnest_wall >= 0.0008 * (1 - 1e-6)


def test_mass_is_volume_times_density(checked, head_design):
    """Reference: manifold3d's own volume of the SI solid (a second mesh library)."""
    for part, check, _ in checked["head"]:
        assert check.volume == pytest.approx(part.solid.volume(), rel=1e-9)
        assert check.mass == pytest.approx(part.solid.volume() * 1240.0, rel=1e-9)


def test_mount_hole_axes_match_the_design_inclination(checked, head_design):
    """Reference: the designed axis u = (cos a, 0, sin a); every face of a hole
    cylinder must have its normal orthogonal to u, within sin(0.5 deg)."""
    a = head_design.inclination
    axis = np.array([math.cos(a), 0.0, math.sin(a)])
    part, check, _ = checked["head"][0]
    mesh, original_ids = mesh_in_millimetres(part.solid)
    assert len(part.holes) == 10
    for hole in part.holes:
        normals = mesh.face_normals[original_ids == hole.original_id]
        assert len(normals) >= 24
        assert np.max(np.abs(normals @ axis)) < math.sin(math.radians(0.5))
    assert max(abs(v - a) for v in check.hole_inclinations) < math.radians(0.5)


def test_stewart_holes_are_normal_to_the_plate(checked):
    for part, check, _ in checked["paper"]:
        assert part.holes, part.name
        for measured in check.hole_inclinations:
            assert measured == pytest.approx(math.pi / 2, abs=math.radians(0.5))


def test_stewart_dimensions_come_from_the_kinematics(checked, paper_spec):
    """Reference: the spec's Stewart dimensions (crank 10 mm, link 20 mm, joints at 22 mm)."""
    parts = {part.name: (part, mesh) for part, _, mesh in checked["paper"]}
    link, crank = parts["link"][0], parts["crank"][0]
    assert link.layout["centre_distance_m"] == pytest.approx(0.020)
    assert crank.layout["centre_distance_m"] == pytest.approx(0.010)
    plate, mesh = parts["stewart-platform"]
    _, original_ids = mesh_in_millimetres(plate.solid)
    for hole in plate.holes:
        if hole.label.startswith("joint"):
            centre = mesh.triangles_center[original_ids == hole.original_id].mean(0)
            assert math.hypot(centre[0], centre[1]) == pytest.approx(22.0, abs=0.05)
    # 75 deg is inside the platform workspace (down to ~72.6 deg); the parts say so
    assert plate.layout["design_inclination_reachable"] is True
    assert plate.layout["min_inclination_rad"] < math.radians(75)


def test_tuft_rule_for_the_toothbrush_head(head_design):
    """Closed form: n_max = floor(0.6 (2 mm / 0.2 mm)^2) = 60 per tuft, 600 -> 10 tufts."""
    layout = mount_layout(head_design, 0.030, 0.014, min_width=0.014)
    assert (layout.kind, layout.holes, layout.bristles_per_hole) == ("tufts", 10, 60)
    assert layout.hole_diameter == pytest.approx(0.0022)
    a = head_design.inclination
    assert layout.pitch_along * math.sin(a) - layout.hole_diameter == pytest.approx(0.001)


def test_rods_get_one_hole_each(paper_design):
    layout = mount_layout(paper_design, 0.03, 0.03)
    assert (layout.kind, layout.holes, layout.hole_diameter) == ("rods", 1, pytest.approx(0.0026))


def test_too_many_bristles_is_a_geometry_error(head_spec):
    design = Design.from_spec(
        head_spec.with_values(
            {
                "motor.speed": 1000.0,
                "brush.inclination": math.radians(20),
                "brush.length": 0.01,
                "brush.section.diameter": 0.0003,
                "brush.bristles": 1500,
            }
        )
    )
    with pytest.raises(GeometryError) as info:
        build_parts(design)
    assert info.value.part == "brush-mount" and info.value.parameter == "brush.bristles"


def test_pockets_too_wide_for_the_body(diffdrive_design):
    design = Design.from_spec(diffdrive_design.spec.with_values({"robot.track_width": 0.048}))
    with pytest.raises(GeometryError, match="track_width"):
        build_parts(design)


def test_thin_wall_is_caught(head_spec):
    """A 0.5 mm wall between a hole and the edge fails the 0.8 mm minimum."""
    plate = box((0.02, 0.02, 0.004), (0, 0, 0.002))
    hole = cylinder((0.01 - 0.0005 - 0.002, 0.0, 0.002), (0, 0, 1), 0.01, 0.002)
    part = Part("thin", on_bed(plate - hole), 1, "test")
    with pytest.raises(GeometryError, match="min_wall") as info:
        check_part(part, head_spec.cad)
    assert info.value.part == "thin"


def test_thin_floor_is_caught(head_spec):
    """A pocket leaving a 0.4 mm floor fails as a floor/roof wall."""
    block = box((0.02, 0.02, 0.005), (0, 0, 0.0025))
    pocket = box((0.01, 0.01, 0.005), (0, 0, 0.0004 + 0.0025))
    with pytest.raises(GeometryError, match="floor/roof"):
        check_part(Part("floor", on_bed(block - pocket), 1, "test"), head_spec.cad)


def test_wrong_body_count_is_caught(head_spec):
    two = box((0.01, 0.01, 0.002), (-0.01, 0, 0.001)) + box((0.01, 0.01, 0.002), (0.01, 0, 0.001))
    with pytest.raises(GeometryError, match="2 separate bodies"):
        check_part(Part("two", two, 1, "test"), head_spec.cad)


def test_hole_axis_off_design_is_caught(head_spec):
    from brushdesign.cad.solids import Hole

    plate = box((0.02, 0.02, 0.004), (0, 0, 0.002))
    cutter = cylinder((0, 0, 0.002), (math.cos(0.7), 0, math.sin(0.7)), 0.03, 0.001)
    part = Part(
        "tilted",
        on_bed(plate - cutter),
        1,
        "test",
        holes=(Hole("h", cutter.original_id(), 0.002, 0.7 + math.radians(1)),),
    )
    with pytest.raises(GeometryError, match="hole axis"):
        check_part(part, head_spec.cad)
