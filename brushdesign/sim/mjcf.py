"""A design as a MuJoCo model (MJCF): body, lumped brush links, eccentric masses, floor.

:func:`robot_model` turns a :class:`~brushdesign.spec.Design` into a
:class:`RobotModel` (every number the file holds, in SI); :func:`mjcf_xml` writes
it as a self-contained MJCF string.  Nothing here imports ``mujoco``: the text is
plain XML, loaded by :mod:`brushdesign.sim.run`.

The model
---------
* ``robot``: the body, a box of the spec's outer size on a free joint, +x forward.
  Its mass is the spec's robot mass less the brushes and the eccentric masses, so
  the whole robot weighs exactly ``robot.mass``.
* Brushes: each brush set is one or more rigid links on a hinge at the root
  (axis across the direction of travel), leaning backward at the design
  inclination, tips trailing.  A differential set is split into a front and a
  rear tuft, the single set into four tufts (two rows, two columns) so the body
  stands; the holonomic layout stands on its three rods.  A link of ``n``
  bristles has the torque stiffness of ``n`` cantilevers loaded at the tip,
  ``k = n 3 E I / l`` [N m/rad] (tip force ``F`` bends the tip by ``F l^3 / 3EI``,
  the chord turns by ``F l^2 / 3EI`` under the moment ``F l``), the rotational
  inertia ``M_b l^2 / 2`` about the root (``M_b`` the link's bristle mass, the
  inertia whose mode matches the first guided-pinned beam mode within 1 %) and a
  viscous damper with the material's damping ratio on that mode.  Only a small
  sphere at the tip touches the floor.
* Motors: each eccentric rotating mass is a body on a hinge about the motor's
  axle, driven by a velocity actuator at the motor speed.  The axle lies as the
  body's motor pocket holds the motor (:mod:`brushdesign.cad.bodies`,
  :data:`MOTOR_AXES`): along ``x`` for a cylinder motor and for a coin motor
  standing on edge in its slot, so its force turns in the vertical plane across
  the direction of travel (the vertical part is the force of the fast model, the
  horizontal part pushes sideways).  An axle across
  the travel (``y``) would add a horizontal force along the travel that drives
  the body's motion along the brush normal ``tan a`` times harder than the
  vertical part (3.7 times at 75 deg); at the body-on-brush mode that lifts the
  tips and the body hops towards the trailing tips, a robot no pocket builds.
* Floor: a plane with the spec's Coulomb friction (``floor.friction``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from brushdesign.errors import SpecError
from brushdesign.physics.brush import brush_set
from brushdesign.spec.model import Design

#: Gravity used in the file [m/s^2] (the physics package's value).
GRAVITY = 9.80665
#: Largest simulation step [s]: resolves the micrometre stick-slip of the tips.
MAX_TIMESTEP = 1e-5
#: Steps per period of the fastest mode kept in the model.
STEPS_PER_PERIOD = 20
#: A brush mode more than this many times above both the motor and the body mode
#: is lowered to it with joint armature (the brush acts as a rigid rod either way).
MODE_SEPARATION = 10.0
#: Contact time constant [s] (MuJoCo ``solref``): stiff against the micrograms of a tip.
CONTACT_TIME_CONSTANT = 1e-4
#: MuJoCo ``solimp``: (d0, dwidth, width [m], midpoint, power); MuJoCo's default, under
#: which the speed converges in the step (an impedance near 1 does not).
CONTACT_SOLIMP = (0.9, 0.95, 0.001, 0.5, 2.0)
#: Time constant of the motor speed loop [s] (velocity actuator gain over inertia).
MOTOR_TIME_CONSTANT = 1e-4
#: Rotor armature [kg m^2]: keeps the velocity-driven rotor well conditioned.
ROTOR_ARMATURE = 1e-6
#: Smallest tip sphere radius [m].
MIN_TIP_RADIUS = 3e-4
#: The motor's axle in the body frame, by ``motor.shape``, as the body's motor pocket
#: holds it: a cylinder lies along the body and a coin stands on edge, both axles ``x``.
MOTOR_AXES = {"cylinder": (1.0, 0.0, 0.0), "coin": (1.0, 0.0, 0.0)}


@dataclass(frozen=True)
class BrushLink:
    """One lumped brush link (a tuft or a rod).

    Attributes
    ----------
    name : str
    brush_set : int             index of the brush set it belongs to
    bristles : float            bristles lumped in this link
    root : tuple[float, float, float]  [m]  hinge position in the body frame
    length : float  [m]
    inclination : float  [rad]  from the floor, tip trailing (towards -x)
    stiffness : float  [N m/rad]
    damping : float  [N m s/rad]
    mass : float  [kg]
    inertia : float  [kg m^2]   about the hinge (without armature)
    armature : float  [kg m^2]  added rotational inertia (0 unless the mode is lowered)
    tip_radius : float  [m]
    """

    name: str
    brush_set: int
    bristles: float
    root: tuple[float, float, float]
    length: float
    inclination: float
    stiffness: float
    damping: float
    mass: float
    inertia: float
    armature: float
    tip_radius: float

    @property
    def mode(self) -> float:
        """The link's own mode with the root fixed and the tip free [rad/s]."""
        return math.sqrt(self.stiffness / (self.inertia + self.armature))


@dataclass(frozen=True)
class Rotor:
    """One eccentric rotating mass: ``mass`` at ``radius`` on a hinge at ``position``
    turning about the unit vector ``axis`` (the motor's axle, body frame)."""

    name: str
    position: tuple[float, float, float]
    mass: float
    radius: float
    speed: float
    gain: float
    axis: tuple[float, float, float] = MOTOR_AXES["cylinder"]

    @property
    def offset(self) -> tuple[float, float, float]:
        """Unit vector from the axle to the eccentric mass at angle 0 (across the axle)."""
        ax, ay, az = self.axis
        ref = (0.0, 0.0, 1.0) if abs(az) < 0.5 else (1.0, 0.0, 0.0)
        dot = ax * ref[0] + ay * ref[1] + az * ref[2]
        v = (ref[0] - dot * ax, ref[1] - dot * ay, ref[2] - dot * az)
        norm = math.sqrt(sum(c * c for c in v))
        return (v[0] / norm, v[1] / norm, v[2] / norm)


@dataclass(frozen=True)
class RobotModel:
    """Everything the MJCF file holds, in SI.

    Attributes
    ----------
    name : str
    total_mass : float  [kg]        the spec's robot mass
    body_mass : float  [kg]         the box alone
    body_size : tuple  [m]          length, width, height
    links : tuple[BrushLink, ...]
    rotors : tuple[Rotor, ...]
    friction : float  [-]
    timestep : float  [s]
    contact_time_constant : float  [s]
    body_mode : float  [rad/s]      body on its brushes, along the brush normal
    motor_speed : float  [rad/s]
    notes : tuple[str, ...]         reasons for the settings, written into the file
    """

    name: str
    total_mass: float
    body_mass: float
    body_size: tuple[float, float, float]
    links: tuple[BrushLink, ...]
    rotors: tuple[Rotor, ...]
    friction: float
    timestep: float
    contact_time_constant: float
    body_mode: float
    motor_speed: float
    notes: tuple[str, ...]

    @property
    def rest_height(self) -> float:
        """Height of the body centre with the brushes unloaded and the tips on the floor [m]."""
        link = self.links[0]
        return -link.root[2] + link.length * math.sin(link.inclination) + link.tip_radius

    def with_settings(
        self,
        friction: float | None = None,
        timestep: float | None = None,
        contact_time_constant: float | None = None,
        motor_speed: float | None = None,
    ) -> RobotModel:
        """A copy with other floor friction, step, contact time constant or motor speed."""
        out = self
        if friction is not None:
            out = replace(out, friction=float(friction))
        if timestep is not None:
            out = replace(out, timestep=float(timestep))
        if contact_time_constant is not None:
            out = replace(out, contact_time_constant=float(contact_time_constant))
        if motor_speed is not None:
            out = replace(
                out,
                motor_speed=float(motor_speed),
                rotors=tuple(replace(r, speed=float(motor_speed)) for r in out.rotors),
            )
        return out


def _tip_layout(design: Design) -> list[tuple[int, float, float]]:
    """``(brush set, x, y)`` of every tip in the body frame, and hence the link count."""
    robot = design.spec.robot
    length, width = robot.body.length, robot.body.width
    if robot.layout == "differential":
        half = (design.track_width or width) / 2.0
        return [(s, x, y) for s, y in ((0, half), (1, -half)) for x in (length / 4, -length / 4)]
    if robot.layout == "single":
        return [(0, x, y) for x in (length / 4, -length / 4) for y in (width / 4, -width / 4)]
    radius = 0.3 * min(length, width)
    return [
        (s, radius * math.cos(2 * math.pi * s / 3), radius * math.sin(2 * math.pi * s / 3))
        for s in range(3)
    ]


def robot_model(
    design: Design, friction: float | None = None, timestep: float | None = None
) -> RobotModel:
    """The MuJoCo model of a design.

    Parameters
    ----------
    design : Design
    friction : float, optional   floor friction; defaults to the spec's ``floor.friction``
    timestep : float, optional  [s]  defaults to the step chosen for the design

    Raises
    ------
    SpecError
        When the brushes and eccentric masses alone outweigh ``robot.mass``.
    """
    spec = design.spec
    robot, motor = spec.robot, spec.motor
    brush = brush_set(design)
    tips = _tip_layout(design)
    sets = robot.brush_sets
    per_set = len(tips) // sets
    length, alpha = design.brush_length, design.inclination
    height = robot.body.height
    bristles = design.bristle_count / per_set
    link_mass = brush.brush_mass / per_set
    link_k = 3.0 * (brush.bending_stiffness / per_set) / length
    link_inertia = link_mass * length**2 / 2.0
    tip_radius = max(brush.fiber_distance, MIN_TIP_RADIUS)

    rotor_radius = motor.diameter / 4.0
    rotor_mass = motor.unbalance / rotor_radius
    body_mass = robot.mass - sets * (brush.brush_mass + rotor_mass)
    if body_mass <= 0.05 * robot.mass:
        raise SpecError(
            f"the brushes ({brush.brush_mass * 1e3:.3g} g per set) and eccentric "
            f"masses ({rotor_mass * 1e3:.3g} g each, unbalance over a quarter of the "
            "motor diameter) leave almost nothing of the robot's mass",
            path="robot.mass",
        )
    # Body on its brushes, along the brush normal: springs 3EI/l^3 in parallel.
    normal_stiffness = sets * 3.0 * brush.bending_stiffness / length**3
    body_mode = math.sqrt(normal_stiffness / robot.mass)
    omega = design.motor_speed
    natural = math.sqrt(link_k / link_inertia)
    cap = MODE_SEPARATION * max(omega, body_mode)
    armature = 0.0
    notes = [
        f"brush mode {natural:.4g} rad/s, body mode {body_mode:.4g} rad/s, motor {omega:.4g} rad/s"
    ]
    axis = MOTOR_AXES[motor.shape]
    notes.append(
        f"motor axle along {'xyz'[axis.index(1.0)]} (a {motor.shape} motor as the body's "
        f"pocket holds it{', standing on edge' if motor.shape == 'coin' else ''}): "
        + (
            "the force turns in the floor plane and has no vertical part"
            if axis[2] != 0.0
            else "the force turns in the vertical plane across the travel"
        )
    )
    if sets > 1:
        notes.append(
            f"the {sets} motors start in phase and run at one speed, so their forces "
            "add (the strongest case for lift-off)"
        )
    if natural > cap:
        armature = link_k / cap**2 - link_inertia
        notes.append(
            f"brush mode lowered to {cap:.4g} rad/s with joint armature {armature:.3g} "
            f"kg m^2: it lies more than {MODE_SEPARATION:g}x above the motor and the "
            "body mode, so the brush acts as a rigid rod either way"
        )
    mode = math.sqrt(link_k / (link_inertia + armature))
    damping = 2.0 * brush.damping_ratio * math.sqrt(link_k * (link_inertia + armature))
    chosen = min(
        MAX_TIMESTEP,
        2 * math.pi / mode / STEPS_PER_PERIOD,
        2 * math.pi / omega / 200.0 if omega > 0 else MAX_TIMESTEP,
    )
    chosen = float(f"{chosen:.2g}")
    notes.append(
        f"timestep {chosen:.3g} s: at most {MAX_TIMESTEP:g} s (the tips stick and "
        f"slip over micrometres), {STEPS_PER_PERIOD} steps per brush-mode period, "
        "200 per motor revolution"
    )
    links = tuple(
        BrushLink(
            name=f"brush{s}_{i}",
            brush_set=s,
            bristles=bristles,
            root=(x + length * math.cos(alpha), y, -height / 2.0),
            length=length,
            inclination=alpha,
            stiffness=link_k,
            damping=damping,
            mass=link_mass,
            inertia=link_inertia,
            armature=armature,
            tip_radius=tip_radius,
        )
        for i, (s, x, y) in enumerate(tips)
    )
    rotor_positions: dict[int, list[tuple[float, float]]] = {}
    for s, x, y in tips:
        rotor_positions.setdefault(s, []).append((x, y))
    rotors = []
    for s in range(sets):
        xs, ys = zip(*rotor_positions[s], strict=True)
        inertia = ROTOR_ARMATURE + rotor_mass * rotor_radius**2
        rotors.append(
            Rotor(
                name=f"motor{s}",
                position=(sum(xs) / len(xs), sum(ys) / len(ys), 0.0),
                mass=rotor_mass,
                radius=rotor_radius,
                speed=omega,
                gain=inertia / MOTOR_TIME_CONSTANT,
                axis=axis,
            )
        )
    return RobotModel(
        name=spec.name,
        total_mass=robot.mass,
        body_mass=body_mass,
        body_size=(robot.body.length, robot.body.width, height),
        links=links,
        rotors=tuple(rotors),
        friction=spec.floor.friction if friction is None else float(friction),
        timestep=chosen if timestep is None else float(timestep),
        contact_time_constant=CONTACT_TIME_CONSTANT,
        body_mode=body_mode,
        motor_speed=omega,
        notes=tuple(notes),
    )


def _num(value: float) -> str:
    """A float written so that it reads back to the same double."""
    return repr(float(value))


def _vec(values) -> str:
    return " ".join(_num(v) for v in values)


@dataclass(frozen=True)
class Keyframe:
    """The settled state: ``qpos``, ``qvel`` and the motor command ``ctrl``."""

    qpos: tuple[float, ...]
    qvel: tuple[float, ...]
    ctrl: tuple[float, ...]


def _link_xml(link: BrushLink, friction: float, solref: str, solimp: str) -> str:
    # Body z axis along the link, towards the tip: a turn of -(pi/2 + a) about y.
    beta = -(math.pi / 2.0 + link.inclination)
    quat = (math.cos(beta / 2.0), 0.0, math.sin(beta / 2.0), 0.0)
    half = link.length / 2.0
    about_centre = max(link.inertia - link.mass * half**2, 1e-3 * link.inertia)
    axial = max(1e-3 * about_centre, 1e-18)
    return f"""
      <body name="{link.name}" pos="{_vec(link.root)}" quat="{_vec(quat)}">
        <!-- {link.bristles:g} bristles: k = n 3EI/l, inertia M_b l^2/2 about the root -->
        <joint name="{link.name}" type="hinge" axis="0 1 0" stiffness="{_num(link.stiffness)}"
               springref="0" damping="{_num(link.damping)}" armature="{_num(link.armature)}"/>
        <inertial pos="0 0 {_num(half)}" mass="{_num(link.mass)}"
                  diaginertia="{_vec((about_centre, about_centre, axial))}"/>
        <geom name="{link.name}_shape" type="capsule" fromto="0 0 0 0 0 {_num(link.length)}"
              size="{_num(link.tip_radius / 2)}" contype="0" conaffinity="0" group="1"
              rgba="0.9 0.9 0.8 1"/>
        <geom name="{link.name}_tip" type="sphere" pos="0 0 {_num(link.length)}"
              size="{_num(link.tip_radius)}" friction="{_num(friction)} 0 0" condim="3"
              solref="{solref}" solimp="{solimp}" rgba="0.2 0.4 0.9 1"/>
      </body>"""


def _rotor_xml(rotor: Rotor) -> str:
    tiny = max(rotor.mass * (rotor.radius / 10.0) ** 2, 1e-15)
    at = _vec(rotor.radius * c for c in rotor.offset)
    return f"""
      <body name="{rotor.name}" pos="{_vec(rotor.position)}">
        <!-- eccentric mass m r = {rotor.mass * rotor.radius:.4g} kg m turning about the axle -->
        <joint name="{rotor.name}" type="hinge" axis="{_vec(rotor.axis)}"
               armature="{_num(ROTOR_ARMATURE)}"/>
        <inertial pos="{at}" mass="{_num(rotor.mass)}"
                  diaginertia="{_vec((tiny, tiny, tiny))}"/>
        <geom type="sphere" pos="{at}" size="{_num(rotor.radius / 2)}"
              contype="0" conaffinity="0" group="1" rgba="0.8 0.2 0.2 1"/>
      </body>"""


def mjcf_xml(model: RobotModel, keyframe: Keyframe | None = None) -> str:
    """The self-contained MJCF text of a :class:`RobotModel`.

    Parameters
    ----------
    model : RobotModel
    keyframe : Keyframe, optional
        The settled state, written as the keyframe ``run``.
    """
    length, width, height = model.body_size
    inertia = tuple(
        model.body_mass / 12.0 * (a**2 + b**2)
        for a, b in ((width, height), (length, height), (length, width))
    )
    tc = model.contact_time_constant
    solref = f"{_num(tc)} 1"
    solimp = _vec(CONTACT_SOLIMP)
    links = "".join(_link_xml(link, model.friction, solref, solimp) for link in model.links)
    rotors = "".join(_rotor_xml(rotor) for rotor in model.rotors)
    actuators = "".join(
        f'\n    <velocity name="{r.name}" joint="{r.name}" kv="{_num(r.gain)}"/>'
        for r in model.rotors
    )
    notes = "".join(f"\n     - {note}" for note in model.notes)
    key = ""
    if keyframe is not None:
        key = f"""
  <!-- "run": the robot at rest on its brushes under its weight, the motors started at
       their speed with no net momentum.  Reset to it and call mj_step; the mean speed is
       the displacement of body "robot" after the start-up transient over the time. -->
  <keyframe>
    <key name="run" time="0" qpos="{_vec(keyframe.qpos)}"
         qvel="{_vec(keyframe.qvel)}"
         ctrl="{_vec(keyframe.ctrl)}"/>
  </keyframe>"""
    return f"""<mujoco model="{_xml_name(model.name)}">
  <!-- Written by brushdesign: a vibration-driven brushbot, SI units, +x forward.
       Settings and why:{notes}
     - implicitfast integrator: the brush and motor dampers are integrated implicitly.
     - contact solref time constant {tc:g} s, damping ratio 1: the tip's effective mass
       is micrograms, and MuJoCo's default (0.02 s) makes such a contact so soft that the
       stick-slip cycle (micrometres at hundreds of hertz) is lost or even reverses; the
       time constant spans at least 10 steps (fewer make the tips chatter numerically).
     - solimp {solimp} (MuJoCo's default impedance): an impedance close to 1 makes
       the contact nearly rigid, and the speed then falls as the step shrinks (by a third
       to a half from 10 to 2.5 us in tests); with this impedance it converges in the step.
     - elliptic friction cone, impratio 1, Newton solver: Coulomb stick and slip.
     - noslip iterations off: they inject drift into a robot that should stand still.
     brushdesign checks the step with a study over three steps. -->
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="{_num(model.timestep)}" gravity="0 0 {_num(-GRAVITY)}"
          integrator="implicitfast" cone="elliptic" impratio="1" solver="Newton"
          iterations="100" tolerance="1e-10" noslip_iterations="0"/>
  <size memory="20M"/>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.01" friction="{_num(model.friction)} 0 0"
          condim="3" solref="{solref}" solimp="{solimp}" rgba="0.6 0.6 0.6 1"/>
    <body name="robot" pos="0 0 {_num(model.rest_height)}">
      <freejoint name="robot"/>
      <!-- the body alone: {model.body_mass:.6g} kg; robot in all {model.total_mass:.6g} kg -->
      <inertial pos="0 0 0" mass="{_num(model.body_mass)}" diaginertia="{_vec(inertia)}"/>
      <geom name="body" type="box" size="{_vec((length / 2, width / 2, height / 2))}"
            friction="{_num(model.friction)} 0 0" condim="3" rgba="0.3 0.3 0.35 1"/>{links}{rotors}
    </body>
  </worldbody>
  <actuator>{actuators}
  </actuator>{key}
</mujoco>
"""


def _xml_name(name: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in name) or "brushbot"
