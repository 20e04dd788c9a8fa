"""Parts of the fully-actuated (holonomic) robot: Stewart platform, links, cranks, main body.

Dimensions come from the controller's kinematics,
:class:`brushdesign.mechanism.stewart.StewartGeometry` and
:func:`~brushdesign.mechanism.stewart.linkage_parts` (one convention for both):
platform joints ``i = 0, 1, 2`` at body-frame angles ``90 + 120 i`` deg on the
circle ``joint_radius``, cranks of centre distance ``d = crank_length``, links
of centre distance ``link_length``, rods normal to the platform.

* **Platform** (printed flat): a disc with the three joint pin holes and, at
  ``ROD_RADIUS_FRACTION * joint_radius`` on the joint angles, three rod
  sleeves (the rods' prismatic joints), normal to the plate, ``ENGAGEMENT``
  rod diameters long.
* **Links** and **cranks**: flat bars with a pin hole at each end at the
  computed centre distance (a link's ends take ball studs or pins of
  ``JOINT_PIN_DIAMETER``; a crank's hub hole takes the servo horn screw).
* **Main body**: a plate of the spec's body footprint, below the platform
  (top face in the servo-axis plane ``z = 0``), with one guide per rod.  Each
  guide is a vertical hole wide enough for the rod over the whole workspace:
  the rod line, normal to the platform, is intersected with the plate's top
  and bottom planes for the nominal pose and for the workspace boundary
  (``max_tilt`` in 72 directions), and the guide radius is the largest
  offset from the nominal crossing plus the rod's tilted half-width
  ``r / cos(max_tilt)``, plus the clearance.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from brushdesign.cad.rules import stewart_plate, stewart_wall
from brushdesign.cad.solids import Hole, Manifold, Part, box, cylinder, on_bed, union
from brushdesign.errors import GeometryError
from brushdesign.mechanism.stewart import (
    JOINT_ANGLES,
    LinkageParts,
    StewartGeometry,
    UnreachablePoseError,
    linkage_parts,
)
from brushdesign.spec import Design
from brushdesign.spec.model import Component, Components

if TYPE_CHECKING:
    from brushdesign.cad.registry import PartContext

#: Pins / ball studs at the link and platform joints, and the servo horn screw [m].
JOINT_PIN_DIAMETER = 2.0e-3
#: Rods sit at this fraction of the joint radius, on the joint angles.
ROD_RADIUS_FRACTION = 0.5
#: Rod sleeve length, in rod-hole diameters.
ENGAGEMENT = 3.0


def _geometry(design: Design) -> StewartGeometry:
    stewart = design.spec.robot.stewart
    if stewart is None:
        raise GeometryError(
            "stewart-platform",
            "robot.stewart",
            "the holonomic layout needs the Stewart platform dimensions",
        )
    geometry = StewartGeometry.from_spec(stewart)
    try:
        geometry.nominal_crank_angle  # noqa: B018  (raises when the linkage cannot close)
    except UnreachablePoseError as exc:
        raise GeometryError(
            "link",
            "robot.stewart.link_length",
            f"the linkage cannot reach the nominal pose: {exc.reason}",
        ) from exc
    return geometry


def _rod_hole(design: Design) -> float:
    if design.bristle_count != 1 or design.bristle_diameter is None:
        raise GeometryError(
            "stewart-platform",
            "brush.bristles",
            "the holonomic layout carries one round rod per brush set",
        )
    return design.bristle_diameter + design.spec.cad.clearance


def bar(
    name: str,
    centre_distance: float,
    hole_diameters: tuple[float, float],
    design: Design,
    quantity: int,
    description: str,
) -> Part:
    """A flat bar with a hole at each end ``centre_distance`` apart (a link or crank)."""
    cad = design.spec.cad
    wall, thickness = stewart_wall(cad.min_wall), stewart_plate(cad.min_wall)
    end_radius = 0.5 * max(hole_diameters) + wall
    if centre_distance < 2.0 * end_radius:
        raise GeometryError(
            name,
            "robot.stewart",
            f"centre distance {centre_distance:.3g} m "
            f"is shorter than two joint eyes ({2 * end_radius:.3g} m)",
        )
    ends = [
        cylinder((x, 0.0, 0.5 * thickness), (0, 0, 1), thickness, end_radius)
        for x in (-0.5 * centre_distance, 0.5 * centre_distance)
    ]
    outline = Manifold.batch_hull(ends)
    cutters = [
        cylinder((x, 0.0, 0.5 * thickness), (0, 0, 1), 2.0 * thickness, 0.5 * d)
        for x, d in zip(
            (-0.5 * centre_distance, 0.5 * centre_distance), hole_diameters, strict=True
        )
    ]
    solid = on_bed(outline - union(cutters))
    holes = tuple(
        Hole(f"joint {i}", c.original_id(), d, 0.5 * math.pi)
        for i, (c, d) in enumerate(zip(cutters, hole_diameters, strict=True))
    )
    return Part(
        name=name,
        solid=solid,
        quantity=quantity,
        description=description,
        holes=holes,
        layout={
            "centre_distance_m": centre_distance,
            "hole_diameters_m": list(hole_diameters),
            "thickness_m": thickness,
        },
    )


def platform(design: Design, geometry: StewartGeometry) -> Part:
    """The Stewart platform plate: three joint holes and three rod sleeves."""
    cad = design.spec.cad
    wall, thickness = stewart_wall(cad.min_wall), stewart_plate(cad.min_wall)
    pin = JOINT_PIN_DIAMETER + cad.clearance
    rod = _rod_hole(design)
    sleeve_radius, sleeve_height = 0.5 * rod + wall, ENGAGEMENT * rod
    radius = geometry.joint_radius + 0.5 * pin + wall
    rod_radius = ROD_RADIUS_FRACTION * geometry.joint_radius
    if rod_radius < sleeve_radius + wall / 2 or rod_radius + sleeve_radius > radius:
        raise GeometryError(
            "stewart-platform",
            "robot.stewart.joint_radius",
            f"a joint radius of {geometry.joint_radius:.3g} m leaves no room "
            f"for three rod sleeves of {2 * sleeve_radius:.3g} m",
        )
    unit = np.stack([np.cos(JOINT_ANGLES), np.sin(JOINT_ANGLES)], 1)
    solids = [cylinder((0, 0, 0.5 * thickness), (0, 0, 1), thickness, radius)]
    solids += [
        cylinder((*(rod_radius * u), 0.5 * sleeve_height), (0, 0, 1), sleeve_height, sleeve_radius)
        for u in unit
    ]
    rods = [
        cylinder((*(rod_radius * u), 0.5 * sleeve_height), (0, 0, 1), 2 * sleeve_height, 0.5 * rod)
        for u in unit
    ]
    pins = [
        cylinder(
            (*(geometry.joint_radius * u), 0.5 * thickness), (0, 0, 1), 2 * thickness, 0.5 * pin
        )
        for u in unit
    ]
    solid = on_bed(union(solids) - union(rods + pins))
    holes = tuple(Hole(f"rod {i}", c.original_id(), rod, 0.5 * math.pi) for i, c in enumerate(rods))
    holes += tuple(
        Hole(f"joint {i}", c.original_id(), pin, 0.5 * math.pi) for i, c in enumerate(pins)
    )
    return Part(
        name="stewart-platform",
        solid=solid,
        quantity=1,
        description="Stewart platform: three joint holes at the joint radius and three "
        "rod sleeves normal to the plate",
        holes=holes,
        layout={
            "joint_radius_m": geometry.joint_radius,
            "rod_radius_m": rod_radius,
            "rod_hole_m": rod,
            "sleeve_length_m": sleeve_height,
            "thickness_m": thickness,
        },
    )


def guide_size(design: Design, geometry: StewartGeometry, top: float, bottom: float) -> float:
    """Guide hole diameter [m] for a rod through the main body plate ``bottom < z < top``."""
    tilt = geometry.max_tilt
    slope = math.tan(tilt)
    directions = np.linspace(0.0, 2.0 * math.pi, 72, endpoint=False)
    A = np.concatenate([[0.0], slope * np.cos(directions)])
    B = np.concatenate([[0.0], slope * np.sin(directions)])
    rods = dataclasses.replace(geometry, joint_radius=ROD_RADIUS_FRACTION * geometry.joint_radius)
    points = rods.joint_points(A, B, np.zeros_like(A))  # (poses, 3, 3)
    normal = np.stack([A, B, np.ones_like(A)], 1) / np.sqrt(1 + A**2 + B**2)[:, None]
    wander = 0.0
    for plane in (top, bottom):
        s = (plane - points[..., 2]) / normal[:, None, 2]
        crossing = points[..., :2] + s[..., None] * normal[:, None, :2]
        wander = max(wander, float(np.max(np.linalg.norm(crossing - crossing[0], axis=-1))))
    rod = design.bristle_diameter or 0.0
    return 2.0 * (wander + 0.5 * rod / math.cos(tilt)) + design.spec.cad.clearance


#: Servo shaft and horn standing out of the servo's face [m]; the crank sits beyond it.
SERVO_PROTRUSION = 0.004
#: Longest shaft-to-crank distance (horn plus spacer) accepted [m].
MAX_PROTRUSION = 0.020


def servo_footprints(
    geometry: StewartGeometry, servo: Component, protrusion: float = SERVO_PROTRUSION
) -> list[np.ndarray]:
    """Each servo's footprint on the main body's top face, a (4, 2) corner array [m].

    The servo lies on its side with its output shaft on the crank pivot and along the
    servo axis (tangent to the joint circle, ``servo_axes``): its body runs back from
    the shaft along ``-t``, its length radial with the shaft ``shaft_offset`` from
    the outer end.
    """
    length, width, height = servo.size
    offset = float(servo.get("shaft_offset") or 0.5 * width)
    corners = []
    for pivot, t in zip(geometry.crank_pivots()[:, :2], geometry.servo_axes()[:, :2], strict=True):
        radial = pivot / np.linalg.norm(pivot)
        r_low, r_high = -offset, length - offset
        t_low, t_high = -(height + protrusion), -protrusion
        corners.append(
            np.array(
                [
                    pivot + a * radial + b * t
                    for a, b in ((r_low, t_low), (r_high, t_low), (r_high, t_high), (r_low, t_high))
                ]
            )
        )
    return corners


def _prism(corners: np.ndarray, low: float, high: float) -> Manifold:
    import manifold3d

    x, y = corners[:, 0], corners[:, 1]
    if float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) < 0.0:
        corners = corners[::-1]  # counter-clockwise: a positive area
    section = manifold3d.CrossSection([corners.tolist()])
    return Manifold.extrude(section, high - low).translate((0.0, 0.0, low))


def main_body(design: Design, geometry: StewartGeometry, servo: Component | None = None) -> Part:
    """The main body: a plate with the three rod guides and, given a servo, three cradles.

    The plate's top face is the servo-axis plane.  A servo lies on its side with its
    shaft half a servo width up its side face, so it sits half in, half through the
    plate: each cradle is a floor and a wall around the servo's footprint (clearance
    inside) from half a servo width below the plane to as far above it, open at the
    top and at the shaft face so the horn and crank turn freely.
    """
    spec = design.spec
    body, cad = spec.robot.body, spec.cad
    thickness, wall = stewart_plate(cad.min_wall), stewart_wall(cad.min_wall)
    _rod_hole(design)
    top = 0.0
    guide = guide_size(design, geometry, top, top - thickness)
    rod_radius = ROD_RADIUS_FRACTION * geometry.joint_radius
    unit = np.stack([np.cos(JOINT_ANGLES), np.sin(JOINT_ANGLES)], 1)
    centres = rod_radius * unit
    spacing = float(np.linalg.norm(centres[0] - centres[1]))
    reach = float(np.max(np.abs(centres), 0).max()) + 0.5 * guide + wall
    if spacing < guide + wall or reach > 0.5 * min(body.length, body.width):
        raise GeometryError(
            "main-body",
            "robot.stewart.joint_radius",
            f"rod guides of {guide:.3g} m do not fit {rod_radius:.3g} m from "
            f"the centre of a {body.length:.3g} x {body.width:.3g} m body",
        )
    cutters = [
        cylinder((*c, top - 0.5 * thickness), (0, 0, 1), 2 * thickness, 0.5 * guide)
        for c in centres
    ]
    solids = [box((body.length, body.width, thickness), (0, 0, top - 0.5 * thickness))]
    layout: dict[str, object] = {
        "guide_diameter_m": guide,
        "rod_radius_m": rod_radius,
        "thickness_m": thickness,
    }
    pockets = []
    if servo is not None:
        import shapely

        # move the servos back along their axes until their cradles clear the rod guides
        # (the crank stays on the pivot; a horn spacer bridges the gap)
        protrusion = SERVO_PROTRUSION
        while True:
            prints = servo_footprints(geometry, servo, protrusion)
            near = min(
                shapely.Polygon(c).distance(shapely.Point(*x)) for c in prints for x in centres
            )
            if near >= 0.5 * guide + cad.clearance + 2 * wall:
                break
            protrusion += 0.0005
            if protrusion > MAX_PROTRUSION:
                raise GeometryError(
                    "main-body",
                    "robot.stewart.joint_radius",
                    f"the {servo.name} servos' cradles cannot clear the "
                    f"{guide:.3g} m rod guides at a joint radius of "
                    f"{geometry.joint_radius:.3g} m",
                )
        layout["horn_spacer_m"] = protrusion - SERVO_PROTRUSION
        half = 0.5 * servo.size[1]  # the shaft is half a servo width up its side face
        cradle_top, cradle_low = half, -half - wall
        outlines = []
        for corners in prints:
            polygon = shapely.Polygon(corners)
            inner = polygon.buffer(cad.clearance, join_style="mitre")
            outer = polygon.buffer(cad.clearance + wall, join_style="mitre")
            outlines.append(outer)
            solids.append(_prism(np.asarray(outer.exterior.coords)[:-1], cradle_low, cradle_top))
            pockets.append(
                _prism(np.asarray(inner.exterior.coords)[:-1], -half, cradle_top + 0.001)
            )
            # open the shaft face: cut the wall between the servo face and the crank
            face = corners[2:4]
            mid = 0.5 * (face[0] + face[1])
            normal = mid - 0.5 * (corners[0] + corners[1])
            normal = normal / np.linalg.norm(normal)
            reach = wall + 2.0 * cad.clearance
            slot = np.array([face[0], face[1], face[1] + reach * normal, face[0] + reach * normal])
            slot = np.asarray(
                shapely.Polygon(slot).buffer(cad.clearance, join_style="mitre").exterior.coords
            )[:-1]
            pockets.append(_prism(slot, -half, cradle_top + 0.001))
            for c in centres:
                if polygon.distance(shapely.Point(*c)) < 0.5 * guide + wall:
                    raise GeometryError(
                        "main-body",
                        "robot.stewart.joint_radius",
                        f"a {servo.name} servo's cradle meets a rod guide at "
                        f"a joint radius of {geometry.joint_radius:.3g} m",
                    )
        for i in range(3):
            for j in range(i + 1, 3):
                if outlines[i].intersects(shapely.Polygon(prints[j]).buffer(cad.clearance)):
                    raise GeometryError(
                        "main-body",
                        "robot.stewart.joint_radius",
                        f"the {servo.name} servos' cradles overlap at a joint "
                        f"radius of {geometry.joint_radius:.3g} m",
                    )
        layout["servo_footprints_m"] = [c.tolist() for c in prints]
        layout["servo"] = servo.name
    solid = union(solids) - union(cutters + pockets)
    low, high = np.asarray(solid.bounding_box()).reshape(2, 3)
    # where the bed frame's origin sits in the platform frame (the servo-axis plane z = 0)
    layout["frame_offset_m"] = [
        float(0.5 * (low[0] + high[0])),
        float(0.5 * (low[1] + high[1])),
        float(low[2]),
    ]
    solid = on_bed(solid)
    holes = tuple(
        Hole(f"rod guide {i}", c.original_id(), guide, 0.5 * math.pi) for i, c in enumerate(cutters)
    )
    return Part(
        name="main-body",
        solid=solid,
        quantity=1,
        description="main body plate with the three rod guides (clear over the "
        "platform workspace)" + (" and three servo cradles" if servo else ""),
        holes=holes,
        layout=layout,
    )


def holonomic_parts(design: Design, servo: Component | None = None) -> list[Part]:
    """All parts of the fully-actuated robot (servo cradles on the main body given a servo).

    The layout's entries of :data:`brushdesign.cad.registry.PARTS`, in order.
    """
    from brushdesign.cad.registry import PartContext, parts_for

    context = PartContext(design, Components(servo=servo))
    return [entry.make(context) for entry in parts_for("holonomic")]


def platform_part(context: PartContext) -> Part:
    """Registry builder: the Stewart platform, with the linkage's workspace numbers."""
    design = context.design
    geometry = _geometry(design)
    linkage = linkage_parts(geometry)
    plate = platform(design, geometry)
    reachable = design.inclination >= geometry.min_inclination() - 1e-12
    return dataclasses.replace(
        plate,
        layout={
            **plate.layout,
            "max_tilt_rad": linkage.max_tilt,
            "min_inclination_rad": geometry.min_inclination(),
            "design_inclination_rad": design.inclination,
            "design_inclination_reachable": bool(reachable),
            "max_link_angle_rad": linkage.max_link_angle,
        },
    )


def _linkage_bar(
    context: PartContext,
    name: str,
    centre_distance: Callable[[LinkageParts], float],
    description: str,
) -> Part:
    """The three bars ``name`` of the linkage, a ball-joint pin hole at each end
    ``centre_distance(linkage)`` apart."""
    design = context.design
    linkage = linkage_parts(_geometry(design))
    pin = JOINT_PIN_DIAMETER + design.spec.cad.clearance
    return bar(name, centre_distance(linkage), (pin, pin), design, 3, description)


def link_part(context: PartContext) -> Part:
    """Registry builder: the three Stewart links."""
    return _linkage_bar(
        context,
        "link",
        lambda linkage: linkage.link_centre_distance,
        "Stewart link: ball-joint pin holes at the link centre distance",
    )


def crank_part(context: PartContext) -> Part:
    """Registry builder: the three servo cranks."""
    return _linkage_bar(
        context,
        "crank",
        lambda linkage: linkage.crank_length,
        "servo crank: horn screw hole and crank pin hole at the crank length d",
    )


def main_body_part(context: PartContext) -> Part:
    """Registry builder: the main body, with cradles for the chosen servo."""
    return main_body(context.design, _geometry(context.design), context.components.servo)


def _on_pivots(context: PartContext, z: float) -> list[tuple[float, float, float]]:
    """One placement at height ``z`` over each servo pivot (on the joint circle)."""
    unit = np.stack([np.cos(JOINT_ANGLES), np.sin(JOINT_ANGLES)], 1)
    pivots = _geometry(context.design).joint_radius * unit
    return [(float(p[0]), float(p[1]), z) for p in pivots]


def platform_placements(context: PartContext, part: Part) -> list[tuple[float, float, float]]:
    """The platform's mid-plane at the joint plane."""
    thickness = stewart_plate(context.design.spec.cad.min_wall)
    return [(0.0, 0.0, context.levels["platform"] - 0.5 * thickness)]


def crank_placements(context: PartContext, part: Part) -> list[tuple[float, float, float]]:
    """Each crank on its servo's pivot, in the servo-axis plane."""
    return _on_pivots(context, context.levels["servo_axis"])


def link_placements(context: PartContext, part: Part) -> list[tuple[float, float, float]]:
    """Each link standing between its crank tip and its platform joint."""
    z = context.levels["servo_axis"] + 0.5 * _geometry(context.design).height
    return _on_pivots(context, z)


def main_body_placements(context: PartContext, part: Part) -> list[tuple[float, float, float]]:
    """The main body with its top face in the servo-axis plane."""
    frame = part.layout["frame_offset_m"]
    return [(float(frame[0]), float(frame[1]), context.levels["main_body_bottom"])]  # type: ignore[index]
