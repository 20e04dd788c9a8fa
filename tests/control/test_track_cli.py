"""``brushdesign track`` through main(argv)."""

from __future__ import annotations

import json

import pytest

from brushdesign.cli import main

PAPER = "specs/paper-fully-actuated.yaml"
DIFF = "specs/toothbrush-diffdrive.yaml"
FIXED = ["--set", "brush.length=6.8mm", "--set", "brush.inclination=75deg"]


def _run_json(capsys, argv) -> dict:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_paper_robot_reports_out_of_reach_reference(capsys, specs_dir, tmp_path):
    """Reference: the lift-off balance written out: the paper's robot lifts off at its
    lowest motor speed, so regime I caps the speed far below 3.5 cm/s."""
    out = _run_json(capsys, ["track", str(specs_dir.parent / PAPER), "--size", "2cm",
                             "--speed", "3.5cm/s", "--json", "-o", str(tmp_path)])
    assert out["limits"]["reference_exceeds_reachable"] is True
    assert out["limits"]["limit"] == "liftoff"
    assert out["limits"]["speed_max_m_s"] < 0.035 / 100
    for name in ("mpc", "point"):
        metrics = out["controllers"][name]
        assert metrics["saturated_steps"] > 0.5 * metrics["steps"]
        for key in ("rms_error_m", "max_error_m", "solve_time_median_s", "solve_time_p95_s",
                    "infeasible_steps"):
            assert key in metrics
    assert abs(out["speed_m_s"] - 0.035) < 1e-6


def test_saved_files_are_reproducible(capsys, specs_dir, tmp_path):
    """Reference: a second run of the same command (byte-identical outputs)."""
    argv = ["track", str(specs_dir.parent / DIFF), *FIXED, "--trajectory", "circle",
            "--size", "6cm", "--speed", "0.5cm/s"]
    assert main([*argv, "-o", str(tmp_path / "a")]) == 0
    assert main([*argv, "-o", str(tmp_path / "b")]) == 0
    capsys.readouterr()
    for name in ("tracking.json", "controller.json"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    saved = json.loads((tmp_path / "a" / "tracking.json").read_text())
    (run,) = saved["runs"]
    mpc = run["controllers"]["mpc"]
    assert "solve_time_median_s" not in mpc and "solve_times_s" not in mpc
    assert len(mpc["x_m"]) == len(run["t_s"]) == len(run["reference_x_m"])
    assert len(mpc["solver_iterations"]) == mpc["steps"] == len(run["t_s"]) - 1
    assert "solver_iterations" not in run["controllers"]["point"]  # solves no QP
    # a reachable reference is tracked to within a few millimetres
    assert mpc["max_error_m"] < 0.005 and run["limits"]["reference_exceeds_reachable"] is False


def test_default_speeds_are_the_papers_pair(capsys, specs_dir, tmp_path):
    """Reference: the paper's experiment (3.5 and 7 cm/s); --json keeps the first at the top."""
    argv = ["track", str(specs_dir.parent / DIFF), *FIXED, "--size", "3cm", "--json",
            "-o", str(tmp_path)]
    out = _run_json(capsys, argv)
    speeds = [run["speed_m_s"] for run in out["runs"]]
    assert speeds == pytest.approx([0.035, 0.07], rel=1e-3)
    assert out["speed_m_s"] == speeds[0] and out["controllers"] == out["runs"][0]["controllers"]
    for run in out["runs"]:
        assert set(run["controllers"]) == {"mpc", "point"}
        assert run["controllers"]["mpc"]["solve_time_p95_s"] > 0
    saved = json.loads((tmp_path / "tracking.json").read_text())
    assert saved["format"] == 2 and saved["timings"] is False
    assert [run["speed_m_s"] for run in saved["runs"]] == speeds
    # the same circle at twice the speed takes half as many steps
    steps = [len(run["t_s"]) - 1 for run in saved["runs"]]
    assert abs(steps[0] - 2 * steps[1]) <= 1


def test_speed_lists_and_timings(capsys, specs_dir, tmp_path):
    argv = ["track", str(specs_dir.parent / DIFF), *FIXED, "--size", "3cm", "--controller",
            "point", "--speed", "7cm/s, 5 cm/s", "--save-timings", "-o", str(tmp_path)]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "circle at 7 cm/s" in printed and "circle at 5 cm/s" in printed
    saved = json.loads((tmp_path / "tracking.json").read_text())
    assert saved["timings"] is True
    for run in saved["runs"]:
        point = run["controllers"]["point"]
        assert len(point["solve_times_s"]) == point["steps"]
        assert point["solve_time_p95_s"] >= point["solve_time_median_s"]


def test_codegen_is_reproducible(capsys, specs_dir, tmp_path):
    """Reference: two runs of OSQP's code generation give the same files."""
    argv = ["track", str(specs_dir.parent / PAPER), "--size", "1cm", "--controller", "mpc",
            "--codegen"]
    assert main([*argv, "-o", str(tmp_path / "a")]) == 0
    assert main([*argv, "-o", str(tmp_path / "b")]) == 0
    capsys.readouterr()
    first = sorted(p.relative_to(tmp_path / "a") for p in (tmp_path / "a").rglob("*.[ch]"))
    assert first
    for relative in first:
        assert (tmp_path / "a" / relative).read_bytes() == (tmp_path / "b" / relative).read_bytes()


def test_bad_inputs_exit_2(capsys, specs_dir, tmp_path):
    """Reference: the error catalogue of CONTRIBUTING.md (one line, exit status 2)."""
    root = specs_dir.parent
    cases = [
        (["track", str(root / "specs/toothbrush-head.yaml")], "cannot steer"),
        (["track", str(root / DIFF)], "brush.length"),
        (["track", str(root / PAPER), "--speed", "3kg"], "--speed"),
        (["track", str(root / PAPER), "--speed", "3cm/s,"], "--speed"),
        (["track", str(root / PAPER), "--speed", "3cm/s,30mm/s"], "given twice"),
        (["track", str(root / PAPER), "--speed", ",".join(["1cm/s"] * 9)], "at most 8"),
        (["track", str(root / PAPER), "--trajectory", "square"], "unknown trajectory"),
    ]
    for argv, message in cases:
        assert main([*argv, "-o", str(tmp_path)]) == 2
        err = capsys.readouterr().err
        assert message in err and "Traceback" not in err
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x,y\n0,0,0\n0,1,1\n")
    assert main(["track", str(root / PAPER), "--trajectory", str(bad), "-o", str(tmp_path)]) == 2
    assert f"{bad}:3" in capsys.readouterr().err
    assert main(["track", str(root / PAPER), "--trajectory", str(bad), "--speed", "3cm/s",
                 "-o", str(tmp_path)]) == 2
    assert "CSV trajectory carries its own timing" in capsys.readouterr().err
