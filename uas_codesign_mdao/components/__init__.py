"""Thin OpenMDAO components over the numerical cores, one per module."""

from .aero_coefficients import AeroCoefficientsComp
from .aero_group import AeroGroup
from .geometry import GeometryComp, LatticeMeshComp
from .performance import FlatPerformanceComp
from .profile_drag import ProfileDragComp
from .stability import StabilityComp
from .trajectory import TrajectoryComp
from .vlm import VortexLatticeComp

__all__ = ["AeroCoefficientsComp", "AeroGroup", "FlatPerformanceComp", "GeometryComp",
           "LatticeMeshComp", "ProfileDragComp", "StabilityComp", "TrajectoryComp",
           "VortexLatticeComp"]
