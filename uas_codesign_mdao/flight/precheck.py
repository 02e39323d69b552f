"""Feasibility pre-check of a mission for one aircraft.

Pure numpy/SciPy; nothing here imports OpenMDAO.

:func:`precheck` names, before any solve, what a mission asks that the aircraft or the
trajectory optimization cannot do, each as one line with numbers; :func:`raise_if_infeasible`
turns those findings into one :class:`InfeasibleMissionError`. Findings come in two
severities:

``'impossible'`` (always reported)
    certain: no trajectory of the flight model meets the request, or the trajectory
    NLP's own constraints contradict it. A waypoint outside the altitude band or under
    the terrain and its clearance (a :class:`Mission` built without validation); the
    inlet or outlet inside the grid's altitude margin (they are grid points 0 and
    N - 1 and their positions are fixed); a path too long, or a climb too high, for
    ``max_flight_time`` (energy bound below).
``'hard'`` (reported with ``hard=True``)
    beyond the aircraft's *steady* flight envelope or the solver's resolution, so the
    solve is likely to fail, but not impossible: the aircraft may loop, spiral or
    trade speed for height, which the mission does not forbid. A turn whose arc at
    the tightest level turn is longer than the leg after it (the issue's "22 m after
    a 170 deg reversal"); a leg steeper than the steepest steady climb; thrust_max
    below the least thrust of level flight; a ridge too narrow for the grid; a target
    inside the grid's altitude margin.

The steady-flight relations the findings use are :mod:`.envelope`'s (its docstring);
the energy bound is ``m g (z_out - z_in) <= T_max S - c S^3 / T_f^2`` over the path
length ``S`` and flight time ``T_f`` (with ``c`` the least drag power per V^3,
:func:`~.envelope.drag_floor`; ``S`` at least the straight legs through the waypoints
shortened by the target radii, ``T_f <= max_flight_time``; to stay certain, thrust 1 %
above thrust_max and ``|beta|`` up to twice beta_max).
"""

import math
from dataclasses import dataclass

import numpy as np

from .dynamics import coefficient_vector
from .envelope import Envelope, drag_floor, steady_envelope
from .mission import MissionError, altitude_span, load_mission
from .settings import TrajectorySettings

__all__ = ["SEVERITIES", "Envelope", "Finding", "InfeasibleMissionError", "precheck",
           "raise_if_infeasible", "steady_envelope"]
#: Finding severities, see the module docstring.
SEVERITIES = ("impossible", "hard")


@dataclass(frozen=True)
class Finding:
    """One thing a mission asks that cannot (or can hardly) be flown.

    Attributes
    ----------
    kind : str
        ``'floor'``, ``'ceiling'``, ``'terrain'``, ``'end_margin'``, ``'flight_time'``
        (impossible); ``'turn'``, ``'climb'``, ``'level_thrust'``, ``'ridge_grid'``,
        ``'ridge_check'``, ``'target_margin'``, ``'loop'`` (hard).
    severity : {'impossible', 'hard'}
    where : str
        The mission field it is about (``'targets[2]'``, ``'outlet'``,
        ``'terrain.ridges[0]'``, ``'limits.thrust_max'``, ``'mission'``).
    value : float
        What the mission asks (an altitude, leg or path length, angle, width, thrust).
    bound : float
        The limit it breaks, in the same unit.
    unit : str
    message : str
        One line with the numbers.
    """

    kind: str
    severity: str
    where: str
    value: float
    bound: float
    unit: str
    message: str

    def __str__(self):
        return self.message


class InfeasibleMissionError(MissionError):
    """A mission the pre-check refuses; ``findings`` holds the reasons."""

    def __init__(self, findings, name="mission"):
        self.findings = tuple(findings)
        super().__init__(f"mission {name!r} cannot be flown: "
                         + "; ".join(f.message for f in self.findings))


def _names(m):
    return ["inlet"] + [f"targets[{i}]" for i in range(len(m.targets))] + ["outlet"]


def _band(m):
    """Waypoints outside the band or under terrain + clearance (certain)."""
    out = []
    radii = [0.0] + [t.radius for t in m.targets] + [0.0]
    for name, p, r in zip(_names(m), m.waypoints, radii):
        ball = f" (its {r:g} m radius included)" if r > 0 else ""
        if p[2] - r > m.altitude_max:
            out.append(Finding("ceiling", "impossible", name, p[2] - r, m.altitude_max, "m",
                               f"{name} at altitude {p[2]:g} m{ball} lies above the ceiling "
                               f"altitude.max {m.altitude_max:g} m"))
        if p[2] + r < m.altitude_min:
            out.append(Finding("floor", "impossible", name, p[2] + r, m.altitude_min, "m",
                               f"{name} at altitude {p[2]:g} m{ball} lies below the floor "
                               f"altitude.min {m.altitude_min:g} m"))
        elif m.ridges:
            # terrain >= 0 everywhere: under a radius the floor is at least min + clearance
            floor = m.altitude_min + m.clearance + (m.terrain(p[0], p[1]) if r == 0 else 0.0)
            if p[2] + r < floor:
                out.append(Finding("terrain", "impossible", name, p[2] + r, floor, "m",
                                   f"{name} at altitude {p[2]:g} m{ball} lies below the "
                                   f"terrain floor of {floor:.3g} m there (altitude.min "
                                   f"{m.altitude_min:g} + terrain.clearance {m.clearance:g}"
                                   f" + ridges)"))
    return out


def _margin_band(m, margin):
    pad = margin * altitude_span(m)
    return m.altitude_min + pad, m.altitude_max - pad, pad


def _end_margin(m, margin):
    """Inlet/outlet outside the grid's tightened band: grid points 0 and N-1 (certain)."""
    lo, hi, pad = _margin_band(m, margin)
    out = []
    for name, p in (("inlet", m.inlet), ("outlet", m.outlet)):
        for kind, bad, bound, side in (("floor", p[2] < lo, lo, "at least"),
                                       ("ceiling", p[2] > hi, hi, "at most")):
            if bad:
                out.append(Finding(
                    "end_margin", "impossible", name, p[2], bound, "m",
                    f"{name} at altitude {p[2]:g} m lies inside the trajectory grid's "
                    f"altitude margin ({pad:.3g} m: margin {margin:g} of the "
                    f"{m.altitude_min:g}-{m.altitude_max:g} m band) of the {kind}: it is "
                    f"a grid point with a fixed position, so it needs {side} "
                    f"{bound:.3g} m (or a smaller margin)"))
    return out


def _path_length(m):
    """Least length of a path through the waypoints in order (radii shorten the legs)."""
    w = m.waypoints
    radii = np.array([0.0] + [t.radius for t in m.targets] + [0.0])
    legs = np.linalg.norm(np.diff(w, axis=0), axis=1) - radii[:-1] - radii[1:]
    return float(np.sum(np.maximum(legs, 0.0)))


def energy_reach(k, limits, vehicle, max_flight_time):
    """What thrust_max can pay for against the least drag in ``max_flight_time`` (certain).

    ``k`` is the flight core's coefficient vector. Returns the thrust used (thrust_max
    plus 1 %), the least drag per V^2 ``c`` (eq. 6a's part at twice beta_max), the
    longest level path [m] and the highest climb [m] (equal end speeds).
    """
    thrust = 1.01 * limits.thrust_max
    # eq. 6a's part loses cos(beta)^2 at a sideslip, the polar's (kD V^2 and more) not
    suction = float(k[7])
    tilt = drag_floor(float(k[0]), float(k[1]), math.tan(float(k[5])))
    c = ((1.0 - suction) * tilt * math.cos(min(2.0 * limits.beta_max, math.pi / 2)) ** 2
         + suction * float(k[1]))
    tf = float(max_flight_time)
    s_star = tf * math.sqrt(thrust / (3 * c))
    return dict(thrust=thrust, drag=c, path=tf * math.sqrt(thrust / c),
                climb=(2.0 / 3.0) * thrust * s_star / (vehicle.mass * vehicle.g))


def _flight_time(m, k, max_flight_time):
    """Path or climb beyond what thrust_max can fly in max_flight_time (energy; certain)."""
    if not m.equal_end_speeds:
        return []  # the entry speed is free: kinetic energy can pay for anything
    lim, veh = m.limits, m.vehicle
    reach = energy_reach(k, lim, veh, max_flight_time)
    thrust, c = reach["thrust"], reach["drag"]
    work = veh.mass * veh.g * (m.outlet[2] - m.inlet[2])
    tf = float(max_flight_time)
    length = _path_length(m)
    # largest S with thrust S - c S^3 / tf^2 >= work
    roots = np.roots([-c / tf ** 2, 0.0, thrust, -work])
    real = roots[np.abs(roots.imag) < 1e-9 * (1.0 + np.abs(roots))].real
    real = real[real > 0]
    v_top = math.sqrt(thrust / c)
    s_max = float(real.max()) if real.size else 0.0
    if work > 0 and real.size == 0:
        dz_max = reach["climb"]
        return [Finding("flight_time", "impossible", "outlet", m.outlet[2] - m.inlet[2],
                        dz_max, "m",
                        f"the outlet is {m.outlet[2] - m.inlet[2]:.0f} m above the inlet: in "
                        f"max_flight_time {tf:g} s, at thrust_max {lim.thrust_max:g} N "
                        f"against the drag, this aircraft climbs at most {dz_max:.0f} m "
                        f"(equal end speeds)")]
    if length > s_max:
        climb = (f" and climbing {m.outlet[2] - m.inlet[2]:.0f} m" if work > 0 else "")
        return [Finding("flight_time", "impossible", "mission", length, s_max, "m",
                        f"the path through the waypoints is at least {length:.0f} m long; in "
                        f"max_flight_time {tf:g} s, at thrust_max {lim.thrust_max:g} N "
                        f"against the drag (top speed {v_top:.1f} m/s){climb}, this "
                        f"aircraft flies at most {s_max:.0f} m")]
    return []


def _level(m, env):
    lim = m.limits
    if not math.isfinite(env.thrust_level_min) or env.thrust_level_min <= lim.thrust_max:
        return []
    return [Finding("level_thrust", "hard", "limits.thrust_max", lim.thrust_max,
                    env.thrust_level_min, "N",
                    f"limits.thrust_max {lim.thrust_max:g} N is below the least thrust of "
                    f"steady level flight, {env.thrust_level_min:.1f} N at "
                    f"{env.v_thrust_min:.1f} m/s: the aircraft sinks unless it trades speed")]


def _turns(m, env):
    """Turns whose arc at the tightest level turn exceeds the leg after them (hard)."""
    if not math.isfinite(env.r_bank):
        return []
    w, names = m.waypoints, _names(m)
    radii = [0.0] + [t.radius for t in m.targets] + [0.0]
    d = np.diff(w[:, :2], axis=0)
    lengths = np.hypot(d[:, 0], d[:, 1])
    lim = m.limits
    out = []
    for i in range(1, len(w) - 1):
        if lengths[i - 1] < 1e-9 or lengths[i] < 1e-9:
            continue  # a vertical leg has no heading
        turn = abs(math.remainder(math.atan2(d[i, 1], d[i, 0])
                                  - math.atan2(d[i - 1, 1], d[i - 1, 0]), 2 * math.pi))
        arc = env.r_bank * turn
        leg = lengths[i] + radii[i] + radii[i + 1]
        if leg >= arc:
            continue
        word = "reversal" if turn >= math.radians(135) else "turn"
        steady = (f"steady: {env.r_sustained:.1f} m at {env.v_sustained:.1f} m/s"
                  if math.isfinite(env.r_sustained) else "no steady turn within thrust_max")
        out.append(Finding(
            "turn", "hard", names[i + 1], float(leg), float(arc), "m",
            f"{names[i + 1]} lies {leg:.0f} m after a {math.degrees(turn):.0f} deg {word} at "
            f"{names[i]}; at bank {math.degrees(lim.bank_max):.0f} deg and {env.v_bank:.1f} m/s "
            f"(the speed that holds altitude at alpha_max {math.degrees(lim.alpha_max):g} deg)"
            f" this aircraft turns on {env.r_bank:.1f} m at the least, so the turn alone "
            f"needs {arc:.0f} m ({steady}); it may need a loop"))
    return out


#: the shortest path in steady turns this much longer than the straight legs means loops
#: (one full circle adds 2 pi R; turns of less than 180 deg add less than pi R each)
LOOP_FACTOR = 1.5


def _loops(m, env):
    """A mission the shortest path in steady turns flies only with loops (hard).

    The shortest chain of straight legs and turns at the tightest steady level turn
    (:func:`~.dubins.route` at ``r_sustained``, or ``r_bank`` beyond thrust_max)
    through the waypoints in plan, against the straight legs: more than LOOP_FACTOR
    times as long means the aircraft must circle; the legs where the chain's extra
    length lies are named.
    """
    from .dubins import route

    radius = env.r_sustained if math.isfinite(env.r_sustained) else env.r_bank
    w = m.waypoints
    d = np.hypot(*np.diff(w[:, :2], axis=0).T)
    if not math.isfinite(radius) or len(w) < 3 or np.any(d < 1e-6):
        return []
    plan = route(w, radius)
    if plan.length <= LOOP_FACTOR * d.sum():
        return []
    names = _names(m)
    extra = plan.leg_lengths - d
    worst = np.argsort(-extra)[:2]
    where = ", ".join(f"{names[i]} to {names[i + 1]} (+{extra[i]:.0f} m)" for i in worst
                      if extra[i] > 0.1 * d.sum())
    return [Finding(
        "loop", "hard", "mission", float(plan.length), float(d.sum()), "m",
        f"the shortest path through the waypoints in steady turns of {radius:.1f} m (this "
        f"aircraft's tightest steady level turn) is {plan.length:.0f} m in plan, "
        f"{plan.length / d.sum():.1f} times the {d.sum():.0f} m of straight legs: it must "
        f"circle, mostly from {where}; waypoints at least {2 * radius:.0f} m apart across "
        f"a reversal, or target radii, avoid it")]


def _climbs(m, env):
    """Legs steeper than the steepest steady climb (hard)."""
    if not math.isfinite(env.climb_max):
        return []
    w, names = m.waypoints, _names(m)
    radii = [0.0] + [t.radius for t in m.targets] + [0.0]
    out = []
    for i in range(len(w) - 1):
        dz = w[i + 1, 2] - w[i, 2] - radii[i] - radii[i + 1]
        h = float(np.hypot(*(w[i + 1, :2] - w[i, :2])))
        gamma = math.atan2(dz, h)
        if dz <= 0 or gamma <= env.climb_max:
            continue
        out.append(Finding(
            "climb", "hard", names[i + 1], math.degrees(gamma), math.degrees(env.climb_max),
            "deg",
            f"the climb from {names[i]} to {names[i + 1]} is {math.degrees(gamma):.0f} deg "
            f"({dz:.1f} m over {h:.1f} m); at thrust_max {m.limits.thrust_max:g} N this "
            f"aircraft climbs at most {math.degrees(env.climb_max):.0f} deg in steady flight "
            f"at or above {env.v_level_min:.1f} m/s (steepest at {env.v_climb:.1f} m/s); it "
            f"may need to spiral"))
    return out


def _ridges(m, num_points, check_points, margin, limit_tolerance):
    """Ridges the grid cannot hold the path above, or the check cannot see (hard)."""
    out = []
    length = _path_length(m)
    tol = limit_tolerance * altitude_span(m)
    _, _, pad = _margin_band(m, margin)
    for i, r in enumerate(m.ridges):
        where = f"terrain.ridges[{i}]"
        if r.height + m.clearance <= pad:
            continue  # the grid's altitude margin already holds the path above it
        h = length / (num_points - 1)
        # the crest's curvature times h^2 / 8; a ridge the grid steps over: its height
        dip = min(r.height * h * h / (4.0 * r.width ** 2), r.height)
        if dip > tol:
            h_need = 2.0 * r.width * math.sqrt(tol / r.height)
            need = math.ceil(length / h_need) + 1
            out.append(Finding(
                "ridge_grid", "hard", where, r.width, 2.0 * r.width * math.sqrt(tol / r.height),
                "m",
                f"{where} is {r.width:g} m wide (width) and {r.height:g} m high: at "
                f"num_points={num_points} the grid spacing is at least {h:.2f} m, so a path "
                f"riding its clearance dips {dip:.3g} m below it between grid points "
                f"(height h^2 / (4 width^2), at most the height), beyond the accepted "
                f"{tol:.3f} m (limit_tolerance {limit_tolerance:g} of the band width, at "
                f"most 50 m): raise num_points to at least {need}"))
        hc = length / (check_points - 1)
        if r.width < hc:
            out.append(Finding(
                "ridge_check", "hard", where, r.width, hc, "m",
                f"{where} is {r.width:g} m wide (width), narrower than the check grid's "
                f"spacing of at least {hc:.2f} m (check_points={check_points}): the limit "
                f"check may not see a path through it; raise check_points to at least "
                f"{math.ceil(length / r.width) + 1}"))
    return out


def _target_margin(m, margin):
    """Targets the grid's tightened band cannot reach at a grid point (hard)."""
    lo, hi, pad = _margin_band(m, margin)
    out = []
    for i, t in enumerate(m.targets):
        z, r = t.position[2], t.radius
        for kind, bad, bound in (("floor", z + r < lo, lo), ("ceiling", z - r > hi, hi)):
            if bad:
                out.append(Finding(
                    "target_margin", "hard", f"targets[{i}]", z, bound, "m",
                    f"targets[{i}] at altitude {z:g} m lies inside the trajectory grid's "
                    f"altitude margin ({pad:.3g} m: margin {margin:g} of the band width, at "
                    f"most 50 m) of the {kind}: the path can touch it only between grid "
                    f"points; move it to {bound:.3g} m or beyond"))
    return out


def _check_options(num_points, check_points, margin, limit_tolerance, max_flight_time):
    """The trajectory settings the pre-check reads, checked as the optimizer checks them."""
    TrajectorySettings(num_points=num_points, check_points=check_points, margin=margin,
                       limit_tolerance=limit_tolerance, max_flight_time=max_flight_time)


def precheck(mission, coefficients, num_points=101, hard=False, margin=0.01,
             limit_tolerance=1e-3, check_points=1001, max_flight_time=200.0):
    """Name what a mission asks that this aircraft or the trajectory grid cannot do.

    Parameters
    ----------
    mission : Mission, path, dict or None
        The mission (None: the packaged survey).
    coefficients : mapping or sequence
        kL, kD, k_l, k_m, k_n (and alpha_0) of the aircraft.
    num_points : int
        Grid points of the trajectory optimization (its ``num_points``).
    hard : bool
        Also report ``'hard'`` findings (beyond the steady envelope or the grid's
        resolution, likely to fail, not impossible); see the module docstring.
    margin, limit_tolerance, check_points, max_flight_time
        The trajectory optimization's options of the same names (its defaults).

    Returns
    -------
    list of Finding
        Impossible findings first, each group in mission order; empty when nothing
        is impossible (nor hard, with ``hard=True``).
    """
    _check_options(num_points, check_points, margin, limit_tolerance, max_flight_time)
    m = load_mission(mission)
    k = coefficient_vector(coefficients)
    found = _band(m) + _end_margin(m, margin) + _flight_time(m, k, max_flight_time)
    if hard:
        env = steady_envelope(k, m)
        found += (_level(m, env) + _turns(m, env) + _loops(m, env) + _climbs(m, env)
                  + _ridges(m, num_points, check_points, margin, limit_tolerance)
                  + _target_margin(m, margin))
    return found


def raise_if_infeasible(mission, coefficients, hard=False, **options):
    """Raise :class:`InfeasibleMissionError` when :func:`precheck` finds anything.

    Parameters
    ----------
    mission, coefficients, hard, **options
        As for :func:`precheck`.

    Returns
    -------
    list of Finding
        Empty (returned only when nothing was found).

    Raises
    ------
    InfeasibleMissionError
        A :class:`MissionError` whose message joins the findings' messages.
    """
    m = load_mission(mission)
    found = precheck(m, coefficients, hard=hard, **options)
    if found:
        raise InfeasibleMissionError(found, m.name)
    return found
