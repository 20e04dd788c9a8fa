"""The OSQP pieces both MPCs share: the step result, the solved statuses and fast calls.

Split from :mod:`brushdesign.control.mpc_holonomic` so the differential-drive MPC
imports them from one place.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import osqp

from brushdesign import interrupts


@dataclass(slots=True)
class StepResult:
    """One MPC step: the input applied and the solver's statistics.

    Attributes
    ----------
    input : ndarray (2,)  [m/s]   the input applied (side speeds for the differential drive)
    status : str                  OSQP's status
    solved : bool                 OSQP returned a usable solution
    iterations : int              ADMM iterations
    solver_time : float  [s]      OSQP's own ``update_time + solve_time``
    wall_time : float  [s]        the whole step, Python included
    saturated : bool              the input is on its bound
    """

    input: np.ndarray
    status: str
    solved: bool
    iterations: int
    solver_time: float
    wall_time: float
    saturated: bool


#: OSQP ``status_val`` of a usable solution: solved, solved inaccurate.
SOLVED_STATUS = (1, 2)


class DirectOSQP:
    """The per-step calls of a set-up ``osqp.OSQP``, without its Python wrapper's extra work.

    ``OSQP.update`` and ``OSQP.solve`` (osqp-python 1.x) clip the bounds into
    new arrays, look the infinity constant up through ``importlib`` and copy
    every info field, ``y`` and both certificates into a namespace on each
    call: more time than the solve of a warm-started MPC step.  When the
    compiled solver object (``OSQP._solver``) has the calls used here, they
    are made on it directly; otherwise this falls back to the public methods.
    Bounds passed in must already lie within ``+-OSQP_INFTY`` (the callers
    clip their templates once).

    Parameters
    ----------
    solver : osqp.OSQP   after ``setup``
    """

    _CALLS = ("update_data_vec", "update_data_mat", "warm_start", "solve", "info", "solution")

    def __init__(self, solver: osqp.OSQP) -> None:
        raw = getattr(solver, "_solver", None)
        self.solver = solver
        self.direct = raw is not None and all(hasattr(raw, name) for name in self._CALLS)
        self._raw = raw if self.direct else None

    def update(
        self,
        q: np.ndarray,
        lower: np.ndarray,
        upper: np.ndarray,
        matrix_values: np.ndarray | None = None,
    ) -> None:
        """New ``q``, ``l``, ``u`` and, when given, the values ``Ax`` of ``A`` (same pattern)."""
        if self._raw is None:
            if matrix_values is None:
                self.solver.update(q=q, l=lower, u=upper)
            else:
                self.solver.update(q=q, l=lower, u=upper, Ax=matrix_values)
            return
        self._raw.update_data_vec(q, lower, upper)
        if matrix_values is not None:
            self._raw.update_data_mat(P_x=None, P_i=None, A_x=matrix_values, A_i=None)

    def warm_start(self, x: np.ndarray) -> None:
        """Primal warm start (the duals stay those of the last solve)."""
        if self._raw is None:
            self.solver.warm_start(x=x)
        else:
            self._raw.warm_start(x, None)

    def solve(self):
        """Solve; returns ``(info, x)`` with OSQP's info object and a copy of the solution."""
        if self._raw is None:
            result = self.solver.solve(raise_error=False)
            _raise_if_interrupted(result.info)
            return result.info, result.x
        self._raw.solve()
        _raise_if_interrupted(self._raw.info)
        return self._raw.info, self._raw.solution.x


def _raise_if_interrupted(info: object) -> None:
    """OSQP catches Ctrl-C during a solve and returns a status instead: raise it again."""
    interrupts.check()
    try:
        status = int(getattr(info, "status_val", -1))
    except (TypeError, ValueError):
        return
    if _SIGINT_STATUS is not None and status == _SIGINT_STATUS:
        raise KeyboardInterrupt


def _sigint_status() -> int | None:
    try:
        return int(osqp.SolverStatus.OSQP_SIGINT.value)
    except (AttributeError, TypeError, ValueError):  # an OSQP without the enum
        return None


_SIGINT_STATUS = _sigint_status()


def clip_infinite(values: np.ndarray) -> np.ndarray:
    """Bounds with infinities replaced by ``+-OSQP_INFTY`` (how OSQP reads them)."""
    infinity = float(osqp.constant("OSQP_INFTY"))
    return np.clip(np.asarray(values, dtype=float), -infinity, infinity)
