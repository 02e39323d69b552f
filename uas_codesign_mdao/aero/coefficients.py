"""Coefficients of the flat flight model (paper eq. 6) from the aerodynamic analysis.

Pure numpy. With q = rho S / 2 (``docs/modelling.md`` section 4):

* ``kL = q CL_alpha`` and ``kD = q 2 CL CL_alpha / (pi e AR)`` [kg/m] (the paper's
  approximations of dCL/dv and dCD/dv);
* ``coefficient_model='paper'`` (the paper's method): ``k_l = q b f_C CL_alpha``,
  ``k_m = q c f_C CL_alpha``, ``k_n = q b f_C dCD/dv`` [kg], with b and c the
  spanwise and chordwise lever arms from the CG to the elevon centroid;
* ``coefficient_model='vlm'``: the torque coefficients from the lattice's own
  elevon derivatives in body axes, ``k_l = q b |Cl_da|/2``, ``k_m = q MAC |Cm_de|/2``,
  ``k_n = q b Cn_da/2`` with the sign taken relative to the roll authority (the
  factor 1/2 because eq. 6b drives them with d1 -/+ d2 = 2 delta). AVL shows the
  paper's approximation overstates roll authority about 22x and gets the sign of
  the adverse yaw wrong;
* ``calibration='paper'``: every coefficient scaled by the ratio that maps the
  default design at the CG rule (x_cg = 0.13 m) onto the paper's published values
  (constant factors: a calibrated k_m follows a moved CG as the uncalibrated one).
"""

import dataclasses
import functools

import numpy as np

COEFFICIENT_MODELS = ("paper", "vlm")
CALIBRATIONS = (None, "paper")
COEFFICIENT_NAMES = ("kL", "kD", "k_l", "k_m", "k_n")
COEFFICIENT_UNITS = {"kL": "kg/m", "kD": "kg/m", "k_l": "kg", "k_m": "kg", "k_n": "kg"}

#: The paper's published coefficients of its default design (section IV.B).
PAPER_REFERENCE_COEFFICIENTS = {
    "kL": 6.14e-2, "kD": 2.66e-4, "k_l": 4.29e-2, "k_m": 1.46e-2, "k_n": 2.3e-3,
}


def check_model(coefficient_model, calibration):
    """Raise a clear ValueError for unknown model or calibration names."""
    if coefficient_model not in COEFFICIENT_MODELS:
        raise ValueError(
            f"coefficient_model must be one of {COEFFICIENT_MODELS}; got {coefficient_model!r}")
    if calibration not in CALIBRATIONS:
        raise ValueError(f"calibration must be one of {CALIBRATIONS}; got {calibration!r}")


def _sign(x):
    return 1.0 if np.real(x) >= 0 else -1.0


def _abs(x):
    return x * _sign(x)


def flat_model_coefficients(aero, control_fraction, elevon_x_centroid, elevon_y_centroid,
                            x_cg, rho=1.225, coefficient_model="paper"):
    """Uncalibrated kL, kD, k_l, k_m, k_n of one design.

    Parameters
    ----------
    aero : mapping
        Needs S, b, AR, mac, CL, CL_alpha, e and, for ``'vlm'``, Cl_da_body, Cm_de,
        Cn_da_body (as returned by :func:`uas_codesign_mdao.aero.analyze_design`).
    control_fraction : float
        Elevon fraction f_C [-].
    elevon_x_centroid, elevon_y_centroid : float
        Centroid of the right elevon [m].
    x_cg : float
        Centre of gravity [m].
    rho : float
        Air density [kg/m^3].
    coefficient_model : {'paper', 'vlm'}

    Returns
    -------
    dict
        kL, kD [kg/m]; k_l, k_m, k_n [kg].
    """
    check_model(coefficient_model, None)
    q = 0.5 * rho * aero["S"]
    cla = aero["CL_alpha"]
    dcd_dv = 2.0 * aero["CL"] * cla / (np.pi * aero["e"] * aero["AR"])
    out = {"kL": q * cla, "kD": q * dcd_dv}
    if coefficient_model == "paper":
        b_lever = elevon_y_centroid
        c_lever = elevon_x_centroid - x_cg
        out["k_l"] = q * b_lever * control_fraction * cla
        out["k_m"] = q * c_lever * control_fraction * cla
        out["k_n"] = q * b_lever * control_fraction * dcd_dv
    else:
        cl_da = aero["Cl_da_body"]
        out["k_l"] = q * aero["b"] * _abs(cl_da) / 2.0
        out["k_m"] = q * aero["mac"] * _abs(aero["Cm_de"]) / 2.0
        # yaw per unit of the same d1 - d2 that rolls with k_l > 0
        out["k_n"] = -q * aero["b"] * aero["Cn_da_body"] * _sign(cl_da) / 2.0
    return out


def calibration_factors(coefficient_model, options, rho=1.225):
    """Ratios paper / ours of the default design's coefficients, per coefficient.

    The default design is taken at the CG rule (``DEFAULT_X_CG``, the paper's
    vehicle) whatever ``options.x_cg`` says, so the factors are constants: with the
    CG moved, a calibrated ``k_m`` moves as the uncalibrated one does.

    Parameters
    ----------
    coefficient_model : {'paper', 'vlm'}
    options : PlanformOptions
        Lattice and planform settings (the factors depend on them).
    rho : float

    Returns
    -------
    dict
    """
    from .designs import DEFAULT_X_CG

    return _calibration_factors(coefficient_model, dataclasses.replace(options, x_cg=DEFAULT_X_CG),
                                rho)


@functools.lru_cache(maxsize=32)
def _calibration_factors(coefficient_model, options, rho):
    from .designs import NAMED_DESIGNS
    from .geometry import planform_properties
    from .vlm import solve_vlm

    d = NAMED_DESIGNS["default"]
    aero = solve_vlm(options=options, **d)
    geo = planform_properties(d["taper"], d["sweep_le"], d["control_fraction"], options)
    k = flat_model_coefficients(aero, d["control_fraction"], geo.elevon_x_centroid,
                                geo.elevon_y_centroid, options.x_cg, rho, coefficient_model)
    return {name: float(PAPER_REFERENCE_COEFFICIENTS[name] / np.real(k[name]))
            for name in COEFFICIENT_NAMES}
