"""Infill: the surrogates of every response, the acquisition and its maximization.

* :class:`Surrogates`: a universal Kriging model per objective entry and constraint row
  (driver-scaled), and of the success indicator once a design has failed; fitted on a
  schedule (hyperparameters every ``refit_every`` iterations, from scratch every
  ``multistart_every``, the posterior alone in between), the likelihood fits spread over
  the evaluator's processes; with ``corr="auto"`` each response's kernel is chosen at
  every likelihood fit by the leave-one-out likelihood.
* :func:`acquisition`: log EHVI plus the log probabilities of feasibility and success
  (or those probabilities alone while no feasible design is known).
* :func:`maximize`: a genetic algorithm (pymoo) seeded with the best random candidates,
  then :func:`polish` (L-BFGS-B); never an evaluated design again.
* :func:`kriging_believer`: ``q`` proposals, each one's predicted means joining the data
  (hyperparameters kept) before the next.

Plain numpy, scipy, pymoo and SMT: no OpenMDAO import.
"""

import copy
import time

import numpy as np
from scipy.special import log_ndtr

from .acquisition import log_ehvi, log_probability_of_feasibility
from .layout import feasible
from .pareto import box_decomposition, non_dominated
from .surrogate import (
    AUTO_KERNELS,
    KrigingSurrogate,
    best_fit,
    fitted,
    loo_log_density,
    loo_metrics,
    predict_all,
)


def _serial_map(fn, tasks):
    return [fn(*task) for task in tasks]


class Surrogates:
    """The Kriging models of a run: one per response row, and the success model.

    Parameters
    ----------
    n_models : int
        Objective entries plus constraint rows.
    n_start, hyper_opt, poly :
        As :class:`.surrogate.KrigingSurrogate`.
    corr : str
        As :class:`.surrogate.KrigingSurrogate`, or ``"auto"``: at every likelihood fit
        each response is fitted with every kernel of
        :data:`.surrogate.AUTO_KERNELS` and keeps the one of highest leave-one-out
        likelihood (:func:`.surrogate.loo_log_density`; ties to the first).
    seed : int
        Model ``j`` gets ``seed + j``; the success model ``seed + n_models``.
    refit_every, multistart_every : int
        The driver's options of the same names.

    Attributes
    ----------
    models : list of KrigingSurrogate
        The models in use (with ``corr="auto"``, each response's chosen kernel).
    success_model : KrigingSurrogate
    """

    def __init__(self, n_models, n_start, hyper_opt, poly, corr, seed, refit_every,
                 multistart_every):
        self.kernels = AUTO_KERNELS if corr == "auto" else (corr,)
        # one model per kernel, response row and the success indicator (the last)
        self._pool = {k: [KrigingSurrogate(n_start, hyper_opt, poly, k, seed=seed + j)
                          for j in range(n_models + 1)] for k in self.kernels}
        first = self._pool[self.kernels[0]]
        self.models, self.success_model = first[:-1], first[-1]
        self.refit_every = refit_every
        self.multistart_every = multistart_every

    @staticmethod
    def targets(F, G, ok):
        """What the response models are trained on: ``[F, G]`` with failures imputed.

        Failed designs enter every surrogate at the worst value seen, so that EHVI does
        not extrapolate good objectives into a failing region (the success model then
        discounts its border); measured on ZDT1 with 40 % of the domain failing: without
        it 5 of 12 infills failed.
        """
        Y = np.hstack([F, G])
        if not np.all(ok):
            Y = Y.copy()
            Y[~ok] = np.nanmax(Y[ok], axis=0) if np.any(ok) else 0.0
        return Y

    def fit(self, X, F, G, ok, iteration, evaluator=None):
        """Fit (or update) every surrogate; returns whether the success model is used.

        Parameters
        ----------
        X, F, G, ok : ndarray
            Designs (unit cube), driver-scaled objectives and constraints, success.
        iteration : int
            Decides the schedule: a likelihood fit when ``iteration % refit_every ==
            0`` (0: the first and the final fit), from scratch every
            ``multistart_every``.
        evaluator : object with ``map(fn, tasks)`` and ``processes``, or None
            Spreads the likelihood fits (independent per surrogate, and per part of a
            surrogate's multistart). None: the Kriging believer's fantasised data,
            posterior updates only, in this process.
        """
        believer = evaluator is None
        full = not believer and iteration % self.refit_every == 0
        models = self.models
        every = self.multistart_every
        if not believer and every and iteration > 0 and iteration % every == 0:
            for pool in self._pool.values():
                for model in pool:
                    model.theta = None  # from scratch: SMT's multistart
        Y = self.targets(F, G, ok)
        jobs = [(j, Y[:, j]) for j in range(Y.shape[1])]
        use_success = not np.all(ok)
        if use_success:
            jobs.append((len(models), ok.astype(float)))
        everyone = models + [self.success_model]
        train = [(j, y) for j, y in jobs if full or everyone[j].theta is None]
        # the believer's updates run on rank 0 alone: no collective map
        spread = _serial_map if believer else evaluator.map
        processes = 1 if believer else evaluator.processes
        # each surrogate's likelihood starts (per kernel) in as many parts as there are
        # processes
        tasks = [(k, j, self._pool[k][j], y, part, parts) for j, y in train
                 for k in self.kernels
                 for parts in [min(processes, self._pool[k][j].n_starts())]
                 for part in range(parts)]
        trained = spread(fitted, [(m, X, y, True, part, parts)
                                  for _, _, m, y, part, parts in tasks])
        for j, y in train:
            for k in self.kernels:
                self._pool[k][j] = best_fit([m for t, m in zip(tasks, trained)
                                             if t[:2] == (k, j)])
            everyone[j] = self._chosen(j, y)
        refitted = {j for j, _ in train}
        for j, y in jobs:
            if j not in refitted:
                everyone[j].fit(X, y, full=False)
        self.models, self.success_model = everyone[:-1], everyone[-1]
        return use_success

    def _chosen(self, j, y):
        """Row ``j``'s fresh fit of the kernel of best leave-one-out likelihood on ``y``.

        The only fit when ``corr`` names a kernel.
        """
        fits = [self._pool[k][j] for k in self.kernels]
        if len(fits) == 1:
            return fits[0]
        try:
            scores = [loo_log_density(m, y) for m in fits]
        except ValueError:  # too few points to leave one out for the trend: the first
            return fits[0]
        return fits[int(np.argmax(np.nan_to_num(scores, nan=-np.inf)))]

    def kernels_in_use(self):
        """The kernel of every response model (and of the success model, last)."""
        return [m.corr for m in self.models + [self.success_model]]

    def predict(self, U, use_success):
        """Means and standard deviations (n, rows) at U, and the log success probability."""
        models = self.models + ([self.success_model] if use_success else [])
        preds = predict_all(models, U)
        n = len(self.models)
        mu = np.column_stack([p[0] for p in preds[:n]])
        sd = np.column_stack([p[1] for p in preds[:n]])
        log_ok = np.zeros(U.shape[0])
        if use_success:
            m, s = preds[-1]
            log_ok = log_ndtr((m - 0.5) / np.maximum(s, 1e-9))
        return mu, sd, log_ok

    def thetas(self):
        """The response models' correlation lengths."""
        return [m.theta for m in self.models]

    def accuracy(self, X, F, G, ok, names, scale):
        """Leave-one-out accuracy of every model on (X, F, G, ok), hyperparameters fixed.

        Each model keeps its correlation lengths (the last likelihood fit's); its
        posterior is recomputed on copies for the data given, then the closed-form
        leave-one-out predictions (:meth:`.KrigingSurrogate.leave_one_out`) are compared
        with the true values of the successful designs (the success model: of all).

        Parameters
        ----------
        X, F, G, ok : ndarray
            Designs (unit cube), driver-scaled objectives and constraints, success.
        names : list of str
            A name per response row (:meth:`.ProblemLayout.row_names`).
        scale : ndarray
            ``|driver scaled / model|`` per row: RMSE is reported in model units.

        Returns
        -------
        dict
            Name -> :func:`.surrogate.loo_metrics` (``loo_rmse``,
            ``loo_rmse_normalized``, ``loo_r2``, ``loo_coverage_95``, ``n``); the success
            model as ``"success"`` when a design failed and it has been fitted.
        """
        Y = self.targets(F, G, ok)
        report = {}
        for j, (name, model) in enumerate(zip(names, self.models)):
            mean, sd = _refitted(model, X, Y[:, j]).leave_one_out()
            report[name] = loo_metrics(Y[ok, j], mean[ok], sd[ok], scale[j])
        if not np.all(ok) and self.success_model.theta is not None:
            y = ok.astype(float)
            mean, sd = _refitted(self.success_model, X, y).leave_one_out()
            report["success"] = loo_metrics(y, mean, sd)
        return report


def accuracy_line(name, metrics):
    """One line of :meth:`Surrogates.accuracy`'s report, for a verbose run."""
    m = metrics
    return (f"leave-one-out {name}: R^2 {m['loo_r2']:.4f}  RMSE {m['loo_rmse']:.4g} "
            f"({m['loo_rmse_normalized']:.3g} std)  95 % coverage "
            f"{m['loo_coverage_95']:.2f}  n {m['n']}")


def _refitted(model, X, y):
    """A copy of ``model`` with its posterior on (X, y), hyperparameters kept."""
    clone = copy.copy(model)  # the posterior's arrays are rebound, never written in place
    return clone.fit(X, y, full=False)


def acquisition(surrogates, front_F, ref_scaled, n_obj, use_success):
    """The acquisition value on rows of the unit cube (higher is better).

    Parameters
    ----------
    surrogates : Surrogates
    front_F : ndarray or None
        The (believed) feasible front, driver-scaled; None: no feasible design yet,
        the probabilities alone.
    ref_scaled : ndarray
        The hypervolume reference point, driver-scaled.
    n_obj : int
    use_success : bool
        Multiply in the success probability.
    """
    if front_F is not None and len(front_F):
        lower, upper = box_decomposition(front_F, ref_scaled)
    else:
        lower = upper = None

    def value(U):
        mu, sd, log_ok = surrogates.predict(U, use_success)
        score = log_probability_of_feasibility(mu[:, n_obj:], sd[:, n_obj:]) + log_ok
        if lower is not None:
            score = score + log_ehvi(mu[:, :n_obj], sd[:, :n_obj], lower, upper)
        return score

    return value


def around_front(rng, front_X, n, sigma):
    """``n`` candidates near the front's designs (unit cube): the local part of the seed.

    Each is a design of ``front_X`` drawn uniformly, moved by a normal step of standard
    deviation ``sigma`` per coordinate and clipped to the cube (BoTorch's
    ``sample_around_best`` for several incumbents). An acquisition peak in a thin
    feasible sliver next to the front is rarely hit by random candidates, and often by
    these (tested). On the benchmark problems it pays together with ``corr='auto'``
    (the driver's defaults; OSY is the one problem that loses, docs/mobo.md).
    """
    if n <= 0 or front_X is None or not len(front_X):
        return np.zeros((0, front_X.shape[1] if front_X is not None else 0))
    pick = rng.integers(len(front_X), size=n)
    return np.clip(front_X[pick] + sigma * rng.standard_normal((n, front_X.shape[1])),
                   0.0, 1.0)


def maximize(value, rng, exclude, dim, n_candidates, pop_size, generations, polished=True,
             local=None, starts=1):
    """GA (pymoo) on the unit cube, seeded by the best random candidates.

    Parameters
    ----------
    value : callable
        Acquisition on rows (n, dim).
    rng : numpy.random.Generator
        Draws the candidates and the GA's seed.
    exclude : ndarray (m, dim)
        Designs never to propose again (evaluated or already in the batch).
    dim, n_candidates, pop_size, generations : int
    polished : bool
        Refine the GA's best with :func:`polish`.
    local : ndarray (k, dim) or None
        Further candidates (:func:`around_front`), scored with the random ones.
    starts : int
        Polish from the GA's best and from ``starts - 1`` further starts, the
        best-scoring candidates at least ``START_SPACING`` apart (a multi-start of the
        gradient step, as BoTorch restarts from its best raw samples); the best wins.

    Returns
    -------
    ndarray (dim,)
    """
    from pymoo.algorithms.soo.nonconvex.ga import GA
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    cand = rng.random((n_candidates, dim))
    if local is not None and len(local):
        cand = np.vstack([cand, local])
    scores = value(cand)
    order = np.argsort(-np.nan_to_num(scores, nan=-np.inf))
    pop = cand[order[:pop_size]]

    class _Acq(Problem):
        def __init__(self):
            super().__init__(n_var=dim, n_obj=1, xl=0.0, xu=1.0)

        def _evaluate(self, x, out, *args, **kwargs):
            out["F"] = -np.nan_to_num(value(x), nan=-1e300, neginf=-1e300)[:, None]

    res = minimize(_Acq(), GA(pop_size=pop_size, sampling=pop, eliminate_duplicates=False),
                   ("n_gen", generations), seed=int(rng.integers(2 ** 31)), verbose=False)
    best = np.clip(np.atleast_2d(res.X)[0], 0.0, 1.0)
    if polished:
        tried = [polish(value, u) for u in _starts(best, cand, order, starts)]
        best = tried[int(np.argmax(np.nan_to_num(value(np.array(tried)), nan=-np.inf)))]
    # never propose an evaluated design again (a surrogate with zero variance
    # there makes it worthless): fall back to the best distinct candidate
    if exclude.size and np.min(np.linalg.norm(exclude - best, axis=1)) < 1e-9:
        for i in order:
            if np.min(np.linalg.norm(exclude - cand[i], axis=1)) >= 1e-9:
                return cand[i]
    return best


#: the least distance (unit cube, per sqrt of the dimension) between two polish starts
START_SPACING = 0.1


def _starts(best, cand, order, starts):
    """The GA's best, then the best-scoring candidates at least START_SPACING apart."""
    chosen = [best]
    spacing = START_SPACING * np.sqrt(best.size)
    for i in order:
        if len(chosen) >= starts:
            break
        if np.min(np.linalg.norm(np.array(chosen) - cand[i], axis=1)) >= spacing:
            chosen.append(cand[i])
    return chosen


def polish(value, u0, step=1e-6):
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


def kriging_believer(surrogates, data, front_F, q, use_success, ref_scaled, n_obj, rng,
                     settings, front_X=None):
    """Maximize the acquisition ``q`` times, the Kriging believer between proposals.

    Parameters
    ----------
    surrogates : Surrogates
        Fitted to ``data``; updated in place with the fantasies (posterior only).
    data : (ndarray, ndarray, ndarray, ndarray)
        X (unit cube), F, G (driver-scaled), ok of the evaluations.
    front_F : ndarray or None
        The evaluated feasible front, driver-scaled.
    q : int
    use_success : bool
    ref_scaled : ndarray
    n_obj : int
    rng : numpy.random.Generator
    settings : AcquisitionSettings
        ``n_candidates``, ``ga_pop_size``, ``ga_generations``, ``polish``,
        ``front_candidates``, ``front_sigma`` (:class:`.core.AcquisitionSettings`).
    front_X : ndarray or None
        The designs (unit cube) of ``front_F``, for :func:`around_front`.

    Returns
    -------
    (ndarray, float, float)
        The designs (q, dim), seconds spent on the believer's updates and maximizing.
    """
    t_acq = time.perf_counter()
    X, F, G, ok = data
    dim = X.shape[1]
    batch, fit_time = [], 0.0
    exclude = X.copy()
    for b in range(q):
        if b > 0:
            # Kriging believer: the proposed design's predicted means join the
            # data (hyperparameters kept) before the next proposal
            mu, _, _ = surrogates.predict(batch[-1][None], use_success)
            X = np.vstack([X, batch[-1]])
            F = np.vstack([F, mu[:, :n_obj]])
            G = np.vstack([G, mu[:, n_obj:]])
            ok = np.append(ok, True)
            t_b = time.perf_counter()
            surrogates.fit(X, F, G, ok, iteration=None)
            fit_time += time.perf_counter() - t_b
            feas = np.flatnonzero(feasible(G, ok))
            on_front = feas[non_dominated(F[feas])] if feas.size else None
            front_F = F[on_front] if feas.size else None
            front_X = X[on_front] if feas.size else None
        value = acquisition(surrogates, front_F, ref_scaled, n_obj, use_success)
        local = around_front(rng, front_X, settings.front_candidates, settings.front_sigma)
        u = maximize(value, rng, exclude, dim, settings.n_candidates, settings.ga_pop_size,
                     settings.ga_generations, settings.polish, local, settings.polish_starts)
        exclude = np.vstack([exclude, u])
        batch.append(u)
    acq_time = time.perf_counter() - t_acq - fit_time
    return np.array(batch), fit_time, acq_time
