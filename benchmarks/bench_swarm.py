"""Swarm coverage: the fused step against the numpy step and a per-robot Python loop.

Both versions do the same work per step with the uniform density: keep the
triangulation of the robots, their mirror images near the walls and a fixed
frame (qhull, shared, only when it must be rebuilt), check every triangle's
orientation, flip the edges that are no longer locally Delaunay, reorder the
fans that changed, every robot's Voronoi cell from the circumcentres around
it, shoelace centroid, coverage law with the forward-only box projection,
motor lag, unicycle arc, contact projection and overlap count over a Verlet
neighbour list (a KD-tree when rebuilt, shared).  The vectorized version is
:class:`brushdesign.swarm.stepper.SwarmStepper`, the body of ``run_swarm``;
the loop version does everything after the library calls triangle by
triangle, edge by edge, robot by robot and pair by pair in Python floats.
The loop is first checked to reproduce the vectorized run over a few steps.

The vectorized step runs twice, side by side on the same start: compiled
(``SwarmStepper(..., fused=True)``, the default: points ahead, coverage law and box
projection, motor lag and arc, contact passes and overlap count in
:mod:`brushdesign.swarm.kernels`; the kept triangulation's repair, the cells'
corners and their uniform moments in one call of
:mod:`brushdesign.swarm.mesh_kernels`) and numpy (``fused=False``: the same
algorithm in whole-array passes); the two are first checked to agree.  qhull, when
the triangulation must be made afresh, and the KD-tree of the neighbour list are
shared by both.

The kernels are compiled once and cached on disk by numba.  The timed runs start
after a first fused step (which loads them); the cost of compiling them from
nothing is measured once, in a fresh interpreter with an empty numba cache, and
printed (``compile_s``), as is the first step of this process (``first_step_s``).

Run: ``python benchmarks/bench_swarm.py`` from the repository root (about two
minutes with the cold compile).  Prints the median over 5 runs of the CPU time and
of the wall time per step, robot-steps per second and the speed-ups over the same
first steps (CPU and wall time), and the real-time factor (simulated seconds per CPU
second, and per wall second, at the controller step) over the first 200 steps (40 at
5000 robots; every run starts from the same start and triangulates it afresh), at
26, 1000 and 5000 robots (no loop at 5000), beside Kilombo's ~1000 robots at ~100x
real time.  The last line is ``RESULT ... met=yes|no`` for the 100x goal at 1000
robots (CPU time, fused step).
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.spatial import Delaunay

from brushdesign.control.diffdrive import DiffDriveLimits
from brushdesign.spec import Design, load_spec
from brushdesign.swarm.stepper import (
    SwarmConfig,
    SwarmStepper,
    contact_neighbours,
    initial_state,
)


def design() -> Design:
    spec = load_spec("specs/toothbrush-diffdrive.yaml").with_values(
        {
            "motor.speed": 10000 * 2 * math.pi / 60,
            "brush.inclination": math.radians(45),
            "brush.length": 0.006,
        }
    )
    return Design.from_spec(spec)


# ---------------------------------------------------------------- vectorized
def vector_step(state, setup):
    """One step of run_swarm's loop body (its cost and distance bookkeeping aside)."""
    axles, headings, sides, collisions = state
    stepper = setup[-1]
    points = stepper.points(axles, headings)
    _, moments = stepper.partition(points)
    axles, headings, sides, _, overlapping = stepper.move(
        axles, headings, sides, points, moments.centroids
    )
    return axles, headings, sides, collisions + overlapping


# ---------------------------------------------------------------- per-robot loop
class LoopCells:
    """CellTracker's algorithm triangle by triangle and edge by edge in Python floats.

    Keeps the triangulation (frame, mirror images, qhull when rebuilt), checks
    every triangle's orientation, makes every edge locally Delaunay by flips
    (one at a time, Lawson's stack), orders the fans by barycentre angle after
    flips, and returns the shoelace centroids of the circumcentre polygons.
    """

    def __init__(self, width, height):
        self.width, self.height = width, height
        self.images = None  # (source, sign x, sign y, shift x, shift y) per point

    def centroids(self, points):
        if self.images is not None:
            augmented = self.place(points)
            changed = self.flip_all(augmented) if self.valid(augmented) else None
            if changed is not None:
                if changed:
                    self.update_fans(augmented, points, changed)
                result = self.polygon_centroids(augmented, points)
                if result is not None:
                    return result
        self.rebuild(points)
        result = self.polygon_centroids(self.place(points), points)
        if result is None:
            raise RuntimeError("a cell leaves the domain: widen the mirror band")
        return result

    def place(self, points):
        return [
            (points[s][0] * gx + hx, points[s][1] * gy + hy) for s, gx, gy, hx, hy in self.images
        ]

    def rebuild(self, points):
        width, height, n = self.width, self.height, len(points)
        band = 2.5 * math.sqrt(width * height / n)
        images = [(i, 1.0, 1.0, 0.0, 0.0) for i in range(n)]
        for wall, (gx, gy, hx, hy) in enumerate(
            (
                (-1.0, 1.0, 0.0, 0.0),
                (-1.0, 1.0, 2 * width, 0.0),
                (1.0, -1.0, 0.0, 0.0),
                (1.0, -1.0, 0.0, 2 * height),
            )
        ):
            for i, (x, y) in enumerate(points):
                if (x, width - x, y, height - y)[wall] < band:
                    images.append((i, gx, gy, hx, hy))
        far = width + height
        images += [
            (0, 0.0, 0.0, hx, hy)
            for hx, hy in (
                (-far, -far),
                (width + far, -far),
                (width + far, height + far),
                (-far, height + far),
            )
        ]
        self.images = images
        augmented = self.place(points)
        triangulation = Delaunay(np.array(augmented))
        self.simplices = triangulation.simplices.tolist()
        self.neighbors = triangulation.neighbors.tolist()
        for triangle, near in zip(self.simplices, self.neighbors, strict=True):
            if cross(augmented, *triangle) < 0:
                triangle[1], triangle[2] = triangle[2], triangle[1]
                near[1], near[2] = near[2], near[1]
        self.flat = 1e-13 * (width + height) ** 2
        self.fans = self.build_fans(augmented, points)

    def valid(self, augmented):
        return all(cross(augmented, *triangle) > self.flat for triangle in self.simplices)

    def flip_all(self, augmented):
        """Lawson flips until every edge is locally Delaunay: corners of flipped edges.

        None when there are too many flips.
        """
        simplices, neighbors = self.simplices, self.neighbors
        stack = [(t, k) for t in range(len(simplices)) for k in range(3) if neighbors[t][k] > t]
        limit = 30 * len(stack)
        flipped = 0
        changed = set()
        while stack:
            t, k = stack.pop()  # an edge of triangle t, whatever t now is
            s = neighbors[t][k]
            if s < 0:
                continue
            if flipped > limit:
                return None
            a, b, c = simplices[t][k], simplices[t][(k + 1) % 3], simplices[t][(k + 2) % 3]
            j = neighbors[s].index(t)
            d = simplices[s][j]
            if not in_circle(augmented, a, b, c, d):
                continue
            ca, ab = neighbors[t][(k + 1) % 3], neighbors[t][(k + 2) % 3]
            bd, dc = neighbors[s][(j + 1) % 3], neighbors[s][(j + 2) % 3]
            simplices[t], neighbors[t] = [a, b, d], [bd, s, ab]
            simplices[s], neighbors[s] = [a, d, c], [dc, ca, t]
            if bd >= 0:
                neighbors[bd][neighbors[bd].index(s)] = t
            if ca >= 0:
                neighbors[ca][neighbors[ca].index(t)] = s
            stack += [(t, 0), (t, 2), (s, 0), (s, 1)]
            flipped += 1
            changed.update((a, b, c, d))
        return changed

    def build_fans(self, augmented, points, owners=None):
        """Each robot's triangles by barycentre angle (only for ``owners`` when given)."""
        n = len(points)
        fans = [[] for _ in range(n)]
        for index, triangle in enumerate(self.simplices):
            for owner in triangle:
                if owner < n and (owners is None or owner in owners):
                    gx = sum(augmented[v][0] for v in triangle) / 3 - points[owner][0]
                    gy = sum(augmented[v][1] for v in triangle) / 3 - points[owner][1]
                    fans[owner].append((math.atan2(gy, gx), index))
        return [[index for _, index in sorted(fan)] for fan in fans]

    def update_fans(self, augmented, points, changed):
        fresh = self.build_fans(augmented, points, changed)
        for owner in changed:
            if owner < len(points):
                self.fans[owner] = fresh[owner]

    def polygon_centroids(self, augmented, points):
        width, height = self.width, self.height
        tolerance = 1e-9 * max(width, height)
        centres = {}
        centroids = []
        for (px, py), fan in zip(points, self.fans, strict=True):
            cell = []
            for index in fan:
                if index not in centres:
                    centres[index] = circumcentre(augmented, *self.simplices[index])
                x, y = centres[index]
                if not (
                    -tolerance <= x <= width + tolerance and -tolerance <= y <= height + tolerance
                ):
                    return None
                cell.append((min(max(x, 0.0), width), min(max(y, 0.0), height)))
            area = sx = sy = 0.0
            for (x0, y0), (x1, y1) in zip(cell, cell[1:] + cell[:1], strict=True):
                x0, y0, x1, y1 = x0 - px, y0 - py, x1 - px, y1 - py
                product = x0 * y1 - x1 * y0
                area += 0.5 * product
                sx += (x0 + x1) * product / 6.0
                sy += (y0 + y1) * product / 6.0
            centroids.append((px + sx / area, py + sy / area))
        return centroids


def cross(augmented, i, j, k):
    (ax, ay), (bx, by), (cx, cy) = augmented[i], augmented[j], augmented[k]
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


def in_circle(augmented, a, b, c, d):
    dx, dy = augmented[d]
    ux, uy = augmented[a][0] - dx, augmented[a][1] - dy
    vx, vy = augmented[b][0] - dx, augmented[b][1] - dy
    wx, wy = augmented[c][0] - dx, augmented[c][1] - dy
    lu, lv, lw = ux * ux + uy * uy, vx * vx + vy * vy, wx * wx + wy * wy
    determinant = ux * (vy * lw - lv * wy) - uy * (vx * lw - lv * wx) + lu * (vx * wy - vy * wx)
    return determinant > 1e-12 * (lu + lv + lw) ** 2


def circumcentre(augmented, i, j, k):
    (ax, ay), (bx, by), (cx, cy) = augmented[i], augmented[j], augmented[k]
    bx, by, cx, cy = bx - ax, by - ay, cx - ax, cy - ay
    d = 2.0 * (bx * cy - by * cx)
    b2, c2 = bx * bx + by * by, cx * cx + cy * cy
    return ax + (cy * b2 - by * c2) / d, ay + (bx * c2 - cx * b2) / d


def loop_project(h, ux, uy, ell, width, cap):
    """The exact box QP of diffdrive.project_sides for one robot."""
    c, s = math.cos(h), math.sin(h)
    J = (
        (0.5 * c + ell * s / width, 0.5 * c - ell * s / width),
        (0.5 * s - ell * c / width, 0.5 * s + ell * c / width),
    )
    det = J[0][0] * J[1][1] - J[0][1] * J[1][0]
    free = ((J[1][1] * ux - J[0][1] * uy) / det, (-J[1][0] * ux + J[0][0] * uy) / det)
    if all(0.0 <= v <= cap for v in free):
        return free
    best, best_cost = None, math.inf
    for fixed in (0, 1):
        for value in (0.0, cap):
            other = 1 - fixed
            rx, ry = ux - J[0][fixed] * value, uy - J[1][fixed] * value
            ox, oy = J[0][other], J[1][other]
            t = min(max((ox * rx + oy * ry) / max(ox * ox + oy * oy, 1e-300), 0.0), cap)
            candidate = [0.0, 0.0]
            candidate[fixed], candidate[other] = value, t
            ex = J[0][0] * candidate[0] + J[0][1] * candidate[1] - ux
            ey = J[1][0] * candidate[0] + J[1][1] * candidate[1] - uy
            if ex * ex + ey * ey < best_cost:
                best, best_cost = tuple(candidate), ex * ex + ey * ey
    return best


def loop_step(state, setup):
    axles, headings, sides, collisions = state
    limits, radius, width, height, dt, ell, tolerance, contact_tolerance, neighbours, cells = setup
    n = len(axles)
    points = [
        (x + ell * math.cos(h), y + ell * math.sin(h))
        for (x, y), h in zip(axles, headings, strict=True)
    ]
    centroids = cells.centroids(points)
    cap, tau, track = limits.side_speed_max, limits.time_constant, limits.track_width
    decay = math.exp(-dt / tau)
    mean_factor = tau / dt * (1 - decay)
    new_axles, new_headings, new_sides = [], [], []
    for i in range(n):
        (px, py), (cx, cy), h = points[i], centroids[i], headings[i]
        ex, ey = cx - px, cy - py
        distance = math.hypot(ex, ey)
        speed = min(distance, cap)
        scale = speed / max(distance, 1e-300)
        ux, uy = ex * scale, ey * scale
        fx, fy = math.cos(h), math.sin(h)
        if ex * fx + ey * fy < 0 and distance > tolerance:
            side = 1.0 if ex * -fy + ey * fx >= 0 else -1.0
            ux, uy = -fy * side * speed, fx * side * speed
        command = loop_project(h, ux, uy, ell, track, cap)
        mean = [command[k] + (sides[i][k] - command[k]) * mean_factor for k in (0, 1)]
        new_sides.append([command[k] + (sides[i][k] - command[k]) * decay for k in (0, 1)])
        v, omega = 0.5 * (mean[0] + mean[1]), (mean[1] - mean[0]) / track
        turn = omega * dt
        chord = v * dt * (math.sin(turn / 2) / (turn / 2) if turn else 1.0)
        middle = h + turn / 2
        new_axles.append(
            [axles[i][0] + chord * math.cos(middle), axles[i][1] + chord * math.sin(middle)]
        )
        new_headings.append((h + turn + math.pi) % (2 * math.pi) - math.pi)
    new_axles = loop_contacts(new_axles, radius, width, height, neighbours)
    limit = (2 * radius - contact_tolerance) ** 2
    overlapping = sum(
        1
        for i, j in neighbours.candidates(np.array(new_axles)).tolist()
        if (new_axles[j][0] - new_axles[i][0]) ** 2 + (new_axles[j][1] - new_axles[i][1]) ** 2
        <= limit
    )
    return new_axles, new_headings, new_sides, collisions + overlapping


def loop_contacts(axles, radius, width, height, neighbours):
    """Contact passes pair by pair over the same neighbour list (a KD-tree when rebuilt)."""

    def clamp(p):
        return [min(max(p[0], radius), width - radius), min(max(p[1], radius), height - radius)]

    axles = [clamp(p) for p in axles]
    limit = (2 * radius * (1 - 1e-12)) ** 2
    for _ in range(50):
        shift = [[0.0, 0.0] for _ in axles]
        touching = False
        for i, j in neighbours.candidates(np.array(axles)).tolist():
            dx, dy = axles[j][0] - axles[i][0], axles[j][1] - axles[i][1]
            if dx * dx + dy * dy > limit:
                continue
            distance = math.hypot(dx, dy)
            ux, uy = (dx / distance, dy / distance) if distance > 0 else (1.0, 0.0)
            push = 0.5 * (2 * radius - distance) * (1 + 1e-9)
            shift[i][0] -= push * ux
            shift[i][1] -= push * uy
            shift[j][0] += push * ux
            shift[j][1] += push * uy
            touching = True
        if not touching:
            break
        axles = [clamp([p[0] + s[0], p[1] + s[1]]) for p, s in zip(axles, shift, strict=True)]
    return axles


# ---------------------------------------------------------------- timing
def timed(step, state, setup, steps):
    """CPU time of ``steps`` steps [s] and the end state."""
    started = time.process_time()
    for _ in range(steps):
        state = step(state, setup)
    return time.process_time() - started, state


def timed_both(step, state, setup, steps):
    """``(CPU time, wall time)`` of ``steps`` steps [s]."""
    cpu, wall = time.process_time(), time.perf_counter()
    for _ in range(steps):
        state = step(state, setup)
    return time.process_time() - cpu, time.perf_counter() - wall


class Case:
    """Start state and fresh per-run setups (stepper, neighbour list) of one benchmark size."""

    def __init__(self, the_design, robots, width, height):
        self.limits = DiffDriveLimits.from_design(the_design)
        self.radius = the_design.spec.robot.body_radius
        self.config = SwarmConfig(robots=robots, width=width, height=height, seed=1)
        self.dt = the_design.spec.control.step
        self.lookahead = min(0.5 * self.limits.track_width, 0.75 * self.radius)
        self.axles, self.headings = initial_state(self.config, self.radius)

    def vector(self, fused=True):
        stepper = SwarmStepper(
            self.config, self.limits, self.radius, self.lookahead, self.dt, fused=fused
        )
        return (self.axles, self.headings, np.zeros((self.config.robots, 2)), 0), (stepper,)

    def numpy(self):
        return self.vector(fused=False)

    def loop(self):
        config = self.config
        setup = (
            self.limits,
            self.radius,
            config.width,
            config.height,
            self.dt,
            self.lookahead,
            config.centroid_tolerance,
            config.contact_tolerance,
            contact_neighbours(self.radius),
            LoopCells(config.width, config.height),
        )
        state = (
            self.axles.tolist(),
            self.headings.tolist(),
            np.zeros((config.robots, 2)).tolist(),
            0,
        )
        return state, setup


def median_times(step, fresh, steps, repeats):
    """Median ``(CPU, wall)`` times of ``repeats`` runs, each from the start, fresh setup."""
    runs = [timed_both(step, *fresh(), steps) for _ in range(repeats)]
    return (statistics.median(cpu for cpu, _ in runs), statistics.median(wall for _, wall in runs))


def case(the_design, robots, width, height, steps, loop_steps, repeats=5):
    """Agreement checks, then the speed-ups over the same first steps and the real time.

    Returns ``(real time CPU, real time wall, fused over numpy CPU, fused over numpy wall)``
    of the fused step over ``steps`` steps.  ``loop_steps = 0``: no per-robot loop.
    """
    run = Case(the_design, robots, width, height)
    check = min(loop_steps, 20) or 10
    vector_start, vector_setup = run.vector()
    _, vector_state = timed(vector_step, vector_start, vector_setup, check)
    tracker = vector_setup[0].tracker
    _, numpy_state = timed(vector_step, *run.numpy(), check)
    fused_agreement = max(
        np.max(np.abs(np.asarray(a) - b))
        for a, b in zip(vector_state[:3], numpy_state[:3], strict=True)
    )
    if not fused_agreement <= 1e-12 or vector_state[3] != numpy_state[3]:
        raise RuntimeError(f"fused and numpy steps differ by {fused_agreement:g}")
    print(
        f"{robots:5d} robots, {width:g} m x {height:g} m; fused and numpy steps agree to "
        f"{fused_agreement:.1e} after {check} steps ({tracker.rebuilds} triangulation, "
        f"{tracker.flips} flips)"
    )
    if loop_steps:
        _, loop_state = timed(loop_step, *run.loop(), check)
        agreement = np.max(np.abs(vector_state[0] - np.array(loop_state[0])))
        if not agreement < 1e-9 or vector_state[3] != loop_state[3]:
            raise RuntimeError(f"loop and vectorized runs differ by {agreement:g} m")
        vector_time, vector_wall = median_times(vector_step, run.vector, loop_steps, repeats)
        loop_time, loop_wall = median_times(loop_step, run.loop, loop_steps, repeats)
        vector_rate = robots * loop_steps / vector_time
        loop_rate = robots * loop_steps / loop_time
        print(
            f"      first {loop_steps} steps: fused {vector_rate:10.4g} robot-steps/s "
            f"({vector_time / loop_steps * 1e3:.3g} ms/step), loop {loop_rate:10.4g} "
            f"robot-steps/s ({loop_time / loop_steps * 1e3:.3g} ms/step); loop agrees to "
            f"{agreement:.1e} m; speed-up {vector_rate / loop_rate:.1f}x (CPU), "
            f"{loop_wall / vector_wall:.1f}x (wall)"
        )
    run_time, run_wall = median_times(vector_step, run.vector, steps, repeats)
    numpy_time, numpy_wall = median_times(vector_step, run.numpy, steps, repeats)
    real_time = steps * run.dt / run_time
    print(
        f"      first {steps} steps: fused {run_time / steps * 1e3:.3g} ms/step CPU, "
        f"{run_wall / steps * 1e3:.3g} ms/step wall; numpy {numpy_time / steps * 1e3:.3g} "
        f"ms/step CPU, {numpy_wall / steps * 1e3:.3g} ms/step wall; fused over numpy "
        f"{numpy_time / run_time:.2f}x (CPU), {numpy_wall / run_wall:.2f}x (wall); "
        f"real time x{real_time:.3g} (CPU), x{steps * run.dt / run_wall:.3g} (wall) at "
        f"dt = {run.dt:g} s"
    )
    return real_time, steps * run.dt / run_wall, numpy_time / run_time, numpy_wall / run_wall


#: The first fused steps of 26 robots (a fresh triangulation, then a repair): every
#: kernel a run calls, compiled on first use.
_FIRST_STEPS = """
import sys
import time
sys.path.insert(0, "benchmarks")
from bench_swarm import Case, design, vector_step
state, setup = Case(design(), 26, 1.2, 0.8).vector()
started = time.perf_counter()
for _ in range(3):
    state = vector_step(state, setup)
print(time.perf_counter() - started)
"""


def cold_compile_seconds() -> float:
    """Wall time of the first fused steps in a fresh interpreter with an empty numba cache."""
    root = Path(__file__).resolve().parents[1]
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache, "PYTHONPATH": str(root)}
        run = subprocess.run(
            [sys.executable, "-c", _FIRST_STEPS],
            capture_output=True,
            text=True,
            cwd=root,
            env=env,
            check=True,
        )
    return float(run.stdout.split()[-1])


def first_step_seconds(the_design) -> float:
    """Wall time of this process's first fused steps (numba loads the cached kernels)."""
    state, setup = Case(the_design, 26, 1.2, 0.8).vector()
    started = time.perf_counter()
    for _ in range(3):
        state = vector_step(state, setup)
    return time.perf_counter() - started


def main() -> None:
    the_design = design()
    first_step = first_step_seconds(the_design)
    compile_time = cold_compile_seconds()
    print(
        f"median CPU and wall time of 5 runs each; {os.cpu_count()} CPUs, load average "
        f"{os.getloadavg()[0]:.2f}; numba kernels: {compile_time:.1f} s to compile from "
        f"nothing (fresh interpreter, empty cache), first step of this process "
        f"{first_step:.2f} s (cache load); neither is in the timed runs"
    )
    small, _, _, _ = case(the_design, 26, 1.2, 0.8, steps=2000, loop_steps=200)
    real_time, real_wall, speedup, speedup_wall = case(
        the_design, 1000, 8.0, 6.0, steps=200, loop_steps=20
    )
    large, large_wall, _, _ = case(the_design, 5000, 20.0, 12.0, steps=40, loop_steps=0, repeats=3)
    print(
        f"Kilombo (Kilobot simulator): ~1000 robots at ~100x real time; here 1000 robots "
        f"run at {real_time:.3g}x real time with a Voronoi partition every 50 ms step "
        f"(Kilombo simulates local messaging, no global geometry)."
    )
    print(
        f"RESULT swarm_26_realtime_cpu={small:.4g} swarm_1000_realtime_cpu={real_time:.4g} "
        f"swarm_1000_realtime_wall={real_wall:.4g} swarm_1000_fused_over_numpy_cpu={speedup:.3g} "
        f"swarm_1000_fused_over_numpy_wall={speedup_wall:.3g} "
        f"swarm_5000_realtime_cpu={large:.4g} swarm_5000_realtime_wall={large_wall:.4g} "
        f"compile_s={compile_time:.3g} first_step_s={first_step:.3g} "
        f"goal_1000=100 met={'yes' if real_time >= 100 else 'no'}"
    )


if __name__ == "__main__":
    main()
