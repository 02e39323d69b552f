"""VortexLatticeComp: cruise-point aerodynamics and stability derivatives about the CG."""

import openmdao.api as om

from ..aero.geometry import BOUND_TOLERANCE, DESIGN_BOUNDS
from ..aero.vlm import VLM_OUTPUTS, solve_vlm
from ._options import (
    DESIGN_NAMES,
    add_cg_input,
    add_design_inputs,
    declare_planform_options,
    design_values,
    planform_options,
    with_cg,
)

_UNITS = {"-": None, "1/rad": "1/rad", "m": "m"}
#: finite-difference steps of the AVL backend: half the bound tolerance (deg for angles)
_AVL_STEPS = {name: 0.5 * BOUND_TOLERANCE * (high - low)
              for name, (low, high) in DESIGN_BOUNDS.items()}
_AVL_STEPS["x_cg"] = 1e-4
_CONTROL_OUTPUTS = ("CL_de", "Cm_de", "Cl_da", "Cn_da", "Cl_da_body", "Cn_da_body")
#: outputs that do not depend on the moment reference point: the forces, and the
#: body-axis rolling moments (a reference point moved along x keeps its x axis)
_CG_INDEPENDENT = ("CL", "CL_alpha", "CD_near", "CDi", "CL_ff", "e", "CN_alpha", "CY_beta",
                   "CL_de", "Cl_beta_body", "Cl_da_body")


class VortexLatticeComp(om.ExplicitComponent):
    """Vortex-lattice analysis of one design at the cruise point, moments about the CG.

    The lattice is built from the four design variables with the same geometry core
    as :class:`GeometryComp` (not from its ``mesh`` output), so that the partials are
    a complex step over five inputs rather than over thousands of mesh coordinates.

    Inputs
    ------
    taper [-], sweep_le [deg], twist_tip [deg], control_fraction [-]
    x_cg : m
        Centre of gravity aft of the root leading edge (default 0.13, the CG rule):
        the reference point of every moment output.

    Outputs
    -------
    CL, CDi (Trefftz plane), CL_ff, CD_near, e, Cm : -
    CL_alpha, CN_alpha, Cm_alpha, CY_beta, Cn_beta, Cl_beta (stability axes),
    Cn_beta_body, Cl_beta_body, Cl_p, Cm_q, Cn_r, CL_de, Cm_de (symmetric elevon),
    Cl_da, Cn_da (antisymmetric, stability axes), Cl_da_body, Cn_da_body : 1/rad
    x_np : m, static_margin : -

    Every moment output (Cm, Cm_alpha, Cm_q, Cm_de, the rolling and yawing
    derivatives, x_np, static_margin) is about ``x_cg``: the lattice is solved with
    its reference point there (the damping derivatives are quadratic in it, so no
    transfer formula of the static derivatives would do). Options ``alpha``,
    ``velocity`` and ``density`` fix the cruise point (the coefficients do not depend
    on speed and density: the lattice is inviscid and incompressible).
    ``backend='avl'`` runs real AVL through optvl instead (partials then by central
    differences with steps inside the bound tolerance). Design values up to
    ``BOUND_TOLERANCE`` (1e-4) of their range past a bound are accepted (see
    :class:`GeometryComp`).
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
        add_cg_input(self)
        for name, (unit, desc) in VLM_OUTPUTS.items():
            self.add_output(name, val=0.0, units=_UNITS[unit], desc=desc)
        if self.options["backend"] == "avl":
            from ..aero.avl_backend import import_optvl

            import_optvl()  # fail at setup, with the install hint, not mid-run
            # central differences whose steps stay inside the bound tolerance, so that
            # they evaluate on a bound; AVL's strip layout moves with the elevon edge,
            # so every output depends on control_fraction there
            for wrt in DESIGN_NAMES + ("x_cg",):
                if wrt != "control_fraction":
                    self.declare_partials(list(VLM_OUTPUTS), wrt, method="fd",
                                          form="central", step=_AVL_STEPS[wrt])
            # past a bound of control_fraction the elevon stays where the bound puts it, so
            # a central difference there halves the derivative: compute_partials takes
            # the one-sided difference into the feasible range on a bound
            self.declare_partials(list(VLM_OUTPUTS), "control_fraction")
            return
        # complex step; with only x_cg stepped the lattice stays real (see design_values)
        for name in VLM_OUTPUTS:
            wrt = ["taper", "sweep_le", "twist_tip"]
            # only the elevon derivatives depend on the elevon's extent
            if name in _CONTROL_OUTPUTS:
                wrt.append("control_fraction")
            if name not in _CG_INDEPENDENT:
                wrt.append("x_cg")
            self.declare_partials(name, wrt, method="cs")

    def compute(self, inputs, outputs):
        """Compute the outputs."""
        opts = with_cg(planform_options(self.options), inputs["x_cg"][0])
        design = design_values(self, inputs)
        if self.options["backend"] == "avl":
            from ..aero.avl_backend import solve_avl

            res = solve_avl(*design, alpha=self.options["alpha"], options=opts)
        else:
            res = solve_vlm(*design, alpha=self.options["alpha"], options=opts)
        for name in VLM_OUTPUTS:
            outputs[name] = res[name]

    def compute_partials(self, inputs, partials):
        """AVL backend: d/d control_fraction by differences that stay in its range."""
        if self.options["backend"] != "avl":
            return
        from ..aero.avl_backend import solve_avl

        opts = with_cg(planform_options(self.options), inputs["x_cg"][0])
        taper, sweep_le, twist_tip, f = design_values(self, inputs)
        low, high = DESIGN_BOUNDS["control_fraction"]
        h = _AVL_STEPS["control_fraction"]
        a, b = max(f - h, low), min(f + h, high)  # central inside, one-sided on a bound
        at = [solve_avl(taper, sweep_le, twist_tip, x, alpha=self.options["alpha"],
                        options=opts) for x in (a, b)]
        for name in VLM_OUTPUTS:
            partials[name, "control_fraction"] = (at[1][name] - at[0][name]) / (b - a)
