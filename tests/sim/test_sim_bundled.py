"""Every bundled spec runs in MuJoCo without a warning or a non-finite number."""

from __future__ import annotations

import math

import pytest

from brushdesign.cli import main

SPECS = ["toothbrush-diffdrive", "toothbrush-head", "paper-fully-actuated"]


@pytest.mark.slow
@pytest.mark.parametrize("name", SPECS)
def test_bundled_spec_runs_clean(name, specs_dir, tmp_path, capsys):
    """Reference: MuJoCo's own instability warnings (mjWARN_BADQACC and the rest) and
    NaN checks over the whole run; simulate raises (exit 1) on any of them."""
    import json

    status = main(
        [
            "simulate",
            str(specs_dir / f"{name}.yaml"),
            "--duration",
            "0.15 s",
            "--no-study",
            "--json",
            "-o",
            str(tmp_path),
        ]
    )
    assert status == 0
    out = json.loads(capsys.readouterr().out)
    assert out["engine"] == "mujoco"
    assert all(
        math.isfinite(out[k])
        for k in ("velocity_m_s", "lateral_velocity_m_s", "yaw_rate_rad_s", "contact_fraction")
    )
    assert (tmp_path / "robot.xml").is_file() and (tmp_path / "simulation.json").is_file()
    assert out["mjcf"] == str(tmp_path / "robot.xml")
