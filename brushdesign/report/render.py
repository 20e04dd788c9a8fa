"""Rendering the report: Jinja2 with autoescaping, plotly.js and styles inlined.

User text reaches the page only through the template's autoescaping.  Figure
data is embedded as JSON inside ``<script type="application/json">`` with
``<``, ``>`` and ``&`` written as ``\\u003c``-style escapes, so no string in it
can close the script element or open a comment.  The page makes no network
request: plotly.js, the stylesheet and the boot script are inlined, and a
Content-Security-Policy forbids every fetch.
"""

from __future__ import annotations

import functools
from importlib import resources
from pathlib import Path

import jinja2
import plotly
import plotly.io as pio
import plotly.offline
from markupsafe import Markup

from brushdesign.io import OutputDir
from brushdesign.report.context import build_context
from brushdesign.report.inputs import gather

#: The page may run its own inline code and nothing may be fetched.
CSP = (
    "default-src 'none'; script-src 'unsafe-inline'; "
    "style-src 'unsafe-inline'; img-src data: blob:; font-src data:; worker-src blob:; "
    "connect-src 'none'; base-uri 'none'; form-action 'none'"
)

_JSON_ESCAPES = {
    "<": "\\u003c",
    ">": "\\u003e",
    "&": "\\u0026",
    "\u2028": "\\u2028",
    "\u2029": "\\u2029",
}


def script_json(text: str) -> Markup:
    """JSON text made safe inside a ``<script>`` element (``</``, ``<!--`` cannot occur).

    Examples
    --------
    >>> str(script_json('{"name": "</script><!--"}'))
    '{"name": "\\\\u003c/script\\\\u003e\\\\u003c!--"}'
    """
    for char, escape in _JSON_ESCAPES.items():
        text = text.replace(char, escape)
    return Markup(text)


def inline_script(source: str) -> Markup:
    """Trusted script source inlined in ``<script>`` (a ``</script`` is broken up)."""
    return Markup(source.replace("</script", "<\\/script").replace("<!--", "<\\!--"))


@functools.lru_cache(maxsize=1)
def _environment() -> jinja2.Environment:
    return jinja2.Environment(
        loader=jinja2.PackageLoader("brushdesign.report", "templates"),
        autoescape=True,
        undefined=jinja2.StrictUndefined,
        trim_blocks=False,
        keep_trailing_newline=True,
    )


def _asset(name: str) -> str:
    return resources.files("brushdesign.report").joinpath("assets", name).read_text("utf-8")


def _embed_figures(context: dict) -> None:
    groups = [
        context["physics_figures"],
        context["tracking"]["figures"],
        context["swarm"]["figures"],
        context["parts"]["figures"],
        context.get("sweep", {}).get("figures", []),
        context.get("tolerance", {}).get("figures", []),
    ]
    groups.append(context["calibration"]["figures"])
    groups.append(context["parts"].get("built", {}).get("figures", []))
    for group in groups:
        for item in group:
            text = pio.to_json(item.pop("figure"), validate=False, pretty=False, engine="json")
            item["json"] = script_json(text)


def render_report(design_path: str | Path, *, parts_dir: str | Path | None = None) -> str:
    """The report of a ``design.json`` as one self-contained HTML page.

    Parameters
    ----------
    design_path : path-like
        A ``design.json`` written by ``brushdesign optimize``; ``tracking.json``,
        ``swarm.json`` and the parts folder beside it are used when present.
    parts_dir : path-like, optional
        The folder of the parts (``parts.json``); default the folder named in the
        design file, else where ``brushdesign cad`` writes by default.

    Returns
    -------
    str
        The HTML text (the same bytes for the same inputs).

    Raises
    ------
    DesignFileError
        When the design file is missing, malformed or inconsistent.
    """
    context = build_context(gather(design_path, parts_dir=parts_dir))
    _embed_figures(context)
    context.update(
        css=Markup(_asset("report.css").replace("</", "<\\/")),
        boot_js=inline_script(_asset("report.js")),
        plotly_js=inline_script(plotly.offline.get_plotlyjs()),
        plotly_version=plotly.__version__,
        csp=CSP,
    )
    return _environment().get_template("report.html.j2").render(context)


def write_report(
    design_path: str | Path,
    out_path: str | Path | None = None,
    *,
    force: bool = False,
    output_dir: OutputDir | None = None,
    parts_dir: str | Path | None = None,
) -> Path:
    """Render the report and write it atomically through :class:`~brushdesign.io.OutputDir`.

    Parameters
    ----------
    design_path : path-like
    out_path : path-like, optional
        Default ``report.html`` beside the design file.
    force : bool
        Allow a folder holding foreign files (the tool's own files only are replaced).
    output_dir : OutputDir, optional
        Write through this guarded folder (``optimize`` passes its own); ``out_path``
        then only names the file.
    parts_dir : path-like, optional
        The folder of the parts (see :func:`render_report`).

    Returns
    -------
    Path
        The file written.
    """
    design_path = Path(design_path)
    html = render_report(design_path, parts_dir=parts_dir)
    if output_dir is not None:
        name = Path(out_path).name if out_path is not None else "report.html"
        return output_dir.write_text(name, html)
    target = Path(out_path) if out_path is not None else design_path.parent / "report.html"
    return OutputDir(target.parent, force=force).write_text(target.name, html)
