"""The result of a trajectory optimization and its post-processing.

Sampling the flat trajectory, checking every limit on an independent grid, and the
forward simulation of its inputs (flyability).
"""

from dataclasses import dataclass, field

import numpy as np

from .dynamics import COEFFICIENT_NAMES, NUM_COEFFICIENTS, simulate
from .guesses import Guess


class TrajectoryError(RuntimeError):
    """The trajectory optimization failed (message says why)."""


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
        Largest ``|r_z|`` on a fine grid [N m].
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
    diagnosis: str = ""
    budget_exhausted: bool = False
    _optimizer: object = field(default=None, repr=False)
    _primal: np.ndarray = field(default=None, repr=False)
    _lam_x: np.ndarray = field(default=None, repr=False)
    _lam_g: np.ndarray = field(default=None, repr=False)

    @property
    def optimizer(self):
        """The TrajectoryOptimizer that produced this result.

        After a basis or grid fallback it is the larger problem's own; its ``settings``,
        ``basis`` and ``num_points`` say what was solved.
        """
        return self._optimizer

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

    def state(self):
        """Return the solution as plain data: a warm start that pickles and goes in a ledger.

        Returns
        -------
        dict
            ``num_basis``, ``num_points`` (the basis and grid it was found on),
            ``design_coefficients``, ``coefficients``, ``flight_time``, ``tau_targets``,
            and the NLP's primal point ``x`` with its multipliers ``lam_x``, ``lam_g``
            (None where absent). :class:`OptimumState` reads it back.
        """
        guess = self.as_guess()

        def array(value):
            return None if value is None else np.asarray(value, float)

        return {"num_basis": int(self._optimizer.basis.num_basis),
                "num_points": int(self._optimizer.num_points),
                "design_coefficients": array(self.design_coefficients),
                "coefficients": np.asarray(guess.coefficients, float),
                "flight_time": float(guess.flight_time),
                "tau_targets": np.asarray(guess.tau_targets, float),
                "x": array(guess.x), "lam_x": array(guess.lam_x), "lam_g": array(guess.lam_g)}

    def check(self, num_points=1001):
        """Worst limit violations on a grid independent of the solver's (0 = none).

        Returns
        -------
        dict
            Violation per limit (in the limit's units: rad, N, N m, m), and the
            target miss distances ``target_miss`` [m].
        """
        return self._optimizer.check(self, num_points)

    def diagnose(self, num_points=1001):
        """One line naming the worst violated limit or target: where and by how much."""
        return self._optimizer.diagnose(self, num_points)

    def simulate(self, num_points=201, with_yaw_torque=True, coefficients=None):
        """Integrate the forward model with this trajectory's inputs (flyability).

        Parameters
        ----------
        num_points : int
            Output times, uniform over the flight (the errors are their maxima).
        with_yaw_torque : bool
            Apply the virtual yaw torque r_z (False: the elevons and thrust alone).
        coefficients : mapping or sequence, optional
            The aircraft that flies the inputs (default: the one they were optimized
            for), e.g. to see that another flat model does not fly them.

        Returns
        -------
        dict
            ``t``, simulated ``states`` (12, n) and the flat map's ``reference`` (12, n),
            ``position_error`` [m] and ``attitude_error`` [rad] (max over the flight).
        """
        return self._optimizer.simulate(self, num_points, with_yaw_torque, coefficients)


def _iterations(stats, max_iter):
    # IPOPT leaves iter_count unset (garbage) when it stops before iterating, e.g. on
    # an invalid option
    count = int(stats.get("iter_count", 0))
    return count if 0 <= count <= max_iter else 0


def _xyz(p):
    return "(" + ", ".join(f"{float(v):.4g}" for v in p) + ")"


class TrajectoryAnalysis:
    """Results of one NLP: built from a solution, sampled, checked, diagnosed, simulated.

    A collaborator of :class:`~.trajectory.TrajectoryOptimizer`, whose ``sample``,
    ``check``, ``diagnose``, ``limit_profiles`` and ``simulate`` are these.

    Parameters
    ----------
    nlp : TrajectoryNLP
    """

    def __init__(self, nlp):
        self.nlp = nlp
        self.mission, self.vehicle, self.basis = nlp.mission, nlp.vehicle, nlp.basis
        self.settings = nlp.settings

    def result(self, owner, z, k, stats, elapsed, source, J0, lam_x, lam_g, lam_p):
        """The TrajectoryResult of IPOPT's solution ``z`` (unscaled), found by ``owner``.

        Parameters
        ----------
        owner : TrajectoryOptimizer
            What the result samples, checks and simulates itself with.
        z : ndarray
            The primal point.
        k : ndarray
            The design coefficients.
        stats : dict
            IPOPT's stats (``success``, ``return_status``, ``iter_count``).
        elapsed : float
            Wall time [s].
        source : str
            Where the start came from.
        J0 : float
            The objective's scale.
        lam_x, lam_g, lam_p : ndarray or None
            Unscaled multipliers (``lam_p`` of the scaled NLP: the parameters' ones).
        """
        nlp = self.nlp
        nb = self.basis.num_basis
        C = z[:nlp.n_c].reshape(nb, 4, order="F")
        Tf = float(z[nlp.n_c])
        taus = z[nlp.n_c + 1:nlp.n_c + 1 + nlp.nt]
        J, _, _ = nlp.evaluate(z, k)
        fine = np.linspace(0.0, self.basis.tau_end, 2001)
        out = nlp.evaluate_grid(C, Tf, k, fine)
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
        sens = dict(zip(COEFFICIENT_NAMES, (-lam_p[:NUM_COEFFICIENTS] * J0).tolist()))
        return TrajectoryResult(
            success=bool(ok), message=str(stats.get("return_status", "unknown")),
            iterations=_iterations(stats, self.settings.max_iter), solve_time=elapsed,
            flight_time=Tf, J_energy=energy, J_omega2=omega2, objective_value=float(J),
            target_times=taus * Tf / self.basis.tau_end,
            max_yaw_torque=maxima["yaw_torque"], coefficients=C, tau_targets=taus,
            design_coefficients=k, objective=nlp.objective, guess_source=source,
            maxima=maxima, objective_sensitivity=sens, _optimizer=owner, _primal=z,
            _lam_x=lam_x, _lam_g=lam_g)

    def sample(self, C, Tf, k, t):
        """Flat-map evaluation of a trajectory at times t [s] (see TrajectoryResult)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if np.any(t < -1e-9) or np.any(t > Tf * (1 + 1e-9)):
            raise ValueError(f"t must lie in [0, flight_time = {Tf:.6g}] s")
        tau = np.clip(t * self.basis.tau_end / Tf, 0.0, self.basis.tau_end)
        out = self.nlp.evaluate_grid(C, Tf, k, tau)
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

    def limit_profiles(self, result, num_points=1001):
        """Violation of every path limit at each time of an independent grid.

        One source of truth for :meth:`check` and :meth:`diagnose`.

        Returns
        -------
        (ndarray, ndarray, dict)
            Times [s] (n,), positions (n, 3) [m], and per limit the violation at each
            time (n,), 0 where the limit holds, in the limit's units (rad, N, N m, m).
        """
        return self.profiles_of(result.coefficients, result.flight_time,
                                result.design_coefficients, num_points)

    def profiles_of(self, C, Tf, k, num_points=1001):
        """:meth:`limit_profiles` of spline coefficients C and flight time Tf [s]."""
        m, lim = self.mission, self.mission.limits
        t = np.linspace(0.0, Tf, num_points)
        smp = self.sample(C, Tf, k, t)

        def over(values, lo, hi):
            return np.maximum(np.maximum(lo - values, values - hi), 0.0)

        z = smp["position"][:, 2]
        floor = m.altitude_min + (m.terrain(smp["position"][:, 0], smp["position"][:, 1])
                                  + m.clearance if m.ridges else 0.0)
        profiles = {
            "alpha": over(smp["alpha"], lim.alpha_min, lim.alpha_max),
            "beta": over(smp["beta"], -lim.beta_max, lim.beta_max),
            "thrust": over(smp["thrust"], lim.thrust_min, lim.thrust_max),
            "bank": over(smp["attitude"][:, 1], -lim.bank_max, lim.bank_max),
            "deflection": np.maximum(
                over(smp["delta1"], -lim.deflection_max, lim.deflection_max),
                over(smp["delta2"], -lim.deflection_max, lim.deflection_max)),
            "altitude": np.maximum(np.maximum(floor - z, z - m.altitude_max), 0.0),
        }
        if self.settings.yaw_model == "augmented":
            profiles["yaw_torque"] = over(smp["yaw_torque"], -lim.yaw_torque_max,
                                          lim.yaw_torque_max)
        return t, smp["position"], profiles

    def check(self, result, num_points=1001):
        """Worst violation of every limit on an independent grid (see TrajectoryResult)."""
        m = self.mission
        _, _, profiles = self.limit_profiles(result, num_points)
        viol = {name: float(np.max(values, initial=0.0)) for name, values in profiles.items()}
        ends = result.sample([0.0, result.flight_time])
        viol["inlet"] = float(np.linalg.norm(ends["position"][0] - np.array(m.inlet)))
        viol["outlet"] = float(np.linalg.norm(ends["position"][1] - np.array(m.outlet)))
        if m.equal_end_speeds:
            viol["end_speeds"] = float(abs(ends["speed"][0] - ends["speed"][1]))
        viol["target_miss"] = max(self.target_misses(result), default=0.0)
        return viol

    def target_misses(self, result):
        """Distance [m] by which each target is missed (beyond its radius)."""
        m = self.mission
        if not m.targets:
            return []
        hits = result.sample(np.clip(result.target_times, 0.0, result.flight_time))["position"]
        return [max(0.0, float(np.linalg.norm(p - np.array(tg.position))) - tg.radius)
                for p, tg in zip(hits, m.targets)]

    def diagnose(self, result, num_points=1001):
        """One line: the limit (or target) a trajectory violates most, where, by how much.

        Relative to each limit's range (as the margin refinement measures it). Names
        the time, the position and the leg (between which targets) of the worst point;
        for a missed target its index and the miss distance.
        """
        m, lim = self.mission, self.mission.limits
        t, pos, profiles = self.limit_profiles(result, num_points)
        spans = self.limit_spans()
        worst, value, at = None, 0.0, 0
        for name, values in profiles.items():
            i = int(np.argmax(values))
            if values[i] / spans[name] > value:
                worst, value, at = name, values[i] / spans[name], i
        misses = self.target_misses(result)
        miss_i = int(np.argmax(misses)) if misses else -1
        missed = ""
        if misses and misses[miss_i] > 1e-3:
            missed = (f"target {miss_i + 1} at {_xyz(m.targets[miss_i].position)} m is missed "
                      f"by {misses[miss_i]:.3g} m (at t = {result.target_times[miss_i]:.3g} s)")
        if worst is None:
            return missed or "every limit holds on the last iterate"
        missed = f"; {missed}" if missed else ""
        bounds = {
            "alpha": (lim.alpha_min, lim.alpha_max, "deg"), "beta": (-lim.beta_max,
                                                                   lim.beta_max, "deg"),
            "thrust": (lim.thrust_min, lim.thrust_max, "N"),
            "bank": (-lim.bank_max, lim.bank_max, "deg"),
            "deflection": (-lim.deflection_max, lim.deflection_max, "deg"),
            "yaw_torque": (-lim.yaw_torque_max, lim.yaw_torque_max, "N m"),
            "altitude": (m.altitude_min, m.altitude_max, "m"),
        }
        lo, hi, unit = bounds[worst]
        amount = profiles[worst][at]
        if unit == "deg":
            lo, hi, amount = np.degrees(lo), np.degrees(hi), np.degrees(amount)
        what = ("altitude (floor incl. terrain and clearance, ceiling)" if worst == "altitude"
                else worst)
        # every other limit beyond the accepted tolerance: by how much, when, on which leg
        others = []
        for name, values in profiles.items():
            i = int(np.argmax(values))
            if name == worst or values[i] / spans[name] <= self.settings.limit_tolerance:
                continue
            size = np.degrees(values[i]) if bounds[name][2] == "deg" else values[i]
            others.append((values[i] / spans[name],
                           f"{name} by {size:.3g} {bounds[name][2]} at t = {t[i]:.3g} s "
                           f"{self._leg(result, t[i])}"))
        also = "; also " + ", ".join(text for _, text in sorted(others, reverse=True)) \
            if others else ""
        return (f"{what} exceeds its range [{lo:.4g}, {hi:.4g}] {unit} by {amount:.3g} {unit} "
                f"({value:.1%} of the range) at t = {t[at]:.3g} s, position {_xyz(pos[at])} m, "
                f"{self._leg(result, t[at])}{also}{missed}")

    def _leg(self, result, time):
        """Which leg of the mission a time lies on, in words."""
        times = np.asarray(result.target_times, dtype=float)
        n = len(times)
        leg = int(np.searchsorted(times, time))
        start = "the inlet" if leg == 0 else f"target {leg}"
        end = "the outlet" if leg == n else f"target {leg + 1}"
        return f"between {start} and {end}"

    def limit_spans(self):
        """Each path limit's range (the unit of relative violations and margins)."""
        lim = self.mission.limits
        return {
            "alpha": lim.alpha_max - lim.alpha_min, "beta": 2 * lim.beta_max,
            "thrust": lim.thrust_max - lim.thrust_min, "bank": 2 * lim.bank_max,
            "deflection": 2 * lim.deflection_max, "yaw_torque": 2 * lim.yaw_torque_max,
            "altitude": self.nlp.altitude_span,
        }

    def relative_violation(self, violations):
        """Largest limit violation (a :meth:`check` dict) as a fraction of its range."""
        return max(violations.get(name, 0.0) / span
                   for name, span in self.limit_spans().items())

    def violation_score(self, result):
        """How far a trajectory is from flyable: its violations summed, relative.

        Every limit's largest violation on the check grid as a fraction of its range
        (as the margin refinement measures it), plus the target misses over the
        altitude unit (:attr:`~.nlp.TrajectoryNLP.altitude_span`); 0 for a trajectory
        within its limits.
        """
        viol = result.check(self.settings.check_points)
        spans = self.limit_spans()
        return (sum(viol.get(name, 0.0) / span for name, span in spans.items())
                + viol["target_miss"] / self.nlp.altitude_span)

    def least_violating(self, first, other):
        """Of two failed results, the one closer to flyable (the first on a tie)."""
        def score(result):  # on the result's own basis (a grown one, maybe)
            owner = result.optimizer
            return (self if owner is None else owner.analysis).violation_score(result)

        try:
            better = score(other) < score(first)
        except (ValueError, FloatingPointError):
            return first
        return other if better else first

    def simulate(self, result, num_points=201, with_yaw_torque=True, coefficients=None):
        """Forward simulation of a result's inputs (see TrajectoryResult.simulate)."""
        Tf = result.flight_time

        def state(t):
            smp = result.sample(np.clip(np.atleast_1d(t), 0.0, Tf))
            return np.column_stack([smp["position"], smp["attitude"], smp["velocity"],
                                    smp["body_rates"]]).T

        last = [None, None]  # the integrator asks for u and r_z at the same t in turn

        def inputs(t):
            t = min(max(t, 0.0), Tf)
            if last[0] != t:
                # one time per call: the polynomial form is ~3x cheaper than de Boor's
                mats = self.basis.polynomial_matrices([t * self.basis.tau_end / Tf], 4)
                last[:] = t, self.nlp.evaluate_grid(result.coefficients, Tf,
                                                    result.design_coefficients, mats=mats)
            return last[1]

        def u_of_t(t):
            out = inputs(t)
            return np.array([out["omega"][0], out["delta1"][0], out["delta2"][0]])

        def rz_of_t(t):
            return inputs(t)["yaw_torque"][0]

        t_eval = np.linspace(0.0, Tf, num_points)
        reference = state(t_eval)
        flier = result.design_coefficients if coefficients is None else coefficients
        sol = simulate(reference[:, 0], u_of_t, (0.0, Tf), flier,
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


@dataclass(frozen=True)
class OptimumState:
    """A converged optimum as plain data: what a warm-up or a warm start needs of it.

    Built from a :class:`TrajectoryResult` or from its :meth:`~TrajectoryResult.state`
    dict (what ``TrajectoryComp``'s discrete output ``optimum`` carries, so that the
    efficiency component receives the effectiveness optimum by a connection).
    """

    num_basis: int
    num_points: int
    design_coefficients: np.ndarray
    coefficients: np.ndarray
    flight_time: float
    tau_targets: np.ndarray
    x: np.ndarray = None
    lam_x: np.ndarray = None
    lam_g: np.ndarray = None
    success: bool = True

    @classmethod
    def of(cls, optimum):
        """``optimum`` (a TrajectoryResult or its ``state()`` dict) as an OptimumState.

        Raises
        ------
        ValueError
            When a dict lacks a field (``num_points`` and ``design_coefficients``
            are required: without them the optimum cannot be matched to a problem).
        """
        if isinstance(optimum, cls):
            return optimum
        if isinstance(optimum, TrajectoryResult):
            state, success = optimum.state(), bool(optimum.success)
        elif isinstance(optimum, dict):
            state, success = optimum, True
        else:
            raise ValueError(f"an optimum must be a TrajectoryResult or its state() dict; "
                             f"got {type(optimum).__name__}")
        missing = [name for name in ("num_basis", "num_points", "design_coefficients",
                                     "coefficients", "flight_time", "tau_targets")
                   if state.get(name) is None]
        if missing:
            raise ValueError(f"the optimum's state lacks {', '.join(missing)} "
                             "(TrajectoryResult.state() gives every field)")
        return cls(int(state["num_basis"]), int(state["num_points"]),
                   np.asarray(state["design_coefficients"], float),
                   np.asarray(state["coefficients"], float), float(state["flight_time"]),
                   np.asarray(state["tau_targets"], float),
                   state.get("x"), state.get("lam_x"), state.get("lam_g"), success)

    def as_guess(self, source="warm", multipliers=True):
        """A warm start from this optimum (its primal point and, if asked, multipliers)."""
        return Guess(self.coefficients.copy(), self.flight_time, self.tau_targets.copy(),
                     source=source, x=self.x,
                     lam_x=self.lam_x if multipliers else None,
                     lam_g=self.lam_g if multipliers else None)
