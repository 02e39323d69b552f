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

The parts: :mod:`.layout` (the problem flattened, options checked), :mod:`.evaluation`
(designs on the model, the ledger, warm starts), :mod:`.infill` (surrogates,
acquisition, its maximization), :mod:`.front` (evaluated and predicted fronts),
:mod:`.evaluators` (serial, process pool, MPI). This class: the options, the loop and
the glue.
"""

import pathlib
import time

import numpy as np
from openmdao.core.driver import Driver
from openmdao.utils.mpi import MPI
from openmdao.utils.om_warnings import DriverWarning, issue_warning
from threadpoolctl import threadpool_limits

from .. import _om_compat as compat
from . import evaluation, evaluators, front
from .infill import Surrogates, accuracy_line, kriging_believer
from .layout import ProblemLayout, RunPlan
from .ledger import write_checkpoint
from .surrogate import CORR, POLY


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
        self.layout = self.surrogates = None
        self._problem_comm = None
        self._color, self._n_colors = 0, 1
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
        declare("max_infill", default=100, types=int, desc="Number of infill evaluations")
        declare("batch_size", default=1, types=int, lower=1,
                desc="Designs proposed per iteration (Kriging believer beyond the first)")
        declare("seed", default=0, types=int, lower=0, upper=2**32 - 1,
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
        declare("poly", default="linear", values=list(POLY),
                desc="Kriging trend (SMT poly)")
        declare("corr", default="auto", values=list(CORR) + ["auto"],
                desc="Kriging kernel (SMT corr); 'auto': per response, at every "
                     "likelihood fit, the Matern 5/2 or 3/2 fit of higher leave-one-out "
                     "likelihood (the co-design's: 'matern52')")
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
        declare("front_candidates", default=500, types=int, lower=0,
                desc="Candidates near the evaluated front's designs, scored with the "
                     "random ones for the GA's seed (front design + normal step of "
                     "front_sigma per unit-cube coordinate); 0: random candidates only "
                     "(the co-design's)")
        declare("front_sigma", default=0.05, types=float, lower=1e-6, upper=1.0,
                desc="Standard deviation (unit cube) of the steps of front_candidates")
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
        self.surrogates = Surrogates.from_options(layout.n_obj + layout.n_con, opts)
        self._evaluator = evaluators.for_driver(self)
        try:
            # one BLAS thread here as in every worker: a two-thread BLAS rounds the
            # likelihood differently and moves SMT's fitted correlation lengths by 1e-4
            # (measured), so the designs proposed would depend on the number of workers
            with threadpool_limits(1):
                return self._run_loop()
        finally:
            self._evaluator.close()

    def _run_loop(self):
        opts, layout, plan = self.options, self.layout, self._plan
        t0 = time.perf_counter()
        waves = opts["doe_waves"] if opts["warm_start"] else 1
        for wave in evaluation.doe_waves(len(plan.doe_unit), waves):
            self._evaluate(plan.doe_unit[wave], "doe", 0)
        self._stop_if_all_failed()
        if plan.given_ref is not None:
            self._ref_scaled, self.ref_point = layout.scaled_f(plan.given_ref), plan.given_ref
        else:
            self._ref_scaled = front.derive_ref_point(*self._data()[1:], where=self.msginfo)
            self.ref_point = layout.unscaled_f(self._ref_scaled)
        self._record_iteration(0, 0.0, 0.0, t0)
        if plan.given_ref is not None and self.hv_history[0] == 0.0:
            issue_warning(
                f"no feasible DoE design dominates ref_point {np.asarray(plan.given_ref).tolist()}"
                " (model units): the hypervolume is 0 and stays so until a design beats the "
                "reference in every objective; give one on the worse side of every feasible "
                "value of interest, or None (the DoE's worst + 10 % of its range)",
                prefix=self.msginfo, category=DriverWarning)
        remaining, iteration = opts["max_infill"], 0
        while remaining > 0:
            iteration += 1
            q = min(opts["batch_size"], remaining)
            batch, fit_time, acq_time = self._propose(iteration, q)
            t_eval = time.perf_counter()
            self._evaluate(batch, "infill", iteration)
            remaining -= q
            self._record_iteration(iteration, fit_time, acq_time, t_eval)
        self._predict_and_validate(iteration + 1)
        self.pareto = front.pareto_set(layout, self.evaluations)
        self.surrogate_accuracy = self.surrogates.accuracy(
            *self._data(), layout.row_names(), layout.response_scale())
        for name, metrics in self.surrogate_accuracy.items() if opts["verbose"] else ():
            print(f"[MOBO] {accuracy_line(name, metrics)}", flush=True)
        self._save_checkpoint(iteration + 1, final=True)
        return self.pareto["index"].size == 0

    def _stop_if_all_failed(self):
        """Stop with one line when no DoE design succeeded (no surrogate can be fitted)."""
        doe = [e for e in self.evaluations if e.get("phase", "doe") == "doe"]
        if doe and not any(e["success"] for e in doe):
            first = min(doe, key=lambda e: e["index"])
            raise evaluation.AllDesignsFailedError(
                f"every one of the {len(doe)} DoE designs failed; the first (evaluation "
                f"{first['index']}): {first.get('msg') or 'no message'}; every evaluation is "
                f"in {self.ledger_file}")

    def _evaluate(self, units, phase, iteration):
        return self._book.evaluate(units, phase, iteration, self._evaluator)

    def _data(self):
        """X (unit cube), F, G (driver-scaled) and success of every evaluation."""
        return self.layout.arrays(self.evaluations, scaled=True)

    def _record_iteration(self, iteration, fit_time, acq_time, t_eval, report=True):
        """Hypervolume (model units) and timing after an iteration; checkpoint, report."""
        hv = front.front_hypervolume(*self._data()[1:], self._ref_scaled)
        self.hv_history.append(hv / self.layout.volume_scale())
        self.timing.append(dict(iteration=iteration, fit=fit_time, acquisition=acq_time,
                                evaluation=time.perf_counter() - t_eval))
        if iteration and report:
            self._save_checkpoint(iteration)
        if self.options["verbose"] and report:
            t = self.timing[-1]
            print(f"[MOBO] iteration {iteration:3d}  evaluations {len(self.evaluations):4d}  "
                  f"hypervolume {self.hv_history[-1]:.6g}  fit {t['fit']:.2f} s  "
                  f"acquisition {t['acquisition']:.2f} s  evaluation {t['evaluation']:.2f} s",
                  flush=True)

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

    def _fit(self, iteration):
        return self.surrogates.fit(*self._data(), iteration, self._evaluator)

    def _acquire(self, iteration, q, use_success):
        """Maximize the acquisition ``q`` times, Kriging believer between (rank 0)."""
        rng = np.random.default_rng([self.options["seed"], iteration])
        data = self._data()
        idx = front.evaluated_front(*data[1:])
        return kriging_believer(self.surrogates, data, data[1][idx] if idx.size else None, q,
                                use_success, self._ref_scaled, self.layout.n_obj, rng,
                                self.options, data[0][idx] if idx.size else None)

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

    def _predict_and_validate(self, iteration):
        """NSGA-II on the surrogate means; evaluate a spread of the predicted front."""
        use_success = self._fit(0)  # a full refit on all the data, on every rank
        rng = np.random.default_rng([self.options["seed"], iteration])
        self.predicted_front, chosen = self._share(lambda: front.predict_and_choose(
            self.surrogates.predict, self.layout, use_success, self.options,
            int(rng.integers(2 ** 31))))
        t0 = time.perf_counter()
        entries = self._evaluate(chosen, "validation", iteration) if len(chosen) else []
        self.validated_front = front.validated_set(self.layout, entries)
        self._record_iteration(iteration, 0.0, 0.0, t0, report=False)
