"""The problem as the driver sees it: one design vector, objective entries, constraint rows.

:class:`ProblemLayout` flattens OpenMDAO's design-variable, objective and constraint
metadata (``get_design_vars`` / ``get_objectives`` / ``get_constraints`` of the model,
bounds in the variables' own units) into what the numerical parts work on:

* designs on the unit cube of the design variables' bounds (``to_physical``,
  ``to_unit``; split back per variable with ``split_x``);
* objectives ``F`` (n, n_obj) in model units and driver-scaled, ``(value + adder) *
  scaler`` (OpenMDAO's ``total_scaler``/``total_adder``), which is what is minimized;
* constraints as rows ``g <= 0`` (``g = value - upper`` or ``lower - value``, one row per
  entry and side), scaled by ``|scaler|`` so that a negative scaler keeps the declared
  feasible set.

It is validated in its constructor (finite bounds, two or more objectives, no equality
constraint, finite non-zero scalers); :func:`validate_run` checks the driver's options
against it. Plain numpy: no OpenMDAO import.
"""

import warnings

import numpy as np

from .doe import maximin_lhs
from .surrogate import POLY

#: OpenMDAO's "no bound" is 1e30; anything this large is unbounded
UNBOUNDED = 1e29


def _bound(value):
    """A bound as the user declared it: None for none (OpenMDAO 3.44 reports +-1e30)."""
    if value is None:
        return None
    array = np.asarray(value, float)
    if array.size and np.all(np.abs(array) >= UNBOUNDED):
        return None
    return value


def feasible(G, ok):
    """Successful rows whose constraints all hold (``g <= 0``; NaN never holds)."""
    return ok & np.all(np.nan_to_num(G, nan=1.0) <= 0.0, axis=1)


class ProblemLayout:
    """Design variables, objectives and constraint rows of a problem, flattened.

    Parameters
    ----------
    design_vars, objectives, constraints : dict
        Name -> OpenMDAO metadata (``size``, ``lower``, ``upper``, ``equals``,
        ``units``, ``total_scaler``, ``total_adder``), bounds in the variable's units.
    where : str
        Prefix of error messages (the driver's ``msginfo``).

    Attributes
    ----------
    dv_slices : dict
        Design variable name -> slice of the design vector.
    lower, upper : ndarray (dim,)
        Design bounds in the variables' own units.
    dv_units : dict
        Design variable name -> units (as declared, None for none).
    obj_slices : dict
        Objective name -> slice of the objective vector.
    n_obj, n_con, dim : int
        Objective entries, constraint rows, design dimension.
    scaling : dict
        Response name -> ``(scaler, adder)``, arrays of its size.
    obj_scaler, obj_adder : ndarray (n_obj,)
    con_rows : list of (str, float, ndarray)
        ``(name, sign, bound)`` per constraint side: ``g = sign * (value - bound)``.
    con_scale : ndarray (n_con,)
        ``|scaler|`` of every constraint row.

    Raises
    ------
    RuntimeError
        No design variables.
    ValueError
        An unbounded design variable, fewer than two objective entries, an equality
        constraint, or a scaler that is zero or not finite.
    """

    def __init__(self, design_vars, objectives, constraints, where="driver"):
        self.where = where
        if not design_vars:
            raise RuntimeError(f"{where}: the problem has no design variables")
        lower, upper, self.dv_slices = [], [], {}
        start = 0
        for name, meta in design_vars.items():
            size = int(meta["size"])
            lo = np.broadcast_to(np.asarray(meta["lower"], float), (size,))
            hi = np.broadcast_to(np.asarray(meta["upper"], float), (size,))
            bad = ~(np.isfinite(lo) & np.isfinite(hi)) | (np.abs(lo) >= UNBOUNDED) | (
                np.abs(hi) >= UNBOUNDED)
            if np.any(bad):
                raise ValueError(f"{where}: design variable {name!r} needs finite lower "
                                 f"and upper bounds; got lower={_bound(meta['lower'])}, "
                                 f"upper={_bound(meta['upper'])}")
            if np.any(hi <= lo):
                raise ValueError(f"{where}: design variable {name!r} needs lower < "
                                 f"upper; got {lo} and {hi}")
            lower.append(lo)
            upper.append(hi)
            self.dv_slices[name] = slice(start, start + size)
            start += size
        self.lower, self.upper = np.concatenate(lower), np.concatenate(upper)
        self.dim = self.lower.size
        self.dv_units = {name: meta["units"] for name, meta in design_vars.items()}
        self.obj_slices, start = {}, 0
        self.scaling = {}
        for name, meta in objectives.items():
            self.obj_slices[name] = slice(start, start + int(meta["size"]))
            start += int(meta["size"])
            self.scaling[name] = self._scaler_adder("objective", name, meta)
        if start < 2:
            raise ValueError(f"{where}: needs two or more objectives (entries of "
                             f"add_objective); got {list(objectives) or 'none'}")
        self.n_obj = start
        self.obj_scaler = np.concatenate([self.scaling[n][0] for n in objectives])
        self.obj_adder = np.concatenate([self.scaling[n][1] for n in objectives])
        self.con_rows = []
        for name, meta in constraints.items():
            if meta.get("equals") is not None:
                raise ValueError(f"{where}: equality constraint {name!r} is not "
                                 "supported (allowed: lower and/or upper bounds; use two "
                                 "inequalities, or eliminate it)")
            size = int(meta["size"])
            self.scaling[name] = self._scaler_adder("constraint", name, meta)
            for sign, key in ((1.0, "upper"), (-1.0, "lower")):
                bound = meta.get(key)
                if bound is None:
                    continue
                bound = np.broadcast_to(np.asarray(bound, float), (size,))
                if np.all(np.abs(bound) >= UNBOUNDED):
                    continue
                self.con_rows.append((name, sign, bound.copy()))
        self.n_con = sum(b.size for _, _, b in self.con_rows)
        # the scaled constraint |scaler| g keeps the declared side (a negative scaler
        # reverses OpenMDAO's scaled bounds, not the constraint)
        self.con_scale = np.concatenate(
            [np.abs(self.scaling[n][0]) for n, _, _ in self.con_rows] or [np.zeros(0)])

    def _scaler_adder(self, kind, name, meta):
        """The driver scaling of a response: ``scaled = (value + adder) * scaler``.

        OpenMDAO's combined ``total_scaler``/``total_adder`` (from scaler/adder or
        ref/ref0), as arrays of the response's size; the scaler must be finite and
        non-zero (the driver reports in model units, so it divides by it).
        """
        size = int(meta["size"])
        scaler, adder = meta.get("total_scaler"), meta.get("total_adder")
        scaler = np.broadcast_to(np.asarray(1.0 if scaler is None else scaler, float),
                                 (size,)).copy()
        adder = np.broadcast_to(np.asarray(0.0 if adder is None else adder, float),
                                (size,)).copy()
        # OpenMDAO 3.44 stores an infinite scaler as 1e30
        if not np.all((np.abs(scaler) < UNBOUNDED) & (scaler != 0.0)) or not np.all(
                np.abs(adder) < UNBOUNDED):
            raise ValueError(f"{self.where}: {kind} {name!r} needs a finite, non-zero "
                             f"scaler and a finite adder (ref != ref0); got scaler "
                             f"{scaler}, adder {adder}")
        return scaler, adder

    # ------------------------------------------------------------- designs
    def to_physical(self, u):
        """Unit-cube design(s) to the design variables' units."""
        return self.lower + np.asarray(u) * (self.upper - self.lower)

    def to_unit(self, x):
        """Design(s) in the design variables' units to the unit cube."""
        return (np.asarray(x, dtype=float) - self.lower) / (self.upper - self.lower)

    def design_dict(self, x):
        """One design vector (physical) as design variable name -> values."""
        return {name: x[s] for name, s in self.dv_slices.items()}

    def split_x(self, X):
        """Design rows (n, dim) as design variable name -> array (n, size)."""
        return {name: X[:, s] for name, s in self.dv_slices.items()}

    def split_f(self, F):
        """Objective rows (n, n_obj) as objective name -> array (n, size)."""
        return {name: F[:, s] for name, s in self.obj_slices.items()}

    # ----------------------------------------------------------- responses
    def responses(self, objectives, constraints):
        """Objectives F and constraint rows G (model units) from values per name."""
        F = np.full(self.n_obj, np.nan)
        G = np.full(self.n_con, np.nan)
        for name, s in self.obj_slices.items():
            F[s] = objectives[name]
        row = 0
        for name, sign, bound in self.con_rows:
            G[row:row + bound.size] = sign * (constraints[name] - bound)
            row += bound.size
        return F, G

    def check_scaling(self, values, scaled):
        """Raise unless ``scaled`` (OpenMDAO's driver-scaled values) is our scaling.

        The driver scales model-unit values itself (so that a resumed ledger, which
        holds model units, gives the same numbers bitwise); an autoscaler or a future
        OpenMDAO that scaled otherwise would make it optimize something else silently.
        """
        for name, (scaler, adder) in self.scaling.items():
            ours = (values[name] + adder) * scaler
            if not np.allclose(ours, scaled[name], rtol=1e-10, atol=1e-300):
                raise RuntimeError(f"{self.where}: the driver-scaled value of {name!r} is "
                                   f"{scaled[name]}, not (value + adder) * scaler = {ours} "
                                   "(an autoscaler? this driver supports only the scaling "
                                   "declared with add_objective/add_constraint)")

    def scaled(self, F, G):
        """Model-unit (F, G) rows to what the driver optimizes (driver-scaled)."""
        return self.scaled_f(F), G * self.con_scale

    def scaled_f(self, F):
        """Model-unit objectives (rows, or a reference point) to driver-scaled."""
        return (F + self.obj_adder) * self.obj_scaler

    def unscaled_f(self, Fs):
        """Driver-scaled objectives (rows) back to model units."""
        return Fs / self.obj_scaler - self.obj_adder

    def volume_scale(self):
        """Driver-scaled hypervolume per model-unit hypervolume."""
        return float(np.prod(np.abs(self.obj_scaler)))

    def response_scale(self):
        """``|d scaled / d model|`` of every objective entry and constraint row."""
        return np.concatenate([np.abs(self.obj_scaler), self.con_scale])

    def row_names(self):
        """A name per objective entry and constraint row (``f``, ``f[1]``, ``g[0]:lower``).

        An entry of a response of size 1 is its name; a constraint bounded on both sides
        gets ``:upper`` / ``:lower``.
        """
        names = []
        for name, s in self.obj_slices.items():
            size = s.stop - s.start
            names += [name] if size == 1 else [f"{name}[{k}]" for k in range(size)]
        sides = {}
        for name, _, _ in self.con_rows:
            sides[name] = sides.get(name, 0) + 1
        for name, sign, bound in self.con_rows:
            side = (":upper" if sign > 0 else ":lower") if sides[name] > 1 else ""
            names += ([f"{name}{side}"] if bound.size == 1
                      else [f"{name}[{k}]{side}" for k in range(bound.size)])
        return names

    @staticmethod
    def feasible(G, ok):
        """Successful rows whose constraints all hold (:func:`feasible`)."""
        return feasible(G, ok)

    def arrays(self, evaluations, scaled=False):
        """Designs (unit cube), F, G (model units, or driver-scaled) and success flags.

        Parameters
        ----------
        evaluations : list of dict
            The driver's ``evaluations`` (``x``, ``F``, ``G``, ``success``).
        scaled : bool
            Driver-scaled F and G (what is optimized) instead of model units.
        """
        ev = evaluations
        X = np.array([e["x"] for e in ev], dtype=float).reshape(len(ev), self.dim)
        F = np.array([e["F"] for e in ev], dtype=float).reshape(len(ev), self.n_obj)
        G = np.array([e["G"] for e in ev], dtype=float).reshape(len(ev), self.n_con)
        ok = np.array([e["success"] for e in ev], dtype=bool)
        if scaled:
            F, G = self.scaled(F, G)
        return X, F, G, ok

    def signature(self):
        """What a resumed ledger must share with this problem (its layout part)."""
        return {
            "design_vars": {n: [s.start, s.stop] for n, s in self.dv_slices.items()},
            "lower": self.lower, "upper": self.upper,
            "objectives": {n: [s.start, s.stop] for n, s in self.obj_slices.items()},
            "constraints": [[n, sgn, b] for n, sgn, b in self.con_rows],
        }

    # -------------------------------------------------------------- options
    def initial_designs(self, points, n_initial, seed, warn=True):
        """The DoE on the unit cube: the user's ``points`` (physical), or a maximin LHS.

        Parameters
        ----------
        points : None, dict or array_like
            ``doe_points``: None (LHS of ``n_initial``), design variable name -> array
            (n, size), or an array (n, dim), in the design variables' units.
        n_initial : int
        seed : int
        warn : bool
            Warn about repeated designs among ``points``.
        """
        if points is None:
            return maximin_lhs(n_initial, self.dim, seed)
        if isinstance(points, dict):
            missing = set(self.dv_slices) - set(points)
            if missing:
                raise ValueError(f"{self.where}: doe_points lacks {sorted(missing)} (a dict "
                                 f"needs every design variable: {list(self.dv_slices)})")
        try:
            if isinstance(points, dict):
                X = np.hstack([np.asarray(points[name], float).reshape(len(points[name]), -1)
                               for name in self.dv_slices])
            else:
                X = np.atleast_2d(np.asarray(points, dtype=float))
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{self.where}: doe_points must be numbers: a dict of design "
                             "variable name -> array (n, size), or an array (n, dim); "
                             f"{exc}") from None
        if X.ndim != 2 or X.shape[1] != self.dim or X.shape[0] < 2:
            raise ValueError(f"{self.where}: doe_points must hold at least 2 designs of "
                             f"{self.dim} values; got shape {X.shape}")
        U = self.to_unit(X)
        if np.any(U < -1e-12) or np.any(U > 1 + 1e-12) or not np.all(np.isfinite(U)):
            rows = sorted(set(np.flatnonzero(~np.all((U >= -1e-12) & (U <= 1 + 1e-12),
                                                     axis=1)).tolist()))
            raise ValueError(f"{self.where}: doe_points lie outside the design variable "
                             f"bounds (rows {rows[:5]}; allowed: lower {self.lower} to "
                             f"upper {self.upper})")
        close = np.argwhere(np.triu(np.max(np.abs(U[:, None] - U[None]), axis=2) <= 1e-9, 1))
        if close.size and warn:
            # harmless to the surrogates (SMT's nugget; measured down to exact duplicates)
            # but likely a mistake, and an evaluation spent twice
            pairs = ", ".join(f"{i} and {j}" for i, j in close[:5])
            warnings.warn(f"{self.where}: doe_points rows {pairs}"
                          f"{' ...' if len(close) > 5 else ''} are the same design (within "
                          "1e-9 of the bounds' range); each is evaluated", UserWarning,
                          stacklevel=3)
        return np.clip(U, 0.0, 1.0)

    def reference_point(self, ref):
        """A given ``ref_point`` (model units) as a flat array, checked; None stays None."""
        if ref is None:
            return None
        try:
            values = np.asarray(ref, dtype=float).ravel()
        except (TypeError, ValueError):
            values = np.full(0, np.nan)
        if values.size != self.n_obj or not np.all(np.isfinite(values)):
            raise ValueError(f"{self.where}: ref_point needs {self.n_obj} finite values "
                             f"(one per objective entry: {self.row_names()[:self.n_obj]}) "
                             f"or None; got {ref!r}")
        return values


class RunPlan:
    """The options of a run, checked against the layout.

    Parameters
    ----------
    layout : ProblemLayout
    options : mapping
        The driver's options (``failure_exceptions``, ``max_infill``, ``n_initial``,
        ``doe_points``, ``seed``, ``poly``, ``ref_point``).
    base_failures : tuple of exception classes
        Always failed designs (``om.AnalysisError``).
    warn : bool
        Warn about repeated ``doe_points``.

    Attributes
    ----------
    failures : tuple of exception classes
        What marks a design as failed.
    doe_unit : ndarray (n, dim)
        The initial designs on the unit cube.
    given_ref : ndarray or None
        The given reference point, model units.
    """

    def __init__(self, layout, options, base_failures=(), warn=True):
        where = layout.where
        failures = options["failure_exceptions"]
        if not all(isinstance(c, type) and issubclass(c, BaseException) for c in failures):
            raise ValueError(f"{where}: failure_exceptions must hold exception classes "
                             f"(subclasses of BaseException); got {failures!r}")
        self.failures = (*base_failures, *failures)
        if options["max_infill"] < 1:
            raise ValueError(f"{where}: max_infill (the infill budget) must be >= 1; "
                             f"got {options['max_infill']} (for a DoE alone use om.DOEDriver)")
        dim = layout.dim
        n_initial = options["n_initial"] if options["n_initial"] is not None else 11 * dim - 5
        self.doe_unit = layout.initial_designs(options["doe_points"], n_initial,
                                               options["seed"], warn=warn)
        needed = POLY[options["poly"]](dim) + 1
        if len(self.doe_unit) < needed:
            raise ValueError(f"{where}: the {options['poly']} Kriging trend in {dim} "
                             f"dimensions needs at least {needed} initial designs; got "
                             f"{len(self.doe_unit)} (n_initial or doe_points)")
        self.given_ref = layout.reference_point(options["ref_point"])
