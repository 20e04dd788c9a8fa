"""The tolerance section: speed distribution of built robots and Sobol index bars.

Reads ``tolerance.json`` beside the design file, as ``brushdesign tolerance`` writes
it (:meth:`brushdesign.tolerance.ToleranceResult.to_json`).
"""

from __future__ import annotations

from pathlib import Path

import plotly.graph_objects as go

from brushdesign.report.inputs import read_optional_json
from brushdesign.report.style import SERIES, new_figure


def _number(value: object) -> float | None:
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def speed_figure(histogram: dict, target: float | None) -> go.Figure:
    """Histogram of the built robots' speed [cm/s], the target marked."""
    edges = [float(e) * 100 for e in histogram.get("edges_m_s", [])]
    counts = [int(c) for c in histogram.get("counts", [])]
    fig = new_figure("Speed of the built robots", height=340)
    if len(edges) == len(counts) + 1 and counts:
        centres = [(a + b) / 2 for a, b in zip(edges[:-1], edges[1:], strict=True)]
        widths = [max(b - a, 1e-9) for a, b in zip(edges[:-1], edges[1:], strict=True)]
        fig.add_trace(
            go.Bar(x=centres, y=counts, width=widths, name="robots", marker=dict(color=SERIES[0]))
        )
    if target is not None:
        fig.add_vline(
            x=target * 100, line=dict(color=SERIES[1], dash="dash"), annotation_text="target"
        )
    fig.update_xaxes(title_text="speed [cm/s]")
    fig.update_yaxes(title_text="robots")
    return fig


def sobol_figure(sobol: dict) -> go.Figure:
    """First-order and total Sobol indices of the speed, one pair of bars per tolerance."""
    names = sorted(sobol, key=lambda name: -(_number(sobol[name].get("total")) or 0.0))
    fig = new_figure("Which tolerances matter (Sobol indices of the speed)", height=340)
    for key, label, colour in (("first", "first-order", SERIES[0]), ("total", "total", SERIES[1])):
        fig.add_trace(
            go.Bar(
                y=names,
                x=[_number(sobol[n].get(key)) or 0.0 for n in names],
                orientation="h",
                name=label,
                marker=dict(color=colour),
            )
        )
    fig.update_layout(barmode="group")
    fig.update_xaxes(title_text="share of the speed's variance", range=[0, 1.05])
    return fig


def tolerance_context(design_path: Path, target: float | None) -> dict:
    """The section's rows and figures, or why there are none."""
    companion = read_optional_json(
        Path(design_path).parent / "tolerance.json", "tolerance analysis", "brushdesign tolerance"
    )
    data = companion.data
    if data is None:
        return {"reason": companion.reason, "rows": [], "figures": []}
    velocity = data.get("velocity_m_s") if isinstance(data.get("velocity_m_s"), dict) else {}
    rows = [("built robots", str(data.get("samples"))), ("seed", str(data.get("seed")))]
    share = _number(data.get("yield"))
    if share is not None:
        rows.append(("yield", f"{100 * share:.1f} %"))
    for key, label in (
        ("mean", "mean speed"),
        ("std", "speed std"),
        ("p5", "5th percentile"),
        ("p95", "95th percentile"),
    ):
        value = _number(velocity.get(key))
        rows.append((label, "-" if value is None else f"{value * 100:.4g} cm/s"))
    fractions = data.get("regime_fractions")
    if isinstance(fractions, dict):
        rows.append(
            (
                "regimes",
                ", ".join(f"{k} {100 * (_number(v) or 0.0):.1f} %" for k, v in fractions.items()),
            )
        )
    figures = []
    if isinstance(data.get("speed_histogram"), dict):
        figures.append(
            {
                "id": "fig-tolerance-speed",
                "caption": "",
                "figure": speed_figure(data["speed_histogram"], target),
            }
        )
    if isinstance(data.get("sobol"), dict) and data["sobol"]:
        figures.append(
            {"id": "fig-tolerance-sobol", "caption": "", "figure": sobol_figure(data["sobol"])}
        )
    return {"reason": "", "rows": rows, "figures": figures}
