"""Benchmark: the MOBO driver against pymoo's NSGA-II on analytic problems.

For ZDT1, ZDT2, Branin-Currin, DTLZ2 (d = 4, m = 2) and the constrained SRN, several
seeds, in one run:

* the driver at the base budget (11 d - 5 initial designs + ``--infill`` infills; no
  validation designs, so the budgets are equal);
* NSGA-II (population 20) at the same number of evaluations, and NSGA-II
  (population 50) at 10x that number, on the true functions;
* hypervolume of the feasible evaluated front / the true front's (median, min, max),
  and the driver's seconds per iteration split into surrogate fit and acquisition
  (mean over the run and over its last 10 iterations, where the data is largest).

``--paper-ga`` adds the driver with the paper's acquisition GA (population 1000,
100 generations, no polish) to show what the cheaper default costs in hypervolume.

Targets (issue 4): at the base budget, hypervolume at least NSGA-II's with 10x the
evaluations on every problem; fit + acquisition <= 2 s per iteration at 139 points in
4-D with default settings.

Run: ``python3 benchmarks/bench_mobo.py [--seeds 5] [--infill 100] [--problems zdt1,...]
[--paper-ga]``
"""

import argparse
import tempfile
import time

import numpy as np
from threadpoolctl import threadpool_limits

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.pareto import hypervolume, non_dominated
from uas_codesign_mdao.drivers.problems import (
    PROBLEMS,
    bounds,
    build_problem,
    evaluate,
    true_hypervolume,
)


def run_driver(name, seed, infill, **options):
    ref = PROBLEMS[name][1]
    with tempfile.TemporaryDirectory() as tmp:
        driver = MultiObjectiveBayesianDriver(max_infill=infill, seed=seed, ref_point=ref,
                                              n_validate=0, ledger_file=f"{tmp}/ledger.jsonl",
                                              **options)
        prob, _ = build_problem(name, driver)
        t0 = time.perf_counter()
        prob.run_driver()
        wall = time.perf_counter() - t0
    F = np.column_stack([driver.pareto["F"]["f1"], driver.pareto["F"]["f2"]])
    steps = driver.timing[1:-1]
    fit = np.array([t["fit"] for t in steps])
    acq = np.array([t["acquisition"] for t in steps])
    return dict(hv=hypervolume(F, ref) / true_hypervolume(name), wall=wall,
                fit=fit.mean(), acq=acq.mean(), fit_last=fit[-10:].mean(),
                acq_last=acq[-10:].mean(), n=len(driver.evaluations))


def run_nsga2(name, seed, budget, pop_size):
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    lo, hi = bounds(name)
    n_con = 2 if name == "srn" else 0
    seen = []

    class _P(Problem):
        def __init__(self):
            super().__init__(n_var=lo.size, n_obj=2, n_ieq_constr=n_con, xl=lo, xu=hi)

        def _evaluate(self, x, out, *args, **kwargs):
            F = np.array([evaluate(name, xi) for xi in x])
            out["F"] = F
            if n_con:
                G = np.column_stack([x[:, 0] ** 2 + x[:, 1] ** 2 - 225.0,
                                     x[:, 0] - 3.0 * x[:, 1] + 10.0])
                out["G"] = G
                F = np.where(np.all(G <= 0, axis=1)[:, None], F, np.inf)
            seen.append(F)

    minimize(_P(), NSGA2(pop_size=pop_size), ("n_eval", budget), seed=seed, verbose=False)
    F = np.vstack(seen)[:budget]
    F = F[np.all(np.isfinite(F), axis=1)]
    front = F[non_dominated(F)] if len(F) else F
    return hypervolume(front, PROBLEMS[name][1]) / true_hypervolume(name)


def summary(values):
    v = np.asarray(values)
    return f"{np.median(v):.4f} ({v.min():.4f}-{v.max():.4f})"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--infill", type=int, default=100)
    parser.add_argument("--problems", default="zdt1,zdt2,branin_currin,dtlz2,srn")
    parser.add_argument("--paper-ga", action="store_true",
                        help="also run the paper's GA setting (1000 x 100, slow)")
    args = parser.parse_args()
    names = args.problems.split(",")
    print(f"{'problem':<14} | {'MOBO HV/true':>22} | {'NSGA-II same':>22} | "
          f"{'NSGA-II 10x':>22} | fit s/it (last 10) | acq s/it (last 10) | run s"
          + (f" | {'MOBO paper GA':>22}" if args.paper_ga else ""))
    with threadpool_limits(1):
        for name in names:
            dim = PROBLEMS[name][0]
            budget = 11 * dim - 5 + args.infill
            runs = [run_driver(name, s, args.infill) for s in range(args.seeds)]
            same = [run_nsga2(name, s, budget, 20) for s in range(args.seeds)]
            ten = [run_nsga2(name, s, 10 * budget, 50) for s in range(args.seeds)]
            line = (f"{name:<14} | {summary([r['hv'] for r in runs]):>22} | "
                    f"{summary(same):>22} | {summary(ten):>22} | "
                    f"{np.mean([r['fit'] for r in runs]):5.2f} "
                    f"({np.mean([r['fit_last'] for r in runs]):5.2f})     | "
                    f"{np.mean([r['acq'] for r in runs]):5.2f} "
                    f"({np.mean([r['acq_last'] for r in runs]):5.2f})     | "
                    f"{np.mean([r['wall'] for r in runs]):5.0f}")
            if args.paper_ga:
                paper = [run_driver(name, s, args.infill, ga_pop_size=1000, ga_generations=100,
                                    polish=False) for s in range(args.seeds)]
                line += f" | {summary([r['hv'] for r in paper]):>22}"
            wins = np.median([r["hv"] for r in runs]) >= np.median(ten)
            print(line + ("" if wins else "  (below NSGA-II 10x)"), flush=True)


if __name__ == "__main__":
    main()
