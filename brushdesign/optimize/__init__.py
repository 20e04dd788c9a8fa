"""Design optimization: CasADi problems, IPOPT multi-start, results, design.json, sweeps.

>>> from brushdesign.spec import load_spec
>>> result = optimize_spec(load_spec("specs/toothbrush-diffdrive.yaml"))
>>> result.status
'optimal'
"""

from brushdesign.optimize.designfile import design_json, load_design_file, write_design_file
from brushdesign.optimize.optimizer import optimize_spec
from brushdesign.optimize.problem import DesignProblem, get_problem
from brushdesign.optimize.result import (
    Binding,
    OptimizationResult,
    Sensitivity,
    Solution,
    SolverStats,
)

__all__ = [
    "Binding",
    "DesignProblem",
    "OptimizationResult",
    "Sensitivity",
    "Solution",
    "SolverStats",
    "design_json",
    "get_problem",
    "load_design_file",
    "optimize_spec",
    "write_design_file",
]
