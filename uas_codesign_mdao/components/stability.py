"""StabilityComp: static stability derivatives moved from one reference point to the CG."""

import numpy as np
import openmdao.api as om

from ..aero.designs import DEFAULT_X_CG


class StabilityComp(om.ExplicitComponent):
    """Pitch and yaw stiffness and static margin about the CG ``x_cg``.

    For derivatives computed about another reference point ``x_ref`` (an option:
    the reference of the inputs, for example an AVL run's ``Xref``): they are moved
    exactly to the CG input with the normal- and side-force slopes:
    ``Cm_alpha = Cm_alpha_ref + (x_cg - x_ref) CN_alpha / MAC`` and
    ``Cn_beta = Cn_beta_ref + cos(alpha) (x_cg - x_ref) CY_beta / b``.
    :class:`AeroGroup` does not need it: its lattice is solved about its ``x_cg``
    input, so every moment output (damping and control derivatives too, which these
    formulas do not move) is about the CG.

    Inputs
    ------
    Cm_alpha_ref, Cn_beta_ref, CN_alpha, CL_alpha, CY_beta : 1/rad
    MAC, b, x_cg : m

    Outputs
    -------
    Cm_alpha : 1/rad
        Pitch stiffness about the CG; longitudinally stable when < 0.
    Cn_beta : 1/rad
        Yaw stiffness (stability axes) about the CG; directionally stable when > 0.
    static_margin : -
        -Cm_alpha / CL_alpha (AVL's definition), as a fraction of the MAC.
    """

    def initialize(self):
        """Declare the options."""
        self.options.declare("x_ref", default=DEFAULT_X_CG, types=float,
                             desc="reference point of the input derivatives [m]")
        self.options.declare("alpha", default=6.0, types=float,
                             desc="angle of attack of the cruise point [deg]")

    def setup(self):
        """Declare inputs, outputs and partials."""
        self.add_input("Cm_alpha_ref", val=-0.46, units="1/rad",
                       desc="pitch stiffness about x_ref")
        self.add_input("Cn_beta_ref", val=0.004, units="1/rad",
                       desc="yaw stiffness about x_ref, stability axes")
        self.add_input("CN_alpha", val=3.55, units="1/rad", desc="normal-force slope")
        self.add_input("CL_alpha", val=3.58, units="1/rad", desc="lift-curve slope")
        self.add_input("CY_beta", val=-0.001, units="1/rad", desc="side-force derivative")
        self.add_input("MAC", val=0.248, units="m", desc="mean aerodynamic chord")
        self.add_input("b", val=1.0, units="m", desc="span")
        self.add_input("x_cg", val=self.options["x_ref"], units="m",
                       desc="centre of gravity aft of the root leading edge")
        self.add_output("Cm_alpha", val=-0.46, units="1/rad",
                        desc="pitch stiffness about the CG (stable < 0)")
        self.add_output("Cn_beta", val=0.004, units="1/rad",
                        desc="yaw stiffness about the CG, stability axes (stable > 0)")
        self.add_output("static_margin", val=0.13, desc="static margin, fraction of MAC")
        self.declare_partials("Cm_alpha", ["Cm_alpha_ref", "CN_alpha", "MAC", "x_cg"])
        self.declare_partials("Cn_beta", ["Cn_beta_ref", "CY_beta", "b", "x_cg"])
        self.declare_partials("static_margin",
                              ["Cm_alpha_ref", "CN_alpha", "MAC", "x_cg", "CL_alpha"])

    def compute(self, inputs, outputs):
        """Compute the outputs."""
        dx = inputs["x_cg"] - self.options["x_ref"]
        ca = np.cos(np.deg2rad(self.options["alpha"]))
        cma = inputs["Cm_alpha_ref"] + dx * inputs["CN_alpha"] / inputs["MAC"]
        outputs["Cm_alpha"] = cma
        outputs["Cn_beta"] = inputs["Cn_beta_ref"] + ca * dx * inputs["CY_beta"] / inputs["b"]
        outputs["static_margin"] = -cma / inputs["CL_alpha"]

    def compute_partials(self, inputs, J):
        """Analytic partial derivatives."""
        dx = inputs["x_cg"] - self.options["x_ref"]
        ca = np.cos(np.deg2rad(self.options["alpha"]))
        mac, b = inputs["MAC"], inputs["b"]
        cna, cyb, cla = inputs["CN_alpha"], inputs["CY_beta"], inputs["CL_alpha"]
        cma = inputs["Cm_alpha_ref"] + dx * cna / mac
        dcma = {"Cm_alpha_ref": 1.0, "CN_alpha": dx / mac, "MAC": -dx * cna / mac ** 2,
                "x_cg": cna / mac}
        for name, val in dcma.items():
            J["Cm_alpha", name] = val
            J["static_margin", name] = -val / cla
        J["static_margin", "CL_alpha"] = cma / cla ** 2
        J["Cn_beta", "Cn_beta_ref"] = 1.0
        J["Cn_beta", "CY_beta"] = ca * dx / b
        J["Cn_beta", "b"] = -ca * dx * cyb / b ** 2
        J["Cn_beta", "x_cg"] = ca * cyb / b
