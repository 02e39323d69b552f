"""AeroGroup: geometry -> vortex lattice -> flat-model coefficients -> stability."""

import openmdao.api as om

from ..aero.coefficients import CALIBRATIONS, COEFFICIENT_MODELS
from ..aero.vlm import VLM_OUTPUTS
from ._options import declare_planform_options, pass_planform_options
from .aero_coefficients import AeroCoefficientsComp
from .geometry import GeometryComp
from .stability import StabilityComp
from .vlm import VortexLatticeComp

# lattice outputs about its reference point, renamed so the CG-based constraint
# outputs of StabilityComp can carry the plain names
_REF_SUFFIXED = ("Cm_alpha", "Cn_beta", "static_margin")


class AeroGroup(om.Group):
    """The aerodynamic chain of the co-design problem for one design.

    Promoted inputs: ``taper``, ``sweep_le`` [deg], ``twist_tip`` [deg],
    ``control_fraction``, ``x_cg`` [m]. Promoted outputs: the geometry (``S``,
    ``MAC``, ``mesh``, ...), every lattice output of :class:`VortexLatticeComp`
    (``Cm_alpha``, ``Cn_beta`` and ``static_margin`` as ``*_ref``, about the lattice
    reference point), the flat-model coefficients ``kL``, ``kD``, ``k_l``, ``k_m``,
    ``k_n`` and the stability constraints ``Cm_alpha`` (< 0) and ``Cn_beta`` (> 0)
    about the CG.
    """

    def initialize(self):
        """Declare the options."""
        declare_planform_options(self.options)
        self.options.declare("alpha", default=6.0, types=float,
                             desc="angle of attack of the cruise point [deg]")
        self.options.declare("velocity", default=22.0, types=float, lower=0.0,
                             desc="cruise speed [m/s]")
        self.options.declare("density", default=1.225, types=float, lower=0.0,
                             desc="air density [kg/m**3]")
        self.options.declare("backend", default="builtin", values=("builtin", "avl"),
                             desc="'builtin' vortex lattice or real AVL through optvl")
        self.options.declare("coefficient_model", default="paper", values=COEFFICIENT_MODELS,
                             desc="how the torque coefficients are obtained")
        self.options.declare("calibration", default=None, values=CALIBRATIONS,
                             allow_none=True, desc="None or 'paper'")

    def setup(self):
        """Add the four subsystems, passing the shared options on."""
        planform = pass_planform_options(self.options)
        design = ["taper", "sweep_le", "twist_tip", "control_fraction"]
        self.add_subsystem("geometry", GeometryComp(**planform), promotes=["*"])
        vlm_out = [(n, f"{n}_ref") if n in _REF_SUFFIXED else n for n in VLM_OUTPUTS]
        self.add_subsystem(
            "vlm",
            VortexLatticeComp(alpha=self.options["alpha"], velocity=self.options["velocity"],
                              density=self.options["density"], backend=self.options["backend"],
                              **planform),
            promotes_inputs=design, promotes_outputs=vlm_out)
        self.add_subsystem(
            "coefficients",
            AeroCoefficientsComp(coefficient_model=self.options["coefficient_model"],
                                 calibration=self.options["calibration"],
                                 density=self.options["density"], **planform),
            promotes=["*"])
        self.add_subsystem(
            "stability",
            StabilityComp(x_ref=self.options["x_cg"], alpha=self.options["alpha"]),
            promotes=["*"])
