"""Multi-objective Bayesian optimization as an OpenMDAO driver.

The outer loop of the co-design method (paper sections II.B and IV.A,
``docs/modelling.md`` section 8), for bounded continuous design variables, two or more
objectives and inequality constraints: a maximin Latin hypercube (or ``doe_points``);
per infill, universal Kriging (SMT) of every response and of the success indicator once
a design failed, a GA (pymoo) maximizing log EHVI plus the log probabilities of
feasibility and success, the Kriging believer for batches; at the end NSGA-II on the
surrogate means predicts the front, ``n_validate`` designs along it are evaluated, and
the surrogates' leave-one-out accuracy is reported (``surrogate_accuracy``).

The driver optimizes OpenMDAO's driver-scaled responses, ``(value + adder) * scaler``
(a negative objective scaler maximizes); constraints keep the feasible set declared in
model units; everything reported is in model units (:mod:`.layout`). Every evaluation is
a recorded driver case and a pair of fsync'ed ledger records: ``restart_from``
continues a crashed run. ``om.AnalysisError``, the ``failure_exceptions`` and
non-finite outputs are failed designs; any other exception stops the run with its
traceback (the ledger keeps every finished evaluation).

The parts: :mod:`.core` (the algorithm as ask and tell, no OpenMDAO: DoE waves, fit
schedule, proposals, believer, validation), :mod:`.layout` (the problem flattened,
options checked), :mod:`.evaluation` (designs on the model, the ledger, warm starts),
:mod:`.infill` (surrogates, acquisition, its maximization), :mod:`.front` (evaluated and
predicted fronts), :mod:`.evaluators` (serial, process pool, MPI). This class is the
adapter: the options, mapping variables, evaluating and recording what the core asks
for, checkpoints and printing.
"""

import dataclasses
import pathlib
import time

import numpy as np
from openmdao.core.driver import Driver
from openmdao.utils.mpi import MPI
from openmdao.utils.om_warnings import DriverWarning, issue_warning
from threadpoolctl import threadpool_limits

from .. import _om_compat as compat
from . import evaluation, evaluators, front
from .core import (
    AcquisitionSettings,
    AllDesignsFailedError,
    BayesianOptimizer,
    FrontSettings,
    MOBOSettings,
    SurrogateSettings,
)
from .infill import accuracy_line
from .layout import ProblemLayout, RunPlan
from .ledger import write_checkpoint

#: the core's settings: the options below take their defaults and ranges from these
_DEFAULT = MOBOSettings()
_SURROGATE, _ACQUISITION, _FRONT = _DEFAULT.surrogate, _DEFAULT.acquisition, _DEFAULT.front


def _core(settings, name):
    """``declare`` keywords of a core setting: its default, and its type and range."""
    field = next(f for f in dataclasses.fields(settings) if f.name == name)
    meta = field.metadata
    if meta["values"] is not None:
        return dict(default=getattr(settings, name), values=list(meta["values"]))
    return dict(default=getattr(settings, name), types=meta["kind"],
                **{k: meta[m] for k, m in (("lower", "low"), ("upper", "high"))
                   if meta[m] is not None})


class MultiObjectiveBayesianDriver(Driver):
    """Multi-objective Bayesian optimization (EHVI x PoF on universal Kriging).

    Options are checked against the problem at ``final_setup`` (a bad one raises
    there, naming it) and again when the run starts.

    Attributes
    ----------
    layout : ProblemLayout
        The problem flattened (from ``final_setup`` on): design slices and bounds,
        ``to_physical``/``to_unit``, objective and constraint rows, scaling.
    pareto : dict
        Feasible non-dominated evaluated designs: ``'X'`` (design variable name ->
        array (n, size), physical units), ``'F'`` (objective name -> array, model
        units), ``'index'`` (evaluation numbers).
    predicted_front : dict
        NSGA-II on the surrogates: ``'X'``, ``'F'`` (predicted means, model units).
    validated_front : dict
        Designs of the predicted front, evaluated: ``'X'``, ``'F'``, ``'success'``,
        ``'feasible'``, ``'index'``.
    ref_point : ndarray
        Hypervolume reference point used (given, or derived from the DoE), model units.
    hv_history : list of float
        Hypervolume of the evaluated feasible front after the DoE and every infill, in
        model units (driver-scaled hypervolume / product of ``|scaler|``).
    timing : list of dict
        Per iteration: seconds spent in ``fit``, ``acquisition``, ``evaluation``.
    evaluations : list of dict
        ``index``, ``phase``, ``x`` (unit cube), ``F`` (model units), ``G`` (g <= 0 in
        model units, ``g = value - upper`` or ``lower - value``), ``success``, ``msg``.
    surrogate_accuracy : dict
        Leave-one-out accuracy on all evaluations, hyperparameters fixed, per
        ``layout.row_names()`` entry and ``'success'`` (the success model, if a design
        failed): ``loo_rmse`` (model units), ``loo_rmse_normalized`` (RMSE / std),
        ``loo_r2``, ``loo_coverage_95``, ``n`` (:meth:`.infill.Surrogates.accuracy`).
    surrogates : Surrogates
        The fitted Kriging models (after the run).
    core : BayesianOptimizer
        The ask/tell algorithm the run drove (:mod:`.core`; its settings are
        :meth:`core_settings`).
    """

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        compat.declare_supports(
            self, optimization=True, inequality_constraints=True, two_sided_constraints=True,
            equality_constraints=False, linear_constraints=True, multiple_objectives=True,
            integer_design_vars=False, gradients=False, active_set=False,
            distributed_design_vars=False)
        self.pareto, self.predicted_front, self.validated_front = {}, {}, {}
        self.ref_point = None
        self.hv_history, self.timing, self.evaluations = [], [], []
        self.surrogate_accuracy = {}
        self.layout = self.surrogates = self.core = None
        self._problem_comm = None
        self._color, self._n_colors = 0, 1
        #: the XDSM block's label and what it returns (uas_codesign_mdao.xdsm)
        self.xdsm_label = "MultiObjectiveBayesianDriver (EHVI x PoF)"
        self.xdsm_returns = "Pareto front"
        # OpenMDAO's convention: printed by `openmdao cite script.py` (print_citations)
        self.cite = ("The method: J. Wauters, T. Lefebvre and G. Crevecoeur, "
                     "Multi-Objective Co-Design for Mission-Specific Development of Unmanned "
                     "Aerial Systems (EHVI times probability of feasibility). "
                     "Multi-objective Bayesian optimization with expected hypervolume "
                     "improvement (Emmerich et al. 2006), universal Kriging by SMT "
                     "(Saves et al. 2024), GA and NSGA-II by pymoo (Blank & Deb 2020).")

    def _declare_options(self):
        declare = self.options.declare
        declare("n_initial", default=None, types=int, allow_none=True, lower=2,
                desc="Size of the maximin Latin hypercube DoE; None: 11 d - 5")
        declare("doe_points", default=None, allow_none=True,
                desc="Initial designs in physical units replacing the LHS: a dict of "
                     "design variable name -> array (n, size), or an array (n, d)")
        declare("max_infill", default=_DEFAULT.max_infill, types=int,
                desc="Number of infill evaluations")
        declare("batch_size", **_core(_DEFAULT, "batch_size"),
                desc="Designs proposed per iteration (Kriging believer beyond the first)")
        declare("seed", **_core(_DEFAULT, "seed"),
                desc="Seed of every random choice (NumPy's range, [0, 2**32 - 1])")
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
        declare("poly", **_core(_SURROGATE, "poly"),
                desc="Kriging trend (SMT poly)")
        declare("corr", **_core(_SURROGATE, "corr"),
                desc="Kriging kernel (SMT corr); 'auto': per response, at every "
                     "likelihood fit, the Matern 5/2 or 3/2 fit of higher leave-one-out "
                     "likelihood (the co-design's: 'matern52')")
        declare("failure_exceptions", default=(), types=(tuple, list), recordable=False,
                desc="Exception classes, besides om.AnalysisError, that mark a design as "
                     "failed (the run goes on); any other exception stops the run")
        declare("n_start", **_core(_SURROGATE, "n_start"),
                desc="Likelihood multistarts of the first full fit of each surrogate")
        declare("refit_every", **_core(_SURROGATE, "refit_every"),
                desc="Re-estimate hyperparameters every this many iterations (one start "
                     "from the previous ones); in between only the posterior is updated")
        declare("multistart_every", **_core(_SURROGATE, "multistart_every"),
                desc="Re-estimate hyperparameters from scratch (n_start starts) every this "
                     "many iterations; 0: only at the first fit")
        declare("hyper_opt", **_core(_SURROGATE, "hyper_opt"),
                desc="SMT likelihood optimizer")
        declare("ga_pop_size", **_core(_ACQUISITION, "ga_pop_size"),
                desc="Acquisition GA population (paper: 1000; see the benchmark)")
        declare("ga_generations", **_core(_ACQUISITION, "ga_generations"),
                desc="Acquisition GA generations (paper: 100; see the benchmark)")
        declare("polish", **_core(_ACQUISITION, "polish"),
                desc="Refine the GA's best design with L-BFGS-B on the acquisition")
        declare("polish_starts", **_core(_ACQUISITION, "polish_starts"),
                desc="L-BFGS-B starts: the GA's best and polish_starts - 1 of the "
                     "best-scoring candidates, spread apart; the best is proposed")
        declare("n_candidates", **_core(_ACQUISITION, "n_candidates"),
                desc="Random candidates whose best seed the GA population")
        declare("front_candidates", **_core(_ACQUISITION, "front_candidates"),
                desc="Candidates near the evaluated front's designs, scored with the "
                     "random ones for the GA's seed (front design + normal step of "
                     "front_sigma per unit-cube coordinate); 0: random candidates only "
                     "(the co-design's)")
        declare("front_sigma", **_core(_ACQUISITION, "front_sigma"),
                desc="Standard deviation (unit cube) of the steps of front_candidates")
        declare("front_pop_size", **_core(_FRONT, "pop_size"),
                desc="NSGA-II population for the predicted front")
        declare("front_generations", **_core(_FRONT, "generations"),
                desc="NSGA-II generations for the predicted front")
        declare("n_validate", **_core(_FRONT, "n_validate"),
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
        self.comm, self._color, self._n_colors = evaluators.split_colours(
            comm, self.options["procs_per_model"], self.msginfo)
        return self.comm

    @property
    def n_colors(self):
        """Model evaluations run at once under MPI: the processes over ``procs_per_model``.

        1 without MPI (and until the problem is set up).
        """
        return self._n_colors

    @property
    def _under_mpi(self):
        return bool(MPI) and self._problem_comm is not None and self._problem_comm.size > 1

    def _setup_recording(self):
        if self._under_mpi:
            for recorder in compat.driver_recorders(self):
                # as DOEDriver's run_parallel: each colour's first process writes its
                # colour's cases (cases.sql_<rank>); one colour: one file, from rank 0
                comm = self.comm if self._n_colors > 1 else self._problem_comm
                recorder.record_on_process = comm.rank == 0
        super()._setup_recording()

    @property
    def _is_root(self):
        return self._problem_comm is None or self._problem_comm.rank == 0

    def _share(self, make):
        """``make()`` on the problem's rank 0, its value (or its exception) everywhere."""
        return evaluators.root_first(self._problem_comm, make)

    # ----------------------------------------------------------------- set-up
    def _setup_driver(self, problem):
        """OpenMDAO's set-up, then the layout and the options checked (at final_setup)."""
        super()._setup_driver(problem)
        self._prepare(problem, warn=False)

    def _prepare(self, problem, warn=True):
        """Build the layout and check the options against it; raise naming the option."""
        self.layout = ProblemLayout(*compat.responses_meta(self), where=self.msginfo)
        self._plan = RunPlan(self.layout, self.options, (compat.AnalysisError,), warn=warn)
        self._carry_defaults = evaluation.warm_start_defaults(
            problem, self.options["warm_start"] or {}, self.msginfo)

    @property
    def budget(self):
        """Total evaluations of a run: initial designs, infills and validations."""
        return len(self._plan.doe_unit) + self.options["max_infill"] + self.options["n_validate"]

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
        prob = compat.problem_of(self)
        self._prepare(prob)  # cheap; the options may have changed since final_setup
        layout, plan = self.layout, self._plan
        self.evaluations, self.hv_history, self.timing = [], [], []
        self.surrogate_accuracy = {}
        path = opts["restart_from"] or opts["ledger_file"] or (
            pathlib.Path(prob.get_outputs_dir(mkdir=True)) / "mobo_ledger.jsonl")
        self.ledger_file = pathlib.Path(path)
        self._checkpoint = self.ledger_file.with_suffix(".checkpoint.json")
        callback = opts["callback"]
        # rank 0 owns the ledger (and every file); the others get what it read
        self._book = evaluation.EvaluationBook.open(
            layout, self.ledger_file, evaluation.ledger_signature(layout, plan, opts),
            opts["restart_from"] is not None, self._checkpoint, self._share, self._is_root,
            warm_start=opts["warm_start"], where=self.msginfo, case_prefix=self._get_name(),
            notify=None if callback is None else (lambda e: callback(self, e)),
            evaluations=self.evaluations)
        self.model_io = evaluation.ModelIO(self, layout, opts["warm_start"],
                                           self._carry_defaults, plan.failures)
        self._evaluator = evaluators.for_driver(self)
        given = None if plan.given_ref is None else layout.scaled_f(plan.given_ref)
        self.core = BayesianOptimizer(
            plan.doe_unit, layout.n_obj, layout.n_con, self.core_settings(), ref_point=given,
            fit_evaluator=self._evaluator, share=self._share, where=self.msginfo)
        self.surrogates = self.core.surrogates
        try:
            # one BLAS thread here as in every worker: a two-thread BLAS rounds the
            # likelihood differently and moves SMT's fitted correlation lengths by 1e-4
            # (measured), so the designs proposed would depend on the number of workers
            with threadpool_limits(1):
                return self._run_loop()
        finally:
            self._evaluator.close()

    def core_settings(self):
        """The options as the ask/tell core's grouped settings (:class:`.core.MOBOSettings`)."""
        o = self.options
        return MOBOSettings(
            max_infill=o["max_infill"], batch_size=o["batch_size"], seed=o["seed"],
            doe_waves=o["doe_waves"] if o["warm_start"] else 1,
            surrogate=SurrogateSettings(
                poly=o["poly"], corr=o["corr"], n_start=o["n_start"],
                refit_every=o["refit_every"], multistart_every=o["multistart_every"],
                hyper_opt=o["hyper_opt"]),
            acquisition=AcquisitionSettings(
                ga_pop_size=o["ga_pop_size"], ga_generations=o["ga_generations"],
                polish=o["polish"], polish_starts=o["polish_starts"],
                n_candidates=o["n_candidates"],
                front_candidates=o["front_candidates"], front_sigma=o["front_sigma"]),
            front=FrontSettings(pop_size=o["front_pop_size"],
                                generations=o["front_generations"],
                                n_validate=o["n_validate"]))

    def _run_loop(self):
        """Evaluate and record what the core asks for, until it is done."""
        opts, layout, plan, core = self.options, self.layout, self._plan, self.core
        t_eval = time.perf_counter()
        while not core.done:
            ask = core.ask()
            if ask.phase != "doe":
                t_eval = time.perf_counter()
            entries = self._evaluate(ask.X, ask.phase, ask.iteration) if len(ask.X) else []
            try:
                done = core.tell(*layout.arrays(entries, scaled=True))
            except AllDesignsFailedError:
                self._stop_if_all_failed()  # the same error, with the first failure's message
                raise
            if done is None:
                continue
            if done.phase == "doe":
                self.ref_point = (plan.given_ref if plan.given_ref is not None
                                  else layout.unscaled_f(core.ref_point))
            self._record_iteration(done, t_eval)
            if done.phase == "doe" and plan.given_ref is not None and \
                    self.hv_history[0] == 0.0:
                issue_warning(
                    "no feasible DoE design dominates ref_point "
                    f"{np.asarray(plan.given_ref).tolist()} (model units): the hypervolume "
                    "is 0 and stays so until a design beats the reference in every "
                    "objective; give one on the worse side of every feasible value of "
                    "interest, or None (the DoE's worst + 10 % of its range)",
                    prefix=self.msginfo, category=DriverWarning)
            if done.phase == "validation":
                self.predicted_front = front.predicted_set(layout, *core.predicted)
                self.validated_front = front.validated_set(layout, entries)
        self.pareto = front.pareto_set(layout, self.evaluations)
        self.surrogate_accuracy = self.surrogates.accuracy(
            *core.data(), layout.row_names(), layout.response_scale())
        for name, metrics in self.surrogate_accuracy.items() if opts["verbose"] else ():
            print(f"[MOBO] {accuracy_line(name, metrics)}", flush=True)
        self._save_checkpoint(core.iteration, final=True)
        return self.pareto["index"].size == 0

    def _stop_if_all_failed(self):
        """Stop with one line when no DoE design succeeded (no surrogate can be fitted)."""
        doe = [e for e in self.evaluations if e.get("phase", "doe") == "doe"]
        if doe and not any(e["success"] for e in doe):
            first = min(doe, key=lambda e: e["index"])
            raise AllDesignsFailedError(
                f"every one of the {len(doe)} DoE designs failed; the first (evaluation "
                f"{first['index']}): {first.get('msg') or 'no message'}; every evaluation is "
                f"in {self.ledger_file}")

    def _evaluate(self, units, phase, iteration):
        return self._book.evaluate(units, phase, iteration, self._evaluator)

    def _record_iteration(self, done, t_eval):
        """Hypervolume (model units) and timing of a completed :class:`.core.Iteration`.

        Then a checkpoint and the report line, but not after the validations.
        """
        self.hv_history.append(done.hypervolume / self.layout.volume_scale())
        self.timing.append(dict(iteration=done.iteration, fit=done.fit,
                                acquisition=done.acquisition,
                                evaluation=time.perf_counter() - t_eval))
        if done.phase == "validation":
            return
        if done.iteration:
            self._save_checkpoint(done.iteration)
        if self.options["verbose"]:
            t = self.timing[-1]
            print(f"[MOBO] iteration {done.iteration:3d}  evaluations "
                  f"{len(self.evaluations):4d}  hypervolume {self.hv_history[-1]:.6g}  "
                  f"fit {t['fit']:.2f} s  acquisition {t['acquisition']:.2f} s  "
                  f"evaluation {t['evaluation']:.2f} s", flush=True)

    def _save_checkpoint(self, iteration, final=False):
        if not self._is_root:
            return
        state = {"iteration": iteration, "final": final, "evaluations": len(self.evaluations),
                 "ref_point": self.ref_point, "hv_history": self.hv_history,
                 "timing": self.timing, "theta": self.surrogates.thetas(),
                 "corr": self.surrogates.kernels_in_use()}
        if final:
            state["surrogate_accuracy"] = self.surrogate_accuracy
        write_checkpoint(self._checkpoint, state)
