"""Results of the design optimizer, as frozen dataclasses."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from brushdesign.spec.model import Spec

if TYPE_CHECKING:  # the optimizer's results load without the physics
    from brushdesign.physics.evaluate import Performance

OPTIMAL, INFEASIBLE = "optimal", "infeasible"


@dataclass(frozen=True)
class Solution:
    """One IPOPT solve of a :class:`~brushdesign.optimize.problem.DesignProblem`.

    Attributes
    ----------
    mode : str                 the stage that produced it (``robust``, ``closest``, ...)
    u : ndarray, shape (n,)    free variables on ``[0, 1]``
    log_min_margin : float     ``t``, log of the smallest margin
    slack : ndarray, shape (4,)  ``s_v+, s_v-, s_r+, s_r-``
    objective : float          value of the stage's objective
    success : bool             IPOPT converged and the point satisfies the constraints
    return_status : str        IPOPT's status
    iterations : int
    lam_g, lam_x, lam_p : ndarray  multipliers (CasADi sign convention:
                               ``d objective / d bound = -lam``)
    violation : float          largest constraint or bound violation
    """

    mode: str
    u: np.ndarray
    log_min_margin: float
    slack: np.ndarray
    objective: float
    success: bool
    return_status: str
    iterations: int
    lam_g: np.ndarray
    lam_x: np.ndarray
    lam_p: np.ndarray
    violation: float

    @property
    def target_miss(self) -> float:
        """Total relaxation of the targets (0 when the targets are met)."""
        return float(np.sum(self.slack))


@dataclass(frozen=True)
class SolverStats:
    """What the solver did (no wall-clock times: those are in :attr:`OptimizationResult.timing`).

    Attributes
    ----------
    solver : str               ``ipopt`` (via CasADi)
    starts : int               starting points of the multi-start
    successful_starts : int    of those, how many converged in the first stage
    solves : int               NLP solves in total (all stages, integer neighbours)
    iterations : int           IPOPT iterations in total
    final_stage : str          the stage whose solution was kept
    return_status : str        IPOPT status of the kept solution
    integer_candidates : tuple of int  bristle counts checked (empty if not free)
    """

    solver: str
    starts: int
    successful_starts: int
    solves: int
    iterations: int
    final_stage: str
    return_status: str
    integer_candidates: tuple[int, ...] = ()

    def to_json(self) -> dict:
        """JSON-ready dict."""
        return {
            "solver": self.solver,
            "starts": self.starts,
            "successful_starts": self.successful_starts,
            "solves": self.solves,
            "iterations": self.iterations,
            "final_stage": self.final_stage,
            "return_status": self.return_status,
            "integer_candidates": list(self.integer_candidates),
        }


@dataclass(frozen=True)
class Binding:
    """A constraint that limits the design.

    Attributes
    ----------
    name : str     margin name, ``<path>.min``/``.max`` for a range end, or a target
    kind : str     ``margin``, ``bound`` or ``target``
    value : float  the margin, the variable's value, or the achieved target value (SI)
    limit : float  what it is held against (1 for a margin, the range end, the target)
    gain : float   objective gain per unit relaxation (see :class:`Sensitivity`)
    message : str  plain words
    """

    name: str
    kind: str
    value: float
    limit: float
    gain: float
    message: str

    def to_json(self) -> dict:
        """JSON-ready dict."""
        return {
            "name": self.name,
            "kind": self.kind,
            "value": self.value,
            "limit": self.limit,
            "gain_per_unit_relaxation": self.gain,
            "message": self.message,
        }


@dataclass(frozen=True)
class Sensitivity:
    """How the objective moves with one spec number, from the solution's multipliers.

    Attributes
    ----------
    parameter : str     dotted spec path (``robot.mass``, ``motor.speed.max``, ...)
    value : float       its value (SI)
    gain : float        d(goal)/d(parameter) [goal units per SI unit], goal = log of the
                        smallest margin (feasible) or minus the target miss (infeasible)
    elasticity : float  gain * value: goal change for a 100 % change of the parameter
    better : str        ``increase`` or ``decrease``: which way improves the goal
    """

    parameter: str
    value: float
    gain: float
    elasticity: float
    better: str

    def to_json(self) -> dict:
        """JSON-ready dict."""
        return {
            "parameter": self.parameter,
            "value": self.value,
            "gain": self.gain,
            "elasticity": self.elasticity,
            "better": self.better,
        }


@dataclass(frozen=True)
class OptimizationResult:
    """The chosen design and why.

    Attributes
    ----------
    status : {"optimal", "infeasible"}
    spec : Spec                 the spec as given (with ranges)
    fixed_spec : Spec           the spec with the chosen values
    values : dict               dotted path -> SI value (bristles as int)
    predicted : Performance     ``evaluate(Design.from_spec(fixed_spec))`` (its
                                ``to_json()`` is ``design.json["predicted"]``)
    margins : dict              every margin, physics and buildability (>= 1 met)
    velocity : float or None    predicted velocity [m/s] (the spec's model; None for a
                                design outside it, as in ``predicted``)
    resonance_ratio : float     ``omega / omega_n``
    objective : dict            what was optimized and its value, in words and numbers
    binding : tuple of Binding
    sensitivities : tuple of Sensitivity
    explanation : tuple of str  plain-words lines (why infeasible, what would help)
    reachable : dict            what-if findings (largest velocity, needed values)
    solver : SolverStats
    timing : dict               wall-clock seconds (printed only, never written to files)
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

    status: str
    spec: Spec
    fixed_spec: Spec
    values: dict
    predicted: Performance
    margins: dict
    velocity: float | None
    resonance_ratio: float
    objective: dict
    binding: tuple[Binding, ...]
    sensitivities: tuple[Sensitivity, ...]
    explanation: tuple[str, ...]
    reachable: dict
    solver: SolverStats
    timing: dict = field(default_factory=dict, compare=False)

    @property
    def feasible(self) -> bool:
        """Whether the targets and all limits are met."""
        return self.status == OPTIMAL

    @property
    def min_margin(self) -> float:
        """The smallest margin."""
        return min(self.margins.values())

    @property
    def binding_names(self) -> tuple[str, ...]:
        """Names of the binding constraints, most costly first."""
        return tuple(b.name for b in self.binding)
