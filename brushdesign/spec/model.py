"""The spec as frozen dataclasses, in SI units.

A quantity is either a ``float`` (fixed) or a :class:`Range` (a design
variable the optimizer chooses).  A :class:`Spec` with no ranges left is a
design; :class:`Design` gives its values by name.

Each field a spec may give carries its description (kind, dimension, bounds, the
raw default, the doc line) in its ``metadata["schema"]``
(:func:`brushdesign.spec.field.entry`, :func:`brushdesign.spec.field.group`), which
:mod:`brushdesign.spec.schema` reads into ``SCHEMA``.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache
from typing import Literal, TypeVar, cast

from brushdesign.errors import SpecError
from brushdesign.physics import sections
from brushdesign.physics.sections import SectionShape
from brushdesign.spec.field import Field, entry, group, positive


@dataclass(frozen=True)
class Range:
    """A closed interval ``[min, max]`` for a design variable, in SI."""

    min: float
    max: float

    def __post_init__(self) -> None:
        if not self.min <= self.max:
            raise SpecError(f"min ({self.min:g}) is greater than max ({self.max:g})")

    @property
    def mid(self) -> float:
        """Midpoint of the interval."""
        return 0.5 * (self.min + self.max)

    def contains(self, value: float, rtol: float = 1e-9) -> bool:
        """Whether ``value`` lies in the interval (with a relative tolerance)."""
        slack = rtol * max(abs(self.min), abs(self.max), 1e-300)
        return self.min - slack <= value <= self.max + slack


Quantity = float | Range

#: Field names whose schema path differs from ``group.name``.
_SCHEMA_NAMES = {"cad.bed_length": "cad.bed.length", "cad.bed_width": "cad.bed.width"}


@cache
def _schema_table(prefix: str) -> dict:
    """The schema entries of the group at dotted ``prefix`` ("" for the top level)."""
    from brushdesign.spec.schema import MATERIAL_FIELDS, SCHEMA

    if prefix == "brush.material":
        return MATERIAL_FIELDS
    table = SCHEMA
    for part in prefix.split(".") if prefix else ():
        table = table[part].children
    return table


def _check_group(obj: object, prefix: str) -> None:
    """Check the numbers of a group built in Python as the loader checks them from YAML
    (``brushdesign.spec.loader.check_field``); raises :class:`SpecError` naming the path."""
    from brushdesign.spec.loader import check_field  # the loader imports this module

    for f in dataclasses.fields(obj):  # type: ignore[arg-type]
        path = f"{prefix}.{f.name}"
        path = _SCHEMA_NAMES.get(path, path)
        group, _, name = path.rpartition(".")
        spec_field = _schema_table(group).get(name)
        if spec_field is not None:
            check_field(spec_field, path, getattr(obj, f.name))


def _check_section(section: Section) -> None:
    """The loader's checks of ``brush.section``: a known shape, its sizes (and only
    those) given and in range, and the shape's own check at every end of a range."""
    from brushdesign.spec.loader import check_field  # the loader imports this module
    from brushdesign.spec.schema import SECTION_FIELDS

    path = "brush.section"
    if section.shape not in SECTION_FIELDS:
        try:
            sections.shape_class(section.shape)
        except SpecError as exc:
            raise SpecError(exc.message, path=f"{path}.shape") from None
    fields = SECTION_FIELDS[section.shape]
    values = {}
    for f in dataclasses.fields(section):
        if f.name == "shape":
            continue
        value = getattr(section, f.name)
        if f.name not in fields:
            if value is not None:
                known = ", ".join(fields)
                raise SpecError(
                    f"unknown field for shape {section.shape!r}; known: {known}",
                    path=f"{path}.{f.name}",
                )
            continue
        if value is None:
            raise SpecError(f"missing field {f'{path}.{f.name}'!r}", path=path)
        check_field(fields[f.name], f"{path}.{f.name}", value)
        values[f.name] = value
    ends = [
        (v.min, v.max) if isinstance(v, Range) else (v,)
        for v in values.values()
        if isinstance(v, (int, float, Range)) and not isinstance(v, bool)
    ]
    if len(ends) < len(values):
        return  # symbols or arrays: the optimizer's and the batch's, checked where made
    for corner in itertools.product(*ends):
        try:
            sections.section_shape(section.shape, **dict(zip(values, corner, strict=True))).check()
        except SpecError as exc:
            raise SpecError(exc.message, path=f"{path}.{exc.path}") from None


@dataclass(frozen=True)
class Material:
    """Brush material.

    Attributes
    ----------
    name : str
        Library name or ``"custom"``.
    youngs_modulus : float  [Pa]
    density : float  [kg/m^3]
    yield_strength : float  [Pa]
    damping_ratio : float  [-]
        Viscous damping ratio of the brush's first mode.
    """

    name: str
    youngs_modulus: float = entry(positive("pressure", "Young's modulus E", required=True))
    density: float = entry(positive("density", "density", required=True))
    yield_strength: float = entry(
        positive("pressure", "strength used for the root stress", required=True)
    )
    damping_ratio: float = entry(
        Field(
            "number",
            required=True,
            lower=0.0,
            upper=1.0,
            upper_open=True,
            doc="modal damping ratio zeta of the bristle",
        )
    )

    def __post_init__(self) -> None:
        _check_group(self, "brush.material")


@dataclass(frozen=True)
class Section:
    """Cross-section of one bristle (or rod).

    ``shape`` names one of :data:`brushdesign.physics.sections.SHAPES`, whose
    sizes are set here: ``circle`` uses ``diameter``; ``rectangle`` uses
    ``width`` and ``thickness`` and bends about its thin direction
    (``thickness``); ``tube`` uses the outer ``diameter`` and the wall
    ``thickness``.  :attr:`geometry` is the shape object (area, second moment,
    fibre distance, mass per length, hole footprint).
    """

    shape: str
    diameter: Quantity | None = None
    width: float | None = None
    thickness: float | None = None

    def __post_init__(self) -> None:
        _check_section(self)

    @property
    def geometry(self) -> SectionShape:
        """The section's shape object with these sizes (fixed sizes: no range left)."""
        return sections.of(self)


@dataclass(frozen=True)
class Stewart:
    """The 3-DOF Stewart platform of the fully-actuated robot.

    Attributes
    ----------
    crank_length : float  [m]   ``d`` of ``eq:servomotorinputs``
    link_length : float  [m]    crank tip to platform joint
    joint_radius : float  [m]   radius of the platform joints (and servo axes)
    servo_range : float  [rad]  crank travel either side of horizontal
    servo_rate : float  [rad/s] largest crank speed
    height : float  [m]         nominal platform height ``C`` above the servo axes
    """

    crank_length: float = entry(
        positive("length", "servo crank length d", default="8 mm"), default=0.008
    )
    link_length: float = entry(
        positive("length", "link length, crank tip to platform joint", default="20 mm"),
        default=0.020,
    )
    joint_radius: float = entry(
        positive("length", "radius of the platform joints", default="20 mm"), default=0.020
    )
    servo_range: float = entry(
        Field(
            "quantity",
            "angle",
            default="60 deg",
            lower=0.0,
            upper=math.pi / 2,
            upper_open=False,
            doc="crank travel either side of horizontal",
        ),
        default=math.radians(60.0),
    )
    servo_rate: float = entry(
        positive("angular_velocity", "largest servo speed", default="600 deg/s"),
        default=math.radians(60.0) / 0.1,
    )
    height: float = entry(
        positive("length", "nominal platform height above the servo axes", default="18 mm"),
        default=0.018,
    )

    def __post_init__(self) -> None:
        _check_group(self, "robot.stewart")


@dataclass(frozen=True)
class Body:
    """Outer size of the robot body [m]."""

    length: float = entry(positive("length", "body length (direction of travel)"))
    width: float = entry(positive("length", "body width"))
    height: float = entry(positive("length", "body height"))

    def __post_init__(self) -> None:
        _check_group(self, "robot.body")


@dataclass(frozen=True)
class Robot:
    """Robot body and layout.

    Attributes
    ----------
    layout : {"single", "differential", "holonomic"}
    mass : float  [kg]                 ``M``
    track_width : Quantity or None [m] ``W`` between the brush sets (differential)
    pivot_height : float or None [m]   ``h`` (regime II)
    motor_arm : float or None [m]      ``w`` (regime II)
    gravity_arm : float or None [m]    ``w_G`` (regime II)
    inertia_about_pivot : float or None [kg m^2]  ``I_P``; estimated from the body when absent
    body : Body
    body_radius : float [m]            radius used for collisions in swarms
    stewart : Stewart or None          holonomic layout only
    mass_source : {"spec", "built"}    ``mass`` as written in the spec, or (spec without
        ``robot.mass``) a provisional value that ``optimize`` replaces by the built mass
    mass_tolerance : float [-]         largest relative difference between ``mass`` and
        the built mass before the design fails ``mass_closure``
    """

    layout: Literal["single", "differential", "holonomic"] = entry(
        Field(
            "choice",
            required=True,
            choices=("single", "differential", "holonomic"),
            doc="brush sets and drive: one set (no steering), two sets driven "
            "apart by their motors, or three sets on a Stewart platform",
        )
    )
    mass: float = entry(positive("mass", "robot mass M; omitted: the built mass (optimize)"))
    body: Body = group(
        Body,
        "outer body size; when left out it is "
        "derived from the motor length and the track width (holonomic: "
        "60 x 60 x 30 mm), and optimize lists the values it took",
    )
    body_radius: float = entry(
        positive("length", "collision radius in swarms (default: half the body diagonal)")
    )
    track_width: Quantity | None = entry(
        positive("length", "W between the two brush sets", variable=True), default=None
    )
    pivot_height: float | None = entry(positive("length", "h, regime II"), default=None)
    motor_arm: float | None = entry(
        positive("length", "w, regime II lever arm of the vibration force"), default=None
    )
    gravity_arm: float | None = entry(
        positive("length", "w_G, regime II lever arm of the weight"), default=None
    )
    inertia_about_pivot: float | None = entry(positive("inertia", "I_P, regime II"), default=None)
    stewart: Stewart | None = group(
        Stewart,
        "Stewart platform that tilts the brush sets (holonomic layout only)",
        default=None,
    )
    mass_source: Literal["spec", "built"] = "spec"
    mass_tolerance: float = entry(
        Field(
            "number",
            default=0.10,
            lower=0.0,
            upper=1.0,
            doc="largest relative difference between robot.mass and the built mass",
        ),
        default=0.10,
    )

    def __post_init__(self) -> None:
        _check_group(self, "robot")

    @property
    def brush_sets(self) -> int:
        """Number of brush sets (one motor each)."""
        return {"single": 1, "differential": 2, "holonomic": 3}[self.layout]

    @property
    def has_regime2_geometry(self) -> bool:
        """Whether the spec gives the pivot geometry regime II needs."""
        return None not in (self.pivot_height, self.motor_arm, self.gravity_arm)

    @property
    def pivot_inertia(self) -> float:
        """``I_P`` [kg m^2]: given, or a uniform box rotating about the pivot."""
        if self.inertia_about_pivot is not None:
            return self.inertia_about_pivot
        b = self.body
        offset2 = (self.gravity_arm or 0.0) ** 2 + (self.pivot_height or 0.0) ** 2
        return self.mass * ((b.length**2 + b.height**2) / 12.0 + offset2)


@dataclass(frozen=True)
class Motor:
    """Eccentric rotating mass motor, one per brush set.

    Attributes
    ----------
    unbalance : float  [kg m]    ``m r``
    speed : Quantity  [rad/s]    ``omega``
    time_constant : float [s]    first-order spin-up lag
    shape : {"cylinder", "coin"}
    diameter, length : float [m] motor can size (length is the thickness of a coin motor)
    """

    unbalance: float = entry(positive("unbalance", "m r of the eccentric mass", required=True))
    speed: Quantity = entry(
        positive("angular_velocity", "motor speed omega", required=True, variable=True)
    )
    time_constant: float = entry(
        positive("time", "first-order spin-up lag", default="30 ms"), default=0.03
    )
    shape: Literal["cylinder", "coin"] = entry(
        Field(
            "choice",
            choices=("cylinder", "coin"),
            default="cylinder",
            doc="motor can: a pager cylinder or a coin (held on edge, axle along x)",
        ),
        default="cylinder",
    )
    diameter: float = entry(
        positive("length", "motor can diameter (default by shape)"), default=0.007
    )
    length: float = entry(
        positive("length", "motor can length (coin: thickness; default by shape)"),
        default=0.020,
    )

    def __post_init__(self) -> None:
        _check_group(self, "motor")


@dataclass(frozen=True)
class Brush:
    """One brush set: ``bristles`` equal bristles in parallel."""

    material: Material = entry(
        Field("material", required=True, doc="bristle material: a bundled name or its properties")
    )
    section: Section = entry(Field("section", required=True, doc="bristle cross-section"))
    bristles: int | Range = entry(
        Field(
            "integer",
            required=True,
            variable=True,
            lower=1.0,
            lower_open=False,
            upper=1e5,
            doc="bristles (or rods) per brush set, in parallel",
        )
    )
    length: Quantity = entry(
        positive("length", "free brush length l", required=True, variable=True)
    )
    inclination: Quantity = entry(
        Field(
            "quantity",
            "angle",
            required=True,
            variable=True,
            lower=0.0,
            upper=math.pi / 2,
            lower_open=True,
            upper_open=True,
            doc="angle from the ground, inside (0, 90 deg)",
        )
    )

    def __post_init__(self) -> None:
        _check_group(self, "brush")


@dataclass(frozen=True)
class Target:
    """What the design aims for."""

    velocity: float = entry(positive("velocity", "target body speed", required=True))
    resonance: bool = entry(
        Field("bool", default=False, doc="also run the motor at the brush natural frequency"),
        default=False,
    )
    resonance_tolerance: float | None = entry(
        Field(
            "number",
            lower=0.0,
            upper=1.0,
            doc="relative |omega/omega_n - 1|; default: the band where the damped "
            "amplification is at least 90 % of its peak",
        ),
        default=None,
    )

    def __post_init__(self) -> None:
        _check_group(self, "target")


@dataclass(frozen=True)
class Limits:
    """Validity and buildability limits."""

    liftoff_margin: float = entry(
        Field(
            "number",
            default=1.5,
            lower=1.0,
            lower_open=False,
            upper=1e3,
            doc="weight M g at least this times the motor force m r w^2 "
            "(regime I: the body stays on the ground)",
        ),
        default=1.5,
    )
    max_bend_angle: float = entry(
        Field(
            "quantity",
            "angle",
            default="8 deg",
            lower=0.0,
            upper=math.pi / 4,
            upper_open=False,
            doc="largest brush bend angle (static and dynamic) of the small-angle model",
        ),
        default=math.radians(8.0),
    )
    stress_safety_factor: float = entry(
        Field(
            "number",
            default=2.0,
            lower=1.0,
            lower_open=False,
            upper=1e3,
            doc="material strength over the root bending stress, at least",
        ),
        default=2.0,
    )
    max_length_to_body: float = entry(
        Field(
            "number",
            default=1.0,
            lower=0.0,
            upper=10.0,
            doc="brush length at most this times the body length",
        ),
        default=1.0,
    )
    quasi_static_ratio: float = entry(
        Field(
            "number",
            default=3.0,
            lower=1.0,
            lower_open=False,
            upper=1e3,
            doc="model quasi-static holds for motor speeds up to the first mode over this",
        ),
        default=3.0,
    )

    def __post_init__(self) -> None:
        _check_group(self, "limits")


@dataclass(frozen=True)
class Floor:
    """The floor the robot runs on."""

    friction: float = entry(
        Field(
            "number",
            default=0.6,
            lower=0.0,
            lower_open=False,
            upper=5.0,
            doc="Coulomb friction coefficient of the brush tips on the floor",
        ),
        default=0.6,
    )

    def __post_init__(self) -> None:
        _check_group(self, "floor")


@dataclass(frozen=True)
class Control:
    """Controller settings (defaults when the spec is silent)."""

    horizon: int = entry(
        Field(
            "integer",
            default=20,
            lower=1.0,
            lower_open=False,
            upper=500.0,
            doc="MPC prediction horizon, in controller steps",
        ),
        default=20,
    )
    step: float = entry(positive("time", "controller sample time", default="50 ms"), default=0.05)
    position_noise: float = entry(
        Field(
            "quantity",
            "length",
            default="0 mm",
            lower=0.0,
            lower_open=False,
            doc="standard deviation of the measured position",
        ),
        default=0.0,
    )
    tracking_tolerance: float = entry(
        Field(
            "number",
            default=0.05,
            lower=0.0,
            upper=10.0,
            doc="largest RMS tracking error accepted, as a fraction of the trajectory size",
        ),
        default=0.05,
    )
    seed: int = entry(
        Field(
            "integer",
            default=0,
            lower=0.0,
            lower_open=False,
            upper=2.0**31 - 1,
            doc="seed of the simulated robot's noise in tracking runs",
        ),
        default=0,
    )

    def __post_init__(self) -> None:
        _check_group(self, "control")


@dataclass(frozen=True)
class Cad:
    """Printing settings for the parts.

    ``infill`` (fraction), ``perimeters``, ``top_layers``, ``bottom_layers`` and
    ``layer_height`` [m] are the print profile the printed mass is computed at
    (and the slicer is run with); ``bed_length`` x ``bed_width`` [m] is the bed
    the parts are arranged on.
    """

    nozzle: float = entry(positive("length", "printer nozzle", default="0.4 mm"), default=0.0004)
    min_wall: float = entry(
        positive("length", "thinnest printable wall", default="0.8 mm"), default=0.0008
    )
    clearance: float = entry(
        Field(
            "quantity",
            "length",
            default="0.2 mm",
            lower=0.0,
            lower_open=False,
            doc="gap left between fitting parts",
        ),
        default=0.0002,
    )
    density: float = entry(
        positive("density", "print material density", default="1240 kg/m^3"), default=1240.0
    )
    infill: float = entry(
        Field(
            "number",
            default=0.2,
            lower=0.0,
            lower_open=False,
            upper=1.0,
            doc="infill fraction of the print profile",
        ),
        default=0.2,
    )
    perimeters: int = entry(
        Field(
            "integer",
            default=2,
            lower=1.0,
            lower_open=False,
            upper=20.0,
            doc="solid outer walls (perimeters) of every printed part",
        ),
        default=2,
    )
    top_layers: int = entry(
        Field(
            "integer",
            default=5,
            lower=0.0,
            lower_open=False,
            upper=50.0,
            doc="solid layers closing the top of every printed part",
        ),
        default=5,
    )
    bottom_layers: int = entry(
        Field(
            "integer",
            default=4,
            lower=0.0,
            lower_open=False,
            upper=50.0,
            doc="solid layers closing the bottom of every printed part",
        ),
        default=4,
    )
    layer_height: float = entry(
        positive("length", "print layer height", default="0.2 mm"), default=0.0002
    )
    material: str = entry(
        Field("string", default="PLA", doc="filament name (shown in the BOM)"), default="PLA"
    )
    # the spec writes these two as the group ``cad.bed`` (its entries: schema.CAD_BED)
    bed_length: float = 0.250
    bed_width: float = 0.210

    def __post_init__(self) -> None:
        _check_group(self, "cad")


@dataclass(frozen=True)
class Component:
    """A bought part (motor, battery, board or servo), in SI.

    Attributes
    ----------
    name : str              catalogue name, or ``"custom"`` for one given inline
    kind : {"motor", "battery", "board", "servo"}
    mass : float  [kg]
    size : tuple of float [m]  ``(length, width, height)``; coin/cylinder shapes give
        ``(length, diameter, diameter)`` with ``length`` the thickness of a coin
    shape : {"box", "coin", "cylinder"}
    price_usd : float or None
    source : str            where the numbers come from
    data : tuple of (key, value)  further published figures (rated speed, voltage, ...)
    """

    name: str
    kind: str
    mass: float
    size: tuple[float, float, float]
    shape: str = "box"
    price_usd: float | None = None
    source: str = ""
    data: tuple[tuple[str, object], ...] = ()

    def get(self, key: str, default: object = None) -> object:
        """A further figure by name (``rated_speed``, ``voltage``, ...)."""
        return dict(self.data).get(key, default)


@dataclass(frozen=True)
class Components:
    """The components a spec names or gives inline (None: chosen by default)."""

    motor: Component | None = entry(
        Field("component", doc="catalogue name or {mass, diameter, length, shape}"), default=None
    )
    battery: Component | None = entry(
        Field("component", doc="catalogue name or {mass, size | diameter, length}"), default=None
    )
    board: Component | None = entry(
        Field("component", doc="catalogue name or {mass, size}"), default=None
    )
    servo: Component | None = entry(
        Field("component", doc="catalogue name or {mass, size}"), default=None
    )


#: The paths of the quantities a spec may leave open, and their dimension.
VARIABLE_PATHS: dict[str, str] = {
    "brush.length": "length",
    "brush.inclination": "angle",
    "motor.speed": "angular_velocity",
    "brush.section.diameter": "length",
    "brush.bristles": "count",
    "robot.track_width": "length",
}


@dataclass(frozen=True)
class Tolerance:
    """The spread of one spec number over built robots (the ``tolerances`` group).

    Attributes
    ----------
    path : str     dotted spec path (``brush.length``)
    kind : {"std", "relative_std", "half_width"}
        normal with this standard deviation (SI), normal with this std relative to
        the value, or uniform on value +- this half width (SI)
    value : float
    """

    path: str
    kind: str
    value: float


@dataclass(frozen=True)
class Spec:
    """A validated spec, in SI.

    Attributes
    ----------
    name : str
    model : {"quasi-static", "resonant"}
        Which regime I speed model ``velocity_m_s`` reports (default quasi-static,
        the paper's validated model).
    robot, motor, brush, target, limits, control, cad
        The sections of the spec.
    source : str
        The file the spec came from ('' when built in code).
    text : str
        The YAML text as written.
    """

    def __repr__(self) -> str:
        from brushdesign.notebook import short_repr

        return short_repr(self)

    def _repr_html_(self) -> str:
        from brushdesign.notebook import html_table

        return html_table(self)

    def summary(self) -> str:
        """The main numbers in display units, one per line."""
        from brushdesign.notebook import summary_text

        return summary_text(self)

    name: str = entry(Field("string", required=True, doc="design name; used for output folders"))
    robot: Robot = group(Robot, "the robot body and its layout", required=True)
    motor: Motor = group(
        Motor, "the vibration motor (eccentric rotating mass), one per brush set", required=True
    )
    brush: Brush = group(Brush, "one brush set (all sets are alike)", required=True)
    target: Target = group(Target, "what the design should achieve", required=True)
    limits: Limits = group(
        Limits, "where the model holds and the brush survives", default_factory=Limits
    )
    control: Control = group(
        Control, "tracking controllers (brushdesign track)", default_factory=Control
    )
    cad: Cad = group(Cad, "printing of the parts (brushdesign cad)", default_factory=Cad)
    floor: Floor = group(Floor, "the floor the robot runs on", default_factory=Floor)
    components: Components = group(
        Components,
        "bought parts (brushdesign components lists the catalogue)",
        default_factory=Components,
    )
    model: Literal["quasi-static", "resonant"] = entry(
        Field(
            "choice",
            choices=("quasi-static", "resonant"),
            doc="regime I speed model reported as velocity_m_s (default quasi-static, or "
            "resonant when target.resonance is true)",
        ),
        default="quasi-static",
    )
    source: str = ""
    text: str = ""
    tolerances: tuple[Tolerance, ...] = entry(
        Field(
            "tolerances",
            doc="manufacturing spread of spec numbers: PATH: {std | relative_std | half_width}",
        ),
        default=(),
    )

    def __post_init__(self) -> None:
        check_spec(self)

    def get(self, path: str) -> object:
        """The value at a dotted path such as ``brush.length``."""
        obj: object = self
        for part in path.split("."):
            obj = getattr(obj, part)
        return obj

    def free_variables(self) -> dict[str, Range]:
        """The design variables still given as ranges, by path."""
        out: dict[str, Range] = {}
        for path in VARIABLE_PATHS:
            try:
                value = self.get(path)
            except AttributeError:
                continue
            if isinstance(value, Range):
                out[path] = value
        return out

    def with_values(self, values: Mapping[str, float | Range]) -> Spec:
        """A copy with the given dotted paths replaced (ranges or fixed values)."""
        spec: Spec = self
        for path, value in values.items():
            if path.rpartition(".")[2] == "bristles" and not isinstance(value, Range):
                value = int(round(float(value)))
            spec = replace_path(spec, path, value)
        return spec

    @property
    def is_fixed(self) -> bool:
        """Whether every design variable has a value."""
        return not self.free_variables()


_Tree = TypeVar("_Tree")


def replace_path(obj: _Tree, path: str, value: object) -> _Tree:
    """A copy of the dataclass tree ``obj`` with the field at dotted ``path`` set to ``value``.

    The one way a spec value is replaced by path (:meth:`Spec.with_values`, the
    optimizer's symbols, the calibration's, the tolerance arrays): the groups along the
    path are rebuilt with :func:`dataclasses.replace`, every other group is shared, and
    the value is set as given (a float, a :class:`Range`, a numpy array or a CasADi
    expression).

    Raises
    ------
    SpecError
        When a name on the path is not a field (naming the rest of the path from it) or
        a group on the path is not set (naming it).

    Examples
    --------
    >>> replace_path(Range(1.0, 2.0), "max", 3.0)
    Range(min=1.0, max=3.0)
    >>> replace_path(Range(1.0, 2.0), "mid", 3.0)
    Traceback (most recent call last):
    ...
    brushdesign.errors.SpecError: mid: is not a field that can be set
    """
    return cast(_Tree, _replace_path(obj, path.split("."), value))


def check_spec(spec: Spec) -> None:
    """The checks across groups, the same for a spec read from YAML or built in Python:
    a differential robot has a track width; the largest bend angle stays below the
    smallest brush inclination; a resonance target needs the resonant model.  Values
    that are not plain numbers (the optimizer's symbols, a batch's arrays) are not
    compared.

    Raises
    ------
    SpecError
        Naming the field.
    """
    if spec.robot.layout == "differential" and spec.robot.track_width is None:
        raise SpecError("is required for layout 'differential'", path="robot.track_width")
    inclination = spec.brush.inclination
    smallest = inclination.min if isinstance(inclination, Range) else inclination
    bend = spec.limits.max_bend_angle
    numbers = isinstance(bend, (int, float)) and isinstance(smallest, (int, float))
    if numbers and bend >= smallest:
        raise SpecError(
            f"max bend angle ({math.degrees(bend):g} deg) must be below "
            f"the smallest brush inclination ({math.degrees(smallest):g} deg): past it the "
            "bent brush would cross the vertical",
            path="limits.max_bend_angle",
        )
    if spec.target.resonance is True and spec.model == "quasi-static":
        raise SpecError(
            "target.resonance needs model: resonant (the quasi-static model ignores the brush "
            "dynamics, so the speed it predicts at resonance would be wrong)",
            path="model",
        )


def _replace_path(obj: object, parts: list[str], value: object) -> object:
    head = parts[0]
    if not dataclasses.is_dataclass(obj) or head not in {f.name for f in dataclasses.fields(obj)}:
        raise SpecError("is not a field that can be set", path=".".join(parts))
    if len(parts) == 1:
        return dataclasses.replace(obj, **{head: value})  # type: ignore[type-var]
    child = getattr(obj, head)
    if child is None:
        raise SpecError("is not set in this spec", path=head)
    return dataclasses.replace(obj, **{head: _replace_path(child, parts[1:], value)})  # type: ignore[type-var]


@dataclass(frozen=True)
class Design:
    """The values of a fully fixed spec, by name (SI).

    Attributes
    ----------
    spec : Spec
        The fixed spec.
    brush_length : float  [m]
    inclination : float  [rad]   from the ground, in (0, pi/2)
    motor_speed : float  [rad/s]
    bristle_count : int
    bristle_diameter : float or None  [m]  the section's ``diameter`` when its shape has
        one (circle; tube: the outer diameter)
    track_width : float or None  [m]
    """

    def __repr__(self) -> str:
        from brushdesign.notebook import short_repr

        return short_repr(self)

    def _repr_html_(self) -> str:
        from brushdesign.notebook import html_table

        return html_table(self)

    def summary(self) -> str:
        """The main numbers in display units, one per line."""
        from brushdesign.notebook import summary_text

        return summary_text(self)

    spec: Spec
    brush_length: float
    inclination: float
    motor_speed: float
    bristle_count: int
    bristle_diameter: float | None
    track_width: float | None

    @property
    def section(self) -> SectionShape:
        """The bristle section's shape object at this design's sizes."""
        extra = {} if self.bristle_diameter is None else {"diameter": self.bristle_diameter}
        return sections.of(self.spec.brush.section, **extra)

    @classmethod
    def from_spec(cls, spec: Spec) -> Design:
        """Build from a spec whose design variables are all fixed.

        Raises
        ------
        SpecError
            Naming the first variable still given as a range.
        """
        free = spec.free_variables()
        if free:
            from brushdesign.spec.loader import field_line  # the loader imports this module

            path = next(iter(free))
            raise SpecError(
                "is a range; give it a value (in the spec or with --set "
                f"{path}=VALUE) or run 'brushdesign optimize'",
                path=path,
                file=spec.source or None,
                line=field_line(spec.text, path) if spec.text else None,
            )
        return cls(
            spec=spec,
            brush_length=float(spec.brush.length),  # type: ignore[arg-type]
            inclination=float(spec.brush.inclination),  # type: ignore[arg-type]
            motor_speed=float(spec.motor.speed),  # type: ignore[arg-type]
            bristle_count=int(spec.brush.bristles),  # type: ignore[arg-type]
            bristle_diameter=(
                float(spec.brush.section.diameter)  # type: ignore[arg-type]
                if "diameter" in sections.size_names(sections.shape_class(spec.brush.section.shape))
                else None
            ),
            track_width=(
                float(spec.robot.track_width)  # type: ignore[arg-type]
                if spec.robot.track_width is not None
                else None
            ),
        )

    def values(self) -> dict[str, float]:
        """The design variables in the public JSON naming (``brush_length_m``, ...)."""
        out = {
            "brush_length_m": self.brush_length,
            "inclination_rad": self.inclination,
            "motor_speed_rad_s": self.motor_speed,
            "bristle_count": self.bristle_count,
        }
        if self.bristle_diameter is not None:
            out["bristle_diameter_m"] = self.bristle_diameter
        if self.track_width is not None:
            out["track_width_m"] = self.track_width
        return out
