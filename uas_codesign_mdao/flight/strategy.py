"""How one trajectory is solved: cold and warm starts, fallbacks, margin refinement.

Part of :class:`~uas_codesign_mdao.flight.trajectory.TrajectoryOptimizer`.
"""

import dataclasses
import time

import numpy as np

from .dynamics import coefficient_vector
from .guesses import Guess
from .nlp import _ipopt
from .precheck import precheck, raise_if_infeasible
from .result import OptimumState, TrajectoryResult

#: largest miss [m] of the targets by the guess fitted onto the basis before a larger
#: basis of ``basis_fallback`` is used from the start (see guess_target_miss)
BASIS_FIT_TOLERANCE = 0.5

#: the NLP's rows (names given in the NLP build) of each limit the check grid measures
_LIMIT_ROWS = {"alpha": ["alpha"], "beta": ["beta"], "thrust": ["thrust"], "bank": ["bank"],
               "deflection": ["deflection"], "yaw_torque": ["yaw_torque"],
               "altitude": ["altitude", "terrain"]}


class _SolveStrategy:
    """Mixin of TrajectoryOptimizer: the solve strategy around IPOPT."""

    def solve(self, coefficients, initial_guess=None, *, warmup=None, _deadline=None):
        """Optimize the trajectory for one set of design coefficients.

        Parameters
        ----------
        coefficients : mapping or sequence
            kL, kD [kg/m]; k_l, k_m, k_n [kg]; alpha_0 [rad], kDi [m/kg], suction [-]
            (optional: 0, the paper's eq. 6a).
        initial_guess : Guess or TrajectoryResult, optional
            Warm start (default: the checked Fourier guess).
        warmup : TrajectoryResult or dict, optional
            Efficiency only: the effectiveness optimum of these coefficients (a result
            or its :meth:`~.result.TrajectoryResult.state`), from which the warm-up
            (``warmup='effectiveness'``) and the efficiency fallbacks start. Without it
            they solve the effectiveness problem here (with every other setting of
            this one) or reuse this process's last cold solve of it.

        Returns
        -------
        TrajectoryResult
            ``success`` is False when IPOPT did not converge or the call's
            ``time_budget`` was used up; then ``message`` ends with a one-line
            :meth:`diagnose` of the last iterate and of what the pre-check finds hard
            (:func:`~.precheck.precheck` with ``hard=True``).

        Raises
        ------
        InfeasibleMissionError
            When the pre-check finds the mission impossible for these coefficients
            (a :class:`~.mission.MissionError`, one line per finding, with numbers).
        ValueError
            When ``warmup`` is given to an effectiveness problem, or is the optimum of
            other coefficients or another mission's problem size.
        """
        k = coefficient_vector(coefficients)
        given = self._given_warmup(warmup, k)
        # what cannot be flown for certain is refused before any solve (0.2 ms)
        raise_if_infeasible(self.mission, k, **self._precheck_options())
        if isinstance(initial_guess, TrajectoryResult):
            owner = initial_guess._optimizer
            if (owner is not None and owner.basis.degree == self.basis.degree
                    and (owner.basis.num_basis != self.basis.num_basis
                         or owner.num_points != self.num_points)):
                # a result on a grown basis or a finer grid: warm starts stay there
                return self._like(owner).solve(k, initial_guess, warmup=given,
                                               _deadline=_deadline)
            initial_guess = initial_guess.as_guess()
        if initial_guess is not None and initial_guess.coefficients.shape != (
                self.basis.num_basis, 4):
            raise ValueError(f"initial_guess has {initial_guess.coefficients.shape[0]} basis "
                             f"functions; this optimizer's basis has {self.basis.num_basis}")
        outer, outer_given = self._deadline, self._warmup_optimum
        # one budget for the whole call: warm-up, fallbacks and refinements included
        self._deadline = (_deadline if _deadline is not None
                          else time.perf_counter() + self.time_budget)
        self._warmup_optimum = given
        try:
            result = self._solve_budgeted(k, initial_guess)
        finally:
            self._deadline, self._warmup_optimum = outer, outer_given
        if not result.success and not result.diagnosis:
            result.diagnosis = result.diagnose()  # on its own basis (maybe a grown one)
            # what makes the mission hard for this aircraft, if anything (20 ms)
            hard = precheck(self.mission, k, hard=True, **self._precheck_options())
            if hard:
                result.diagnosis += "; likely why: " + "; ".join(f.message for f in hard)
            result.message = f"{result.message}; {result.diagnosis}"
        return result

    def _given_warmup(self, warmup, k):
        """``warmup`` checked against this problem, as an OptimumState (or None)."""
        if warmup is None:
            return None
        if self.objective != "efficiency":
            raise ValueError("warmup (the effectiveness optimum) applies to "
                             "objective='efficiency' only")
        state = OptimumState.of(warmup)
        if not np.array_equal(state.design_coefficients, k):
            raise ValueError("warmup is the effectiveness optimum of other coefficients "
                             f"({state.design_coefficients.tolist()}, not {k.tolist()})")
        if state.coefficients.shape != (state.num_basis, 4) or (
                state.num_basis - self.basis.degree + 1 < 2):
            raise ValueError(f"warmup has {state.coefficients.shape[0]} spline coefficients "
                             f"on a basis of {state.num_basis} functions of degree "
                             f"{self.basis.degree}")
        if len(state.tau_targets) != len(self.mission.targets):
            raise ValueError(f"warmup touches {len(state.tau_targets)} targets; this "
                             f"mission has {len(self.mission.targets)}")
        return state

    def _effectiveness_optimum(self, k):
        """The effectiveness optimum of ``k`` given to this call, else the twin's last one.

        The twin's last cold solve of ``k`` in this process; None when neither.
        """
        if self._warmup_optimum is not None:
            return self._warmup_optimum
        first = self._twin().cached_cold_solve(k)
        return None if first is None else OptimumState.of(first)

    def _cache_key(self, k):
        """The cold-solve cache's key: the coefficients and the warm-up given, if any."""
        key = coefficient_vector(k).tobytes()
        given = self._warmup_optimum
        if given is not None:
            key += given.coefficients.tobytes() + np.float64(given.flight_time).tobytes()
        return key

    def _precheck_options(self):
        return dict(num_points=self.num_points, margin=self.margin,
                    limit_tolerance=self.limit_tolerance, check_points=self.check_points,
                    max_flight_time=self.max_flight_time)

    def _solve_budgeted(self, k, initial_guess):
        if initial_guess is not None:
            return self._solve_from(k, initial_guess, 0.0, 0)
        cached = self.cached_cold_solve(k)
        if cached is not None:
            return cached
        if self.basis_fallback and self.guess_target_miss(k) > BASIS_FIT_TOLERANCE:
            # this basis cannot even represent a path through the targets: start on the
            # first larger one that can (or the largest)
            for num_breakpoints in self.basis_fallback:
                grown = self._on_basis(num_breakpoints)
                if grown.guess_target_miss(k) <= BASIS_FIT_TOLERANCE:
                    break
            result = grown.solve(k, warmup=self._warmup_optimum, _deadline=self._deadline)
            result.guess_source += (f", on {grown.basis.num_basis} basis functions (the "
                                    f"{self.basis.num_basis}-function basis misses the "
                                    f"targets by {self.guess_target_miss(k):.2g} m)")
            self._remember(k, result)
            return result
        if self.warmup:
            result = self._warmed_up(k, 0.0, 0, "effectiveness optimum")
        else:
            result = self._solve_from(k, self.initial_guess(k), 0.0, 0)
        if not result.success and self.fallback and not self._out_of_time(result):
            result = self._fall_back(k, result)
        if not result.success and self.fallback and not self._out_of_time(result):
            result = self._grow_basis(k, result)
        if result.success and self.warmup and self.fallback:
            result = self._no_worse_than_twin(k, result)
        self._remember(k, result)
        return result

    def _remember(self, k, result):
        """Cache a cold solve, unless the time budget cut it short.

        A later call, with a budget of its own, must solve again rather than return it.
        """
        if not result.budget_exhausted:
            self._cold_cache = (self._cache_key(k), result)

    def _no_worse_than_twin(self, k, result):
        """The efficiency optimum, no worse on its own objective than the effectiveness one.

        Both optima satisfy the same constraints, so the effectiveness optimum is a
        feasible point of this problem: an efficiency "optimum" with a larger objective
        there is a poor local one (measured on a three-target ridge mission before this
        rule: 836 N s of energy against 346 N s at the effectiveness optimum). Then the
        solve is repeated from the effectiveness optimum with its multipliers, and the
        better of the two converged results returned.
        """
        first = self._effectiveness_optimum(k)
        owner = result._optimizer
        if (first is None or not first.success or owner is None
                or first.num_basis != owner.basis.num_basis or first.x is None):
            return result
        same_grid = first.num_points == owner.num_points
        # on another grid: the twin's trajectory, its jets on this grid, no multipliers
        start = first.as_guess() if same_grid else Guess(
            first.coefficients, first.flight_time, first.tau_targets)
        at_twin = float(owner._eval(first.x if same_grid else owner._primal(start), k)[0])
        if result.objective_value <= at_twin * (1 + 1e-6) or self._out_of_time():
            return result
        guess = dataclasses.replace(
            start, source=f"effectiveness optimum{' with its multipliers' if same_grid else ''}"
                          f" (the first optimum, {result.objective_value:.6g}, was worse on "
                          f"its own objective than that point, {at_twin:.6g})")
        outer, owner._deadline = owner._deadline, self._deadline
        try:
            retry = owner._solve_from(k, guess, result.solve_time, result.iterations)
        finally:
            owner._deadline = outer
        if retry.success and retry.objective_value < result.objective_value:
            return retry
        result.solve_time, result.iterations = retry.solve_time, retry.iterations
        return result

    def guess_target_miss(self, coefficients):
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

    def _twin(self):
        """The effectiveness problem with every other setting of this one (warm-up)."""
        return self.cache.get(self.mission, "effectiveness", self.settings.replace(warmup=None))

    def _on_basis(self, num_breakpoints):
        """The same problem on another number of breakpoints (cached optimizer)."""
        if num_breakpoints == len(self.basis.breakpoints):
            return self
        return self.cache.get(self.mission, self.objective, self.settings.replace(
            num_breakpoints=num_breakpoints, basis_fallback=()))

    def _grow_basis(self, k, failed):
        """Cold solves on the larger bases of ``basis_fallback``; the first success.

        When every basis fails: the least-violating failed iterate (:meth:`violation_score`).
        """
        elapsed, iterations = failed.solve_time, failed.iterations
        for num_breakpoints in self.basis_fallback:
            grown = self._on_basis(num_breakpoints)
            retry = grown.solve(k, warmup=self._warmup_optimum, _deadline=self._deadline)
            elapsed, iterations = elapsed + retry.solve_time, iterations + retry.iterations
            retry.guess_source = (f"{retry.guess_source}, on {grown.basis.num_basis} basis "
                                  f"functions after {self.basis.num_basis} failed")
            if retry.success or self._out_of_time(retry):
                retry.solve_time, retry.iterations = elapsed, iterations
                return retry
            failed = self._least_violating(failed, retry)
        failed.solve_time, failed.iterations = elapsed, iterations
        if self.basis_fallback:
            failed.message += " (and on every larger basis)"
        return failed

    def violation_score(self, result):
        """How far a trajectory is from flyable: its violations summed, relative.

        Every limit's largest violation on the check grid as a fraction of its range
        (as the margin refinement measures it), plus the target misses over the
        altitude unit (:attr:`altitude_span`); 0 for a trajectory within its limits.
        """
        viol = result.check(self.check_points)
        spans = self._limit_spans()
        return (sum(viol.get(name, 0.0) / span for name, span in spans.items())
                + viol["target_miss"] / self.altitude_span)

    def _least_violating(self, first, other):
        """Of two failed results, the one closer to flyable (the first on a tie)."""
        def score(result):  # on the result's own basis (a grown one, maybe)
            return (result._optimizer or self).violation_score(result)

        try:
            better = score(other) < score(first)
        except (ValueError, FloatingPointError):
            return first
        return other if better else first

    def _out_of_time(self, result=None):
        """True once this call's time budget is used up (and says so on ``result``)."""
        if time.perf_counter() < self._deadline:
            return False
        if result is not None and not result.budget_exhausted:
            result.success = False
            result.budget_exhausted = True
            result.message = (f"time budget of {self.time_budget:g} s used up "
                              f"(time_budget; last status: {result.message})")
        return True

    def _fall_back(self, k, failed):
        """Second chances after a failed cold start; the first success, else the closest.

        When every start fails, the failed iterate closest to flyable is returned
        (:meth:`violation_score`; its ``guess_source`` names its start).

        Measured on designs of the co-design's DoE and infill: an effectiveness solve
        that wandered for 435 iterations from the Fourier guess converged in 30 from
        the same guess flown 25 % slower; an efficiency solve that failed in 500
        converged in 83 from the effectiveness optimum. On the mission suite, efficiency
        solves that failed from the effectiveness optimum's primal point converged in
        32-34 iterations from it with its multipliers (IPOPT's warm start: a feasible
        point kept near its active constraints), tried first.
        """
        elapsed, iterations = failed.solve_time, failed.iterations
        best = failed  # when every start fails: the least-violating iterate
        if self.objective == "efficiency" and self.warmup:
            first = self._effectiveness_optimum(k)
            if first is not None and first.success and first.num_basis == \
                    self.basis.num_basis and first.num_points == self.num_points:
                guess = first.as_guess("effectiveness optimum with its multipliers, after a "
                                       "failed cold start")
                retry = self._solve_from(k, guess, elapsed, iterations)
                if retry.success or self._out_of_time(retry):
                    return retry
                elapsed, iterations = retry.solve_time, retry.iterations
                best = self._least_violating(best, retry)
        base = self.initial_guess(k)
        slower = dataclasses.replace(base, flight_time=1.25 * base.flight_time,
                                     source=f"{base.source}, 1.25 x flight time, after a "
                                            "failed cold start")
        retry = self._solve_from(k, slower, elapsed, iterations)
        if retry.success or self._out_of_time(retry):
            return retry
        elapsed, iterations = retry.solve_time, retry.iterations
        best = self._least_violating(best, retry)
        if self.objective == "efficiency" and not self.warmup:
            retry = self._warmed_up(k, elapsed, iterations,
                                    "effectiveness optimum, after a failed cold start")
            if retry.success or self._out_of_time(retry):
                return retry
            elapsed, iterations = retry.solve_time, retry.iterations
            best = self._least_violating(best, retry)
        best.solve_time, best.iterations = elapsed, iterations
        best.message = f"{best.message} (and from every fallback start)"
        return best

    def forget_solve(self):
        """Forget the last cold solve: the next cold solve is a real one (benchmarks)."""
        self._cold_cache = None

    def cached_cold_solve(self, k):
        """The last cold solve's result if it was for exactly these coefficients.

        A cold solve is deterministic, so asking again (the efficiency warm-up after
        the effectiveness component of the same design) costs nothing.
        """
        cache = getattr(self, "_cold_cache", None)
        return cache[1] if cache is not None and cache[0] == self._cache_key(k) else None

    def _warmed_up(self, k, elapsed, iterations, source):
        first = self._effectiveness_optimum(k)
        if first is None:
            solved = self._twin().solve(k, _deadline=self._deadline)
            # the warm-up is part of this solve's cost
            elapsed, iterations = elapsed + solved.solve_time, iterations + solved.iterations
            first = OptimumState.of(solved)
        if not first.success:
            return self._solve_from(k, self.initial_guess(k), elapsed, iterations)
        # the trajectory only: the primal point follows from it on this problem's grid
        guess = Guess(first.coefficients, first.flight_time, first.tau_targets, source=source)
        target = self._like_sizes(first.num_basis, first.num_points)
        if target is self:
            return self._solve_from(k, guess, elapsed, iterations)
        # the warm-up converged only on a grown basis or finer grid: so does this solve
        outer, target._deadline = target._deadline, self._deadline
        try:
            result = target._solve_from(k, guess, elapsed, iterations)
        finally:
            target._deadline = outer
        result.guess_source += f", on {target.basis.num_basis} basis functions"
        if target.num_points != self.num_points:
            result.guess_source += f" and {target.num_points} grid points"
        return result

    def _like(self, owner):
        """The same problem on ``owner``'s basis and grid (cached optimizers)."""
        return self._like_sizes(owner.basis.num_basis, owner.num_points)

    def _like_sizes(self, num_basis, num_points):
        """The same problem on a basis of ``num_basis`` functions and ``num_points``."""
        target = self._on_basis(num_basis - self.basis.degree + 1)
        return target._on_grid(num_points)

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
                self._out_of_time(result)  # says so when the budget stopped IPOPT
                break
            overshoot = self.relative_violation(result.check(self.check_points))
            result.limit_overshoot = overshoot
            if overshoot <= self.limit_tolerance:
                break
            if attempt == self.max_refinements or self._out_of_time(result):
                result.success = False
                result.message = (f"limits exceeded between grid points by {overshoot:.2%} of "
                                  f"their range after {attempt} margin refinements")
                if result.budget_exhausted:
                    result.message += (f" (time budget of {self.time_budget:g} s used up: "
                                       "time_budget)")
                elif self.fallback and self.grid_fallback:
                    result.solve_time, result.iterations = elapsed, iterations
                    return self._on_finer_grid(k, result, source)
                break
            margin = self._refined_margin(margin, result)
            guess = result.as_guess()
        result.solve_time = elapsed
        result.iterations = iterations
        result.margin = float(np.max(margin))
        result.guess_source = source
        return result

    def _on_finer_grid(self, k, coarse, source):
        """Solve again on the finer grids of ``grid_fallback``, from ``coarse``'s trajectory.

        The first that converges and passes the check; else the least violating of
        the failures (said so in its message).
        """
        elapsed, iterations = coarse.solve_time, coarse.iterations
        best = coarse
        best.guess_source = source
        for num_points in self.grid_fallback:
            finer = self._on_grid(num_points)
            guess = Guess(coarse.coefficients.copy(), coarse.flight_time,
                          coarse.tau_targets.copy(),
                          source=f"{source}, on {num_points} grid points after "
                                 f"{self.num_points} overshot between them")
            outer, finer._deadline = finer._deadline, self._deadline
            try:
                retry = finer._solve_from(k, guess, elapsed, iterations)
            finally:
                finer._deadline = outer
            elapsed, iterations = retry.solve_time, retry.iterations
            if retry.success or self._out_of_time(retry):
                return retry
            best = self._least_violating(best, retry)
        best.solve_time, best.iterations = elapsed, iterations
        best.message += " (and on every finer grid)"
        return best

    def _on_grid(self, num_points):
        """The same problem on another grid size (cached optimizer, no further fallback)."""
        if num_points == self.num_points:
            return self
        return self.cache.get(self.mission, self.objective, self.settings.replace(
            num_breakpoints=len(self.basis.breakpoints), basis_fallback=(),
            num_points=num_points, grid_fallback=()))

    def _refined_margin(self, margin, result):
        """Margins per constraint row, raised where ``result`` overshoots a limit.

        Only the rows of an overshooting limit at grid points within 1.5 grid
        intervals of where it overshoots (on the check grid) are raised, by 1.5 times
        the overshoot there (a fraction of the limit's range), up to 0.2. Measured on
        the mission suite: raising every row of every limit by the largest overshoot
        (the earlier rule) turned a 19 % yaw-torque overshoot in one place of a
        six-target flight into a 20 % tighter envelope everywhere, which the
        efficiency solve then found infeasible.
        """
        t, _, profiles = self.limit_profiles(result, self.check_points)
        spans = self._limit_spans()
        rows = np.array(np.broadcast_to(np.asarray(margin, dtype=float), self._names.shape))
        tau = self._tau_grid
        tau_check = t / result.flight_time * self.basis.tau_end
        near = np.abs(tau[:, None] - tau_check[None, :]) <= 1.5 * np.max(np.diff(tau))
        for name, values in profiles.items():
            relative = values / spans[name]
            over = relative > self.limit_tolerance
            if not over.any():
                continue
            # per grid point: 1.5 x the worst overshoot nearby
            step = 1.5 * np.max(np.where(near[:, over], relative[over], 0.0), axis=1)
            idx = np.nonzero(np.isin(self._names, _LIMIT_ROWS[name])
                             & (self._row_point >= 0))[0]
            raised = np.minimum(rows[idx] + step[self._row_point[idx]], 0.2)
            rows[idx] = np.maximum(rows[idx], raised)
        return rows

    def relative_violation(self, violations):
        """Largest limit violation as a fraction of its limit's range."""
        return max(violations.get(name, 0.0) / span
                   for name, span in self._limit_spans().items())

    def least_violation_start(self, coefficients):
        """Of the Fourier start and the envelope starts, the one violating the limits least.

        Summed over the limits, each limit's largest violation as a fraction of its
        range (:meth:`guess_violation`); a start missing the targets by more than
        BASIS_FIT_TOLERANCE is taken only when every start does.
        """
        from .guesses import ENVELOPE_TURNS

        k = coefficient_vector(coefficients)
        starts = [self.fourier_guess(k)] + [
            g for g in (self.envelope_guess(k, b, a) for b, a in ENVELOPE_TURNS) if g]

        def score(guess):
            v = self.guess_violation(guess, k)
            miss = v.pop("target_miss")
            return (miss > BASIS_FIT_TOLERANCE, sum(v.values()))

        return min(starts, key=score)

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
        self._stopper.deadline = self._deadline
        t0 = time.perf_counter()
        sol = solver(**args)
        elapsed = time.perf_counter() - t0
        stats = solver.stats()
        z = np.array(sol["x"]).ravel() * D
        return self._result(z, k, stats, elapsed, guess.source, J0,
                            np.array(sol["lam_x"]).ravel() * J0 / D,
                            np.array(sol["lam_g"]).ravel() * J0 / gscale,
                            np.array(sol["lam_p"]).ravel())
