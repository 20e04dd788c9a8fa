"""Swarm coverage: vectorized steps against a plain per-robot Python loop, same run.

Both versions do the same work per step with the uniform density: mirror the
robots near the walls, one Delaunay triangulation (qhull, shared), every
robot's Voronoi cell from the circumcentres around it, shoelace centroid,
coverage law with the forward-only box projection, motor lag, unicycle arc,
and contact projection (one KD-tree per contact pass).  The loop version
does everything after the library calls robot by robot in Python floats.
The loop is first checked to reproduce the vectorized run over a few steps.

Run: ``python benchmarks/bench_swarm.py`` from the repository root (about 20 s).  Prints
robot-steps per second, the speed-up, and the real-time factor (simulated
seconds per wall second at the controller step) at 26 and 1000 robots, beside
Kilombo's ~1000 robots at ~100x real time.
"""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.spatial import Delaunay, cKDTree

from brushdesign.control.coverage import UniformDensity, cell_moments, voronoi_cells
from brushdesign.control.diffdrive import DiffDriveLimits
from brushdesign.control.swarm import (
    SwarmConfig,
    advance,
    coverage_commands,
    initial_state,
    points_ahead,
    resolve_contacts,
)
from brushdesign.spec import Design, load_spec


def design() -> Design:
    spec = load_spec("specs/toothbrush-diffdrive.yaml").with_values({
        "motor.speed": 10000 * 2 * math.pi / 60, "brush.inclination": math.radians(45),
        "brush.length": 0.006})
    return Design.from_spec(spec)


# ---------------------------------------------------------------- vectorized
def vector_step(state, setup):
    axles, headings, sides = state
    limits, radius, width, height, dt, lookahead, tolerance = setup
    points = points_ahead(axles, headings, lookahead)
    moments = cell_moments(voronoi_cells(points, width, height), UniformDensity())
    commands = coverage_commands(points, headings, moments.centroids, limits, 1.0, lookahead,
                                 tolerance)
    axles, headings, sides = advance(axles, headings, sides, commands, limits, dt)
    axles, _ = resolve_contacts(axles, radius, width, height)
    return axles, headings, sides


# ---------------------------------------------------------------- per-robot loop
def loop_cells(points, width, height):
    n = len(points)
    band = 2.5 * math.sqrt(width * height / n)
    augmented = [tuple(p) for p in points]
    for x, y in points:
        for distance, image in ((x, (-x, y)), (width - x, (2 * width - x, y)),
                                (y, (x, -y)), (height - y, (x, 2 * height - y))):
            if distance < band:
                augmented.append(image)
    triangles = Delaunay(np.array(augmented)).simplices.tolist()
    corners = [[] for _ in range(n)]
    for i, j, k in triangles:
        (ax, ay), (bx, by), (cx, cy) = augmented[i], augmented[j], augmented[k]
        bx, by, cx, cy = bx - ax, by - ay, cx - ax, cy - ay
        d = 2.0 * (bx * cy - by * cx)
        b2, c2 = bx * bx + by * by, cx * cx + cy * cy
        centre = (ax + (cy * b2 - by * c2) / d, ay + (bx * c2 - cx * b2) / d)
        for owner in (i, j, k):
            if owner < n:
                corners[owner].append(centre)
    centroids = []
    for (px, py), cell in zip(points, corners, strict=True):
        cell = sorted(((min(max(x, 0.0), width), min(max(y, 0.0), height)) for x, y in cell),
                      key=lambda c, px=px, py=py: math.atan2(c[1] - py, c[0] - px))
        area = sx = sy = 0.0
        for (x0, y0), (x1, y1) in zip(cell, cell[1:] + cell[:1], strict=True):
            x0, y0, x1, y1 = x0 - px, y0 - py, x1 - px, y1 - py
            cross = x0 * y1 - x1 * y0
            area += 0.5 * cross
            sx += (x0 + x1) * cross / 6.0
            sy += (y0 + y1) * cross / 6.0
        centroids.append((px + sx / area, py + sy / area))
    return centroids


def loop_project(h, ux, uy, ell, width, cap):
    """The exact box QP of diffdrive.project_sides for one robot."""
    c, s = math.cos(h), math.sin(h)
    J = ((0.5 * c + ell * s / width, 0.5 * c - ell * s / width),
         (0.5 * s - ell * c / width, 0.5 * s + ell * c / width))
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
    axles, headings, sides = state
    limits, radius, width, height, dt, ell, tolerance = setup
    n = len(axles)
    points = [(x + ell * math.cos(h), y + ell * math.sin(h))
              for (x, y), h in zip(axles, headings, strict=True)]
    centroids = loop_cells(points, width, height)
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
        new_axles.append([axles[i][0] + chord * math.cos(middle),
                          axles[i][1] + chord * math.sin(middle)])
        new_headings.append((h + turn + math.pi) % (2 * math.pi) - math.pi)
    return loop_contacts(new_axles, radius, width, height), new_headings, new_sides


def loop_contacts(axles, radius, width, height):
    def clamp(p):
        return [min(max(p[0], radius), width - radius), min(max(p[1], radius), height - radius)]

    axles = [clamp(p) for p in axles]
    for _ in range(50):
        tree = cKDTree(np.array(axles))
        shift = [[0.0, 0.0] for _ in axles]
        touching = False
        for i, neighbours in enumerate(tree.query_ball_point(axles, 2 * radius * (1 - 1e-12))):
            for j in neighbours:
                if j <= i:
                    continue
                dx, dy = axles[j][0] - axles[i][0], axles[j][1] - axles[i][1]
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
    started = time.perf_counter()
    for _ in range(steps):
        state = step(state, setup)
    return time.perf_counter() - started, state


def case(the_design, robots, width, height, vector_steps, loop_steps):
    limits = DiffDriveLimits.from_design(the_design)
    radius = the_design.spec.robot.body_radius
    config = SwarmConfig(robots=robots, width=width, height=height, seed=1)
    dt = the_design.spec.control.step
    lookahead = min(0.5 * limits.track_width, 0.75 * radius)
    setup = (limits, radius, width, height, dt, lookahead, config.centroid_tolerance)
    axles, headings = initial_state(config, radius)
    start = (axles, headings, np.zeros((robots, 2)))
    check = min(loop_steps, 5)
    _, vector_state = timed(vector_step, start, setup, check)
    _, loop_state = timed(loop_step, (axles.tolist(), headings.tolist(),
                                      np.zeros((robots, 2)).tolist()), setup, check)
    agreement = np.max(np.abs(vector_state[0] - np.array(loop_state[0])))
    vector_time, _ = timed(vector_step, start, setup, vector_steps)
    loop_time, _ = timed(loop_step, (axles.tolist(), headings.tolist(),
                                     np.zeros((robots, 2)).tolist()), setup, loop_steps)
    vector_rate = robots * vector_steps / vector_time
    loop_rate = robots * loop_steps / loop_time
    real_time = vector_steps * dt / vector_time
    print(f"{robots:5d} robots, {width:g} m x {height:g} m: vectorized "
          f"{vector_rate:10.4g} robot-steps/s ({vector_time / vector_steps * 1e3:.3g} ms/step), "
          f"loop {loop_rate:10.4g} robot-steps/s; speed-up {vector_rate / loop_rate:5.1f}x; "
          f"real time x{real_time:.3g} at dt = {dt:g} s; loop agrees to {agreement:.1e} m "
          f"after {check} steps")
    return real_time


def main() -> None:
    the_design = design()
    case(the_design, 26, 1.2, 0.8, vector_steps=2000, loop_steps=200)
    real_time = case(the_design, 1000, 8.0, 6.0, vector_steps=200, loop_steps=20)
    print(f"Kilombo (Kilobot simulator): ~1000 robots at ~100x real time; here 1000 robots "
          f"run at {real_time:.3g}x real time with a Voronoi partition every 50 ms step "
          f"(Kilombo simulates local messaging, no global geometry).")


if __name__ == "__main__":
    main()
