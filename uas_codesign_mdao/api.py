"""Public API, used as ``import uas_codesign_mdao.api as uas``."""

from .aero import (
    DESIGN_BOUNDS,
    NAMED_DESIGNS,
    PAPER_REFERENCE_COEFFICIENTS,
    VLM_OUTPUTS,
    DesignOutOfBoundsWarning,
    PlanformOptions,
    analyze_design,
    build_lattice,
    flat_model_coefficients,
    planform_properties,
)
from .components import (
    AeroCoefficientsComp,
    AeroGroup,
    GeometryComp,
    StabilityComp,
    TrajectoryComp,
    VortexLatticeComp,
)
from .drivers import MultiObjectiveBayesianDriver
from .flight import (
    BSplineBasis,
    Mission,
    MissionError,
    TrajectoryOptimizer,
    TrajectoryResult,
    Vehicle,
    load_mission,
    simulate,
    solve_trajectory,
)

__all__ = [
    "DESIGN_BOUNDS", "NAMED_DESIGNS", "PAPER_REFERENCE_COEFFICIENTS", "VLM_OUTPUTS",
    "DesignOutOfBoundsWarning", "PlanformOptions", "analyze_design", "build_lattice",
    "flat_model_coefficients", "planform_properties",
    "AeroCoefficientsComp", "AeroGroup", "GeometryComp", "StabilityComp",
    "TrajectoryComp", "VortexLatticeComp",
    "BSplineBasis", "Mission", "MissionError", "TrajectoryOptimizer", "TrajectoryResult",
    "Vehicle", "load_mission", "simulate", "solve_trajectory",
    "MultiObjectiveBayesianDriver",
]
