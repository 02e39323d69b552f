"""Public API, used as ``import uas_codesign_mdao.api as uas``."""

from ._om_compat import (
    restore_after_failed_steps,
    restoring_failed_steps,
    stop_restoring_failed_steps,
)
from .aero import (
    DESIGN_BOUNDS,
    NAMED_DESIGNS,
    PAPER_REFERENCE_COEFFICIENTS,
    VLM_OUTPUTS,
    DesignOutOfBoundsWarning,
    PlanformOptions,
    ProfileDragOptions,
    analyze_design,
    build_lattice,
    flat_model_coefficients,
    planform_properties,
    profile_drag,
)
from .components import (
    AeroCoefficientsComp,
    AeroGroup,
    FlatPerformanceComp,
    GeometryComp,
    LatticeMeshComp,
    ProfileDragComp,
    StabilityComp,
    TrajectoryComp,
    VortexLatticeComp,
    check_partials,
    check_totals,
)
from .drivers import MultiObjectiveBayesianDriver
from .flight import (
    BSplineBasis,
    FlatPerformance,
    Mission,
    MissionError,
    TrajectoryOptimizer,
    TrajectoryResult,
    TrajectorySettings,
    Vehicle,
    flat_performance,
    load_mission,
    simulate,
    solve_trajectory,
)

__all__ = [
    "DESIGN_BOUNDS", "NAMED_DESIGNS", "PAPER_REFERENCE_COEFFICIENTS", "VLM_OUTPUTS",
    "DesignOutOfBoundsWarning", "PlanformOptions", "analyze_design", "build_lattice",
    "flat_model_coefficients", "planform_properties", "ProfileDragOptions", "profile_drag",
    "AeroCoefficientsComp", "AeroGroup", "FlatPerformanceComp", "GeometryComp",
    "LatticeMeshComp",
    "ProfileDragComp", "StabilityComp", "TrajectoryComp", "VortexLatticeComp",
    "FlatPerformance", "flat_performance",
    "BSplineBasis", "Mission", "MissionError", "TrajectoryOptimizer", "TrajectoryResult",
    "TrajectorySettings", "Vehicle", "load_mission", "simulate", "solve_trajectory",
    "MultiObjectiveBayesianDriver",
    "restore_after_failed_steps", "restoring_failed_steps", "stop_restoring_failed_steps",
    "check_partials", "check_totals",
]
