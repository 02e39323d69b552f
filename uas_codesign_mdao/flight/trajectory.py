"""Differentially flat trajectory optimization (paper eqs. 4 and 7, section IV.A).

Pure numpy/CasADi. For one set of flat-model coefficients ``k = (kL, kD, k_l, k_m,
k_n)`` the optimizer finds the B-spline flat trajectory ``s = [p; psi]`` through the
mission's targets that minimizes the paper's efficiency (l1) or effectiveness (l2)
integrand, subject to the flight limits on a dense grid.

Formulation (``docs/modelling.md``, trajectory section), built once per optimizer with the
coefficients as NLP parameters:

* decision variables: the 52 spline coefficients (13 per flat output; the clamped
  end coefficients of p are fixed to the inlet and outlet), the flight time T_f and
  the ordered normalized times at which the targets are touched;
* the spline jet at the grid points is *lifted*: its values are extra variables
  tied to the coefficients by linear equalities. Every nonlinear constraint then
  depends on one grid point's jet and T_f only, so the Lagrangian's Hessian is
  block-sparse and IPOPT's Newton steps behave (the dense formulation needed
  hundreds of iterations);
* limits at every grid point, tightened by ``margin`` (a fraction of each limit's
  range); after the solve a 1001-point check finds any overshoot between grid
  points, and the margin is raised and the problem re-solved from the solution;
  altitude band and terrain clearance; targets touched exactly (or within their
  radius); |v(0)| = |v(T_f)|; by default (a departure from the paper, see
  ``level_ends``) wings level and not rotating at the inlet and outlet;
* trapezoidal objective with the paper's weights w = (1e-4, 1e-2, 1e-3, 1e-1),
  scaled by its value at the initial guess;
* IPOPT with exact derivatives, Hessian included: CasADi AD of one grid point's
  block, compiled to C and mapped over the grid (``derivatives='structured'``); the barrier
  strategy is 'monotone' for effectiveness and 'adaptive' for efficiency (measured);
  warm starts reuse the multipliers through a second solver with IPOPT's warm-start
  options.
"""

import dataclasses
import inspect
import os
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np
from scipy.interpolate import CubicSpline

from .bspline import BSplineBasis
from .dynamics import coefficient_vector, simulate
from .flatness import (
    FLAT_OUTPUTS,
    INDEX,
    JET_SIZE,
    YAW_MODELS,
    compiled,
    flat_map,
    numeric_flat_map,
)
from .mission import load_mission


def _ipopt(name, nlp, opts):
    """``ca.nlpsol(name, 'ipopt', ...)`` with CasADi's own OpenBLAS on one thread.

    CasADi bundles an OpenBLAS (``libcasadi-tp-openblas``, for MUMPS) that threadpoolctl
    does not see and that reads ``OPENBLAS_NUM_THREADS`` when the IPOPT plugin loads.
    Its worker threads only spin on these small factorizations: measured on four
    co-design designs, 7.7-11 s wall with 3.6 s of system time (375 000 sched_yield
    calls) against 5.0 s and 0.05 s on one thread, and two such processes in parallel
    fight over the cores. A value the user set is kept.
    """
    if "OPENBLAS_NUM_THREADS" in os.environ:
        return ca.nlpsol(name, "ipopt", nlp, opts)
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    try:
        return ca.nlpsol(name, "ipopt", nlp, opts)
    finally:
        del os.environ["OPENBLAS_NUM_THREADS"]

OBJECTIVES = ("efficiency", "effectiveness")
PAPER_WEIGHTS = (1e-4, 1e-2, 1e-3, 1e-1)
DERIVATIVES = ("structured", "casadi")


class TrajectoryError(RuntimeError):
    """The trajectory optimization failed (message says why)."""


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


@dataclass
class TrajectoryResult:
    """An optimized (or failed) trajectory.

    Attributes
    ----------
    success : bool
    message : str
        Solver status.
    iterations : int
    solve_time : float
        Wall time of the NLP solve [s].
    flight_time : float
        T_f [s] (J_time).
    J_energy : float
        Integral of thrust over the flight [N s].
    J_omega2 : float
        Integral of rotor speed squared [rad^2/s].
    objective_value : float
        The paper's objective (eq. 7, trapezoid on the solver's grid).
    target_times : ndarray
        When each target is touched [s].
    max_yaw_torque : float
        Largest |r_z| on a fine grid [N m].
    coefficients : ndarray (num_basis, 4)
        Spline coefficients of x, y, z, psi (in normalized time tau).
    """

    success: bool
    message: str
    iterations: int
    solve_time: float
    flight_time: float
    J_energy: float
    J_omega2: float
    objective_value: float
    target_times: np.ndarray
    max_yaw_torque: float
    coefficients: np.ndarray
    tau_targets: np.ndarray
    design_coefficients: np.ndarray
    objective: str
    guess_source: str
    maxima: dict = field(default_factory=dict)
    limit_overshoot: float = float("nan")
    margin: float = float("nan")
    objective_sensitivity: dict = field(default_factory=dict)
    _optimizer: object = field(default=None, repr=False)
    _primal: np.ndarray = field(default=None, repr=False)
    _lam_x: np.ndarray = field(default=None, repr=False)
    _lam_g: np.ndarray = field(default=None, repr=False)

    def sample(self, t):
        """States, inputs and aerodynamic angles at times t [s] (SI, angles in rad).

        Returns
        -------
        dict
            ``position`` (n, 3), ``attitude`` (n, 3) as (psi, phi, theta),
            ``velocity`` (n, 3), ``body_rates`` (n, 3), ``omega``, ``delta1``,
            ``delta2``, ``yaw_torque``, ``alpha``, ``beta``, ``thrust``, ``speed`` (n,).
        """
        return self._optimizer.sample(self.coefficients, self.flight_time,
                                      self.design_coefficients, t)

    def as_guess(self):
        """Return this solution as a warm start for a neighbouring problem."""
        return Guess(self.coefficients.copy(), self.flight_time, self.tau_targets.copy(),
                     source="warm", x=self._primal, lam_x=self._lam_x, lam_g=self._lam_g)

    def check(self, num_points=1001):
        """Worst limit violations on a grid independent of the solver's (0 = none).

        Returns
        -------
        dict
            Violation per limit (in the limit's units: rad, N, N m, m), and the
            target miss distances ``target_miss`` [m].
        """
        return self._optimizer.check(self, num_points)

    def simulate(self, num_points=201, with_yaw_torque=True):
        """Integrate the forward model with this trajectory's inputs (flyability).

        Returns
        -------
        dict
            ``t``, simulated ``states`` (12, n) and the flat map's ``reference`` (12, n),
            ``position_error`` [m] and ``attitude_error`` [rad] (max over the flight).
        """
        return self._optimizer.simulate(self, num_points, with_yaw_torque)


class TrajectoryOptimizer:
    """The flat trajectory NLP of one mission and objective, built once.

    Parameters
    ----------
    mission : Mission, dict, path or None
        The mission (default: the paper's survey, ``missions/survey.yaml``).
    objective : {'efficiency', 'effectiveness'}
        l1 (snap, yaw acceleration, rotor speed squared) or l2 (snap, yaw
        acceleration, time).
    num_points : int
        Grid points for the constraints and the trapezoidal objective.
    degree, num_breakpoints, tau_end : int, int, float
        The B-spline basis (paper: 6, 8, 5 -> 13 functions).
    yaw_model : {'augmented', 'paper'}
        See :mod:`uas_codesign_mdao.flight.flatness`.
    margin : float
        Limits are tightened on the grid by this fraction of their range.
    weights : tuple of 4 floats
        (w1, w2, w3, w4) of eq. 7.
    min_forward_speed : float
        Lower bound on the body-axis forward speed [m/s] (elevon authority).
    max_flight_time : float
        Upper bound on T_f [s].
    max_iter : int
        IPOPT iteration limit.
    max_time : float
        Wall-time limit of one solve [s]: a solve that does not converge fails in
        bounded time, so a design loop never hangs.
    lifted : bool
        Lift the grid jets into variables (block-sparse Hessian; recommended).
    warmup : {None, 'effectiveness'}
        For efficiency: start cold solves from the effectiveness optimum (primal
        only) instead of the Fourier guess; the warm-up's time and iterations are
        counted in the result. Measured on five coefficient sets: 68-85 iterations in
        all every time, against 47-208 from the Fourier guess (same optima to 3e-5):
        no faster in the median, much faster in the worst case.
    level_ends : bool
        Enter and leave wings level and not rotating (default). The paper leaves the
        end attitude free; then the efficiency optimum banks steeply at both ends,
        inside the first and last grid interval, where the yaw torque reaches
        5-14 N m between grid points (limit 0.1), and cold solves fail on most
        coefficient sets. ``False`` gives the paper's formulation.
    limit_tolerance : float
        Largest accepted overshoot of any limit between grid points, as a fraction
        of the limit's range, checked on ``check_points`` points; beyond it the margin
        is tightened and the problem re-solved, up to ``max_refinements`` times.
    fallback : bool
        When a cold solve fails, retry from the Fourier guess flown 25 % slower, and
        for efficiency from the effectiveness optimum (default; see ``_fall_back``).
    derivatives : {'structured', 'casadi'}
        How IPOPT's constraint Jacobian and Lagrangian Hessian are evaluated (lifted
        NLP only): 'structured' (default) assembles them from one compiled grid-point
        block (``_structured_derivatives``); 'casadi' uses CasADi's AD of the inlined
        NLP, interpreted. The same numbers; 'structured' is several times faster.
    solver_options : dict, optional
        Extra IPOPT options (``print_level``, ``tol``, ...) or CasADi nlpsol options.
    """

    def __init__(self, mission=None, objective="efficiency", num_points=101, degree=6,
                 num_breakpoints=8, tau_end=5.0, yaw_model="augmented", margin=0.01,
                 weights=PAPER_WEIGHTS, min_forward_speed=1.0, max_flight_time=200.0,
                 max_iter=500, max_time=120.0, lifted=True, limit_tolerance=1e-3, max_refinements=3,
                 check_points=1001, level_ends=True, warmup=None, derivatives="structured",
                 fallback=True, solver_options=None):
        if objective not in OBJECTIVES:
            raise ValueError(f"objective must be one of {OBJECTIVES}; got {objective!r}")
        if yaw_model not in YAW_MODELS:
            raise ValueError(f"yaw_model must be one of {YAW_MODELS}; got {yaw_model!r}")
        if isinstance(num_points, bool) or not isinstance(num_points, int) or num_points < 11:
            raise ValueError(f"num_points must be an integer >= 11; got {num_points!r}")
        if not 0.0 <= margin < 0.5:
            raise ValueError(f"margin must lie in [0, 0.5); got {margin!r}")
        weights = tuple(float(w) for w in weights)
        if len(weights) != 4 or any(w < 0 for w in weights):
            raise ValueError(f"weights must be 4 non-negative numbers; got {weights!r}")
        self.mission = load_mission(mission)
        self.vehicle = self.mission.vehicle
        self.objective = objective
        self.basis = BSplineBasis(degree, num_breakpoints, tau_end)
        self.num_points = num_points
        self.yaw_model = yaw_model
        self.margin = float(margin)
        self.weights = weights
        self.min_forward_speed = float(min_forward_speed)
        self.max_flight_time = float(max_flight_time)
        self.max_iter = int(max_iter)
        if not max_time > 0:
            raise ValueError(f"max_time must be positive [s]; got {max_time!r}")
        self.max_time = float(max_time)
        self.lifted = bool(lifted)
        self.limit_tolerance = float(limit_tolerance)
        self.max_refinements = int(max_refinements)
        self.check_points = int(check_points)
        self.level_ends = bool(level_ends)
        if warmup not in (None, "effectiveness"):
            raise ValueError(f"warmup must be None or 'effectiveness'; got {warmup!r}")
        if warmup and objective != "efficiency":
            raise ValueError("warmup='effectiveness' applies to objective='efficiency' only")
        self.warmup = warmup
        self.fallback = bool(fallback)
        if derivatives not in DERIVATIVES:
            raise ValueError(f"derivatives must be one of {DERIVATIVES}; got {derivatives!r}")
        self.derivatives = derivatives
        # what an effectiveness twin needs to pose the same problem (warm-up): every
        # setting but the objective and the warm-up itself, so that the warm-up never
        # solves with other settings than the ones asked for
        self._shared_options = dict(
            num_points=num_points, degree=degree, num_breakpoints=num_breakpoints,
            tau_end=tau_end, yaw_model=yaw_model, margin=margin, weights=weights,
            min_forward_speed=min_forward_speed, max_flight_time=max_flight_time,
            max_iter=max_iter, max_time=max_time, lifted=lifted,
            limit_tolerance=limit_tolerance, max_refinements=max_refinements,
            check_points=check_points, level_ends=level_ends, derivatives=derivatives,
            fallback=fallback, solver_options=dict(solver_options or {}))
        self.solver_options = dict(solver_options or {})
        self._build()

    # ------------------------------------------------------------------ NLP build
    def _build(self):
        m = self.mission
        b = self.basis
        nb, N = b.num_basis, self.num_points
        nt = len(m.targets)
        tau = np.linspace(0.0, b.tau_end, N)
        mats = b.matrices(tau, 4)
        self._mats = mats

        C = ca.SX.sym("C", nb, 4)           # spline coefficients
        Tf = ca.SX.sym("Tf")
        taus = ca.SX.sym("tau_t", nt)
        Ysym = ca.SX.sym("Y", JET_SIZE, N)  # lifted jet (tau derivatives)
        k = ca.SX.sym("k", 5)
        s = b.tau_end / Tf

        # jet from the coefficients: rows v, a, j, snap of p (3 each), psi, psi', psi''
        def jet_of(Cmat):
            rows = []
            for d in range(1, 5):
                rows.append(ca.mtimes(mats[d], Cmat[:, 0:3]).T)
            for d in range(3):
                rows.append(ca.mtimes(mats[d], Cmat[:, 3]).T)
            return ca.vertcat(*rows)

        if self.lifted:
            Y = Ysym
            lift = Y - jet_of(C)
        else:
            Y = jet_of(C)
            lift = ca.SX.zeros(0, 1)
        F = flat_map(self.vehicle)
        out = F.map(N)(Y, s, k)  # (n_out, N)

        lim = m.limits
        g, lbg, ubg, pads, names = [], [], [], [], []
        # where each row comes from, for the structured Hessian: (flat-map output,
        # grid point, 1 / scale) for rows on the map's outputs, else -1 (the "rest")
        self._row_source = []

        def add(expr, lo, hi, name, scale=1.0, tighten=False, source=None):
            # rows lo <= expr <= hi, divided by scale; tightened limits move inwards
            # by the margin times their range at solve time
            expr = ca.vec(expr) / scale
            n = expr.numel()
            g.append(expr)
            lbg.append(np.full(n, lo / scale, dtype=float))
            ubg.append(np.full(n, hi / scale, dtype=float))
            pads.append(np.full(n, (hi - lo) / scale if tighten else 0.0))
            names.extend([name] * n)
            if source is None:
                self._row_source.extend([(-1, -1, 0.0)] * n)
            else:
                row, points = source
                self._row_source.extend((row, i, 1.0 / scale) for i in points)

        def add_out(output, lo, hi, name, scale=1.0, tighten=False, points=None):
            points = list(range(N)) if points is None else list(points)
            add(out[INDEX[output], points], lo, hi, name, scale, tighten,
                source=(INDEX[output], points))

        if self.lifted:
            add(lift, 0.0, 0.0, "lift")
        band = dict(tighten=True)
        add_out("alpha", lim.alpha_min, lim.alpha_max, "alpha", lim.alpha_max, **band)
        add_out("beta", -lim.beta_max, lim.beta_max, "beta", lim.beta_max, **band)
        add_out("thrust", lim.thrust_min, lim.thrust_max, "thrust", lim.thrust_max, **band)
        add_out("phi", -lim.bank_max, lim.bank_max, "bank", lim.bank_max, **band)
        for name in ("delta1", "delta2"):
            add_out(name, -lim.deflection_max, lim.deflection_max, "deflection",
                    lim.deflection_max, **band)
        if self.yaw_model == "augmented":
            add_out("yaw_torque", -lim.yaw_torque_max, lim.yaw_torque_max, "yaw_torque",
                    lim.yaw_torque_max, **band)
        add_out("vbx", self.min_forward_speed, np.inf, "forward_speed", 10.0)
        # altitude band and terrain: positions at the grid are linear in C
        z = ca.mtimes(mats[0], C[:, 2])
        add(z, m.altitude_min, m.altitude_max, "altitude", 10.0, **band)
        if m.ridges:
            x = ca.mtimes(mats[0], C[:, 0])
            y = ca.mtimes(mats[0], C[:, 1])
            clear = z - m.terrain(x, y, lib=ca) - (m.altitude_min + m.clearance)
            add(clear / 10.0, 0.0, np.inf, "terrain")
        # targets at free ordered times
        for i, tgt in enumerate(m.targets):
            p_i = b.symbolic(taus[i], C[:, 0:3]).T - np.array(tgt.position)
            if tgt.radius > 0:
                add(ca.sumsqr(p_i) / tgt.radius ** 2, -np.inf, 1.0, "target")
            else:
                add(p_i / 10.0, 0.0, 0.0, "target")
        gap = 0.02 * b.tau_end / max(nt, 1)
        edges = ca.vertcat(0.0, taus, b.tau_end)
        add(edges[1:] - edges[:-1], gap, np.inf, "order")
        if m.equal_end_speeds:
            v0 = ca.mtimes(mats[1][0:1], C[:, 0:3])
            v1 = ca.mtimes(mats[1][-1:], C[:, 0:3])
            add((ca.sumsqr(v0) - ca.sumsqr(v1)) / 1e3, 0.0, 0.0, "end_speeds")
        if self.level_ends:
            # enter and leave wings level and not rotating (velocity direction still
            # free): without it the optimum starts and ends inside one grid interval
            # in a steep bank it rolls out of, far beyond the yaw-torque limit there
            for name in ("phi", "wx", "wy", "wz"):
                add_out(name, 0.0, 0.0, "level_ends", points=[0, N - 1])

        # objective: trapezoid in tau, dt = T_f / tau_end dtau
        w1, w2, w3, w4 = self.weights
        dtau = np.diff(tau)
        trap = np.concatenate([[0.5 * dtau[0]], 0.5 * (dtau[:-1] + dtau[1:]), [0.5 * dtau[-1]]])
        J = ca.mtimes(self._integrand(Y, s, out[INDEX["thrust"], :]), trap) * (Tf / b.tau_end)
        if self.objective == "effectiveness":
            J = J + w4 * Tf
        energy = ca.mtimes(out[INDEX["thrust"], :], trap) * (Tf / b.tau_end)

        self._names = np.array(names)
        self._g_lb = np.concatenate(lbg)
        self._g_ub = np.concatenate(ubg)
        self._g_pad = np.concatenate(pads)
        z_vars = ca.vertcat(ca.vec(C), Tf, taus, ca.vec(Ysym) if self.lifted else ca.SX(0, 1))
        self._n_c = nb * 4
        self._nt = nt
        # variable bounds: clamped ends of p fixed to inlet / outlet
        lbx = np.full(z_vars.numel(), -np.inf)
        ubx = np.full(z_vars.numel(), np.inf)
        for j in range(3):
            lbx[j * nb] = ubx[j * nb] = m.inlet[j]
            lbx[j * nb + nb - 1] = ubx[j * nb + nb - 1] = m.outlet[j]
        lbx[self._n_c] = 1.0
        ubx[self._n_c] = self.max_flight_time
        lbx[self._n_c + 1:self._n_c + 1 + nt] = 0.0
        ubx[self._n_c + 1:self._n_c + 1 + nt] = b.tau_end
        self._lbx, self._ubx = lbx, ubx

        # scaled problem: z = D zhat; objective / J0 (J0 a parameter)
        D = ca.SX.sym("D", z_vars.numel())
        zhat = ca.SX.sym("zhat", z_vars.numel())
        J0 = ca.SX.sym("J0")
        gscale = ca.SX.sym("gscale", len(names))
        params = ca.vertcat(k, D, J0, gscale)
        subs = ca.substitute([J / J0, ca.vertcat(*g) / gscale], [z_vars], [D * zhat])
        self._n_params = params.numel()
        nlp = {"x": zhat, "p": params, "f": subs[0], "g": subs[1]}
        opts = {
            "ipopt.print_level": 0,
            "print_time": False,
            "ipopt.max_iter": self.max_iter,
            "ipopt.tol": 1e-6,
            "ipopt.acceptable_tol": 1e-4,
            "ipopt.acceptable_iter": 10,
            # measured: monotone converges in half the iterations on effectiveness
            # and fails on efficiency, where adaptive succeeds
            "ipopt.mu_strategy": "monotone" if self.objective == "effectiveness" else "adaptive",
            "ipopt.max_wall_time": self.max_time,
            "ipopt.sb": "yes",
        }
        for key, value in self.solver_options.items():
            opts[key if ("." in key or key in _CASADI_NLPSOL_OPTIONS) else f"ipopt.{key}"] = value
        if self.lifted and self.derivatives == "structured":
            opts["jac_g"], opts["hess_lag"] = self._structured_derivatives(
                zhat, params, subs[1], trap)
        self._nlp, self._opts = nlp, opts
        self._solver = _ipopt("trajectory", nlp, opts)
        self._warm_solver = None  # built on the first warm start (IPOPT options are fixed)
        # the same scaled NLP as plain functions, for other solvers (benchmarks)
        self._nlp_functions = ca.Function("nlp_fg", [zhat, params], [subs[0], subs[1]],
                                          ["x", "p"], ["f", "g"])
        self._eval = ca.Function("eval", [z_vars, k], [J, energy, out], ["z", "k"],
                                 ["J", "energy", "out"])
        self._lift_rows = names.count("lift")

    def _integrand(self, jet, s, thrust):
        """Eq. 7's integrand at grid points (columns of the tau-jet), per unit time."""
        w1, w2, w3, _ = self.weights
        snap2 = ca.sum1(jet[9:12, :] ** 2) * s ** 8
        yawacc2 = jet[14, :] ** 2 * s ** 4
        value = w1 * snap2 + w2 * yawacc2
        if self.objective == "efficiency":
            value = value + w3 * thrust / self.vehicle.kT
        return value

    def _grid_blocks(self):
        """The per-grid-point pieces of the lifted NLP, for its structured derivatives.

        Every flat-map row and every objective term depends on one grid point's jet
        and T_f only, u = (jet, T_f). Returns the point's symbols, the flat-map outputs
        the constraints use, and, per constraint row, where it comes from.
        """
        source = np.array(self._row_source, dtype=float).reshape(-1, 3)
        used = sorted({int(r) for r in source[:, 0] if r >= 0})
        y, Tf, k = ca.SX.sym("y", JET_SIZE), ca.SX.sym("Tf"), ca.SX.sym("k", 5)
        s = self.basis.tau_end / Tf
        out = flat_map(self.vehicle)(y, s, k)
        iT, iY = self._n_c, self._n_c + 1 + self._nt
        # z index of u entry a at grid point i: T_f (a = 15) precedes the jets
        u_index = np.concatenate([iY + np.arange(JET_SIZE), [iT]])

        def z_of(a, points):
            return u_index[a] + np.where(a < JET_SIZE, JET_SIZE * points, 0)

        return dict(source=source, used=used, slot={r: n for n, r in enumerate(used)},
                    y=y, Tf=Tf, k=k, s=s, out=out, u=ca.vertcat(y, Tf), z_of=z_of,
                    iT=iT, iY=iY)

    @staticmethod
    def _scatter(shape, rows, cols):
        """Sparsity with entries (rows, cols), and a 0/1 matrix mapping values onto it."""
        sp = ca.Sparsity.triplet(shape[0], shape[1], rows.tolist(), cols.tolist())
        sr, sc = (np.array(v, dtype=int) for v in sp.get_triplet())
        # nonzeros are stored column-major: their linear indices are sorted
        nzi = np.searchsorted(sr + shape[0] * sc, rows + shape[0] * cols)
        gather = ca.DM(ca.Sparsity.triplet(sp.nnz(), len(rows), nzi.tolist(),
                                           list(range(len(rows)))), 1.0)
        return sp, sr, sc, gather

    def _structured_derivatives(self, zhat, params, g_scaled, trap):
        """IPOPT's constraint Jacobian and Lagrangian Hessian, assembled from grid blocks.

        CasADi's own derivatives of the inlined NLP interpret about 2 million
        operations for the Hessian and 0.7 million for the Jacobian. Here one grid
        point's block (the Hessian's 16 x 16, about 19k operations) is a CasADi
        function compiled to C like the flat map (:func:`~.flatness.compiled`), mapped
        over the grid and scattered into place; the few other constraints (targets,
        terrain, end speeds, linear rows) keep CasADi's derivatives. Both equal
        CasADi's to rounding (tested); the Hessian is 9x faster to evaluate.

        Returns
        -------
        (casadi.Function, casadi.Function)
            ``jac_g(x, p) -> (g, jac_g_x)`` and ``hess_lag(x, p, lam_f, lam_g) -> triu``.
        """
        N, nz, ng = self.num_points, zhat.numel(), g_scaled.numel()
        G = self._grid_blocks()
        source, used, slot, z_of = G["source"], G["used"], G["slot"], G["z_of"]
        n_mu = len(used)
        out_rows = np.flatnonzero(source[:, 0] >= 0)
        rest = np.flatnonzero(source[:, 0] < 0)

        x, p = ca.MX.sym("x", nz), ca.MX.sym("p", params.numel())
        lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", ng)
        D, J0, gscale = p[5:5 + nz], p[5 + nz], p[6 + nz:]
        z = D * x
        jets = ca.reshape(z[G["iY"]:], JET_SIZE, N)
        Dl = lambda idx: D[np.asarray(idx, dtype=int).tolist()]  # noqa: E731

        # the rest: CasADi's derivatives, rows of the flat map zeroed
        g_rest = ca.SX.zeros(ng)
        g_rest[rest.tolist()] = g_scaled[rest.tolist()]
        lam_s = ca.SX.sym("lam_g", ng)
        J_rest = ca.Function("jac_rest", [zhat, params], [ca.jacobian(g_rest, zhat)])(x, p)
        L_rest = ca.dot(lam_s[rest.tolist()], g_scaled[rest.tolist()])
        H_rest = ca.Function("hess_rest", [zhat, params, lam_s],
                             [ca.triu(ca.hessian(L_rest, zhat)[0])])(x, p, lam_g)

        # Jacobian rows of the flat-map constraints: d out_j / d u at their points
        Jp = ca.jacobian(G["out"][used], G["u"])
        jr, jc = (np.array(v, dtype=int) for v in Jp.sparsity().get_triplet())
        jac_block = compiled(ca.Function("jac_point", [G["y"], G["Tf"], G["k"]],
                                         [ca.vertcat(*Jp.nonzeros())]))
        # entries: for each flat-map row r, the block entries of its output
        by_out = {o: np.flatnonzero(jr == slot[o]) for o in used}
        e_rows, e_cols, e_src = [], [], []
        ne_j = len(jr)
        for r in out_rows:
            o, i = int(source[r, 0]), int(source[r, 1])
            e = by_out[o]
            e_rows.append(np.full(len(e), r))
            e_cols.append(z_of(jc[e], i))
            e_src.append(e + ne_j * i)
        e_rows, e_cols, e_src = (np.concatenate(v) for v in (e_rows, e_cols, e_src))
        sp, sr, sc, gather = self._scatter((ng, nz), e_rows, e_cols)
        pick = ca.DM(ca.Sparsity.triplet(len(e_src), ne_j * N, list(range(len(e_src))),
                                         e_src.tolist()), 1.0)
        weight = source[:, 2]  # 1 / the row's scale
        Jb = ca.vec(jac_block.map(N)(jets, z[G["iT"]], p[:5]))
        values = ca.mtimes(ca.mtimes(gather, pick), Jb) * weight[sr] / gscale[sr.tolist()] \
            * Dl(sc)
        g_fun = ca.Function("g", [zhat, params], [g_scaled])
        jac_g = ca.Function("nlp_jac_g", [x, p], [g_fun(x, p), ca.MX(sp, values) + J_rest],
                            ["x", "p"], ["g", "jac_g_x"])

        # Hessian: L_i = mu . out(u) + c T_f / tau_end integrand(u) per grid point
        mu, c = ca.SX.sym("mu", n_mu), ca.SX.sym("c")
        L = ca.dot(mu, G["out"][used]) + c * G["Tf"] / self.basis.tau_end * self._integrand(
            G["y"], G["s"], G["out"][INDEX["thrust"]])
        H = ca.triu(ca.hessian(L, G["u"])[0])
        hr, hc = (np.array(v, dtype=int) for v in H.sparsity().get_triplet())
        hess_block = compiled(ca.Function("hess_point", [G["y"], G["Tf"], G["k"], mu, c],
                                          [ca.vertcat(*H.nonzeros())]))
        pts = np.repeat(np.arange(N), len(hr))
        za, zb = z_of(np.tile(hr, N), pts), z_of(np.tile(hc, N), pts)
        sp, sr, sc, gather = self._scatter((nz, nz), np.minimum(za, zb), np.maximum(za, zb))
        # multipliers of the flat-map rows over their scales, per output and point
        mu_index = [slot[int(source[r, 0])] + n_mu * int(source[r, 1]) for r in out_rows]
        gather_mu = ca.DM(ca.Sparsity.triplet(n_mu * N, ng, mu_index, out_rows.tolist()),
                          source[out_rows, 2])
        Hb = hess_block.map(N)(jets, z[G["iT"]], p[:5],
                               ca.reshape(ca.mtimes(gather_mu, lam_g / gscale), n_mu, N),
                               lam_f / J0 * ca.DM(trap).T)
        values = ca.mtimes(gather, ca.vec(Hb)) * Dl(sr) * Dl(sc)
        hess_lag = ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [ca.MX(sp, values) + H_rest],
                               ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])
        return jac_g, hess_lag

    # ----------------------------------------------------------- guesses & scaling
    def fourier_guess(self, coefficients):
        """Fourier series through inlet, targets and outlet, fitted onto the basis.

        Times at the waypoints follow the chord length; the series is a straight
        line plus as many sine terms as there are targets, which interpolates them
        exactly. The flight time assumes the speed at which lift balances weight at
        6 deg angle of attack.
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
        speed = np.sqrt(self.vehicle.mass * self.vehicle.g / (k[0] * np.sin(np.radians(6.0))))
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

    def _jet_numeric(self, C, mats):
        rows = [mats[d] @ C[:, 0:3] for d in range(1, 5)] + [
            (mats[d] @ C[:, 3])[:, None] for d in range(3)]
        return np.hstack(rows)  # (n, 15)

    def _evaluate_grid(self, C, Tf, k, tau=None):
        mats = self._mats if tau is None else self.basis.matrices(tau, 4)
        jet = self._jet_numeric(C, mats)
        F = numeric_flat_map(self.vehicle)
        out = np.array(F.map(jet.shape[0])(jet.T, self.basis.tau_end / Tf, k))
        return {name: out[i] for i, name in enumerate(FLAT_OUTPUTS)}

    def _primal(self, guess):
        C = guess.coefficients
        Y = self._jet_numeric(C, self._mats).T if self.lifted else np.zeros((0, 0))
        return np.concatenate([C.ravel(order="F"), [guess.flight_time], guess.tau_targets,
                               Y.ravel(order="F")])

    def _scales(self, z0):
        nb = self.basis.num_basis
        D = np.ones_like(z0)
        C = z0[:self._n_c].reshape(nb, 4, order="F")
        for j in range(4):
            D[j * nb:(j + 1) * nb] = max(np.max(np.abs(C[:, j])), 1.0)
        D[self._n_c] = max(z0[self._n_c], 1.0)
        gscale = np.ones(len(self._names))
        if self.lifted:
            Y = z0[self._n_c + 1 + self._nt:].reshape(JET_SIZE, -1, order="F")
            # one scale per derivative order (x, y, z alike: a level guess has z rows
            # of zeros), floored so that no lifted variable is blown up
            ys = np.empty(JET_SIZE)
            for d in range(4):
                ys[3 * d:3 * d + 3] = max(np.max(np.abs(Y[3 * d:3 * d + 3])), 1.0)
            ys[12:] = np.maximum(np.max(np.abs(Y[12:]), axis=1), 1.0)
            D[self._n_c + 1 + self._nt:] = np.tile(ys, self.num_points)
            gscale[:self._lift_rows] = np.tile(ys, self.num_points)
        return D, gscale

    # -------------------------------------------------------------------- solve
    def solve(self, coefficients, initial_guess=None):
        """Optimize the trajectory for one set of design coefficients.

        Parameters
        ----------
        coefficients : mapping or sequence
            kL, kD [kg/m]; k_l, k_m, k_n [kg].
        initial_guess : Guess or TrajectoryResult, optional
            Warm start (default: the checked Fourier guess).

        Returns
        -------
        TrajectoryResult
            ``success`` is False when IPOPT did not converge; nothing is raised.
        """
        k = coefficient_vector(coefficients)
        if isinstance(initial_guess, TrajectoryResult):
            initial_guess = initial_guess.as_guess()
        if initial_guess is not None:
            return self._solve_from(k, initial_guess, 0.0, 0)
        cached = self.cached_cold_solve(k)
        if cached is not None:
            return cached
        if self.warmup:
            result = self._warmed_up(k, 0.0, 0, "effectiveness optimum")
        else:
            result = self._solve_from(k, self.initial_guess(k), 0.0, 0)
        if not result.success and self.fallback:
            result = self._fall_back(k, result)
        self._cold_cache = (k.tobytes(), result)
        return result

    def _fall_back(self, k, failed):
        """Second chances after a failed cold start; the first success, else the failure.

        Measured on designs of the co-design's DoE and infill: an effectiveness solve
        that wandered for 435 iterations from the Fourier guess converged in 30 from
        the same guess flown 25 % slower; an efficiency solve that failed in 500
        converged in 83 from the effectiveness optimum.
        """
        elapsed, iterations = failed.solve_time, failed.iterations
        base = self.initial_guess(k)
        slower = dataclasses.replace(base, flight_time=1.25 * base.flight_time,
                                     source=f"{base.source}, 1.25 x flight time, after a "
                                            "failed cold start")
        retry = self._solve_from(k, slower, elapsed, iterations)
        if retry.success:
            return retry
        elapsed, iterations = retry.solve_time, retry.iterations
        if self.objective == "efficiency" and not self.warmup:
            retry = self._warmed_up(k, elapsed, iterations,
                                    "effectiveness optimum, after a failed cold start")
            if retry.success:
                return retry
            elapsed, iterations = retry.solve_time, retry.iterations
        failed.solve_time, failed.iterations = elapsed, iterations
        failed.message = f"{failed.message} (and from every fallback start)"
        return failed

    def cached_cold_solve(self, k):
        """The last cold solve's result if it was for exactly these coefficients.

        A cold solve is deterministic, so asking again (the efficiency warm-up after
        the effectiveness component of the same design) costs nothing.
        """
        cache = getattr(self, "_cold_cache", None)
        key = coefficient_vector(k).tobytes()
        return cache[1] if cache is not None and cache[0] == key else None

    def _warmed_up(self, k, elapsed, iterations, source):
        fast = get_optimizer(self.mission, "effectiveness", **self._shared_options)
        first = fast.cached_cold_solve(k)
        if first is None:
            first = fast.solve(k)
            # the warm-up is part of this solve's cost
            elapsed, iterations = elapsed + first.solve_time, iterations + first.iterations
        guess = (Guess(first.coefficients, first.flight_time, first.tau_targets, source=source)
                 if first.success else self.initial_guess(k))
        return self._solve_from(k, guess, elapsed, iterations)

    def _solve_from(self, k, guess, elapsed, iterations):
        source = guess.source
        margin = self.margin
        # Limits are imposed on the grid; where the optimum overshoots between grid
        # points (checked on an independent fine grid), tighten the margin and
        # re-solve from the solution (a few warm iterations).
        for attempt in range(self.max_refinements + 1):
            result = self._solve_once(k, guess, margin)
            elapsed += result.solve_time
            iterations += result.iterations
            if not result.success:
                break
            overshoot = self.relative_violation(result.check(self.check_points))
            result.limit_overshoot = overshoot
            if overshoot <= self.limit_tolerance:
                break
            if attempt == self.max_refinements:
                result.success = False
                result.message = (f"limits exceeded between grid points by {overshoot:.2%} of "
                                  f"their range after {attempt} margin refinements")
                break
            margin = min(margin + 1.5 * overshoot, 0.2)
            guess = result.as_guess()
        result.solve_time = elapsed
        result.iterations = iterations
        result.margin = margin
        result.guess_source = source
        return result

    def relative_violation(self, violations):
        """Largest limit violation as a fraction of its limit's range."""
        lim, m = self.mission.limits, self.mission
        ranges = {
            "alpha": lim.alpha_max - lim.alpha_min, "beta": 2 * lim.beta_max,
            "thrust": lim.thrust_max - lim.thrust_min, "bank": 2 * lim.bank_max,
            "deflection": 2 * lim.deflection_max, "yaw_torque": 2 * lim.yaw_torque_max,
            "altitude": m.altitude_max - m.altitude_min,
        }
        return max(violations.get(name, 0.0) / span for name, span in ranges.items())

    def problem_data(self, k, guess, margin=None):
        """The scaled NLP's data for one solve: x0, p, bounds, and the scales D, J0.

        Returns
        -------
        dict
            ``x0, p, lbx, ubx, lbg, ubg`` (IPOPT's arguments) and the scales ``D``,
            ``J0``, ``gscale``.
        """
        margin = self.margin if margin is None else margin
        z0 = guess.x if guess.x is not None else self._primal(guess)
        D, gscale = self._scales(self._primal(guess) if guess.x is None else z0)
        J0 = float(self._eval(z0, k)[0])
        J0 = abs(J0) / 10.0 if np.isfinite(J0) and abs(J0) > 0 else 1.0
        p = np.concatenate([k, D, [J0], gscale])
        return dict(x0=z0 / D, p=p, lbx=self._lbx / D, ubx=self._ubx / D,
                    lbg=self._g_lb + margin * self._g_pad, ubg=self._g_ub - margin * self._g_pad,
                    D=D, J0=J0, gscale=gscale)

    def _warm(self):
        if self._warm_solver is None:
            opts = dict(self._opts)
            opts.update({"ipopt.warm_start_init_point": "yes",
                         "ipopt.warm_start_bound_push": 1e-6,
                         "ipopt.warm_start_mult_bound_push": 1e-6,
                         "ipopt.mu_init": 1e-5})
            self._warm_solver = _ipopt("trajectory_warm", self._nlp, opts)
        return self._warm_solver

    def _solve_once(self, k, guess, margin):
        data = self.problem_data(k, guess, margin)
        D, J0, gscale = data.pop("D"), data.pop("J0"), data.pop("gscale")
        args = data
        solver = self._solver
        if guess.lam_g is not None and guess.lam_x is not None:
            # multipliers are kept unscaled and mapped into this solve's scaling; a
            # warm start with them needs IPOPT's warm-start options (its own solver)
            args.update(lam_x0=guess.lam_x * D / J0, lam_g0=guess.lam_g * gscale / J0)
            solver = self._warm()
        t0 = time.perf_counter()
        sol = solver(**args)
        elapsed = time.perf_counter() - t0
        stats = solver.stats()
        z = np.array(sol["x"]).ravel() * D
        return self._result(z, k, stats, elapsed, guess.source, J0,
                            np.array(sol["lam_x"]).ravel() * J0 / D,
                            np.array(sol["lam_g"]).ravel() * J0 / gscale,
                            np.array(sol["lam_p"]).ravel())

    def _result(self, z, k, stats, elapsed, source, J0, lam_x, lam_g, lam_p):
        nb = self.basis.num_basis
        C = z[:self._n_c].reshape(nb, 4, order="F")
        Tf = float(z[self._n_c])
        taus = z[self._n_c + 1:self._n_c + 1 + self._nt]
        J, _, _ = self._eval(z, k)
        fine = np.linspace(0.0, self.basis.tau_end, 2001)
        out = self._evaluate_grid(C, Tf, k, fine)
        dt = Tf / self.basis.tau_end * (fine[1] - fine[0])
        energy = float(np.trapezoid(out["thrust"], dx=dt))
        omega2 = float(np.trapezoid(out["thrust"] / self.vehicle.kT, dx=dt))
        ok = stats.get("success", False) and all(
            np.all(np.isfinite(v)) for v in out.values())
        maxima = {
            "alpha": float(np.max(out["alpha"])),
            "beta": float(np.max(np.abs(out["beta"]))),
            "thrust": float(np.max(out["thrust"])),
            "bank": float(np.max(np.abs(out["phi"]))),
            "deflection": float(max(np.max(np.abs(out["delta1"])),
                                    np.max(np.abs(out["delta2"])))),
            "yaw_torque": float(np.max(np.abs(out["yaw_torque"]))),
        }
        # post-optimality: the optimal objective's sensitivity to the parameters k
        # (the scaled NLP's lam_p, times the objective scale)
        sens = dict(zip(("kL", "kD", "k_l", "k_m", "k_n"), (-lam_p[:5] * J0).tolist()))
        return TrajectoryResult(
            success=bool(ok), message=str(stats.get("return_status", "unknown")),
            iterations=_iterations(stats, self.max_iter), solve_time=elapsed,
            flight_time=Tf, J_energy=energy, J_omega2=omega2, objective_value=float(J),
            target_times=taus * Tf / self.basis.tau_end,
            max_yaw_torque=maxima["yaw_torque"], coefficients=C, tau_targets=taus,
            design_coefficients=k, objective=self.objective, guess_source=source,
            maxima=maxima, objective_sensitivity=sens, _optimizer=self, _primal=z,
            _lam_x=lam_x, _lam_g=lam_g)

    # --------------------------------------------------------- post-processing
    def sample(self, C, Tf, k, t):
        """Flat-map evaluation of a trajectory at times t [s] (see TrajectoryResult)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if np.any(t < -1e-9) or np.any(t > Tf * (1 + 1e-9)):
            raise ValueError(f"t must lie in [0, flight_time = {Tf:.6g}] s")
        tau = np.clip(t * self.basis.tau_end / Tf, 0.0, self.basis.tau_end)
        out = self._evaluate_grid(C, Tf, k, tau)
        s = self.basis.tau_end / Tf
        pos = self.basis.matrix(tau) @ C[:, 0:3]
        vel = self.basis.matrix(tau, 1) @ C[:, 0:3] * s
        return {
            "position": pos,
            "attitude": np.column_stack([out["psi"], out["phi"], out["theta"]]),
            "velocity": vel,
            "body_rates": np.column_stack([out["wx"], out["wy"], out["wz"]]),
            "omega": out["omega"], "delta1": out["delta1"], "delta2": out["delta2"],
            "yaw_torque": out["yaw_torque"], "alpha": out["alpha"], "beta": out["beta"],
            "thrust": out["thrust"], "speed": out["speed"],
        }

    def check(self, result, num_points=1001):
        """Worst violation of every limit on an independent grid (see TrajectoryResult)."""
        m, lim = self.mission, self.mission.limits
        t = np.linspace(0.0, result.flight_time, num_points)
        smp = result.sample(t)

        def over(values, lo, hi):
            return float(max(np.max(lo - values, initial=0.0), np.max(values - hi, initial=0.0),
                             0.0))

        z = smp["position"][:, 2]
        floor = m.altitude_min + (m.terrain(smp["position"][:, 0], smp["position"][:, 1])
                                  + m.clearance if m.ridges else 0.0)
        viol = {
            "alpha": over(smp["alpha"], lim.alpha_min, lim.alpha_max),
            "beta": over(smp["beta"], -lim.beta_max, lim.beta_max),
            "thrust": over(smp["thrust"], lim.thrust_min, lim.thrust_max),
            "bank": over(smp["attitude"][:, 1], -lim.bank_max, lim.bank_max),
            "deflection": max(over(smp["delta1"], -lim.deflection_max, lim.deflection_max),
                              over(smp["delta2"], -lim.deflection_max, lim.deflection_max)),
            "altitude": max(float(np.max(floor - z, initial=0.0)),
                            float(np.max(z - m.altitude_max, initial=0.0)), 0.0),
        }
        if self.yaw_model == "augmented":
            viol["yaw_torque"] = over(smp["yaw_torque"], -lim.yaw_torque_max,
                                      lim.yaw_torque_max)
        ends = result.sample([0.0, result.flight_time])
        viol["inlet"] = float(np.linalg.norm(ends["position"][0] - np.array(m.inlet)))
        viol["outlet"] = float(np.linalg.norm(ends["position"][1] - np.array(m.outlet)))
        if m.equal_end_speeds:
            viol["end_speeds"] = float(abs(ends["speed"][0] - ends["speed"][1]))
        hits = result.sample(result.target_times)["position"] if m.targets else np.zeros((0, 3))
        miss = [max(0.0, float(np.linalg.norm(p - np.array(tg.position))) - tg.radius)
                for p, tg in zip(hits, m.targets)]
        viol["target_miss"] = max(miss, default=0.0)
        return viol

    def simulate(self, result, num_points=201, with_yaw_torque=True):
        """Forward simulation of a result's inputs (see TrajectoryResult.simulate)."""
        Tf = result.flight_time

        def state(t):
            smp = result.sample(np.clip(np.atleast_1d(t), 0.0, Tf))
            return np.column_stack([smp["position"], smp["attitude"], smp["velocity"],
                                    smp["body_rates"]]).T

        def u_of_t(t):
            smp = result.sample([min(max(t, 0.0), Tf)])
            return np.array([smp["omega"][0], smp["delta1"][0], smp["delta2"][0]])

        def rz_of_t(t):
            return result.sample([min(max(t, 0.0), Tf)])["yaw_torque"][0]

        t_eval = np.linspace(0.0, Tf, num_points)
        reference = state(t_eval)
        sol = simulate(reference[:, 0], u_of_t, (0.0, Tf), result.design_coefficients,
                       self.vehicle, rz_of_t if with_yaw_torque else None, t_eval)
        states = sol.y
        n = states.shape[1]
        pos_err = float(np.max(np.linalg.norm(states[:3] - reference[:3, :n], axis=0)))
        att = states[3:6] - reference[3:6, :n]
        att_err = float(np.max(np.abs(np.angle(np.exp(1j * att)))))
        return {"t": sol.t, "states": states, "reference": reference,
                "position_error": pos_err if sol.success else np.inf,
                "attitude_error": att_err if sol.success else np.inf,
                "integrator_success": bool(sol.success)}


def _iterations(stats, max_iter):
    # IPOPT leaves iter_count unset (garbage) when it stops before iterating, e.g. on
    # an invalid option
    count = int(stats.get("iter_count", 0))
    return count if 0 <= count <= max_iter else 0


_CASADI_NLPSOL_OPTIONS = {"print_time", "expand", "error_on_fail", "verbose", "record_time"}

_OPTIMIZERS = {}


def get_optimizer(mission=None, objective="efficiency", **options):
    """A cached TrajectoryOptimizer (the NLP is built once per settings per process)."""
    m = load_mission(mission)
    # options equal to their defaults do not make another optimizer
    defaults = {name: p.default for name, p in
                inspect.signature(TrajectoryOptimizer.__init__).parameters.items()}
    unknown = set(options) - set(defaults)
    if unknown:
        raise TypeError(f"unknown TrajectoryOptimizer options {sorted(unknown)}")
    full = {name: options.get(name, default) for name, default in defaults.items()
            if name not in ("self", "mission", "objective")}
    key = (m, objective, tuple(sorted((k, repr(v)) for k, v in full.items())))
    if key not in _OPTIMIZERS:
        _OPTIMIZERS[key] = TrajectoryOptimizer(m, objective, **options)
    return _OPTIMIZERS[key]


def solve_trajectory(coefficients, mission=None, objective="efficiency", initial_guess=None,
                     **options):
    """Optimize the flat trajectory of one design.

    Parameters
    ----------
    coefficients : mapping or sequence
        kL, kD [kg/m]; k_l, k_m, k_n [kg].
    mission : Mission, dict, path or None
        Default: the paper's survey mission.
    objective : {'efficiency', 'effectiveness'}
    initial_guess : Guess or TrajectoryResult, optional
    **options
        :class:`TrajectoryOptimizer` options.

    Returns
    -------
    TrajectoryResult
    """
    return get_optimizer(mission, objective, **options).solve(coefficients, initial_guess)
