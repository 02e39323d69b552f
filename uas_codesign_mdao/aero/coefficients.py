"""Coefficients of the flat flight model (paper eq. 6) from the aerodynamic analysis.

Pure numpy. With q = rho S / 2 (``docs/modelling.md`` section 4):

* ``kL = q CL_alpha`` [kg/m] (the paper's approximation of dCL/dv);
* ``drag_model='profile'`` (default): ``kD = q CD0`` [kg/m], the zero-lift drag
  coefficient (``aero/drag.py``'s build-up, or a given CD0). In eq. 6a the axial force
  at zero angle of attack is ``kD V^2``, and the lift-dependent drag already comes from
  the tilt of the ``kL`` normal force; ``'paper'`` keeps the paper's written
  ``kD = q 2 CL CL_alpha / (pi e AR)``, the slope dCDi/dalpha, which counts the
  lift-dependent drag a second time (best L/D about 2 on the default design);
* ``kDi = 1 / (q pi e AR)`` [m/kg], the lattice's induced drag ``CDi = CL^2 / (pi e
  AR)`` per normal force squared, and ``suction`` [-], the leading-edge suction the
  flight model blends it in with (``leading_edge_suction``: 1, the lattice's polar, by
  default; 0 is eq. 6a, whose lift-dependent drag is the tilt of the normal force);
* ``zero_lift_angle='lattice'`` (default): ``alpha_0 = alpha - CL / CL_alpha`` [rad],
  the zero-lift angle of attack of the lattice's lift line through the cruise point
  (twist and the planform's incidence act in the flat model through it); ``'none'``:
  0, the paper's eq. 6a (no lift at zero body angle of attack);
* ``coefficient_model='paper'`` (the paper's method): ``k_l = q b f_C CL_alpha``,
  ``k_m = q c f_C CL_alpha``, ``k_n = q b f_C dCD/dv`` [kg], with b and c the
  spanwise and chordwise lever arms from the CG to the elevon centroid and dCD/dv the
  paper's slope ``2 CL CL_alpha / (pi e AR)`` whatever the drag model (an elevon's
  deflection changes the lift, and its drag follows the lift-dependent slope);
* ``coefficient_model='vlm'``: the torque coefficients from the lattice's own
  elevon derivatives in body axes, ``k_l = q b |Cl_da|/2``, ``k_m = q MAC |Cm_de|/2``,
  ``k_n = q b Cn_da/2`` with the sign taken relative to the roll authority (the
  factor 1/2 because eq. 6b drives them with d1 -/+ d2 = 2 delta). AVL shows the
  paper's approximation overstates roll authority about 22x and gets the sign of
  the adverse yaw wrong;
* ``calibration='paper'``: every published coefficient scaled by the ratio that maps
  the default design at the CG rule (x_cg = 0.13 m) onto the paper's published values
  (constant factors: a calibrated k_m follows a moved CG as the uncalibrated one);
  alpha_0 keeps its value and kDi, a factor over q, the inverse of kL's (as if the
  calibration changed q).
"""

import dataclasses
import functools

import numpy as np

COEFFICIENT_MODELS = ("paper", "vlm")
CALIBRATIONS = (None, "paper")
DRAG_MODELS = ("profile", "paper")
ZERO_LIFT_ANGLES = ("lattice", "none")
#: the flight core's coefficient vector, in its order (alpha_0 in rad there)
COEFFICIENT_NAMES = ("kL", "kD", "k_l", "k_m", "k_n", "alpha_0", "kDi", "suction")
#: units at the OpenMDAO interface (angles in degrees)
COEFFICIENT_UNITS = {"kL": "kg/m", "kD": "kg/m", "k_l": "kg", "k_m": "kg", "k_n": "kg",
                     "alpha_0": "deg", "kDi": "m/kg", "suction": None}

#: The paper's published coefficients of its default design (section IV.B).
PAPER_REFERENCE_COEFFICIENTS = {
    "kL": 6.14e-2, "kD": 2.66e-4, "k_l": 4.29e-2, "k_m": 1.46e-2, "k_n": 2.3e-3,
}


def check_model(coefficient_model, calibration, drag_model="profile", cd0=None,
                zero_lift_angle="lattice", leading_edge_suction=1.0):
    """Raise a clear ValueError for unknown model names or a value out of its range."""
    if coefficient_model not in COEFFICIENT_MODELS:
        raise ValueError(
            f"coefficient_model must be one of {COEFFICIENT_MODELS}; got {coefficient_model!r}")
    if calibration not in CALIBRATIONS:
        raise ValueError(f"calibration must be one of {CALIBRATIONS}; got {calibration!r}")
    if drag_model not in DRAG_MODELS:
        raise ValueError(f"drag_model must be one of {DRAG_MODELS}; got {drag_model!r}")
    if zero_lift_angle not in ZERO_LIFT_ANGLES:
        raise ValueError(f"zero_lift_angle must be one of {ZERO_LIFT_ANGLES}; got "
                         f"{zero_lift_angle!r}")
    check_cd0(cd0, drag_model)
    if (isinstance(leading_edge_suction, bool)
            or not isinstance(leading_edge_suction, (int, float, np.floating))
            or not 0.0 <= leading_edge_suction <= 1.0):
        raise ValueError(f"leading_edge_suction must be a number in [0, 1] (0: eq. 6a's tilt, "
                         f"1: the lattice's polar); got {leading_edge_suction!r}")


#: a given zero-lift drag coefficient must lie in this range [-]
CD0_RANGE = (1e-4, 0.2)


def check_cd0(cd0, drag_model="profile"):
    """``cd0`` is None (the build-up) or a number in :data:`CD0_RANGE`, for 'profile' only."""
    if cd0 is None:
        return
    if drag_model != "profile":
        raise ValueError(f"cd0 applies to drag_model='profile' only (drag_model "
                         f"{drag_model!r} takes kD from the paper's formula); got cd0={cd0!r}")
    low, high = CD0_RANGE
    if (isinstance(cd0, bool) or not isinstance(cd0, (int, float, np.floating))
            or not low <= cd0 <= high):
        raise ValueError(f"cd0 (zero-lift drag coefficient) must be a number in [{low:g}, "
                         f"{high:g}]; got {cd0!r}")


def _sign(x):
    return 1.0 if np.real(x) >= 0 else -1.0


def _abs(x):
    return x * _sign(x)


def flat_model_coefficients(aero, control_fraction, elevon_x_centroid, elevon_y_centroid,
                            x_cg, rho=1.225, coefficient_model="paper", drag_model="profile",
                            cd0=None, zero_lift_angle="lattice", alpha=6.0,
                            leading_edge_suction=1.0):
    """Uncalibrated kL, kD, k_l, k_m, k_n and alpha_0 of one design.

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
    drag_model : {'profile', 'paper'}
        ``'profile'``: ``kD = q cd0``; ``'paper'``: the paper's ``q dCDi/dalpha``.
    cd0 : float
        Zero-lift drag coefficient [-]; required by ``'profile'`` (e.g. the
        ``CD0`` of :func:`~uas_codesign_mdao.aero.drag.profile_drag`).
    zero_lift_angle : {'lattice', 'none'}
    alpha : float
        Angle of attack of the lattice's cruise point [deg] (where ``CL`` was taken).
    leading_edge_suction : float
        In [0, 1]: 0 is eq. 6a's tilt, 1 the lattice's polar (the default).

    Returns
    -------
    dict
        kL, kD [kg/m]; k_l, k_m, k_n [kg]; alpha_0 [rad]; kDi [m/kg]; suction [-].
    """
    check_model(coefficient_model, None, drag_model, None, zero_lift_angle,
                leading_edge_suction)
    q = 0.5 * rho * aero["S"]
    cla = aero["CL_alpha"]
    dcd_dv = 2.0 * aero["CL"] * cla / (np.pi * aero["e"] * aero["AR"])
    if drag_model == "profile":
        if cd0 is None:
            raise ValueError("drag_model='profile' needs cd0 (the zero-lift drag coefficient)")
        kD = q * cd0
    else:
        kD = q * dcd_dv
    out = {"kL": q * cla, "kD": kD}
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
    out["alpha_0"] = (alpha * np.pi / 180.0 - aero["CL"] / cla
                      if zero_lift_angle == "lattice" else 0.0 * cla)
    out["kDi"] = 1.0 / (q * np.pi * aero["e"] * aero["AR"])
    out["suction"] = float(leading_edge_suction)
    return out


def calibration_factors(coefficient_model, options, rho=1.225, drag_model="profile",
                        cd0=None, drag_options=None):
    """Ratios paper / ours of the default design's coefficients, per coefficient.

    The default design is taken at the CG rule (``DEFAULT_X_CG``, the paper's
    vehicle) whatever ``options.x_cg`` says, so the factors are constants: with the
    CG moved, a calibrated ``k_m`` moves as the uncalibrated one does. ``kD``'s factor
    follows the drag model (and ``cd0``, or the build-up's ``drag_options``), so that
    the calibrated default design gets the published kD under either; alpha_0 (which
    the paper does not publish) keeps its factor 1.

    Parameters
    ----------
    coefficient_model : {'paper', 'vlm'}
    options : PlanformOptions
        Lattice and planform settings (the factors depend on them).
    rho : float
    drag_model : {'profile', 'paper'}
    cd0 : float, optional
        A given zero-lift drag coefficient (None: the build-up of the default design).
    drag_options : ProfileDragOptions, optional
        The build-up's assumptions.

    Returns
    -------
    dict
    """
    from .designs import DEFAULT_X_CG

    return _calibration_factors(coefficient_model, dataclasses.replace(options, x_cg=DEFAULT_X_CG),
                                rho, drag_model, cd0, drag_options)


@functools.lru_cache(maxsize=32)
def _calibration_factors(coefficient_model, options, rho, drag_model, cd0, drag_options):
    from .designs import NAMED_DESIGNS
    from .drag import profile_drag
    from .geometry import planform_properties
    from .vlm import solve_vlm

    d = NAMED_DESIGNS["default"]
    aero = solve_vlm(options=options, **d)
    geo = planform_properties(d["taper"], d["sweep_le"], d["control_fraction"], options)
    if drag_model == "profile" and cd0 is None:
        cd0 = profile_drag(d["taper"], d["sweep_le"], options, drag_options)["CD0"]
    k = flat_model_coefficients(aero, d["control_fraction"], geo.elevon_x_centroid,
                                geo.elevon_y_centroid, options.x_cg, rho, coefficient_model,
                                drag_model, cd0)
    factors = {name: float(PAPER_REFERENCE_COEFFICIENTS[name] / np.real(k[name]))
               for name in PAPER_REFERENCE_COEFFICIENTS}
    return {**factors, "alpha_0": 1.0, "kDi": 1.0 / factors["kL"], "suction": 1.0}
