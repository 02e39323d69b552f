"""Multi-objective Bayesian optimization as an OpenMDAO driver.

The outer loop of the co-design method (paper sections II.B and IV.A,
``docs/modelling.md`` section 8), usable on any problem with bounded continuous
design variables, two or more objectives and inequality constraints:

1. a maximin Latin hypercube of ``n_initial`` designs (or the user's ``doe_points``);
2. per infill: universal Kriging (SMT; trend ``poly`` and kernel ``corr``, by default
   linear and Matern 5/2) of every objective and constraint, and of the success
   indicator once an evaluation has failed; a genetic
   algorithm (pymoo) maximizes log EHVI (exact, any number of objectives) plus the log
   probabilities of feasibility and of success, or those probabilities alone while no
   feasible design is known; the winner is evaluated;
3. NSGA-II on the surrogate means predicts the front; ``n_validate`` designs spread
   along it are evaluated on the true model.

Scaling is OpenMDAO's: the driver optimizes the driver-scaled responses,
``(value + adder) * scaler`` (from ``scaler``/``adder`` or ``ref``/``ref0``), so a
negative objective scaler maximizes that objective. Constraints keep the feasible set
they declare in model units (``lower <= value <= upper``): the scaled constraint is
``|scaler| * g`` with ``g = value - upper`` or ``lower - value``; a negative scaler,
which reverses the order of OpenMDAO's scaled bounds, does not turn the constraint
around. Everything reported (``pareto``, the fronts, ``evaluations``, ``ref_point``,
``hv_history``, the ledger) is in model units: the objectives' and constraints' own
units, as declared to ``add_objective``/``add_constraint``, before driver scaling.
Design-variable scaling changes nothing here: the driver works on the unit cube of
the design variables' bounds.

Every evaluation is a recorded driver case (``success`` and ``msg`` honest, the case
name says ``doe``, ``infill`` or ``validation``) and a pair of records in an
append-only, fsync'ed ledger; ``restart_from`` continues a crashed run from it. A
design fails (is recorded as failed and the run goes on) when the model raises
``om.AnalysisError`` (OpenMDAO's way to say "no answer here"; a solver that does not
converge with ``err_on_non_converge``, a trajectory that does not converge), an
exception of a class in the option ``failure_exceptions``, or gives a non-finite
objective or constraint. Any other exception (a ``TypeError`` or ``KeyError`` from a
programming error) stops the run with its traceback; the ledger then holds every
finished evaluation, the interrupted ones with a start record only, and
``restart_from`` continues from it once the code is fixed.
"""

import json
import pathlib
import time
import warnings

import numpy as np
from openmdao.core.driver import Driver
from openmdao.utils.mpi import MPI
from scipy.special import log_ndtr
from threadpoolctl import threadpool_limits

from .. import _om_compat as compat
from . import evaluators
from .acquisition import log_ehvi, log_probability_of_feasibility
from .doe import maximin_lhs
from .ledger import Ledger, LedgerError, LedgerView, decode_value, encode_value, write_checkpoint
from .pareto import box_decomposition, hypervolume, non_dominated
from .surrogate import CORR, POLY, KrigingSurrogate, best_fit, fitted, predict_all

PHASES = ("doe", "infill", "validation")


def _read_json(path):
    try:
        return json.loads(pathlib.Path(path).read_text())
    except (OSError, ValueError):
        return None


class MultiObjectiveBayesianDriver(Driver):
    """Multi-objective Bayesian optimization (EHVI x PoF on universal Kriging).

    Results after ``run_driver``:

    Attributes
    ----------
    pareto : dict
        Feasible non-dominated evaluated designs: ``'X'`` (design variable name ->
        array (n, size), physical units), ``'F'`` (objective name -> array, model
        units), ``'index'`` (evaluation numbers).
    predicted_front : dict
        NSGA-II on the surrogates: ``'X'``, ``'F'`` (predicted means, model units).
    validated_front : dict
        The designs chosen from the predicted front, evaluated: ``'X'``, ``'F'``,
        ``'success'``, ``'feasible'``, ``'index'``.
    ref_point : ndarray
        Hypervolume reference point used (given, or derived from the DoE), model units.
    hv_history : list of float
        Hypervolume of the evaluated feasible front after the DoE and every infill, in
        model units (the product of the objectives' units; the driver-scaled
        hypervolume divided by the product of ``|scaler|``).
    timing : list of dict
        Per iteration: seconds spent in ``fit``, ``acquisition``, ``evaluation``.
    evaluations : list of dict
        Every evaluation: ``index``, ``phase``, ``x`` (unit cube), ``F`` (objectives,
        model units), ``G`` (constraints as g <= 0 in model units, ``g = value -
        upper`` or ``lower - value``), ``success``, ``msg``.
    """

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.supports._read_only = False
        self.supports["optimization"] = True
        self.supports["inequality_constraints"] = True
        self.supports["two_sided_constraints"] = True
        self.supports["equality_constraints"] = False
        self.supports["linear_constraints"] = True
        self.supports["multiple_objectives"] = True
        self.supports["integer_design_vars"] = False
        self.supports["gradients"] = False
        self.supports["active_set"] = False
        self.supports["distributed_design_vars"] = False
        self.supports._read_only = True
        self.pareto = {}
        self.predicted_front = {}
        self.validated_front = {}
        self.ref_point = None
        self.hv_history = []
        self.timing = []
        self.evaluations = []
        self._problem_comm = None
        self._color, self._n_colors = 0, 1
        self.cite = ("Multi-objective Bayesian optimization with expected hypervolume "
                     "improvement (Emmerich et al. 2006), universal Kriging by SMT "
                     "(Saves et al. 2024), GA and NSGA-II by pymoo (Blank & Deb 2020).")

    def _declare_options(self):
        declare = self.options.declare
        declare("n_initial", default=None, types=int, allow_none=True, lower=2,
                desc="Size of the maximin Latin hypercube DoE; None: 11 d - 5")
        declare("doe_points", default=None, allow_none=True,
                desc="Initial designs in physical units replacing the LHS: a dict of "
                     "design variable name -> array (n, size), or an array (n, d)")
        declare("max_infill", default=100, types=int, desc="Number of infill evaluations")
        declare("batch_size", default=1, types=int, lower=1,
                desc="Designs proposed per iteration (Kriging believer beyond the first)")
        declare("seed", default=0, types=int, desc="Seed of every random choice")
        declare("workers", default=1, types=int, lower=1,
                desc="Local worker processes (fork) evaluating a batch's designs, the DoE "
                     "and the validations concurrently; ignored under MPI")
        declare("procs_per_model", default=1, types=int, lower=1,
                desc="MPI processes per model (OpenMDAO's convention): the problem's "
                     "processes form colours of this many, each colour evaluates its share "
                     "of every batch; inside a colour the model's ParallelGroups split")
        declare("ref_point", default=None, allow_none=True,
                desc="Hypervolume reference point in model units (the objectives' own "
                     "units, before driver scaling), one value per objective entry, on "
                     "the worse side of the front (below it for a maximized objective); "
                     "None: the DoE's worst value plus 10 % of its range, per objective")
        declare("poly", default="linear", values=list(POLY),
                desc="Kriging trend (SMT poly)")
        declare("corr", default="matern52", values=list(CORR),
                desc="Kriging kernel (SMT corr)")
        declare("failure_exceptions", default=(), types=(tuple, list), recordable=False,
                desc="Exception classes, besides om.AnalysisError, that mark a design as "
                     "failed (the run goes on); any other exception stops the run")
        declare("n_start", default=5, types=int, lower=1,
                desc="Likelihood multistarts of the first full fit of each surrogate")
        declare("refit_every", default=5, types=int, lower=1,
                desc="Re-estimate hyperparameters every this many iterations (one start "
                     "from the previous ones); in between only the posterior is updated")
        declare("multistart_every", default=25, types=int, lower=0,
                desc="Re-estimate hyperparameters from scratch (n_start starts) every this "
                     "many iterations; 0: only at the first fit")
        declare("hyper_opt", default="Cobyla", values=["Cobyla", "TNC"],
                desc="SMT likelihood optimizer")
        declare("acquisition", default="ehvi", values=["ehvi"],
                desc="Acquisition function (exact expected hypervolume improvement)")
        declare("constraint_handling", default="pof", values=["pof"],
                desc="Constraints enter as the probability of feasibility")
        declare("ga_pop_size", default=50, types=int, lower=4,
                desc="Acquisition GA population (paper: 1000; see the benchmark)")
        declare("ga_generations", default=30, types=int, lower=1,
                desc="Acquisition GA generations (paper: 100; see the benchmark)")
        declare("polish", default=True, types=bool,
                desc="Refine the GA's best design with L-BFGS-B on the acquisition")
        declare("n_candidates", default=2000, types=int, lower=1,
                desc="Random candidates whose best seed the GA population")
        declare("front_pop_size", default=100, types=int, lower=4,
                desc="NSGA-II population for the predicted front")
        declare("front_generations", default=100, types=int, lower=1,
                desc="NSGA-II generations for the predicted front")
        declare("n_validate", default=5, types=int, lower=0,
                desc="Designs of the predicted front evaluated on the true model")
        declare("ledger_file", default=None, allow_none=True, types=(str, pathlib.Path),
                desc="Evaluation ledger (JSON lines); None: mobo_ledger.jsonl in the "
                     "problem's outputs directory. A checkpoint is written beside it.")
        declare("restart_from", default=None, allow_none=True, types=(str, pathlib.Path),
                desc="Ledger of a crashed run to continue (same problem and settings)")
        declare("ledger_metadata", default=None, types=dict, allow_none=True,
                desc="JSON-able facts about the model that a resume must match (e.g. a hash "
                     "of the mission); each key enters the ledger's signature as "
                     "'metadata.<key>'")
        declare("warm_start", default=None, types=dict, allow_none=True,
                desc="Warm starts across designs: {input: output} of the model. Before a "
                     "design is evaluated, each input is set to the output's value at the "
                     "nearest (unit cube of the design variables) successful design finished "
                     "before this one was proposed, or back to its value at setup when there "
                     "is none; the values are kept in the ledger, so a resume and any number "
                     "of workers start every design from the same point")
        declare("doe_waves", default=4, types=int, lower=1,
                desc="With warm_start: the DoE is evaluated in this many waves, each as "
                     "large as all before it (4: the first eighth cold, then an eighth, a "
                     "quarter, a half); later waves start from the earlier ones")
        declare("verbose", default=False, types=bool, desc="Print one line per iteration")
        declare("callback", default=None, allow_none=True, recordable=False,
                desc="Called as callback(driver, evaluation) after every evaluation "
                     "(progress displays); evaluation is the dict in driver.evaluations")

    def _get_name(self):
        return "MultiObjectiveBayesian"

    def _get_recorder_metadata(self, case_name):
        return compat.recorder_metadata(self, case_name)

    # -------------------------------------------------------------------- MPI
    def _setup_comm(self, comm):
        """Split the problem's processes into colours of ``procs_per_model``."""
        self._problem_comm = comm
        self.comm = comm
        if not MPI or comm.size == 1:
            return comm
        ppm = self.options["procs_per_model"]
        if comm.size % ppm:
            raise RuntimeError(f"{self.msginfo}: {comm.size} MPI processes cannot be split "
                               f"into models of procs_per_model={ppm}; use a multiple of "
                               f"{ppm} processes or another procs_per_model")
        self._n_colors = comm.size // ppm
        self._color = comm.rank % self._n_colors
        self.comm = comm.Split(self._color)
        return self.comm

    @property
    def _under_mpi(self):
        return bool(MPI) and self._problem_comm is not None and self._problem_comm.size > 1

    def _setup_recording(self):
        if self._under_mpi:
            for recorder in self._rec_mgr:
                # as DOEDriver's run_parallel: each colour's first process writes its
                # colour's cases (cases.sql_<rank>); one colour: one file, from rank 0
                if self._n_colors > 1:
                    recorder.record_on_process = self.comm.rank == 0
                else:
                    recorder.record_on_process = self._problem_comm.rank == 0
        super()._setup_recording()

    @property
    def _is_root(self):
        return self._problem_comm is None or self._problem_comm.rank == 0

    def _share(self, make):
        """``make()`` on the problem's rank 0, its value (or its exception) everywhere."""
        return evaluators.root_first(self._problem_comm, make)

    # ----------------------------------------------------------------- set-up
    def _layout(self):
        """Flatten design variables, objectives and constraints; validate them."""
        dvs, objs, cons = compat.responses_meta(self)
        if not dvs:
            raise RuntimeError(f"{self.msginfo}: the problem has no design variables")
        lower, upper, self._dv_slices = [], [], {}
        start = 0
        for name, meta in dvs.items():
            size = int(meta["size"])
            lo = np.broadcast_to(np.asarray(meta["lower"], float), (size,))
            hi = np.broadcast_to(np.asarray(meta["upper"], float), (size,))
            bad = ~(np.isfinite(lo) & np.isfinite(hi)) | (np.abs(lo) >= 1e29) | (
                np.abs(hi) >= 1e29)
            if np.any(bad):
                raise ValueError(f"{self.msginfo}: design variable {name!r} needs finite lower "
                                 f"and upper bounds; got lower={meta['lower']}, "
                                 f"upper={meta['upper']}")
            if np.any(hi <= lo):
                raise ValueError(f"{self.msginfo}: design variable {name!r} needs lower < "
                                 f"upper; got {lo} and {hi}")
            lower.append(lo)
            upper.append(hi)
            self._dv_slices[name] = slice(start, start + size)
            start += size
        self._lower, self._upper = np.concatenate(lower), np.concatenate(upper)
        self._dv_units = {name: meta["units"] for name, meta in dvs.items()}
        self._obj_slices, start = {}, 0
        self._scaling = {}  # response name -> (scaler, adder), arrays of its size
        for name, meta in objs.items():
            self._obj_slices[name] = slice(start, start + int(meta["size"]))
            start += int(meta["size"])
            self._scaling[name] = self._scaler_adder("objective", name, meta)
        if start < 2:
            raise ValueError(f"{self.msginfo}: needs two or more objectives; got "
                             f"{list(objs) or 'none'}")
        self._n_obj = start
        self._obj_scaler = np.concatenate([self._scaling[n][0] for n in objs])
        self._obj_adder = np.concatenate([self._scaling[n][1] for n in objs])
        # constraints as rows g <= 0: (name, sign, bound) per side
        self._con_rows = []
        for name, meta in cons.items():
            if meta.get("equals") is not None:
                raise ValueError(f"{self.msginfo}: equality constraint {name!r} is not "
                                 "supported (use two inequalities, or eliminate it)")
            size = int(meta["size"])
            self._scaling[name] = self._scaler_adder("constraint", name, meta)
            for sign, key in ((1.0, "upper"), (-1.0, "lower")):
                bound = meta.get(key)
                if bound is None:
                    continue
                bound = np.broadcast_to(np.asarray(bound, float), (size,))
                if np.all(np.abs(bound) >= 1e29):
                    continue
                self._con_rows.append((name, sign, bound.copy()))
        self._n_con = sum(b.size for _, _, b in self._con_rows)
        # the scaled constraint |scaler| g keeps the declared side (a negative scaler
        # reverses OpenMDAO's scaled bounds, not the constraint)
        self._con_scale = np.concatenate(
            [np.abs(self._scaling[n][0]) for n, _, _ in self._con_rows] or [np.zeros(0)])
        failures = self.options["failure_exceptions"]
        if not all(isinstance(c, type) and issubclass(c, BaseException) for c in failures):
            raise ValueError(f"{self.msginfo}: failure_exceptions must hold exception "
                             f"classes; got {failures!r}")
        self._failures = (compat.AnalysisError, *failures)
        opts = self.options
        dim = self._lower.size
        n_initial = opts["n_initial"] if opts["n_initial"] is not None else 11 * dim - 5
        if opts["max_infill"] < 1:
            raise ValueError(f"{self.msginfo}: max_infill (the infill budget) must be >= 1; "
                             f"got {opts['max_infill']} (for a DoE alone use om.DOEDriver)")
        self._doe_unit = self._initial_designs(n_initial)
        needed = POLY[opts["poly"]](dim) + 1
        if len(self._doe_unit) < needed:
            raise ValueError(f"{self.msginfo}: the {opts['poly']} Kriging trend in {dim} "
                             f"dimensions needs at least {needed} initial designs; got "
                             f"{len(self._doe_unit)} (n_initial or doe_points)")
        ref = opts["ref_point"]
        if ref is not None:
            ref = np.asarray(ref, dtype=float).ravel()
            if ref.size != self._n_obj or not np.all(np.isfinite(ref)):
                raise ValueError(f"{self.msginfo}: ref_point needs {self._n_obj} finite values "
                                 f"(one per objective entry); got {opts['ref_point']!r}")
        self._given_ref = ref  # model units
        self._carry_defaults = self._check_warm_start()

    def _check_warm_start(self):
        """The warm_start inputs' values at setup (what a design without a source gets)."""
        pairs = self.options["warm_start"] or {}
        prob = compat.problem_of(self)
        defaults = {}
        for inp, out in pairs.items():
            for name, kind in ((inp, "input"), (out, "output")):
                if not isinstance(name, str):
                    raise ValueError(f"{self.msginfo}: warm_start maps input names to output "
                                     f"names; got {name!r}")
                try:
                    value = compat.model_value(prob, name)
                except KeyError:
                    raise ValueError(f"{self.msginfo}: warm_start names {name!r}, which is "
                                     f"not a variable of the model ({kind} expected)") from None
                if kind == "input":
                    defaults[inp] = value
        return defaults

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
        if not np.all(np.isfinite(scaler) & (scaler != 0.0)) or not np.all(np.isfinite(adder)):
            raise ValueError(f"{self.msginfo}: {kind} {name!r} needs a finite, non-zero "
                             f"scaler and a finite adder (ref != ref0); got scaler "
                             f"{scaler}, adder {adder}")
        return scaler, adder

    def _initial_designs(self, n_initial):
        points = self.options["doe_points"]
        dim = self._lower.size
        if points is None:
            return maximin_lhs(n_initial, dim, self.options["seed"])
        if isinstance(points, dict):
            missing = set(self._dv_slices) - set(points)
            if missing:
                raise ValueError(f"{self.msginfo}: doe_points lacks {sorted(missing)}")
            cols = [np.asarray(points[name], float).reshape(len(points[name]), -1)
                    for name in self._dv_slices]
            X = np.hstack(cols)
        else:
            X = np.atleast_2d(np.asarray(points, dtype=float))
        if X.ndim != 2 or X.shape[1] != dim or X.shape[0] < 2:
            raise ValueError(f"{self.msginfo}: doe_points must hold at least 2 designs of "
                             f"{dim} values; got shape {X.shape}")
        U = (X - self._lower) / (self._upper - self._lower)
        if np.any(U < -1e-12) or np.any(U > 1 + 1e-12):
            raise ValueError(f"{self.msginfo}: doe_points lie outside the design variable "
                             "bounds")
        close = np.argwhere(np.triu(np.max(np.abs(U[:, None] - U[None]), axis=2) <= 1e-9, 1))
        if close.size:
            # harmless to the surrogates (SMT's nugget; measured down to exact duplicates)
            # but likely a mistake, and an evaluation spent twice
            pairs = ", ".join(f"{i} and {j}" for i, j in close[:5])
            warnings.warn(f"{self.msginfo}: doe_points rows {pairs}"
                          f"{' ...' if len(close) > 5 else ''} are the same design (within "
                          "1e-9 of the bounds' range); each is evaluated", UserWarning,
                          stacklevel=2)
        return np.clip(U, 0.0, 1.0)

    def _signature(self):
        opts = self.options
        keys = ("max_infill", "batch_size", "seed", "poly", "corr", "n_start", "refit_every",
                "multistart_every",
                "hyper_opt", "acquisition", "constraint_handling", "ga_pop_size",
                "ga_generations", "polish", "n_candidates", "front_pop_size", "front_generations",
                "n_validate")
        return {
            "design_vars": {n: [s.start, s.stop] for n, s in self._dv_slices.items()},
            "lower": self._lower, "upper": self._upper,
            "objectives": {n: [s.start, s.stop] for n, s in self._obj_slices.items()},
            "constraints": [[n, sgn, b] for n, sgn, b in self._con_rows],
            "doe": self._doe_unit, "ref_point": self._given_ref,
            # the ledger holds model units; the scaling decides what was optimized (a
            # ledger without it predates honoured scaling and is refused)
            "scaling": {n: [sc, ad] for n, (sc, ad) in self._scaling.items()},
            **{k: opts[k] for k in keys},
            # (only when used: ledgers written before warm starts existed still resume)
            **({k: opts[k] for k in ("warm_start", "doe_waves")} if opts["warm_start"] else {}),
            **{f"metadata.{k}": v for k, v in (opts["ledger_metadata"] or {}).items()},
        }

    # ------------------------------------------------------------- evaluation
    def _to_physical(self, u):
        return self._lower + np.asarray(u) * (self._upper - self._lower)

    def _design_dict(self, x):
        return {name: x[s] for name, s in self._dv_slices.items()}

    def _check_resumed_ledger(self):
        """A resume must not trust a ledger that was cut short or does not fit."""
        where = f"restart_from {str(self.ledger_file)!r}"
        dim = self._lower.size
        for index, rec in self._ledger.started.items():
            x = np.asarray(rec["x"], dtype=float)
            if x.shape != (dim,) or not np.all((x >= 0.0) & (x <= 1.0)):
                raise LedgerError(f"{where}: evaluation {index} has no valid design "
                                  f"({dim} values in [0, 1] expected)")
        for index, rec in self._ledger.done.items():
            if len(rec["F"]) != self._n_obj or len(rec["G"]) != self._n_con:
                raise LedgerError(f"{where}: evaluation {index} has {len(rec['F'])} "
                                  f"objectives and {len(rec['G'])} constraints; the problem "
                                  f"has {self._n_obj} and {self._n_con}")
        state = self._share(lambda: _read_json(self._checkpoint))
        if state is not None and state.get("evaluations", 0) > len(self._ledger.done):
            raise LedgerError(f"{where} is truncated: its checkpoint counts "
                              f"{state['evaluations']} finished evaluations, the ledger "
                              f"holds {len(self._ledger.done)} (restore the ledger, or start "
                              "a new run)")

    def _set_design(self, x, carry=None):
        """Set the design (physical units) and the warm_start inputs (``carry``)."""
        prob = compat.problem_of(self)
        for name, value in self._design_dict(x).items():
            prob.set_val(name, value, units=self._dv_units[name])
        for name, value in (self._carry_defaults if carry is None else carry).items():
            prob.set_val(name, value)

    def _responses_or_nan(self, ok, values):
        """(F, G, carried outputs) of a finished design; NaN and None for a failed one."""
        if ok:
            return values
        return np.full(self._n_obj, np.nan), np.full(self._n_con, np.nan), None

    def _warm_source(self, u, before):
        """Index of the nearest successful design among the first ``before``, or None."""
        if not self.options["warm_start"]:
            return None
        done = [e for e in self.evaluations[:before]
                if e["success"] and e.get("carry") is not None]
        if not done:
            return None
        dist = np.linalg.norm(np.array([e["x"] for e in done]) - u, axis=1)
        return done[int(np.argmin(dist))]["index"]  # ties: the earliest

    def _carry_for(self, source):
        """The warm_start inputs' values from evaluation ``source`` (None: the defaults)."""
        if source is None:
            return None
        outputs = self.evaluations[source]["carry"]
        return {inp: outputs[out] for inp, out in self.options["warm_start"].items()}

    def _evaluate(self, units, phase, iteration):
        """Evaluate designs (unit cube, one per row), or take them from the resumed ledger.

        The designs run concurrently on the evaluator (process pool or MPI colours);
        each gets its ledger ``start`` record before any runs and its ``done`` record as
        soon as it finishes, so a crash loses only the evaluations in flight. Returns
        the entries in the order given (indices consecutive).
        """
        base = len(self.evaluations)
        entries, jobs = [None] * len(units), []
        name = f"{self._get_name()}_{phase}"
        for k, u in enumerate(units):
            index = base + k
            rec = self._ledger.done.get(index)
            if rec is not None:
                F = np.array([np.nan if v is None else v for v in rec["F"]], dtype=float)
                G = np.array([np.nan if v is None else v for v in rec["G"]], dtype=float)
                u = np.asarray(self._ledger.started[index]["x"], dtype=float)
                entries[k] = dict(index=index, phase=rec["phase"], x=u, F=F, G=G,
                                  success=bool(rec["success"]), msg=rec["msg"], resumed=True,
                                  warm_from=self._ledger.started[index].get("warm_from"),
                                  carry=self._resumed_carry(rec))
                continue
            started = self._ledger.started.get(index)
            if started is not None:
                # in flight when the previous run stopped: evaluate it again
                u = np.asarray(started["x"], dtype=float)
            # only designs finished before this batch was proposed: the start does not
            # depend on how many ran at once, nor on the order they finished in
            source = self._warm_source(np.asarray(u, float), base)
            entries[k] = dict(index=index, phase=phase, x=np.asarray(u, float),
                              warm_from=source)
            jobs.append((index, self._to_physical(u), name, self._carry_for(source)))
        if self._is_root:
            for index, *_ in jobs:
                if index in self._ledger.started:
                    continue  # in flight at the crash: its start record is there already
                entry = entries[index - base]
                record = {"event": "start", "index": index, "phase": phase,
                          "iteration": iteration, "x": entry["x"]}
                if self.options["warm_start"]:
                    record["warm_from"] = entry["warm_from"]
                self._ledger.append(record)
        try:
            for (index, *_), ok, msg, F, G, carry in self._evaluator.run(jobs):
                if self._is_root:
                    record = {"event": "done", "index": index, "phase": phase,
                              "F": F, "G": G, "success": ok, "msg": msg}
                    if self.options["warm_start"] and ok:
                        record["carry"] = encode_value(carry)
                    self._ledger.append(record)
                entries[index - base].update(F=np.asarray(F, float), G=np.asarray(G, float),
                                             success=bool(ok), msg=msg, resumed=False,
                                             carry=carry if ok else None)
        except Exception as exc:
            exc.add_note(
                f"{self.msginfo}: the run stopped: only om.AnalysisError, the "
                "failure_exceptions option's classes and non-finite outputs are failed "
                "designs. The ledger holds every finished evaluation; once the error is "
                f"fixed, restart_from={str(self.ledger_file)!r} continues the run")
            raise
        for entry in entries:
            self.evaluations.append(entry)
            self._notify(entry)
        return entries

    def _resumed_carry(self, rec):
        """The carried outputs of a finished design read back from the ledger."""
        if not (self.options["warm_start"] and rec["success"]):
            return None
        if "carry" not in rec:
            raise LedgerError(f"restart_from {str(self.ledger_file)!r}: evaluation "
                              f"{rec['index']} has no warm-start values (edited ledger?)")
        return decode_value(rec["carry"])

    def _doe_waves(self):
        """Slices of the DoE evaluated one after the other (see ``doe_waves``)."""
        n = len(self._doe_unit)
        waves = self.options["doe_waves"] if self.options["warm_start"] else 1
        # each wave as large as all before it: ends n/8, n/4, n/2, n for 4
        ends = sorted({max(1, int(np.ceil(n / 2 ** (waves - 1 - w)))) for w in range(waves)})
        starts = [0] + ends[:-1]
        return [slice(a, b) for a, b in zip(starts, ends)]

    def _notify(self, entry):
        if self.options["callback"] is not None and self._is_root:
            self.options["callback"](self, entry)

    @property
    def budget(self):
        """Total evaluations of a run: initial designs, infills and validations."""
        return len(self._doe_unit) + self.options["max_infill"] + self.options["n_validate"]

    def _read_responses(self):
        """Objectives F and constraints G (g <= 0) in model units, and a failure message."""
        F = np.full(self._n_obj, np.nan)
        G = np.full(self._n_con, np.nan)
        objs = compat.values_of(self, "objective")
        for name, s in self._obj_slices.items():
            F[s] = objs[name]
        cons = compat.values_of(self, "constraint")
        row = 0
        for name, sign, bound in self._con_rows:
            G[row:row + bound.size] = sign * (cons[name] - bound)
            row += bound.size
        problem = None
        if not (np.all(np.isfinite(F)) and np.all(np.isfinite(G))):
            problem = "non-finite objective or constraint values"
        else:
            self._check_scaling({**objs, **cons})
        # the warm_start outputs of this design, for the designs proposed after it
        prob = compat.problem_of(self)
        carry = {out: compat.model_value(prob, out)
                 for out in (self.options["warm_start"] or {}).values()}
        return (F, G, carry), problem

    def _check_scaling(self, values):
        """The driver's scaling must be OpenMDAO's (``get_*_values(driver_scaling=True)``).

        The driver scales model-unit values itself (so that a resumed ledger, which
        holds model units, gives the same numbers bitwise); an autoscaler or a future
        OpenMDAO that scaled otherwise would make it optimize something else silently.
        """
        scaled = {**compat.values_of(self, "objective", driver_scaling=True),
                  **compat.values_of(self, "constraint", driver_scaling=True)}
        for name, (scaler, adder) in self._scaling.items():
            ours = (values[name] + adder) * scaler
            if not np.allclose(ours, scaled[name], rtol=1e-10, atol=1e-300):
                raise RuntimeError(f"{self.msginfo}: the driver-scaled value of {name!r} is "
                                   f"{scaled[name]}, not (value + adder) * scaler = {ours} "
                                   "(an autoscaler? this driver supports only the scaling "
                                   "declared with add_objective/add_constraint)")

    def _scaled(self, F, G):
        """Model-unit (F, G) rows to what the driver optimizes (driver-scaled)."""
        return (F + self._obj_adder) * self._obj_scaler, G * self._con_scale

    def _unscaled_f(self, Fs):
        """Driver-scaled objectives (rows) back to model units."""
        return Fs / self._obj_scaler - self._obj_adder

    def _volume_scale(self):
        """Driver-scaled hypervolume per model-unit hypervolume."""
        return float(np.prod(np.abs(self._obj_scaler)))

    # ---------------------------------------------------------------- helpers
    def _arrays(self, evaluations=None, scaled=False):
        """Designs (unit cube), F, G (model units, or driver-scaled) and success flags."""
        ev = self.evaluations if evaluations is None else evaluations
        X = np.array([e["x"] for e in ev]).reshape(len(ev), -1)
        F = np.array([e["F"] for e in ev], dtype=float).reshape(len(ev), self._n_obj)
        G = np.array([e["G"] for e in ev], dtype=float).reshape(len(ev), self._n_con)
        ok = np.array([e["success"] for e in ev], dtype=bool)
        if scaled:
            F, G = self._scaled(F, G)
        return X, F, G, ok

    def _feasible(self, G, ok):
        return ok & np.all(np.nan_to_num(G, nan=1.0) <= 0.0, axis=1)

    def _front(self):
        """Indices of the feasible evaluations non-dominated in what is optimized."""
        X, F, G, ok = self._arrays(scaled=True)
        feas = np.flatnonzero(self._feasible(G, ok))
        return feas[non_dominated(F[feas])] if feas.size else feas

    def _hv(self):
        """Hypervolume of the evaluated front, in model units."""
        idx = self._front()
        _, F, _, _ = self._arrays(scaled=True)
        if not idx.size:
            return 0.0
        return hypervolume(F[idx], self._ref_scaled) / self._volume_scale()

    def _derive_ref_point(self):
        """Reference point, driver-scaled: the given one, or the DoE's worst + 10 %.

        Worst and range are per objective over the feasible DoE designs (the successful
        ones if none is feasible), in what is optimized (a maximized objective's worst
        is its smallest model value).
        """
        if self._given_ref is not None:
            return (self._given_ref + self._obj_adder) * self._obj_scaler
        _, F, G, ok = self._arrays(scaled=True)
        good = ok if not np.any(self._feasible(G, ok)) else self._feasible(G, ok)
        if not np.any(good):
            good = ok
        if not np.any(good):
            raise RuntimeError(f"{self.msginfo}: every DoE evaluation failed; no reference "
                               "point can be derived (give ref_point, or check the model)")
        worst, best = F[good].max(axis=0), F[good].min(axis=0)
        return worst + 0.1 * np.maximum(worst - best, 1e-12)

    # -------------------------------------------------------------- surrogates
    def _fit(self, iteration, data=None):
        """Fit (or update) every surrogate; returns whether the success model is used.

        The likelihood fits (``full``; by default every ``refit_every`` iterations, and
        the first) are independent per surrogate: they run on the evaluator's
        processes (pool workers, or every MPI process, which is why the driver calls
        this on every rank); posterior-only updates run here. ``data`` (the Kriging
        believer's fantasies) never re-estimates hyperparameters.
        """
        X, F, G, ok = self._arrays(scaled=True) if data is None else data
        full = data is None and iteration % self.options["refit_every"] == 0
        models = self._models
        every = self.options["multistart_every"]
        if data is None and every and iteration > 0 and iteration % every == 0:
            for model in models + [self._success_model]:
                model.theta = None  # from scratch: SMT's multistart
        Y = np.hstack([F, G])
        if not np.all(ok):
            # failed designs enter every surrogate at the worst value seen, so that
            # EHVI does not extrapolate good objectives into a failing region (the
            # success model below then discounts its border); measured on ZDT1 with
            # 40 % of the domain failing: without it 5 of 12 infills failed
            Y = Y.copy()
            Y[~ok] = np.nanmax(Y[ok], axis=0) if np.any(ok) else 0.0
        jobs = [(j, Y[:, j]) for j in range(Y.shape[1])]
        use_success = not np.all(ok)
        if use_success:
            jobs.append((len(models), ok.astype(float)))
        everyone = models + [self._success_model]
        train = [(j, y) for j, y in jobs if full or everyone[j].theta is None]
        # the believer's updates (data given) run on rank 0 alone: no collective map
        spread = self._evaluator.map if data is None else evaluators.SerialEvaluator.map
        processes = self._evaluator.processes if data is None else 1
        # each surrogate's likelihood starts in as many parts as there are processes
        tasks = [(j, everyone[j], y, part, parts) for j, y in train
                 for parts in [min(processes, everyone[j].n_starts())]
                 for part in range(parts)]
        trained = spread(fitted, [(m, X, y, True, part, parts)
                                  for _, m, y, part, parts in tasks])
        for j, _ in train:
            everyone[j] = best_fit([m for t, m in zip(tasks, trained) if t[0] == j])
        refitted = {j for j, _ in train}
        for j, y in jobs:
            if j not in refitted:
                everyone[j].fit(X, y, full=False)
        self._models, self._success_model = everyone[:-1], everyone[-1]
        return use_success

    def _predict(self, U, use_success):
        models = self._models + ([self._success_model] if use_success else [])
        preds = predict_all(models, U)
        mu = np.column_stack([p[0] for p in preds[:len(self._models)]])
        sd = np.column_stack([p[1] for p in preds[:len(self._models)]])
        log_ok = np.zeros(U.shape[0])
        if use_success:
            m, s = preds[-1]
            log_ok = log_ndtr((m - 0.5) / np.maximum(s, 1e-9))
        return mu, sd, log_ok

    def _acquisition(self, front_F, use_success):
        n_obj = self._n_obj
        if front_F is not None and len(front_F):
            lower, upper = box_decomposition(front_F, self._ref_scaled)
        else:
            lower = upper = None

        def value(U):
            mu, sd, log_ok = self._predict(U, use_success)
            score = log_probability_of_feasibility(mu[:, n_obj:], sd[:, n_obj:]) + log_ok
            if lower is not None:
                score = score + log_ehvi(mu[:, :n_obj], sd[:, :n_obj], lower, upper)
            return score

        return value

    def _maximize(self, value, rng, exclude):
        """GA (pymoo) on the unit cube, seeded by the best random candidates."""
        from pymoo.algorithms.soo.nonconvex.ga import GA
        from pymoo.core.problem import Problem
        from pymoo.optimize import minimize

        dim = self._lower.size
        opts = self.options
        cand = rng.random((opts["n_candidates"], dim))
        scores = value(cand)
        order = np.argsort(-np.nan_to_num(scores, nan=-np.inf))
        pop = cand[order[:opts["ga_pop_size"]]]

        class _Acq(Problem):
            def __init__(self):
                super().__init__(n_var=dim, n_obj=1, xl=0.0, xu=1.0)

            def _evaluate(self, x, out, *args, **kwargs):
                out["F"] = -np.nan_to_num(value(x), nan=-1e300, neginf=-1e300)[:, None]

        res = minimize(_Acq(), GA(pop_size=opts["ga_pop_size"], sampling=pop,
                                  eliminate_duplicates=False),
                       ("n_gen", opts["ga_generations"]), seed=int(rng.integers(2 ** 31)),
                       verbose=False)
        best = np.clip(np.atleast_2d(res.X)[0], 0.0, 1.0)
        if opts["polish"]:
            best = self._polish(value, best)
        # never propose an evaluated design again (a surrogate with zero variance
        # there makes it worthless): fall back to the best distinct candidate
        if exclude.size and np.min(np.linalg.norm(exclude - best, axis=1)) < 1e-9:
            for i in order:
                if np.min(np.linalg.norm(exclude - cand[i], axis=1)) >= 1e-9:
                    return cand[i]
        return best

    @staticmethod
    def _polish(value, u0, step=1e-6):
        """L-BFGS-B on the acquisition from ``u0``; the better of the two.

        The gradient is a central difference (one-sided at the bounds), its 2 d points
        and the centre evaluated in one call: the acquisition is vectorized, so one
        call of 2 d + 1 points costs about what one point does.
        """
        from scipy.optimize import minimize as local

        dim = u0.size
        eye = np.eye(dim)

        def neg_and_grad(u):
            u = np.clip(u, 0.0, 1.0)
            up, down = np.minimum(u + step, 1.0), np.maximum(u - step, 0.0)
            v = value(np.vstack([u, u + eye * (up - u), u - eye * (u - down)]))
            if not np.isfinite(v[0]):
                return 1e300, np.zeros(dim)
            grad = (v[1:dim + 1] - v[dim + 1:]) / (up - down)
            return -v[0], -np.where(np.isfinite(grad), grad, 0.0)

        start = neg_and_grad(u0)[0]
        polished = local(neg_and_grad, u0, jac=True, method="L-BFGS-B",
                         bounds=[(0.0, 1.0)] * dim, options={"maxiter": 50})
        return np.clip(polished.x, 0.0, 1.0) if polished.fun < start else u0

    # -------------------------------------------------------------------- run
    def run(self):
        """Run the DoE, the infill loop and the front validation.

        Returns
        -------
        bool
            Failure flag: True when no feasible design was found.
        """
        self.result.reset()
        self.iter_count = 0
        opts = self.options
        self._layout()
        self.evaluations, self.hv_history, self.timing = [], [], []
        prob = compat.problem_of(self)
        path = opts["restart_from"] or opts["ledger_file"] or (
            pathlib.Path(prob.get_outputs_dir(mkdir=True)) / "mobo_ledger.jsonl")
        self.ledger_file = pathlib.Path(path)
        self._checkpoint = self.ledger_file.with_suffix(".checkpoint.json")
        resume = opts["restart_from"] is not None

        def open_ledger():
            if not resume:
                # an earlier run's checkpoint would misjudge this run's ledger on resume
                self._checkpoint.unlink(missing_ok=True)
            return Ledger(path, self._signature(), resume=resume)

        # rank 0 owns the ledger (and every file); the others get what it read
        ledger = self._share(open_ledger)
        self._ledger = ledger if self._is_root else LedgerView(ledger.started, ledger.done)
        if resume:
            self._check_resumed_ledger()
        seed = opts["seed"]
        n_models = self._n_obj + self._n_con
        self._models = [KrigingSurrogate(opts["n_start"], opts["hyper_opt"], opts["poly"],
                                         opts["corr"], seed=seed + j) for j in range(n_models)]
        self._success_model = KrigingSurrogate(opts["n_start"], opts["hyper_opt"],
                                               opts["poly"], opts["corr"], seed=seed + n_models)
        if self._under_mpi:
            self._evaluator = evaluators.MPIEvaluator(self)
        elif opts["workers"] > 1:
            self._evaluator = evaluators.PoolEvaluator(self, opts["workers"])
        else:
            self._evaluator = evaluators.SerialEvaluator(self)
        try:
            # one BLAS thread here as in every worker: a two-thread BLAS rounds the
            # likelihood differently and moves SMT's fitted correlation lengths by 1e-4
            # (measured), so the designs proposed would depend on the number of workers
            with threadpool_limits(1):
                return self._run_loop(seed)
        finally:
            self._evaluator.close()

    def _run_loop(self, seed):
        opts = self.options
        t0 = time.perf_counter()
        for wave in self._doe_waves():
            self._evaluate(self._doe_unit[wave], "doe", 0)
        self._ref_scaled = self._derive_ref_point()
        self.ref_point = (self._given_ref if self._given_ref is not None
                          else self._unscaled_f(self._ref_scaled))
        self.hv_history.append(self._hv())
        self.timing.append(dict(iteration=0, fit=0.0, acquisition=0.0,
                                evaluation=time.perf_counter() - t0))
        self._report(0)

        remaining, iteration = opts["max_infill"], 0
        while remaining > 0:
            iteration += 1
            q = min(opts["batch_size"], remaining)
            batch, fit_time, acq_time = self._propose(iteration, q)
            t_eval = time.perf_counter()
            self._evaluate(batch, "infill", iteration)
            remaining -= q
            self.hv_history.append(self._hv())
            self.timing.append(dict(iteration=iteration, fit=fit_time, acquisition=acq_time,
                                    evaluation=time.perf_counter() - t_eval))
            self._save_checkpoint(iteration)
            self._report(iteration)

        self._predict_and_validate(iteration + 1)
        self._collect()
        self._save_checkpoint(iteration + 1, final=True)
        return self.pareto["index"].size == 0

    def _propose(self, iteration, q):
        """Fit the surrogates and propose ``q`` designs (unit cube, rows).

        Returns
        -------
        (ndarray, float, float)
            The designs, seconds spent fitting and maximizing the acquisition.
        """
        t_fit = time.perf_counter()
        use_success = self._fit(iteration)  # on every rank: the fits are spread over them
        fit_time = time.perf_counter() - t_fit
        batch, believer_time, acq_time = self._share(
            lambda: self._acquire(iteration, q, use_success))
        return batch, fit_time + believer_time, acq_time

    def _acquire(self, iteration, q, use_success):
        """Maximize the acquisition ``q`` times, Kriging believer between (rank 0)."""
        rng = np.random.default_rng([self.options["seed"], iteration])
        t_acq = time.perf_counter()
        X, F, G, ok = self._arrays(scaled=True)
        batch, fit_time = [], 0.0
        front = self._front()
        front_F = F[front] if front.size else None
        exclude = X.copy()
        for b in range(q):
            if b > 0:
                # Kriging believer: the proposed design's predicted means join the
                # data (hyperparameters kept) before the next proposal
                mu, _, _ = self._predict(batch[-1][None], use_success)
                X = np.vstack([X, batch[-1]])
                F = np.vstack([F, mu[:, :self._n_obj]])
                G = np.vstack([G, mu[:, self._n_obj:]])
                ok = np.append(ok, True)
                t_b = time.perf_counter()
                self._fit(iteration, data=(X, F, G, ok))
                fit_time += time.perf_counter() - t_b
                feas = np.flatnonzero(self._feasible(G, ok))
                front_F = F[feas[non_dominated(F[feas])]] if feas.size else None
            value = self._acquisition(front_F, use_success)
            u = self._maximize(value, rng, exclude)
            exclude = np.vstack([exclude, u])
            batch.append(u)
        acq_time = time.perf_counter() - t_acq - fit_time
        return np.array(batch), fit_time, acq_time

    def _report(self, iteration):
        if self.options["verbose"]:
            t = self.timing[-1]
            print(f"[MOBO] iteration {iteration:3d}  evaluations {len(self.evaluations):4d}  "
                  f"hypervolume {self.hv_history[-1]:.6g}  fit {t['fit']:.2f} s  "
                  f"acquisition {t['acquisition']:.2f} s  evaluation {t['evaluation']:.2f} s",
                  flush=True)

    def _save_checkpoint(self, iteration, final=False):
        if not self._is_root:
            return
        write_checkpoint(self._checkpoint, {
            "iteration": iteration, "final": final, "evaluations": len(self.evaluations),
            "ref_point": self.ref_point, "hv_history": self.hv_history, "timing": self.timing,
            "theta": [m.theta for m in self._models]})

    def _predict_and_validate(self, iteration):
        """NSGA-II on the surrogate means; evaluate a spread of the predicted front."""
        use_success = self._fit(0)  # a full refit on all the data, on every rank
        self.predicted_front, chosen = self._share(
            lambda: self._predict_front(iteration, use_success))
        t0 = time.perf_counter()
        entries = self._evaluate(chosen, "validation", iteration) if len(chosen) else []
        if entries:
            X, F, G, ok = self._arrays(entries)
            self.validated_front = {
                "X": self._split_x(self._to_physical(X)), "F": self._split_f(F),
                "success": ok, "feasible": self._feasible(G, ok),
                "index": np.array([e["index"] for e in entries])}
        else:
            self.validated_front = {"X": {}, "F": {}, "success": np.zeros(0, bool),
                                    "feasible": np.zeros(0, bool), "index": np.zeros(0, int)}
        self.hv_history.append(self._hv())
        self.timing.append(dict(iteration=iteration, fit=0.0, acquisition=0.0,
                                evaluation=time.perf_counter() - t0))

    def _predict_front(self, iteration, use_success):
        """NSGA-II on the surrogate means: the predicted front and the designs to validate."""
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.problem import Problem
        from pymoo.optimize import minimize

        opts = self.options
        n_obj, n_con = self._n_obj, self._n_con
        dim = self._lower.size
        driver = self

        class _Means(Problem):
            def __init__(self):
                super().__init__(n_var=dim, n_obj=n_obj, n_ieq_constr=n_con + use_success,
                                 xl=0.0, xu=1.0)

            def _evaluate(self, x, out, *args, **kwargs):
                mu, _, log_ok = driver._predict(x, use_success)
                out["F"] = mu[:, :n_obj]
                cons = [mu[:, n_obj:]]
                if use_success:
                    cons.append((np.log(0.5) - log_ok)[:, None])
                out["G"] = np.hstack(cons) if n_con + use_success else np.zeros((len(x), 0))

        rng = np.random.default_rng([opts["seed"], iteration])
        res = minimize(_Means(), NSGA2(pop_size=opts["front_pop_size"]),
                       ("n_gen", opts["front_generations"]), seed=int(rng.integers(2 ** 31)),
                       verbose=False)
        if res.X is None:
            return {"X": {}, "F": {}}, np.zeros((0, dim))
        U = np.atleast_2d(res.X)
        Fp = np.atleast_2d(res.F)
        order = np.argsort(Fp[:, 0])
        U, Fp = U[order], Fp[order]
        predicted = {"X": self._split_x(self._to_physical(U)),
                     "F": self._split_f(self._unscaled_f(Fp)), "unit": U}
        n = min(opts["n_validate"], len(U))
        pick = np.unique(np.round(np.linspace(0, len(U) - 1, n)).astype(int)) if n else []
        return predicted, U[pick]

    def _split_x(self, X):
        return {name: X[:, s] for name, s in self._dv_slices.items()}

    def _split_f(self, F):
        return {name: F[:, s] for name, s in self._obj_slices.items()}

    def _collect(self):
        X, F, _, _ = self._arrays()
        idx = self._front()
        idx = idx[np.argsort(self._arrays(scaled=True)[1][idx, 0])] if idx.size else idx
        self.pareto = {"X": self._split_x(self._to_physical(X[idx])),
                       "F": self._split_f(F[idx]), "index": idx}
