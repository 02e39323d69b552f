"""A trajectory optimization's settings: one frozen declaration, its defaults and checks.

:class:`TrajectorySettings` is what :class:`~.trajectory.TrajectoryOptimizer` is built
from (with the mission and the objective): two optimizers of equal settings pose the
same problem. Standard library only, so that the command line reads the defaults and
ranges without loading CasADi.
"""

import dataclasses
import math
import numbers
import types

OBJECTIVES = ("efficiency", "effectiveness")
#: (w1, w2, w3, w4) of the paper's eq. 7
PAPER_WEIGHTS = (1e-4, 1e-2, 1e-3, 1e-1)
DERIVATIVES = ("structured", "casadi")
YAW_MODELS = ("augmented", "paper")
WARMUPS = (None, "effectiveness")


def _setting(default, kind, low=None, high=None, low_open=False, high_open=False, what=""):
    """A field with its type, allowed range (``low``, ``high``) and a short description."""
    return dataclasses.field(default=default, metadata=dict(
        kind=kind, low=low, high=high, low_open=low_open,
        high_open=high_open or high == math.inf, what=what))


@dataclasses.dataclass(frozen=True)
class TrajectorySettings:
    """Every setting of a trajectory optimization but the mission and the objective.

    Each is checked when the settings are made (a ``ValueError`` naming it and its
    allowed range); :meth:`replace` makes changed copies. The ranges are the ones the
    command line accepts (:func:`bounds`).

    Parameters
    ----------
    num_points : int
        Grid points for the constraints and the trapezoidal objective.
    degree, num_breakpoints, tau_end : int, int, float
        The B-spline basis (paper: 6, 8, 5 -> 13 functions per flat output).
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
        Wall-time limit of one ``solve`` call [s], everything included (warm-up,
        fallback starts, margin refinements): a design that cannot be flown fails in
        bounded time, so a design loop never hangs. IPOPT is stopped mid-solve when it
        is used up; the result then says so.
    lifted : bool
        Lift the grid jets into variables (block-sparse Hessian; recommended).
    limit_tolerance : float
        Largest accepted overshoot of any limit between grid points, as a fraction
        of the limit's range, checked on ``check_points`` points; beyond it the margin
        is tightened and the problem re-solved, up to ``max_refinements`` times.
    max_refinements : int
        Margin refinements after a solve that overshoots between grid points.
    check_points : int
        Points of the limit check after a solve.
    level_ends : bool
        Enter and leave wings level and not rotating (default). The paper leaves the
        end attitude free; then the efficiency optimum banks steeply at both ends,
        inside the first and last grid interval, where the yaw torque reaches
        5-14 N m between grid points (limit 0.1), and cold solves fail on most
        coefficient sets. ``False`` gives the paper's formulation.
    warmup : {None, 'effectiveness'}
        For efficiency: start cold solves from the effectiveness optimum (primal
        only) instead of the Fourier guess; the warm-up's time and iterations are
        counted in the result. Measured on five coefficient sets: 68-85 iterations in
        all every time, against 47-208 from the Fourier guess (same optima to 3e-5):
        no faster in the median, much faster in the worst case.
    derivatives : {'structured', 'casadi'}
        How IPOPT's constraint Jacobian and Lagrangian Hessian are evaluated (lifted
        NLP only): 'structured' (default) assembles them from one compiled grid-point
        block; 'casadi' uses CasADi's AD of the inlined NLP, interpreted. The same
        numbers; 'structured' is several times faster.
    fallback : bool
        When a cold solve fails, retry from the Fourier guess flown 25 % slower, and
        for efficiency from the effectiveness optimum (default).
    basis_fallback : tuple of int
        Breakpoint counts of larger bases tried, in order, when every start on this
        basis failed and ``fallback`` is on (default ``(20,)``: 25 functions per
        flat output). The paper's 13 functions fit its survey; a zigzag through six
        targets needs loops they cannot bend into (measured: 8 to 14 breakpoints fail
        on every start, 20 converge). Counts not above ``num_breakpoints`` are
        ignored. A result on a grown basis keeps its own optimizer: warm starts from
        it solve there. ``()`` keeps the basis fixed.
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
    solver_options : dict
        Extra IPOPT options (``print_level``, ``tol``, ...) or CasADi nlpsol options
        (``None`` is ``{}``), kept read-only.
    """

    num_points: int = _setting(101, int, 11, 2001,
                               what="grid points of the limits and the objective")
    degree: int = _setting(6, int, 4, 8, what="B-spline degree (snap continuous; the range "
                                              "the basis is tested on)")
    num_breakpoints: int = _setting(8, int, 2, 50, what="B-spline breakpoints")
    tau_end: float = _setting(5.0, float, 0.0, math.inf, low_open=True,
                              what="end of the normalized time")
    yaw_model: str = _setting("augmented", YAW_MODELS, what="yaw model of the flat map")
    margin: float = _setting(0.01, float, 0.0, 0.5, high_open=True,
                             what="limit margin on the grid")
    weights: tuple = _setting(PAPER_WEIGHTS, "weights", what="(w1, w2, w3, w4) of eq. 7")
    min_forward_speed: float = _setting(1.0, float, 0.0, math.inf,
                                        what="least body-axis forward speed [m/s]")
    max_flight_time: float = _setting(200.0, float, 0.0, math.inf, low_open=True,
                                      what="longest flight [s]")
    max_iter: int = _setting(500, int, 0, 100000, what="IPOPT iterations per solve")
    max_time: float = _setting(120.0, float, 1e-3, 3600.0,
                               what="wall-time cap of one IPOPT solve [s]")
    time_budget: float = _setting(60.0, float, 1e-3, 36000.0,
                                  what="wall-time budget of one trajectory, every fallback "
                                       "start and refinement included [s]")
    lifted: bool = _setting(True, bool, what="lift the grid jets into variables")
    limit_tolerance: float = _setting(1e-3, float, 0.0, math.inf,
                                      what="accepted overshoot between grid points")
    max_refinements: int = _setting(3, int, 0, 100, what="margin refinements")
    check_points: int = _setting(1001, int, 2, 100001, what="points of the limit check")
    level_ends: bool = _setting(True, bool, what="wings level at inlet and outlet")
    warmup: object = _setting(None, WARMUPS, what="start efficiency from effectiveness")
    derivatives: str = _setting("structured", DERIVATIVES,
                                what="how the Jacobian and Hessian are evaluated")
    fallback: bool = _setting(True, bool, what="fallback starts after a failed cold solve")
    basis_fallback: tuple = _setting((20,), "sizes", 2, what="breakpoint counts")
    grid_fallback: tuple = _setting((201,), "sizes", 11, what="grid sizes")
    end_points: int = _setting(0, int, 0, 20, what="extra grid points at each end")
    solver_options: types.MappingProxyType = dataclasses.field(
        default_factory=dict, hash=False, metadata=dict(kind=dict, what="IPOPT options"))

    def __post_init__(self):
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, _checked(f, getattr(self, f.name)))

    @classmethod
    def of(cls, settings=None, **options):
        """``settings`` (default: the defaults) with ``options`` changed.

        Raises
        ------
        TypeError
            For an option that is not a setting (named, with the settings there are).
        """
        unknown = sorted(set(options) - set(cls.names()))
        if unknown:
            raise TypeError(f"unknown trajectory settings {unknown}; the settings are "
                            f"{list(cls.names())}")
        return dataclasses.replace(settings or cls(), **options)

    def replace(self, **changes):
        """A copy with ``changes`` (checked like the original)."""
        return self.of(self, **changes)

    def as_dict(self):
        """``{name: value}`` of every setting (``solver_options`` a fresh dict)."""
        return {name: (dict(v) if isinstance(v, types.MappingProxyType) else v)
                for name, v in ((n, getattr(self, n)) for n in self.names())}

    def changed(self):
        """``{name: value}`` of the settings that differ from their defaults."""
        default = type(self)()
        return {name: value for name, value in self.as_dict().items()
                if value != getattr(default, name)}

    @classmethod
    def names(cls):
        """The settings' names, in declaration order."""
        return tuple(f.name for f in dataclasses.fields(cls))

    @classmethod
    def defaults(cls):
        """``{name: default}`` of every setting."""
        return cls().as_dict()


def bounds(name):
    """``(low, high, what)`` of a numeric setting (its allowed closed range)."""
    f = {f.name: f for f in dataclasses.fields(TrajectorySettings)}[name]
    return f.metadata["low"], f.metadata["high"], f.metadata["what"]


def _checked(f, value):
    """``value`` of setting ``f``, normalized (tuples, floats), or a ValueError."""
    meta, name = f.metadata, f.name
    kind, low, high = meta["kind"], meta.get("low"), meta.get("high")
    if kind is dict:  # read-only: equal settings must stay equal (the optimizers' key)
        if value is None:
            value = {}
        if not isinstance(value, (dict, types.MappingProxyType)):
            raise ValueError(f"{name} must be a dict of solver options; got {value!r}")
        return types.MappingProxyType(dict(value))
    if isinstance(kind, tuple):
        if value not in kind:
            raise ValueError(f"{name} must be one of {kind}; got {value!r}")
        return value
    if kind is bool:
        numpy_bool = getattr(getattr(value, "dtype", None), "kind", None) == "b"
        if not (isinstance(value, (bool, int)) or numpy_bool) or value not in (0, 1):
            raise ValueError(f"{name} must be True or False; got {value!r}")
        return bool(value)
    if kind == "weights":
        try:
            weights = tuple(float(w) for w in value)
        except (TypeError, ValueError):
            weights = ()
        if len(weights) != 4 or not all(math.isfinite(w) and w >= 0 for w in weights):
            raise ValueError(f"{name} must be 4 non-negative numbers; got {value!r}")
        return weights
    if kind == "sizes":
        try:
            sizes = tuple(value)
        except TypeError:
            sizes = None
        if sizes is None or any(not _is_int(n) or n < low for n in sizes) \
                or list(sizes) != sorted(set(sizes)):
            raise ValueError(f"{name} must be increasing {meta['what']} (integers >= {low}); "
                             f"got {value!r}")
        return tuple(int(n) for n in sizes)
    if kind is int:
        if not _is_int(value) or not low <= value <= high:
            raise ValueError(f"{name} must be an integer in [{low}, {high}]; got {value!r}")
        return int(value)
    # float
    low_open, high_open = meta["low_open"], meta["high_open"]
    if not (isinstance(value, numbers.Real) and not isinstance(value, bool)
            and (low < value if low_open else low <= value)
            and (value < high if high_open else value <= high)):
        shown = f"{value:g}" if isinstance(value, numbers.Real) else repr(value)
        raise ValueError(f"{name} must be a number in {'(' if low_open else '['}{low:g}, "
                         f"{high:g}{')' if high_open else ']'}; got {shown}")
    return float(value)


def _is_int(value):
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)
