"""One declared co-design problem: :class:`CodesignSpec`, its parts, defaults and checks.

Every setting of the nested co-design is declared once here, with its default, its
allowed values and its command-line flag:

* :class:`AeroSpec`: the aircraft model (coefficient and drag models, CD0, zero-lift
  angle, leading-edge suction, calibration, lattice): the keywords of every builder in
  :mod:`uas_codesign_mdao.codesign`;
* :class:`TrajectorySpec`: the trajectory options both objectives fly with, over the
  co-design's own defaults (:data:`CODESIGN_TRAJECTORY`); each objective's full
  :class:`~uas_codesign_mdao.flight.TrajectorySettings` derives from it;
* :class:`DriverSpec`: the MOBO budget, seed, proposal batch, warm starts and any other
  driver option that changes what is computed;
* :class:`ExecutionSpec`: how designs are evaluated (local processes, MPI ranks per
  model), which never changes a result.

``build_codesign_problem(spec)``, a study's ``settings.json``, the ledger signature
a resume must match (:meth:`CodesignSpec.ledger_metadata`), the command line's flags and
the settings table in docs/studies.md (:func:`settings_table`) are all derived from these
declarations: a new setting is one new field. Standard library and the light settings
modules only (no OpenMDAO, no CasADi), so that the command line's help reads it at once.
"""

import dataclasses
import hashlib
import json
import numbers
import types

from .aero.coefficients import (
    CALIBRATIONS,
    CD0_RANGE,
    COEFFICIENT_MODELS,
    DRAG_MODELS,
    ZERO_LIFT_ANGLES,
    check_model,
)
from .execution import BATCH_SIZE
from .flight.settings import TrajectorySettings

#: the trajectory components, in the order the co-design solves them
OBJECTIVES = ("effectiveness", "efficiency")
#: the co-design's own trajectory defaults: a normal solve takes 30-85 iterations
#: (0.3-3 s); a start that wanders is cut at 200 and the fallback starts take over. An
#: iteration cap, not a wall-time one, keeps runs deterministic on any machine; the time
#: cap is only a safety net
CODESIGN_TRAJECTORY = types.MappingProxyType({"max_iter": 200, "max_time": 60.0})
#: the paper's surrogate kernel and acquisition seeding, which the co-design keeps
#: (the driver's defaults differ: docs/departures.md, section 19)
PAPER_DRIVER_OPTIONS = types.MappingProxyType({"corr": "matern52", "front_candidates": 0})
#: driver options that say where and how to run, not what is computed: never part of a
#: specification (``build_codesign_problem(driver_options=...)`` takes them)
RUNTIME_DRIVER_OPTIONS = ("ledger_file", "restart_from", "ledger_metadata", "callback",
                          "verbose", "workers", "procs_per_model", "failure_exceptions",
                          "warm_start")
#: the largest lattice a specification accepts (chordwise, spanwise per semispan)
LATTICE_RANGE = ((1, 400), (4, 400))
#: terms of SMT's Kriging trends in d dimensions (the DoE needs one more design)
TREND_TERMS = {"constant": lambda d: 1, "linear": lambda d: d + 1,
               "quadratic": lambda d: (d + 1) * (d + 2) // 2}
#: design variables of the co-design (the DoE's dimension)
NUM_DESIGN_VARIABLES = 4


class SpecError(ValueError):
    """A setting of a specification is not allowed: ``name``, its ``flag`` and why.

    ``str()`` reads ``name (--flag) must be ...``; :meth:`for_command_line` reads
    ``--flag must be ...``.
    """

    def __init__(self, name, reason, flag=None):
        self.name, self.reason, self.flag = name, reason, flag
        where = f"{name} ({flag})" if flag else name
        super().__init__(where + ("" if reason.startswith(":") else " ") + reason)

    def for_command_line(self):
        """The message as the command line shows it (the flag, else the setting's name)."""
        return (self.flag or self.name) + ("" if self.reason.startswith(":") else " ") + \
            self.reason


def _setting(default, help, flag=None, choices=None, kind=None, negate=False):
    """A field with its description, command-line flag and allowed values.

    ``negate``: the flag is a switch that sets the (boolean) field to False.
    """
    meta = dict(help=help, flag=flag, choices=choices, kind=kind, negate=negate)
    if isinstance(default, dict):
        return dataclasses.field(default_factory=lambda: types.MappingProxyType(dict(default)),
                                 metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def _flag(part, name):
    return next(f.metadata["flag"] for f in dataclasses.fields(part) if f.name == name)


def _fail(part, name, reason):
    raise SpecError(name, reason, _flag(part, name))


def _integer(part, name, value, low, high=None, why=""):
    if (isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < low
            or (high is not None and value > high)):
        where = f">= {low}" if high is None else f"in [{low}, {high}]"
        _fail(part, name, f"must be an integer {where}{why}; got {value!r}")
    return int(value)


def _jsonable(value):
    """Plain JSON values (tuples as lists, arrays by ``tolist``; others by repr)."""
    if isinstance(value, (dict, types.MappingProxyType)):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    if hasattr(value, "tolist"):
        return _jsonable(value.tolist())
    return repr(value)


def _frozen(value):
    """A read-only copy of a mapping (None: empty)."""
    if value is None:
        return types.MappingProxyType({})
    if not isinstance(value, (dict, types.MappingProxyType)):
        raise TypeError
    return types.MappingProxyType(dict(value))


class _Part:
    """What every part shares: ``as_dict``, ``replace`` and the reading of a dict."""

    def as_dict(self):
        """The part's settings as plain JSON values."""
        return {f.name: _jsonable(getattr(self, f.name)) for f in dataclasses.fields(self)}

    def replace(self, **changes):
        """A copy with ``changes`` (checked like a new part)."""
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_dict(cls, data, where=None):
        """The part of a dict as :meth:`as_dict` writes it; an unknown key is an error."""
        where = where or cls.__name__
        if not isinstance(data, dict):
            raise SpecError(where, f"must be an object of settings; got {data!r}")
        names = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(data) - set(names))
        if unknown:
            raise SpecError(where, f"has no setting {', '.join(map(repr, unknown))}; its "
                                   f"settings are {names}")
        return cls(**data)


@dataclasses.dataclass(frozen=True)
class AeroSpec(_Part):
    """The aircraft model: every keyword of the co-design's aero chain (``AERO_SETTINGS``).

    Checked when made (a :class:`SpecError` naming the setting and its allowed values).
    """

    coefficient_model: str = _setting(
        "paper", "flat-model torque coefficients: 'paper', the paper's approximations "
                 "(default), or 'vlm', the lattice's elevon derivatives",
        "--coefficient-model", COEFFICIENT_MODELS)
    calibration: str = _setting(
        None, "'paper': scale kL, kD, k_l, k_m, k_n so that the default design gets the "
              "paper's published values (default: none, the computed ones)",
        "--calibration", tuple(c for c in CALIBRATIONS if c))
    drag_model: str = _setting(
        "profile", "kD of eq. 6a: 'profile', q CD0, the drag at zero lift (default), or "
                   "'paper', the paper's q 2 CL CL_alpha / (pi e AR), which counts the "
                   "lift-dependent drag twice (best L/D about 2)",
        "--drag-model", DRAG_MODELS)
    cd0: float = _setting(
        None, f"zero-lift drag coefficient in [{CD0_RANGE[0]:g}, {CD0_RANGE[1]:g}] instead "
              "of the build-up (skin friction, form factor, wetted area; 0.0132 on the "
              "default design); --drag-model profile only", "--cd0", kind=float)
    zero_lift_angle: str = _setting(
        "lattice", "'lattice': the lattice's zero-lift angle of attack in the flat model, "
                   "so twist acts as on the aircraft (default); 'none': the paper's eq. "
                   "6a, no lift at zero body angle of attack",
        "--zero-lift-angle", ZERO_LIFT_ANGLES)
    leading_edge_suction: float = _setting(
        1.0, "the flat model's lift-dependent drag, in [0, 1]: 1, the lattice's polar "
             "CD0 + CL^2 / (pi e AR) (default); 0, the tilt of eq. 6a's normal force, no "
             "suction (the paper's)", "--leading-edge-suction", kind=float)
    lattice: tuple = _setting(
        None, "chordwise vortices and strips per semispan (default: AeroGroup's 12 x 40), "
              f"in [{LATTICE_RANGE[0][0]}, {LATTICE_RANGE[0][1]}] x "
              f"[{LATTICE_RANGE[1][0]}, {LATTICE_RANGE[1][1]}]")

    def __post_init__(self):
        try:
            check_model(self.coefficient_model, self.calibration, self.drag_model, self.cd0,
                        self.zero_lift_angle, self.leading_edge_suction)
        except ValueError as exc:
            name, reason = str(exc).split(" ", 1)
            _fail(type(self), name, reason)
        if self.cd0 is not None:
            object.__setattr__(self, "cd0", float(self.cd0))
        object.__setattr__(self, "leading_edge_suction", float(self.leading_edge_suction))
        if self.lattice is not None:
            lattice = self.lattice
            if (isinstance(lattice, (str, bytes)) or not hasattr(lattice, "__len__")
                    or len(lattice) != 2):
                _fail(type(self), "lattice", f"must be two integers (chordwise, spanwise); "
                                             f"got {lattice!r}")
            for which, n, (low, high) in zip(("chordwise", "spanwise"), lattice,
                                             LATTICE_RANGE):
                _integer(type(self), "lattice", n, low, high, f" ({which})")
            object.__setattr__(self, "lattice", tuple(int(n) for n in lattice))


@dataclasses.dataclass(frozen=True)
class TrajectorySpec(_Part):
    """The trajectory options of both objectives, over the co-design's defaults.

    ``options`` holds :class:`~uas_codesign_mdao.flight.TrajectorySettings` values by
    name (``num_points``, ``max_iter``, ...), checked when made; :meth:`settings` is an
    objective's complete settings (:func:`trajectory_settings`).
    """

    options: dict = _setting(
        {}, "TrajectorySettings by name for both objectives, over the co-design's "
            "max_iter 200, max_time 60 s and the efficiency solve's warm-up from the "
            "effectiveness optimum")

    def __post_init__(self):
        try:
            options = _frozen(self.options)
        except TypeError:
            raise SpecError("trajectory_options", f"must be a dict of TrajectorySettings; "
                                                  f"got {self.options!r}") from None
        object.__setattr__(self, "options", options)
        try:
            TrajectorySettings.of(**options)
        except TypeError as exc:
            raise SpecError("trajectory_options", "has unknown " + str(exc).replace(
                "unknown trajectory ", "", 1)) from None
        except ValueError as exc:
            name, reason = str(exc).split(" ", 1)
            flag = f"--{name.replace('_', '-')}" if name in SOLVER_FLAGS else None
            raise SpecError(name, reason, flag) from None

    def options_for(self, objective):
        """The TrajectoryOptimizer options of one objective (:func:`trajectory_settings`)."""
        return trajectory_settings(objective, self.options)

    def settings(self, objective):
        """One objective's complete :class:`~uas_codesign_mdao.flight.TrajectorySettings`."""
        return TrajectorySettings.of(**self.options_for(objective))


@dataclasses.dataclass(frozen=True)
class DriverSpec(_Part):
    """The MOBO driver's settings of a co-design: budget, seed, batch, warm starts, options.

    ``options`` holds any other :class:`~uas_codesign_mdao.drivers.MultiObjectiveBayesianDriver`
    option that changes what is computed (``corr``, ``ref_point``, ``ga_pop_size``, ...),
    over :data:`PAPER_DRIVER_OPTIONS`; the options that say where and how to run
    (:data:`RUNTIME_DRIVER_OPTIONS`) are not settings of a problem.
    """

    n_initial: int = _setting(
        39, "initial designs, maximin Latin hypercube (default 39 = 11 d - 5)", "--initial")
    max_infill: int = _setting(100, "infill evaluations (default 100)", "--infill")
    n_validate: int = _setting(
        5, "predicted-front designs evaluated at the end (default 5)", "--validate")
    seed: int = _setting(0, "random seed, in [0, 2**32 - 1] (default 0)", "--seed")
    batch_size: int = _setting(
        BATCH_SIZE, "designs proposed per infill iteration (Kriging believer beyond the "
                    f"first; default {BATCH_SIZE}, whatever --workers is)", "--batch")
    warm_start: bool = _setting(
        True, "start every design's trajectory optimizations cold (default: from the "
              "optima of the nearest design evaluated before it)", "--cold-starts",
        negate=True)
    options: dict = _setting(
        {}, "other MultiObjectiveBayesianDriver options by name, over the paper's "
            "corr='matern52' and front_candidates=0")

    def __post_init__(self):
        cls = type(self)
        try:
            options = _frozen(self.options)
        except TypeError:
            raise SpecError("driver_options", f"must be a dict; got {self.options!r}") \
                from None
        object.__setattr__(self, "options", options)
        fields = [f.name for f in dataclasses.fields(cls) if f.name != "options"]
        misplaced = sorted(set(options) & set(fields))
        if misplaced:
            raise SpecError("driver_options", f"must not hold {misplaced}: they are "
                                              "settings of their own")
        runtime = sorted(set(options) & set(RUNTIME_DRIVER_OPTIONS))
        if runtime:
            raise SpecError("driver_options", f"must not hold {runtime}: they say where and "
                                              "how to run, not what is computed "
                                              "(build_codesign_problem's driver_options)")
        _integer(cls, "max_infill", self.max_infill, 1)
        _integer(cls, "n_validate", self.n_validate, 0)
        _integer(cls, "batch_size", self.batch_size, 1)
        _integer(cls, "seed", self.seed, 0, 2**32 - 1)
        if not isinstance(self.warm_start, bool):
            _fail(cls, "warm_start", f"must be True or False; got {self.warm_start!r}")
        poly = options.get("poly", "linear")
        if self.n_initial is not None:
            low = 2
            why = ""
            if options.get("doe_points") is None and poly in TREND_TERMS:
                terms = TREND_TERMS[poly](NUM_DESIGN_VARIABLES)
                low = terms + 1
                why = (f" (a {poly} Kriging trend in {NUM_DESIGN_VARIABLES} design variables "
                       f"has {terms} terms)")
            _integer(cls, "n_initial", self.n_initial, low, why=why)
        if options:
            self._check_options()

    def _check_options(self):
        # the driver's own declarations check the options (lazily: OpenMDAO)
        from .drivers import MultiObjectiveBayesianDriver

        try:
            MultiObjectiveBayesianDriver(**self.driver_options())
        except (KeyError, TypeError, ValueError) as exc:
            raise SpecError("driver_options", f": {exc.args[0] if exc.args else exc}") \
                from None

    def driver_options(self):
        """The MultiObjectiveBayesianDriver options of this part (without the runtime ones)."""
        return {**PAPER_DRIVER_OPTIONS, **self.options, "n_initial": self.n_initial,
                "max_infill": self.max_infill, "n_validate": self.n_validate,
                "seed": self.seed, "batch_size": self.batch_size}


@dataclasses.dataclass(frozen=True)
class ExecutionSpec(_Part):
    """How designs are evaluated; never what is computed (a resume may use others)."""

    workers: int = _setting(
        None, "local processes evaluating designs concurrently (default: every usable "
              "core in a study, one process in build_codesign_problem; ignored under "
              "mpirun); the results do not depend on it", "--workers", kind=int)
    procs_per_model: int = _setting(
        1, "under mpirun: processes per model (default 1); the co-design's two trajectory "
           "optimizations are chained (the efficiency one starts from the effectiveness "
           "optimum), so both run on every rank of a model: 1 is fastest",
        "--procs-per-model")

    def __post_init__(self):
        if self.workers is not None:
            _integer(type(self), "workers", self.workers, 1)
            if self.workers > 1:
                import multiprocessing

                if "fork" not in multiprocessing.get_all_start_methods():
                    _fail(type(self), "workers", "> 1 needs the 'fork' start method, which "
                                                 "this platform lacks; use 1 or mpirun")
        _integer(type(self), "procs_per_model", self.procs_per_model, 1)

    def for_study(self):
        """The part with ``workers`` chosen: every usable core when it is None."""
        from .execution import usable_cores

        return self if self.workers is not None else self.replace(workers=usable_cores())


#: the parts of a specification that decide what is computed (hashed, stored)
PROBLEM_PARTS = ("aero", "trajectory", "driver")


@dataclasses.dataclass(frozen=True)
class CodesignSpec:
    """The nested co-design, declared: aircraft model, trajectories, driver, execution.

    Frozen and checked when made; equal specifications build the same problem.
    ``to_dict``/``from_dict`` (and the JSON forms) round-trip exactly; :meth:`sha256`
    identifies what is computed (the execution part excluded). The mission is not part
    of it: a study keeps its own copy, and the ledger signature its hash
    (:meth:`ledger_metadata`).

    Examples
    --------
    >>> spec = CodesignSpec().replace(driver=DriverSpec(n_initial=8, max_infill=4))
    >>> CodesignSpec.from_json(spec.to_json()) == spec
    True
    """

    aero: AeroSpec = dataclasses.field(default_factory=AeroSpec)
    trajectory: TrajectorySpec = dataclasses.field(default_factory=TrajectorySpec)
    driver: DriverSpec = dataclasses.field(default_factory=DriverSpec)
    execution: ExecutionSpec = dataclasses.field(default_factory=ExecutionSpec)

    def __post_init__(self):
        for f in dataclasses.fields(self):
            if not isinstance(getattr(self, f.name), f.default_factory):
                raise SpecError(f.name, f"must be a {f.default_factory.__name__}; got "
                                        f"{getattr(self, f.name)!r}")

    # -------------------------------------------------------------- forms
    def replace(self, **parts):
        """A copy with some parts replaced (each a part object)."""
        return dataclasses.replace(self, **parts)

    def to_dict(self, execution=True):
        """Nested plain JSON values, one object per part (``execution=False``: without it)."""
        names = [f.name for f in dataclasses.fields(self)]
        return {name: getattr(self, name).as_dict() for name in names
                if execution or name != "execution"}

    @classmethod
    def from_dict(cls, data):
        """A specification from :meth:`to_dict`'s form (a missing part: its defaults)."""
        if not isinstance(data, dict):
            raise SpecError("specification", f"must be an object of parts; got {data!r}")
        fields = {f.name: f.default_factory for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - set(fields))
        if unknown:
            raise SpecError("specification", f"has no part {', '.join(map(repr, unknown))}; "
                                             f"its parts are {list(fields)}")
        return cls(**{name: part.from_dict(data[name], name) for name, part in fields.items()
                      if name in data})

    def to_json(self, execution=True):
        """:meth:`to_dict` as JSON text (sorted keys, indented)."""
        return json.dumps(self.to_dict(execution), indent=1, sort_keys=True)

    @classmethod
    def from_json(cls, text):
        """A specification from :meth:`to_json`'s text."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise SpecError("specification", f"is not JSON ({exc})") from None
        return cls.from_dict(data)

    def sha256(self):
        """SHA-256 of what is computed: the canonical JSON of aero, trajectory and driver."""
        text = json.dumps(self.to_dict(execution=False), sort_keys=True,
                          separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    # -------------------------------------------------------- derived forms
    def ledger_metadata(self, mission_sha256):
        """What a resumed ledger must match beyond the driver's own options.

        The mission's hash, the aircraft model's settings and the trajectory options
        (the driver's options enter the signature by themselves).
        """
        aero = self.aero.as_dict()
        return {"mission_sha256": mission_sha256,
                **{name: aero[name] for name in aero if name != "lattice"},
                "trajectory_options": _jsonable(self.trajectory.options),
                "lattice": aero["lattice"]}

    @classmethod
    def from_keywords(cls, n_initial=39, max_infill=100, seed=0, n_validate=5,
                      batch_size=BATCH_SIZE, warm_start=True, driver_options=None,
                      trajectory_options=None, workers=None, procs_per_model=1, **aero):
        """A specification from the flat keywords of :func:`uas_codesign_mdao.study.run`.

        ``aero`` holds :class:`AeroSpec`'s settings by name.
        """
        unknown = sorted(set(aero) - {f.name for f in dataclasses.fields(AeroSpec)})
        if unknown:
            raise TypeError(f"unknown settings {unknown}")
        return cls(aero=AeroSpec(**aero),
                   trajectory=TrajectorySpec(options=trajectory_options),
                   driver=DriverSpec(n_initial=n_initial, max_infill=max_infill, seed=seed,
                                     n_validate=n_validate, batch_size=batch_size,
                                     warm_start=warm_start, options=driver_options),
                   execution=ExecutionSpec(workers=workers, procs_per_model=procs_per_model))


#: the trajectory settings the command line's solver flags set
SOLVER_FLAGS = ("num_points", "degree", "num_breakpoints", "max_iter", "max_time",
                "time_budget")


def trajectory_settings(objective, trajectory_options=None):
    """The co-design's TrajectoryOptimizer options for one objective.

    ``trajectory_options`` (the user's) win over the co-design's own defaults
    (:data:`CODESIGN_TRAJECTORY`). The efficiency solve starts from the effectiveness
    optimum (``warmup``): measured on the co-design DoE, 68-85 iterations on every
    design, against 42-500 (and failures) from the guess.

    Returns
    -------
    dict
        Options of :class:`~uas_codesign_mdao.flight.TrajectorySettings`.
    """
    if objective not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}; got {objective!r}")
    options = dict(trajectory_options or {})
    for name, value in CODESIGN_TRAJECTORY.items():
        options.setdefault(name, value)
    if objective == "efficiency":
        options.setdefault("warmup", "effectiveness")
    return options


def codesign_defaults():
    """Every trajectory setting's value in the co-design, where no option changes it."""
    return TrajectorySettings.of(**CODESIGN_TRAJECTORY).as_dict()


def settings_table():
    """Markdown table of every setting of a specification (docs/studies.md shows it).

    One row per setting: part, name, default, command-line flag and meaning.
    """
    rows = ["| part | setting | default | flag | meaning |", "|---|---|---|---|---|"]
    for part in dataclasses.fields(CodesignSpec):
        for f in dataclasses.fields(part.default_factory):
            default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            flag = f.metadata["flag"]
            text = json.dumps(_jsonable(default))
            rows.append(f"| {part.name} | `{f.name}` | `{text}` | "
                        f"{f'`{flag}`' if flag else '-'} | {f.metadata['help']} |")
    return "\n".join(rows)


def flag_fields(part):
    """The fields of a part that have a command-line flag."""
    return [f for f in dataclasses.fields(part) if f.metadata.get("flag")]
