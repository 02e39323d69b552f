"""Steady flight of the flat model (eq. 6a): trim, lift-to-drag ratio, sanity checks.

Pure numpy, in closed form (complex-step safe). Wings level, no sideslip, angle of
attack ``a``, ``u = tan(a)``, ``t0 = tan(alpha_0)``; the airframe's forces per unit
``V^2`` (the thrust excluded), from the body force of :mod:`.dynamics`::

    normal (body z)  N = kL cos(a) (u - t0)        axial (body x)  X = -kD cos(a)
    lift  L = X sin(a) + N cos(a) = cos(a)^2 ((kL - kD) u - kL t0)
    drag  D = N sin(a) - X cos(a) = cos(a)^2 (kD + kL u^2 - kL t0 u)

so ``kD / q`` is the drag coefficient at zero lift (``a = alpha_0``, up to
``cos(alpha_0)^2``) and the lift-dependent drag comes from the tilt of the normal force
(eq. 6a has no leading-edge suction: its induced drag is ``CL^2 / CL_alpha`` plus
``CL alpha_0``, not the lattice's ``CL^2 / (pi e AR)``). A leading-edge suction ``S``
blends in the axial force that makes the drag the lattice's polar,
``D = kD + kDi n^2`` with ``n = kL cos(a) (u - t0)`` the normal force per V^2, and
``L = n / cos(a) - D u``: lift and drag are ``(1 - S)`` times eq. 6a's plus ``S`` times
these.

* Level flight at speed ``V`` (the thrust along the body axis: ``T cos(a) = D V^2``,
  ``T sin(a) + L V^2 = m g``): ``kL V^2 (u - t0) = m g``, the trim angle of attack.
* Best lift-to-drag ratio over ``a`` (independent of the speed): the root of
  ``P kL u^2 - 2 kL^2 t0 u + kL^2 t0^2 - P kD = 0`` with ``P = kL - kD``,
  ``u* = (kL^2 t0 + sqrt(kL kD (kL^2 t0^2 + P^2))) / (P kL)``
  (``sqrt(kD / kL)`` without a zero-lift angle) when ``S = 0``; with suction by a
  bounded scalar maximization, then one Newton step in the given (possibly
  complex-step) arithmetic, so that its derivatives are the implicit function
  theorem's.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from .dynamics import Vehicle, coefficient_vector

#: The cruise point of the paper (section IV.B): 22 m/s.
CRUISE_SPEED = 22.0
#: Best L/D outside this range is not a small aircraft's (the sanity check warns).
PLAUSIBLE_LD = (4.0, 25.0)


def _forces(u, kL, kD, t0, kDi=0.0, suction=0.0):
    """Lift and drag per V^2 at tan(alpha) = u (the module docstring)."""
    c2 = 1.0 / (1.0 + u * u)
    lift, drag = c2 * ((kL - kD) * u - kL * t0), c2 * (kD + kL * u * u - kL * t0 * u)
    if _is_zero(suction):
        return lift, drag
    n = kL * (u - t0) / np.sqrt(1.0 + u * u)
    polar = kD + kDi * n * n
    return ((1.0 - suction) * lift + suction * (n * np.sqrt(1.0 + u * u) - polar * u),
            (1.0 - suction) * drag + suction * polar)


def _is_zero(value):
    # exactly zero and not complex-stepped: eq. 6a alone (closed forms)
    return not np.iscomplexobj(value) and value == 0.0


def _best_with_suction(kL, kD, t0, kDi, suction):
    """tan(alpha) of the best L/D of the polar model (see the module docstring)."""

    def ratio(u, *k):
        lift, drag = _forces(u, *k)
        return lift / drag

    real = tuple(float(np.real(v)) for v in (kL, kD, t0, kDi, suction))
    # the polar holds at moderate angles: search from alpha_0 to 40 deg (at high angles
    # the normal force saturates and L/D rises again, an artifact beyond the model)
    grid = np.linspace(np.arctan(real[2]), np.radians(40.0), 801)
    i = int(np.argmax(ratio(np.tan(grid), *real)))
    lo, hi = np.tan(grid[max(i - 1, 0)]), np.tan(grid[min(i + 1, grid.size - 1)])
    res = minimize_scalar(lambda u: -ratio(u, *real), bounds=(lo, hi), method="bounded",
                          options=dict(xatol=1e-13))
    u, d = float(res.x), 1e-5 * (1.0 + abs(float(res.x)))
    up, mid, down = (ratio(v, kL, kD, t0, kDi, suction) for v in (u + d, u, u - d))
    return u - (up - down) / (2.0 * d) / np.real((up - 2.0 * mid + down) / (d * d))


@dataclass(frozen=True)
class FlatPerformance:
    """Steady level flight of the flat model.

    Attributes
    ----------
    speed : float
        Cruise speed the trim is taken at [m/s].
    alpha_trim : float
        Angle of attack of level flight at ``speed`` [rad].
    LD_cruise : float
        Lift-to-drag ratio there [-].
    thrust_cruise : float
        Thrust of level flight at ``speed`` [N].
    LD_max : float
        Best lift-to-drag ratio [-].
    alpha_LD_max : float
        Its angle of attack [rad].
    speed_LD_max : float
        Speed of level flight at the best L/D [m/s] (best-glide speed).
    """

    speed: float
    alpha_trim: float
    LD_cruise: float
    thrust_cruise: float
    LD_max: float
    alpha_LD_max: float
    speed_LD_max: float


def flat_performance(coefficients, vehicle=None, speed=CRUISE_SPEED):
    """Trim at ``speed`` and the best L/D of the flat model (closed forms).

    Parameters
    ----------
    coefficients : mapping or sequence
        kL, kD, k_l, k_m, k_n, alpha_0, kDi, suction (the torque coefficients do not
        matter; alpha_0 in rad), validated by :func:`~.dynamics.coefficient_vector`.
    vehicle : Vehicle, optional
        Its mass and gravity (default: the paper's vehicle).
    speed : float
        Cruise speed [m/s].

    Returns
    -------
    FlatPerformance
    """
    veh = vehicle or Vehicle()
    k = coefficient_vector(coefficients)
    return level_flight(k[0], k[1], k[5], veh.mass * veh.g, speed, k[6], k[7])


def level_flight(kL, kD, alpha_0, weight, speed=CRUISE_SPEED, kDi=0.0, suction=0.0):
    """:func:`flat_performance` on plain numbers (complex-step values kept).

    Parameters
    ----------
    kL, kD : float
        [kg/m]; ``kL > kD > 0``.
    alpha_0 : float
        Zero-lift angle of attack [rad].
    weight : float
        m g [N].
    speed : float
        [m/s].
    kDi : float, optional
        Induced-drag factor [m/kg] of the lattice's polar.
    suction : float, optional
        Leading-edge suction [-]: 0 is eq. 6a's tilt, 1 the lattice's polar.

    Returns
    -------
    FlatPerformance
    """
    t0 = np.tan(alpha_0)
    u_trim = t0 + weight / (kL * speed ** 2)
    lift, drag = _forces(u_trim, kL, kD, t0, kDi, suction)
    if _is_zero(suction):
        p = kL - kD
        u_best = (kL * kL * t0 + np.sqrt(kL * kD * (kL * kL * t0 * t0 + p * p))) / (p * kL)
    else:
        u_best = _best_with_suction(kL, kD, t0, kDi, suction)
    lift_best, drag_best = _forces(u_best, kL, kD, t0, kDi, suction)
    return FlatPerformance(
        speed=speed, alpha_trim=np.arctan(u_trim), LD_cruise=lift / drag,
        # T cos(a) = D V^2
        thrust_cruise=drag * speed ** 2 * np.sqrt(1.0 + u_trim * u_trim),
        LD_max=lift_best / drag_best, alpha_LD_max=np.arctan(u_best),
        speed_LD_max=np.sqrt(weight / (kL * (u_best - t0))))


def sanity_findings(performance, alpha_max, name="design"):
    """What makes a flat model implausible, as one-line messages (empty: none).

    Best L/D outside :data:`PLAUSIBLE_LD`, or a trim angle of attack at the cruise speed
    beyond ``alpha_max`` [rad] (the aircraft cannot cruise there within its limits).
    """
    p = performance
    low, high = PLAUSIBLE_LD
    found = []
    if not low <= float(np.real(p.LD_max)) <= high:
        found.append(f"{name}: the flat model's best L/D is {float(np.real(p.LD_max)):.2f}, "
                     f"outside the {low:g}-{high:g} of a small aircraft (at alpha "
                     f"{np.degrees(float(np.real(p.alpha_LD_max))):.1f} deg): its drag or "
                     "lift coefficient is not this aircraft's")
    alpha = float(np.real(p.alpha_trim))
    if alpha > alpha_max:
        found.append(f"{name}: level flight at {p.speed:g} m/s needs alpha "
                     f"{np.degrees(alpha):.1f} deg, beyond the alpha limit "
                     f"{np.degrees(alpha_max):g} deg: the wing is too small or lifts too "
                     "little for this mass")
    return found
