"""The report's "second opinion" section: the fast model beside the MuJoCo run.

Reads ``simulation.json`` beside ``design.json`` (written by ``optimize`` or
``brushdesign simulate``).  The engine's speed is shown with the band its
timestep study spans; a fast prediction inside that band is never called a
disagreement, one outside it by more than a factor of 2 or of the opposite sign
is flagged.
"""

from __future__ import annotations

from pathlib import Path

from brushdesign.report.inputs import read_optional_json
from brushdesign.sim.compare import compare

SIMULATION_FILE = "simulation.json"


def _mm_s(value: object) -> str:
    return f"{value * 1e3:.3g} mm/s" if isinstance(value, (int, float)) else "none"


def _number(data: dict, key: str) -> float | None:
    value = data.get(key)
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def simulation_context(design_path: Path) -> dict:
    """Rows and a verdict for the template, or why there is no simulation."""
    found = read_optional_json(
        Path(design_path).parent / SIMULATION_FILE, "physics-engine run", "brushdesign simulate"
    )
    data = found.data
    speed = _number(data, "velocity_m_s") if isinstance(data, dict) else None
    if not isinstance(data, dict) or speed is None:
        return {
            "reason": found.reason or f"{SIMULATION_FILE} holds no speed",
            "rows": [],
            "verdict": "",
            "warn": False,
        }
    band_raw = data.get("velocity_range_m_s")
    band = (
        tuple(float(x) for x in band_raw)
        if isinstance(band_raw, list) and len(band_raw) == 2
        else (speed, speed)
    )
    fast = data.get("fast_model") if isinstance(data.get("fast_model"), dict) else {}
    fast_speed = _number(fast, "velocity_m_s")
    ratio, sentence, warn = compare(fast_speed, speed, band)  # type: ignore[arg-type]
    if ratio is not None:
        sentence += f" (engine / fast model = {ratio:.3g})"
    rows = [
        (
            "fast model",
            f"{_mm_s(fast_speed)} ({fast.get('model', '?')}, regime {fast.get('regime', '?')})",
        ),
        (
            f"MuJoCo {data.get('engine_version', '')}, step "
            f"{(_number(data, 'timestep_s') or 0) * 1e6:.3g} us",
            _mm_s(speed),
        ),
        (
            "timestep study",
            ", ".join(
                f"{_mm_s(p.get('velocity_m_s'))} at {p.get('timestep_s', 0) * 1e6:.3g} us"
                for p in data.get("timestep_study", [])
                if isinstance(p, dict)
            ),
        ),
        (
            "extrapolated",
            f"{_mm_s(_number(data, 'velocity_extrapolated_m_s'))} "
            f"({data.get('extrapolation', '')})",
        ),
        ("uncertainty (timestep spread)", f"{_mm_s(band[0])} to {_mm_s(band[1])}"),
        (
            "contact time constant",
            ", ".join(
                f"{_mm_s(p.get('velocity_m_s'))} at {p.get('time_constant_s', 0) * 1e6:.3g} us"
                for p in data.get("contact_time_constant_study", [])
                if isinstance(p, dict)
            )
            or "not run",
        ),
        (
            "tips in contact / sticking",
            f"{(_number(data, 'contact_fraction') or 0):.0%} / "
            f"{(_number(data, 'stick_fraction') or 0):.0%}",
        ),
        ("all tips off the floor", f"{(_number(data, 'airborne_fraction') or 0):.0%}"),
        (
            "friction, duration",
            f"mu {data.get('friction')}, {data.get('duration_s')} s "
            f"({data.get('settle_s')} s start-up discarded)",
        ),
    ]
    return {"reason": "", "rows": rows, "verdict": sentence, "warn": warn}
