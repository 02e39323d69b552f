"""Multi-objective Bayesian optimization as ask and tell, on the unit cube (no OpenMDAO).

:class:`BayesianOptimizer` is the algorithm of
:class:`~.mobo_driver.MultiObjectiveBayesianDriver` without a model, a ledger or a
recorder: ``ask()`` proposes designs (the DoE in waves, then per iteration a batch of
infills maximizing EHVI times the probabilities of feasibility and success with the
Kriging believer between, at the end a spread of the surrogates' predicted front to
validate) and ``tell(X, F, G, ok)`` gives it what they evaluated to. Objectives are
minimized; constraints are ``g <= 0``; failed designs have ``ok`` False. Everything is
deterministic given the seed, so a run is rebuilt by asking again and telling the
recorded results (what the driver's resume does with its ledger): the same asks come
back, bitwise.

Settings are grouped by concern: :class:`SurrogateSettings`,
:class:`AcquisitionSettings`, :class:`FrontSettings` in :class:`MOBOSettings`.

Example
-------
>>> opt = BayesianOptimizer(doe, n_obj=2, n_con=0, settings=MOBOSettings(max_infill=20))
>>> while not opt.done:
...     ask = opt.ask()
...     F, G, ok = my_model(ask.X)
...     opt.tell(ask.X, F, G, ok)
"""

import dataclasses
import math
import time

import numpy as np
from threadpoolctl import threadpool_limits

from . import front
from .infill import Surrogates, kriging_believer
from .surrogate import CORR, POLY

__all__ = ["AcquisitionSettings", "AllDesignsFailedError", "Ask", "BayesianOptimizer",
           "FrontSettings", "Iteration", "MOBOSettings", "SerialFits", "SurrogateSettings",
           "doe_waves"]


class AllDesignsFailedError(RuntimeError):
    """Every design of the initial DoE failed: there is nothing to fit a surrogate to."""


def _field(default, kind, low=None, high=None, values=None, what=""):
    return dataclasses.field(default=default, metadata=dict(kind=kind, low=low, high=high,
                                                            values=values, what=what))


def _check(settings):
    """ValueError naming the first field outside its type or range."""
    for f in dataclasses.fields(settings):
        value, meta = getattr(settings, f.name), f.metadata
        if not meta:
            continue
        kind, values = meta["kind"], meta["values"]
        kinds = (int, float) if kind is float else kind
        ok = isinstance(value, kinds) and not (kind is not bool and isinstance(value, bool))
        if ok and values is not None:
            ok = value in values
        if ok and meta["low"] is not None:
            ok = meta["low"] <= value and (meta["high"] is None or value <= meta["high"])
        if not ok:
            allowed = (f"one of {list(values)}" if values is not None else
                       f"{kind.__name__} in [{meta['low']}, {meta['high'] or math.inf}]")
            raise ValueError(f"{type(settings).__name__}.{f.name} must be {allowed}; "
                             f"got {value!r}")


@dataclasses.dataclass(frozen=True)
class SurrogateSettings:
    """The Kriging models: one per objective and constraint row, and of success.

    Attributes
    ----------
    poly : {'constant', 'linear', 'quadratic'}
        SMT's trend.
    corr : {'matern52', 'matern32', 'squar_exp', 'abs_exp', 'auto'}
        SMT's kernel; 'auto': per response, at every likelihood fit, the Matern 5/2 or
        3/2 fit of higher leave-one-out likelihood.
    n_start : int
        Likelihood multistarts of the first full fit of each surrogate.
    refit_every : int
        Hyperparameters re-estimated every this many iterations (one start from the
        previous ones); in between only the posterior is updated.
    multistart_every : int
        Re-estimated from scratch (``n_start`` starts) every this many iterations; 0:
        only at the first fit.
    hyper_opt : {'Cobyla', 'TNC'}
        SMT's likelihood optimizer.
    """

    poly: str = _field("linear", str, values=tuple(POLY))
    corr: str = _field("auto", str, values=tuple(CORR) + ("auto",))
    n_start: int = _field(5, int, low=1)
    refit_every: int = _field(5, int, low=1)
    multistart_every: int = _field(25, int, low=0)
    hyper_opt: str = _field("Cobyla", str, values=("Cobyla", "TNC"))

    def __post_init__(self):
        _check(self)


@dataclasses.dataclass(frozen=True)
class AcquisitionSettings:
    """How one infill is found: log EHVI plus the log probabilities, maximized by a GA.

    Attributes
    ----------
    ga_pop_size, ga_generations : int
        The GA (pymoo) that maximizes the acquisition (paper: 1000 and 100).
    polish : bool
        Refine the GA's best design with L-BFGS-B on the acquisition.
    polish_starts : int
        L-BFGS-B from the GA's best and from ``polish_starts - 1`` further starts (the
        best-scoring candidates, spread apart); the best of them is proposed.
    n_candidates : int
        Random candidates whose best seed the GA's population.
    front_candidates : int
        Candidates near the evaluated front's designs (a front design plus a normal
        step of ``front_sigma`` per unit-cube coordinate), scored with the random ones.
    front_sigma : float
        Their steps' standard deviation (unit cube).
    """

    ga_pop_size: int = _field(50, int, low=4)
    ga_generations: int = _field(30, int, low=1)
    polish: bool = _field(True, bool)
    polish_starts: int = _field(1, int, low=1)
    n_candidates: int = _field(2000, int, low=1)
    front_candidates: int = _field(500, int, low=0)
    front_sigma: float = _field(0.05, float, low=1e-6, high=1.0)

    def __post_init__(self):
        _check(self)


@dataclasses.dataclass(frozen=True)
class FrontSettings:
    """The end of a run: NSGA-II on the surrogates' means, then validations.

    Attributes
    ----------
    pop_size, generations : int
        NSGA-II (pymoo) on the predicted means.
    n_validate : int
        Designs spread along the predicted front evaluated on the true model.
    """

    pop_size: int = _field(100, int, low=4)
    generations: int = _field(100, int, low=1)
    n_validate: int = _field(5, int, low=0)

    def __post_init__(self):
        _check(self)


@dataclasses.dataclass(frozen=True)
class MOBOSettings:
    """Every setting of a run but the DoE and the reference point.

    Attributes
    ----------
    max_infill : int
        Infill evaluations after the DoE.
    batch_size : int
        Designs proposed per iteration (Kriging believer beyond the first).
    seed : int
        Seed of every random choice.
    doe_waves : int
        The DoE asked in this many waves, each as large as all before it (a model
        that warm-starts designs from earlier ones; 1: at once).
    surrogate, acquisition, front : SurrogateSettings, AcquisitionSettings, FrontSettings
    """

    max_infill: int = _field(100, int, low=0)
    batch_size: int = _field(1, int, low=1)
    seed: int = _field(0, int, low=0, high=2 ** 32 - 1)
    doe_waves: int = _field(1, int, low=1)
    surrogate: SurrogateSettings = SurrogateSettings()
    acquisition: AcquisitionSettings = AcquisitionSettings()
    front: FrontSettings = FrontSettings()

    def __post_init__(self):
        _check(self)
        for name, kind in (("surrogate", SurrogateSettings),
                           ("acquisition", AcquisitionSettings), ("front", FrontSettings)):
            if not isinstance(getattr(self, name), kind):
                raise ValueError(f"MOBOSettings.{name} must be a {kind.__name__}; got "
                                 f"{type(getattr(self, name)).__name__}")


def doe_waves(n, waves):
    """Slices of a DoE of ``n`` designs evaluated one after the other.

    Each wave is as large as all before it: for 4 the ends are n/8, n/4, n/2, n, so a
    warm-started wave starts from every design of the earlier ones.
    """
    ends = sorted({max(1, int(np.ceil(n / 2 ** (waves - 1 - w)))) for w in range(waves)})
    starts = [0] + ends[:-1]
    return [slice(a, b) for a, b in zip(starts, ends)]


@dataclasses.dataclass(frozen=True)
class Ask:
    """Designs to evaluate: ``X`` (q, dim) in the unit cube, of a phase and iteration.

    ``phase`` is 'doe' (iteration 0), 'infill' (1, 2, ...) or 'validation' (the last);
    ``fit`` and ``acquisition`` are the seconds spent proposing them.
    """

    X: np.ndarray
    phase: str
    iteration: int
    fit: float = 0.0
    acquisition: float = 0.0


@dataclasses.dataclass(frozen=True)
class Iteration:
    """What a tell completed: an iteration's hypervolume (driver-scaled) and seconds."""

    iteration: int
    phase: str
    hypervolume: float
    fit: float
    acquisition: float


def _run_here(make):
    return make()


class SerialFits:
    """The default fit evaluator: every likelihood fit in this process."""

    processes = 1

    @staticmethod
    def map(fn, tasks):
        """``[fn(*task) for task in tasks]``."""
        return [fn(*task) for task in tasks]


class BayesianOptimizer:
    """Ask/tell multi-objective Bayesian optimization on the unit cube.

    Parameters
    ----------
    doe : ndarray (n, dim)
        The initial designs, unit cube (e.g. :func:`.doe.maximin_lhs`).
    n_obj, n_con : int
        Objectives (two or more, minimized) and constraint rows (``g <= 0``).
    settings : MOBOSettings, optional
    ref_point : array-like, optional
        The hypervolume reference (what is minimized); default: after the DoE, its
        worst value plus 10 % of its range per objective (feasible designs, else the
        successful ones).
    fit_evaluator : object with ``map(fn, tasks)`` and ``processes``, optional
        Spreads the surrogates' likelihood fits (e.g. over a process pool); default
        :class:`SerialFits`. The fits are the same whatever spreads them.
    share : callable, optional
        ``share(make)`` runs ``make()`` where the proposals are made and returns its
        value everywhere (the driver's MPI ranks: rank 0, broadcast); default here.
    where : str
        Prefix of error messages.

    Attributes
    ----------
    X, F, G, ok : ndarray
        Every design told so far, in tell order.
    ref_point : ndarray or None
        The reference point (set once the DoE is told when derived).
    hv_history : list of float
        Hypervolume of the feasible evaluated front after the DoE and every iteration.
    predicted : (ndarray, ndarray) or None
        The predicted front's designs (unit cube) and means, once asked for validation.
    surrogates : Surrogates
    phase : str
        What the next ask is: 'doe', 'infill', 'validation' or 'done'.
    """

    def __init__(self, doe, n_obj, n_con, settings=None, ref_point=None, fit_evaluator=None,
                 share=None, where="BayesianOptimizer"):
        self.settings = s = MOBOSettings() if settings is None else settings
        if not isinstance(s, MOBOSettings):
            raise ValueError(f"settings must be a MOBOSettings; got {type(s).__name__}")
        self.doe = np.atleast_2d(np.asarray(doe, dtype=float))
        if self.doe.shape[0] < 2 or not np.all((self.doe >= 0.0) & (self.doe <= 1.0)):
            raise ValueError(f"{where}: doe must be two or more designs in the unit cube; "
                             f"got shape {self.doe.shape}")
        if int(n_obj) < 2 or int(n_con) < 0:
            raise ValueError(f"{where}: needs n_obj >= 2 and n_con >= 0; got {n_obj}, "
                             f"{n_con}")
        self.dim, self.n_obj, self.n_con = self.doe.shape[1], int(n_obj), int(n_con)
        self.ref_point = None if ref_point is None else np.asarray(ref_point, float)
        if self.ref_point is not None and self.ref_point.shape != (self.n_obj,):
            raise ValueError(f"{where}: ref_point needs {self.n_obj} values; got "
                             f"{self.ref_point.tolist()}")
        self.fit_evaluator = SerialFits() if fit_evaluator is None else fit_evaluator
        self.where = where
        self.share = _run_here if share is None else share
        g = s.surrogate
        self.surrogates = Surrogates(self.n_obj + self.n_con, g.n_start, g.hyper_opt, g.poly,
                                     g.corr, s.seed, g.refit_every, g.multistart_every)
        self.X = np.zeros((0, self.dim))
        self.F, self.G = np.zeros((0, self.n_obj)), np.zeros((0, self.n_con))
        self.ok = np.zeros(0, dtype=bool)
        self.hv_history, self.predicted = [], None
        self.phase, self.iteration = "doe", 0
        self._waves, self._wave = doe_waves(len(self.doe), s.doe_waves), 0
        self._remaining = s.max_infill
        self._asked = None

    @property
    def done(self):
        """True once the validations are told."""
        return self.phase == "done"

    def data(self):
        """(X, F, G, ok) of every design told."""
        return self.X, self.F, self.G, self.ok

    # ------------------------------------------------------------------ asking
    def ask(self):
        """The next designs to evaluate.

        Returns
        -------
        Ask

        Raises
        ------
        RuntimeError
            When the last ask is not told yet, or the run is done.
        AllDesignsFailedError
            When every DoE design failed (nothing to fit).
        """
        if self._asked is not None:
            raise RuntimeError(f"{self.where}: tell the {self._asked.phase} designs asked "
                               "for before asking again")
        if self.phase == "done":
            raise RuntimeError(f"{self.where}: the run is done; nothing to ask")
        if self.phase == "doe":
            ask = Ask(self.doe[self._waves[self._wave]], "doe", 0)
        else:
            # one BLAS thread, as in every worker: a two-thread BLAS rounds the likelihood
            # differently and moves SMT's fitted correlation lengths by 1e-4 (measured),
            # so the proposals would depend on the machine's threads
            with threadpool_limits(1):
                if self.phase == "infill":
                    ask = self._infill(self.iteration + 1,
                                       min(self.settings.batch_size, self._remaining))
                else:
                    ask = self._validation(self.iteration + 1)
        self._asked = ask
        return ask

    def _infill(self, iteration, q):
        t_fit = time.perf_counter()
        # on every process: the fits are spread over the fit evaluator's
        use_success = self.surrogates.fit(*self.data(), iteration, self.fit_evaluator)
        fit_time = time.perf_counter() - t_fit
        batch, believer_time, acq_time = self.share(
            lambda: self._acquire(iteration, q, use_success))
        return Ask(batch, "infill", iteration, fit_time + believer_time, acq_time)

    def _acquire(self, iteration, q, use_success):
        """Maximize the acquisition ``q`` times, Kriging believer between."""
        rng = np.random.default_rng([self.settings.seed, iteration])
        data = self.data()
        idx = front.evaluated_front(*data[1:])
        return kriging_believer(self.surrogates, data, data[1][idx] if idx.size else None, q,
                                use_success, self.ref_point, self.n_obj, rng,
                                self.settings.acquisition, data[0][idx] if idx.size else None)

    def _validation(self, iteration):
        use_success = self.surrogates.fit(*self.data(), 0, self.fit_evaluator)  # a full refit
        rng = np.random.default_rng([self.settings.seed, iteration])
        f = self.settings.front

        def predict():
            U, Fp = front.predict_front(self.surrogates.predict, self.dim, self.n_obj,
                                        self.n_con, use_success, f.pop_size, f.generations,
                                        int(rng.integers(2 ** 31)))
            return U, Fp

        self.predicted = self.share(predict)
        U = self.predicted[0]
        return Ask(U[front.validation_choice(len(U), f.n_validate)], "validation", iteration)

    # ----------------------------------------------------------------- telling
    def tell(self, X, F, G, ok):
        """What the designs of the last ask evaluated to.

        Parameters
        ----------
        X : ndarray (q, dim)
            The designs (unit cube; the ones asked for, or as a resume recorded them).
        F : ndarray (q, n_obj)
            Objectives (minimized); NaN where a design failed.
        G : ndarray (q, n_con)
            Constraints (``g <= 0`` holds).
        ok : ndarray (q,) of bool
            Success of each evaluation.

        Returns
        -------
        Iteration or None
            The iteration this tell completed (None between DoE waves).
        """
        ask = self._asked
        if ask is None:
            raise RuntimeError(f"{self.where}: nothing was asked; ask() first")
        q = len(ask.X)
        X = np.asarray(X, dtype=float).reshape(q, self.dim)
        F = np.asarray(F, dtype=float).reshape(q, self.n_obj)
        G = np.asarray(G, dtype=float).reshape(q, self.n_con)
        ok = np.asarray(ok, dtype=bool).reshape(q)
        self._asked = None
        self.X, self.F = np.vstack([self.X, X]), np.vstack([self.F, F])
        self.G, self.ok = np.vstack([self.G, G]), np.append(self.ok, ok)
        if ask.phase == "doe":
            self._wave += 1
            if self._wave < len(self._waves):
                return None
            if not np.any(self.ok):
                raise AllDesignsFailedError(f"{self.where}: every one of the {len(self.ok)} "
                                            "DoE designs failed: nothing to fit a surrogate to")
            if self.ref_point is None:
                self.ref_point = front.derive_ref_point(self.F, self.G, self.ok, self.where)
            self.phase = "infill" if self._remaining > 0 else "validation"
        elif ask.phase == "infill":
            self.iteration = ask.iteration
            self._remaining -= q
            if self._remaining <= 0:
                self.phase = "validation"
        else:
            self.iteration = ask.iteration
            self.phase = "done"
        hv = front.front_hypervolume(self.F, self.G, self.ok, self.ref_point)
        self.hv_history.append(hv)
        return Iteration(ask.iteration, ask.phase, hv, ask.fit, ask.acquisition)
