"""``brushdesign report DESIGN.json [-o FILE] [--force]`` through ``main(argv)``."""

from __future__ import annotations

import json

from brushdesign.cli import main
from brushdesign.io import MANIFEST


def test_report_beside_the_design_by_default(make_design, capsys):
    design = make_design(extras=False)
    assert main(["report", str(design)]) == 0
    report = design.parent / "report.html"
    assert report.is_file()
    assert "report.html" in json.loads((design.parent / MANIFEST).read_text())["files"]
    assert str(report) in capsys.readouterr().out
    first = report.read_bytes()
    assert main(["report", str(design)]) == 0  # its own file is replaced
    assert report.read_bytes() == first


def test_output_file_elsewhere(make_design, tmp_path):
    design = make_design(extras=False)
    target = tmp_path / "elsewhere" / "mine.html"
    assert main(["report", str(design), "-o", str(target)]) == 0
    assert target.read_text("utf-8").startswith("<!DOCTYPE html>")


def test_foreign_files_are_respected(make_design, tmp_path, capsys):
    design = make_design(extras=False)
    folder = tmp_path / "shared"
    folder.mkdir()
    (folder / "notes.txt").write_text("mine")
    assert main(["report", str(design), "-o", str(folder / "report.html")]) == 2
    assert "did not write" in capsys.readouterr().err
    assert main(["report", str(design), "-o", str(folder / "report.html"), "--force"]) == 0
    assert (folder / "notes.txt").read_text() == "mine"
    (folder / "other.html").write_text("a page someone wrote")
    assert main(["report", str(design), "-o", str(folder / "other.html"), "--force"]) == 2
    assert (folder / "other.html").read_text() == "a page someone wrote"


def test_bad_design_file_is_one_line_exit_2(tmp_path, capsys):
    broken = tmp_path / "design.json"
    broken.write_text('{"tool": "brushdesign", "format": 1, "status": "optimal"}')
    assert main(["report", str(broken)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "name: is missing" in err and str(broken) in err
    assert main(["report", str(tmp_path / "missing.json")]) == 2
    assert main(["report", str(tmp_path / "spec.yaml")]) == 2
