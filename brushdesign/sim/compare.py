"""Fast model against engine: one verdict for ``simulate`` and the report (no MuJoCo import)."""

from __future__ import annotations

#: Below this mean speed [m/s] the engine's robot counts as not travelling.
STANDSTILL = 1e-5


def compare(
    fast: float | None, simulated: float, band: tuple[float, float]
) -> tuple[float | None, str, bool]:
    """``(ratio simulated / fast, verdict, is_disagreement)``.

    A fast prediction inside the band the engine's timestep study spans is never a
    disagreement; outside it, an opposite sign (the whole band on the other side of
    zero: a band that straddles zero leaves the engine's direction open), an engine
    robot that does not travel, or a factor of more than 2 is.

    Parameters
    ----------
    fast : float or None  [m/s]   None when the design is outside the fast model
    simulated : float  [m/s]      the engine's speed at the file's step
    band : (low, high)  [m/s]     the span of the timestep study

    Examples
    --------
    >>> compare(0.01, 0.012, (0.011, 0.013))
    (1.2, 'agree within a factor of 2', False)
    >>> compare(0.01, -0.002, (-0.003, -0.001))[1:]
    ('disagree: opposite direction', True)
    >>> compare(0.012, 0.03, (0.01, 0.04))[1:]
    ("agree: inside the engine's timestep spread", False)
    >>> compare(0.01, -0.00005, (-0.0005, 0.0004))[1:]
    ('disagree: more than a factor of 2 apart', True)
    """
    ratio = simulated / fast if fast not in (None, 0.0) else None
    if fast is None:
        return None, "no fast prediction (the design is outside the fast model)", False
    if band[0] <= fast <= band[1]:
        return ratio, "agree: inside the engine's timestep spread", False
    if max(abs(band[0]), abs(band[1])) < STANDSTILL <= abs(fast):
        return ratio, "disagree: the engine's robot does not travel", True
    if fast * simulated < 0.0 and not band[0] <= 0.0 <= band[1]:
        return ratio, "disagree: opposite direction", True
    if ratio is None or ratio > 2.0 or ratio < 0.5:
        return ratio, "disagree: more than a factor of 2 apart", True
    return ratio, "agree within a factor of 2", False
