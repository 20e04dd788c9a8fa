"""Regenerate runs.csv: the speed of Notomista et al. 2019 (arXiv 1902.10830), equation
"motorrobotspeeds", for a robot whose bristle bundle is softer than the datasheet
(E = 1.9 GPa instead of 2.5 GPa), with 3 % measurement noise (seeded)."""

import math

import numpy as np

E, UNBALANCE, LENGTH = 1.9e9, 1e-7, 0.006
I_TOTAL = 40 * math.pi * 0.2e-3**4 / 64  # 40 bristles of 0.2 mm in parallel
rng = np.random.default_rng(2019)
lines = ["motor.speed [rpm], brush.inclination [deg], velocity [cm/s], velocity_std [cm/s]"]
for rpm in (4000, 6000, 8000, 10000):
    for deg in (30, 45, 60):
        w, a = rpm * 2 * math.pi / 60, math.radians(deg)
        theta = UNBALANCE * w**2 * LENGTH**2 * math.cos(a) / (3 * E * I_TOTAL)
        v = w / (2 * math.pi) * LENGTH * (math.cos(a - theta) - math.cos(a))
        lines.append(f"{rpm}, {deg}, {v * 100 * (1 + 0.03 * rng.standard_normal()):.4f}, "
                     f"{v * 100 * 0.03:.4f}")
with open("runs.csv", "w") as handle:
    handle.write("\n".join(lines) + "\n")
