"""Property tests over the spec's parameter boxes: printable, or a clear GeometryError."""

from __future__ import annotations

import math

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from brushdesign.cad import build_parts, check_parts
from brushdesign.errors import GeometryError
from brushdesign.spec import Design

SETTINGS = settings(
    max_examples=8,
    deadline=None,
    derandomize=True,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)


def _check_or_clear_error(spec) -> None:
    design = Design.from_spec(spec)
    try:
        checked = check_parts(build_parts(design), spec)
    except GeometryError as error:
        assert error.part and error.parameter and str(error)
        return
    for part, check, mesh in checked:
        assert mesh.is_watertight and mesh.body_count == 1, part.name
        assert check.thinnest_wall >= spec.cad.min_wall * (1 - 1e-6)
        assert check.hole_axis_error < math.radians(0.5)


@SETTINGS
@given(
    inclination=st.floats(20, 80),
    diameter=st.floats(0.00012, 0.0003),
    bristles=st.integers(100, 1500),
    length=st.floats(0.006, 0.014),
)
def test_toothbrush_head_box(head_spec, inclination, diameter, bristles, length):
    _check_or_clear_error(
        head_spec.with_values(
            {
                "brush.inclination": math.radians(inclination),
                "brush.section.diameter": diameter,
                "brush.bristles": bristles,
                "brush.length": length,
                "motor.speed": 1000.0,
            }
        )
    )


@SETTINGS
@given(inclination=st.floats(15, 75), length=st.floats(0.004, 0.025))
def test_diffdrive_box(diffdrive_spec, inclination, length):
    _check_or_clear_error(
        diffdrive_spec.with_values(
            {
                "brush.inclination": math.radians(inclination),
                "brush.length": length,
                "motor.speed": 1000.0,
            }
        )
    )


@settings(max_examples=4, deadline=None, derandomize=True)
@given(inclination=st.floats(15, 75))
def test_paper_box(paper_spec, inclination):
    _check_or_clear_error(
        paper_spec.with_values(
            {"brush.inclination": math.radians(inclination), "motor.speed": 1000.0}
        )
    )
