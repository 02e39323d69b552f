"""AeroCoefficientsComp: coefficients kL, kD, k_l, k_m, k_n, alpha_0 of the flat model."""

import numpy as np
import openmdao.api as om

from ..aero.coefficients import (
    CALIBRATIONS,
    COEFFICIENT_MODELS,
    COEFFICIENT_NAMES,
    COEFFICIENT_UNITS,
    DRAG_MODELS,
    ZERO_LIFT_ANGLES,
    calibration_factors,
    check_cd0,
    check_model,
    flat_model_coefficients,
)
from ..aero.designs import DEFAULT_X_CG
from ..aero.drag import ProfileDragOptions
from ._options import declare_planform_options, planform_options

_INPUTS = {
    "S": ("m**2", 0.2364, "planform area"),
    "b": ("m", 1.0, "span"),
    "AR": (None, 4.23, "aspect ratio"),
    "MAC": ("m", 0.248, "mean aerodynamic chord"),
    "CL": (None, 0.32, "lift coefficient at cruise"),
    "CL_alpha": ("1/rad", 3.58, "lift-curve slope"),
    "e": (None, 0.98, "span efficiency"),
    "Cl_da_body": ("1/rad", -0.23, "roll per antisymmetric elevon deflection, body axes"),
    "Cm_de": ("1/rad", -0.48, "pitch per symmetric elevon deflection"),
    "Cn_da_body": ("1/rad", -0.017, "yaw per antisymmetric elevon deflection, body axes"),
    "control_fraction": (None, 0.7, "elevon span fraction of the outer wing"),
    "elevon_x_centroid": ("m", 0.366, "x of the right elevon's centroid"),
    "elevon_y_centroid": ("m", 0.347, "y of the right elevon's centroid"),
    "x_cg": ("m", DEFAULT_X_CG, "centre of gravity aft of the root leading edge"),
}
#: the profile drag model's extra input
_CD0 = (None, 0.0132, "zero-lift drag coefficient (the build-up's, or given)")

_SLOPE = ["S", "CL", "CL_alpha", "e", "AR"]  # dCDi/dalpha
_DEPENDS = {
    "paper": {
        "kL": ["S", "CL_alpha"],
        "k_l": ["S", "CL_alpha", "control_fraction", "elevon_y_centroid"],
        "k_m": ["S", "CL_alpha", "control_fraction", "elevon_x_centroid", "x_cg"],
        "k_n": _SLOPE + ["control_fraction", "elevon_y_centroid"],
    },
    "vlm": {
        "kL": ["S", "CL_alpha"],
        "k_l": ["S", "b", "Cl_da_body"],
        "k_m": ["S", "MAC", "Cm_de"],
        "k_n": ["S", "b", "Cn_da_body"],
    },
}
_KD_DEPENDS = {"profile": ["S", "CD0"], "paper": _SLOPE}


class AeroCoefficientsComp(om.ExplicitComponent):
    """Flat-model coefficients (paper eq. 6) of one design.

    Inputs
    ------
    S, b, AR, MAC, CL, CL_alpha, e, Cl_da_body, Cm_de, Cn_da_body, control_fraction,
    elevon_x_centroid, elevon_y_centroid, x_cg (the centre of gravity [m], default 0.13);
    CD0 (the zero-lift drag coefficient, ``drag_model='profile'`` only)

    Outputs
    -------
    kL, kD : kg/m
    k_l, k_m, k_n : kg
    alpha_0 : deg
        Zero-lift angle of attack of the flat model's lift (0 with
        ``zero_lift_angle='none'``).
    kDi : m/kg
        Induced-drag factor ``1 / (q pi e AR)`` of the lattice's polar.
    suction : -
        The leading-edge suction the flight model blends the polar in with (option
        ``leading_edge_suction``; 0 is eq. 6a's tilt, 1 the lattice's polar).

    ``drag_model='profile'`` (default) takes ``kD = q CD0``, the drag at zero lift, which
    is what eq. 6a's kD is; ``'paper'`` the paper's written ``q 2 CL CL_alpha / (pi e
    AR)`` (a slope, which double-counts the lift-dependent drag).
    ``coefficient_model='paper'`` follows the paper's approximations (the pitch lever
    arm is ``elevon_x_centroid - x_cg``; the roll and yaw lever arms are spanwise, from
    the CG on the plane of symmetry), ``'vlm'`` takes the torque coefficients from the
    lattice's elevon derivatives (about the CG: feed it the lattice at the same
    ``x_cg``, as AeroGroup does); ``calibration='paper'`` scales each coefficient (not
    alpha_0) so that the default design at the CG rule (x_cg = 0.13 m) gets the paper's
    published values (the scale is computed once per setting and does not follow x_cg;
    for kD it follows the drag model, ``calibration_cd0`` and ``calibration_drag``).
    The planform options must equal the VLM's (AeroGroup passes them on).
    """

    def initialize(self):
        """Declare the options."""
        declare_planform_options(self.options)
        self.options.declare("coefficient_model", default="paper", values=COEFFICIENT_MODELS,
                             desc="'paper': the paper's approximations; 'vlm': torque "
                                  "coefficients from the lattice's elevon derivatives")
        self.options.declare("drag_model", default="profile", values=DRAG_MODELS,
                             desc="'profile': kD = q CD0 (input CD0); 'paper': the paper's "
                                  "q 2 CL CL_alpha / (pi e AR)")
        self.options.declare("zero_lift_angle", default="lattice", values=ZERO_LIFT_ANGLES,
                             desc="'lattice': alpha_0 = alpha - CL / CL_alpha; 'none': 0, "
                                  "the paper's eq. 6a")
        self.options.declare("calibration", default=None, values=CALIBRATIONS,
                             allow_none=True,
                             desc="None, or 'paper': scale onto the paper's published "
                                  "default-design values")
        self.options.declare("calibration_cd0", default=None, allow_none=True,
                             types=(int, float),
                             desc="the default design's CD0 for calibration='paper' (None: "
                                  "its build-up with the drag options below)")
        self.options.declare("alpha", default=6.0, types=float,
                             desc="angle of attack of the lattice's cruise point [deg]")
        self.options.declare("leading_edge_suction", default=1.0, types=(int, float),
                             lower=0.0, upper=1.0,
                             desc="1: the flat model's drag is the lattice's polar CD0 + CDi; "
                                  "0: eq. 6a's tilt of the normal force (no suction)")
        self.options.declare("density", default=1.225, types=float, lower=0.0,
                             desc="air density [kg/m**3]")
        self.options.declare("calibration_drag", default=None, allow_none=True,
                             types=ProfileDragOptions,
                             desc="the build-up's assumptions for calibration='paper' "
                                  "(None: the defaults)")

    def setup(self):
        """Declare inputs, outputs and partials."""
        o = self.options
        check_model(o["coefficient_model"], o["calibration"], o["drag_model"], None,
                    o["zero_lift_angle"], o["leading_edge_suction"])
        check_cd0(o["calibration_cd0"], o["drag_model"])
        self._inputs = dict(_INPUTS)
        if o["drag_model"] == "profile":
            self._inputs["CD0"] = _CD0
        for name, (units, val, desc) in self._inputs.items():
            self.add_input(name, val=val, units=units, desc=desc)
        for name in COEFFICIENT_NAMES:
            self.add_output(name, val=0.0 if name == "alpha_0" else 0.1,
                            units=COEFFICIENT_UNITS[name],
                            desc=f"flat-model coefficient {name}")
        # suction is the option's value: no input moves it (its derivatives are zero)
        depends = dict(_DEPENDS[o["coefficient_model"]], kD=_KD_DEPENDS[o["drag_model"]])
        for name, wrt in depends.items():
            self.declare_partials(name, wrt, method="cs")
        if o["zero_lift_angle"] == "lattice":
            self.declare_partials("alpha_0", ["CL", "CL_alpha"], method="cs")
        self.declare_partials("kDi", ["S", "e", "AR"], method="cs")
        self._scale = None

    def _factors(self):
        o = self.options
        if o["calibration"] is None:
            return dict.fromkeys(COEFFICIENT_NAMES, 1.0)
        if self._scale is None:
            self._scale = calibration_factors(
                o["coefficient_model"], planform_options(o), o["density"], o["drag_model"],
                None if o["calibration_cd0"] is None else float(o["calibration_cd0"]),
                o["calibration_drag"])
        return self._scale

    def compute(self, inputs, outputs):
        """Compute the outputs."""
        o = self.options
        aero = {name: inputs[name][0] for name in self._inputs}
        aero["mac"] = aero["MAC"]
        if o["drag_model"] == "profile" and not np.real(aero["CD0"]) > 0:
            raise om.AnalysisError(f"{self.msginfo}: CD0 must be positive; got "
                                   f"{np.real(aero['CD0']):.6g}")
        k = flat_model_coefficients(
            aero, aero["control_fraction"], aero["elevon_x_centroid"],
            aero["elevon_y_centroid"], aero["x_cg"], o["density"], o["coefficient_model"],
            o["drag_model"], aero.get("CD0"), o["zero_lift_angle"], o["alpha"],
            float(o["leading_edge_suction"]))
        k["alpha_0"] = k["alpha_0"] * 180.0 / np.pi  # deg at the interface
        scale = self._factors()
        for name in COEFFICIENT_NAMES:
            outputs[name] = k[name] * scale[name]
