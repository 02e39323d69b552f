"""Evaluating designs: the model's side, the ledger, and warm starts between designs.

* :class:`ModelIO`: what an evaluator (:mod:`.evaluators`) does with one design: set it
  and the warm-start inputs on the problem, read back the objectives, constraints and
  warm-start outputs (checking OpenMDAO's driver scaling against the layout's).
* :class:`EvaluationBook`: the run's evaluations in index order. Each design gets its
  ledger ``start`` record before any runs and its ``done`` record as soon as it
  finishes; on a resume the finished ones are read back instead of evaluated. The
  warm start of a design is the nearest successful design finished before its batch
  was proposed, so it depends neither on the number of workers nor on the order in
  which designs finish.
* :func:`ledger_signature`, :func:`warm_start_defaults` (and, from :mod:`.core`,
  :func:`doe_waves` and :class:`AllDesignsFailedError`).
"""

import json
import pathlib

import numpy as np

from .. import _om_compat as compat
from .core import AllDesignsFailedError, doe_waves
from .ledger import Ledger, LedgerError, LedgerView, decode_value, encode_value

__all__ = ["AllDesignsFailedError", "EvaluationBook", "LedgerView", "ModelIO", "doe_waves",
           "ledger_signature", "open_ledger", "read_json", "warm_start_defaults"]

#: driver options that change a run's result: part of the ledger's signature
SIGNATURE_OPTIONS = ("max_infill", "batch_size", "seed", "poly", "corr", "n_start",
                     "refit_every", "multistart_every", "hyper_opt",
                     "ga_pop_size", "ga_generations", "polish",
                     "n_candidates", "front_pop_size", "front_generations", "n_validate")


def read_json(path):
    """The JSON in ``path``, or None if it is missing or unreadable."""
    try:
        return json.loads(pathlib.Path(path).read_text())
    except (OSError, ValueError):
        return None


def ledger_signature(layout, plan, options):
    """What a resumed ledger must have been written with (compared key by key).

    Parameters
    ----------
    layout : ProblemLayout
    plan : RunPlan
        The DoE and the given reference point.
    options : mapping
        The driver's options.
    """
    return {
        **layout.signature(),
        "doe": plan.doe_unit, "ref_point": plan.given_ref,
        # the ledger holds model units; the scaling decides what was optimized (a
        # ledger without it predates honoured scaling and is refused)
        "scaling": {n: [sc, ad] for n, (sc, ad) in layout.scaling.items()},
        **{k: options[k] for k in SIGNATURE_OPTIONS},
        # (only when used: ledgers written before warm starts existed still resume)
        **({k: options[k] for k in ("warm_start", "doe_waves")}
           if options["warm_start"] else {}),
        **({k: options[k] for k in ("front_candidates", "front_sigma")}
           if options["front_candidates"] else {}),
        **({"polish_starts": options["polish_starts"]} if options["polish_starts"] != 1
           else {}),
        **{f"metadata.{k}": v for k, v in (options["ledger_metadata"] or {}).items()},
    }


def open_ledger(path, signature, resume, checkpoint):
    """The run's :class:`.ledger.Ledger` (on one process: it writes the files).

    A new run (not ``resume``) removes the ``checkpoint`` of an earlier run first: it
    would misjudge this run's ledger on a resume.
    """
    if not resume:
        pathlib.Path(checkpoint).unlink(missing_ok=True)
    return Ledger(path, signature, resume=resume)


def warm_start_defaults(problem, pairs, where):
    """The ``warm_start`` inputs' values now (what a design without a source gets).

    Raises ValueError naming the option when a name is not a string or not a variable
    of the model.
    """
    defaults = {}
    if not isinstance(pairs, dict):
        raise ValueError(f"{where}: warm_start must be a dict {{input: output}} or None; "
                         f"got {pairs!r}")
    for inp, out in pairs.items():
        for name, kind in ((inp, "input"), (out, "output")):
            if not isinstance(name, str):
                raise ValueError(f"{where}: warm_start maps input names to output "
                                 f"names; got {name!r}")
            try:
                value = compat.model_value(problem, name)
            except KeyError:
                raise ValueError(f"{where}: warm_start names {name!r}, which is "
                                 f"not a variable of the model ({kind} expected)") from None
            if kind == "input":
                defaults[inp] = value
    return defaults


class ModelIO:
    """One design on the driver's problem: set it, read its responses.

    Parameters
    ----------
    driver : Driver
        Whose problem and ``get_*_values`` are used.
    layout : ProblemLayout
    warm_start : dict or None
        The ``warm_start`` option, ``{input: output}``.
    carry_defaults : dict
        The warm-start inputs' values for a design without a source.
    failures : tuple of exception classes
        What the model may raise for a failed design.
    """

    def __init__(self, driver, layout, warm_start, carry_defaults, failures):
        self.driver = driver
        self.layout = layout
        self.warm_start = warm_start or {}
        self.carry_defaults = carry_defaults
        self.failures = failures

    def set_design(self, x, carry=None):
        """Set the design (physical units) and the warm-start inputs (``carry``)."""
        prob = compat.problem_of(self.driver)
        for name, value in self.layout.design_dict(x).items():
            prob.set_val(name, value, units=self.layout.dv_units[name])
        for name, value in (self.carry_defaults if carry is None else carry).items():
            prob.set_val(name, value)

    def read_responses(self):
        """Objectives F and constraints G (g <= 0) in model units, and a failure message.

        Returns
        -------
        ((ndarray, ndarray, dict), str or None)
            F, G and the warm-start outputs' values; the message when the design
            failed (non-finite values), else None.
        """
        driver = self.driver
        objs = compat.values_of(driver, "objective")
        cons = compat.values_of(driver, "constraint")
        F, G = self.layout.responses(objs, cons)
        problem = None
        if not (np.all(np.isfinite(F)) and np.all(np.isfinite(G))):
            problem = "non-finite objective or constraint values"
        else:
            scaled = {**compat.values_of(driver, "objective", driver_scaling=True),
                      **compat.values_of(driver, "constraint", driver_scaling=True)}
            self.layout.check_scaling({**objs, **cons}, scaled)
        # the warm_start outputs of this design, for the designs proposed after it
        prob = compat.problem_of(driver)
        carry = {out: compat.model_value(prob, out) for out in self.warm_start.values()}
        return (F, G, carry), problem

    def responses_or_nan(self, ok, values):
        """(F, G, carried outputs) of a finished design; NaN and None for a failed one."""
        if ok:
            return values
        return np.full(self.layout.n_obj, np.nan), np.full(self.layout.n_con, np.nan), None


class EvaluationBook:
    """The run's evaluations and their ledger.

    Parameters
    ----------
    layout : ProblemLayout
    ledger : Ledger or LedgerView
        The ledger (rank 0), or what it read (the other MPI processes).
    ledger_file : pathlib.Path
    warm_start : dict or None
        The ``warm_start`` option.
    is_root : bool
        This process writes the ledger and calls ``notify``.
    where : str
        Prefix of messages (the driver's ``msginfo``).
    case_prefix : str
        Recorded case names are ``<case_prefix>_<phase>``.
    notify : callable or None
        Called with every new evaluation (a dict), in index order, on the root.
    evaluations : list or None
        The list to append the evaluations to (the driver's ``evaluations``).

    Attributes
    ----------
    evaluations : list of dict
        ``index``, ``phase``, ``x`` (unit cube), ``F``, ``G`` (model units),
        ``success``, ``msg``, ``resumed``, ``warm_from``, ``carry``.
    """

    def __init__(self, layout, ledger, ledger_file, warm_start=None, is_root=True,
                 where="driver", case_prefix="driver", notify=None, evaluations=None):
        self.layout = layout
        self.ledger = ledger
        self.ledger_file = pathlib.Path(ledger_file)
        self.warm_start = warm_start
        self.is_root = is_root
        self.where = where
        self.case_prefix = case_prefix
        self.notify = notify
        self.evaluations = [] if evaluations is None else evaluations

    @classmethod
    def open(cls, layout, path, signature, resume, checkpoint, share, is_root, **kwargs):
        """The book of a new run, or of a resumed one (its ledger read and checked).

        ``share(make)`` calls ``make`` on the process that owns the files (the root)
        and gives its value, or raises its exception, on every process; the other
        processes keep a :class:`.ledger.LedgerView` of what the root read. ``kwargs``:
        the constructor's other arguments.
        """
        ledger = share(lambda: open_ledger(path, signature, resume, checkpoint))
        if not is_root:
            ledger = LedgerView(ledger.started, ledger.done)
        book = cls(layout, ledger, path, is_root=is_root, **kwargs)
        if resume:
            book.check_resumed(lambda: share(lambda: read_json(checkpoint)))
        return book

    def check_resumed(self, read_checkpoint):
        """A resume must not trust a ledger that was cut short or does not fit.

        ``read_checkpoint()`` gives the checkpoint written beside the ledger (or None).
        """
        where = f"restart_from {str(self.ledger_file)!r}"
        dim, n_obj, n_con = self.layout.dim, self.layout.n_obj, self.layout.n_con
        for index, rec in self.ledger.started.items():
            x = np.asarray(rec["x"], dtype=float)
            if x.shape != (dim,) or not np.all((x >= 0.0) & (x <= 1.0)):
                raise LedgerError(f"{where}: evaluation {index} has no valid design "
                                  f"({dim} values in [0, 1] expected)")
        for index, rec in self.ledger.done.items():
            if len(rec["F"]) != n_obj or len(rec["G"]) != n_con:
                raise LedgerError(f"{where}: evaluation {index} has {len(rec['F'])} "
                                  f"objectives and {len(rec['G'])} constraints; the problem "
                                  f"has {n_obj} and {n_con}")
        state = read_checkpoint()
        if state is not None and state.get("evaluations", 0) > len(self.ledger.done):
            raise LedgerError(f"{where} is truncated: its checkpoint counts "
                              f"{state['evaluations']} finished evaluations, the ledger "
                              f"holds {len(self.ledger.done)} (restore the ledger, or start "
                              "a new run)")

    def warm_source(self, u, before):
        """Index of the nearest successful design among the first ``before``, or None."""
        if not self.warm_start:
            return None
        done = [e for e in self.evaluations[:before]
                if e["success"] and e.get("carry") is not None]
        if not done:
            return None
        dist = np.linalg.norm(np.array([e["x"] for e in done]) - u, axis=1)
        return done[int(np.argmin(dist))]["index"]  # ties: the earliest

    def carry_for(self, source):
        """The warm-start inputs' values from evaluation ``source`` (None: the defaults)."""
        if source is None:
            return None
        outputs = self.evaluations[source]["carry"]
        return {inp: outputs[out] for inp, out in self.warm_start.items()}

    def resumed_carry(self, rec):
        """The carried outputs of a finished design read back from the ledger."""
        if not (self.warm_start and rec["success"]):
            return None
        if "carry" not in rec:
            raise LedgerError(f"restart_from {str(self.ledger_file)!r}: evaluation "
                              f"{rec['index']} has no warm-start values (edited ledger?)")
        return decode_value(rec["carry"])

    def evaluate(self, units, phase, iteration, evaluator):
        """Evaluate designs (unit cube, one per row), or take them from the resumed ledger.

        The designs run concurrently on ``evaluator`` (process pool or MPI colours);
        each gets its ledger ``start`` record before any runs and its ``done`` record as
        soon as it finishes, so a crash loses only the evaluations in flight.

        Returns
        -------
        list of dict
            The new evaluations in the order given (indices consecutive).
        """
        base = len(self.evaluations)
        entries, jobs = [None] * len(units), []
        name = f"{self.case_prefix}_{phase}"
        started, done = self.ledger.started, self.ledger.done
        for k, u in enumerate(units):
            index = base + k
            rec = done.get(index)
            if rec is not None:
                F = np.array([np.nan if v is None else v for v in rec["F"]], dtype=float)
                G = np.array([np.nan if v is None else v for v in rec["G"]], dtype=float)
                u = np.asarray(started[index]["x"], dtype=float)
                entries[k] = dict(index=index, phase=rec["phase"], x=u, F=F, G=G,
                                  success=bool(rec["success"]), msg=rec["msg"], resumed=True,
                                  warm_from=started[index].get("warm_from"),
                                  carry=self.resumed_carry(rec))
                continue
            if index in started:
                # in flight when the previous run stopped: evaluate it again
                u = np.asarray(started[index]["x"], dtype=float)
            # only designs finished before this batch was proposed: the start does not
            # depend on how many ran at once, nor on the order they finished in
            source = self.warm_source(np.asarray(u, float), base)
            entries[k] = dict(index=index, phase=phase, x=np.asarray(u, float),
                              warm_from=source)
            jobs.append((index, self.layout.to_physical(u), name, self.carry_for(source)))
        if self.is_root:
            for index, *_ in jobs:
                if index in started:
                    continue  # in flight at the crash: its start record is there already
                entry = entries[index - base]
                record = {"event": "start", "index": index, "phase": phase,
                          "iteration": iteration, "x": entry["x"]}
                if self.warm_start:
                    record["warm_from"] = entry["warm_from"]
                self.ledger.append(record)
        try:
            for (index, *_), ok, msg, F, G, carry in evaluator.run(jobs):
                if self.is_root:
                    record = {"event": "done", "index": index, "phase": phase,
                              "F": F, "G": G, "success": ok, "msg": msg}
                    if self.warm_start and ok:
                        record["carry"] = encode_value(carry)
                    self.ledger.append(record)
                entries[index - base].update(F=np.asarray(F, float), G=np.asarray(G, float),
                                             success=bool(ok), msg=msg, resumed=False,
                                             carry=carry if ok else None)
        except Exception as exc:
            exc.add_note(
                f"{self.where}: the run stopped: only om.AnalysisError, the "
                "failure_exceptions option's classes and non-finite outputs are failed "
                "designs. The ledger holds every finished evaluation; once the error is "
                f"fixed, restart_from={str(self.ledger_file)!r} continues the run")
            raise
        for entry in entries:
            self.evaluations.append(entry)
            if self.notify is not None and self.is_root:
                self.notify(entry)
        return entries
