"""Clamped B-spline basis for the flat outputs (paper section II.C, IV.A).

Pure numpy/SciPy (and CasADi for symbolic evaluation at free times). The default is
the paper's: 13 basis functions per flat output, degree 6 on 8 equidistant
breakpoints over the normalized time tau in [0, 5] (``docs/departures.md`` section 14
explains the reading of "order 6, 8 knots, 13 functions"). Physical time is
``t = T_f tau / tau_end``, so a k-th derivative in t is ``(tau_end / T_f)^k`` times
the derivative in tau.
"""

import math

import casadi as ca
import numpy as np
from scipy.interpolate import BSpline, PPoly


class BSplineBasis:
    """Clamped B-spline basis on ``[0, tau_end]``.

    Parameters
    ----------
    degree : int
        Polynomial degree (6: the paper's "order 6").
    num_breakpoints : int
        Equidistant breakpoints including both ends (8).
    tau_end : float
        End of the normalized time interval (5).

    Attributes
    ----------
    knots : ndarray
        Clamped knot vector (end knots repeated ``degree + 1`` times).
    num_basis : int
        Number of basis functions, ``num_breakpoints - 1 + degree``.
    """

    def __init__(self, degree=6, num_breakpoints=8, tau_end=5.0):
        if isinstance(degree, bool) or not isinstance(degree, (int, np.integer)) or degree < 4:
            raise ValueError(
                f"degree must be an integer >= 4 (snap must be continuous); got {degree!r}")
        if (isinstance(num_breakpoints, bool) or not isinstance(num_breakpoints, (int, np.integer))
                or num_breakpoints < 2):
            raise ValueError(f"num_breakpoints must be an integer >= 2; got {num_breakpoints!r}")
        if not (np.isfinite(tau_end) and tau_end > 0):
            raise ValueError(f"tau_end must be a finite positive number; got {tau_end!r}")
        self.degree = int(degree)
        self.tau_end = float(tau_end)
        self.breakpoints = np.linspace(0.0, self.tau_end, int(num_breakpoints))
        k = self.degree
        self.knots = np.concatenate([[0.0] * k, self.breakpoints, [self.tau_end] * k])
        self.num_basis = len(self.knots) - k - 1
        self._spline = BSpline(self.knots, np.eye(self.num_basis), k, extrapolate=False)
        # piecewise-polynomial form, for exact symbolic evaluation at free times: the
        # Taylor coefficients at each interval's left end. (PPoly.from_spline calls
        # FITPACK's splev, which is specified for degree <= 5 and crashed the process
        # at degree 8 - found by the property tests.)
        left = self.breakpoints[:-1]
        taylor = np.array([self._spline(left, nu=k - m) / math.factorial(k - m)
                           for m in range(k + 1)])  # (k + 1, intervals, num_basis)
        self._ppoly = [PPoly(taylor[:, :, j], self.breakpoints) for j in range(self.num_basis)]
        # the same Taylor coefficients by power of the local time, for every derivative:
        # _powers[i, d, p, j] multiplies (tau - breakpoint i)^p in derivative d of basis j
        by_power = taylor[::-1].transpose(1, 0, 2)  # (intervals, k + 1, num_basis)
        self._powers = np.zeros((len(left), k + 1, k + 1, self.num_basis))
        for d in range(k + 1):
            falling = np.array([math.perm(p + d, d) for p in range(k + 1 - d)], dtype=float)
            self._powers[:, d, :k + 1 - d] = by_power[:, d:, :] * falling[None, :, None]

    def matrix(self, tau, derivative=0):
        """Basis values (or a derivative in tau) at times tau.

        Parameters
        ----------
        tau : array_like
            Normalized times in ``[0, tau_end]``.
        derivative : int
            Derivative order, 0..degree.

        Returns
        -------
        ndarray (len(tau), num_basis)
        """
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        if np.any(tau < -1e-12) or np.any(tau > self.tau_end + 1e-12):
            raise ValueError(f"tau must lie in [0, {self.tau_end}]")
        if not 0 <= derivative <= self.degree:
            raise ValueError(f"derivative must lie in [0, {self.degree}]; got {derivative}")
        tau = np.clip(tau, 0.0, self.tau_end)
        out = self._spline(tau, nu=derivative)
        return np.nan_to_num(out)

    def matrices(self, tau, max_derivative=4):
        """``[matrix(tau, 0), ..., matrix(tau, max_derivative)]``."""
        return [self.matrix(tau, d) for d in range(max_derivative + 1)]

    def polynomial_matrices(self, tau, max_derivative=4):
        """:meth:`matrices` from the piecewise-polynomial form, in one pass.

        The same values to rounding (Taylor polynomials about each interval's left
        breakpoint instead of de Boor's recursion), at a fraction of the cost for a few
        times: what an integrator asking for the inputs one time at a time needs. The
        NLP's grids keep :meth:`matrices`.

        Parameters
        ----------
        tau : array_like
            Normalized times in ``[0, tau_end]``.
        max_derivative : int
            Highest derivative order, 0..degree.

        Returns
        -------
        list of ndarray (len(tau), num_basis)
        """
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        if np.any(tau < -1e-12) or np.any(tau > self.tau_end + 1e-12):
            raise ValueError(f"tau must lie in [0, {self.tau_end}]")
        if not 0 <= max_derivative <= self.degree:
            raise ValueError(f"max_derivative must lie in [0, {self.degree}]; "
                             f"got {max_derivative}")
        tau = np.clip(tau, 0.0, self.tau_end)
        bps = self.breakpoints
        # an interior breakpoint belongs to the interval on its right (as matrix's)
        i = np.clip(np.searchsorted(bps, tau, side="right") - 1, 0, len(bps) - 2)
        local = (tau - bps[i])[:, None] ** np.arange(self.degree + 1)
        out = np.einsum("np,ndpj->dnj", local, self._powers[i, :max_derivative + 1])
        return list(out)

    def symbolic(self, tau, coefficients, derivative=0):
        """Exact spline value at a symbolic time (CasADi SX or MX).

        Parameters
        ----------
        tau : casadi symbol (scalar)
            Normalized time, in ``[0, tau_end]``.
        coefficients : casadi or ndarray (num_basis, n)
            Spline coefficients of n outputs.
        derivative : int
            Derivative order.

        Returns
        -------
        casadi expression (1, n)
        """
        k = self.degree
        bps = self.breakpoints
        value = 0
        for i in range(len(bps) - 1):
            # PPoly coefficients of every basis function on interval i: (k+1, num_basis)
            poly = np.array([self._poly_on_interval(j, i, derivative)
                             for j in range(self.num_basis)]).T
            local = tau - bps[i]
            powers = ca.vertcat(*[local ** (k - derivative - m)
                                  for m in range(k - derivative + 1)])
            piece = ca.mtimes(ca.mtimes(powers.T, poly), coefficients)
            last = i == len(bps) - 2
            inside = (tau >= bps[i]) * ((tau <= bps[i + 1]) if last else (tau < bps[i + 1]))
            value = value + inside * piece
        return value

    def _poly_on_interval(self, j, i, derivative):
        pp = self._ppoly[j]
        if derivative:
            pp = pp.derivative(derivative)
        return pp.c[:, i]

    def fit(self, tau, values):
        """Least-squares coefficients reproducing values at times tau.

        Parameters
        ----------
        tau : array_like (m,)
        values : array_like (m, n)

        Returns
        -------
        ndarray (num_basis, n)
        """
        values = np.asarray(values, dtype=float)
        B = self.matrix(tau)
        coef, *_ = np.linalg.lstsq(B, values.reshape(len(B), -1), rcond=None)
        return coef.reshape((self.num_basis,) + values.shape[1:])
