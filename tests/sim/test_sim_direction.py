"""Which way the engine's robot travels at the body-on-brush mode, against a second integrator.

A design tuned to the body-on-brush mode (the motor at the first mode of the body
riding on its brushes, as ``target.resonance`` asks) travelled in the MuJoCo model
towards the trailing tips (-x) while the fast model's stick-slip step (Notomista et
al. 2019, arXiv 1902.10830, equation "motorrobotspeeds") says +x.  The cause was the
motor's axle: the file turned every eccentric mass about the body's ``y`` axis,
across the travel, while the body's motor pocket lays a cylinder motor along ``x``
(and stands a coin motor on edge, its axle along ``x`` too).  An axle along ``y``
adds a horizontal force along the travel, which drives the body along the brush
normal ``tan a`` times harder than the vertical part (3.7 times at 75 deg).

Independent reference: a planar brute-force integration written here (no MuJoCo):
one rigid body (x, z, pitch) on rigid rods, each on a root hinge with a torsion
spring and damper, the tips on a penalty floor (spring-damper normal force) with a
regularized Coulomb friction ``-mu N v / sqrt(v^2 + eps^2)``, the eccentric masses
replaced by the force they exert in the plane of travel, ``m r w^2 (cos w t, -sin w
t)`` for an axle along ``y`` or its vertical part alone for an axle along ``x``,
integrated by a linearly implicit Euler step (the contact and spring derivatives
taken implicitly).  It shares the design's physical numbers with the MuJoCo model,
nothing else.

Why an axle along ``y`` sends the robot backward: the rods are rigid along their
axis, so with the tips pinned the body can only move along the brush normal
``(-sin a, cos a)``, up and back or down and forward.  At the mode that motion is
amplified until the tips unload; a tip leaves the floor while the body swings up
and back, and lands behind where it took off.  With the vertical force alone the
tips keep the floor and creep forward, the stick-slip step's direction.
"""

from __future__ import annotations

import math
from dataclasses import replace

import mujoco
import numba
import numpy as np
import pytest

from brushdesign.cad.bodies import motor_pocket_size
from brushdesign.sim.mjcf import RobotModel, mjcf_xml, robot_model
from brushdesign.sim.run import run_model, settle
from brushdesign.spec.loader import parse_spec
from brushdesign.spec.model import Design

#: Near the bundled toothbrush robot's optimum: nylon bristles at 75 deg, the motor at
#: the body-on-brush mode (about 219 rad/s), a pager motor's unbalance.
RESONANT = """
name: resonant-direction
model: resonant
robot:
  layout: differential
  mass: 40 g
  track_width: 40 mm
  body: {length: 45 mm, width: 50 mm, height: 18 mm}
  body_radius: 32 mm
motor: {unbalance: 1e-6 kg*m, speed: 221 rad/s, diameter: 7 mm, length: 20 mm}
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.3 mm}
  bristles: 100
  length: 6.77 mm
  inclination: 75 deg
target: {velocity: 1 cm/s}
floor: {friction: 0.6}
"""

DURATION = 0.6
SETTLE = 0.2
#: Planar step [s] (the speed changes by under 0.1 % when it is halved) and settling time.
PLANAR_STEP = 1e-6
PLANAR_SETTLE = 0.2
#: Planar tip contact per MuJoCo tip: stiffness [N/m] and damping [N s/m] that give a
#: quarter of the body (the load one tip carries) a contact time of about 0.1 ms.
TIP_STIFFNESS = 1.1e6
TIP_DAMPING = 210.0
#: Velocity scale of the regularized Coulomb friction [m/s].
SLIP_VELOCITY = 1e-6


@numba.njit(cache=False)
def _planar(params, roots, t_end, dt, t_settle, t_skip, fx_on, fz_on):  # pragma: no cover
    """Planar body on rods: ``(mean x speed, fraction of the time no tip touches, mean
    x travel of a tip while it touches, and while it is off the floor)`` [m/s, -, m/s, m/s]."""
    mb, ib, m_rod, jc_rod, arm, length, k, c, r_tip, kc, cc, mu, eps, force, w, g, a0 = params
    n = roots.shape[0]
    nd = 3 + n
    q = np.zeros(nd)
    v = np.zeros(nd)
    q[1] = -roots[0, 1] + length * math.sin(a0) + r_tip
    for i in range(n):
        q[3 + i] = a0
    mass = np.zeros((nd, nd))
    gen = np.zeros(nd)
    dmp = np.zeros((nd, nd))
    stf = np.zeros((nd, nd))
    jt = np.zeros((2, nd))
    jc = np.zeros((2, nd))
    body_damping = 4.0 * (mb + n * m_rod) * math.sqrt(n * k / length**2 / mb)
    n_settle = int(t_settle / dt)
    n_skip = int((t_settle + t_skip) / dt)
    n_end = int(t_end / dt)
    x0 = 0.0
    airborne = 0
    tip_x = np.zeros(n)
    on_floor = 0.0
    off_floor = 0.0
    for step in range(n_end):
        settling = step < n_settle
        if step == n_settle:
            v[:] = 0.0
        if step == n_skip:
            x0 = q[0]
        mass[:, :] = 0.0
        gen[:] = 0.0
        dmp[:, :] = 0.0
        stf[:, :] = 0.0
        mass[0, 0] = mb
        mass[1, 1] = mb
        mass[2, 2] = ib
        gen[1] = -mb * g
        if settling:
            for j in range(2):
                gen[j] -= body_damping * v[j]
                dmp[j, j] -= body_damping
        else:
            t = (step - n_settle) * dt
            gen[0] += fx_on * force * math.cos(w * t)
            gen[1] -= fz_on * force * math.sin(w * t)
        cth, sth = math.cos(q[2]), math.sin(q[2])
        touching = 0
        for i in range(n):
            b = 3 + i
            wx = cth * roots[i, 0] - sth * roots[i, 1]
            wz = sth * roots[i, 0] + cth * roots[i, 1]
            gam = q[b] + q[2]
            sg, cg = math.sin(gam), math.cos(gam)
            rate = v[2] + v[b]
            # the rod's centre: root + (l/2)(-cos g, -sin g); its Jacobian and bias
            jc[:, :] = 0.0
            jc[0, 0] = 1.0
            jc[1, 1] = 1.0
            jc[0, 2] = -wz + 0.5 * length * sg
            jc[1, 2] = wx - 0.5 * length * cg
            jc[0, b] = 0.5 * length * sg
            jc[1, b] = -0.5 * length * cg
            bx = -wx * v[2] ** 2 + 0.5 * length * cg * rate**2
            bz = -wz * v[2] ** 2 + 0.5 * length * sg * rate**2
            for r in range(nd):
                gen[r] -= m_rod * (jc[0, r] * bx + jc[1, r] * bz) + m_rod * g * jc[1, r]
                for s in range(nd):
                    mass[r, s] += m_rod * (jc[0, r] * jc[0, s] + jc[1, r] * jc[1, s])
            mass[2, 2] += jc_rod
            mass[2, b] += jc_rod
            mass[b, 2] += jc_rod
            mass[b, b] += jc_rod + arm
            gen[b] -= k * (q[b] - a0) + c * v[b]
            stf[b, b] -= k
            dmp[b, b] -= c
            # the tip: root + l(-cos g, -sin g)
            tx = q[0] + wx - length * cg
            tz = q[1] + wz - length * sg
            moved = tx - tip_x[i] if step > n_skip else 0.0
            tip_x[i] = tx
            jt[:, :] = 0.0
            jt[0, 0] = 1.0
            jt[1, 1] = 1.0
            jt[0, 2] = -wz + length * sg
            jt[1, 2] = wx - length * cg
            jt[0, b] = length * sg
            jt[1, b] = -length * cg
            vx = jt[0, 0] * v[0] + jt[0, 2] * v[2] + jt[0, b] * v[b]
            vz = jt[1, 1] * v[1] + jt[1, 2] * v[2] + jt[1, b] * v[b]
            normal = kc * (r_tip - tz) - cc * vz
            if r_tip - tz > 0.0 and normal > 0.0:
                touching += 1
                on_floor += moved
                friction = 0.01 if settling else mu
                root = math.sqrt(vx * vx + eps * eps)
                tangent = -friction * normal * vx / root
                dt_dvx = -friction * normal * eps * eps / root**3
                dt_dn = -friction * vx / root
                for r in range(nd):
                    gen[r] += jt[0, r] * tangent + jt[1, r] * normal
                    for s in range(nd):
                        dmp[r, s] += jt[0, r] * (dt_dvx * jt[0, s] - dt_dn * cc * jt[1, s])
                        dmp[r, s] -= jt[1, r] * cc * jt[1, s]
                        stf[r, s] -= (jt[0, r] * dt_dn + jt[1, r]) * kc * jt[1, s]
            else:
                off_floor += moved
        if step >= n_skip and touching == 0:
            airborne += 1
        lhs = mass - dt * dmp - dt * dt * stf
        v += np.linalg.solve(lhs, dt * (gen + dt * (stf @ v)))
        q += dt * v
    span = t_end - t_settle - t_skip
    return (
        (q[0] - x0) / span,
        airborne / max(n_end - n_skip, 1),
        on_floor / n / span,
        off_floor / n / span,
    )


def planar_run(model: RobotModel, vertical_only: bool = False) -> tuple[float, ...]:
    """The planar reference for a differential model: speed [m/s], airborne fraction,
    and a tip's mean travel [m/s] while it touches the floor and while it is off it.

    The two links at each root ``x`` (one per side) act as one planar rod; the
    eccentric masses ride in the body and act through their force.
    """
    links = model.links
    xs = sorted({link.root[0] for link in links})
    per = len(links) // len(xs)
    link = links[0]
    length, _, height = model.body_size
    params = np.array(
        [
            model.body_mass + sum(r.mass for r in model.rotors),
            model.body_mass / 12.0 * (length**2 + height**2),
            per * link.mass,
            per * max(link.inertia - link.mass * (link.length / 2) ** 2, 1e-3 * link.inertia),
            per * link.armature,
            link.length,
            per * link.stiffness,
            per * link.damping,
            link.tip_radius,
            per * TIP_STIFFNESS,
            per * TIP_DAMPING,
            model.friction,
            SLIP_VELOCITY,
            sum(r.mass * r.radius * r.speed**2 for r in model.rotors),
            model.rotors[0].speed,
            9.80665,
            link.inclination,
        ]
    )
    roots = np.array([[x, link.root[2]] for x in xs])
    out = _planar(
        params,
        roots,
        PLANAR_SETTLE + DURATION,
        PLANAR_STEP,
        PLANAR_SETTLE,
        SETTLE,
        0.0 if vertical_only else 1.0,
        1.0,
    )
    return tuple(float(x) for x in out)


@pytest.fixture(scope="module")
def resonant() -> RobotModel:
    model = robot_model(Design.from_spec(parse_spec(RESONANT, source="<test>")))
    assert abs(model.motor_speed / model.body_mode - 1.0) < 0.02  # at the mode
    return model


def _axle(model: RobotModel, axis: tuple[float, float, float]) -> RobotModel:
    return replace(model, rotors=tuple(replace(r, axis=axis) for r in model.rotors))


@pytest.fixture(scope="module")
def engine_run(resonant):
    return run_model(resonant, settle(resonant), DURATION, SETTLE)


def test_the_axle_lies_as_the_motor_pocket_holds_the_motor(resonant):
    """Reference: the body's motor pocket (brushdesign.cad.bodies) against the motor's
    catalogue size: the axle lies along the pocket's direction whose extent is the
    motor's length (a coin's thickness) plus clearance, the diameter across it; the
    cylinder's trough and the coin's on-edge slot both put that along x.  The file's
    rotor joints follow."""
    design = Design.from_spec(parse_spec(RESONANT, source="<test>"))
    coin = Design.from_spec(
        parse_spec(
            RESONANT.replace("diameter: 7 mm, length: 20 mm", "shape: coin, diameter: 10 mm"),
            source="<test>",
        )
    )
    axes = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0))
    for d in (design, coin):
        clearance = d.spec.cad.clearance
        along_x, across, _ = motor_pocket_size(d)
        extents = (along_x, across)
        axis = axes[min(range(2), key=lambda i: abs(extents[i] - d.spec.motor.length))]
        assert extents[axes.index(axis)] == pytest.approx(d.spec.motor.length + 2 * clearance)
        assert across == pytest.approx(d.spec.motor.diameter + 2 * clearance)
        assert axis == (1.0, 0.0, 0.0)
        model = robot_model(d)
        m = mujoco.MjModel.from_xml_string(mjcf_xml(model))
        for rotor in model.rotors:
            joint = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, rotor.name)
            assert tuple(m.jnt_axis[joint]) == pytest.approx(axis)
            body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, rotor.name)
            assert float(np.dot(m.body_ipos[body], axis)) == pytest.approx(0.0, abs=1e-12)
            assert float(np.linalg.norm(m.body_ipos[body])) == pytest.approx(rotor.radius)


@pytest.mark.slow
def test_axle_across_the_travel_hops_backward_in_both_integrators(resonant):
    """Reference: the planar brute-force integration with the whole force turning in
    the plane of travel (module doc).  With the axle along y both travel -x, their
    speeds within 30 % of each other (a few mm/s), and in both the tips leave the
    floor part of the time.  In the planar run the tips creep forward while they
    touch and lose more than that while off the floor, where the backward travel is
    made."""
    across = _axle(resonant, (0.0, 1.0, 0.0))
    engine = run_model(across, settle(across), DURATION, SETTLE)
    speed, airborne, on_floor, off_floor = planar_run(resonant)
    assert engine.velocity_m_s < -1e-3
    assert speed < -1e-3
    assert 1 / 1.3 < engine.velocity_m_s / speed < 1.3
    assert engine.airborne_fraction > 0.02
    assert airborne > 0.02
    assert on_floor > 0.0
    assert off_floor < speed < 0.0


@pytest.mark.slow
def test_axle_along_the_travel_keeps_the_tips_down_and_creeps_forward(engine_run, resonant):
    """Reference: the planar brute-force integration with the vertical force alone
    (the part of a force turning about x that lies in the plane of travel).  With the
    motor along x, as the body holds it, neither lifts off and both travel +x, in the
    direction of the stick-slip step (before the axle followed the pocket the engine
    ran -4 mm/s here, 10 % of the time in the air)."""
    speed, airborne, _, _ = planar_run(resonant, vertical_only=True)
    assert engine_run.airborne_fraction < 0.01
    assert airborne < 0.01
    assert engine_run.velocity_m_s > 0.0
    assert speed > 0.0
    assert resonant.rotors[0].axis == (1.0, 0.0, 0.0)


@pytest.mark.slow
def test_mirrored_brushes_travel_the_other_way(resonant, engine_run):
    """Reference: mirror symmetry.  The robot mirrored in x (tips leading; an axle
    along x is its own mirror image) travels at minus the speed, within 5 %.  A hinge
    or tip placed off its mirror image, or a sign slip in the lean, breaks it."""
    links = tuple(
        replace(
            link,
            inclination=math.pi - link.inclination,
            root=(-link.root[0], link.root[1], link.root[2]),
        )
        for link in resonant.links
    )
    mirrored = replace(resonant, links=links)
    run = run_model(mirrored, settle(mirrored), DURATION, SETTLE)
    assert run.velocity_m_s < 0.0
    assert run.velocity_m_s == pytest.approx(-engine_run.velocity_m_s, rel=0.05)
