"""The trajectory NLP, built once per optimizer: variables, constraints, objective.

Two collaborators of :class:`~uas_codesign_mdao.flight.trajectory.TrajectoryOptimizer`
(the formulation is summarized there): :class:`TrajectoryNLP`, the CasADi graph of the
lifted NLP with the coefficients as parameters, its bounds and scaling, and numeric
evaluation of the spline jet and the flat map on a grid; and :class:`IpoptSolvers`,
IPOPT on it (a cold and a warm-start solver) stopped at a wall-clock deadline.
"""

import os
import time

import casadi as ca
import numpy as np

from .derivatives import structured_derivatives
from .dynamics import NUM_COEFFICIENTS, coefficient_vector
from .flatness import FLAT_OUTPUTS, INDEX, JET_SIZE, flat_map, numeric_flat_map
from .mission import altitude_span

_CASADI_NLPSOL_OPTIONS = {"print_time", "expand", "error_on_fail", "verbose", "record_time"}


def ipopt_solver(name, nlp, opts):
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


class _Deadline(ca.Callback):
    """IPOPT iteration callback that stops the solve once a wall-clock deadline passed.

    IPOPT then returns ``User_Requested_Stop``. ``deadline`` is a
    ``time.perf_counter()`` value (infinite: never stop).
    """

    def __init__(self, nx, ng, npar):
        ca.Callback.__init__(self)
        self._sizes = {"x": nx, "lam_x": nx, "g": ng, "lam_g": ng, "lam_p": npar, "f": 1}
        self.deadline = np.inf
        self.construct("deadline", {})

    def get_n_in(self):
        return ca.nlpsol_n_out()

    def get_n_out(self):
        return 1

    def get_name_in(self, i):
        return ca.nlpsol_out(i)

    def get_name_out(self, i):
        return "stop"

    def get_sparsity_in(self, i):
        size = self._sizes.get(ca.nlpsol_out(i))
        return ca.Sparsity(0, 0) if size is None else ca.Sparsity.dense(size)

    def eval(self, arg):
        return [1 if time.perf_counter() > self.deadline else 0]


class TrajectoryNLP:
    """The scaled, lifted NLP of one mission, objective and settings (built once).

    Parameters
    ----------
    mission : Mission
    objective : {'efficiency', 'effectiveness'}
    basis : BSplineBasis
    settings : TrajectorySettings

    Attributes
    ----------
    problem : dict
        CasADi's NLP (``x``: the scaled variables, ``p``: the parameters k, D, J0,
        gscale, ``f``, ``g``).
    options : dict
        The ``nlpsol`` options (IPOPT's, and the structured ``jac_g`` / ``hess_lag``),
        without the deadline callback (:class:`IpoptSolvers` adds it).
    functions : casadi.Function
        ``(x, p) -> (f, g)`` of the scaled NLP, for other solvers (benchmarks).
    evaluate : casadi.Function
        ``(z, k) -> (J, energy, out)`` at an unscaled primal point ``z``.
    names, row_point : ndarray
        Per constraint row: the limit (or constraint) it belongs to, and its grid
        point (-1: none).
    g_lb, g_ub, g_pad : ndarray
        Constraint bounds, and each row's margin unit (0: not tightened).
    lbx, ubx : ndarray
        Bounds of the unscaled primal point.
    tau, grid_size : ndarray, int
        The grid in normalized time (:meth:`grid`) and its size.
    num_params : int
        Entries of the parameter vector.
    """

    def __init__(self, mission, objective, basis, settings):
        self.mission, self.vehicle, self.objective = mission, mission.vehicle, objective
        self.basis, self.settings = basis, settings
        self.weights, self.lifted = settings.weights, settings.lifted
        self._build()

    def _build(self):
        m = self.mission
        b = self.basis
        st = self.settings
        nb = b.num_basis
        nt = len(m.targets)
        tau = self.grid()
        N = self.grid_size = len(tau)
        mats = b.matrices(tau, 4)
        self.mats = mats

        C = ca.SX.sym("C", nb, 4)           # spline coefficients
        Tf = ca.SX.sym("Tf")
        taus = ca.SX.sym("tau_t", nt)
        Ysym = ca.SX.sym("Y", JET_SIZE, N)  # lifted jet (tau derivatives)
        k = ca.SX.sym("k", NUM_COEFFICIENTS)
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
        self.row_source = []
        # the grid point of each row (-1: none), where a local margin refinement acts
        row_points = []

        def add(expr, lo, hi, name, scale=1.0, tighten=False, source=None, span=None,
                points=None):
            # rows lo <= expr <= hi, divided by scale; tightened limits move inwards
            # by the margin times their range at solve time
            expr = ca.vec(expr) / scale
            n = expr.numel()
            g.append(expr)
            lbg.append(np.full(n, lo / scale, dtype=float))
            ubg.append(np.full(n, hi / scale, dtype=float))
            # a limit's range, or the span given (one-sided rows, altitude)
            span = (hi - lo) if span is None else span
            pads.append(np.full(n, span / scale if tighten else 0.0))
            names.extend([name] * n)
            if source is None:
                self.row_source.extend([(-1, -1, 0.0)] * n)
            else:
                row, points = source
                self.row_source.extend((row, i, 1.0 / scale) for i in points)
            row_points.extend([-1] * n if points is None else points)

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
        if st.yaw_model == "augmented":
            add_out("yaw_torque", -lim.yaw_torque_max, lim.yaw_torque_max, "yaw_torque",
                    lim.yaw_torque_max, **band)
        add_out("vbx", st.min_forward_speed, np.inf, "forward_speed", 10.0)
        # altitude band and terrain: positions at the grid are linear in C
        z = ca.mtimes(mats[0], C[:, 2])
        add(z, m.altitude_min, m.altitude_max, "altitude", 10.0, span=self.altitude_span,
            points=range(N), **band)
        if m.ridges:
            x = ca.mtimes(mats[0], C[:, 0])
            y = ca.mtimes(mats[0], C[:, 1])
            clear = z - m.terrain(x, y, lib=ca) - (m.altitude_min + m.clearance)
            # tightened like the floor it raises: the margin refinement then also
            # removes dips into the clearance between grid points
            add(clear, 0.0, np.inf, "terrain", 10.0, span=self.altitude_span,
                points=range(N), **band)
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
        if st.level_ends:
            # enter and leave wings level and not rotating (velocity direction still
            # free): without it the optimum starts and ends inside one grid interval
            # in a steep bank it rolls out of, far beyond the yaw-torque limit there
            for name in ("phi", "wx", "wy", "wz"):
                add_out(name, 0.0, 0.0, "level_ends", points=[0, N - 1])

        # objective: trapezoid in tau, dt = T_f / tau_end dtau
        w1, w2, w3, w4 = self.weights
        dtau = np.diff(tau)
        trap = np.concatenate([[0.5 * dtau[0]], 0.5 * (dtau[:-1] + dtau[1:]), [0.5 * dtau[-1]]])
        J = ca.mtimes(self.integrand(Y, s, out[INDEX["thrust"], :]), trap) * (Tf / b.tau_end)
        if self.objective == "effectiveness":
            J = J + w4 * Tf
        energy = ca.mtimes(out[INDEX["thrust"], :], trap) * (Tf / b.tau_end)

        self.names = np.array(names)
        self.g_lb = np.concatenate(lbg)
        self.g_ub = np.concatenate(ubg)
        self.g_pad = np.concatenate(pads)
        self.row_point = np.array(row_points, dtype=int)
        self.tau = tau
        z_vars = ca.vertcat(ca.vec(C), Tf, taus, ca.vec(Ysym) if self.lifted else ca.SX(0, 1))
        #: the primal point is (C, T_f, target taus, lifted jets): where each part starts
        self.n_c = nb * 4
        self.nt = nt
        # variable bounds: clamped ends of p fixed to inlet / outlet
        lbx = np.full(z_vars.numel(), -np.inf)
        ubx = np.full(z_vars.numel(), np.inf)
        for j in range(3):
            lbx[j * nb] = ubx[j * nb] = m.inlet[j]
            lbx[j * nb + nb - 1] = ubx[j * nb + nb - 1] = m.outlet[j]
        lbx[self.n_c] = 1.0
        ubx[self.n_c] = st.max_flight_time
        lbx[self.n_c + 1:self.n_c + 1 + nt] = 0.0
        ubx[self.n_c + 1:self.n_c + 1 + nt] = b.tau_end
        self.lbx, self.ubx = lbx, ubx

        # scaled problem: z = D zhat; objective / J0 (J0 a parameter)
        D = ca.SX.sym("D", z_vars.numel())
        zhat = ca.SX.sym("zhat", z_vars.numel())
        J0 = ca.SX.sym("J0")
        gscale = ca.SX.sym("gscale", len(names))
        params = ca.vertcat(k, D, J0, gscale)
        subs = ca.substitute([J / J0, ca.vertcat(*g) / gscale], [z_vars], [D * zhat])
        self.num_params = params.numel()
        nlp = {"x": zhat, "p": params, "f": subs[0], "g": subs[1]}
        opts = {
            "ipopt.print_level": 0,
            "print_time": False,
            "ipopt.max_iter": st.max_iter,
            "ipopt.tol": 1e-6,
            "ipopt.acceptable_tol": 1e-4,
            "ipopt.acceptable_iter": 10,
            # measured: monotone converges in half the iterations on effectiveness
            # and fails on efficiency, where adaptive succeeds
            "ipopt.mu_strategy": "monotone" if self.objective == "effectiveness" else "adaptive",
            "ipopt.max_wall_time": st.max_time,
            "ipopt.sb": "yes",
        }
        for key, value in st.solver_options.items():
            opts[key if ("." in key or key in _CASADI_NLPSOL_OPTIONS) else f"ipopt.{key}"] = value
        if self.lifted and st.derivatives == "structured":
            opts["jac_g"], opts["hess_lag"] = structured_derivatives(
                self, zhat, params, subs[1], trap)
        self.problem, self.options = nlp, opts
        self.num_constraints = len(names)
        # the same scaled NLP as plain functions, for other solvers (benchmarks)
        self.functions = ca.Function("nlp_fg", [zhat, params], [subs[0], subs[1]],
                                     ["x", "p"], ["f", "g"])
        self.evaluate = ca.Function("eval", [z_vars, k], [J, energy, out], ["z", "k"],
                                    ["J", "energy", "out"])
        self._lift_rows = names.count("lift")

    def grid(self):
        """The solver's grid in normalized time.

        ``num_points`` uniform points, the first and last interval each split into
        ``end_points + 1`` (where the level ends meet the first and last turn).
        """
        b, st = self.basis, self.settings
        tau = np.linspace(0.0, b.tau_end, st.num_points)
        if st.end_points:
            h = tau[1] - tau[0]
            extra = h * np.arange(1, st.end_points + 1) / (st.end_points + 1)
            tau = np.sort(np.concatenate([tau, extra, b.tau_end - extra]))
        return tau

    @property
    def altitude_span(self):
        """The unit of altitude margins [m] (:func:`~.mission.altitude_span`)."""
        return altitude_span(self.mission)

    def integrand(self, jet, s, thrust):
        """Eq. 7's integrand at grid points (columns of the tau-jet), per unit time."""
        w1, w2, w3, _ = self.weights
        snap2 = ca.sum1(jet[9:12, :] ** 2) * s ** 8
        yawacc2 = jet[14, :] ** 2 * s ** 4
        value = w1 * snap2 + w2 * yawacc2
        if self.objective == "efficiency":
            value = value + w3 * thrust / self.vehicle.kT
        return value

    def jet_numeric(self, C, mats):
        """The tau-jet (v, a, j, snap of p; psi, psi', psi'') of coefficients C, (n, 15)."""
        rows = [mats[d] @ C[:, 0:3] for d in range(1, 5)] + [
            (mats[d] @ C[:, 3])[:, None] for d in range(3)]
        return np.hstack(rows)  # (n, 15)

    def evaluate_grid(self, C, Tf, k, tau=None, mats=None):
        """The flat map's outputs (by name) of a trajectory on the grid or at ``tau``."""
        k = coefficient_vector(k)
        if mats is None:
            mats = self.mats if tau is None else self.basis.matrices(tau, 4)
        jet = self.jet_numeric(C, mats)
        F = numeric_flat_map(self.vehicle)
        out = np.array(F.map(jet.shape[0])(jet.T, self.basis.tau_end / Tf, k))
        return {name: out[i] for i, name in enumerate(FLAT_OUTPUTS)}

    def primal(self, guess):
        """The unscaled primal point of a guess (its jets on this grid when lifted)."""
        C = guess.coefficients
        Y = self.jet_numeric(C, self.mats).T if self.lifted else np.zeros((0, 0))
        return np.concatenate([C.ravel(order="F"), [guess.flight_time], guess.tau_targets,
                               Y.ravel(order="F")])

    def _scales(self, z0):
        nb = self.basis.num_basis
        D = np.ones_like(z0)
        C = z0[:self.n_c].reshape(nb, 4, order="F")
        for j in range(4):
            D[j * nb:(j + 1) * nb] = max(np.max(np.abs(C[:, j])), 1.0)
        D[self.n_c] = max(z0[self.n_c], 1.0)
        gscale = np.ones(len(self.names))
        if self.lifted:
            Y = z0[self.n_c + 1 + self.nt:].reshape(JET_SIZE, -1, order="F")
            # one scale per derivative order (x, y, z alike: a level guess has z rows
            # of zeros), floored so that no lifted variable is blown up
            ys = np.empty(JET_SIZE)
            for d in range(4):
                ys[3 * d:3 * d + 3] = max(np.max(np.abs(Y[3 * d:3 * d + 3])), 1.0)
            ys[12:] = np.maximum(np.max(np.abs(Y[12:]), axis=1), 1.0)
            D[self.n_c + 1 + self.nt:] = np.tile(ys, self.grid_size)
            gscale[:self._lift_rows] = np.tile(ys, self.grid_size)
        return D, gscale

    def problem_data(self, k, guess, margin=None):
        """The scaled NLP's data for one solve: x0, p, bounds, and the scales D, J0.

        Returns
        -------
        dict
            ``x0, p, lbx, ubx, lbg, ubg`` (IPOPT's arguments) and the scales ``D``,
            ``J0``, ``gscale``.
        """
        # a scalar, or one margin per constraint row (after local refinements)
        k = coefficient_vector(k)
        margin = self.settings.margin if margin is None else np.asarray(margin, dtype=float)
        z0 = guess.x if guess.x is not None else self.primal(guess)
        D, gscale = self._scales(self.primal(guess) if guess.x is None else z0)
        J0 = float(self.evaluate(z0, k)[0])
        J0 = abs(J0) / 10.0 if np.isfinite(J0) and abs(J0) > 0 else 1.0
        p = np.concatenate([k, D, [J0], gscale])
        return dict(x0=z0 / D, p=p, lbx=self.lbx / D, ubx=self.ubx / D,
                    lbg=self.g_lb + margin * self.g_pad, ubg=self.g_ub - margin * self.g_pad,
                    D=D, J0=J0, gscale=gscale)


class IpoptSolvers:
    """IPOPT on a :class:`TrajectoryNLP`: the cold solver, a warm-start one, a deadline.

    The warm-start solver (IPOPT's warm-start options: its options are fixed once a
    solver is built) is built on first use. Every solve is stopped once the deadline
    it is given passes (an iteration callback; IPOPT returns ``User_Requested_Stop``).

    Parameters
    ----------
    nlp : TrajectoryNLP
    """

    #: IPOPT's options for a start from a primal point with its multipliers
    WARM_START = {"ipopt.warm_start_init_point": "yes", "ipopt.warm_start_bound_push": 1e-6,
                  "ipopt.warm_start_mult_bound_push": 1e-6, "ipopt.mu_init": 1e-5}

    def __init__(self, nlp):
        self.nlp = nlp
        self._stopper = _Deadline(nlp.lbx.size, nlp.num_constraints, nlp.num_params)
        self.options = dict(nlp.options, iteration_callback=self._stopper)
        self.cold = ipopt_solver("trajectory", nlp.problem, self.options)
        self._warm = None

    @property
    def deadline(self):
        """The deadline armed for the solve under way (``inf`` between solves)."""
        return self._stopper.deadline

    def warm(self):
        """The warm-start solver (built on first use)."""
        if self._warm is None:
            self._warm = ipopt_solver("trajectory_warm", self.nlp.problem,
                                      dict(self.options, **self.WARM_START))
        return self._warm

    def solve(self, args, warm, deadline):
        """One IPOPT solve of ``args`` (nlpsol's inputs); stopped at ``deadline``.

        Returns
        -------
        (dict, dict, float)
            The solution, IPOPT's stats, the wall time [s].
        """
        solver = self.warm() if warm else self.cold
        self._stopper.deadline = deadline
        try:
            t0 = time.perf_counter()
            sol = solver(**args)
            elapsed = time.perf_counter() - t0
        finally:
            self._stopper.deadline = np.inf
        return sol, solver.stats(), elapsed
