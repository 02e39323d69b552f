"""Thin OpenMDAO components over the numerical cores, one per module.

Also the derivative checks (:mod:`.checks`) the package runs on them, for yours.
"""

from .aero_coefficients import AeroCoefficientsComp
from .aero_group import AeroGroup
from .checks import check_partials, check_totals
from .geometry import GeometryComp, LatticeMeshComp
from .performance import FlatPerformanceComp
from .profile_drag import ProfileDragComp
from .stability import StabilityComp
from .trajectory import TrajectoryComp
from .vlm import VortexLatticeComp

__all__ = ["AeroCoefficientsComp", "AeroGroup", "FlatPerformanceComp", "GeometryComp",
           "LatticeMeshComp", "ProfileDragComp", "StabilityComp", "TrajectoryComp",
           "VortexLatticeComp", "check_partials", "check_totals"]
