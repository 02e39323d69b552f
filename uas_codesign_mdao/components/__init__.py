"""Thin OpenMDAO components over the numerical cores, one per module."""

from .._om_compat import restore_after_failed_steps
from .aero_coefficients import AeroCoefficientsComp
from .aero_group import AeroGroup
from .geometry import GeometryComp
from .performance import FlatPerformanceComp
from .profile_drag import ProfileDragComp
from .stability import StabilityComp
from .trajectory import TrajectoryComp
from .vlm import VortexLatticeComp

# a finite-difference step past a design bound raises; it must not leave the stepped
# value in the model
restore_after_failed_steps()

__all__ = ["AeroCoefficientsComp", "AeroGroup", "FlatPerformanceComp", "GeometryComp",
           "ProfileDragComp", "StabilityComp", "TrajectoryComp", "VortexLatticeComp"]
