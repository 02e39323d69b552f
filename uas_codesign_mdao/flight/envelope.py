"""The steady flight envelope of a flat model: level flight, turns, climbs.

Pure numpy/SciPy; nothing here imports OpenMDAO. :func:`steady_envelope` gives the
speeds of level flight, the least thrust, the tightest level turns (at the bank and
angle-of-attack limits, and sustained within thrust_max) and the steepest steady climb
of one set of flat-model coefficients on a mission's vehicle and limits; the pre-check
(:mod:`.precheck`) and the envelope start of the trajectory guesses read it.

Relations (the model of :mod:`.dynamics`: body force
``(T - kD V v_bx, 0, -kL V (v_bz + t0 v_bx))`` with ``t0 = tan(alpha_0)``,
``alpha = atan2(-v_bz, v_bx)``, ``beta = asin(v_by / V)``, weight ``W = m g``), with
beta = 0, along and normal to the velocity in the symmetry plane::

    F_t = T cos(a) - V^2 A(a),  A = kD cos(a)^2 + kL sin(a)^2 - kL t0 sin(a) cos(a)
    F_n = T sin(a) + V^2 B(a),  B = (kL - kD) sin(a) cos(a) - kL t0 cos(a)^2

(with a leading-edge suction ``S > 0``, the blend ``(1 - S)`` times these plus ``S``
times the lattice's polar, ``A = kD + kDi n^2`` with ``n = kL (sin(a) - t0 cos(a))``
and ``B = (n - A sin(a)) / cos(a)``; every relation below holds with the blended A and
B, and the energy bound's ``c`` blends likewise with the polar's ``kD``)

* steady level flight (``F_t = 0``, ``F_n = W``): ``kL V^2 (tan(a) - t0) = W`` and
  ``T = V^2 A(a) / cos(a)``; slowest at alpha_max,
  ``V_min = sqrt(W / (kL (tan(alpha_max) - t0)))``;
* level turn at bank ``phi``: load factor ``n = 1 / cos(phi)``,
  ``kL V^2 (tan(a) - t0) = n W``,
  radius ``R = V^2 / (g tan(phi))``. At bank_max and alpha_max (the tightest steady
  level turn those two limits allow, thrust_max aside): ``V_b = V_min / sqrt(cos(bank_max))``,
  ``R_b = V_b^2 / (g tan(bank_max))``. Sustained: alpha also limited by
  ``T(V, a) <= thrust_max``, the radius minimized over V;
* steady climb at flight-path angle ``gamma``: ``F_t = W sin(gamma)``,
  ``F_n = W cos(gamma)``; the steepest over ``thrust_min <= T <= thrust_max``,
  ``0 <= a <= alpha_max`` and ``V >= V_min``;
* energy: ``d/dt (m V^2 / 2 + m g z) = T v_bx - V (kD v_bx^2 + kL v_bz^2 +
  kL t0 v_bx v_bz) <= T_max V - c V^3`` with ``c = lambda cos(beta)^2`` and ``lambda``
  the smaller eigenvalue of that quadratic form (``min(kD, kL)`` when t0 = 0). With
  equal end speeds,
  over the flight time ``T_f`` and the path length ``S`` (Hoelder:
  ``int V^3 dt >= S^3 / T_f^2``): ``m g (z_out - z_in) <= T_max S - c S^3 / T_f^2``.
  ``S`` is at least the straight legs through the waypoints (shortened by the target
  radii) and ``T_f <= max_flight_time``. To stay certain, the bound takes thrust 1 %
  above thrust_max and ``|beta|`` up to twice beta_max (the limits are imposed on the
  grid and checked within a tolerance between grid points).
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from .dynamics import coefficient_vector
from .mission import load_mission

__all__ = ["Envelope", "drag_floor", "steady_envelope"]


@dataclass(frozen=True)
class Envelope:
    """Steady-flight bounds of one aircraft on one mission's vehicle and limits.

    Speeds in m/s, lengths in m, angles in rad, thrust in N; ``nan`` where no such
    steady flight exists (e.g. thrust_max below the least level-flight thrust).

    Attributes
    ----------
    v_level_min : float
        Slowest level flight, at alpha_max.
    thrust_level_min, v_thrust_min : float
        Least thrust of steady level flight, and its speed.
    v_level_max : float
        Fastest steady level flight (thrust_max).
    v_bank, r_bank : float
        Level turn at bank_max held at alpha_max: speed and radius (the tightest steady
        level turn the alpha and bank limits allow, whatever thrust it takes: beyond
        thrust_max it does not last).
    r_sustained, v_sustained, bank_sustained : float
        Tightest steady level turn within the alpha, bank and thrust limits.
    climb_max, v_climb : float
        Steepest steady climb at or above ``v_level_min``, and its speed.
    """

    v_level_min: float
    thrust_level_min: float
    v_thrust_min: float
    v_level_max: float
    v_bank: float
    r_bank: float
    r_sustained: float
    v_sustained: float
    bank_sustained: float
    climb_max: float
    v_climb: float


def _axial_normal(a, kL, kD, t0, kDi=0.0, suction=0.0):
    """A(a), B(a) of the module docstring: drag and lift of the airframe per V^2.

    Eq. 6a's tilt of the normal force blended with the lattice's polar (drag
    ``kD + kDi n^2``, ``n = kL (sin(a) - t0 cos(a))`` the normal force per V^2) by the
    leading-edge suction.
    """
    c, s = np.cos(a), np.sin(a)
    drag = kD * c * c + kL * s * s - kL * t0 * s * c
    lift = (kL - kD) * s * c - kL * t0 * c * c
    if suction == 0.0:
        return drag, lift
    n = kL * (s - t0 * c)
    polar = kD + kDi * n * n
    return ((1.0 - suction) * drag + suction * polar,
            (1.0 - suction) * lift + suction * (n / c - polar * s / c))


def drag_floor(kL, kD, t0, suction=0.0):
    """Least drag power per V^3 over every direction of the velocity in body axes.

    Eq. 6a: the least ``(kD v_bx^2 + kL v_bz^2 + kL t0 v_bx v_bz) / (v_bx^2 + v_bz^2)``
    (the smaller eigenvalue of that form); the lattice's polar: ``kD`` (its drag is
    ``kD V^2`` and more, at any sideslip); blended by the suction.
    """
    mean, half = 0.5 * (kD + kL), 0.5 * (kL - kD)
    return (1.0 - suction) * (mean - math.hypot(half, 0.5 * kL * t0)) + suction * kD


def _level_alpha(V, kL, t0, W):
    return np.arctan(t0 + W / (kL * V ** 2))


def _level_thrust(V, kL, kD, t0, W, kDi=0.0, suction=0.0):
    a = _level_alpha(V, kL, t0, W)
    return V ** 2 * _axial_normal(a, kL, kD, t0, kDi, suction)[0] / np.cos(a)


def _thrust_alpha(V, kL, kD, t0, T, kDi=0.0, suction=0.0):
    # alpha at which the steady thrust V^2 A(a) / cos(a) equals T, on a >= max(0, alpha_0)
    # where it increases with a (kL > kD); nan where even there it exceeds T (no steady
    # flight). Bisection, vectorized over V
    V = np.asarray(V, dtype=float)
    lo = np.full(V.shape, max(0.0, math.atan(t0)))
    hi = np.full(V.shape, 0.5 * math.pi - 1e-6)

    def excess(a):
        return V ** 2 * _axial_normal(a, kL, kD, t0, kDi, suction)[0] / np.cos(a) - T

    possible = excess(lo) <= 0.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        up = excess(mid) <= 0.0
        lo, hi = np.where(up, mid, lo), np.where(up, hi, mid)
    return np.where(possible, 0.5 * (lo + hi), np.nan)


def _steady_climb(V, a, kL, kD, t0, W, thrust_min, thrust_max, kDi=0.0, suction=0.0):
    # flight-path angle of steady flight at (V, a): the thrust T with F_t^2 + F_n^2 = W^2
    # (a quadratic), gamma = atan2(F_t, F_n); the steeper root within the thrust limits
    u = V ** 2
    A, B = _axial_normal(a, kL, kD, t0, kDi, suction)
    p = u * (B * np.sin(a) - A * np.cos(a))
    disc = p * p - u * u * (A * A + B * B) + W * W
    best = np.full(np.broadcast(V, a).shape, -np.inf)
    for sign in (1.0, -1.0):
        with np.errstate(invalid="ignore"):
            T = -p + sign * np.sqrt(disc)
        ok = (disc >= 0) & (T >= thrust_min) & (T <= thrust_max)
        gam = np.arctan2(T * np.cos(a) - u * A, T * np.sin(a) + u * B)
        best = np.where(ok & (gam > best), gam, best)
    return best


def _full_thrust_climb(a, kL, kD, t0, W, thrust, v_min, kDi=0.0, suction=0.0):
    # steady climb at T = thrust and alpha a: F_t^2 + F_n^2 = W^2 is a quadratic in
    # u = V^2; the steepest root with V >= v_min, and its speed (-inf, nan if none)
    a = np.asarray(a, dtype=float)
    A, B = _axial_normal(a, kL, kD, t0, kDi, suction)
    qa, qb, qc = A * A + B * B, 2.0 * thrust * (B * np.sin(a) - A * np.cos(a)), thrust ** 2 - W ** 2
    disc = qb * qb - 4.0 * qa * qc
    best, speed = np.full(a.shape, -np.inf), np.full(a.shape, np.nan)
    for sign in (1.0, -1.0):
        with np.errstate(invalid="ignore", divide="ignore"):
            u = (-qb + sign * np.sqrt(disc)) / (2.0 * qa)
        ok = (disc >= 0) & (u >= v_min ** 2)
        gam = np.arctan2(thrust * np.cos(a) - u * A, thrust * np.sin(a) + u * B)
        better = ok & (gam > best)
        best = np.where(better, gam, best)
        speed = np.where(better, np.sqrt(np.where(ok, u, 0.0)), speed)
    return best, speed


def steady_envelope(coefficients, mission=None):
    """Steady-flight bounds of an aircraft (the relations of the module docstring).

    Parameters
    ----------
    coefficients : mapping or sequence
        kL, kD, k_l, k_m, k_n, alpha_0, kDi, suction (the torque coefficients do not
        matter).
    mission : Mission, path, dict or None
        Its vehicle and limits (default: the packaged survey's).

    Returns
    -------
    Envelope
    """
    m = load_mission(mission)
    k = coefficient_vector(coefficients)
    kL, kD, t0 = float(k[0]), float(k[1]), math.tan(float(k[5]))
    drag = (float(k[6]), float(k[7]))  # kDi, suction
    lim, veh = m.limits, m.vehicle
    W, g = veh.mass * veh.g, veh.g
    nan = float("nan")
    if math.tan(lim.alpha_max) <= t0 or lim.alpha_max <= 0 or kL <= kD:
        return Envelope(*([nan] * 11))
    v_min = math.sqrt(W / (kL * (math.tan(lim.alpha_max) - t0)))
    v_hi = 2.0 * math.sqrt(max(lim.thrust_max, W) / kD)

    res = minimize_scalar(lambda V: _level_thrust(V, kL, kD, t0, W, *drag),
                          bounds=(v_min, v_hi), method="bounded", options=dict(xatol=1e-6))
    t_level, v_tmin = float(res.fun), float(res.x)
    if _level_thrust(v_min, kL, kD, t0, W, *drag) < t_level:
        t_level, v_tmin = float(_level_thrust(v_min, kL, kD, t0, W, *drag)), v_min
    v_max = nan
    if t_level <= lim.thrust_max:
        grid = np.linspace(v_tmin, v_hi, 4001)
        ok = grid[_level_thrust(grid, kL, kD, t0, W, *drag) <= lim.thrust_max]
        v_max = float(ok[-1])

    v_bank = v_min / math.sqrt(math.cos(lim.bank_max))
    r_bank = v_bank ** 2 / (g * math.tan(lim.bank_max))

    def sustained(V):
        V = np.asarray(V, dtype=float)
        a = np.fmin(lim.alpha_max, _thrust_alpha(V, kL, kD, t0, lim.thrust_max, *drag))
        n = np.fmin(1.0 / math.cos(lim.bank_max), kL * V ** 2 * (np.tan(a) - t0) / W)
        with np.errstate(invalid="ignore", divide="ignore"):
            r = V ** 2 / (g * np.sqrt(n * n - 1.0))
        return np.where(n > 1.0 + 1e-12, r, np.inf), n

    grid = np.linspace(v_min, v_hi, 4001)
    radii, _ = sustained(grid)
    r_s = v_s = bank_s = nan
    if np.isfinite(radii).any():
        i = int(np.argmin(radii))
        lo, hi = grid[max(i - 1, 0)], grid[min(i + 1, grid.size - 1)]
        res = minimize_scalar(lambda V: float(sustained(V)[0]), bounds=(lo, hi),
                              method="bounded", options=dict(xatol=1e-8))
        v_s = float(res.x)
        r_s, n_s = (float(x) for x in sustained(v_s))
        bank_s = math.acos(1.0 / n_s)

    # steepest steady climb: on the full-thrust curve at V >= v_min, or at v_min itself
    # with less thrust; on a fine alpha grid, then refined around the best
    def climb_at(a):
        full, speed = _full_thrust_climb(a, kL, kD, t0, W, lim.thrust_max, v_min, *drag)
        slow = _steady_climb(v_min, a, kL, kD, t0, W, lim.thrust_min, lim.thrust_max, *drag)
        return np.where(slow > full, slow, full), np.where(slow > full, v_min, speed)

    # angles of attack that lift (the normal force is negative below alpha_0)
    alphas = np.linspace(max(0.0, math.atan(t0)), lim.alpha_max, 4001)
    gam, _ = climb_at(alphas)
    climb = v_climb = nan
    j = int(np.argmax(gam))
    if np.isfinite(gam[j]):
        lo, hi = alphas[max(j - 1, 0)], alphas[min(j + 1, alphas.size - 1)]
        res = minimize_scalar(lambda a: -float(climb_at(a)[0]), bounds=(lo, hi),
                              method="bounded", options=dict(xatol=1e-10))
        a_best = res.x if -res.fun > gam[j] else alphas[j]
        climb, v_climb = (float(x) for x in climb_at(a_best))
    return Envelope(v_min, t_level, v_tmin, v_max, v_bank, r_bank, r_s, v_s, bank_s, climb,
                    v_climb)
