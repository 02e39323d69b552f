"""Initial guesses of the trajectory NLP (a start from nothing but the mission).

A collaborator of :class:`~uas_codesign_mdao.flight.trajectory.TrajectoryOptimizer`.
"""

import math
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from .dubins import route
from .dynamics import coefficient_vector
from .envelope import steady_envelope

#: largest miss [m] of the targets by the guess fitted onto the basis before a larger
#: basis of ``basis_fallback`` is used from the start (see InitialGuesses.target_miss)
BASIS_FIT_TOLERANCE = 0.5

#: the envelope start's candidate turns: (bank, angle of attack) as fractions of
#: bank_max and alpha_max, among which least_violation_start picks the least violating
ENVELOPE_TURNS = ((0.6, 0.6), (0.8, 0.7), (0.8, 0.85), (0.9, 0.8), (0.6, 0.85))


def guess_speed(k, vehicle):
    """The speed a cold start assumes [m/s]: eq. 6a's lift at 6 deg equal to the weight.

    ``k`` is the flight core's coefficient vector (``kL`` first, ``alpha_0`` [rad] sixth);
    the result is clipped to 8-40 m/s.
    """
    cruise = np.radians(6.0)
    lift = k[0] * (np.sin(cruise) - np.cos(cruise) * np.tan(k[5]))
    speed = np.sqrt(vehicle.mass * vehicle.g / max(lift, 1e-6))
    return float(np.clip(speed, 8.0, 40.0))


@dataclass
class Guess:
    """A starting point: spline coefficients (num_basis, 4), flight time, target taus."""

    coefficients: np.ndarray
    flight_time: float
    tau_targets: np.ndarray
    source: str = "given"
    x: np.ndarray = None       # full primal vector (warm start), optional
    lam_x: np.ndarray = None
    lam_g: np.ndarray = None


class InitialGuesses:
    """Starting points of one NLP built from the mission's waypoints.

    Parameters
    ----------
    nlp : TrajectoryNLP
        The problem (its mission, basis and flat map on its grid).
    analysis : TrajectoryAnalysis
        How a start's limit violations are measured (:meth:`guess_violation`).
    """

    def __init__(self, nlp, analysis):
        self.nlp, self.analysis = nlp, analysis
        self.mission, self.vehicle, self.basis = nlp.mission, nlp.vehicle, nlp.basis

    def fourier_guess(self, coefficients):
        """Fourier series through inlet, targets and outlet, fitted onto the basis.

        Times at the waypoints follow the chord length; the series is a straight
        line plus as many sine terms as there are targets, which interpolates them
        exactly. The flight time assumes the speed at which lift balances weight at
        6 deg angle of attack (clipped to 8-40 m/s).
        """
        k = coefficient_vector(coefficients)
        wps = self.mission.waypoints
        tau_end = self.basis.tau_end
        seg = np.linalg.norm(np.diff(wps, axis=0), axis=1)
        tw = tau_end * np.concatenate([[0.0], np.cumsum(seg)]) / seg.sum()
        inner = tw[1:-1]
        nt = len(inner)

        def line(t):
            return wps[0] + np.outer(t / tau_end, wps[-1] - wps[0])

        if nt:
            A = np.sin(np.outer(inner, np.arange(1, nt + 1)) * np.pi / tau_end)
            amp = np.linalg.solve(A, wps[1:-1] - line(inner))
        else:
            amp = np.zeros((0, 3))

        def path(t):
            S = np.sin(np.outer(t, np.arange(1, nt + 1)) * np.pi / tau_end)
            return line(t) + S @ amp

        return self._guess_from_path(path, inner, k, "fourier")

    def envelope_turn(self, coefficients, bank_fraction, alpha_fraction):
        """Speed [m/s] and radius [m] of a steady level turn inside the envelope.

        The turn at ``bank_fraction`` of bank_max and ``alpha_fraction`` of alpha_max
        (lift ``kL V^2 (tan(alpha) - tan(alpha_0)) = W / cos(bank)``), its speed kept
        at least 1.1 times the stall speed at that load factor (alpha_max) and at most
        the top level-flight speed; ``None`` when this aircraft has no steady flight.
        """
        k = coefficient_vector(coefficients)
        lim, veh = self.mission.limits, self.vehicle
        env = steady_envelope(k, self.mission)
        if not math.isfinite(env.v_level_min):
            return None
        bank = bank_fraction * lim.bank_max
        alpha = max(alpha_fraction * lim.alpha_max, k[5] + math.radians(1.0))
        lift = k[0] * (math.tan(alpha) - math.tan(k[5]))
        speed = math.sqrt(veh.mass * veh.g / (math.cos(bank) * lift))
        top = env.v_level_max if math.isfinite(env.v_level_max) else 2.0 * env.v_level_min
        speed = min(max(speed, 1.1 * env.v_level_min / math.sqrt(math.cos(bank))), top)
        return speed, speed ** 2 / (veh.g * math.tan(bank))

    def envelope_guess(self, coefficients, bank_fraction=0.7, alpha_fraction=0.5):
        """A start from the steady-flight envelope: a Dubins path flown at one speed.

        In plan, the shortest chain of straight legs and turns of one radius through
        the waypoints (:func:`~.dubins.route`); the altitude blended linearly with the
        path length between waypoints; flown at the speed of the steady level turn of
        :meth:`envelope_turn`, heading along the path; the flight time is the path
        length over that speed. The flat outputs are least-squares fitted onto the
        basis (the turns' bank is then the coordinated-turn relation's, smoothed).
        """
        k = coefficient_vector(coefficients)
        turn = self.envelope_turn(k, bank_fraction, alpha_fraction)
        if turn is None:
            return None
        speed, radius = turn
        wps = self.mission.waypoints
        plan = route(wps, radius)
        # arc length in 3D: each leg's plan length with its climb
        dz = np.diff(wps[:, 2])
        legs = np.hypot(plan.leg_lengths, dz)
        s_plan = np.concatenate([[0.0], np.cumsum(plan.leg_lengths)])
        s_path = np.concatenate([[0.0], np.cumsum(legs)])
        b = self.basis
        tau = np.linspace(0.0, b.tau_end, 801)
        s3 = tau / b.tau_end * s_path[-1]
        sp = np.interp(s3, s_path, s_plan)
        xy, psi, _ = plan.sample(sp)
        z = np.interp(s3, s_path, wps[:, 2])
        C = b.fit(tau, np.column_stack([xy, z, psi]))
        C[0, :3] = self.mission.inlet
        C[-1, :3] = self.mission.outlet
        # heading along the fitted path's velocity (no sideslip where it deviates)
        vel = b.matrix(tau, 1) @ C[:, :2]
        psi_fit = np.unwrap(np.arctan2(vel[:, 1], vel[:, 0]))
        psi_fit += 2 * np.pi * np.round((psi[0] - psi_fit[0]) / (2 * np.pi))
        C[:, 3] = b.fit(tau, psi_fit)
        tau_targets = b.tau_end * s_path[1:-1] / s_path[-1]
        return Guess(C, float(s_path[-1] / speed), tau_targets,
                     f"envelope (Dubins path, turns of {radius:.1f} m at bank "
                     f"{math.degrees(bank_fraction * self.mission.limits.bank_max):.0f} deg, "
                     f"{speed:.1f} m/s)")

    def guess_violation(self, guess, coefficients, num_points=401):
        """A start's limit violations: per limit, the largest as a fraction of its range.

        Keys as :meth:`~.result.TrajectoryAnalysis.limit_profiles`, and ``target_miss``
        [m] of the fitted start.
        """
        k = coefficient_vector(coefficients)
        _, _, profiles = self.analysis.profiles_of(guess.coefficients, guess.flight_time, k,
                                                   num_points)
        spans = self.analysis.limit_spans()
        out = {name: float(np.max(v, initial=0.0)) / spans[name]
               for name, v in profiles.items()}
        out = {name: (v if np.isfinite(v) else np.inf) for name, v in out.items()}
        if self.mission.targets:
            hits = self.basis.matrix(guess.tau_targets) @ guess.coefficients[:, :3]
            tg = np.array([t.position for t in self.mission.targets])
            out["target_miss"] = float(np.max(np.linalg.norm(hits - tg, axis=1)))
        else:
            out["target_miss"] = 0.0
        return out

    def spline_guess(self, coefficients):
        """Fallback: a not-a-knot cubic spline through the waypoints."""
        k = coefficient_vector(coefficients)
        wps = self.mission.waypoints
        tau_end = self.basis.tau_end
        seg = np.linalg.norm(np.diff(wps, axis=0), axis=1)
        tw = tau_end * np.concatenate([[0.0], np.cumsum(seg)]) / seg.sum()
        cs = CubicSpline(tw, wps, axis=0)
        return self._guess_from_path(cs, tw[1:-1], k, "cubic-spline")

    def _guess_from_path(self, path, tau_targets, k, source):
        b = self.basis
        t = np.linspace(0.0, b.tau_end, 401)
        P = path(t)
        dP = np.gradient(P, t, axis=0)
        psi = np.unwrap(np.arctan2(dP[:, 1], dP[:, 0]))
        length = np.sum(np.linalg.norm(np.diff(P, axis=0), axis=1))
        speed = guess_speed(k, self.vehicle)
        C = b.fit(t, np.column_stack([P, psi]))
        C[0, :3] = self.mission.inlet
        C[-1, :3] = self.mission.outlet
        return Guess(C, length / speed, np.asarray(tau_targets, float), source)

    def _guess_ok(self, guess, k):
        out = self.nlp.evaluate_grid(guess.coefficients, guess.flight_time, k)
        if not all(np.all(np.isfinite(v)) for v in out.values()):
            return False
        lim = self.mission.limits
        return (np.all(out["vbx"] > 0) and np.all(np.abs(out["phi"]) < np.radians(85))
                and np.all(out["thrust"] > -lim.thrust_max))

    def target_miss(self, coefficients):
        """How far the Fourier guess, fitted onto this basis, misses the targets [m].

        The path through the targets, least-squares fitted onto the basis: a basis
        that cannot bend through the targets misses them by metres (six targets on a
        zigzag: 2.0 m on 13 functions, 0.00 m on 25; the other suite missions at most
        0.04 m on 13).
        """
        guess = self.fourier_guess(coefficient_vector(coefficients))
        if not self.mission.targets:
            return 0.0
        hits = self.basis.matrix(guess.tau_targets) @ guess.coefficients[:, :3]
        targets = np.array([t.position for t in self.mission.targets])
        return float(np.max(np.linalg.norm(hits - targets, axis=1)))

    def least_violation_start(self, coefficients):
        """Of the Fourier start and the envelope starts, the one violating the limits least.

        Summed over the limits, each limit's largest violation as a fraction of its
        range (:meth:`guess_violation`); a start missing the targets by more than
        BASIS_FIT_TOLERANCE is taken only when every start does.
        """
        k = coefficient_vector(coefficients)
        starts = [self.fourier_guess(k)] + [
            g for g in (self.envelope_guess(k, b, a) for b, a in ENVELOPE_TURNS) if g]

        def score(guess):
            v = self.guess_violation(guess, k)
            miss = v.pop("target_miss")
            return (miss > BASIS_FIT_TOLERANCE, sum(v.values()))

        return min(starts, key=score)

    def initial_guess(self, coefficients):
        """The checked Fourier guess, or the cubic-spline fallback."""
        k = coefficient_vector(coefficients)
        guess = self.fourier_guess(k)
        if self._guess_ok(guess, k):
            return guess
        fallback = self.spline_guess(k)
        return fallback if self._guess_ok(fallback, k) else guess
