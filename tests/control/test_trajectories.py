"""Reference trajectories: constant speed and CSV validation."""

from __future__ import annotations

import numpy as np
import pytest

from brushdesign.control.trajectories import SHAPES, load_trajectory_csv, make_trajectory
from brushdesign.errors import SpecError


@pytest.mark.parametrize("shape", SHAPES)
def test_builtin_curves_move_at_the_requested_speed(shape):
    """Reference: the requested speed; every sample step covers speed * dt of arc."""
    trajectory = make_trajectory(shape, 0.035, size=0.2, step=0.01)
    steps = np.linalg.norm(np.diff(trajectory.xy, axis=0), axis=1)
    assert np.allclose(steps[:-1], 0.035 * 0.01, rtol=0.02)
    assert np.allclose(trajectory.xy[0], 0.0, atol=1e-12)


def test_csv_round_trip(tmp_path):
    """Reference: the values written to the file."""
    path = tmp_path / "path.csv"
    path.write_text("t,x,y\n0,0,0\n1,0.01,0\n2,0.01,0.02\n")
    trajectory = load_trajectory_csv(path)
    assert np.allclose(trajectory.position([0.5, 1.5]), [[0.005, 0.0], [0.01, 0.01]])


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        ("t,x\n0,0\n1,1\n", 1, "lacks column"),
        ("t,x,y\n0,0,0\n1,1,1\n1,2,2\n", 4, "does not increase"),
        ("t,x,y\n0,0,0\n1,a,1\n", 3, "numbers"),
        ("t,x,y\n0,0,0\n", 2, "at least two"),
    ],
)
def test_csv_errors_name_file_and_line(tmp_path, text, line, message):
    """Reference: the line of the bad row, counted by hand."""
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(SpecError, match=message) as caught:
        load_trajectory_csv(path)
    assert caught.value.line == line and caught.value.file == str(path)
