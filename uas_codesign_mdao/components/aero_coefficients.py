"""AeroCoefficientsComp: coefficients kL, kD, k_l, k_m, k_n of the flat flight model."""

import openmdao.api as om

from ..aero.coefficients import (
    CALIBRATIONS,
    COEFFICIENT_MODELS,
    COEFFICIENT_NAMES,
    COEFFICIENT_UNITS,
    calibration_factors,
    check_model,
    flat_model_coefficients,
)
from ..aero.designs import DEFAULT_X_CG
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

_DRAG = ["S", "CL", "CL_alpha", "e", "AR"]
_DEPENDS = {
    "paper": {
        "kL": ["S", "CL_alpha"],
        "kD": _DRAG,
        "k_l": ["S", "CL_alpha", "control_fraction", "elevon_y_centroid"],
        "k_m": ["S", "CL_alpha", "control_fraction", "elevon_x_centroid", "x_cg"],
        "k_n": _DRAG + ["control_fraction", "elevon_y_centroid"],
    },
    "vlm": {
        "kL": ["S", "CL_alpha"],
        "kD": _DRAG,
        "k_l": ["S", "b", "Cl_da_body"],
        "k_m": ["S", "MAC", "Cm_de"],
        "k_n": ["S", "b", "Cn_da_body"],
    },
}


class AeroCoefficientsComp(om.ExplicitComponent):
    """Flat-model coefficients (paper eq. 6) of one design.

    Inputs
    ------
    S, b, AR, MAC, CL, CL_alpha, e, Cl_da_body, Cm_de, Cn_da_body, control_fraction,
    elevon_x_centroid, elevon_y_centroid, x_cg (the centre of gravity [m], default 0.13)

    Outputs
    -------
    kL, kD : kg/m
    k_l, k_m, k_n : kg

    ``coefficient_model='paper'`` follows the paper's approximations (the pitch lever
    arm is ``elevon_x_centroid - x_cg``; the roll and yaw lever arms are spanwise, from
    the CG on the plane of symmetry), ``'vlm'`` takes the torque coefficients from the
    lattice's elevon derivatives (about the CG: feed it the lattice at the same
    ``x_cg``, as AeroGroup does); ``calibration='paper'`` scales each coefficient so
    that the default design at the CG rule (x_cg = 0.13 m) gets the paper's published
    values (the scale is computed once per lattice setting and does not follow x_cg).
    The planform options must equal the VLM's (AeroGroup passes them on).
    """

    def initialize(self):
        """Declare the options."""
        declare_planform_options(self.options)
        self.options.declare("coefficient_model", default="paper", values=COEFFICIENT_MODELS,
                             desc="'paper': the paper's approximations; 'vlm': torque "
                                  "coefficients from the lattice's elevon derivatives")
        self.options.declare("calibration", default=None, values=CALIBRATIONS,
                             allow_none=True,
                             desc="None, or 'paper': scale onto the paper's published "
                                  "default-design values")
        self.options.declare("density", default=1.225, types=float, lower=0.0,
                             desc="air density [kg/m**3]")

    def setup(self):
        """Declare inputs, outputs and partials."""
        check_model(self.options["coefficient_model"], self.options["calibration"])
        for name, (units, val, desc) in _INPUTS.items():
            self.add_input(name, val=val, units=units, desc=desc)
        for name in COEFFICIENT_NAMES:
            self.add_output(name, val=0.1, units=COEFFICIENT_UNITS[name],
                            desc=f"flat-model coefficient {name}")
        for name, wrt in _DEPENDS[self.options["coefficient_model"]].items():
            self.declare_partials(name, wrt, method="cs")
        self._scale = None

    def _factors(self):
        if self.options["calibration"] is None:
            return dict.fromkeys(COEFFICIENT_NAMES, 1.0)
        if self._scale is None:
            self._scale = calibration_factors(self.options["coefficient_model"],
                                              planform_options(self.options),
                                              self.options["density"])
        return self._scale

    def compute(self, inputs, outputs):
        """Compute the outputs."""
        aero = {name: inputs[name][0] for name in _INPUTS}
        aero["mac"] = aero["MAC"]
        k = flat_model_coefficients(
            aero, aero["control_fraction"], aero["elevon_x_centroid"],
            aero["elevon_y_centroid"], aero["x_cg"], self.options["density"],
            self.options["coefficient_model"])
        scale = self._factors()
        for name in COEFFICIENT_NAMES:
            outputs[name] = k[name] * scale[name]
