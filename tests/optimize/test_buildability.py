"""The optimizer's mount margins against the parts' own exact hole layout."""

from __future__ import annotations

import json
import math

import casadi
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from brushdesign.cad.mounts import mount_layout
from brushdesign.cli import main
from brushdesign.errors import GeometryError
from brushdesign.optimize import get_problem
from brushdesign.optimize.buildability import (
    ROD_DIAMETER,
    MountInputs,
    buildability_margins,
    exact_margins,
    mount_footprint,
    mount_margins,
)
from brushdesign.spec import Design

SETTINGS = settings(
    max_examples=300,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)


def _fixed(spec, inclination, diameter=None, bristles=None, track=None):
    values = {"brush.inclination": inclination, "brush.length": 0.01, "motor.speed": 1000.0}
    if diameter is not None:
        values["brush.section.diameter"] = diameter
    if bristles is not None:
        values["brush.bristles"] = bristles
    if track is not None:
        values["robot.track_width"] = track
    return spec.with_values(values)


def _parts_accept(fixed_spec) -> bool:
    """The reference: the exact integer layout of the printed mount."""
    design = Design.from_spec(fixed_spec)
    body = fixed_spec.robot.body
    try:
        mount_layout(
            design,
            *mount_footprint(fixed_spec.robot.layout, body.length, body.width, design.track_width),
        )
    except GeometryError:
        return False
    return True


def _margins(fixed_spec, ranges=None, exact=False) -> dict:
    return MountInputs.of(fixed_spec, ranges, exact).margins()


def _ranges(spec) -> dict:
    return {path: (r.min, r.max) for path, r in spec.free_variables().items()}


@SETTINGS
@given(
    inclination=st.floats(20, 80),
    diameter=st.floats(0.00012, 0.0003),
    bristles=st.integers(100, 1500),
)
def test_relaxed_margin_is_conservative_over_the_head_box(
    head_spec, inclination, diameter, bristles
):
    """Reference: brushdesign.cad.mounts.mount_layout (the parts' integer layout): a relaxed
    margin >= 1 must mean the parts build; the exact-rule margin must agree both ways."""
    fixed = _fixed(head_spec, math.radians(inclination), diameter, bristles)
    accepted = _parts_accept(fixed)
    if min(_margins(fixed, _ranges(head_spec)).values()) >= 1.0:
        assert accepted
    assert (min(_margins(fixed, exact=True).values()) >= 1.0) == accepted
    assert (min(exact_margins(fixed).values()) >= 1.0) == accepted


@SETTINGS
@given(
    inclination=st.floats(15, 75),
    diameter=st.floats(0.00005, 0.0025),
    bristles=st.integers(1, 2000),
    track=st.floats(0.02, 0.045),
)
def test_relaxed_margin_is_conservative_for_diffdrive_rods_and_tufts(
    diffdrive_spec, inclination, diameter, bristles, track
):
    """Reference: mount_layout on the differential footprint, over the spec's inclination
    range and, beyond its fixed values, rods and tufts, single bristles and track widths
    (the diameter range straddles ROD_DIAMETER, so the per-point branch is used)."""
    fixed = _fixed(diffdrive_spec, math.radians(inclination), diameter, bristles, track)
    accepted = _parts_accept(fixed)
    ranges = {"brush.section.diameter": (0.00005, 0.0025), "brush.bristles": (1, 2000)}
    if min(_margins(fixed, ranges).values()) >= 1.0:
        assert accepted
    assert (min(_margins(fixed, exact=True).values()) >= 1.0) == accepted


def test_relaxation_is_not_vacuous_and_rejects_the_old_optimum(head_spec):
    """Reference: mount_layout.  The old loose rule's optimum (1500 x 0.215 mm at 20 deg,
    29 tufts for a footprint of 8) is rejected; a buildable design (600 x 0.2 mm at 40 deg,
    10 tufts in a 4 x 4 grid) passes the relaxed margin too."""
    bad = _fixed(head_spec, math.radians(20), 0.000215, 1500)
    assert not _parts_accept(bad) and min(_margins(bad).values()) < 1.0
    good = _fixed(head_spec, math.radians(40), 0.0002, 600)
    assert _parts_accept(good) and min(_margins(good, _ranges(head_spec)).values()) >= 1.0
    assert exact_margins(good)["mount_packing"] == pytest.approx(16 / 10)


def test_mount_inputs_read_the_spec_as_written_out(head_spec, diffdrive_spec):
    """Reference: mount_margins called with every argument written out from
    Design.from_spec (the list MountInputs.of builds in one place): the same margins, relaxed
    and exact, on both footprints, and buildability_margins keeps the packing ones."""
    for spec, track in ((head_spec, None), (diffdrive_spec, 0.03)):
        fixed = _fixed(spec, math.radians(40), 0.0002, 600, track)
        design, robot = Design.from_spec(fixed), fixed.robot
        ranges = _ranges(spec)
        for exact in (False, True):
            written_out = (
                robot.layout,
                design.bristle_count,
                design.bristle_diameter,
                design.inclination,
                robot.body.length,
                robot.body.width,
                design.track_width,
                fixed.cad,
                ranges.get("brush.section.diameter"),
                ranges.get("brush.bristles"),
                exact,
            )
            inputs = MountInputs.of(fixed, ranges, exact)
            assert inputs.margins() == mount_margins(*written_out)
            packing = buildability_margins(*written_out)
            assert inputs.buildability() == packing
            assert set(packing) < set(inputs.margins())
            assert len(packing) >= 1


def test_casadi_margins_equal_the_float_ones(head_spec):
    """Reference: the same formulas evaluated on floats (one implementation, two backends)."""
    problem = get_problem(head_spec)
    p = problem.parameter_values(head_spec)
    for u in (np.full(problem.n_free, 0.3), np.linspace(0.1, 0.9, problem.n_free)):
        terms = problem.evaluate(u, p)
        values = problem.values(terms["x"])
        fixed = head_spec.with_values(values)
        design = Design.from_spec(fixed)
        margins = buildability_margins(
            "single",
            values["brush.bristles"],
            design.bristle_diameter,
            design.inclination,
            0.030,
            0.014,
            None,
            fixed.cad,
            _ranges(head_spec)["brush.section.diameter"],
            _ranges(head_spec)["brush.bristles"],
        )
        for name, value in margins.items():
            assert terms["margins"][name] == pytest.approx(value, rel=1e-12)


def test_branch_follows_the_diameter_range():
    """Reference: the rule's branches by hand -- rods hold one bristle per hole of d + c, so a
    rod range gives margins independent of the tuft bounds, and a straddling range picks by
    the value itself."""
    from brushdesign.spec.model import Cad

    cad = Cad()
    args = ("single", 4, 0.0015, math.radians(60), 0.03, 0.014, None, cad)
    rods = mount_margins(*args, diameter_range=(ROD_DIAMETER, 0.002))
    straddle = mount_margins(*args, diameter_range=(0.0002, 0.002))
    assert rods == straddle
    assert rods["mount_hole"] == pytest.approx((0.0015 + 0.0002) / 0.0008 / (1 + 1e-6))
    d = casadi.SX.sym("d")
    symbolic = mount_margins(
        "single", 4, d, math.radians(60), 0.03, 0.014, None, cad, diameter_range=(0.0002, 0.002)
    )
    value = casadi.Function("m", [d], [symbolic["mount_packing"]])(0.0015)
    assert float(value) == pytest.approx(float(rods["mount_packing"]), rel=1e-12)


def test_optimize_head_writes_parts(tmp_path, monkeypatch, specs_dir):
    """Reference: the parts stage itself (write_parts raises GeometryError on a mount that
    does not fit): the optimized head design must build, and parts.json must hold the
    design the optimizer wrote.  The spec's robot.mass is left out, so the physics uses
    the built mass (a given mass would also have to match the built one)."""
    import re

    monkeypatch.setattr("brushdesign.cad.slicer.find_slicer", lambda: None)
    out = tmp_path / "out"
    spec = tmp_path / "head.yaml"
    spec.write_text(
        re.sub(
            r"^  mass: .*\n",
            "",
            (specs_dir / "toothbrush-head.yaml").read_text(),
            count=1,
            flags=re.MULTILINE,
        )
    )
    code = main(["optimize", str(spec), "-o", str(out), "--no-report", "--json"])
    assert code == 0
    design = json.loads((out / "design.json").read_text())
    parts = json.loads((out / "cad" / "parts.json").read_text())
    assert design["status"] == "optimal"
    assert parts["design"] == design["design"]
    mount = next(p for p in parts["parts"] if p["name"] == "brush-mount")
    layout = mount["layout"]
    assert layout["rows"] * layout["columns"] >= layout["holes"]
    assert min(design["margins"].values()) >= 1.0 - 1e-6
