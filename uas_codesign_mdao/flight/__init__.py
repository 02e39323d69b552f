"""Flight core: forward model, B-splines, flat map, missions, trajectory optimization.

Pure numpy/CasADi/SciPy; nothing here imports OpenMDAO. Each name loads its module on
first use (PEP 562), so that reading the trajectory settings (:mod:`.settings`) does not
load CasADi.
"""

from .._lazy import lazy_exports

#: public name -> the module of this package that defines it
_EXPORTS = {
    "BSplineBasis": "bspline",
    "COEFFICIENT_NAMES": "dynamics",
    "Vehicle": "dynamics",
    "casadi_dynamics": "dynamics",
    "coefficient_vector": "dynamics",
    "simulate": "dynamics",
    "state_derivative": "dynamics",
    "FLAT_OUTPUTS": "flatness",
    "YAW_MODELS": "settings",
    "flat_map": "flatness",
    "Limits": "mission",
    "Mission": "mission",
    "MissionError": "mission",
    "Ridge": "mission",
    "Target": "mission",
    "load_mission": "mission",
    "FlatPerformance": "performance",
    "flat_performance": "performance",
    "sanity_findings": "performance",
    "Envelope": "envelope",
    "Finding": "precheck",
    "InfeasibleMissionError": "precheck",
    "precheck": "precheck",
    "raise_if_infeasible": "precheck",
    "steady_envelope": "envelope",
    "drag_floor": "envelope",
    "suite_missions": "mission",
    "SUITE_SURVEY": "mission",
    "OptimumState": "result",
    "Guess": "trajectory",
    "OBJECTIVES": "settings",
    "OPTIMIZERS": "trajectory",
    "OptimizerCache": "trajectory",
    "PAPER_WEIGHTS": "settings",
    "TrajectoryOptimizer": "trajectory",
    "TrajectoryResult": "trajectory",
    "get_optimizer": "trajectory",
    "solve_trajectory": "trajectory",
    "TrajectorySettings": "settings",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
