"""Flight core: forward model, B-splines, flat map, missions, trajectory optimization.

Pure numpy/CasADi/SciPy; nothing here imports OpenMDAO.
"""

from .bspline import BSplineBasis
from .dynamics import (
    COEFFICIENT_NAMES,
    Vehicle,
    casadi_dynamics,
    coefficient_vector,
    simulate,
    state_derivative,
)
from .flatness import FLAT_OUTPUTS, YAW_MODELS, flat_map
from .mission import Limits, Mission, MissionError, Ridge, Target, load_mission
from .performance import FlatPerformance, flat_performance, sanity_findings
from .precheck import (
    Envelope,
    Finding,
    InfeasibleMissionError,
    precheck,
    raise_if_infeasible,
    steady_envelope,
    suite_missions,
)
from .result import OptimumState
from .trajectory import (
    OBJECTIVES,
    OPTIMIZERS,
    PAPER_WEIGHTS,
    Guess,
    OptimizerCache,
    TrajectoryOptimizer,
    TrajectoryResult,
    get_optimizer,
    solve_trajectory,
)

__all__ = [
    "Envelope", "Finding", "InfeasibleMissionError", "precheck", "raise_if_infeasible",
    "steady_envelope", "suite_missions",
    "BSplineBasis", "COEFFICIENT_NAMES", "FLAT_OUTPUTS", "Guess", "Limits", "Mission",
    "MissionError", "OBJECTIVES", "OPTIMIZERS", "OptimizerCache", "OptimumState",
    "PAPER_WEIGHTS", "Ridge", "Target",
    "TrajectoryOptimizer", "TrajectoryResult", "Vehicle", "YAW_MODELS", "casadi_dynamics",
    "coefficient_vector", "flat_map", "get_optimizer", "load_mission", "simulate",
    "solve_trajectory", "state_derivative", "FlatPerformance", "flat_performance",
    "sanity_findings",
]
