"""The design report: one self-contained HTML file (jinja2, plotly, inlined assets).

``render_report(design_path) -> str`` builds the page from a ``design.json``
and the results beside it; ``write_report(design_path, out_path=None)`` writes
it atomically through :class:`brushdesign.io.OutputDir`.
"""

from brushdesign.report.render import render_report, write_report

__all__ = ["render_report", "write_report"]
