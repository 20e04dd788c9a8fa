"""Settle, run and measure a design's MuJoCo model.

The procedure (every step deterministic, one thread):

1. **Settle** (:func:`settle`): the model with the floor friction almost off and
   the free joint heavily damped, motors stopped, until the body rests on its
   bent brushes; then every velocity is set to zero.  Friction locked in while
   the brushes sag, and the nearly undamped rocking of the body on its brushes,
   would otherwise dominate a micrometre-scale stick-slip result.
2. **Start** the motors at their speed with no net momentum (the free joint's
   linear velocity takes out the eccentric masses' momentum).  That state and the
   motor command are the keyframe ``run`` of the file.
3. **Run** (:func:`run_model`): reset to ``run``, step ``duration / timestep``
   times, discard the first ``settle_s`` (the start-up transient) and measure the
   displacement of body ``robot`` over the rest, the yaw, and how often each tip
   touches the floor, sticks (tangential force inside 95 % of the friction cone)
   or is off the floor.  Or (:func:`run_periods`, what ``optimize`` runs) whole
   motor revolutions, measured from one phase of the motor to the same phase, until
   the 95 % confidence half-width of the mean speed is within 5 % of it; that
   half-width widens the band of the study.
4. **Study** (:func:`simulate`): the same keyframe at the file's step and at finer
   steps (speed is not converged in the step for stick-slip contact), an
   extrapolated speed, the spread, and the speed at half and twice the contact
   time constant.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import mujoco
import numpy as np

from brushdesign.errors import SolverError, SpecError
from brushdesign.sim.compare import compare
from brushdesign.sim.mjcf import Keyframe, RobotModel, mjcf_xml, robot_model
from brushdesign.spec.model import Design

#: Friction used while settling [-] ("almost off").
SETTLE_FRICTION = 0.01
#: Tangential force over ``mu`` times normal force below which a tip counts as sticking.
STICK_RATIO = 0.95
#: Samples of the state per motor revolution while measuring.
SAMPLES_PER_REVOLUTION = 32
#: Default divisors of the file's step for the timestep study.
STUDY_DIVISORS = (1, 2, 4)
_UNSTABLE = (
    "mjWARN_BADQACC",
    "mjWARN_BADQPOS",
    "mjWARN_BADQVEL",
    "mjWARN_CNSTRFULL",
    "mjWARN_CONTACTFULL",
    "mjWARN_BADCTRL",
    "mjWARN_INERTIA",
)


def engine_version() -> str:
    """The MuJoCo version in use."""
    return str(mujoco.__version__)


def _load(xml: str) -> mujoco.MjModel:
    try:
        return mujoco.MjModel.from_xml_string(xml)
    except ValueError as exc:  # MuJoCo's compiler error: a bug in the writer
        raise SolverError(f"MuJoCo refused the model: {exc}") from exc


def _ids(m: mujoco.MjModel, model: RobotModel) -> dict:
    return {
        "robot": mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "robot"),
        "tips": [
            mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"{link.name}_tip")
            for link in model.links
        ],
        "links": [
            mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, link.name) for link in model.links
        ],
        "rotors": [
            m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, r.name)]
            for r in model.rotors
        ],
        "rotor_qpos": [
            m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, r.name)]
            for r in model.rotors
        ],
    }


def _check(m: mujoco.MjModel, d: mujoco.MjData, what: str) -> None:
    """Refuse a run in which MuJoCo warned or a number is not finite."""
    for name in _UNSTABLE:
        count = d.warning[int(getattr(mujoco.mjtWarning, name))].number
        if count:
            raise SolverError(
                f"MuJoCo warned {name} ({count} times) during {what}; the "
                "simulation is not trustworthy"
            )
    if not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel))):
        raise SolverError(f"the state became non-finite during {what}")


def settle_time(model: RobotModel) -> float:
    """How long the damped settling runs [s]: 30 body-mode time units, 0.1 s to 1 s."""
    return min(1.0, max(0.1, 30.0 / model.body_mode))


def settle(model: RobotModel) -> Keyframe:
    """The settled state of a model with its motors started (the keyframe ``run``).

    Raises
    ------
    SolverError
        When MuJoCo warns or the state is not finite while settling.
    """
    m = _load(mjcf_xml(model))
    d = mujoco.MjData(m)
    ids = _ids(m, model)
    length, width, _ = model.body_size
    rate = model.body_mode
    m.geom_friction[:, 0] = SETTLE_FRICTION
    m.dof_damping[0:3] = 4.0 * model.total_mass * rate
    m.dof_damping[3:6] = 4.0 * model.total_mass * (length**2 + width**2) / 12.0 * rate
    d.ctrl[:] = 0.0
    mujoco.mj_step(m, d, nstep=int(round(settle_time(model) / m.opt.timestep)))
    _check(m, d, "settling")
    d.qvel[:] = 0.0
    for dof, rotor in zip(ids["rotors"], model.rotors, strict=True):
        d.qvel[dof] = rotor.speed
    for adr in ids["rotor_qpos"]:
        d.qpos[adr] = 0.0
    mujoco.mj_forward(m, d)
    mujoco.mj_subtreeVel(m, d)
    d.qvel[0:3] -= d.subtree_linvel[ids["robot"]]
    return Keyframe(
        qpos=tuple(float(x) for x in d.qpos),
        qvel=tuple(float(x) for x in d.qvel),
        ctrl=tuple(float(r.speed) for r in model.rotors),
    )


@dataclass(frozen=True)
class TipContact:
    """How one tip met the floor over the measured time (fractions of the time)."""

    name: str
    contact_fraction: float
    stick_fraction: float
    airborne_fraction: float


@dataclass(frozen=True)
class RunMeasure:
    """What one run measured (SI; speeds in the world frame, the robot starts facing +x).

    Attributes
    ----------
    timestep_s, contact_time_constant_s : float  [s]  the settings of this run
    velocity_m_s : float  [m/s]        mean forward (+x) speed
    lateral_velocity_m_s : float  [m/s]  mean +y speed
    yaw_rate_rad_s : float  [rad/s]
    contact_fraction : float           time each tip touches the floor (mean over tips)
    stick_fraction : float             time each tip touches and sticks (mean over tips)
    airborne_fraction : float          time no tip touches the floor
    bounce_m : float  [m]              peak-to-peak height of the body
    loaded_inclination_rad : float     mean tip angle from the floor at the start
    tips : tuple[TipContact, ...]
    standard_error_m_s : float  [m/s]  of the mean speed over whole revolutions
                                       (:func:`run_periods`; 0 for :func:`run_model`)
    margin_m_s : float  [m/s]          95 % confidence half-width of that mean
                                       (Student t, :func:`_margin`; 0 for :func:`run_model`)
    periods : int                      whole revolutions measured (:func:`run_periods`)
    duration_s, settle_s : float  [s]  time simulated and discarded (:func:`run_periods`)
    converged : bool                   the stopping rule was met, not the time cap
                                       (:func:`run_periods`; False for :func:`run_model`)
    """

    timestep_s: float
    contact_time_constant_s: float
    velocity_m_s: float
    lateral_velocity_m_s: float
    yaw_rate_rad_s: float
    contact_fraction: float
    stick_fraction: float
    airborne_fraction: float
    bounce_m: float
    loaded_inclination_rad: float
    tips: tuple[TipContact, ...]
    standard_error_m_s: float = 0.0
    periods: int = 0
    duration_s: float = 0.0
    settle_s: float = 0.0
    margin_m_s: float = 0.0
    converged: bool = False


def _yaw(quat: np.ndarray) -> float:
    w, x, y, z = quat
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _loaded_inclination(d: mujoco.MjData, ids: dict) -> float:
    angles = []
    for body in ids["links"]:
        axis = d.xmat[body].reshape(3, 3)[:, 2]  # the link's z axis, root to tip
        angles.append(math.atan2(-axis[2], math.hypot(axis[0], axis[1])))
    return float(np.mean(angles))


class _Tally:
    """What a run samples of the state: tip contact and stick, height, yaw."""

    def __init__(self, m: mujoco.MjModel, d: mujoco.MjData, ids: dict) -> None:
        self.m, self.d, self.robot = m, d, ids["robot"]
        self.tip_index = {geom: i for i, geom in enumerate(ids["tips"])}
        self.touching = np.zeros(len(ids["tips"]))
        self.sticking = np.zeros(len(ids["tips"]))
        self.airborne = 0
        self.heights: list[float] = []
        self.force = np.zeros(6)
        self.samples = 0
        self.yaw_prev = _yaw(d.xquat[self.robot])
        self.yaw_turn = 0.0

    def sample(self) -> None:
        m, d, robot, force = self.m, self.d, self.robot, self.force
        self.samples += 1
        self.heights.append(float(d.xpos[robot][2]))
        yaw = _yaw(d.xquat[robot])
        self.yaw_turn += math.remainder(yaw - self.yaw_prev, 2 * math.pi)
        self.yaw_prev = yaw
        seen = np.zeros(len(self.tip_index), dtype=bool)
        for i in range(d.ncon):
            contact = d.contact[i]
            tip = self.tip_index.get(contact.geom1, self.tip_index.get(contact.geom2))
            if tip is None or seen[tip]:
                continue
            mujoco.mj_contactForce(m, d, i, force)
            if force[0] <= 0.0:
                continue
            seen[tip] = True
            self.touching[tip] += 1
            if math.hypot(force[1], force[2]) < STICK_RATIO * contact.friction[0] * force[0]:
                self.sticking[tip] += 1
        if not seen.any():
            self.airborne += 1

    def measure(
        self, model: RobotModel, moved: np.ndarray, span: float, inclination: float, **extra
    ) -> RunMeasure:
        samples = max(self.samples, 1)
        touching, sticking, heights = self.touching, self.sticking, self.heights
        tips = tuple(
            TipContact(
                name=link.name,
                contact_fraction=float(touching[i] / samples),
                stick_fraction=float(sticking[i] / samples),
                airborne_fraction=float(1.0 - touching[i] / samples),
            )
            for i, link in enumerate(model.links)
        )
        return RunMeasure(
            timestep_s=float(self.m.opt.timestep),
            contact_time_constant_s=float(self.m.geom_solref[0, 0]),
            velocity_m_s=float(moved[0] / span),
            lateral_velocity_m_s=float(moved[1] / span),
            yaw_rate_rad_s=float(self.yaw_turn / span),
            contact_fraction=float(np.mean(touching) / samples),
            stick_fraction=float(np.mean(sticking) / samples),
            airborne_fraction=float(self.airborne / samples),
            bounce_m=float(max(heights) - min(heights)) if heights else 0.0,
            loaded_inclination_rad=inclination,
            tips=tips,
            **extra,
        )


def _start(
    model: RobotModel,
    keyframe: Keyframe,
    timestep: float | None,
    contact_time_constant: float | None,
) -> tuple[mujoco.MjModel, mujoco.MjData, dict, float]:
    """The file's model reset to the keyframe ``run``: ``(m, d, ids, loaded inclination)``."""
    m = _load(mjcf_xml(model, keyframe))
    if timestep is not None:
        m.opt.timestep = timestep
    if contact_time_constant is not None:
        m.geom_solref[:, 0] = contact_time_constant
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "run"))
    ids = _ids(m, model)
    mujoco.mj_forward(m, d)
    return m, d, ids, _loaded_inclination(d, ids)


def _period(model: RobotModel) -> float:
    """One motor revolution [s] (one body-mode period with the motors stopped)."""
    return 2 * math.pi / (model.motor_speed if model.motor_speed > 0 else model.body_mode)


def run_model(
    model: RobotModel,
    keyframe: Keyframe,
    duration: float,
    settle_s: float,
    timestep: float | None = None,
    contact_time_constant: float | None = None,
) -> RunMeasure:
    """Run the file's model from the keyframe and measure it.

    Parameters
    ----------
    model : RobotModel
    keyframe : Keyframe
    duration : float  [s]       total simulated time from the keyframe
    settle_s : float  [s]       start-up time discarded before measuring
    timestep : float, optional  [s]  another step than the file's
    contact_time_constant : float, optional  [s]  another contact ``solref`` time constant
    """
    m, d, ids, inclination = _start(model, keyframe, timestep, contact_time_constant)
    dt = float(m.opt.timestep)
    total = int(round(duration / dt))
    start = int(round(settle_s / dt))
    stride = max(1, int(_period(model) / dt / SAMPLES_PER_REVOLUTION))
    mujoco.mj_step(m, d, nstep=start)
    robot = ids["robot"]
    x0 = d.xpos[robot].copy()
    tally = _Tally(m, d, ids)
    done = start
    while done < total:
        steps = min(stride, total - done)
        mujoco.mj_step(m, d, nstep=steps)
        done += steps
        tally.sample()
    _check(m, d, f"the run at step {dt:g} s")
    span = (total - start) * dt
    return tally.measure(model, d.xpos[robot] - x0, span, inclination)


#: Motor revolutions a converged run (:func:`run_periods`) discards as its start-up.
START_PERIODS = 3
#: Fewest whole revolutions a converged run measures before it may stop.
MIN_PERIODS = 6
#: Periods of the body mode (the body on its brushes) a converged run discards and
#: at least measures: the start excites that mode, and it modulates the gait.
BODY_PERIODS = 2
#: A converged run stops once the 95 % confidence half-width of its mean speed is
#: below this fraction of the speed (or below :data:`~brushdesign.sim.compare.STANDSTILL`).
SPEED_TOLERANCE = 0.05
#: Two-sided 95 % quantiles of Student's t (the 97.5 % point) for 1 to 30 degrees of
#: freedom; beyond, the normal 1.96.  A table, so that no statistics package loads.
T_975 = (
    12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
    2.2010, 2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
    2.0796, 2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423,
)  # fmt: skip


def t_quantile(dof: int) -> float:
    """The 97.5 % quantile of Student's t with ``dof >= 1`` degrees of freedom."""
    return T_975[dof - 1] if dof <= len(T_975) else 1.96


def run_periods(
    model: RobotModel,
    keyframe: Keyframe,
    max_duration: float,
    timestep: float | None = None,
    contact_time_constant: float | None = None,
    tolerance: float = SPEED_TOLERANCE,
) -> RunMeasure:
    """Run whole motor revolutions from the keyframe until the mean speed has converged.

    The body rocks on its brushes by about as much in one revolution as it travels, so
    a speed measured between two instants of different phase is off by that rocking
    over the time measured.  Here the speed is measured between the same phase of the
    motor: ``START_PERIODS`` revolutions, and at least ``BODY_PERIODS`` periods of
    the body mode, are discarded, then each revolution's own mean speed is recorded.
    Those scatter from revolution to revolution (the tips stick and slip a little
    differently each time); their mean has the standard error ``std / sqrt(n)``, or
    more when the speed wanders slowly (the halves and thirds of the run disagree: a
    drift left from the start-up or a slow rocking; see :func:`_margin`).
    The run stops once it has measured ``MIN_PERIODS`` revolutions (and
    ``BODY_PERIODS`` body-mode periods) and the 95 % confidence half-width of the
    mean (each estimate's error times Student's t for its degrees of freedom) is
    within ``tolerance`` of the mean speed (or below the standstill speed), or at
    the time cap: ``max_duration``, or the start-up and those fewest revolutions if
    they take longer (a slow motor), so that the error always comes from at least
    ``MIN_PERIODS`` revolutions.  The measure carries the standard error, the
    half-width, the revolutions measured, the time simulated and discarded, and
    whether the rule was met (``converged``) or the cap stopped the run.

    Raises
    ------
    SolverError
        When MuJoCo warns or the state is not finite.
    """
    from brushdesign.sim.compare import STANDSTILL

    m, d, ids, inclination = _start(model, keyframe, timestep, contact_time_constant)
    dt = float(m.opt.timestep)
    period = _period(model)
    robot = ids["robot"]

    def boundary(p: float) -> int:  # the step nearest to revolution p
        return int(round(p * period / dt))

    body = 2 * math.pi / model.body_mode / period  # body-mode period in revolutions
    start = max(START_PERIODS, math.ceil(BODY_PERIODS * body))
    least = max(MIN_PERIODS, math.ceil(BODY_PERIODS * body))
    limit = max(int(round(max_duration / dt)), boundary(start + least))
    first = boundary(start)
    mujoco.mj_step(m, d, nstep=first)
    x0 = d.xpos[robot].copy()
    tally = _Tally(m, d, ids)
    done, x_prev, speeds, converged = first, float(x0[0]), [], False
    p = start
    while boundary(p + 1) <= limit:
        for j in range(1, SAMPLES_PER_REVOLUTION + 1):
            target = boundary(p + j / SAMPLES_PER_REVOLUTION)
            if target > done:
                mujoco.mj_step(m, d, nstep=target - done)
                done = target
            tally.sample()
        p += 1
        x = float(d.xpos[robot][0])
        speeds.append((x - x_prev) / ((boundary(p) - boundary(p - 1)) * dt))
        x_prev = x
        if len(speeds) >= least and _converged(speeds, tolerance, STANDSTILL):
            converged = True
            break
    _check(m, d, f"the run at step {dt:g} s")
    span = (done - first) * dt
    error, margin = _margin(speeds)
    return tally.measure(
        model,
        d.xpos[robot] - x0,
        span,
        inclination,
        standard_error_m_s=float(error),
        periods=len(speeds),
        duration_s=float(done * dt),
        settle_s=float(first * dt),
        margin_m_s=float(margin),
        converged=converged,
    )


def _margin(speeds: list[float]) -> tuple[float, float]:
    """Standard error and 95 % confidence half-width of the mean revolution speed.

    Successive revolutions are not independent when the body rocks slowly on its
    brushes, so beside ``std / sqrt(n)`` of the revolutions (``n - 1`` degrees of
    freedom) the estimate takes the scatter of the means of the halves and of the
    thirds of the run (batch means, ``std(batch means) / sqrt(batches)``, with
    ``batches - 1`` degrees of freedom).  Each error is scaled by Student's t for its
    degrees of freedom (:func:`t_quantile`): few batches say little about the
    scatter.  Returns the largest error and the largest half-width.
    """
    n = len(speeds)
    values = np.asarray(speeds, dtype=float)
    error = float(np.std(values, ddof=1) / math.sqrt(n))
    errors, margins = [error], [t_quantile(n - 1) * error]
    for batches in (2, 3):
        size = n // batches
        if size >= 2:
            means = values[: size * batches].reshape(batches, size).mean(axis=1)
            error = float(np.std(means, ddof=1) / math.sqrt(batches))
            errors.append(error)
            margins.append(t_quantile(batches - 1) * error)
    return max(errors), max(margins)


def _converged(speeds: list[float], tolerance: float, standstill: float) -> bool:
    """The 95 % half-width within the tolerance of the mean speed."""
    mean, (_, margin) = float(np.mean(speeds)), _margin(speeds)
    return margin <= max(tolerance * abs(mean), standstill)


def extrapolate(timesteps: list[float], speeds: list[float]) -> tuple[float, str]:
    """The speed at zero step from a study at halving steps, and how it was found.

    With three steps ``h, h/2, h/4`` and differences converging geometrically
    (ratio ``r = (v1 - v2) / (v2 - v3) > 1``), Richardson's limit
    ``v3 - (v2 - v3) / (r - 1)``; slower monotone convergence or two steps assume
    first order, ``2 v_fine - v_coarse``; otherwise (no monotone trend) the finest
    step's speed.

    Examples
    --------
    >>> extrapolate([4e-6, 2e-6, 1e-6], [7.0, 5.0, 4.0])
    (3.0, 'Richardson, observed order 1')
    """
    if len(speeds) < 2:
        return speeds[-1], "single step, no extrapolation"
    order = sorted(zip(timesteps, speeds, strict=True), reverse=True)
    v = [s for _, s in order]
    if len(v) == 2:
        return 2.0 * v[1] - v[0], "first order from two steps"
    d1, d2 = v[-3] - v[-2], v[-2] - v[-1]
    if d2 != 0.0 and d1 * d2 > 0.0:
        r = d1 / d2
        if r >= 1.5:
            return v[-1] - d2 / (r - 1.0), f"Richardson, observed order {math.log2(r):.2g}"
        return 2.0 * v[-1] - v[-2], "first order assumed (slow convergence)"
    return v[-1], "finest step (the study does not converge monotonically)"


@dataclass(frozen=True)
class FastModel:
    """The fast model's prediction beside the engine's (``velocity_m_s`` None outside it)."""

    velocity_m_s: float | None
    model: str
    regime: str
    note: str = ""


def fast_prediction(design: Design) -> FastModel:
    """The fast model's speed, model name and regime for a design."""
    from brushdesign.physics.evaluate import evaluate

    try:
        performance = evaluate(design)
    except SpecError as exc:
        return FastModel(None, design.spec.model, "outside", note=str(exc))
    velocity = performance.velocity_m_s
    if velocity is not None and not math.isfinite(velocity):
        velocity = None
    note = ""
    if not performance.regime1.within_model:
        note = performance.regime1.model_note
    return FastModel(
        None if velocity is None else float(velocity),
        str(performance.model),
        str(performance.regime),
        note,
    )


@dataclass(frozen=True)
class SimulationResult:
    """The engine's second opinion on a design (``to_json`` is ``simulate --json``).

    ``velocity_m_s`` is measured at the file's step ``timestep_s``; the
    ``timestep_study`` runs the same keyframe at finer steps,
    ``velocity_extrapolated_m_s`` is their limit and ``velocity_range_m_s`` the
    band they span (the uncertainty of the engine's number).  A converged run
    (``simulate(..., converge=True)``, as ``optimize`` makes) measures whole motor
    revolutions; each study point then also holds ``standard_error_m_s``,
    ``margin_m_s`` (the 95 % half-width), ``periods``, ``duration_s`` and
    ``converged`` (False: the time cap stopped the run first), the band spans each
    half-width, and ``duration_s`` / ``settle_s`` are the time the file's step
    simulated and discarded.
    """

    name: str
    engine_version: str
    duration_s: float
    settle_s: float
    timestep_s: float
    friction: float
    motor_speed_rad_s: float
    velocity_m_s: float
    timestep_study: tuple[dict, ...]
    velocity_extrapolated_m_s: float
    extrapolation: str
    velocity_range_m_s: tuple[float, float]
    spread_m_s: float
    contact_time_constant_study: tuple[dict, ...]
    lateral_velocity_m_s: float
    yaw_rate_rad_s: float
    contact_fraction: float
    stick_fraction: float
    airborne_fraction: float
    bounce_m: float
    loaded_inclination_rad: float
    tips: tuple[TipContact, ...]
    fast_model: FastModel
    ratio: float | None
    agreement: str
    mjcf: str

    def to_json(self) -> dict:
        """The JSON object of ``simulate --json``."""
        return {
            "engine": "mujoco",
            "engine_version": self.engine_version,
            "name": self.name,
            "duration_s": self.duration_s,
            "settle_s": self.settle_s,
            "timestep_s": self.timestep_s,
            "friction": self.friction,
            "motor_speed_rad_s": self.motor_speed_rad_s,
            "velocity_m_s": self.velocity_m_s,
            "timestep_study": [dict(p) for p in self.timestep_study],
            "velocity_extrapolated_m_s": self.velocity_extrapolated_m_s,
            "extrapolation": self.extrapolation,
            "velocity_range_m_s": list(self.velocity_range_m_s),
            "spread_m_s": self.spread_m_s,
            "contact_time_constant_study": [dict(p) for p in self.contact_time_constant_study],
            "lateral_velocity_m_s": self.lateral_velocity_m_s,
            "yaw_rate_rad_s": self.yaw_rate_rad_s,
            "contact_fraction": self.contact_fraction,
            "stick_fraction": self.stick_fraction,
            "airborne_fraction": self.airborne_fraction,
            "bounce_m": self.bounce_m,
            "loaded_inclination_rad": self.loaded_inclination_rad,
            "tips": [asdict(t) for t in self.tips],
            "fast_model": asdict(self.fast_model),
            "ratio": self.ratio,
            "agreement": self.agreement,
            "mjcf": self.mjcf,
        }


def default_settle(duration: float) -> float:
    """Start-up time discarded from a run of ``duration`` [s]: a quarter of it."""
    return duration / 4.0


def _study_point(run: RunMeasure, converged: bool) -> dict:
    point: dict = {"timestep_s": run.timestep_s, "velocity_m_s": run.velocity_m_s}
    if converged:
        point.update(
            standard_error_m_s=run.standard_error_m_s,
            margin_m_s=run.margin_m_s,
            periods=run.periods,
            duration_s=run.duration_s,
            converged=run.converged,
        )
    return point


def simulate(
    design: Design,
    duration: float = 2.0,
    friction: float | None = None,
    settle_s: float | None = None,
    study: tuple[int, ...] = STUDY_DIVISORS,
    contact_study: bool = True,
    mjcf_path: str = "",
    model: RobotModel | None = None,
    keyframe: Keyframe | None = None,
    converge: bool = False,
) -> SimulationResult:
    """Run a design in MuJoCo with a timestep study and compare with the fast model.

    Parameters
    ----------
    design : Design
    duration : float  [s]         simulated time from the keyframe
    friction : float, optional    floor friction (default: the spec's ``floor.friction``)
    settle_s : float, optional  [s]  discarded start-up (default a quarter of ``duration``)
    study : tuple of int          divisors of the file's step (1 = the file's step first)
    contact_study : bool          also run at half and twice the contact time constant
    mjcf_path : str               the file simulated (recorded in the result)
    model, keyframe : optional    reuse an already built and settled model
    converge : bool               measure whole motor revolutions until the mean speed
        has converged (:func:`run_periods`, ``duration`` the time cap, ``settle_s``
        not used); each speed of the study then carries its standard error, 95 %
        half-width, the revolutions it averages and whether it converged, and the
        band spans those half-widths too.  Without
        it, every run lasts ``duration`` and discards ``settle_s``.

    Raises
    ------
    InputError
        For a non-positive duration or a settle time not shorter than it.
    SolverError
        When MuJoCo warns (instability) or the state turns non-finite.
    """
    from brushdesign.errors import InputError

    settle_s = default_settle(duration) if settle_s is None else settle_s
    if not duration > 0.0 or not 0.0 <= settle_s < duration:
        raise InputError(
            f"the duration ({duration:g} s) must be positive and longer than the "
            f"start-up time discarded ({settle_s:g} s)"
        )
    if model is None:
        model = robot_model(design, friction=friction)
    if keyframe is None:
        keyframe = settle(model)
    runs = [
        run_periods(model, keyframe, duration, timestep=None if k == 1 else model.timestep / k)
        if converge
        else run_model(
            model, keyframe, duration, settle_s, timestep=None if k == 1 else model.timestep / k
        )
        for k in study
    ]
    main = runs[0]
    steps = [r.timestep_s for r in runs]
    speeds = [r.velocity_m_s for r in runs]
    extrapolated, how = extrapolate(steps, speeds)
    reach = [r.velocity_m_s - r.margin_m_s for r in runs]
    reach += [r.velocity_m_s + r.margin_m_s for r in runs]
    band = (min(speeds + reach + [extrapolated]), max(speeds + reach + [extrapolated]))
    contact = []
    if contact_study:
        # Half and twice the time constant; the step shrinks with it so that the contact
        # keeps as many steps per time constant (fewer make the tips chatter numerically).
        for factor in (0.5, 2.0):
            tc = model.contact_time_constant * factor
            dt = model.timestep * min(factor, 1.0)
            r = (
                run_periods(model, keyframe, duration, timestep=dt, contact_time_constant=tc)
                if converge
                else run_model(
                    model, keyframe, duration, settle_s, timestep=dt, contact_time_constant=tc
                )
            )
            contact.append(
                {"time_constant_s": tc, "timestep_s": dt, "velocity_m_s": r.velocity_m_s}
            )
    fast = fast_prediction(design)
    ratio, verdict, _ = compare(fast.velocity_m_s, main.velocity_m_s, band)
    return SimulationResult(
        name=model.name,
        engine_version=engine_version(),
        duration_s=float(main.duration_s if converge else duration),
        settle_s=float(main.settle_s if converge else settle_s),
        timestep_s=main.timestep_s,
        friction=model.friction,
        motor_speed_rad_s=model.motor_speed,
        velocity_m_s=main.velocity_m_s,
        timestep_study=tuple(_study_point(r, converge) for r in runs),
        velocity_extrapolated_m_s=float(extrapolated),
        extrapolation=how,
        velocity_range_m_s=(float(band[0]), float(band[1])),
        spread_m_s=float(band[1] - band[0]),
        contact_time_constant_study=tuple(contact),
        lateral_velocity_m_s=main.lateral_velocity_m_s,
        yaw_rate_rad_s=main.yaw_rate_rad_s,
        contact_fraction=main.contact_fraction,
        stick_fraction=main.stick_fraction,
        airborne_fraction=main.airborne_fraction,
        bounce_m=main.bounce_m,
        loaded_inclination_rad=main.loaded_inclination_rad,
        tips=main.tips,
        fast_model=fast,
        ratio=ratio,
        agreement=verdict,
        mjcf=mjcf_path,
    )


def settled_mjcf(design: Design, friction: float | None = None) -> tuple[RobotModel, Keyframe, str]:
    """Build, settle and write a design's MJCF with its keyframe ``run``."""
    model = robot_model(design, friction=friction)
    keyframe = settle(model)
    return model, keyframe, mjcf_xml(model, keyframe)


def validity_map(
    design: Design, speeds, duration: float = 1.0, friction: float | None = None
) -> tuple[dict, ...]:
    """Fast model against the engine over motor speeds, the geometry held fixed.

    Each point is a full settle and one run at the step chosen for that speed (no
    timestep study: the map is for sign and order of magnitude).

    Returns
    -------
    tuple of dict
        ``motor_speed_rad_s``, ``fast_velocity_m_s`` (None outside the fast model),
        ``fast_regime``, ``velocity_m_s``, ``contact_fraction``, ``stick_fraction``,
        ``airborne_fraction``, ``bounce_m``, ``timestep_s``.
    """
    points = []
    for omega in speeds:
        point = Design.from_spec(design.spec.with_values({"motor.speed": float(omega)}))
        result = simulate(
            point, duration=duration, friction=friction, study=(1,), contact_study=False
        )
        points.append(
            {
                "motor_speed_rad_s": float(omega),
                "fast_velocity_m_s": result.fast_model.velocity_m_s,
                "fast_regime": result.fast_model.regime,
                "velocity_m_s": result.velocity_m_s,
                "contact_fraction": result.contact_fraction,
                "stick_fraction": result.stick_fraction,
                "airborne_fraction": result.airborne_fraction,
                "bounce_m": result.bounce_m,
                "timestep_s": result.timestep_s,
            }
        )
    return tuple(points)
