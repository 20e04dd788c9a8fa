"""Tolerance analysis: how a design's built robots spread (yield, speed, regimes, Sobol)."""

from brushdesign.tolerance.analysis import ToleranceResult, run_tolerance

__all__ = ["ToleranceResult", "run_tolerance"]
