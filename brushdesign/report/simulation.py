"""The report's "second opinion" section: the fast model beside the MuJoCo run.

Reads ``simulation.json`` beside ``design.json`` (written by ``optimize`` or
``brushdesign simulate``) through :func:`brushdesign.formats.simulation.read_simulation`.
The engine's speed is shown with the band its timestep study spans; a fast
prediction inside that band is never called a disagreement, one outside it by
more than a factor of 2 or of the opposite sign is flagged.
"""

from __future__ import annotations

from pathlib import Path

from brushdesign.errors import DesignFileError
from brushdesign.formats.simulation import (
    MAX_SIMULATION_BYTES,
    SIMULATION_FILE,
    read_simulation,
)
from brushdesign.report.inputs import read_optional_json
from brushdesign.sim.compare import compare


def _mm_s(value: object) -> str:
    return f"{value * 1e3:.3g} mm/s" if isinstance(value, (int, float)) else "none"


def simulation_context(design_path: Path) -> dict:
    """Rows and a verdict for the template, or why there is no simulation."""
    found = read_optional_json(
        Path(design_path).parent / SIMULATION_FILE,
        "physics-engine run",
        "brushdesign simulate",
        MAX_SIMULATION_BYTES,
    )
    reason = found.reason
    run = None
    if found.data is not None:
        try:
            run = read_simulation(found.data)
        except DesignFileError as exc:
            reason = f"{exc}"
    if run is None:
        return {"reason": reason, "rows": [], "verdict": "", "warn": False}
    speed, band, fast_speed = run.velocity, run.velocity_range, run.fast_velocity
    ratio, sentence, warn = compare(fast_speed, speed, band)  # type: ignore[arg-type]
    if ratio is not None:
        sentence += f" (engine / fast model = {ratio:.3g})"
    rows = [
        (
            "fast model",
            f"{_mm_s(fast_speed)} ({run.fast_model}, regime {run.fast_regime})",
        ),
        (
            f"MuJoCo {run.engine_version}, step {run.timestep * 1e6:.3g} us",
            _mm_s(speed),
        ),
        (
            "timestep study",
            ", ".join(
                f"{_mm_s(velocity)} at {step * 1e6:.3g} us" for step, velocity in run.timestep_study
            ),
        ),
        (
            "extrapolated",
            f"{_mm_s(run.velocity_extrapolated)} ({run.extrapolation})",
        ),
        ("uncertainty (timestep spread)", f"{_mm_s(band[0])} to {_mm_s(band[1])}"),
        *(
            [
                (
                    "not converged",
                    "the run reached its time cap before its mean speed settled "
                    "(its stopping rule); the band is the 95 % interval of the "
                    "revolutions measured",
                )
            ]
            if run.converged is False
            else []
        ),
        (
            "contact time constant",
            ", ".join(
                f"{_mm_s(velocity)} at {constant * 1e6:.3g} us"
                for constant, velocity in run.contact_study
            )
            or "not run",
        ),
        (
            "tips in contact / sticking",
            f"{run.contact_fraction:.0%} / {run.stick_fraction:.0%}",
        ),
        ("all tips off the floor", f"{run.airborne_fraction:.0%}"),
        (
            "friction, duration",
            f"mu {run.friction}, {run.duration} s ({run.settle} s start-up discarded)",
        ),
    ]
    return {"reason": "", "rows": rows, "verdict": sentence, "warn": warn}
