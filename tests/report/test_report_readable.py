"""The infeasible report reads as sentences and tables with units, checked in a browser.

Reference: the rendered page text in headless Chromium (what a reader sees), not the
template source: no raw mapping (``{``, ``: ,``) outside the spec as written, and every
number in the what-if and sensitivity sections carries a unit or names a ratio.
"""

from __future__ import annotations

import importlib.util
import os
import re
from pathlib import Path

import pytest

from brushdesign.cli import main

_SPEC = importlib.util.spec_from_file_location("report_cdp_readable",
                                               Path(__file__).with_name("cdp.py"))
cdp = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(cdp)

ROOT = Path(__file__).resolve().parents[2]
UNITS = r"(mm|g|cm/s|Hz|rpm|deg|MPa|kg/m\^3|g\*mm|%|percentage points|times)"


def _section(text: str, start: str, end: str) -> str:
    head = text.index(start)
    return text[head:text.index(end, head)]


@pytest.fixture(scope="module")
def infeasible_report(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("infeasible")
    code = main(["optimize", str(ROOT / "specs" / "paper-fully-actuated.yaml"), "-o",
                 str(folder), "--no-cad", "--json"])
    assert code == 3
    return folder / "report.html"


@pytest.mark.slow
@pytest.mark.browser
def test_infeasible_report_has_no_raw_mapping_and_units(infeasible_report, artifacts_dir):
    executable = cdp.find_chromium()
    if executable is None:
        if os.environ.get("BRUSHDESIGN_REQUIRE_TOOLS"):
            pytest.fail("chromium is required (BRUSHDESIGN_REQUIRE_TOOLS is set) but not found")
        pytest.skip("chromium is not installed (Debian package 'chromium')")
    browser = cdp.Browser(executable)
    try:
        shot = artifacts_dir / "report-infeasible.png"
        page = cdp.load_page(browser, infeasible_report, screenshot=shot)
    finally:
        browser.close()
    assert page["ready"] and page["errors"] == []
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = page["text"]
    shown = text[:text.index("The spec as written")]  # the spec itself is YAML, rightly
    assert "{" not in shown and "}" not in shown
    assert not re.search(r":\s*,", shown) and "single_changes" not in shown
    reachable = _section(text, "What would make the targets reachable",
                         "Design variables against their bounds")
    sensitivities = _section(text, "Sensitivities", "Solver")
    assert "not reachable by this change alone" in reachable
    for block in (reachable, sensitivities):
        for line in block.splitlines()[1:]:
            for match in re.finditer(r"(?<![\w.^*/])[-+]?\d[\d,]*(\.\d+)?(e-?\d+)?(?![\w.])", line):
                after = line[match.end():match.end() + 22].strip()
                before = line[:match.start()]
                dimensionless = (after.startswith("±") or before.rstrip().endswith("±")
                                 or re.search(r"(bristles|margin|1 %: |1000 times)", line))
                assert re.match(UNITS, after) or dimensionless, (
                    f"number {match.group(0)!r} without a unit in: {line!r}")
    assert "cm/s" in reachable and "Hz" in reachable
    assert "eq." not in text and "motorrobotspeeds" not in text


@pytest.mark.slow
def test_parts_written_later_are_found(tmp_path, monkeypatch, capsys):
    """``optimize --no-cad``, then ``cad``: the report finds the parts in the default folder,
    or where ``--parts`` points. Reference: the part names in the parts.json ``cad`` wrote."""
    import json
    import shutil

    monkeypatch.chdir(tmp_path)
    spec = ROOT / "specs" / "toothbrush-diffdrive.yaml"
    assert main(["optimize", str(spec), "--no-cad", "--json"]) in (0, 3)
    capsys.readouterr()
    (design,) = list((tmp_path / "reports").glob("*/design.json"))
    report = design.parent / "report.html"
    assert "no parts found" in report.read_text("utf-8")
    assert main(["cad", str(design), "--no-slice", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    names = [part["file"] for part in summary["parts"]]
    assert names
    assert main(["report", str(design), "-q"]) == 0
    page = report.read_text("utf-8")
    assert all(name in page for name in names)
    moved = tmp_path / "elsewhere"
    shutil.move(str(tmp_path / "cad"), moved)
    assert main(["report", str(design)]) == 0
    assert "no parts found" in report.read_text("utf-8")
    (folder,) = list(moved.iterdir())
    capsys.readouterr()
    assert main(["report", str(design), "--parts", str(folder), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["report"] == str(report)
    assert all(name in report.read_text("utf-8") for name in names)
    assert main(["report", str(design), "--parts", str(tmp_path / "nowhere")]) == 0
    assert "given with --parts was not found" in report.read_text("utf-8")
