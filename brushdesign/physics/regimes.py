"""Which regime a design is in, and by what margins (paper Sec. "Range of applicability").

The decision uses two numbers:

* the lift-off ratio ``m r w^2 / (M g)``: below ``1 / liftoff_margin`` the body
  stays on the ground and regime I (flexible brushes, body parallel to the
  ground) holds with the spec's margin;
* the step ratio ``delta_II / delta_I``: the regime II step ``h sin(th_hat)`` of
  the hopping body over the regime I step of the bending brush at the same
  motor speed.  Once the body lifts off (ratio >= 1), the design is in regime II
  when the rigid-body step dominates (step ratio >= 1, stiff brushes), else in
  ``transition`` (both effects matter and neither model alone is valid).

Between ``1 / liftoff_margin`` and 1 the body does not lift yet but regime I is
not valid with the required margin: ``transition``.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class RegimeClassification:
    """The regime and the margins that decide it.

    Attributes
    ----------
    regime : {"I", "II", "transition"}
    liftoff_ratio : float      ``m r w^2 / (M g)``
    regime1_margin : float     ``M g / (m r w^2)`` over the spec's lift-off margin
                               (>= 1: regime I holds with margin)
    step_ratio : float or None regime II step over regime I step (None: no regime II geometry)
    reason : str               plain-words reason
    """

    regime: str
    liftoff_ratio: float
    regime1_margin: float
    step_ratio: float | None
    reason: str


def classify(
    liftoff_ratio: float,
    liftoff_margin: float,
    step_regime1: float,
    step_regime2: float | None,
) -> RegimeClassification:
    """Classify a design.

    Parameters
    ----------
    liftoff_ratio : float   ``m r w^2 / (M g)``
    liftoff_margin : float  the spec's required ``M g / (m r w^2)``
    step_regime1 : float  [m]  regime I step per revolution
    step_regime2 : float or None  [m]  mean regime II step, None without geometry

    Examples
    --------
    >>> classify(0.2, 1.5, 1e-4, None).regime
    'I'
    >>> classify(40.0, 1.5, 1e-6, 1e-4).regime
    'II'
    """
    regime1_margin = (1.0 / liftoff_ratio) / liftoff_margin if liftoff_ratio > 0 else float("inf")
    ratio = None
    if step_regime2 is not None:
        ratio = step_regime2 / step_regime1 if step_regime1 > 0 else float("inf")
    if regime1_margin >= 1.0:
        return RegimeClassification(
            "I",
            liftoff_ratio,
            regime1_margin,
            ratio,
            "the body stays on the ground with the required margin",
        )
    if liftoff_ratio < 1.0:
        return RegimeClassification(
            "transition",
            liftoff_ratio,
            regime1_margin,
            ratio,
            "the body does not lift yet, but the lift-off margin is not met",
        )
    if ratio is None:
        return RegimeClassification(
            "transition",
            liftoff_ratio,
            regime1_margin,
            ratio,
            "the body lifts off; no regime II geometry to decide between II and transition",
        )
    if ratio >= 1.0:
        return RegimeClassification(
            "II",
            liftoff_ratio,
            regime1_margin,
            ratio,
            "the body lifts off and the rigid-body hop dominates the brush bending",
        )
    return RegimeClassification(
        "transition",
        liftoff_ratio,
        regime1_margin,
        ratio,
        "the body lifts off but the brushes bend more than the body hops",
    )
