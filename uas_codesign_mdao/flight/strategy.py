"""How one trajectory is solved: cold and warm starts, fallbacks, margin refinement.

:class:`SolvePolicy`, a collaborator of
:class:`~uas_codesign_mdao.flight.trajectory.TrajectoryOptimizer`: the policy around
IPOPT (the warm-up, the fallback starts, basis growth, finer grids, margin refinement,
one time budget per call) and the optimizer's last cold solve. The state of one call
(its coefficients, deadline and warm-up) travels as a :class:`SolveCall`, also into
the related problems (grown basis, finer grid) that a call continues on.
"""

import dataclasses
import time

import numpy as np

from .dynamics import coefficient_vector
from .guesses import BASIS_FIT_TOLERANCE, Guess
from .precheck import precheck, raise_if_infeasible
from .result import OptimumState, TrajectoryResult

__all__ = ["BASIS_FIT_TOLERANCE", "LIMIT_ROWS", "SolveCall", "SolvePolicy"]

#: the NLP's rows (names given in the NLP build) of each limit the check grid measures
LIMIT_ROWS = {"alpha": ["alpha"], "beta": ["beta"], "thrust": ["thrust"], "bank": ["bank"],
              "deflection": ["deflection"], "yaw_torque": ["yaw_torque"],
              "altitude": ["altitude", "terrain"]}


@dataclasses.dataclass(frozen=True)
class SolveCall:
    """One ``solve`` call: the coefficients, its deadline and the warm-up given.

    Attributes
    ----------
    coefficients : ndarray
        The design's flat-model coefficients (:func:`~.dynamics.coefficient_vector`).
    deadline : float
        ``time.perf_counter()`` value at which the call's time budget is used up.
    warmup : OptimumState or None
        The effectiveness optimum given to an efficiency solve.
    """

    coefficients: np.ndarray
    deadline: float
    warmup: OptimumState = None


class SolvePolicy:
    """The solve policy of one optimizer (:meth:`solve`), and its last cold solve.

    Parameters
    ----------
    optimizer : TrajectoryOptimizer
        Whose NLP, solvers, guesses and analysis it uses; related problems (the
        warm-up's effectiveness twin, grown bases, finer grids) come from its cache.
    """

    def __init__(self, optimizer):
        self.optimizer = optimizer
        self.settings = optimizer.settings
        self.nlp, self.solvers = optimizer.nlp, optimizer.solvers
        self.guesses, self.analysis = optimizer.guesses, optimizer.analysis
        self._cold = None  # (key, result) of the last cold solve

    def solve(self, coefficients, initial_guess=None, warmup=None, deadline=None):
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
        deadline : float, optional
            ``time.perf_counter()`` value by which the call ends (default: now plus
            ``time_budget``): a call continued on a related problem keeps its clock.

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
        opt = self.optimizer
        k = coefficient_vector(coefficients)
        given = self._given_warmup(warmup, k)
        # what cannot be flown for certain is refused before any solve (0.2 ms)
        raise_if_infeasible(opt.mission, k, **self.precheck_options())
        if isinstance(initial_guess, TrajectoryResult):
            owner = initial_guess.optimizer
            if (owner is not None and owner.basis.degree == opt.basis.degree
                    and (owner.basis.num_basis != opt.basis.num_basis
                         or owner.num_points != opt.num_points)):
                # a result on a grown basis or a finer grid: warm starts stay there
                return self.like(owner).solve(k, initial_guess, warmup=given,
                                              deadline=deadline)
            initial_guess = initial_guess.as_guess()
        if initial_guess is not None and initial_guess.coefficients.shape != (
                opt.basis.num_basis, 4):
            raise ValueError(f"initial_guess has {initial_guess.coefficients.shape[0]} basis "
                             f"functions; this optimizer's basis has {opt.basis.num_basis}")
        # one budget for the whole call: warm-up, fallbacks and refinements included
        call = SolveCall(k, deadline if deadline is not None
                         else time.perf_counter() + self.settings.time_budget, given)
        result = self._solve_budgeted(call, initial_guess)
        if not result.success and not result.diagnosis:
            result.diagnosis = result.diagnose()  # on its own basis (maybe a grown one)
            # what makes the mission hard for this aircraft, if anything (20 ms)
            hard = precheck(opt.mission, k, hard=True, **self.precheck_options())
            if hard:
                result.diagnosis += "; likely why: " + "; ".join(f.message for f in hard)
            result.message = f"{result.message}; {result.diagnosis}"
        return result

    def _given_warmup(self, warmup, k):
        """``warmup`` checked against this problem, as an OptimumState (or None)."""
        if warmup is None:
            return None
        opt = self.optimizer
        if opt.objective != "efficiency":
            raise ValueError("warmup (the effectiveness optimum) applies to "
                             "objective='efficiency' only")
        state = OptimumState.of(warmup)
        if not np.array_equal(state.design_coefficients, k):
            raise ValueError("warmup is the effectiveness optimum of other coefficients "
                             f"({state.design_coefficients.tolist()}, not {k.tolist()})")
        if state.coefficients.shape != (state.num_basis, 4) or (
                state.num_basis - opt.basis.degree + 1 < 2):
            raise ValueError(f"warmup has {state.coefficients.shape[0]} spline coefficients "
                             f"on a basis of {state.num_basis} functions of degree "
                             f"{opt.basis.degree}")
        if len(state.tau_targets) != len(opt.mission.targets):
            raise ValueError(f"warmup touches {len(state.tau_targets)} targets; this "
                             f"mission has {len(opt.mission.targets)}")
        return state

    def _effectiveness_optimum(self, call):
        """The effectiveness optimum given to this call, else the twin's last one.

        The twin's last cold solve of the call's coefficients in this process; None
        when neither.
        """
        if call.warmup is not None:
            return call.warmup
        first = self.twin().cached_cold_solve(call.coefficients)
        return None if first is None else OptimumState.of(first)

    @staticmethod
    def _cache_key(k, warmup):
        """The cold-solve cache's key: the coefficients and the warm-up given, if any."""
        key = coefficient_vector(k).tobytes()
        if warmup is not None:
            key += warmup.coefficients.tobytes() + np.float64(warmup.flight_time).tobytes()
        return key

    def precheck_options(self):
        """The pre-check's view of these settings (:func:`~.precheck.precheck`)."""
        st = self.settings
        return dict(num_points=st.num_points, margin=st.margin,
                    limit_tolerance=st.limit_tolerance, check_points=st.check_points,
                    max_flight_time=st.max_flight_time)

    def _solve_budgeted(self, call, initial_guess):
        opt, k = self.optimizer, call.coefficients
        if initial_guess is not None:
            return self.solve_from(call, initial_guess, 0.0, 0)
        cached = self.cached_cold_solve(k, call.warmup)
        if cached is not None:
            return cached
        if opt.basis_fallback and self.guesses.target_miss(k) > BASIS_FIT_TOLERANCE:
            # this basis cannot even represent a path through the targets: start on the
            # first larger one that can (or the largest)
            for num_breakpoints in opt.basis_fallback:
                grown = self.on_basis(num_breakpoints)
                if grown.guess_target_miss(k) <= BASIS_FIT_TOLERANCE:
                    break
            result = grown.solve(k, warmup=call.warmup, deadline=call.deadline)
            result.guess_source += (f", on {grown.basis.num_basis} basis functions (the "
                                    f"{opt.basis.num_basis}-function basis misses the "
                                    f"targets by {self.guesses.target_miss(k):.2g} m)")
            self._remember(call, result)
            return result
        st = self.settings
        if st.warmup:
            result = self.warm_up_solve(call, 0.0, 0, "effectiveness optimum")
        else:
            result = self.solve_from(call, self.guesses.initial_guess(k), 0.0, 0)
        if not result.success and st.fallback and not self.out_of_time(call, result):
            result = self._fall_back(call, result)
        if not result.success and st.fallback and not self.out_of_time(call, result):
            result = self._grow_basis(call, result)
        if result.success and st.warmup and st.fallback:
            result = self.no_worse_than_twin(call, result)
        self._remember(call, result)
        return result

    def _remember(self, call, result):
        """Cache a cold solve, unless the time budget cut it short.

        A later call, with a budget of its own, must solve again rather than return it.
        """
        if not result.budget_exhausted:
            self._cold = (self._cache_key(call.coefficients, call.warmup), result)

    def no_worse_than_twin(self, call, result):
        """The efficiency optimum, no worse on its own objective than the effectiveness one.

        Both optima satisfy the same constraints, so the effectiveness optimum is a
        feasible point of this problem: an efficiency "optimum" with a larger objective
        there is a poor local one (measured on a three-target ridge mission before this
        rule: 836 N s of energy against 346 N s at the effectiveness optimum). Then the
        solve is repeated from the effectiveness optimum with its multipliers, and the
        better of the two converged results returned.
        """
        k = call.coefficients
        first = self._effectiveness_optimum(call)
        owner = result.optimizer
        if (first is None or not first.success or owner is None
                or first.num_basis != owner.basis.num_basis or first.x is None):
            return result
        same_grid = first.num_points == owner.num_points
        # on another grid: the twin's trajectory, its jets on this grid, no multipliers
        start = first.as_guess() if same_grid else Guess(
            first.coefficients, first.flight_time, first.tau_targets)
        at_twin = float(owner.nlp.evaluate(first.x if same_grid else owner.nlp.primal(start),
                                           k)[0])
        if result.objective_value <= at_twin * (1 + 1e-6) or self.out_of_time(call):
            return result
        guess = dataclasses.replace(
            start, source=f"effectiveness optimum{' with its multipliers' if same_grid else ''}"
                          f" (the first optimum, {result.objective_value:.6g}, was worse on "
                          f"its own objective than that point, {at_twin:.6g})")
        retry = owner.policy.solve_from(call, guess, result.solve_time, result.iterations)
        if retry.success and retry.objective_value < result.objective_value:
            return retry
        result.solve_time, result.iterations = retry.solve_time, retry.iterations
        return result

    def twin(self):
        """The effectiveness problem with every other setting of this one (warm-up)."""
        opt = self.optimizer
        return opt.cache.get(opt.mission, "effectiveness", self.settings.replace(warmup=None))

    def on_basis(self, num_breakpoints):
        """The same problem on another number of breakpoints (cached optimizer)."""
        opt = self.optimizer
        if num_breakpoints == len(opt.basis.breakpoints):
            return opt
        return opt.cache.get(opt.mission, opt.objective, self.settings.replace(
            num_breakpoints=num_breakpoints, basis_fallback=()))

    def _grow_basis(self, call, failed):
        """Cold solves on the larger bases of ``basis_fallback``; the first success.

        When every basis fails: the least-violating failed iterate
        (:meth:`~.result.TrajectoryAnalysis.violation_score`).
        """
        opt = self.optimizer
        elapsed, iterations = failed.solve_time, failed.iterations
        for num_breakpoints in opt.basis_fallback:
            grown = self.on_basis(num_breakpoints)
            retry = grown.solve(call.coefficients, warmup=call.warmup, deadline=call.deadline)
            elapsed, iterations = elapsed + retry.solve_time, iterations + retry.iterations
            retry.guess_source = (f"{retry.guess_source}, on {grown.basis.num_basis} basis "
                                  f"functions after {opt.basis.num_basis} failed")
            if retry.success or self.out_of_time(call, retry):
                retry.solve_time, retry.iterations = elapsed, iterations
                return retry
            failed = self.analysis.least_violating(failed, retry)
        failed.solve_time, failed.iterations = elapsed, iterations
        if opt.basis_fallback:
            failed.message += " (and on every larger basis)"
        return failed

    def out_of_time(self, call, result=None):
        """True once the call's time budget is used up (and says so on ``result``)."""
        if time.perf_counter() < call.deadline:
            return False
        if result is not None and not result.budget_exhausted:
            result.success = False
            result.budget_exhausted = True
            result.message = (f"time budget of {self.settings.time_budget:g} s used up "
                              f"(time_budget; last status: {result.message})")
        return True

    def _fall_back(self, call, failed):
        """Second chances after a failed cold start; the first success, else the closest.

        When every start fails, the failed iterate closest to flyable is returned
        (:meth:`~.result.TrajectoryAnalysis.violation_score`; its ``guess_source`` names
        its start).

        Measured on designs of the co-design's DoE and infill: an effectiveness solve
        that wandered for 435 iterations from the Fourier guess converged in 30 from
        the same guess flown 25 % slower; an efficiency solve that failed in 500
        converged in 83 from the effectiveness optimum. On the mission suite, efficiency
        solves that failed from the effectiveness optimum's primal point converged in
        32-34 iterations from it with its multipliers (IPOPT's warm start: a feasible
        point kept near its active constraints), tried first.
        """
        opt, k, least = self.optimizer, call.coefficients, self.analysis.least_violating
        elapsed, iterations = failed.solve_time, failed.iterations
        best = failed  # when every start fails: the least-violating iterate
        if opt.objective == "efficiency" and self.settings.warmup:
            first = self._effectiveness_optimum(call)
            if first is not None and first.success and first.num_basis == \
                    opt.basis.num_basis and first.num_points == opt.num_points:
                guess = first.as_guess("effectiveness optimum with its multipliers, after a "
                                       "failed cold start")
                retry = self.solve_from(call, guess, elapsed, iterations)
                if retry.success or self.out_of_time(call, retry):
                    return retry
                elapsed, iterations = retry.solve_time, retry.iterations
                best = least(best, retry)
        base = self.guesses.initial_guess(k)
        slower = dataclasses.replace(base, flight_time=1.25 * base.flight_time,
                                     source=f"{base.source}, 1.25 x flight time, after a "
                                            "failed cold start")
        retry = self.solve_from(call, slower, elapsed, iterations)
        if retry.success or self.out_of_time(call, retry):
            return retry
        elapsed, iterations = retry.solve_time, retry.iterations
        best = least(best, retry)
        if opt.objective == "efficiency" and not self.settings.warmup:
            retry = self.warm_up_solve(call, elapsed, iterations,
                                       "effectiveness optimum, after a failed cold start")
            if retry.success or self.out_of_time(call, retry):
                return retry
            elapsed, iterations = retry.solve_time, retry.iterations
            best = least(best, retry)
        best.solve_time, best.iterations = elapsed, iterations
        best.message = f"{best.message} (and from every fallback start)"
        return best

    def forget_solve(self):
        """Forget the last cold solve: the next cold solve is a real one (benchmarks)."""
        self._cold = None

    def cached_cold_solve(self, coefficients, warmup=None):
        """The last cold solve's result if it was for exactly these coefficients.

        A cold solve is deterministic, so asking again (the efficiency warm-up after
        the effectiveness component of the same design) costs nothing. ``warmup`` (an
        :class:`~.result.OptimumState`): the effectiveness optimum the solve was given.
        """
        cold = self._cold
        key = self._cache_key(coefficients, warmup)
        return cold[1] if cold is not None and cold[0] == key else None

    def warm_up_solve(self, call, elapsed, iterations, source):
        """The efficiency solve from the effectiveness optimum's trajectory (the warm-up).

        The optimum given to the call, else the twin's cached one, else the twin solved
        here (its cost counted in ``elapsed`` and ``iterations``); from the Fourier
        guess when the effectiveness solve failed.
        """
        opt, k = self.optimizer, call.coefficients
        first = self._effectiveness_optimum(call)
        if first is None:
            solved = self.twin().solve(k, deadline=call.deadline)
            # the warm-up is part of this solve's cost
            elapsed, iterations = elapsed + solved.solve_time, iterations + solved.iterations
            first = OptimumState.of(solved)
        if not first.success:
            return self.solve_from(call, self.guesses.initial_guess(k), elapsed, iterations)
        # the trajectory only: the primal point follows from it on this problem's grid
        guess = Guess(first.coefficients, first.flight_time, first.tau_targets, source=source)
        target = self.like_sizes(first.num_basis, first.num_points)
        if target is opt:
            return self.solve_from(call, guess, elapsed, iterations)
        # the warm-up converged only on a grown basis or finer grid: so does this solve
        result = target.policy.solve_from(call, guess, elapsed, iterations)
        result.guess_source += f", on {target.basis.num_basis} basis functions"
        if target.num_points != opt.num_points:
            result.guess_source += f" and {target.num_points} grid points"
        return result

    def like(self, owner):
        """The same problem on ``owner``'s basis and grid (cached optimizers)."""
        return self.like_sizes(owner.basis.num_basis, owner.num_points)

    def like_sizes(self, num_basis, num_points):
        """The same problem on a basis of ``num_basis`` functions and ``num_points``."""
        target = self.on_basis(num_basis - self.optimizer.basis.degree + 1)
        return target.policy.on_grid(num_points)

    def solve_from(self, call, guess, elapsed, iterations):
        """Solve from ``guess``, refining the margin where limits overshoot between points.

        ``elapsed`` and ``iterations`` are what the call spent before (added to the
        result's); after ``max_refinements`` the finer grids of ``grid_fallback`` (with
        ``fallback``) take over.
        """
        st = self.settings
        source = guess.source
        margin = st.margin
        # Limits are imposed on the grid; where the optimum overshoots between grid
        # points (checked on an independent fine grid), tighten the margin and
        # re-solve from the solution (a few warm iterations).
        for attempt in range(st.max_refinements + 1):
            result = self.solve_once(call.coefficients, guess, margin, call.deadline)
            elapsed += result.solve_time
            iterations += result.iterations
            if not result.success:
                self.out_of_time(call, result)  # says so when the budget stopped IPOPT
                break
            overshoot = self.analysis.relative_violation(result.check(st.check_points))
            result.limit_overshoot = overshoot
            if overshoot <= st.limit_tolerance:
                break
            if attempt == st.max_refinements or self.out_of_time(call, result):
                result.success = False
                result.message = (f"limits exceeded between grid points by {overshoot:.2%} of "
                                  f"their range after {attempt} margin refinements")
                if result.budget_exhausted:
                    result.message += (f" (time budget of {st.time_budget:g} s used up: "
                                       "time_budget)")
                elif st.fallback and self.optimizer.grid_fallback:
                    result.solve_time, result.iterations = elapsed, iterations
                    return self._on_finer_grid(call, result, source)
                break
            margin = self.refined_margin(margin, result)
            guess = result.as_guess()
        result.solve_time = elapsed
        result.iterations = iterations
        result.margin = float(np.max(margin))
        result.guess_source = source
        return result

    def _on_finer_grid(self, call, coarse, source):
        """Solve again on the finer grids of ``grid_fallback``, from ``coarse``'s trajectory.

        The first that converges and passes the check; else the least violating of
        the failures (said so in its message).
        """
        opt = self.optimizer
        elapsed, iterations = coarse.solve_time, coarse.iterations
        best = coarse
        best.guess_source = source
        for num_points in opt.grid_fallback:
            finer = self.on_grid(num_points)
            guess = Guess(coarse.coefficients.copy(), coarse.flight_time,
                          coarse.tau_targets.copy(),
                          source=f"{source}, on {num_points} grid points after "
                                 f"{opt.num_points} overshot between them")
            retry = finer.policy.solve_from(call, guess, elapsed, iterations)
            elapsed, iterations = retry.solve_time, retry.iterations
            if retry.success or self.out_of_time(call, retry):
                return retry
            best = self.analysis.least_violating(best, retry)
        best.solve_time, best.iterations = elapsed, iterations
        best.message += " (and on every finer grid)"
        return best

    def on_grid(self, num_points):
        """The same problem on another grid size (cached optimizer, no further fallback)."""
        opt = self.optimizer
        if num_points == opt.num_points:
            return opt
        return opt.cache.get(opt.mission, opt.objective, self.settings.replace(
            num_breakpoints=len(opt.basis.breakpoints), basis_fallback=(),
            num_points=num_points, grid_fallback=()))

    def refined_margin(self, margin, result):
        """Margins per constraint row, raised where ``result`` overshoots a limit.

        Only the rows of an overshooting limit at grid points within 1.5 grid
        intervals of where it overshoots (on the check grid) are raised, by 1.5 times
        the overshoot there (a fraction of the limit's range), up to 0.2. Measured on
        the mission suite: raising every row of every limit by the largest overshoot
        (the earlier rule) turned a 19 % yaw-torque overshoot in one place of a
        six-target flight into a 20 % tighter envelope everywhere, which the
        efficiency solve then found infeasible.
        """
        nlp = self.nlp
        t, _, profiles = self.analysis.limit_profiles(result, self.settings.check_points)
        spans = self.analysis.limit_spans()
        rows = np.array(np.broadcast_to(np.asarray(margin, dtype=float), nlp.names.shape))
        tau = nlp.tau
        tau_check = t / result.flight_time * nlp.basis.tau_end
        near = np.abs(tau[:, None] - tau_check[None, :]) <= 1.5 * np.max(np.diff(tau))
        for name, values in profiles.items():
            relative = values / spans[name]
            over = relative > self.settings.limit_tolerance
            if not over.any():
                continue
            # per grid point: 1.5 x the worst overshoot nearby
            step = 1.5 * np.max(np.where(near[:, over], relative[over], 0.0), axis=1)
            idx = np.nonzero(np.isin(nlp.names, LIMIT_ROWS[name])
                             & (nlp.row_point >= 0))[0]
            raised = np.minimum(rows[idx] + step[nlp.row_point[idx]], 0.2)
            rows[idx] = np.maximum(rows[idx], raised)
        return rows

    def solve_once(self, k, guess, margin, deadline):
        """One IPOPT solve from ``guess`` at ``margin`` (scalar or per row), by ``deadline``.

        A guess with multipliers starts IPOPT's warm-start solver with them (kept
        unscaled, mapped into this solve's scaling).
        """
        data = self.nlp.problem_data(k, guess, margin)
        D, J0, gscale = data.pop("D"), data.pop("J0"), data.pop("gscale")
        args = data
        warm = guess.lam_g is not None and guess.lam_x is not None
        if warm:
            args.update(lam_x0=guess.lam_x * D / J0, lam_g0=guess.lam_g * gscale / J0)
        sol, stats, elapsed = self.solvers.solve(args, warm, deadline)
        z = np.array(sol["x"]).ravel() * D
        return self.analysis.result(self.optimizer, z, k, stats, elapsed, guess.source, J0,
                                    np.array(sol["lam_x"]).ravel() * J0 / D,
                                    np.array(sol["lam_g"]).ravel() * J0 / gscale,
                                    np.array(sol["lam_p"]).ravel())
