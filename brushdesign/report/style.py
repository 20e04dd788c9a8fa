"""Shared look of the report's figures: a small plotly template and unit factors."""

from __future__ import annotations

import math

import plotly.graph_objects as go

#: rad/s -> rpm
RPM = 60.0 / (2.0 * math.pi)

#: Colours of the report (also used by the stylesheet).
INK = "#1f2933"
MUTED = "#616e7c"
ACCENT = "#0b6bcb"
GOOD = "#2f9e44"
WARN = "#e8a317"
BAD = "#d64545"
SERIES = ("#0b6bcb", "#d9480f", "#2f9e44", "#9c36b5", "#c2255c", "#1098ad", "#5c940d")

#: A small template (plotly's default one adds ~10 kB to every figure).
TEMPLATE = go.layout.Template(
    layout=dict(
        font=dict(family="system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif",
                  size=13, color=INK),
        colorway=list(SERIES),
        paper_bgcolor="white",
        plot_bgcolor="white",
        margin=dict(l=64, r=24, t=48, b=56),
        hovermode="closest",
        legend=dict(bgcolor="rgba(255,255,255,0.85)", borderwidth=0),
        xaxis=dict(showline=True, linecolor="#9aa5b1", ticks="outside", gridcolor="#e4e7eb",
                   zeroline=False, automargin=True),
        yaxis=dict(showline=True, linecolor="#9aa5b1", ticks="outside", gridcolor="#e4e7eb",
                   zeroline=False, automargin=True),
    )
)


def new_figure(title: str, height: int = 440, **layout: object) -> go.Figure:
    """An empty figure in the report's template."""
    fig = go.Figure()
    fig.update_layout(template=TEMPLATE, title=dict(text=title, x=0.0, xanchor="left"),
                      height=height, **layout)
    return fig
