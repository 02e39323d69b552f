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

The optimizer is assembled from one mixin per job, each in its own module:
:mod:`.nlp` (the NLP build and its numeric evaluation), :mod:`.derivatives` (the
structured Jacobian and Hessian), :mod:`.guesses` (initial guesses), :mod:`.strategy`
(cold and warm starts, fallbacks, margin refinement) and :mod:`.result` (the result,
its sampling, limit check and forward simulation).
"""

import inspect

from .bspline import BSplineBasis
from .derivatives import _StructuredDerivatives
from .flatness import YAW_MODELS
from .guesses import Guess, _InitialGuesses
from .mission import load_mission
from .nlp import _NLP, DERIVATIVES, OBJECTIVES, PAPER_WEIGHTS
from .result import TrajectoryError, TrajectoryResult, _Results
from .strategy import _SolveStrategy

__all__ = ["DERIVATIVES", "OBJECTIVES", "PAPER_WEIGHTS", "Guess", "TrajectoryError",
           "TrajectoryOptimizer", "TrajectoryResult", "OptimizerCache", "OPTIMIZERS",
           "get_optimizer", "solve_trajectory"]


class TrajectoryOptimizer(_NLP, _StructuredDerivatives, _InitialGuesses, _SolveStrategy,
                          _Results):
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
        Wall-time limit of one IPOPT solve [s].
    time_budget : float
        Wall-time limit of one :meth:`solve` call [s], everything included (warm-up,
        fallback starts, margin refinements): a design that cannot be flown fails in
        bounded time, so a design loop never hangs. IPOPT is stopped mid-solve when it
        is used up; the result then says so.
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
    basis_fallback : tuple of int
        Breakpoint counts of larger bases tried, in order, when every start on this
        basis failed and ``fallback`` is on (default ``(20,)``: 25 functions per
        flat output). The paper's 13
        functions fit its survey; a zigzag through six targets needs loops they cannot
        bend into (measured: 8 to 14 breakpoints fail on every start, 20 converge).
        Counts not above ``num_breakpoints`` are ignored.
        A result on a grown basis keeps its own optimizer: warm starts from it solve
        there. ``()`` keeps the basis fixed.
    grid_fallback : tuple of int
        Grid sizes (``num_points``) tried, in order, when a converged solve still
        overshoots a limit between grid points after ``max_refinements`` margin
        refinements (default ``(201,)``): the limit then swings within one grid
        interval, which no margin at the grid points removes. The finer problem starts
        from that solve's trajectory; its result keeps its own optimizer. Measured on a
        four-target zigzag (docs/missions.md): the efficiency optimum overshot the
        yaw-torque limit by 3.0 % of its range at margin 0.2 on 101 points and converged
        on 201 (28 iterations). ``()`` keeps the grid fixed.
    end_points : int
        Extra grid points in the first and last grid interval (each split into
        ``end_points + 1``), where the level ends meet the first and last turn; the
        grid then has ``num_points + 2 end_points`` points (default 0). Measured on the
        mission suite (docs/missions.md): 3 makes two of the four failing efficiency
        solves converge and breaks another, so it is not the default.
    derivatives : {'structured', 'casadi'}
        How IPOPT's constraint Jacobian and Lagrangian Hessian are evaluated (lifted
        NLP only): 'structured' (default) assembles them from one compiled grid-point
        block (``_structured_derivatives``); 'casadi' uses CasADi's AD of the inlined
        NLP, interpreted. The same numbers; 'structured' is several times faster.
    solver_options : dict, optional
        Extra IPOPT options (``print_level``, ``tol``, ...) or CasADi nlpsol options.
    cache : OptimizerCache, optional
        Where this optimizer finds the related problems it solves (the warm-up's
        effectiveness twin, the larger bases, the finer grids): default the process's
        :data:`OPTIMIZERS`; :meth:`OptimizerCache.get` passes itself.
    """

    def __init__(self, mission=None, objective="efficiency", num_points=101, degree=6,
                 num_breakpoints=8, tau_end=5.0, yaw_model="augmented", margin=0.01,
                 weights=PAPER_WEIGHTS, min_forward_speed=1.0, max_flight_time=200.0,
                 max_iter=500, max_time=120.0, time_budget=60.0, lifted=True,
                 limit_tolerance=1e-3, max_refinements=3,
                 check_points=1001, level_ends=True, warmup=None, derivatives="structured",
                 fallback=True, basis_fallback=(20,), grid_fallback=(201,), end_points=0,
                 solver_options=None, cache=None):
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
        if not time_budget > 0:
            raise ValueError(f"time_budget must be positive [s]; got {time_budget!r}")
        self.time_budget = float(time_budget)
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
        # only larger bases and finer grids are fallbacks
        self.basis_fallback = _larger("basis_fallback", basis_fallback, "breakpoint counts",
                                      2, num_breakpoints)
        self.grid_fallback = _larger("grid_fallback", grid_fallback, "grid sizes", 11,
                                     num_points)
        if derivatives not in DERIVATIVES:
            raise ValueError(f"derivatives must be one of {DERIVATIVES}; got {derivatives!r}")
        self.derivatives = derivatives
        if isinstance(end_points, bool) or not isinstance(end_points, int) or not \
                0 <= end_points <= 20:
            raise ValueError(f"end_points must be an integer in [0, 20]; got {end_points!r}")
        self.end_points = end_points
        # what an effectiveness twin needs to pose the same problem (warm-up): every
        # setting but the objective and the warm-up itself, so that the warm-up never
        # solves with other settings than the ones asked for
        self._shared_options = dict(
            num_points=num_points, degree=degree, num_breakpoints=num_breakpoints,
            tau_end=tau_end, yaw_model=yaw_model, margin=margin, weights=weights,
            min_forward_speed=min_forward_speed, max_flight_time=max_flight_time,
            max_iter=max_iter, max_time=max_time, time_budget=time_budget, lifted=lifted,
            limit_tolerance=limit_tolerance, max_refinements=max_refinements,
            check_points=check_points, level_ends=level_ends, derivatives=derivatives,
            fallback=fallback, basis_fallback=basis_fallback, grid_fallback=grid_fallback,
            end_points=end_points,
            solver_options=dict(solver_options or {}))
        # a grown basis poses the same problem with every setting but the basis
        self._grown_options = dict(self._shared_options, warmup=warmup, basis_fallback=())
        self.solver_options = dict(solver_options or {})
        self._warmup_optimum = None  # the effectiveness optimum given to solve()
        self._cold_cache = None
        # where the warm-up's effectiveness twin and the grown-basis and finer-grid
        # problems are found (built once per settings there)
        self.cache = OPTIMIZERS if cache is None else cache
        if not isinstance(self.cache, OptimizerCache):
            raise ValueError(f"cache must be an OptimizerCache; got {type(cache).__name__}")
        self._build()

def _larger(name, sizes, what, low, current):
    """Increasing sizes (integers >= low), checked; those above ``current`` kept."""
    sizes = tuple(sizes)
    if any(isinstance(n, bool) or not isinstance(n, int) or n < low
           for n in sizes) or list(sizes) != sorted(set(sizes)):
        raise ValueError(f"{name} must be increasing {what} (integers >= {low}); "
                         f"got {sizes!r}")
    return tuple(n for n in sizes if n > current)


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

    def get(self, mission=None, objective="efficiency", **options):
        """The optimizer of these settings, built on first use.

        Options equal to their defaults are the same settings (one optimizer), and so
        are ``solver_options`` None and ``{}``.

        Raises
        ------
        TypeError
            For an option TrajectoryOptimizer does not have (named).
        """
        m = load_mission(mission)
        if "cache" in options:
            raise TypeError("an OptimizerCache's optimizers belong to it: call get() on the "
                            "cache wanted instead of passing cache=")
        unknown = set(options) - set(_OPTION_DEFAULTS)
        if unknown:
            raise TypeError(f"unknown TrajectoryOptimizer options {sorted(unknown)}")
        full = {name: options.get(name, default) for name, default in _OPTION_DEFAULTS.items()}
        # None and {} are the same solver options (an effectiveness twin passes {}): one
        # optimizer, so that the twin finds the component's cached solve
        full["solver_options"] = dict(full["solver_options"] or {})
        key = (m, objective, tuple(sorted((k, repr(v)) for k, v in full.items())))
        if key not in self._optimizers:
            self._optimizers[key] = TrajectoryOptimizer(m, objective, cache=self, **options)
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


#: TrajectoryOptimizer's options and their defaults (what makes two optimizers the same)
_OPTION_DEFAULTS = {name: p.default for name, p in
                    inspect.signature(TrajectoryOptimizer.__init__).parameters.items()
                    if name not in ("self", "mission", "objective", "cache")}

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
