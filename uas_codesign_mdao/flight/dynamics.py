"""Forward rigid-body model of the tailless UAS (paper eqs. 5-6, as corrected).

Pure numpy/CasADi/SciPy. Conventions (``docs/modelling.md``):

* world x, y horizontal, z up, gravity ``-g e_z``; body FLU (x forward along the
  thrust line, y left, z up); attitude ZXY, ``R = Rz(psi) Rx(phi) Ry(theta)`` maps
  body to world (theta > 0 is nose down);
* state ``x = [p (3), psi, phi, theta, v (world, 3), omega_b (3)]``, input
  ``u = [omega (rotor speed), delta1, delta2]``, thrust ``T = kT omega^2``;
* ``m p'' = R f_b - m g e_z`` with ``f_b = (T + X) e_x + N e_z``; the normal force
  ``N = -kL V (v_bz + tan(alpha_0) v_bx)`` is taken about the zero-lift line, so that the
  wing lifts ``kL V^2 sin(alpha - alpha_0) / cos(alpha_0)`` (the lift sign that makes it
  lift; the paper prints +kL and has no zero-lift angle, ``alpha_0 = 0``). The axial
  force blends two limits by the leading-edge suction ``S`` (the coefficient
  ``suction``, in [0, 1]), ``X = (1 - S) X_tilt + S X_polar``: ``X_tilt = -kD V v_bx``
  is eq. 6a's (``S = 0``), where the lift-dependent drag is the tilt of N (no suction:
  ``CL^2 / CL_alpha`` and more); ``X_polar = -(kD V^3 + N v_bz + kDi N^2 / V) / v_bx``
  is the axial force that makes the drag (along the velocity) exactly
  ``kD V^2 + kDi N^2 / V^2`` (``S = 1``): the lattice's polar ``CD0 + CDi`` with
  ``kDi = 1 / (q pi e AR)``. In between, the induced-drag factor is
  ``S / (pi e AR) + (1 - S) / CL_alpha``, the leading-edge-suction method of conceptual
  design;
* ``tau_b = V v_bx [k_l (d1 - d2), k_m (d1 + d2), k_n (d1 - d2)] + [0, 0, r_z]``, with
  ``r_z`` the virtual yaw torque of ``yaw_model='augmented'`` (zero otherwise);
* ``I omega_b' = tau_b - omega_b x I omega_b``.
"""

from dataclasses import dataclass, fields

import casadi as ca
import numpy as np
from scipy.integrate import solve_ivp

#: The flat-model coefficients, in the order of the coefficient vector ``k``: kL, kD
#: [kg/m], k_l, k_m, k_n [kg] (paper eq. 6), the zero-lift angle of attack alpha_0
#: [rad] (0 in the paper's eq. 6a: no lift at zero body angle of attack), the
#: induced-drag factor kDi [m/kg] and the leading-edge suction S [-] (0 in eq. 6a; kDi
#: is used only with S > 0).
COEFFICIENT_NAMES = ("kL", "kD", "k_l", "k_m", "k_n", "alpha_0", "kDi", "suction")
NUM_COEFFICIENTS = len(COEFFICIENT_NAMES)
#: abs(alpha_0) accepted [rad]: beyond it the wing is no longer a wing at cruise
ALPHA_0_MAX = np.radians(20.0)
#: Accepted leading-edge suction: [0, 1] and SUCTION_TOLERANCE past either end (for
#: finite-difference steps off the ends; the blend is continued linearly there)
SUCTION_TOLERANCE = 0.01
STATE_NAMES = ("x", "y", "z", "psi", "phi", "theta", "vx", "vy", "vz", "wx", "wy", "wz")


#: The paper's mass properties (section IV.B): m [kg], I_xx, I_yy, I_zz [kg m^2].
PAPER_MASS = 2.50
PAPER_INERTIA = (8.35e-3, 1.18e-2, 1.99e-2)
#: How the principal inertias can be chosen (``Vehicle.from_inertia_model``).
INERTIA_MODELS = ("paper", "plate")


def plate_inertia(mass=PAPER_MASS):
    """Inertia of a uniform flat plate of the default planform, about x_cg = 0.13 m.

    An estimate for studies that change the mass or want the inertias to follow a
    plausible planform distribution; not the default: the paper gives its own values
    (:data:`PAPER_INERTIA`), which are 4-20x smaller (radius of gyration about 6 cm,
    a vehicle whose mass sits near the CG).

    Returns
    -------
    (float, float, float)
        I_xx, I_yy, I_zz [kg m^2] (I_zz = I_xx + I_yy: a plate).
    """
    cr, ct, yb, ys, x_cg = 0.3, 0.141, 0.1, 0.5, 0.13
    t = np.tan(np.radians(37.499))
    y = np.linspace(0.0, ys, 4001)
    chord = np.where(y <= yb, cr, cr + (ct - cr) * (y - yb) / (ys - yb))
    x_le = np.where(y <= yb, 0.0, (y - yb) * t)
    area = 2 * np.trapezoid(chord, y)
    sigma = mass / area
    ixx = 2 * sigma * np.trapezoid(y ** 2 * chord, y)
    # int (x - x_cg)^2 dx over the chord
    x1, x2 = x_le - x_cg, x_le + chord - x_cg
    iyy = 2 * sigma * np.trapezoid((x2 ** 3 - x1 ** 3) / 3, y)
    return float(ixx), float(iyy), float(ixx + iyy)


@dataclass(frozen=True)
class Vehicle:
    """Mass properties and propulsion of the vehicle.

    Attributes
    ----------
    mass : float
        [kg]; the paper's 2.50 kg.
    Ixx, Iyy, Izz : float
        Principal inertias in body axes [kg m^2] (diagonal tensor, paper III.A).
        Defaults: the paper's (section IV.B) 8.35e-3, 1.18e-2, 1.99e-2.
        ``Vehicle.from_inertia_model('plate')`` gives a uniform-plate estimate instead.
    kT : float
        Thrust per rotor speed squared [N/(rad/s)^2] (not given by the paper:
        25 N at 1000 rad/s).
    g : float
        Gravity [m/s^2].
    """

    mass: float = PAPER_MASS
    Ixx: float = PAPER_INERTIA[0]
    Iyy: float = PAPER_INERTIA[1]
    Izz: float = PAPER_INERTIA[2]
    kT: float = 2.5e-5
    g: float = 9.81

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)):
                raise ValueError(f"vehicle.{f.name} must be a number; got {value!r}")
            if not (np.isfinite(value) and value > 0):
                raise ValueError(f"vehicle.{f.name} must be a finite positive number; "
                                 f"got {value!r}")

    @classmethod
    def from_inertia_model(cls, model="paper", **kwargs):
        """A vehicle whose inertias come from ``model``.

        Parameters
        ----------
        model : {'paper', 'plate'}
            ``'paper'``: the paper's values (the default vehicle); ``'plate'``: a uniform
            flat plate of the default planform with the vehicle's mass
            (:func:`plate_inertia`).
        **kwargs
            Other fields (``mass``, ``kT``, ``g``); not ``Ixx``, ``Iyy``, ``Izz``.
        """
        if model not in INERTIA_MODELS:
            raise ValueError(f"vehicle.inertia must be one of {list(INERTIA_MODELS)}; "
                             f"got {model!r}")
        given = sorted({"Ixx", "Iyy", "Izz"} & set(kwargs))
        if given:
            raise ValueError(f"vehicle.{given[0]}: give either the inertias or an inertia "
                             f"model ({model!r}), not both")
        if model == "plate":
            ixx, iyy, izz = plate_inertia(kwargs.get("mass", PAPER_MASS))
            kwargs.update(Ixx=ixx, Iyy=iyy, Izz=izz)
        return cls(**kwargs)

    @property
    def inertia(self):
        """Diagonal of the inertia tensor [kg m^2]."""
        return np.array([self.Ixx, self.Iyy, self.Izz])


def coefficient_vector(coefficients):
    """(kL, kD, k_l, k_m, k_n, alpha_0, kDi, suction) from a mapping or a sequence, validated.

    ``alpha_0`` [rad], ``kDi`` [m/kg] and ``suction`` [-] may be left out (a mapping
    without them, or a sequence of the five coefficients of eq. 6, or of six or seven):
    they are then 0, the paper's eq. 6a. A suction above 0 needs a positive kDi.
    """
    optional = COEFFICIENT_NAMES[5:]
    if isinstance(coefficients, dict):
        missing = [n for n in COEFFICIENT_NAMES[:5] if n not in coefficients]
        if missing:
            raise ValueError(f"coefficients are missing {missing}; need {COEFFICIENT_NAMES} "
                             f"({', '.join(optional)} may be left out: 0)")
        vec = np.array([float(np.real(coefficients.get(n, 0.0))) for n in COEFFICIENT_NAMES])
    else:
        vec = np.asarray(coefficients, dtype=float).ravel()
        if NUM_COEFFICIENTS - len(optional) <= vec.size < NUM_COEFFICIENTS:
            vec = np.append(vec, np.zeros(NUM_COEFFICIENTS - vec.size))
        if vec.size != NUM_COEFFICIENTS:
            raise ValueError(f"coefficients need {NUM_COEFFICIENTS} values {COEFFICIENT_NAMES} "
                             f"(or the first 5 to 7, the rest 0); got {vec.size}")
    if not np.all(np.isfinite(vec)):
        raise ValueError(f"coefficients must be finite; got {dict(zip(COEFFICIENT_NAMES, vec))}")
    for name, value in zip(COEFFICIENT_NAMES[:4], vec[:4]):
        if value <= 0:
            raise ValueError(f"coefficient {name} must be positive; got {float(value)!r}")
    if abs(vec[5]) > ALPHA_0_MAX:
        raise ValueError(f"coefficient alpha_0 (zero-lift angle of attack) must lie in "
                         f"[-{np.degrees(ALPHA_0_MAX):g}, {np.degrees(ALPHA_0_MAX):g}] deg; "
                         f"got {np.degrees(vec[5]):.6g} deg")
    if vec[6] < 0:
        raise ValueError(f"coefficient kDi (induced-drag factor) must be >= 0 [m/kg]; got "
                         f"{float(vec[6])!r}")
    if not -SUCTION_TOLERANCE <= vec[7] <= 1.0 + SUCTION_TOLERANCE:
        raise ValueError(f"coefficient suction (leading-edge suction) must lie in [0, 1]; got "
                         f"{float(vec[7])!r}")
    if vec[7] > 0 and not vec[6] > 0:
        raise ValueError(f"coefficient kDi (induced-drag factor, 1 / (q pi e AR) [m/kg]) must "
                         f"be positive with a leading-edge suction above 0 (suction "
                         f"{vec[7]:g}); give kDi, or suction 0 for the paper's eq. 6a")
    return vec


def axial_force(kL, kD, alpha_0, kDi, suction, speed, vbx, vbz, lib=np):
    """Body-x aerodynamic force X and body-z normal force N of eq. 6a (see the module).

    One source of truth for the forward model, the flat map and the steady-flight
    relations. ``lib`` is numpy or casadi.
    """
    normal = -kL * speed * (vbz + lib.tan(alpha_0) * vbx)
    tilt = -kD * speed * vbx
    polar = -(kD * speed ** 3 + normal * vbz + kDi * normal * normal / speed) / vbx
    return (1.0 - suction) * tilt + suction * polar, normal


def rotation(psi, phi, theta, lib=np):
    """Body-to-world rotation ``Rz(psi) Rx(phi) Ry(theta)`` as a 3x3 nested list."""
    cps, sps = lib.cos(psi), lib.sin(psi)
    cph, sph = lib.cos(phi), lib.sin(phi)
    cth, sth = lib.cos(theta), lib.sin(theta)
    return [
        [cps * cth - sps * sph * sth, -sps * cph, cps * sth + sps * sph * cth],
        [sps * cth + cps * sph * sth, cps * cph, sps * sth - cps * sph * cth],
        [-cph * sth, sph, cph * cth],
    ]


def euler_rates(phi, theta, omega, lib=np):
    """(psi', phi', theta') from body rates for the ZXY sequence (singular at ``|phi| = 90``)."""
    cph, sph = lib.cos(phi), lib.sin(phi)
    cth, sth = lib.cos(theta), lib.sin(theta)
    wx, wy, wz = omega
    dphi = cth * wx + sth * wz
    dpsi = (-sth * wx + cth * wz) / cph
    dtheta = wy - sph * dpsi
    return dpsi, dphi, dtheta


def body_rates(phi, theta, dpsi, dphi, dtheta, lib=np):
    """Body rates from Euler-angle rates (the inverse of :func:`euler_rates`)."""
    cph, sph = lib.cos(phi), lib.sin(phi)
    cth, sth = lib.cos(theta), lib.sin(theta)
    return (cth * dphi - sth * cph * dpsi, dtheta + sph * dpsi, sth * dphi + cth * cph * dpsi)


def _rhs(x, u, r_z, k, veh, lib):
    psi, phi, theta = x[3], x[4], x[5]
    v = (x[6], x[7], x[8])
    w = (x[9], x[10], x[11])
    R = rotation(psi, phi, theta, lib)
    vb = [R[0][i] * v[0] + R[1][i] * v[1] + R[2][i] * v[2] for i in range(3)]
    speed = lib.sqrt(v[0] ** 2 + v[1] ** 2 + v[2] ** 2)
    kL, kD, k_l, k_m, k_n, alpha_0, kDi, suction = k
    thrust = veh.kT * u[0] ** 2
    # normal force about the zero-lift line (alpha_0 = 0: the paper's eq. 6a)
    axial, normal = axial_force(kL, kD, alpha_0, kDi, suction, speed, vb[0], vb[2], lib)
    fb = (thrust + axial, 0.0, normal)
    acc = [(R[i][0] * fb[0] + R[i][2] * fb[2]) / veh.mass for i in range(3)]
    acc[2] = acc[2] - veh.g
    q = speed * vb[0]
    tau = (k_l * q * (u[1] - u[2]), k_m * q * (u[1] + u[2]), k_n * q * (u[1] - u[2]) + r_z)
    inertia = (veh.Ixx, veh.Iyy, veh.Izz)
    Iw = (inertia[0] * w[0], inertia[1] * w[1], inertia[2] * w[2])
    gyro = (w[1] * Iw[2] - w[2] * Iw[1], w[2] * Iw[0] - w[0] * Iw[2], w[0] * Iw[1] - w[1] * Iw[0])
    dw = [(tau[i] - gyro[i]) / inertia[i] for i in range(3)]
    deul = euler_rates(phi, theta, w, lib)
    return list(v) + list(deul) + acc + dw


def state_derivative(x, u, coefficients, vehicle=None, r_z=0.0):
    """dx/dt of the forward model (numpy; x may be (12,) or (12, n) columns).

    Parameters
    ----------
    x : array_like (12,) or (12, n)
        State ``[p, psi, phi, theta, v, omega_b]``.
    u : array_like (3,) or (3, n)
        Input ``[omega, delta1, delta2]`` (rotor speed rad/s, deflections rad).
    coefficients : mapping or sequence
        kL, kD [kg/m]; k_l, k_m, k_n [kg]; alpha_0 [rad], kDi [m/kg], suction [-]
        (optional, 0).
    vehicle : Vehicle, optional
    r_z : float or array
        Virtual yaw torque [N m].

    Returns
    -------
    ndarray shaped like x
    """
    veh = vehicle or Vehicle()
    k = coefficient_vector(coefficients)
    x = np.asarray(x, dtype=float)
    u = np.asarray(u, dtype=float)
    return np.array(_rhs(x, u, r_z, k, veh, np), dtype=float)


def casadi_dynamics(vehicle=None):
    """CasADi function ``f(x[12], u[3], r_z, k[8]) -> dx/dt`` of the forward model."""
    veh = vehicle or Vehicle()
    x = ca.SX.sym("x", 12)
    u = ca.SX.sym("u", 3)
    r_z = ca.SX.sym("r_z")
    k = ca.SX.sym("k", NUM_COEFFICIENTS)
    rhs = _rhs(x, u, r_z, [k[i] for i in range(NUM_COEFFICIENTS)], veh, ca)
    return ca.Function("uas_dynamics", [x, u, r_z, k], [ca.vertcat(*rhs)],
                       ["x", "u", "r_z", "k"], ["xdot"])


def simulate(x0, u_of_t, t_span, coefficients, vehicle=None, r_z_of_t=None, t_eval=None,
             rtol=1e-10, atol=1e-10, method="DOP853"):
    """Integrate the forward model with SciPy's solve_ivp.

    Parameters
    ----------
    x0 : array_like (12,)
        Initial state.
    u_of_t : callable
        ``u_of_t(t) -> [omega, delta1, delta2]``.
    t_span : (float, float)
        Start and end time [s].
    coefficients : mapping or sequence
        kL, kD, k_l, k_m, k_n, alpha_0, kDi, suction (see :func:`coefficient_vector`).
    vehicle : Vehicle, optional
    r_z_of_t : callable, optional
        Virtual yaw torque ``r_z_of_t(t)`` [N m]; none (zero) if omitted.
    t_eval : array_like, optional
        Output times.
    rtol, atol : float
        Integrator tolerances (the flyability check uses 1e-10).
    method : str
        solve_ivp method (DOP853: 8th-order Runge-Kutta).

    Returns
    -------
    scipy.integrate.OdeResult
        ``t`` and ``y`` (12, len(t)).
    """
    veh = vehicle or Vehicle()
    k = coefficient_vector(coefficients)

    def rhs(t, x):
        r_z = r_z_of_t(t) if r_z_of_t is not None else 0.0
        return np.array(_rhs(x, np.asarray(u_of_t(t), dtype=float), r_z, k, veh, np))

    return solve_ivp(rhs, t_span, np.asarray(x0, dtype=float), method=method, rtol=rtol,
                     atol=atol, t_eval=t_eval, dense_output=False)
