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
        font=dict(
            family="system-ui, -apple-system, 'Segoe UI', Roboto, sans-serif", size=13, color=INK
        ),
        colorway=list(SERIES),
        paper_bgcolor="white",
        plot_bgcolor="white",
        margin=dict(l=64, r=24, t=48, b=56),
        hovermode="closest",
        legend=dict(bgcolor="rgba(255,255,255,0.85)", borderwidth=0),
        xaxis=dict(
            showline=True,
            linecolor="#9aa5b1",
            ticks="outside",
            gridcolor="#e4e7eb",
            zeroline=False,
            automargin=True,
        ),
        yaxis=dict(
            showline=True,
            linecolor="#9aa5b1",
            ticks="outside",
            gridcolor="#e4e7eb",
            zeroline=False,
            automargin=True,
        ),
    )
)


def new_figure(title: str, height: int = 440, **layout: object) -> go.Figure:
    """An empty figure in the report's template."""
    fig = go.Figure()
    fig.update_layout(
        template=TEMPLATE, title=dict(text=title, x=0.0, xanchor="left"), height=height, **layout
    )
    return fig


def log_ticks(low: float, high: float) -> dict:
    """Tick values 1, 2, 5 per decade between ``low`` and ``high`` written out in full.

    Plotly's own log ticks label the minor digits ('7 8 9 1 2'), which reads as
    nonsense out of context; these read '500, 1000, 2000'.

    Examples
    --------
    >>> log_ticks(300.0, 2500.0)["ticktext"]
    ['500', '1,000', '2,000']
    """
    low, high = min(low, high), max(low, high)
    if not (math.isfinite(low) and math.isfinite(high)) or low <= 0.0:
        return {}
    values = []
    for decade in range(math.floor(math.log10(low)) - 1, math.ceil(math.log10(high)) + 1):
        for digit in (1, 2, 5):
            value = digit * 10.0**decade
            if low <= value * (1 + 1e-9) and value <= high * (1 + 1e-9):
                values.append(value)
    if len(values) > 10:  # many decades: powers of ten only
        values = [v for v in values if f"{v:e}".startswith("1")]
    return {"tickvals": values, "ticktext": [_tick_text(v) for v in values], "tickmode": "array"}


def _tick_text(value: float) -> str:
    if 1e-3 <= value < 1e7:
        text = f"{value:,.3f}".rstrip("0").rstrip(".")
        return text
    return f"{value:.0e}".replace("e+0", "e").replace("e-0", "e-")
