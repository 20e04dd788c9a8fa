"""Figures of the tracking experiment and the swarm coverage run."""

from __future__ import annotations

import math
from collections import Counter

import plotly.graph_objects as go
from plotly.subplots import make_subplots

from brushdesign.control.registry import CONTROLLERS
from brushdesign.report.runs import MAX_POINTS, thin
from brushdesign.report.style import INK, MUTED, SERIES, TEMPLATE, new_figure


def _color(name: str, index: int) -> str:
    """The registered colour of controller ``name`` (a series colour for another key)."""
    entry = CONTROLLERS.get(name)
    return entry.colour if entry is not None else SERIES[(index + 2) % len(SERIES)]


def _label(name: str) -> str:
    """The registered human label of controller ``name`` (the key itself for another key)."""
    entry = CONTROLLERS.get(name)
    return entry.label if entry is not None else name


def _mm(values: list) -> list:
    """Metres to millimetres, thinned (tracking errors are in mm, as the CLI prints them)."""
    return [v * 1e3 for v in thin(values, MAX_POINTS // 8)]


def _cm(values: list) -> list:
    """Metres to centimetres, thinned to a drawable number of points."""
    return [v * 100.0 for v in thin(values, MAX_POINTS // 8)]


def _speed_label(run: dict) -> str:
    return f"{run['speed_m_s'] * 100:.3g} cm/s"


def _panels(count: int) -> tuple[int, int]:
    """(rows, columns) for one panel per reference speed: up to three a row."""
    columns = min(count, 3)
    return math.ceil(count / columns), columns


def _place(index: int, columns: int) -> dict:
    return {"row": index // columns + 1, "col": index % columns + 1}


def tracking_paths_figure(runs: list[dict]) -> go.Figure:
    """Reference and controller paths in the plane [cm], one panel per reference speed."""
    rows, columns = _panels(len(runs))
    fig = make_subplots(
        rows=rows,
        cols=columns,
        horizontal_spacing=0.08,
        vertical_spacing=0.14,
        subplot_titles=[f"reference speed {_speed_label(r)}" for r in runs],
    )
    for panel, run in enumerate(runs):
        at = _place(panel, columns)
        xs, ys = run["reference"]
        fig.add_trace(
            go.Scatter(
                x=_cm(xs),
                y=_cm(ys),
                name="reference",
                mode="lines",
                legendgroup="reference",
                showlegend=panel == 0,
                line=dict(color=INK, dash="dash", width=1.5),
            ),
            **at,
        )
        for index, (name, ctrl) in enumerate(run["controllers"].items()):
            xs, ys = ctrl["xy"]
            fig.add_trace(
                go.Scatter(
                    x=_cm(xs),
                    y=_cm(ys),
                    name=_label(name),
                    mode="lines",
                    legendgroup=name,
                    showlegend=panel == 0,
                    line=dict(color=_color(name, index), width=2),
                ),
                **at,
            )
        axis = "" if panel == 0 else str(panel + 1)
        fig.update_yaxes(scaleanchor=f"x{axis}", scaleratio=1.0, **at)
        fig.update_xaxes(title_text="x [cm]", **at)
        fig.update_yaxes(title_text="y [cm]" if at["col"] == 1 else None, **at)
    fig.update_layout(
        template=TEMPLATE,
        height=140 + 360 * rows,
        margin=dict(t=96),
        title=dict(text="Tracking: reference and controllers", x=0.0),
    )
    return fig


def tracking_error_figure(runs: list[dict]) -> go.Figure:
    """Distance to the reference against time [mm], one panel per reference speed."""
    rows, columns = _panels(len(runs))
    fig = make_subplots(
        rows=rows,
        cols=columns,
        horizontal_spacing=0.06,
        vertical_spacing=0.14,
        shared_yaxes=True,
        subplot_titles=[f"reference speed {_speed_label(r)}" for r in runs],
    )
    for panel, run in enumerate(runs):
        at = _place(panel, columns)
        t = thin(run["t"], MAX_POINTS // 8)
        for index, (name, ctrl) in enumerate(run["controllers"].items()):
            fig.add_trace(
                go.Scatter(
                    x=t,
                    y=_mm(ctrl["error"]),
                    mode="lines",
                    name=_label(name),
                    legendgroup=name,
                    showlegend=panel == 0,
                    line=dict(color=_color(name, index), width=1.5),
                ),
                **at,
            )
        fig.update_xaxes(title_text="time [s]", **at)
    fig.update_yaxes(title_text="position error [mm]", rangemode="tozero", col=1)
    fig.update_layout(
        template=TEMPLATE,
        height=100 + 320 * rows,
        margin=dict(t=96),
        title=dict(text="Tracking error against time", x=0.0),
    )
    return fig


def _by_controller(runs: list[dict], key: str) -> dict[str, list[tuple[str, list]]]:
    """``{controller: [(speed label, values)]}`` for the controllers that saved ``key``."""
    out: dict[str, list[tuple[str, list]]] = {}
    for run in runs:
        for name, ctrl in run["controllers"].items():
            if ctrl[key] is not None:
                out.setdefault(name, []).append((_speed_label(run), ctrl[key]))
    return out


def iterations_figure(runs: list[dict]) -> go.Figure:
    """Steps against OSQP iterations per step, one panel per QP controller, a bar per speed."""
    series = _by_controller(runs, "iterations")
    names = list(series)
    fig = make_subplots(
        rows=1,
        cols=max(len(names), 1),
        horizontal_spacing=0.08,
        subplot_titles=[f"{name}: OSQP iterations per step" for name in names],
    )
    for col, name in enumerate(names, start=1):
        for index, (label, values) in enumerate(series[name]):
            counts = Counter(int(v) for v in values)
            iterations = sorted(counts)
            fig.add_trace(
                go.Bar(
                    x=iterations,
                    y=[counts[i] for i in iterations],
                    name=label,
                    legendgroup=label,
                    showlegend=col == 1,
                    marker_color=SERIES[(index + 2) % len(SERIES)],
                    hovertemplate="%{x} iterations: %{y} steps",
                ),
                row=1,
                col=col,
            )
        fig.update_xaxes(title_text="iterations in the step", row=1, col=col)
    fig.update_yaxes(title_text="steps (log scale)", col=1)
    fig.update_yaxes(type="log", dtick=1)
    fig.update_layout(
        template=TEMPLATE,
        height=400,
        barmode="group",
        margin=dict(t=96),
        title=dict(text="Solver effort per step (deterministic)", x=0.0),
    )
    return fig


def solve_time_figure(runs: list[dict]) -> go.Figure:
    """Histogram of the saved wall-clock solve times per step [ms], one panel per controller."""
    series = _by_controller(runs, "solve_times")
    names = list(series)
    fig = make_subplots(
        rows=1,
        cols=max(len(names), 1),
        horizontal_spacing=0.08,
        subplot_titles=[f"{name}: wall-clock time per step" for name in names],
    )
    for col, name in enumerate(names, start=1):
        for index, (label, values) in enumerate(series[name]):
            fig.add_trace(
                go.Histogram(
                    x=[v * 1e3 for v in values],
                    name=label,
                    nbinsx=40,
                    legendgroup=label,
                    showlegend=col == 1,
                    opacity=0.7,
                    marker_color=SERIES[(index + 2) % len(SERIES)],
                ),
                row=1,
                col=col,
            )
        fig.update_xaxes(title_text="solve time [ms]", row=1, col=col)
    fig.update_yaxes(title_text="steps", col=1)
    fig.update_layout(
        template=TEMPLATE,
        height=380,
        barmode="overlay",
        margin=dict(t=96),
        title=dict(text="Controller solve time per step (wall clock, this run only)", x=0.0),
    )
    return fig


def has_iterations(runs: list[dict]) -> bool:
    """Whether any controller saved its OSQP iterations per step."""
    return any(c["iterations"] is not None for r in runs for c in r["controllers"].values())


def has_solve_times(runs: list[dict]) -> bool:
    """Whether any controller saved wall-clock solve times (``track --save-timings``)."""
    return any(c["solve_times"] is not None for r in runs for c in r["controllers"].values())


def swarm_figure(run: dict) -> go.Figure:
    """Final Voronoi cells, robot paths and positions in the domain [cm]."""
    fig = new_figure("Swarm coverage: cells and paths", height=520)
    width, height = run["domain"]
    fig.add_shape(
        type="rect", x0=0, y0=0, x1=width * 100, y1=height * 100, line=dict(color=INK, width=1.5)
    )
    for index, (xs, ys) in enumerate(run["cells"]):
        fig.add_trace(
            go.Scatter(
                x=_cm([*xs, xs[0]]),
                y=_cm([*ys, ys[0]]),
                mode="lines",
                fill="toself",
                fillcolor="rgba(11,107,203,0.05)",
                line=dict(color=MUTED, width=1),
                name="cells",
                legendgroup="cells",
                showlegend=index == 0,
                hoverinfo="skip",
            )
        )
    for index, (xs, ys) in enumerate(run["paths"]):
        fig.add_trace(
            go.Scatter(
                x=_cm(xs),
                y=_cm(ys),
                mode="lines",
                name="paths",
                legendgroup="paths",
                showlegend=index == 0,
                line=dict(color=SERIES[1], width=1),
                opacity=0.8,
                hoverinfo="skip",
            )
        )
    start, final = run["start"], run["final"]
    fig.add_trace(
        go.Scatter(
            x=_cm(start[0]),
            y=_cm(start[1]),
            mode="markers",
            name="start",
            marker=dict(symbol="circle-open", size=7, color=MUTED),
        )
    )
    fig.add_trace(
        go.Scatter(
            x=_cm(final[0]),
            y=_cm(final[1]),
            mode="markers",
            name="final",
            marker=dict(size=8, color=INK),
        )
    )
    fig.update_xaxes(title_text="x [cm]", constrain="domain")
    fig.update_yaxes(title_text="y [cm]", scaleanchor="x", scaleratio=1.0)
    return fig


def coverage_cost_figure(cost: list) -> go.Figure:
    """Locational (coverage) cost per step."""
    fig = new_figure("Coverage cost per step", height=340)
    fig.add_trace(
        go.Scatter(
            x=list(range(len(cost))),
            y=thin(cost, MAX_POINTS),
            mode="lines",
            line=dict(color=SERIES[0], width=2),
            name="locational cost",
        )
    )
    fig.update_xaxes(title_text="step")
    fig.update_yaxes(title_text="locational cost")
    return fig
