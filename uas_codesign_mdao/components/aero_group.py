"""AeroGroup: geometry -> vortex lattice (about the CG) -> flat-model coefficients."""

import openmdao.api as om

from ..aero.coefficients import CALIBRATIONS, COEFFICIENT_MODELS
from ..aero.designs import DEFAULT_X_CG
from ._options import declare_planform_options, pass_planform_options
from .aero_coefficients import AeroCoefficientsComp
from .geometry import GeometryComp
from .vlm import VortexLatticeComp


class AeroGroup(om.Group):
    """The aerodynamic chain of the co-design problem for one design.

    Promoted inputs: ``taper``, ``sweep_le`` [deg], ``twist_tip`` [deg],
    ``control_fraction`` and ``x_cg`` [m], the centre of gravity aft of the root
    leading edge (default 0.13, the CG rule; set, connect or optimize it). Promoted
    outputs: the geometry (``S``, ``MAC``, ``mesh``, ...), every lattice output of
    :class:`VortexLatticeComp`, among them the stability constraints ``Cm_alpha``
    (< 0) and ``Cn_beta`` (> 0), and the flat-model coefficients ``kL``, ``kD``,
    ``k_l``, ``k_m``, ``k_n``.

    The CG is one quantity: every moment output (Cm, Cm_alpha, Cm_q, Cm_de, the
    lateral moments, x_np, static_margin) and the coefficients built on them (k_m
    of both coefficient models, k_n of ``'vlm'``) are about ``x_cg``, with partials.
    The former option ``x_cg`` is refused with a pointer to the input.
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
        """Add the three subsystems, passing the shared options on."""
        planform = pass_planform_options(self.options)
        design = ["taper", "sweep_le", "twist_tip", "control_fraction"]
        self.add_subsystem("geometry", GeometryComp(**planform), promotes=["*"])
        self.add_subsystem(
            "vlm",
            VortexLatticeComp(alpha=self.options["alpha"], velocity=self.options["velocity"],
                              density=self.options["density"], backend=self.options["backend"],
                              **planform),
            promotes_inputs=design + ["x_cg"], promotes_outputs=["*"])
        self.add_subsystem(
            "coefficients",
            AeroCoefficientsComp(coefficient_model=self.options["coefficient_model"],
                                 calibration=self.options["calibration"],
                                 density=self.options["density"], **planform),
            promotes=["*"])
        self.set_input_defaults("x_cg", DEFAULT_X_CG, units="m")
