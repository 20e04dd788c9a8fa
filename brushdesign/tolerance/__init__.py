"""Tolerance analysis: how a design's built robots spread (yield, speed, regimes, Sobol)."""

from brushdesign.tolerance.analysis import ToleranceResult, robot_speed_gains, run_tolerance

__all__ = ["ToleranceResult", "robot_speed_gains", "run_tolerance"]
