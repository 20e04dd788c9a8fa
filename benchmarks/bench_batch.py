"""Benchmark: batch evaluation of 10^5 designs, regime II included, against regime I alone.

Run: ``python benchmarks/bench_batch.py``.  10^5 random designs of
``specs/toothbrush-diffdrive.yaml`` (brush length and inclination over the spec's
ranges, motor speed from 200 to 4000 rad/s so that part of them hop).  Times, side
by side: ``design_terms`` on the arrays (regime I: every speed and margin, the
baseline), ``evaluate_batch(..., hopping=False)`` (plus brush sets, validity and
the regime label), ``evaluate_batch`` with regime II, and, for scale, the scalar
``evaluate`` on 300 of the designs.  Goal: the full batch under 100x the regime I
arrays.  Times are CPU times.  The last line is ``RESULT ...``.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from brushdesign.physics.batch import evaluate_batch
from brushdesign.physics.brush import brush_properties
from brushdesign.physics.evaluate import design_terms, evaluate
from brushdesign.spec import Design, load_spec

SPEC = Path(__file__).resolve().parents[1] / "specs" / "toothbrush-diffdrive.yaml"
N = 100_000
GOAL = 100.0


def median_time(function, repeats=3):
    """Median CPU time [s] (the machine may be shared: wall time would count the others)."""
    times = []
    for _ in range(repeats):
        start = time.process_time()
        value = function()
        times.append(time.process_time() - start)
    return sorted(times)[len(times) // 2], value


def main() -> None:
    spec = load_spec(SPEC)
    fixed = spec.with_values(
        {"brush.length": 0.01, "brush.inclination": 0.6, "motor.speed": 1000.0}
    )
    rng = np.random.default_rng(17)
    length = rng.uniform(0.004, 0.025, N)
    alpha = rng.uniform(math.radians(15), math.radians(75), N)
    omega = rng.uniform(200.0, 4000.0, N)
    evaluate_batch(
        fixed, brush_length=length[:10], inclination=alpha[:10], motor_speed=omega[:10]
    )  # load the compiled kernel

    def regime1_arrays():
        section, material = fixed.brush.section, fixed.brush.material
        stiffness, mass, fiber = brush_properties(
            section.shape, material, 40.0, length, diameter=section.diameter
        )
        return design_terms(fixed, length, alpha, omega, stiffness, mass, fiber)

    base, _ = median_time(regime1_arrays)
    no_hop, _ = median_time(
        lambda: evaluate_batch(
            fixed, brush_length=length, inclination=alpha, motor_speed=omega, hopping=False
        )
    )
    full, result = median_time(
        lambda: evaluate_batch(fixed, brush_length=length, inclination=alpha, motor_speed=omega),
        repeats=1,
    )
    count = 300
    start = time.process_time()
    for i in range(count):
        try:
            evaluate(
                Design.from_spec(
                    fixed.with_values(
                        {
                            "brush.length": float(length[i]),
                            "brush.inclination": float(alpha[i]),
                            "motor.speed": float(omega[i]),
                        }
                    )
                )
            )
        except Exception:  # noqa: BLE001 - refused designs count as evaluated
            pass
    scalar = (time.process_time() - start) / count
    regimes = {name: int(np.sum(result.regime == name)) for name in ("I", "transition", "II")}
    ratio = full / base
    print(f"{N} designs: regimes {regimes}, {int(np.sum(~result.valid))} refused (tip-over)")
    print(f"regime I arrays (design_terms): {base * 1e3:9.1f} ms")
    print(f"evaluate_batch without regime II: {no_hop * 1e3:9.1f} ms ({no_hop / base:.1f}x)")
    print(f"evaluate_batch with regime II:    {full * 1e3:9.1f} ms ({ratio:.1f}x)")
    print(
        f"scalar evaluate: {scalar * 1e6:.0f} us per design -> {scalar * N:.0f} s for {N}; "
        f"batch speed-up {scalar * N / full:.0f}x"
    )
    print(
        f"RESULT batch_over_regime1={ratio:.4g} batch_s={full:.4g} regime1_s={base:.4g} "
        f"speedup_over_scalar={scalar * N / full:.4g} goal=100 "
        f"met={'yes' if ratio < GOAL else 'no'}"
    )


if __name__ == "__main__":
    main()
