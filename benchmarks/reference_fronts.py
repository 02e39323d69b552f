"""Compute the reference fronts of the wider benchmark and store them with their provenance.

For every problem of ``uas_codesign_mdao.drivers.problems.PYMOO`` this writes
``uas_codesign_mdao/drivers/fronts/<name>.csv``: the non-dominated feasible objective
vectors (minimization, pymoo's definitions), and a header saying how they were found,
with which versions, and the hypervolume at the problem's reference point.

* where the Pareto set is known in closed form (BNH, CTP1, ZDT3, DTLZ2, DTLZ7) it
  is sampled densely and evaluated through pymoo (CTP1: on its active constraint,
  solved for x2); MW3's front is known in objective space (``closed_form_front``);
* else (OSY, Kursawe, car side impact, TNK, the engineering problems) the union of long
  NSGA-II runs (population 400, 600 generations, seeds 0-2), for the smooth ones (all
  but Kursawe) refined by the epsilon-constraint method: SLSQP minimizing the first
  objective with the others bounded, started from the union's points.

The union is filtered for feasibility (every constraint <= 1e-9) and non-dominance.

Run: ``python3 benchmarks/reference_fronts.py [--problems osy,...]`` (a few minutes).
"""

import argparse
import datetime

import numpy as np
import pymoo
import scipy
from scipy.optimize import brentq, minimize

from uas_codesign_mdao.drivers.engineering_problems import ENGINEERING
from uas_codesign_mdao.drivers.pareto import hypervolume, non_dominated
from uas_codesign_mdao.drivers.problems import FRONTS, PROBLEMS, PYMOO, pymoo_problem

TOL = 1e-9
MAX_POINTS = 5001  # stored per front
FMT = "%.12g"  # stored digits
# refined by SLSQP (smooth objectives and constraints); Kursawe's |x|^0.8 and sin(x^3)
# are not (SLSQP crawls there)
SMOOTH = ("osy", "carside", "tnk", "four_bar_truss", "disc_brake", "speed_reducer")


def _evaluate(problem, X):
    out = problem.evaluate(np.atleast_2d(X), return_values_of=["F", "G"])
    F, G = (np.atleast_2d(v) for v in out)
    G = G if G.size else np.zeros((len(F), 0))
    return F, G


def closed_form(name, problem, n):
    """Designs on the known Pareto set (a superset: filtered afterwards)."""
    if name == "bnh":
        t = np.linspace(0.0, 5.0, n)
        return np.column_stack([t, np.minimum(t, 3.0)])
    if name in ("zdt3", "dtlz7"):
        # the rest of x at 0 puts g at its minimum
        X = np.zeros((n, problem.n_var))
        X[:, 0] = np.linspace(0.0, 1.0, n)
        return X
    if name == "dtlz2_3":
        k = int(np.sqrt(n))
        a, b = np.meshgrid(np.linspace(0, 1, k), np.linspace(0, 1, k))
        X = np.full((k * k, problem.n_var), 0.5)
        X[:, 0], X[:, 1] = a.ravel(), b.ravel()
        return X
    if name == "ctp1":
        # x2 = 0 (g = 1) unless a constraint is active; then g solves f2 = a_j exp(-b_j f1)
        f1 = np.linspace(0.0, 1.0, n)
        X = np.column_stack([f1, np.zeros(n)])
        need = np.max(problem.a[None] * np.exp(-problem.b[None] * f1[:, None]), axis=1)
        for i in np.flatnonzero(np.exp(-f1) < need):
            X[i, 1] = brentq(lambda x2: (1 + x2) * np.exp(-f1[i] / (1 + x2)) - need[i],
                             0.0, 1.0, xtol=1e-15)
        return X
    return None


def closed_form_front(name, n):
    """Objective vectors of a front known in closed form in objective space, or None.

    MW3: f2 = g - f1 with g >= 1 the distance function; on the front g is the least
    value that satisfies both constraints (g = 1 where they allow it, else the first
    root of the second constraint above 1, found by brentq on a fine scan).
    """
    if name != "mw3":
        return None
    from pymoo.problems.multi.mw import MW

    def lower(f1, g):  # the second constraint, <= 0 where satisfied
        return 0.85 - g + MW.LA1(0.3, 0.75, 1.0, 2.0, np.sqrt(2.0) * (g - 2.0 * f1))

    def upper(f1, g):  # the first
        return g - 1.05 - MW.LA1(0.45, 0.75, 1.0, 6.0, np.sqrt(2.0) * (g - 2.0 * f1))

    scan = np.linspace(1.0, 1.2, 2001)
    F = []
    for f1 in np.linspace(0.0, 1.0, n):
        h = lower(f1, scan)
        ok = np.flatnonzero((h <= 0) & (upper(f1, scan) <= TOL))
        if not ok.size:
            continue
        i = ok[0]
        g = scan[i] if i == 0 else brentq(lambda v: lower(f1, v), scan[i - 1], scan[i],
                                          xtol=1e-15)
        F.append((f1, g - f1))
    return np.array(F)


def nsga2_union(problem, seeds=(0, 1, 2), pop=400, generations=600):
    """Designs of the final populations of long NSGA-II runs."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.optimize import minimize as pymoo_minimize

    X = []
    for seed in seeds:
        res = pymoo_minimize(problem, NSGA2(pop_size=pop), ("n_gen", generations), seed=seed,
                             verbose=False)
        X.append(res.pop.get("X"))
    return np.vstack(X)


def epsilon_refine(problem, X):
    """SLSQP: min f1 s.t. f_j <= f_j(x0) (j > 1) and the constraints, from every x0."""
    out = []
    bounds = list(zip(problem.xl, problem.xu))
    for x0 in X:
        F0, _ = _evaluate(problem, x0)
        eps = F0[0, 1:]

        def f1(x):
            return _evaluate(problem, x)[0][0, 0]

        def cons(x):
            F, G = _evaluate(problem, x)
            return np.concatenate([eps - F[0, 1:], -G[0]])

        res = minimize(f1, x0, method="SLSQP", bounds=bounds,
                       constraints=[{"type": "ineq", "fun": cons}],
                       options={"maxiter": 200, "ftol": 1e-12})
        out.append(np.clip(res.x, problem.xl, problem.xu))
    return np.vstack(out)


def front_of(name):
    problem = pymoo_problem(name)
    # DTLZ2: a 70 x 70 grid of the two angles (4900 points, stored whole)
    X = closed_form(name, problem, 200001 if problem.n_obj == 2 else 4900)
    front = closed_form_front(name, 20001)
    if front is not None:
        method = ("closed-form front in objective space, sampled densely "
                  "(closed_form_front)")
    elif X is not None:
        method = "closed-form Pareto set, sampled densely, evaluated by pymoo"
    else:
        start = nsga2_union(problem)
        F, G = _evaluate(problem, start)
        keep = np.all(G <= TOL, axis=1)
        start = start[keep][non_dominated(F[keep])]
        method = ("union of NSGA-II final populations (population 400, 600 generations, "
                  "seeds 0-2)")
        if name in SMOOTH:
            X = np.vstack([start, epsilon_refine(problem, start)])
            method += (", its non-dominated feasible designs refined by the epsilon-"
                       "constraint method (SLSQP, ftol 1e-12, min f1 with f_j <= f_j(x0))")
        else:
            X = start
    if front is not None:
        F, G = front, np.zeros((len(front), 0))
    else:
        F, G = _evaluate(problem, X)
    keep = np.all(G <= TOL, axis=1) & np.all(np.isfinite(F), axis=1)
    # rounded as stored first: points that differ below the stored digits would
    # otherwise be stored as dominated pairs or duplicates
    F = np.char.mod(FMT, F[keep]).astype(float)
    F = F[non_dominated(F)]
    F = F[np.lexsort(F.T[::-1])]
    if len(F) > MAX_POINTS:
        # evenly over the sorted front, both ends kept: the dense sample's hypervolume
        # changes by less than 1e-4 (relative), far below the benchmark's resolution
        F = F[np.unique(np.round(np.linspace(0, len(F) - 1, MAX_POINTS)).astype(int))]
        method += f", thinned to {MAX_POINTS} points evenly along the sorted front"
    return F, method


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--problems", default=",".join(PYMOO))
    args = parser.parse_args()
    FRONTS.mkdir(exist_ok=True)
    for name in args.problems.split(","):
        pymoo_name, kwargs = PYMOO[name]
        F, method = front_of(name)
        ref = PROBLEMS[name][1]
        hv = hypervolume(F, ref)
        problem = pymoo_problem(name)
        defined = (f"pymoo's {pymoo_name!r} {kwargs or ''}" if pymoo_name not in ENGINEERING
                   else f"{type(problem).__module__}.{type(problem).__name__} (pymoo's "
                        "Problem interface) ")
        header = "\n".join([
            f"reference Pareto front of {name}: {defined}"
            f"(minimization), {len(F)} points, columns f1..f{F.shape[1]}",
            f"method: {method}",
            f"feasible: every constraint <= {TOL:g}; non-dominated",
            f"hypervolume of these points at the reference point {tuple(ref)}: {hv:.10g}"
            + (f" (the true front's, exact: {PROBLEMS[name][2]:.10g})"
               if PROBLEMS[name][2] is not None else ""),
            f"computed by benchmarks/reference_fronts.py on {datetime.date.today()} with "
            f"pymoo {pymoo.__version__}, numpy {np.__version__}, scipy {scipy.__version__}",
            f"front extent: min {np.round(F.min(axis=0), 6).tolist()}, "
            f"max {np.round(F.max(axis=0), 6).tolist()}",
        ])
        np.savetxt(FRONTS / f"{name}.csv", F, delimiter=",", fmt=FMT, header=header)
        print(f"{name}: {len(F)} points, min {F.min(axis=0)}, max {F.max(axis=0)}, "
              f"HV {hv:.8g}", flush=True)


if __name__ == "__main__":
    main()
