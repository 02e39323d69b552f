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
  radius); ``|v(0)| = |v(T_f)|``; by default (a departure from the paper, see
  ``level_ends``) wings level and not rotating at the inlet and outlet;
* trapezoidal objective with the paper's weights w = (1e-4, 1e-2, 1e-3, 1e-1),
  scaled by its value at the initial guess;
* IPOPT with exact derivatives, Hessian included: CasADi AD of one grid point's
  block, compiled to C and mapped over the grid (``derivatives='structured'``); the barrier
  strategy is 'monotone' for effectiveness and 'adaptive' for efficiency (measured);
  warm starts reuse the multipliers through a second solver with IPOPT's warm-start
  options.

The optimizer is composed of one collaborator per job, each in its own module and
each an attribute: ``nlp`` (:class:`~.nlp.TrajectoryNLP`: the NLP build and its
numeric evaluation, with the structured Jacobian and Hessian of :mod:`.derivatives`),
``solvers`` (:class:`~.nlp.IpoptSolvers`: IPOPT, cold and warm, and the deadline),
``guesses`` (:class:`~.guesses.InitialGuesses`), ``analysis``
(:class:`~.result.TrajectoryAnalysis`: results, their sampling, limit check, diagnosis
and forward simulation) and ``policy`` (:class:`~.strategy.SolvePolicy`: cold and warm
starts, fallbacks, margin refinement, the time budget, the last cold solve). The
optimizer's own methods are the public face of these.
"""

from .bspline import BSplineBasis
from .guesses import Guess, InitialGuesses
from .mission import load_mission
from .nlp import IpoptSolvers, TrajectoryNLP
from .result import TrajectoryAnalysis, TrajectoryError, TrajectoryResult
from .settings import DERIVATIVES, OBJECTIVES, PAPER_WEIGHTS, TrajectorySettings
from .strategy import SolvePolicy

__all__ = ["DERIVATIVES", "OBJECTIVES", "PAPER_WEIGHTS", "Guess", "TrajectoryError",
           "TrajectoryOptimizer", "TrajectoryResult", "OptimizerCache", "OPTIMIZERS",
           "get_optimizer", "solve_trajectory"]


class TrajectoryOptimizer:
    """The flat trajectory NLP of one mission and objective, built once.

    Parameters
    ----------
    mission : Mission, dict, path or None
        The mission (default: the paper's survey, ``missions/survey.yaml``).
    objective : {'efficiency', 'effectiveness'}
        l1 (snap, yaw acceleration, rotor speed squared) or l2 (snap, yaw
        acceleration, time).
    settings : TrajectorySettings, optional
        Every other setting (grid, basis, limits margin, IPOPT limits, time budget,
        fallbacks, ...; default the defaults), checked there.
    **options
        Settings changed from ``settings`` (the fields of :class:`TrajectorySettings`,
        e.g. ``num_points=201``).
    cache : OptimizerCache, optional
        Where this optimizer finds the related problems it solves (the warm-up's
        effectiveness twin, the larger bases, the finer grids): default the process's
        :data:`OPTIMIZERS`; :meth:`OptimizerCache.get` passes itself.

    Attributes
    ----------
    settings : TrajectorySettings
        The settings it was built with (checked): equal settings, one NLP. Each field
        is also a read-only attribute (``opt.num_points``, ``opt.time_budget``, ...).
    basis_fallback, grid_fallback : tuple of int
        The settings' fallbacks larger than this basis and finer than this grid.
    nlp : TrajectoryNLP
    solvers : IpoptSolvers
    guesses : InitialGuesses
    analysis : TrajectoryAnalysis
    policy : SolvePolicy
        The collaborators (see the module's docstring).
    """

    def __init__(self, mission=None, objective="efficiency", settings=None, cache=None,
                 **options):
        if objective not in OBJECTIVES:
            raise ValueError(f"objective must be one of {OBJECTIVES}; got {objective!r}")
        if settings is not None and not isinstance(settings, TrajectorySettings):
            raise ValueError("settings must be a TrajectorySettings; got "
                             f"{type(settings).__name__}")
        self.settings = s = TrajectorySettings.of(settings, **options)
        if s.warmup and objective != "efficiency":
            raise ValueError("warmup='effectiveness' applies to objective='efficiency' only")
        self.mission = load_mission(mission)
        self.vehicle = self.mission.vehicle
        self.objective = objective
        self.basis = BSplineBasis(s.degree, s.num_breakpoints, s.tau_end)
        # only larger bases and finer grids are fallbacks
        self.basis_fallback = tuple(n for n in s.basis_fallback if n > s.num_breakpoints)
        self.grid_fallback = tuple(n for n in s.grid_fallback if n > s.num_points)
        # where the warm-up's effectiveness twin and the grown-basis and finer-grid
        # problems are found (built once per settings there)
        self.cache = OPTIMIZERS if cache is None else cache
        if not isinstance(self.cache, OptimizerCache):
            raise ValueError(f"cache must be an OptimizerCache; got {type(cache).__name__}")
        self.nlp = TrajectoryNLP(self.mission, objective, self.basis, s)
        self.solvers = IpoptSolvers(self.nlp)
        self.analysis = TrajectoryAnalysis(self.nlp)
        self.guesses = InitialGuesses(self.nlp, self.analysis)
        self.policy = SolvePolicy(self)

    @property
    def solver_options(self):
        """Extra IPOPT options of the settings (a copy)."""
        return dict(self.settings.solver_options)

    @property
    def altitude_span(self):
        """The unit of altitude margins [m] (:func:`~.mission.altitude_span`)."""
        return self.nlp.altitude_span

    # ---------------------------------------------------------------- solving
    def solve(self, coefficients, initial_guess=None, *, warmup=None, deadline=None):
        """Optimize the trajectory for one set of design coefficients.

        See :meth:`.strategy.SolvePolicy.solve` (parameters, result, errors).
        """
        return self.policy.solve(coefficients, initial_guess, warmup, deadline)

    def forget_solve(self):
        """Forget the last cold solve: the next cold solve is a real one (benchmarks)."""
        self.policy.forget_solve()

    def cached_cold_solve(self, coefficients):
        """The last cold solve's result if it was for exactly these coefficients."""
        return self.policy.cached_cold_solve(coefficients)

    def grid(self):
        """The solver's grid in normalized time (:meth:`.nlp.TrajectoryNLP.grid`)."""
        return self.nlp.grid()

    def problem_data(self, k, guess, margin=None):
        """The scaled NLP's data for one solve (:meth:`.nlp.TrajectoryNLP.problem_data`)."""
        return self.nlp.problem_data(k, guess, margin)

    # ---------------------------------------------------------------- starts
    def initial_guess(self, coefficients):
        """The checked Fourier guess, or the cubic-spline fallback."""
        return self.guesses.initial_guess(coefficients)

    def fourier_guess(self, coefficients):
        """Fourier series through the waypoints (:meth:`~.guesses.InitialGuesses.fourier_guess`)."""
        return self.guesses.fourier_guess(coefficients)

    def spline_guess(self, coefficients):
        """Cubic spline through the waypoints (:meth:`~.guesses.InitialGuesses.spline_guess`)."""
        return self.guesses.spline_guess(coefficients)

    def envelope_turn(self, coefficients, bank_fraction, alpha_fraction):
        """A steady level turn's speed and radius.

        See :meth:`~.guesses.InitialGuesses.envelope_turn`.
        """
        return self.guesses.envelope_turn(coefficients, bank_fraction, alpha_fraction)

    def envelope_guess(self, coefficients, bank_fraction=0.7, alpha_fraction=0.5):
        """A Dubins-path start (:meth:`~.guesses.InitialGuesses.envelope_guess`)."""
        return self.guesses.envelope_guess(coefficients, bank_fraction, alpha_fraction)

    def guess_violation(self, guess, coefficients, num_points=401):
        """A start's relative limit violations.

        See :meth:`~.guesses.InitialGuesses.guess_violation`.
        """
        return self.guesses.guess_violation(guess, coefficients, num_points)

    def guess_target_miss(self, coefficients):
        """How far the fitted Fourier guess misses the targets [m].

        See :meth:`~.guesses.InitialGuesses.target_miss`.
        """
        return self.guesses.target_miss(coefficients)

    def least_violation_start(self, coefficients):
        """The least-violating start (:meth:`~.guesses.InitialGuesses.least_violation_start`)."""
        return self.guesses.least_violation_start(coefficients)

    # ---------------------------------------------------------------- results
    def sample(self, C, Tf, k, t):
        """Flat-map evaluation of a trajectory at times t [s] (see TrajectoryResult)."""
        return self.analysis.sample(C, Tf, k, t)

    def limit_profiles(self, result, num_points=1001):
        """Every path limit's violation on an independent grid.

        See :meth:`~.result.TrajectoryAnalysis.limit_profiles`.
        """
        return self.analysis.limit_profiles(result, num_points)

    def profiles_of(self, C, Tf, k, num_points=1001):
        """:meth:`limit_profiles` of spline coefficients C and flight time Tf [s]."""
        return self.analysis.profiles_of(C, Tf, k, num_points)

    def check(self, result, num_points=1001):
        """Worst violation of every limit on an independent grid (see TrajectoryResult)."""
        return self.analysis.check(result, num_points)

    def diagnose(self, result, num_points=1001):
        """One line: the limit (or target) a trajectory violates most, where, by how much."""
        return self.analysis.diagnose(result, num_points)

    def simulate(self, result, num_points=201, with_yaw_torque=True, coefficients=None):
        """Forward simulation of a result's inputs (see TrajectoryResult.simulate)."""
        return self.analysis.simulate(result, num_points, with_yaw_torque, coefficients)

    def relative_violation(self, violations):
        """Largest limit violation (a ``check`` dict) as a fraction of its limit's range."""
        return self.analysis.relative_violation(violations)

    def violation_score(self, result):
        """How far a trajectory is from flyable.

        See :meth:`~.result.TrajectoryAnalysis.violation_score`.
        """
        return self.analysis.violation_score(result)


def _setting_property(name):
    def get(self):
        return getattr(self.settings, name)

    return property(get, doc=f"``settings.{name}`` (read-only: settings are frozen).")


for _name in ("num_points", "yaw_model", "margin", "weights", "min_forward_speed",
              "max_flight_time", "max_iter", "max_time", "time_budget", "lifted",
              "limit_tolerance", "max_refinements", "check_points", "level_ends", "warmup",
              "fallback", "derivatives", "end_points"):
    setattr(TrajectoryOptimizer, _name, _setting_property(_name))
del _name


class OptimizerCache:
    """TrajectoryOptimizers by their settings: each NLP is built once.

    An optimizer finds its warm-up's effectiveness twin and its grown-basis and
    finer-grid problems in the cache it belongs to (:attr:`TrajectoryOptimizer.cache`).
    :data:`OPTIMIZERS` is the process's default (what :func:`get_optimizer` and the
    OpenMDAO components use); a cache of one's own keeps optimizers and their cached
    cold solves apart.
    """

    def __init__(self):
        self._optimizers = {}

    def get(self, mission=None, objective="efficiency", settings=None, **options):
        """The optimizer of these settings, built on first use.

        Parameters
        ----------
        mission, objective, settings, **options
            As for :class:`TrajectoryOptimizer`: equal settings are one optimizer.

        Raises
        ------
        TypeError
            For an option that is not a setting (named).
        """
        m = load_mission(mission)
        if "cache" in options:
            raise TypeError("an OptimizerCache's optimizers belong to it: call get() on the "
                            "cache wanted instead of passing cache=")
        settings = TrajectorySettings.of(settings, **options)
        key = (m, objective, settings)
        if key not in self._optimizers:
            self._optimizers[key] = TrajectoryOptimizer(m, objective, settings, cache=self)
        return self._optimizers[key]

    def forget_solves(self):
        """Forget every optimizer's last cold solve: the next ones are real solves."""
        for optimizer in self._optimizers.values():
            optimizer.forget_solve()

    def clear(self):
        """Drop every optimizer (their NLPs are built again when asked for)."""
        self._optimizers.clear()

    def __len__(self):
        return len(self._optimizers)

    def __iter__(self):
        return iter(list(self._optimizers.values()))


#: the process's default cache of optimizers
OPTIMIZERS = OptimizerCache()


def get_optimizer(mission=None, objective="efficiency", **options):
    """A TrajectoryOptimizer of :data:`OPTIMIZERS` (its NLP built once per settings)."""
    return OPTIMIZERS.get(mission, objective, **options)


def solve_trajectory(coefficients, mission=None, objective="efficiency", initial_guess=None,
                     **options):
    """Optimize the flat trajectory of one design.

    Parameters
    ----------
    coefficients : mapping or sequence
        kL, kD [kg/m]; k_l, k_m, k_n [kg]; alpha_0 [rad], kDi [m/kg], suction [-]
        (optional: 0, the paper's eq. 6a).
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
