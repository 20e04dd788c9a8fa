"""The robot as built: it stands, its pockets fit the catalogue parts, its mounts locate.

Every bundled spec (whatever its numbers are today) and the three specs of very
different size (coin cell, rubber legs, 285 g floor cleaner) are optimized once,
their parts written, and the properties measured back from the written meshes
(trimesh) and the catalogue, not read from the tool's own stance numbers.
"""

from __future__ import annotations

import json
import math
import re

import numpy as np
import pytest
import shapely
import trimesh

from brushdesign.cad import write_parts
from brushdesign.cad.printmass import printed_mass
from brushdesign.components import catalogue
from brushdesign.io import OutputDir
from brushdesign.optimize import optimize_spec
from brushdesign.spec import Design, load_spec

pytestmark = pytest.mark.slow

BUNDLED = ["toothbrush-head", "toothbrush-diffdrive", "paper-fully-actuated"]
NEW = ["coin-cell", "rubber-legs", "floor-cleaner"]


@pytest.fixture(scope="module")
def built(specs_dir, tmp_path_factory, request):
    """name -> (fixed spec, parts folder, parts.json) for every spec, built once."""
    import brushdesign.cad.slicer as slicer

    patch = pytest.MonkeyPatch()
    patch.setattr(slicer, "find_slicer", lambda: None)
    request.addfinalizer(patch.undo)
    out = {}
    for name in BUNDLED + NEW:
        spec = load_spec(specs_dir / f"{name}.yaml")
        fixed = optimize_spec(spec, starts=4).fixed_spec
        folder = tmp_path_factory.mktemp(name)
        summary = write_parts(fixed, OutputDir(folder))
        out[name] = (fixed, folder, summary)
    return out


def _mesh(folder, summary, name) -> trimesh.Trimesh:
    entry = next(p for p in summary["parts"] if p["name"] == name)
    return trimesh.load_mesh(folder / entry["file"], file_type="stl")


def _loops(mesh_mm, z_mm, origin=None):
    """Closed loops of a horizontal section as shapely polygons (planar frame), and the
    transform back to the mesh frame; the largest loop first."""
    origin = [0.0, 0.0, z_mm] if origin is None else origin
    section = mesh_mm.section(plane_origin=origin, plane_normal=[0, 0, 1])
    if section is None:
        return [], None
    planar, to_3d = section.to_2D()
    loops = [shapely.Polygon(p.exterior) for p in planar.polygons_closed if p is not None]
    return sorted(loops, key=lambda p: -p.area), to_3d


def _holes(mesh_mm, z_mm, origin=None):
    """The loops inside the largest one (holes and pockets), and the transform."""
    loops, to_3d = _loops(mesh_mm, z_mm, origin)
    return [p for p in loops[1:] if loops[0].contains(p)], to_3d


def _translation(item) -> np.ndarray:
    return np.asarray(item["placement"]["translation_m"], float)


def _catalogue_mass(component_name: str, kind: str) -> float:
    entries = {
        **catalogue()["motors"],
        **catalogue()["batteries"],
        **catalogue()["boards"],
        **catalogue()["servos"],
    }
    return entries[component_name.split(" #")[0]].mass


def _bristle_mass(fixed) -> float:
    design = Design.from_spec(fixed)
    d = design.bristle_diameter
    return (
        design.bristle_count
        * 0.25
        * math.pi
        * d**2
        * design.brush_length
        * fixed.brush.material.density
    )


def _measured_contacts(fixed, folder, summary) -> np.ndarray:
    """Tuft (rod) tips: the hole outlines on the mount's lower face, run down the axis."""
    design = Design.from_spec(fixed)
    a, l = design.inclination, design.brush_length
    name = "main-body" if fixed.robot.layout == "holonomic" else "brush-mount"
    mesh_mm = _mesh(folder, summary, name)
    z = 1e-3
    if name == "main-body":  # the guides pass the plate; the servo cradles hang lower
        layout = next(p for p in summary["parts"] if p["name"] == name)["layout"]
        z += -1e3 * (layout["thickness_m"] + layout["frame_offset_m"][2])
    loops, to_3d = _holes(mesh_mm, z)
    if name == "main-body":  # round guides, not the servo pockets through the plate
        loops = [p for p in loops if 4 * math.pi * p.area / p.length**2 > 0.9]
    holes = [np.array([p.centroid.x, p.centroid.y]) for p in loops]
    assert holes, "no hole outlines on the mount's lower face"
    centres = [
        trimesh.transform_points(np.array([[x, y, 0.0]]), to_3d)[0, :2] * 1e-3 for x, y in holes
    ]
    tips = []
    for placed in summary["assembly"]["parts"]:
        if placed["name"] == name:
            offset = _translation(placed)
            for c in centres:
                drop = l * math.cos(a) if name == "brush-mount" else l * math.cos(a)
                tips.append((c[0] + offset[0] - drop, c[1] + offset[1]))
    return np.array(tips)


@pytest.mark.parametrize("name", BUNDLED + NEW)
def test_robot_stands_with_margin(built, name):
    """Reference: the centre of mass recomputed here from the written STL meshes (trimesh
    centroids, printed masses) and the catalogue masses of the components, against the
    convex hull (shapely) of the tuft tips measured from the mount mesh's hole outlines:
    inside, at least 2 mm from every edge."""
    fixed, folder, summary = built[name]
    assembly = summary["assembly"]
    moments, total = np.zeros(3), 0.0
    for placed in assembly["parts"]:
        mesh_mm = _mesh(folder, summary, placed["name"])
        mass = printed_mass(mesh_mm, fixed.cad).mass
        moments += mass * (mesh_mm.center_mass * 1e-3 + _translation(placed))
        total += mass
    sets = fixed.robot.brush_sets
    for component in assembly["components"]:
        if component["kind"] == "bristles":
            mass = _bristle_mass(fixed)
            assert component["mass_kg"] >= mass  # plus the length held in the mount
            mass = component["mass_kg"]
        else:
            mass = _catalogue_mass(component["name"], component["kind"])
        moments += mass * _translation(component)
        total += mass
    com = moments / total
    tips = _measured_contacts(fixed, folder, summary)
    assert len(tips) >= 3
    hull = shapely.MultiPoint([tuple(t) for t in tips]).convex_hull
    assert isinstance(hull, shapely.Polygon) and hull.area > 0, "contacts on a line"
    point = shapely.Point(*com[:2])
    assert hull.contains(point)
    margin = hull.exterior.distance(point)
    assert margin >= 0.002 - 1e-9, f"{name}: centre of mass {margin * 1e3:.2f} mm from an edge"
    assert total == pytest.approx(assembly["mass_kg"]["total"], rel=1e-6)
    assert sets >= 1


def _coin_on_edge_fits(mesh_mm, centre_mm, part, clearance) -> None:
    """A coin of the catalogue size, made here, fits the written body standing on edge
    (axle x) at its centre, touches it moved past the clearance along x or down, and
    does not fit lying flat (mm)."""
    import manifold3d

    body = manifold3d.Manifold(
        manifold3d.Mesh(
            vert_properties=np.asarray(mesh_mm.vertices, np.float32),
            tri_verts=np.asarray(mesh_mm.faces, np.uint32),
        )
    )
    t, d, c = part.size[0] * 1e3, part.size[1] * 1e3, clearance * 1e3

    def overlap(dx: float, dz: float, flat: bool = False) -> float:
        coin = manifold3d.Manifold.cylinder(t, 0.5 * d, 0.5 * d, 256, True)
        coin = coin if flat else coin.rotate((0.0, 90.0, 0.0))
        coin = coin.translate(tuple(float(v) for v in centre_mm + [dx, 0.0, dz]))
        return (body ^ coin).volume() / coin.volume()

    assert overlap(0.0, 0.0) < 1e-4
    assert overlap(0.0, 0.0, flat=True) > 0.05
    assert overlap(0.0, -0.2) > 1e-3  # rests on the slot's floor
    for sign in (-1, 1):
        assert overlap(sign * (c - 0.05), 0.0) < 1e-4
        assert overlap(sign * (c + 0.1), 0.0) > 1e-4


@pytest.mark.parametrize("name", [n for n in BUNDLED + NEW if n != "paper-fully-actuated"])
def test_motor_pocket_clearance_against_the_catalogue(built, name):
    """Reference: the catalogue size of the chosen motor plus the spec's clearance, against
    the pocket outline measured in a section of the body mesh through the motor's centre
    (a coin motor: a coin-sized solid probing the body mesh, standing on edge)."""
    fixed, folder, summary = built[name]
    assembly = summary["assembly"]
    body = next(p for p in assembly["parts"] if p["name"] == "body")
    mesh_mm = _mesh(folder, summary, "body")
    clearance = fixed.cad.clearance
    motors = [c for c in assembly["components"] if c["kind"] == "motor"]
    assert len(motors) == fixed.robot.brush_sets
    for motor in motors:
        part = catalogue()["motors"][motor["name"].split(" #")[0]]
        centre = (_translation(motor) - _translation(body)) * 1e3
        if part.shape == "coin":
            _coin_on_edge_fits(mesh_mm, centre, part, clearance)
            continue
        rings, to_3d = _holes(mesh_mm, centre[2], origin=centre)
        local = trimesh.transform_points(centre[None], np.linalg.inv(to_3d))[0, :2]
        around = [r for r in rings if r.contains(shapely.Point(*local))]
        assert around, f"{name}: no pocket around the motor"
        low_x, low_y, high_x, high_y = min(around, key=lambda r: r.area).bounds
        along, across = sorted((high_x - low_x, high_y - low_y), reverse=True)
        d, length = part.size[1], part.size[0]
        want = (length + 2 * clearance, d + 2 * clearance)
        assert along * 1e-3 >= want[0] * (1 - 1e-6)
        assert across * 1e-3 >= want[1] * (1 - 1e-6) - 2e-5  # polygon sagitta
        assert along * 1e-3 <= want[0] / math.cos(math.pi / 48) + 1e-5


@pytest.mark.parametrize("name", [n for n in BUNDLED + NEW if n != "paper-fully-actuated"])
def test_mounts_locate_on_pins(built, name):
    """Reference: sections of the written meshes: two pins stand on the mount's top face,
    and each lands, after placement, inside a recess in the body's underside that is wider
    than the pin by the clearance."""
    fixed, folder, summary = built[name]
    assembly = summary["assembly"]
    entry = next(p for p in summary["parts"] if p["name"] == "brush-mount")
    layout = entry["layout"]
    mount = _mesh(folder, summary, "brush-mount")
    t, pin_h, pin_d = layout["thickness_m"], layout["pin_height_m"], layout["pin_diameter_m"]
    pins, to_3d = _loops(mount, (t + 0.5 * pin_h) * 1e3)
    assert len(pins) >= 2, "fewer than two pins above the plate"
    body_mesh = _mesh(folder, summary, "body")
    body = next(p for p in assembly["parts"] if p["name"] == "body")
    holes, r_to_3d = _holes(body_mesh, 0.5 * pin_h * 1e3)
    for placed in (p for p in assembly["parts"] if p["name"] == "brush-mount"):
        shift = (_translation(placed) - _translation(body)) * 1e3
        for pin in pins:
            assert 2 * math.sqrt(pin.area / math.pi) == pytest.approx(pin_d * 1e3, rel=0.02)
            c = np.array([pin.centroid.x, pin.centroid.y, 0.0])
            world = trimesh.transform_points(c[None], to_3d)[0] + shift
            local = trimesh.transform_points(
                world[None] * [1, 1, 0] + [0, 0, 0.5 * pin_h * 1e3], np.linalg.inv(r_to_3d)
            )[0, :2]
            home = [h for h in holes if h.contains(shapely.Point(*local))]
            assert home, f"{name}: a pin has no recess in the body"
            width = 2 * math.sqrt(home[0].area / math.pi) * 1e-3
            assert width >= pin_d + 2 * fixed.cad.clearance * 0.99


def test_heavy_design_gets_several_plates(built):
    """Reference: the bed area: the floor cleaner's 200 x 180 mm body alone takes the
    250 x 210 mm bed, so its mounts need a second plate; every copy is on exactly one
    plate, inside the bed."""
    fixed, _, summary = built["floor-cleaner"]
    plates = summary["plates"]
    assert len(plates) >= 2
    copies = sorted((p["name"], p["copy"]) for plate in plates for p in plate["parts"])
    wanted = sorted((e["name"], k + 1) for e in summary["parts"] for k in range(e["quantity"]))
    assert copies == wanted
    for plate in plates:
        for slot in plate["parts"]:
            x, y = slot["bed_position_m"]
            assert 0 < x < fixed.cad.bed_length and 0 < y < fixed.cad.bed_width


def test_tufts_keep_the_physics_bristles(built):
    """Reference: the spec's bristle count: the tufts of each mount hold exactly the
    bristles per set that the physics models (split over more holes when the stance asks
    for it), at the design inclination."""
    for name in BUNDLED + NEW:
        fixed, _, summary = built[name]
        if fixed.robot.layout == "holonomic":
            continue
        layout = next(p for p in summary["parts"] if p["name"] == "brush-mount")["layout"]
        count = Design.from_spec(fixed).bristle_count
        per, holes = layout["bristles_per_hole"], layout["holes"]
        assert per * holes >= count > (per - 1) * holes
        assert layout["rows"] >= 2


def test_mass_closes_without_robot_mass(specs_dir, tmp_path, monkeypatch):
    """Reference: the built mass recomputed here from the written meshes (printed mass of
    each STL x quantity) plus the catalogue masses and the bristles, against the mass the
    physics used (design.json ``mass.used_kg``): within 1 %."""
    import brushdesign.cad.slicer as slicer
    from brushdesign.cli import main

    monkeypatch.setattr(slicer, "find_slicer", lambda: None)
    # the bundled head is the robot meant to be sized this way (its targets are reachable
    # at the mass it closes on); drop a robot.mass should one ever be added to it
    text = re.sub(
        r"^  mass: .*\n",
        "",
        (specs_dir / "toothbrush-head.yaml").read_text(),
        count=1,
        flags=re.MULTILINE,
    )
    spec = tmp_path / "no-mass.yaml"
    spec.write_text(text)
    assert load_spec(spec).robot.mass_source == "built"
    assert (
        main(["optimize", str(spec), "-o", str(tmp_path / "out"), "--no-report", "--starts", "4"])
        == 0
    )
    design = json.loads((tmp_path / "out" / "design.json").read_text())
    parts = json.loads((tmp_path / "out" / "cad" / "parts.json").read_text())
    assert design["mass"]["source"] == "built" and design["mass"]["iterations"] >= 2
    fixed = load_spec(spec)
    printed = sum(
        printed_mass(trimesh.load_mesh(tmp_path / "out" / "cad" / e["file"]), fixed.cad).mass
        * e["quantity"]
        for e in parts["parts"]
    )
    bought = sum(
        _catalogue_mass(c["name"], c["kind"])
        for c in parts["assembly"]["components"]
        if c["kind"] != "bristles"
    )
    bristles = sum(c["mass_kg"] for c in parts["assembly"]["components"] if c["kind"] == "bristles")
    assert bristles < 0.2 * (printed + bought)
    assert design["mass"]["used_kg"] == pytest.approx(printed + bought + bristles, rel=0.01)
