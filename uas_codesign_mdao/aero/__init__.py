"""Aerodynamics core: planform, vortex lattice, real-AVL backend, flat-model coefficients.

Pure numpy and SciPy; nothing here imports OpenMDAO. Each name loads its module on
first use (PEP 562), so that reading a constant (``DESIGN_BOUNDS``) does not load the
vortex lattice and SciPy.
"""

from .._lazy import lazy_exports

#: public name -> the module of this package that defines it
_EXPORTS = {
    "BACKENDS": "analysis", "analyze_design": "analysis",
    "CALIBRATIONS": "coefficients", "COEFFICIENT_MODELS": "coefficients",
    "PAPER_REFERENCE_COEFFICIENTS": "coefficients", "flat_model_coefficients": "coefficients",
    "DEFAULT_X_CG": "designs", "NAMED_DESIGNS": "designs",
    "ProfileDragOptions": "drag", "profile_drag": "drag",
    "BOUND_TOLERANCE": "geometry", "DESIGN_BOUNDS": "geometry", "DESIGN_UNITS": "geometry",
    "DesignOutOfBoundsWarning": "geometry", "PlanformOptions": "geometry",
    "build_lattice": "geometry", "check_design": "geometry",
    "planform_properties": "geometry",
    "VLM_OUTPUTS": "vlm", "solve_vlm": "vlm",
}

__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
