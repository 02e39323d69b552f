"""Fronts: the evaluated one (its designs, hypervolume, reference point) and the predicted one.

All on driver-scaled objectives and constraints (what is minimized); the driver turns
them into model units with its :class:`.layout.ProblemLayout`.

* :func:`evaluated_front`, :func:`front_hypervolume`, :func:`derive_ref_point`;
* :func:`predict_front`: NSGA-II (pymoo) on the surrogate means, the constraints on
  the means and, when failures were seen, success probability >= 0.5;
* :func:`validation_choice`: ``n_validate`` designs spread evenly along it.

No OpenMDAO import.
"""

import numpy as np

from .layout import feasible
from .pareto import hypervolume, non_dominated


def evaluated_front(F, G, ok):
    """Indices of the feasible rows non-dominated in F (driver-scaled)."""
    feas = np.flatnonzero(feasible(G, ok))
    return feas[non_dominated(F[feas])] if feas.size else feas


def front_hypervolume(F, G, ok, ref_scaled):
    """Hypervolume of the evaluated front, driver-scaled (0 without a feasible design)."""
    idx = evaluated_front(F, G, ok)
    if not idx.size:
        return 0.0
    return hypervolume(F[idx], ref_scaled)


def derive_ref_point(F, G, ok, where="driver"):
    """Reference point, driver-scaled: the DoE's worst + 10 % of its range.

    Worst and range are per objective over the feasible DoE designs (the successful
    ones if none is feasible), in what is optimized (a maximized objective's worst
    is its smallest model value).
    """
    good = ok if not np.any(feasible(G, ok)) else feasible(G, ok)
    if not np.any(good):
        good = ok
    if not np.any(good):
        raise RuntimeError(f"{where}: every DoE evaluation failed; no reference "
                           "point can be derived (give ref_point, or check the model)")
    worst, best = F[good].max(axis=0), F[good].min(axis=0)
    return worst + 0.1 * np.maximum(worst - best, 1e-12)


def predict_front(predict, dim, n_obj, n_con, use_success, pop_size, generations, seed):
    """NSGA-II on the surrogate means.

    Parameters
    ----------
    predict : callable
        ``predict(U, use_success) -> (mu, sd, log_ok)`` (:meth:`.infill.Surrogates.predict`),
        ``mu`` driver-scaled objectives then constraints.
    dim, n_obj, n_con : int
    use_success : bool
        Constrain the success probability to >= 0.5.
    pop_size, generations : int
    seed : int
        NSGA-II's seed.

    Returns
    -------
    (ndarray, ndarray)
        Designs (n, dim, unit cube) and their predicted objectives (n, n_obj,
        driver-scaled), sorted by the first objective; (0, dim) and (0, n_obj) when
        NSGA-II found no feasible design.
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    class _Means(Problem):
        def __init__(self):
            super().__init__(n_var=dim, n_obj=n_obj, n_ieq_constr=n_con + use_success,
                             xl=0.0, xu=1.0)

        def _evaluate(self, x, out, *args, **kwargs):
            mu, _, log_ok = predict(x, use_success)
            out["F"] = mu[:, :n_obj]
            cons = [mu[:, n_obj:]]
            if use_success:
                cons.append((np.log(0.5) - log_ok)[:, None])
            out["G"] = np.hstack(cons) if n_con + use_success else np.zeros((len(x), 0))

    res = minimize(_Means(), NSGA2(pop_size=pop_size), ("n_gen", generations), seed=seed,
                   verbose=False)
    if res.X is None:
        return np.zeros((0, dim)), np.zeros((0, n_obj))
    U = np.atleast_2d(res.X)
    Fp = np.atleast_2d(res.F)
    order = np.argsort(Fp[:, 0])
    return U[order], Fp[order]


def validation_choice(n_points, n_validate):
    """Indices of ``n_validate`` points spread evenly along a sorted front of ``n_points``."""
    n = min(n_validate, n_points)
    if not n:
        return np.zeros(0, dtype=int)
    return np.unique(np.round(np.linspace(0, n_points - 1, n)).astype(int))


# ------------------------------------------------- reported in model units
def pareto_set(layout, evaluations):
    """The feasible non-dominated evaluated designs, sorted by the first objective.

    Returns
    -------
    dict
        ``'X'`` (design variable name -> array, physical units), ``'F'`` (objective
        name -> array, model units), ``'index'`` (evaluation numbers).
    """
    X, F, _, _ = layout.arrays(evaluations)
    _, Fs, Gs, ok = layout.arrays(evaluations, scaled=True)
    idx = evaluated_front(Fs, Gs, ok)
    idx = idx[np.argsort(Fs[idx, 0])] if idx.size else idx
    return {"X": layout.split_x(layout.to_physical(X[idx])), "F": layout.split_f(F[idx]),
            "index": idx}


def predicted_set(layout, U, Fp):
    """:func:`predict_front`'s designs and driver-scaled means as reported."""
    if not len(U):
        return {"X": {}, "F": {}}
    return {"X": layout.split_x(layout.to_physical(U)),
            "F": layout.split_f(layout.unscaled_f(Fp)), "unit": U}


def validated_set(layout, entries):
    """The validation evaluations as reported: designs, objectives, success, feasibility."""
    if not entries:
        return {"X": {}, "F": {}, "success": np.zeros(0, bool), "feasible": np.zeros(0, bool),
                "index": np.zeros(0, int)}
    X, F, G, ok = layout.arrays(entries)
    return {"X": layout.split_x(layout.to_physical(X)), "F": layout.split_f(F),
            "success": ok, "feasible": feasible(G, ok),
            "index": np.array([e["index"] for e in entries])}
