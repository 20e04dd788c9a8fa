"""Regenerate runs.csv: the speed of Notomista et al. 2019 (arXiv 1902.10830), equation
"motorrobotspeeds", for a sled whose bristle bundle is softer than the datasheet
(E = 1.9 GPa instead of 2.5 GPa), with 3 % measurement noise (seeded).  The last run, at
3000 rpm, is past lift-off: calibrate reports it and leaves it out."""

import math

import numpy as np

E, UNBALANCE, LENGTH = 1.9e9, 4e-6, 0.006
I_TOTAL = 200 * math.pi * 0.5e-3**4 / 64  # 200 bristles of 0.5 mm in parallel
rng = np.random.default_rng(2019)
lines = ["motor.speed [rpm], brush.inclination [deg], velocity [mm/s], velocity_std [mm/s]"]
runs = [(rpm, deg) for rpm in (800, 1200, 1600, 2000) for deg in (30, 45, 60)] + [(3000, 45)]
for rpm, deg in runs:
    w, a = rpm * 2 * math.pi / 60, math.radians(deg)
    theta = UNBALANCE * w**2 * LENGTH**2 * math.cos(a) / (3 * E * I_TOTAL)
    v = w / (2 * math.pi) * LENGTH * (math.cos(a - theta) - math.cos(a))
    lines.append(f"{rpm}, {deg}, {v * 1e3 * (1 + 0.03 * rng.standard_normal()):.5f}, "
                 f"{v * 1e3 * 0.03:.5f}")
with open("runs.csv", "w") as handle:
    handle.write("\n".join(lines) + "\n")
