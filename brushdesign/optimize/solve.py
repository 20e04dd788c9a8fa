"""Multi-start IPOPT solves, the staged search for infeasible specs, whole bristle counts.

Stages (all on the one solver of a :class:`~brushdesign.optimize.problem.DesignProblem`,
switched by the weights and bounds):

1. ``robust``: the targets are hard; maximize the smallest margin.  Met with a
   smallest margin >= 1: the spec is feasible and this is the design.
2. otherwise ``margins``: the largest smallest margin with the targets ignored,
   which tells whether the limits can be met anywhere in the box;
3. ``closest``: the least target miss with every margin >= 1 (or, if the limits
   cannot all be met, no worse than in stage 2);
4. ``robust-closest``: among designs with that miss, the largest smallest margin.

A free bristle count is solved relaxed, then the neighbouring whole counts are
solved with the count fixed and the better kept.
"""

from __future__ import annotations

import math
import threading
import weakref
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi
import numpy as np

from brushdesign import interrupts
from brushdesign.optimize.problem import (
    IPOPT_OPTIONS,
    LOG_MARGIN_BOUND,
    WEIGHT_NAMES,
    DesignProblem,
)
from brushdesign.optimize.sobol_starts import sobol_points

#: Default number of starting points (the box centre plus scrambled Sobol points).
DEFAULT_STARTS = 8
#: Seed of the Sobol sequence (fixed: same spec, same starts, same design).
SOBOL_SEED = 20190227
#: Tiny pull toward the box centre that makes flat directions unique [log-margin units].
REGULARIZATION = 1e-7
#: Tolerances for "met": margins (relative) and targets (relative miss).
MARGIN_TOLERANCE = 1e-7
TARGET_TOLERANCE = 1e-6
_SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")

Progress = Callable[[str, int, int], None]

#: Settings of a warm-started solve: CasADi's SQP method with the active-set QP solver
#: qrqp.  From a neighbour's primal and dual solution the active set is (nearly) known,
#: so a few full Newton steps converge, each far cheaper than an interior-point
#: iteration, and without the barrier's offset from active bounds.
WARM_OPTIONS: dict[str, Any] = {
    "qpsol": "qrqp",
    "qpsol_options": {"print_iter": False, "print_header": False, "error_on_fail": False},
    "print_iteration": False,
    "print_header": False,
    "print_status": False,
    "print_time": False,
    "show_eval_warnings": False,  # a trial step outside the model's domain is a failed step
    "record_time": True,
    "tol_pr": 1e-10,
    "tol_du": 1e-10,
    "max_iter": 50,
    "error_on_fail": False,
}

#: IPOPT settings of the fallback warm start (when the SQP steps fail): start from the
#: given primal and dual point with a small barrier parameter and small bound pushes.
WARM_IPOPT_OPTIONS: dict[str, Any] = {
    **IPOPT_OPTIONS,
    "ipopt.warm_start_init_point": "yes",
    "ipopt.mu_init": 1e-7,
    "ipopt.warm_start_bound_push": 1e-9,
    "ipopt.warm_start_slack_bound_push": 1e-9,
    "ipopt.warm_start_mult_bound_push": 1e-9,
}

_WARM_SOLVERS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def warm_solver(problem: DesignProblem, method: str = "sqpmethod") -> casadi.Function:
    """A solver of the problem's own NLP for warm starts, built once per method.

    ``sqpmethod`` (:data:`WARM_OPTIONS`) or ``ipopt`` (:data:`WARM_IPOPT_OPTIONS`).
    """
    solvers = _WARM_SOLVERS.setdefault(problem, {})
    if method not in solvers:
        oracle = problem.solver.oracle()
        x = casadi.SX.sym("x", oracle.size1_in(0))
        p = casadi.SX.sym("p", oracle.size1_in(1))
        f, g = oracle(x, p)
        options = WARM_OPTIONS if method == "sqpmethod" else WARM_IPOPT_OPTIONS
        solvers[method] = casadi.nlpsol(
            f"brushdesign_warm_{method}", method, {"x": x, "p": p, "f": f, "g": g}, options
        )
    return solvers[method]


def native_solve(solver: casadi.Function, **arguments) -> dict:
    """``solver(**arguments)``, raising :class:`KeyboardInterrupt` if a Ctrl-C came during it.

    Every solve goes through here: a solver interrupted by Ctrl-C returns or raises
    something else (IPOPT 'User_Requested_Stop' or 'NonIpopt_Exception_Thrown',
    ``sqpmethod`` an ordinary failure status, either a ``RuntimeError``), and a
    failed SQP step would otherwise fall through to IPOPT and go on.
    """
    with interrupts.native_call():
        out = solver(**arguments)
    if solver.stats().get("return_status") == "User_Requested_Stop":
        raise KeyboardInterrupt  # IPOPT's own stop, even when the handler was not ours
    interrupts.check()
    return out


@dataclass(frozen=True)
class Mode:
    """One stage: objective weights and the bounds on ``t`` and the slacks."""

    name: str
    margin: float = 0.0
    velocity_slack: float = 0.0
    resonance_slack: float = 0.0
    velocity: float = 0.0
    t_lower: float = -LOG_MARGIN_BOUND
    velocity_slack_cap: float = 0.0
    resonance_slack_cap: float = 0.0

    def weights(self) -> np.ndarray:
        """The weight vector in :data:`WEIGHT_NAMES` order."""
        values = dict(
            margin=self.margin,
            velocity_slack=self.velocity_slack,
            resonance_slack=self.resonance_slack,
            velocity=self.velocity,
            regularization=REGULARIZATION,
        )
        return np.array([values[name] for name in WEIGHT_NAMES])


ROBUST = Mode("robust", margin=1.0)
MARGINS_ONLY = Mode(
    "margins", margin=1.0, velocity_slack_cap=math.inf, resonance_slack_cap=math.inf
)


def closest_mode(t_floor: float) -> Mode:
    """Least target miss with the log smallest margin at least ``t_floor``."""
    return Mode(
        "closest",
        velocity_slack=1.0,
        resonance_slack=1.0,
        t_lower=t_floor,
        velocity_slack_cap=math.inf,
        resonance_slack_cap=math.inf,
    )


def robust_closest_mode(t_floor: float, velocity_miss: float, resonance_miss: float) -> Mode:
    """Largest smallest margin among designs missing the targets by at most the given."""
    return Mode(
        "robust-closest",
        margin=1.0,
        t_lower=t_floor,
        velocity_slack_cap=velocity_miss + TARGET_TOLERANCE,
        resonance_slack_cap=resonance_miss + TARGET_TOLERANCE,
    )


def starting_points(n_free: int, count: int = DEFAULT_STARTS) -> np.ndarray:
    """Deterministic starts in ``[0, 1]^n``: the centre, then scrambled Sobol points.

    Returns
    -------
    ndarray, shape (count, n_free)
    """
    centre = np.full((1, n_free), 0.5)
    if count <= 1:
        return centre
    sobol = sobol_points(n_free, count - 1, SOBOL_SEED)  # scipy's, stored
    return np.vstack([centre, 0.05 + 0.9 * sobol])


class Solver:
    """Runs the stages of one :class:`DesignProblem` for one parameter vector.

    Parameters
    ----------
    problem : DesignProblem
    p : ndarray       spec parameters (:meth:`DesignProblem.parameter_values`)
    resonance : bool  whether the resonance target applies
    tolerance : float the resonance band ``|omega / omega_n - 1| <= tolerance``
    velocity_target : bool  whether the velocity target applies (off: what-if searches
                      on the resonance target alone)
    """

    def __init__(
        self,
        problem: DesignProblem,
        p: np.ndarray,
        resonance: bool,
        tolerance: float,
        velocity_target: bool = True,
    ) -> None:
        self.problem = problem
        self.p = np.asarray(p, dtype=float)
        self.resonance = resonance
        self.tolerance = tolerance
        self.velocity_target = velocity_target
        self.solves = 0
        self.iterations = 0
        self.margins_solution = None

    # -- one solve -----------------------------------------------------------------------
    def bounds(self, mode: Mode, fixed: dict[int, float]) -> tuple:
        """``lbx, ubx, lbg, ubg`` of a stage (``fixed``: index of ``u`` -> value)."""
        problem = self.problem
        n = problem.n_free
        lbx = np.concatenate([np.zeros(n), [mode.t_lower], np.zeros(4)])
        resonance_cap = mode.resonance_slack_cap if self.resonance else 0.0
        velocity_cap = mode.velocity_slack_cap if self.velocity_target else math.inf
        ubx = np.concatenate(
            [np.ones(n), [LOG_MARGIN_BOUND], [velocity_cap] * 2, [resonance_cap] * 2]
        )
        for index, value in fixed.items():
            lbx[index] = ubx[index] = value
        band = self.tolerance if self.resonance else math.inf
        lbg = np.concatenate([np.zeros(problem.n_margins), [0.0, -band], np.zeros(problem.n_hard)])
        ubg = np.concatenate(
            [np.full(problem.n_margins, math.inf), [0.0, band], np.full(problem.n_hard, math.inf)]
        )
        return lbx, ubx, lbg, ubg

    def initial(self, u0: np.ndarray, mode: Mode) -> np.ndarray:
        """A full starting vector: ``u0``, then ``t`` and slacks that fit it."""
        terms = self.problem.evaluate(u0, self.p)
        smallest = min(terms["margins"].values())
        t0 = math.log(smallest) if smallest > 0 else -LOG_MARGIN_BOUND
        t0 = min(max(t0, mode.t_lower), LOG_MARGIN_BOUND)
        miss = terms["velocity"] / self.problem.parameter(self.p, "target.velocity") - 1.0
        cap_v = mode.velocity_slack_cap if self.velocity_target else math.inf
        slack = [min(max(-miss, 0.0), cap_v), min(max(miss, 0.0), cap_v), 0.0, 0.0]
        if self.resonance:
            error, cap_r = terms["resonance_error"], mode.resonance_slack_cap
            slack[2] = min(max(-self.tolerance - error, 0.0), cap_r)
            slack[3] = min(max(error - self.tolerance, 0.0), cap_r)
        return np.concatenate([u0, [t0], slack])

    def solve(
        self,
        mode: Mode,
        u0: np.ndarray,
        fixed: dict[int, float] | None = None,
        warm=None,
        warm_methods: tuple[str, ...] = ("sqpmethod", "ipopt"),
    ):
        """One IPOPT solve of a stage from ``u0``; returns a :class:`Solution`.

        ``warm``: a :class:`Solution` of the same stage at a nearby parameter vector
        (a neighbouring sweep point); its primal and dual values start the solve
        (``u0`` is then ignored) on the :func:`warm_solver` of each of
        ``warm_methods`` in turn until one succeeds (SQP, then IPOPT).
        """
        from brushdesign.optimize.result import Solution

        fixed = fixed or {}
        lbx, ubx, lbg, ubg = self.bounds(mode, fixed)
        p_all = np.concatenate([self.p, mode.weights()])
        if warm is None:
            u0 = np.clip(np.asarray(u0, dtype=float), 0.0, 1.0)
            for index, value in fixed.items():
                u0[index] = value
            x0 = np.clip(self.initial(u0, mode), lbx, ubx)
            solver = self.problem.solver
            out = native_solve(solver, x0=x0, p=p_all, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
        else:
            x0 = np.clip(np.concatenate([warm.u, [warm.log_min_margin], warm.slack]), lbx, ubx)
            for method in warm_methods:  # SQP steps first, IPOPT if they fail
                solver = warm_solver(self.problem, method)
                out = native_solve(
                    solver,
                    x0=x0,
                    lam_x0=warm.lam_x,
                    lam_g0=warm.lam_g,
                    p=p_all,
                    lbx=lbx,
                    ubx=ubx,
                    lbg=lbg,
                    ubg=ubg,
                )
                if solver.stats().get("success"):
                    break
        stats = solver.stats()
        self.solves += 1
        self.iterations += int(stats.get("iter_count", 0))
        w = np.asarray(out["x"]).ravel()
        w[: self.problem.n_free] = np.clip(w[: self.problem.n_free], 0.0, 1.0)  # IPOPT relaxes
        g = np.asarray(out["g"]).ravel()
        violation = float(
            max(
                np.max(lbg - g, initial=0.0),
                np.max(g - ubg, initial=0.0),
                np.max(lbx - w, initial=0.0),
                np.max(w - ubx, initial=0.0),
            )
        )
        status = str(stats.get("return_status", "unknown"))
        n = self.problem.n_free
        finite = bool(np.all(np.isfinite(w)))
        return Solution(
            mode=mode.name,
            u=w[:n],
            log_min_margin=float(w[n]),
            slack=w[n + 1 :],
            objective=float(out["f"]),
            success=status in _SUCCESS and finite and violation < 1e-6,
            return_status=status,
            iterations=int(stats.get("iter_count", 0)),
            lam_g=np.asarray(out["lam_g"]).ravel(),
            lam_x=np.asarray(out["lam_x"]).ravel(),
            lam_p=np.asarray(out["lam_p"]).ravel()[: len(self.p)],
            violation=violation,
        )

    def best(
        self,
        mode: Mode,
        starts: np.ndarray,
        fixed: dict[int, float] | None = None,
        progress: Progress | None = None,
    ):
        """The best successful solve over ``starts`` (lowest objective), or None."""
        return self._best_and_count(mode, starts, fixed, progress)[0]

    def _best_and_count(
        self,
        mode: Mode,
        starts: np.ndarray,
        fixed: dict[int, float] | None,
        progress: Progress | None,
    ) -> tuple:
        """``(best successful solve or None, number of successful starts)``."""
        best, count = None, 0
        done: dict = {}  # a start given twice is solved once: same input, same IPOPT run
        for i, u0 in enumerate(starts):
            key = np.asarray(u0, dtype=float).tobytes()
            solution = done.get(key)
            if solution is None:
                solution = done[key] = self.solve(mode, u0, fixed)
            if solution.success:
                count += 1
                if best is None or solution.objective < best.objective - 1e-12:
                    best = solution
            if progress is not None:
                progress(mode.name, i + 1, len(starts))
        return best, count

    # -- the stages ----------------------------------------------------------------------
    def is_met(self, solution) -> bool:
        """Targets met and every margin >= 1."""
        if solution is None or not solution.success:
            return False
        miss = solution.slack[2:] if not self.velocity_target else solution.slack
        return bool(
            solution.log_min_margin >= -MARGIN_TOLERANCE and float(np.sum(miss)) <= TARGET_TOLERANCE
        )

    def robust(
        self,
        starts: np.ndarray,
        fixed: dict[int, float] | None = None,
        progress: Progress | None = None,
    ) -> tuple:
        """Stage 1 over all starts; returns ``(best or None, met, successful starts)``."""
        best, count = self._best_and_count(ROBUST, starts, fixed, progress)
        return best, self.is_met(best), count

    def pipeline(
        self,
        starts: np.ndarray,
        fixed: dict[int, float] | None = None,
        progress: Progress | None = None,
    ) -> tuple:
        """Run the stages; returns ``(solution, met, counts)``.

        ``counts`` is ``(starts, successful robust starts)``.  The stage 2
        solution is kept as :attr:`margins_solution`.
        """
        best, met, robust_count = self.robust(starts, fixed, progress)
        self.margins_solution = None
        if met:
            return best, True, (len(starts), robust_count)
        margins = self.margins_solution = self.best(MARGINS_ONLY, starts, fixed, progress)
        t_floor = 0.0 if margins is None else min(0.0, margins.log_min_margin - 1e-9)
        extra = [margins.u] if margins is not None else []
        closest = self.best(closest_mode(t_floor), np.vstack([*extra, *starts]), fixed, progress)
        if closest is None:
            closest = margins or self.solve(MARGINS_ONLY, starts[0], fixed)
            return closest, False, (len(starts), robust_count)
        refine = robust_closest_mode(
            t_floor, float(np.sum(closest.slack[:2])), float(np.sum(closest.slack[2:]))
        )
        refined = self.solve(refine, closest.u, fixed)
        final = refined if refined.success else closest
        if self.is_met(final):  # stage 1 missed it numerically; polish as robust
            polished = self.solve(ROBUST, final.u, fixed)
            return (polished if self.is_met(polished) else final), True, (len(starts), robust_count)
        return final, False, (len(starts), robust_count)


def rank(solution, met: bool) -> tuple:
    """Sort key, larger is better: met first, then less target miss, then more margin."""
    if solution is None:
        return (False, -math.inf, -math.inf)
    return (met, -round(solution.target_miss, 9), solution.log_min_margin)


def solve_integer(solver: Solver, relaxed, met: bool, progress: Progress | None = None):
    """Check the whole bristle counts around a relaxed solution.

    Returns
    -------
    (solution, met, candidates)
        The better neighbour (or the relaxed solution when the count is not free).
    """
    problem = solver.problem
    index = problem.bristle_index
    if index is None:
        return relaxed, met, ()
    path = problem.free_paths[index]
    low = problem.parameter(solver.p, f"{path}.min")
    high = problem.parameter(solver.p, f"{path}.max")
    count = float(problem.evaluate(relaxed.u, solver.p)["x"][index])
    candidates = sorted(
        {
            int(min(max(math.floor(count + 1e-9), low), high)),
            int(min(max(math.ceil(count - 1e-9), low), high)),
        }
    )
    best, best_met = None, False
    for candidate in candidates:
        fixed = {index: problem.to_unit(path, candidate, solver.p)}
        starts = np.vstack([relaxed.u, np.full(problem.n_free, 0.5)])
        solution, ok, _ = solver.pipeline(starts, fixed, progress)
        if best is None or rank(solution, ok) > rank(best, best_met):
            best, best_met = solution, ok
    return best, best_met, tuple(candidates)


#: Multipliers above this (relative to the largest) mark a constraint or bound active.
ACTIVE_MULTIPLIER = 1e-6
#: Newton steps of :func:`continue_solution` and the residual that ends them.
NEWTON_STEPS = 12
NEWTON_TOLERANCE = 1e-11

_KKT_FUNCTIONS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _lagrangian(problem: DesignProblem) -> tuple:
    """``(w, p, lam_g, f, g, L, grad_w L)``: the symbols and Lagrangian of the problem's NLP.

    Built from the solver's oracle, so the same expressions and exact derivatives as
    IPOPT; shared by :func:`kkt_function` and :func:`newton_functions`.
    """
    oracle = problem.solver.oracle()
    w = casadi.SX.sym("w", oracle.size1_in(0))
    p = casadi.SX.sym("p", oracle.size1_in(1))
    lam = casadi.SX.sym("lam_g", oracle.size1_out(1))
    f, g = oracle(w, p)
    lagrangian = f + casadi.dot(lam, g)
    return w, p, lam, f, g, lagrangian, casadi.gradient(lagrangian, w)


def kkt_function(problem: DesignProblem) -> casadi.Function:
    """``(w, p, lam_g) -> (f, g, grad_w L, hess_ww L, jac_w g, grad_p L)`` of the NLP.

    Not used by the sweep itself (its Newton steps use :func:`newton_functions`, the
    same terms on in-place buffers); kept for callers who want the KKT terms of a
    solution, e.g. to check one by hand.

    ``L = f + lam_g' g`` is the Lagrangian of the problem's own NLP (the solver's
    oracle, so the same expressions and exact derivatives as IPOPT), built once.
    """
    if problem not in _KKT_FUNCTIONS:
        w, p, lam, f, g, lagrangian, grad = _lagrangian(problem)
        _KKT_FUNCTIONS[problem] = casadi.Function(
            "brushdesign_kkt",
            [w, p, lam],
            [
                f,
                g,
                grad,
                casadi.jacobian(grad, w),
                casadi.jacobian(g, w),
                casadi.gradient(lagrangian, p),
            ],
        )
    return _KKT_FUNCTIONS[problem]


class _Buffered:
    """A CasADi function of dense vectors evaluated in place on numpy arrays.

    ``Function.buffer`` binds the inputs and outputs to arrays once, so one
    evaluation is one native call without building CasADi matrices (a Newton
    step is a handful of these; through ``Function.__call__`` the conversions
    cost twice the evaluation).
    """

    def __init__(self, function: casadi.Function) -> None:
        self.function = function
        self.inputs = [np.zeros(function.size1_in(i)) for i in range(function.n_in())]
        self.outputs = [np.zeros(function.numel_out(i)) for i in range(function.n_out())]
        self.buffer, self.trigger = function.buffer()
        # (CasADi's type stub asks for a byte size that its binding does not take)
        for i, array in enumerate(self.inputs):
            self.buffer.set_arg(i, memoryview(array))  # type: ignore[call-arg, arg-type]
        for i, array in enumerate(self.outputs):
            self.buffer.set_res(i, memoryview(array))  # type: ignore[call-arg, arg-type]
        self.lock = threading.Lock()

    def __call__(self, *arguments: np.ndarray) -> list[np.ndarray]:
        """The outputs (copies) at the given inputs."""
        with self.lock:
            for array, value in zip(self.inputs, arguments, strict=True):
                array[:] = value
            self.trigger()
            return [array.copy() for array in self.outputs]


_NEWTON_FUNCTIONS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def newton_functions(problem: DesignProblem) -> tuple[_Buffered, _Buffered]:
    """The Newton step's and the parameter gradient's functions of the Lagrangian.

    ``(w, p, lam_g) -> [f; g; grad_w L; vec(hess_ww L); vec(jac_w g)]`` (one dense
    column) and ``(w, p, lam_g) -> grad_p L``, of the same expressions as
    :func:`kkt_function`, built once per problem.
    """
    if problem not in _NEWTON_FUNCTIONS:
        w, p, lam, f, g, lagrangian, grad = _lagrangian(problem)
        step = casadi.vertcat(
            f,
            g,
            grad,
            casadi.vec(casadi.densify(casadi.jacobian(grad, w))),
            casadi.vec(casadi.densify(casadi.jacobian(g, w))),
        )
        _NEWTON_FUNCTIONS[problem] = (
            _Buffered(casadi.Function("brushdesign_newton", [w, p, lam], [step])),
            _Buffered(
                casadi.Function(
                    "brushdesign_lagrangian_p",
                    [w, p, lam],
                    [casadi.densify(casadi.gradient(lagrangian, p))],
                )
            ),
        )
    return _NEWTON_FUNCTIONS[problem]


def continue_solution(solver: Solver, mode: Mode, warm, guess: tuple | None = None):
    """The local optimum of ``warm``'s active set at the solver's parameters, or None.

    ``warm`` is a :class:`~brushdesign.optimize.result.Solution` of the same stage
    at nearby parameters (a neighbouring sweep point).  Its multipliers tell which
    constraints and bounds are active; Newton's method solves the KKT conditions
    with exactly those active (stationarity of the Lagrangian on the free
    variables, the active constraints at their bounds) from its primal and dual
    point, or from ``guess`` (``(w, lam_g)``, e.g. extrapolated from the two
    previous points; it changes where Newton's method starts, not what it
    converges to).  The result is kept only as a strict local optimum with the
    same active set: every inactive constraint and free variable within its
    bounds, every active multiplier of the sign of its bound, the Hessian of the
    Lagrangian positive definite on the active constraints' null space.  None
    otherwise (an active-set change or no convergence): the caller then solves
    afresh.
    """
    from brushdesign.optimize.result import Solution

    problem = solver.problem
    newton, lagrangian_p = newton_functions(problem)
    lbx, ubx, lbg, ubg = solver.bounds(mode, {})
    p_all = np.concatenate([solver.p, mode.weights()])
    scale_g = max(1.0, float(np.max(np.abs(warm.lam_g), initial=0.0)))
    scale_x = max(1.0, float(np.max(np.abs(warm.lam_x), initial=0.0)))
    equal_g = lbg == ubg
    active_g = equal_g | (np.abs(warm.lam_g) > ACTIVE_MULTIPLIER * scale_g)
    upper_g = ~equal_g & (warm.lam_g > 0)
    fixed = (lbx == ubx) | (np.abs(warm.lam_x) > ACTIVE_MULTIPLIER * scale_x)
    upper_x = (lbx != ubx) & (warm.lam_x > 0)
    if guess is None:
        w = np.concatenate([warm.u, [warm.log_min_margin], warm.slack])
        lam = np.where(active_g, warm.lam_g, 0.0)
    else:
        w = np.array(guess[0], dtype=float)
        lam = np.where(active_g, guess[1], 0.0)
    w = np.where(fixed, np.where(upper_x, ubx, lbx), w)
    if np.any(~fixed & ((w < lbx) | (w > ubx))):
        if guess is None:
            return None
        return continue_solution(solver, mode, warm)  # the extrapolation left the box
    target = np.where(upper_g, ubg, lbg)[active_g]
    free = np.flatnonzero(~fixed)
    rows = np.flatnonzero(active_g)
    n_w, n_g = w.size, lbg.size
    k, m = free.size, rows.size
    # layout of the Newton function's output column
    at_g, at_grad = 1, 1 + n_g
    at_hess = at_grad + n_w
    at_jac = at_hess + n_w * n_w
    hess_index = np.ix_(free, free)
    jac_index = np.ix_(rows, free)
    matrix = np.zeros((k + m, k + m))
    steps = 0
    while True:
        (out,) = newton(w, p_all, lam)
        g, grad = out[at_g:at_grad], out[at_grad:at_hess]
        residual = np.concatenate([grad[free], g[rows] - target])
        if not np.all(np.isfinite(residual)):
            return None
        if float(np.max(np.abs(residual), initial=0.0)) <= NEWTON_TOLERANCE:
            break
        if steps == NEWTON_STEPS:
            return None
        hess = out[at_hess:at_jac].reshape(n_w, n_w).T  # column-major
        jac = out[at_jac:].reshape(n_w, n_g).T  # column-major
        jac_a = jac[jac_index]
        matrix[:k, :k] = hess[hess_index]
        matrix[:k, k:] = jac_a.T
        matrix[k:, :k] = jac_a
        try:
            step = np.linalg.solve(matrix, -residual)
        except np.linalg.LinAlgError:
            return None
        w[free] += step[:k]
        lam[rows] += step[k:]
        steps += 1
    f = float(out[0])
    hess = out[at_hess:at_jac].reshape(n_w, n_w).T  # column-major
    jac = out[at_jac:].reshape(n_w, n_g).T
    lam_x = -grad * fixed  # stationarity: grad f + jac' lam_g + lam_x = 0
    tolerance = 1e-9
    inactive = ~active_g
    if (
        np.any((w[free] < lbx[free]) | (w[free] > ubx[free]))
        or np.any(
            (g[inactive] < lbg[inactive] - tolerance) | (g[inactive] > ubg[inactive] + tolerance)
        )
        or np.any(lam[active_g & ~equal_g & upper_g] <= 0.0)
        or np.any(lam[active_g & ~equal_g & ~upper_g] >= 0.0)
        or np.any(lam_x[fixed & (lbx != ubx) & upper_x] <= 0.0)
        or np.any(lam_x[fixed & (lbx != ubx) & ~upper_x] >= 0.0)
    ):
        return None
    reduced = hess[hess_index]
    if m:
        _, singular, vt = np.linalg.svd(jac[jac_index])
        rank = int(np.sum(singular > 1e-12 * max(1.0, float(singular[0]))))
        basis = vt[rank:].T  # the directions along which the active constraints hold
        reduced = basis.T @ reduced @ basis
    if reduced.size and float(np.min(np.linalg.eigvalsh(0.5 * (reduced + reduced.T)))) <= 0.0:
        return None
    n = problem.n_free
    violation = float(
        max(
            np.max(lbg - g, initial=0.0),
            np.max(g - ubg, initial=0.0),
            np.max(lbx - w, initial=0.0),
            np.max(w - ubx, initial=0.0),
        )
    )
    if violation >= 1e-6:
        return None
    (grad_p,) = lagrangian_p(w, p_all, lam)
    return Solution(
        mode=mode.name,
        u=w[:n].copy(),
        log_min_margin=float(w[n]),
        slack=w[n + 1 :].copy(),
        objective=f,
        success=True,
        return_status="Newton_KKT_Converged",
        iterations=steps,
        lam_g=lam,
        lam_x=lam_x,
        lam_p=-grad_p[: len(solver.p)],
        violation=violation,
    )
