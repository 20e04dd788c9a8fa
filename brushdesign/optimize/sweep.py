"""Sweeps: re-solve a spec over a grid of spec values with the already built solver.

A sweep axis is ``PATH=START:STOP:COUNT`` (``target.velocity=1cm/s:8cm/s:15``);
the end points are read with the spec's own units and checks (through
:func:`brushdesign.spec.parse_spec`), the values are spaced linearly in SI.
Points of one structure share one CasADi solver
(:func:`~brushdesign.optimize.get_problem`).

Sweeps reuse work.  The first point of a chunk, and every point where the
cheap path cannot decide, runs the robust stage from every start, as an
independent :func:`~brushdesign.optimize.optimize_spec` does (the full staged
solve where it does not meet the targets).  Every distinct local optimum the
starts reach becomes a *branch*.  At the next point each branch is continued
by Newton's method on the KKT conditions of its own active set
(:func:`~brushdesign.optimize.solve.continue_solution`, a few linear solves
instead of an IPOPT run, started from the straight-line extrapolation of the
branch's last two points), and the best branch is the point, as the best start
is for an independent solve; so a second local optimum that overtakes the
first is followed too.  Where any branch changes its active set (a constraint
enters or leaves, or Newton's method does not converge to a strict local
optimum), it is carried by a warm IPOPT solve and the starts run again at that
point, since they may now reach another local optimum; where the best branch
does not meet the targets or the exact hole rule, the point gets the full
solve.  What the continuation cannot see is a local optimum that appears
without any tracked branch changing its active set and that a start would
reach: then the sweep keeps the best tracked one.  The tests and
``benchmarks/bench_sweep.py`` compare against independent solves.  Warm starts
apply to specs whose NLP is the exact-layout one without a free bristle count;
other specs get the full solve at every point.

The grid is cut into chunks of :data:`CHUNK` points (each begins with a full
solve), run in order here or on a Dask cluster
(:func:`brushdesign.parallel.map_chunks`) with the same result.
"""

from __future__ import annotations

import csv
import io
import itertools
import threading
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from brushdesign.errors import InputError, SpecError, TipOverError
from brushdesign.formats.sweep import sweep_document
from brushdesign.optimize import explain
from brushdesign.optimize.optimizer import _values, exact_violations, fixed_margins, optimize_spec
from brushdesign.optimize.problem import DesignProblem, get_problem
from brushdesign.optimize.result import Solution
from brushdesign.optimize.solve import (
    DEFAULT_STARTS,
    ROBUST,
    Solver,
    continue_solution,
    starting_points,
)
from brushdesign.physics.evaluate import evaluate, resonance_tolerance
from brushdesign.spec import Design, Spec, parse_spec
from brushdesign.spec.loader import check_value

#: Largest number of grid points in one sweep.
MAX_POINTS = 2000


@dataclass(frozen=True)
class Axis:
    """One sweep axis: a dotted spec path and its values (SI)."""

    path: str
    values: tuple[float, ...]


def parse_axis(spec: Spec, text: str) -> Axis:
    """Read ``PATH=START:STOP:COUNT`` against a spec.

    Raises
    ------
    InputError
        Naming ``--vary`` and what is wrong (format, count, units, range).
    """
    path, sep, rest = text.partition("=")
    parts = rest.split(":")
    if not sep or not path.strip() or len(parts) != 3:
        raise InputError(f"--vary: expected PATH=START:STOP:COUNT, got {text!r}")
    path = path.strip()
    try:
        if len(parts[2].strip()) > 30:  # int() of thousands of digits is refused or slow
            raise ValueError
        count = int(parts[2])
    except ValueError:
        raise InputError(
            f"--vary {path}: COUNT must be a whole number, got {parts[2][:40]!r}"
        ) from None
    if not 1 <= count <= MAX_POINTS:
        raise InputError(f"--vary {path}: COUNT must be between 1 and {MAX_POINTS}")
    ends = []
    for raw in parts[:2]:
        try:
            parsed = parse_spec(spec.text, source=f"--vary {path}", overrides={path: raw.strip()})
            ends.append(float(parsed.get(path)))  # type: ignore[arg-type]
        except SpecError as exc:
            raise InputError(f"--vary {path}: {exc.message}") from None
        except (AttributeError, TypeError, ValueError):
            raise InputError(f"--vary {path}: not a single number of the spec") from None
    values = [float(v) for v in np.linspace(ends[0], ends[1], count)]
    for i, value in enumerate(values):  # the same checks as the spec: whole numbers, range
        try:
            values[i] = float(check_value(path, value, source=f"--vary {path}"))
        except SpecError as exc:
            raise InputError(
                f"--vary {path}: grid value {i + 1} of {count}: {exc.message}"
            ) from None
    return Axis(path, tuple(values))


@dataclass(frozen=True)
class SweepPoint:
    """One optimized grid point."""

    settings: dict
    status: str
    design: dict
    velocity_m_s: float | None
    min_margin: float | None
    min_margin_name: str
    binding: tuple[str, ...]
    #: solved from the neighbour's solution (not part of the CSV and JSON rows)
    warm: bool = False

    def row(self) -> dict:
        """A flat dict for CSV and JSON."""
        return {
            **self.settings,
            "status": self.status,
            **self.design,
            "velocity_m_s": self.velocity_m_s,
            "min_margin": self.min_margin,
            "min_margin_name": self.min_margin_name,
            "binding": ";".join(self.binding),
        }


def grid_settings(axes: list[Axis]) -> list[dict]:
    """Every grid point as ``{path: value}``, in sweep order (last axis fastest)."""
    total = int(np.prod([len(a.values) for a in axes]))
    if total > MAX_POINTS:
        raise InputError(f"--vary: {total} grid points, more than {MAX_POINTS}")
    return [
        {a.path: value for a, value in zip(axes, combo, strict=True)}
        for combo in itertools.product(*(a.values for a in axes))
    ]


#: Grid points per chunk of work.  Each chunk starts with a full solve and warm-starts
#: the rest; the chunks are the same whether they run here or on Dask, so are the results.
CHUNK = 100

_SOLVE_LOCK = threading.Lock()  # the cached CasADi solvers are not safe across threads


def run_sweep(
    spec: Spec,
    axes: list[Axis],
    starts: int = DEFAULT_STARTS,
    progress: Callable[[int, int], None] | None = None,
    warm: bool = True,
    workers: int | None = None,
    scheduler: str | None = None,
    processes: bool = True,
) -> list[SweepPoint]:
    """Optimize the spec at every point of the grid (infeasible points are marked).

    Parameters
    ----------
    spec : Spec
    axes : list of Axis
    starts : int                   multi-start points of a full solve
    progress : callable, optional  ``progress(done, total)``
    warm : bool                    warm-start from the neighbour (see the module notes);
                                   False: an independent full solve at every point
    workers, scheduler, processes : where the chunks of :data:`CHUNK` points run
                                   (:func:`brushdesign.parallel.map_chunks`)
    """
    settings_list = grid_settings(axes)
    chunks = [settings_list[i : i + CHUNK] for i in range(0, len(settings_list), CHUNK)]
    if workers is None and scheduler is None:
        points: list[SweepPoint] = []
        for chunk in chunks:

            def chunk_progress(done: int, _total: int, offset: int = len(points)) -> None:
                if progress is not None:
                    progress(offset + done, len(settings_list))

            points += solve_points(spec, chunk, starts, chunk_progress, warm)
        return points
    from brushdesign.parallel import map_chunks

    jobs = [(spec, chunk, starts, warm) for chunk in chunks]
    parts = map_chunks(_solve_job, jobs, workers=workers, scheduler=scheduler, processes=processes)
    if progress is not None:
        progress(len(settings_list), len(settings_list))
    return [point for part in parts for point in part]


def _solve_job(job: tuple) -> list[SweepPoint]:
    spec, chunk, starts, warm = job
    return solve_points(spec, chunk, starts, None, warm)


def solve_points(
    spec: Spec,
    settings_list: list[dict],
    starts: int = DEFAULT_STARTS,
    progress: Callable[[int, int], None] | None = None,
    warm: bool = True,
) -> list[SweepPoint]:
    """:func:`run_sweep` over an explicit list of settings (one chunk of a sweep)."""
    with _SOLVE_LOCK:
        return _solve_points(spec, settings_list, starts, progress, warm)


def _solve_points(
    spec: Spec,
    settings_list: list[dict],
    starts: int,
    progress: Callable[[int, int], None] | None,
    warm: bool,
) -> list[SweepPoint]:
    points: list[SweepPoint] = []
    branches: list = []
    trail = _Trail()
    total = len(settings_list)
    for done, settings in enumerate(settings_list, start=1):
        try:
            point_spec = spec.with_values(settings)
        except SpecError as exc:
            raise InputError(f"--vary: {exc}") from None
        point = None
        carried: list = []
        if warm and branches:
            point, carried = _warm_point(point_spec, settings, branches, trail)
        if point is None:
            point, branches = _full_point(point_spec, settings, starts, warm, carried)
        else:
            branches = carried
        if warm and branches:
            trail.advance(branches, get_problem(point_spec).parameter_values(point_spec))
        points.append(point)
        if progress is not None:
            progress(done, total)
    return points


def _full_point(
    point_spec: Spec, settings: dict, starts: int, warm: bool, carried: list | None = None
) -> tuple:
    """``(point, branches)``: the multi-start solve of one point.

    For a warm-capable problem the robust stage runs here, start by start as in
    :func:`~brushdesign.optimize.optimize_spec` (the same solves); every distinct
    local optimum the starts reached, and those ``carried`` from the neighbour,
    become the branches for the next point, and the best of them (the starts'
    first) is the point when it meets the targets.  Otherwise (or with ``warm``
    off) the point is a full :func:`~brushdesign.optimize.optimize_spec` (staged
    search) and there are no branches.
    """
    problem = get_problem(point_spec)
    if warm and _warm_capable(problem):
        solver = _solver(problem, point_spec)
        solutions = [solver.solve(ROBUST, u0) for u0 in starting_points(problem.n_free, starts)]
        branches = _distinct([s for s in solutions if s.success] + list(carried or []))
        best = _best(branches)
        if best is not None and solver.is_met(best):
            point = _point_from(point_spec, settings, solver, best, warm=False)
            if point is not None:
                return point, branches
    try:
        result = optimize_spec(point_spec, starts=starts, explain_infeasible=False)
    except TipOverError as exc:
        # the closest design of this point would throw the body over: no design here
        return SweepPoint(
            settings=settings,
            status="infeasible",
            design={},
            velocity_m_s=None,
            min_margin=None,
            min_margin_name="tip_over",
            binding=(exc.path or "motor.speed",),
        ), []
    smallest = min(result.margins, key=lambda name: result.margins[name])
    return SweepPoint(
        settings=settings,
        status=result.status,
        design={k: v for k, v in result.predicted.design.items()},
        velocity_m_s=result.velocity,
        min_margin=result.margins[smallest],
        min_margin_name=smallest,
        binding=result.binding_names,
    ), []


def _warm_capable(problem: DesignProblem) -> bool:
    return problem.exact_layout and problem.bristle_index is None


def _solver(problem: DesignProblem, point_spec: Spec) -> Solver:
    p = problem.parameter_values(point_spec)
    return Solver(problem, p, point_spec.target.resonance, float(resonance_tolerance(point_spec)))


def _distinct(solutions: list) -> list:
    """The solutions in order, each local optimum once (``u`` and ``t`` within 1e-6)."""
    out: list = []
    for solution in solutions:
        if not any(
            np.max(np.abs(solution.u - kept.u)) < 1e-6
            and abs(solution.log_min_margin - kept.log_min_margin) < 1e-6
            for kept in out
        ):
            out.append(solution)
    return out


def _best(solutions: list):
    """The lowest objective, the first of equal ones (as :meth:`Solver.best` chooses)."""
    best = None
    for solution in solutions:
        if best is None or solution.objective < best.objective - 1e-12:
            best = solution
    return best


class _Trail:
    """Where the branches were at the last two points, for a secant prediction.

    ``p`` is the parameter vector of the current branches, ``p_before`` that of
    the point before; ``before`` pairs a current branch with its solution there
    (when it was continued from it).  The prediction only moves Newton's
    starting point.
    """

    def __init__(self) -> None:
        self.p: np.ndarray | None = None
        self.p_before: np.ndarray | None = None
        self.before: dict[int, tuple[Solution, Solution]] = {}
        self.continued: list[tuple[Solution, Solution]] = []

    def record(self, solution: Solution, previous: Solution) -> None:
        """``solution`` was continued from ``previous`` at the point being solved."""
        self.continued.append((solution, previous))

    def advance(self, branches: list, p: np.ndarray) -> None:
        """The branches of the point just solved (at ``p``) become the current ones."""
        self.p_before, self.p = self.p, p
        live = {id(branch) for branch in branches}
        # the pairs hold their solutions, so an id here is never a recycled one
        self.before = {id(s): (s, prev) for s, prev in self.continued if id(s) in live}
        self.continued = []

    def guess(self, branch, p: np.ndarray) -> tuple | None:
        """``(w, lam_g)`` extrapolated to ``p`` along the branch, or None.

        Only along a straight line of parameters (the step from the point before
        to the current one, scaled), as on one sweep axis.
        """
        pair = self.before.get(id(branch))
        if pair is None or pair[0] is not branch or self.p is None or self.p_before is None:
            return None
        previous = pair[1]
        step, ahead = self.p - self.p_before, p - self.p
        size = float(step @ step)
        if size == 0.0:
            return None
        ratio = float(ahead @ step) / size
        if not 0.0 < ratio <= 2.0 or np.max(np.abs(ahead - ratio * step)) > 1e-12 * max(
            1.0, float(np.max(np.abs(ahead)))
        ):
            return None
        w = _primal(branch)
        w = w + ratio * (w - _primal(previous))
        lam = branch.lam_g + ratio * (branch.lam_g - previous.lam_g)
        return w, lam


def _primal(solution) -> np.ndarray:
    return np.concatenate([solution.u, [solution.log_min_margin], solution.slack])


def _warm_point(point_spec: Spec, settings: dict, branches: list, trail: _Trail) -> tuple:
    """``(point or None, branches carried here)`` by continuing every branch.

    Each branch (a local optimum reached by the multi-start or carried along) is
    continued to this point by :func:`~brushdesign.optimize.solve.continue_solution`
    (its active set kept; Newton's method started from the secant prediction of
    the last two points where there is one); the best of them is the point, as
    the best of the starts is for an independent solve.  A branch whose active
    set changes is carried by a warm IPOPT solve instead, and then the point is
    not taken from the branches (None): the caller runs the multi-start here too,
    since the starts may now reach another local optimum.  (Running them only
    where the best branch changes is not enough: on a coarser grid of the
    differential drive a second-best branch's change is where the starts find the
    optimum that overtakes the best one a few points later.)
    """
    problem = get_problem(point_spec)
    if not _warm_capable(problem):
        return None, []
    solver = _solver(problem, point_spec)
    continued, changed = [], False
    for branch in branches:
        guess = trail.guess(branch, solver.p)
        solution = continue_solution(solver, ROBUST, branch, guess)
        if solution is None and guess is not None:
            solution = continue_solution(solver, ROBUST, branch)
        if solution is None:
            changed = True
            solution = solver.solve(ROBUST, branch.u, warm=branch, warm_methods=("ipopt",))
            if not solution.success:
                continue
        else:
            trail.record(solution, branch)
        continued.append(solution)
    continued = _distinct(continued)
    best = _best(continued)
    if changed or best is None or not solver.is_met(best):
        return None, continued
    point = _point_from(point_spec, settings, solver, best, warm=True)
    return point, continued


def _point_from(point_spec: Spec, settings: dict, solver: Solver, solution, warm: bool):
    """The sweep point of a robust solution that meets the targets (None if not buildable).

    The design, margins and binding constraints are made as
    :func:`~brushdesign.optimize.optimize_spec` makes them for such a solution.
    """
    problem, p = solver.problem, solver.p
    values = _values(problem, p, solution.u)
    fixed_spec = point_spec.with_values(values)
    try:
        performance = evaluate(Design.from_spec(fixed_spec))
    except TipOverError:
        return None
    if exact_violations(fixed_spec):
        return None
    ranges = {path: (r.min, r.max) for path, r in point_spec.free_variables().items()}
    margins = fixed_margins(fixed_spec, performance, ranges, problem.exact_layout)
    binding = explain.bindings(
        problem,
        p,
        solution,
        met=True,
        resonance=solver.resonance,
        tolerance=solver.tolerance,
        multipliers=solution,
    )
    smallest = min(margins, key=lambda name: margins[name])
    return SweepPoint(
        settings=settings,
        status="optimal",
        design=dict(performance.design),
        velocity_m_s=performance.velocity_m_s,
        min_margin=margins[smallest],
        min_margin_name=smallest,
        binding=tuple(b.name for b in binding),
        warm=warm,
    )


def sweep_csv(points: list[SweepPoint]) -> str:
    """The sweep as CSV text (one row per point)."""
    rows = [p.row() for p in points]
    columns: list[str] = []
    for row in rows:
        columns += [k for k in row if k not in columns]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})
    return buffer.getvalue()


def sweep_json(spec: Spec, axes: list[Axis], points: list[SweepPoint]) -> dict:
    """The sweep as one JSON object."""
    return sweep_document(
        name=spec.name,
        axes=[(a.path, a.values) for a in axes],
        points=[p.row() for p in points],
    )
