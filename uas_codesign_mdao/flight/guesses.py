"""Initial guesses of the trajectory NLP (a start from nothing but the mission).

Part of :class:`~uas_codesign_mdao.flight.trajectory.TrajectoryOptimizer`.
"""

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from .dynamics import coefficient_vector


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


class _InitialGuesses:
    """Mixin of TrajectoryOptimizer: starting points built from the mission's waypoints."""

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
        # lift of eq. 6a at 6 deg (about the zero-lift line) against the weight
        cruise = np.radians(6.0)
        lift = k[0] * (np.sin(cruise) - np.cos(cruise) * np.tan(k[5]))
        speed = np.sqrt(self.vehicle.mass * self.vehicle.g / max(lift, 1e-6))
        speed = float(np.clip(speed, 8.0, 40.0))
        C = b.fit(t, np.column_stack([P, psi]))
        C[0, :3] = self.mission.inlet
        C[-1, :3] = self.mission.outlet
        return Guess(C, length / speed, np.asarray(tau_targets, float), source)

    def _guess_ok(self, guess, k):
        out = self._evaluate_grid(guess.coefficients, guess.flight_time, k)
        if not all(np.all(np.isfinite(v)) for v in out.values()):
            return False
        lim = self.mission.limits
        return (np.all(out["vbx"] > 0) and np.all(np.abs(out["phi"]) < np.radians(85))
                and np.all(out["thrust"] > -lim.thrust_max))

    def initial_guess(self, coefficients):
        """The checked Fourier guess, or the cubic-spline fallback."""
        k = coefficient_vector(coefficients)
        guess = self.fourier_guess(k)
        if self._guess_ok(guess, k):
            return guess
        fallback = self.spline_guess(k)
        return fallback if self._guess_ok(fallback, k) else guess
