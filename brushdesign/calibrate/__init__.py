"""Calibration: fit the spec's uncertain parameters to speeds measured on the real robot.

``data`` reads a table of runs or a folder of raw tracks, ``model`` builds the
predicted speed of each run with the same model code ``analyze`` uses (CasADi, so
derivatives are exact), ``fit`` solves the weighted least-squares problem,
``stats`` gives intervals, correlations and identifiability, and ``specfile``
writes the calibrated spec.
"""

from brushdesign.calibrate.data import Measurements, Run, read_measurements
from brushdesign.calibrate.fit import calibrate
from brushdesign.calibrate.result import CalibrationResult

__all__ = ["CalibrationResult", "Measurements", "Run", "calibrate", "read_measurements"]
