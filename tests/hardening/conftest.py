"""Fixtures of the hardening tests: one CLI runner, a good design.json, no slicer."""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from pathlib import Path

import pytest

from brushdesign.cli import main

_SPEC = importlib.util.spec_from_file_location(
    "hardening_support", Path(__file__).with_name("support.py")
)
support = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(support)


@pytest.fixture(autouse=True)
def _no_slicer(monkeypatch: pytest.MonkeyPatch) -> None:
    """Skip PrusaSlicer (its printing-time estimate is not what these tests check)."""
    monkeypatch.setenv("BRUSHDESIGN_SLICER", "brushdesign-no-such-slicer")


@pytest.fixture
def run_cli(capsys: pytest.CaptureFixture[str]) -> Callable[..., tuple[int, str, str]]:
    """``run_cli(*argv) -> (exit status, stdout, stderr)`` through ``brushdesign.cli.main``."""

    def run(*argv: object) -> tuple[int, str, str]:
        capsys.readouterr()
        status = main([str(arg) for arg in argv])
        out, err = capsys.readouterr()
        return status, out, err

    return run


@pytest.fixture(scope="session")
def design_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A good design.json of the differential-drive spec (no parts, no report)."""
    folder = tmp_path_factory.mktemp("good-design") / "out"
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("BRUSHDESIGN_SLICER", "brushdesign-no-such-slicer")
        status = main(
            [
                "optimize",
                str(support.DIFFDRIVE),
                "-o",
                str(folder),
                "--no-cad",
                "--no-report",
                "--starts",
                "1",
                "--json",
            ]
        )
    assert status == 0
    return folder / "design.json"
