"""Figures of the tracking experiment and the swarm coverage run."""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable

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


def _per_speed_panels(runs: list[dict], **options) -> tuple[go.Figure, int, int]:
    """A figure with one panel per reference speed, and its (rows, columns)."""
    rows, columns = _panels(len(runs))
    fig = make_subplots(
        rows=rows,
        cols=columns,
        **options,
        subplot_titles=[f"reference speed {_speed_label(r)}" for r in runs],
    )
    return fig, rows, columns


def _controller_lines(
    fig: go.Figure,
    run: dict,
    panel: int,
    at: dict,
    line: Callable[[dict], tuple[list, list]],
    width: float,
) -> None:
    """One line a controller of ``run`` in ``panel``: ``line(controller) = (x, y)``, the
    controller's registered colour and label (in the legend once, from the first panel)."""
    for index, (name, ctrl) in enumerate(run["controllers"].items()):
        x, y = line(ctrl)
        fig.add_trace(
            go.Scatter(
                x=x,
                y=y,
                name=_label(name),
                mode="lines",
                legendgroup=name,
                showlegend=panel == 0,
                line=dict(color=_color(name, index), width=width),
            ),
            **at,
        )


def _titled(fig: go.Figure, title: str, height: int, barmode: str | None = None) -> go.Figure:
    """The runs' figure layout: the report template, room for the panel titles."""
    bars = {} if barmode is None else {"barmode": barmode}
    fig.update_layout(
        template=TEMPLATE,
        height=height,
        **bars,
        margin=dict(t=96),
        title=dict(text=title, x=0.0),
    )
    return fig


def tracking_paths_figure(runs: list[dict]) -> go.Figure:
    """Reference and controller paths in the plane [cm], one panel per reference speed."""
    fig, rows, columns = _per_speed_panels(runs, horizontal_spacing=0.08, vertical_spacing=0.14)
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
        _controller_lines(fig, run, panel, at, lambda c: (_cm(c["xy"][0]), _cm(c["xy"][1])), 2)
        axis = "" if panel == 0 else str(panel + 1)
        fig.update_yaxes(scaleanchor=f"x{axis}", scaleratio=1.0, **at)
        fig.update_xaxes(title_text="x [cm]", **at)
        fig.update_yaxes(title_text="y [cm]" if at["col"] == 1 else None, **at)
    return _titled(fig, "Tracking: reference and controllers", 140 + 360 * rows)


def tracking_error_figure(runs: list[dict]) -> go.Figure:
    """Distance to the reference against time [mm], one panel per reference speed."""
    fig, rows, columns = _per_speed_panels(
        runs, horizontal_spacing=0.06, vertical_spacing=0.14, shared_yaxes=True
    )
    for panel, run in enumerate(runs):
        at = _place(panel, columns)
        t = thin(run["t"], MAX_POINTS // 8)
        _controller_lines(fig, run, panel, at, lambda c, t=t: (t, _mm(c["error"])), 1.5)
        fig.update_xaxes(title_text="time [s]", **at)
    fig.update_yaxes(title_text="position error [mm]", rangemode="tozero", col=1)
    return _titled(fig, "Tracking error against time", 100 + 320 * rows)


def _by_controller(runs: list[dict], key: str) -> dict[str, list[tuple[str, list]]]:
    """``{controller: [(speed label, values)]}`` for the controllers that saved ``key``."""
    out: dict[str, list[tuple[str, list]]] = {}
    for run in runs:
        for name, ctrl in run["controllers"].items():
            if ctrl[key] is not None:
                out.setdefault(name, []).append((_speed_label(run), ctrl[key]))
    return out


def _per_controller(
    runs: list[dict],
    key: str,
    panel_title: str,
    trace: Callable[..., go.Bar | go.Histogram],
    x_title: str,
    y_title: str,
) -> go.Figure:
    """One panel per controller that saved ``key`` (``panel_title`` formats its name), a
    ``trace(values, name=, legendgroup=, showlegend=, marker_color=)`` per reference speed."""
    series = _by_controller(runs, key)
    names = list(series)
    fig = make_subplots(
        rows=1,
        cols=max(len(names), 1),
        horizontal_spacing=0.08,
        subplot_titles=[panel_title.format(name) for name in names],
    )
    for col, name in enumerate(names, start=1):
        for index, (label, values) in enumerate(series[name]):
            fig.add_trace(
                trace(
                    values,
                    name=label,
                    legendgroup=label,
                    showlegend=col == 1,
                    marker_color=SERIES[(index + 2) % len(SERIES)],
                ),
                row=1,
                col=col,
            )
        fig.update_xaxes(title_text=x_title, row=1, col=col)
    fig.update_yaxes(title_text=y_title, col=1)
    return fig


def _iteration_bars(values: list, **style) -> go.Bar:
    """Steps against the OSQP iterations they took."""
    counts = Counter(int(v) for v in values)
    iterations = sorted(counts)
    return go.Bar(
        x=iterations,
        y=[counts[i] for i in iterations],
        hovertemplate="%{x} iterations: %{y} steps",
        **style,
    )


def _time_histogram(values: list, **style) -> go.Histogram:
    """Wall-clock solve times [s] as a histogram in milliseconds."""
    return go.Histogram(x=[v * 1e3 for v in values], nbinsx=40, opacity=0.7, **style)


def iterations_figure(runs: list[dict]) -> go.Figure:
    """Steps against OSQP iterations per step, one panel per QP controller, a bar per speed."""
    fig = _per_controller(
        runs,
        "iterations",
        "{}: OSQP iterations per step",
        _iteration_bars,
        "iterations in the step",
        "steps (log scale)",
    )
    fig.update_yaxes(type="log", dtick=1)
    return _titled(fig, "Solver effort per step (deterministic)", 400, barmode="group")


def solve_time_figure(runs: list[dict]) -> go.Figure:
    """Histogram of the saved wall-clock solve times per step [ms], one panel per controller."""
    fig = _per_controller(
        runs,
        "solve_times",
        "{}: wall-clock time per step",
        _time_histogram,
        "solve time [ms]",
        "steps",
    )
    return _titled(
        fig, "Controller solve time per step (wall clock, this run only)", 380, barmode="overlay"
    )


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
