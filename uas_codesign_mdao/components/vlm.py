"""VortexLatticeComp: cruise-point aerodynamics and stability derivatives."""

import openmdao.api as om

from ..aero.vlm import VLM_OUTPUTS, solve_vlm
from ._options import add_design_inputs, declare_planform_options, design_values, planform_options

_UNITS = {"-": None, "1/rad": "1/rad", "m": "m"}
_CONTROL_OUTPUTS = ("CL_de", "Cm_de", "Cl_da", "Cn_da", "Cl_da_body", "Cn_da_body")


class VortexLatticeComp(om.ExplicitComponent):
    """Vortex-lattice analysis of one design at the cruise point.

    The lattice is built from the four design variables with the same geometry core
    as :class:`GeometryComp` (not from its ``mesh`` output), so that the partials are
    a complex step over four inputs rather than over thousands of mesh coordinates.

    Inputs
    ------
    taper [-], sweep_le [deg], twist_tip [deg], control_fraction [-]

    Outputs
    -------
    CL, CDi (Trefftz plane), CL_ff, CD_near, e, Cm : -
    CL_alpha, CN_alpha, Cm_alpha (about the option ``x_cg``), CY_beta, Cn_beta,
    Cl_beta (stability axes), Cn_beta_body, Cl_beta_body, Cl_p, Cm_q, Cn_r,
    CL_de, Cm_de (symmetric elevon), Cl_da, Cn_da (antisymmetric, stability axes),
    Cl_da_body, Cn_da_body : 1/rad
    x_np : m, static_margin : - (about ``x_cg``)

    Options ``alpha``, ``velocity`` and ``density`` fix the cruise point (the
    coefficients do not depend on speed and density: the lattice is inviscid and
    incompressible). ``backend='avl'`` runs real AVL through optvl instead
    (partials then by finite differences).
    """

    def initialize(self):
        """Declare the options."""
        declare_planform_options(self.options)
        self.options.declare("alpha", default=6.0, types=float, lower=-20.0, upper=20.0,
                             desc="angle of attack of the cruise point [deg]")
        self.options.declare("velocity", default=22.0, types=float, lower=0.0,
                             desc="cruise speed [m/s] (coefficients do not depend on it)")
        self.options.declare("density", default=1.225, types=float, lower=0.0,
                             desc="air density [kg/m**3] (coefficients do not depend on it)")
        self.options.declare("backend", default="builtin", values=("builtin", "avl"),
                             desc="'builtin' vortex lattice or real AVL through optvl")

    def setup(self):
        """Declare inputs, outputs and partials."""
        add_design_inputs(self)
        for name, (unit, desc) in VLM_OUTPUTS.items():
            self.add_output(name, val=0.0, units=_UNITS[unit], desc=desc)
        if self.options["backend"] == "avl":
            from ..aero.avl_backend import _import_optvl

            _import_optvl()  # fail at setup, with the install hint, not mid-run
            method = dict(method="fd", step=1e-4, form="central")
        else:
            method = dict(method="cs")
        # only the elevon derivatives depend on the elevon's extent
        for name in VLM_OUTPUTS:
            wrt = ["taper", "sweep_le", "twist_tip"]
            if name in _CONTROL_OUTPUTS:
                wrt.append("control_fraction")
            self.declare_partials(name, wrt, **method)

    def compute(self, inputs, outputs):
        """Compute the outputs."""
        opts = planform_options(self.options)
        design = design_values(inputs)
        if self.options["backend"] == "avl":
            from ..aero.avl_backend import solve_avl

            res = solve_avl(*design, alpha=self.options["alpha"], options=opts)
        else:
            res = solve_vlm(*design, alpha=self.options["alpha"], options=opts)
        for name in VLM_OUTPUTS:
            outputs[name] = res[name]
