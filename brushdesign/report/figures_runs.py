"""Figures of the tracking experiment and the swarm coverage run."""

from __future__ import annotations

import plotly.graph_objects as go
from plotly.subplots import make_subplots

from brushdesign.report.runs import MAX_POINTS, thin
from brushdesign.report.style import INK, MUTED, SERIES, TEMPLATE, new_figure

_CONTROLLER_COLORS = {"mpc": SERIES[0], "point": SERIES[1]}


def _color(name: str, index: int) -> str:
    return _CONTROLLER_COLORS.get(name, SERIES[(index + 2) % len(SERIES)])


def _cm(values: list) -> list:
    return [None if v is None else v * 100.0 for v in thin(values, MAX_POINTS // 8)]


def _speed_label(run: dict) -> str:
    speed = run["speed_m_s"]
    return f"{speed * 100:.3g} cm/s" if speed is not None else "speed not given"


def tracking_paths_figure(runs: list[dict]) -> go.Figure:
    """Reference and controller paths in the plane, one panel per reference speed."""
    shown = runs[:2]
    fig = make_subplots(rows=1, cols=len(shown), horizontal_spacing=0.08,
                        subplot_titles=[f"reference speed {_speed_label(r)}" for r in shown])
    for col, run in enumerate(shown, start=1):
        if run["reference"] is not None:
            xs, ys = run["reference"]["xy"]
            fig.add_trace(go.Scatter(x=_cm(xs), y=_cm(ys), name="reference", mode="lines",
                                     legendgroup="reference", showlegend=col == 1,
                                     line=dict(color=INK, dash="dash", width=1.5)),
                          row=1, col=col)
        for index, (name, ctrl) in enumerate(run["controllers"].items()):
            if ctrl["xy"] is None:
                continue
            xs, ys = ctrl["xy"]
            fig.add_trace(go.Scatter(x=_cm(xs), y=_cm(ys), name=name, mode="lines",
                                     legendgroup=name, showlegend=col == 1,
                                     line=dict(color=_color(name, index), width=2)),
                          row=1, col=col)
        axis = "" if col == 1 else str(col)
        fig.update_yaxes(scaleanchor=f"x{axis}", scaleratio=1.0, row=1, col=col)
    fig.update_layout(template=TEMPLATE, height=470,
                      title=dict(text="Tracking: reference and controllers", x=0.0))
    fig.update_xaxes(title_text="x [cm]")
    fig.update_yaxes(title_text="y [cm]", col=1)
    return fig


def tracking_error_figure(runs: list[dict]) -> go.Figure:
    """Tracking error against time for every controller and speed."""
    fig = new_figure("Tracking error against time", height=400)
    for run_index, run in enumerate(runs[:2]):
        for index, (name, ctrl) in enumerate(run["controllers"].items()):
            if ctrl["error"] is None:
                continue
            t = ctrl["t"] if ctrl["t"] is not None and len(ctrl["t"]) == len(ctrl["error"]) \
                else list(range(len(ctrl["error"])))
            fig.add_trace(go.Scatter(
                x=thin(t, MAX_POINTS // 8), y=_cm(ctrl["error"]), mode="lines",
                name=f"{name}, {_speed_label(run)}",
                line=dict(color=_color(name, index), dash="solid" if run_index == 0 else "dot")))
    fig.update_xaxes(title_text="time [s]")
    fig.update_yaxes(title_text="position error [cm]", rangemode="tozero")
    return fig


def solve_time_figure(runs: list[dict]) -> go.Figure:
    """Histogram of per-step solve times [ms], one panel per controller (own scale)."""
    names = sorted({n for r in runs for n in r["controllers"]
                    if r["controllers"][n]["solve_times"]})
    fig = make_subplots(rows=1, cols=max(len(names), 1), horizontal_spacing=0.08,
                        subplot_titles=names)
    for index, name in enumerate(names):
        values = [v * 1e3 for r in runs for v in (r["controllers"].get(name, {}).get(
            "solve_times") or []) if v is not None]
        fig.add_trace(go.Histogram(x=values, name=name, nbinsx=40, showlegend=False,
                                   marker_color=_color(name, index)), row=1, col=index + 1)
    fig.update_layout(template=TEMPLATE, height=360,
                      title=dict(text="Controller solve time per step", x=0.0))
    fig.update_xaxes(title_text="solve time [ms]")
    fig.update_yaxes(title_text="steps", col=1)
    return fig


def has_solve_times(runs: list[dict]) -> bool:
    """Whether any controller recorded per-step solve times."""
    return any(c["solve_times"] for r in runs for c in r["controllers"].values())


def has_errors(runs: list[dict]) -> bool:
    """Whether any controller recorded its error over time."""
    return any(c["error"] for r in runs for c in r["controllers"].values())


def has_paths(runs: list[dict]) -> bool:
    """Whether any run has a path to draw."""
    return any(c["xy"] for r in runs for c in r["controllers"].values())


def swarm_figure(run: dict) -> go.Figure:
    """Final Voronoi cells, robot paths and positions in the domain [cm]."""
    fig = new_figure("Swarm coverage: cells and paths", height=520)
    domain = run["domain"]
    if domain is not None:
        width, height = domain
        fig.add_shape(type="rect", x0=0, y0=0, x1=width * 100, y1=height * 100,
                      line=dict(color=INK, width=1.5))
    for index, (xs, ys) in enumerate(run["cells"]):
        fig.add_trace(go.Scatter(x=_cm([*xs, xs[0]]), y=_cm([*ys, ys[0]]), mode="lines",
                                 fill="toself", fillcolor="rgba(11,107,203,0.05)",
                                 line=dict(color=MUTED, width=1), name="cells",
                                 legendgroup="cells", showlegend=index == 0, hoverinfo="skip"))
    for index, (xs, ys) in enumerate(run["paths"]):
        fig.add_trace(go.Scatter(x=_cm(xs), y=_cm(ys), mode="lines", name="paths",
                                 legendgroup="paths", showlegend=index == 0,
                                 line=dict(color=SERIES[1], width=1), opacity=0.8,
                                 hoverinfo="skip"))
    start = run["start"] or (
        ([p[0][0] for p in run["paths"]], [p[1][0] for p in run["paths"]]) if run["paths"]
        else None)
    final = run["final"] or (
        ([p[0][-1] for p in run["paths"]], [p[1][-1] for p in run["paths"]]) if run["paths"]
        else None)
    if start is not None:
        fig.add_trace(go.Scatter(x=_cm(start[0]), y=_cm(start[1]), mode="markers",
                                 name="start", marker=dict(symbol="circle-open", size=7,
                                                           color=MUTED)))
    if final is not None:
        fig.add_trace(go.Scatter(x=_cm(final[0]), y=_cm(final[1]), mode="markers",
                                 name="final", marker=dict(size=8, color=INK)))
    fig.update_xaxes(title_text="x [cm]", constrain="domain")
    fig.update_yaxes(title_text="y [cm]", scaleanchor="x", scaleratio=1.0)
    return fig


def coverage_cost_figure(cost: list) -> go.Figure:
    """Locational (coverage) cost per step."""
    fig = new_figure("Coverage cost per step", height=340)
    fig.add_trace(go.Scatter(x=list(range(len(cost))), y=thin(cost, MAX_POINTS), mode="lines",
                             line=dict(color=SERIES[0], width=2), name="locational cost"))
    fig.update_xaxes(title_text="step")
    fig.update_yaxes(title_text="locational cost")
    return fig
