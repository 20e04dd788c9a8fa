"""Shared fixtures: the bundled specs and fixed designs made from them."""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest

from brushdesign.spec import Design, load_spec

ROOT = Path(__file__).resolve().parents[1]
SPECS = ROOT / "specs"
ARTIFACTS = Path(os.environ.get("BRUSHDESIGN_TEST_ARTIFACTS", ROOT / "test-artifacts"))


@pytest.fixture(scope="session")
def specs_dir() -> Path:
    return SPECS


@pytest.fixture(scope="session")
def artifacts_dir() -> Path:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS


@pytest.fixture(scope="session")
def paper_spec():
    return load_spec(SPECS / "paper-fully-actuated.yaml")


@pytest.fixture(scope="session")
def diffdrive_spec():
    return load_spec(SPECS / "toothbrush-diffdrive.yaml")


@pytest.fixture(scope="session")
def head_spec():
    return load_spec(SPECS / "toothbrush-head.yaml")


@pytest.fixture(scope="session")
def paper_design(paper_spec) -> Design:
    """The paper's robot at 8000 rpm and 75 deg (inside the platform's workspace; it hops)."""
    return Design.from_spec(
        paper_spec.with_values(
            {"motor.speed": 8000 * 2 * math.pi / 60, "brush.inclination": math.radians(75)}
        )
    )


@pytest.fixture(scope="session")
def diffdrive_design(diffdrive_spec) -> Design:
    """The differential-drive robot at 2100 rpm, 75 deg, 6.8 mm brushes (regime I, just
    above the first mode of the body on its brushes)."""
    return Design.from_spec(
        diffdrive_spec.with_values(
            {
                "motor.speed": 2100 * 2 * math.pi / 60,
                "brush.inclination": math.radians(75),
                "brush.length": 0.0068,
            }
        )
    )


@pytest.fixture(scope="session")
def head_design(head_spec) -> Design:
    """The toothbrush head at 9000 rpm, 40 deg, 10 mm, 600 bristles of 0.2 mm."""
    return Design.from_spec(
        head_spec.with_values(
            {
                "motor.speed": 9000 * 2 * math.pi / 60,
                "brush.inclination": math.radians(40),
                "brush.length": 0.010,
                "brush.section.diameter": 0.0002,
                "brush.bristles": 600,
            }
        )
    )
