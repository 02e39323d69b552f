"""AeroGroup: geometry, lattice (about the CG), profile drag, coefficients, level flight."""

import openmdao.api as om

from ..aero.coefficients import (
    CALIBRATIONS,
    COEFFICIENT_MODELS,
    DRAG_MODELS,
    ZERO_LIFT_ANGLES,
    check_cd0,
)
from ..aero.designs import DEFAULT_X_CG
from ..flight.dynamics import PAPER_MASS
from ._options import declare_planform_options, pass_planform_options
from .aero_coefficients import AeroCoefficientsComp
from .geometry import GeometryComp, LatticeMeshComp
from .performance import FlatPerformanceComp
from .profile_drag import DRAG_FIELDS, ProfileDragComp, declare_drag_options, drag_options
from .vlm import VortexLatticeComp


class AeroGroup(om.Group):
    """The aerodynamic chain of the co-design problem for one design.

    Promoted inputs: ``taper``, ``sweep_le`` [deg], ``twist_tip`` [deg],
    ``control_fraction`` and ``x_cg`` [m], the centre of gravity aft of the root
    leading edge (default 0.13, the CG rule; set, connect or optimize it); with
    ``drag_model='profile'`` and a given ``cd0``, also ``CD0`` (set, connect or
    optimize it). Promoted outputs: the planform (``S``, ``MAC``, ..., and with
    ``lattice_outputs=True`` the lattice ``mesh`` and ``elevon_mask``), every
    lattice output of :class:`VortexLatticeComp`, among them the stability constraints
    ``Cm_alpha`` (< 0) and ``Cn_beta`` (> 0), the build-up's ``CD0``, ``S_wet`` and
    ``Re_wing`` (:class:`ProfileDragComp`), the flat-model coefficients ``kL``, ``kD``,
    ``k_l``, ``k_m``, ``k_n``, ``alpha_0`` [deg], ``kDi`` [m/kg], ``suction``, and the flat
    model's level flight
    (:class:`FlatPerformanceComp`: ``alpha_trim``, ``LD_cruise``, ``thrust_cruise``,
    ``LD_max``, ``alpha_LD_max``, ``speed_LD_max``).

    The CG is one quantity: every moment output (Cm, Cm_alpha, Cm_q, Cm_de, the
    lateral moments, x_np, static_margin) and the coefficients built on them (k_m
    of both coefficient models, k_n of ``'vlm'``) are about ``x_cg``, with partials.
    The former option ``x_cg`` is refused with a pointer to the input. Likewise CD0
    is one quantity: the build-up's output, or the given value as an input.
    """

    def initialize(self):
        """Declare the options."""
        declare_planform_options(self.options)
        self.options.declare("alpha", default=6.0, types=float,
                             desc="angle of attack of the cruise point [deg]")
        self.options.declare("velocity", default=22.0, types=float, lower=0.0,
                             desc="cruise speed [m/s] (the build-up's Reynolds numbers and "
                                  "the flat model's trim)")
        self.options.declare("density", default=1.225, types=float, lower=0.0,
                             desc="air density [kg/m**3]")
        self.options.declare("backend", default="builtin", values=("builtin", "avl"),
                             desc="'builtin' vortex lattice or real AVL through optvl")
        self.options.declare("coefficient_model", default="paper", values=COEFFICIENT_MODELS,
                             desc="how the torque coefficients are obtained")
        self.options.declare("drag_model", default="profile", values=DRAG_MODELS,
                             desc="'profile': kD = q CD0, the zero-lift drag (default); "
                                  "'paper': the paper's q 2 CL CL_alpha / (pi e AR)")
        self.options.declare("cd0", default=None, allow_none=True, types=(int, float),
                             desc="a given zero-lift drag coefficient (input CD0) instead "
                                  "of the build-up (drag_model='profile' only)")
        self.options.declare("zero_lift_angle", default="lattice", values=ZERO_LIFT_ANGLES,
                             desc="'lattice': the lattice's zero-lift angle of attack in the "
                                  "flat model (default); 'none': the paper's eq. 6a")
        self.options.declare("calibration", default=None, values=CALIBRATIONS,
                             allow_none=True, desc="None or 'paper'")
        self.options.declare("leading_edge_suction", default=1.0, types=(int, float),
                             lower=0.0, upper=1.0,
                             desc="the flat model's lift-dependent drag: 1, the lattice's "
                                  "polar CD0 + CDi (default); 0, eq. 6a's tilt of the normal "
                                  "force (the output suction carries it to the trajectories)")
        self.options.declare("mass", default=PAPER_MASS, types=float, lower=0.0,
                             desc="vehicle mass of the level-flight trim [kg]")
        self.options.declare("g", default=9.81, types=float, lower=0.0,
                             desc="gravity [m/s**2]")
        self.options.declare("lattice_outputs", default=False, types=bool,
                             desc="also output the lattice (mesh, elevon_mask) for "
                                  "inspection (LatticeMeshComp; nothing consumes it)")
        # the build-up's assumptions; its speed and density are the group's (one cruise
        # point)
        declare_drag_options(self.options, exclude=("velocity", "density"))

    def setup(self):
        """Add the subsystems, passing the shared options on."""
        o = self.options
        check_cd0(o["cd0"], o["drag_model"])
        planform = pass_planform_options(o)
        drag = {name: o[name] for name in DRAG_FIELDS if name not in ("velocity", "density")}
        drag.update(velocity=o["velocity"], density=o["density"])
        design = ["taper", "sweep_le", "twist_tip", "control_fraction"]
        self.add_subsystem("geometry", GeometryComp(**planform), promotes=["*"])
        if o["lattice_outputs"]:
            self.add_subsystem("lattice_mesh", LatticeMeshComp(**planform), promotes=["*"])
        self.add_subsystem(
            "vlm",
            VortexLatticeComp(alpha=o["alpha"], velocity=o["velocity"], density=o["density"],
                              backend=o["backend"], **planform),
            promotes_inputs=design + ["x_cg"], promotes_outputs=["*"])
        build_up = o["drag_model"] == "profile" and o["cd0"] is None
        if build_up:
            self.add_subsystem("profile_drag", ProfileDragComp(**planform, **drag),
                               promotes_inputs=["taper", "sweep_le"], promotes_outputs=["*"])
        self.add_subsystem(
            "coefficients",
            AeroCoefficientsComp(coefficient_model=o["coefficient_model"],
                                 drag_model=o["drag_model"],
                                 zero_lift_angle=o["zero_lift_angle"],
                                 calibration=o["calibration"], calibration_cd0=o["cd0"],
                                 calibration_drag=drag_options(drag), alpha=o["alpha"],
                                 leading_edge_suction=o["leading_edge_suction"],
                                 density=o["density"], **planform),
            promotes=["*"])
        self.add_subsystem("performance",
                           FlatPerformanceComp(mass=o["mass"], g=o["g"], speed=o["velocity"]),
                           promotes=["*"])
        self.set_input_defaults("x_cg", DEFAULT_X_CG, units="m")
        if o["drag_model"] == "profile" and not build_up:
            self.set_input_defaults("CD0", float(o["cd0"]))
