"""Benchmark: the MOBO driver against pymoo's NSGA-II on analytic problems.

Problems (``uas_codesign_mdao.drivers.problems``): today's set ZDT1, ZDT2,
Branin-Currin, DTLZ2 (d = 4, m = 2) and the constrained SRN, and the wider set OSY (6
variables, 6 constraints), BNH, CTP1, the car side impact (3 objectives, 10
constraints), DTLZ2 with 3 objectives (d = 6), ZDT3 (d = 6, disconnected front) and
Kursawe. For every problem and seed, in one run:

* the driver at the base budget (11 d - 5 initial designs + ``--infill`` infills; no
  validation designs, so the budgets are equal);
* NSGA-II (population 20) at the same number of evaluations, and NSGA-II
  (population 50) at 10x that number, on the true functions;
* hypervolume of the feasible evaluated front / the true front's (median and range over
  the seeds; the true front: closed form, or the stored reference front, see
  ``benchmarks/reference_fronts.py``), and the driver's seconds per iteration split into
  surrogate fit and acquisition (mean over the run and over its last 10 iterations);
* "bound" (two objectives): the hypervolume ratio of the best ``budget`` points of the
  true front (exact subset selection): no method evaluating that many designs exceeds
  it, while NSGA-II's 10x front may; "given DoE" (median over the seeds): the best the
  infills can add to the run's own feasible DoE points, which lie off the front. Where
  it is below NSGA-II 10x, no choice of the infills reaches the target with the
  paper's DoE size (11 d - 5).

``--option name=value`` (repeatable, value as JSON) sets a driver option, to measure a
setting against the defaults; ``--jobs 2`` runs two driver runs at a time (one BLAS
thread each; the timing columns then share the machine).

Target: at the base budget, median hypervolume at least NSGA-II's with 10x
the evaluations on every problem.

Run: ``python3 benchmarks/bench_mobo.py [--seeds 5] [--infill 100] [--problems osy,...]
[--option key=value] [--jobs 2]``
"""

import argparse
import json
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from threadpoolctl import threadpool_limits

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.pareto import hypervolume, non_dominated
from uas_codesign_mdao.drivers.problems import (
    PROBLEMS,
    best_front_hypervolume,
    bounds,
    build_problem,
    constraint_upper,
    constraints,
    evaluate,
    num_constraints,
    num_objectives,
    true_hypervolume,
)

TODAY = "zdt1,zdt2,branin_currin,dtlz2,srn"
WIDER = "osy,bnh,ctp1,carside,dtlz2_3,zdt3,kursawe"


def run_driver(name, seed, infill, options):
    """One driver run; hypervolume ratio and timing."""
    ref = PROBLEMS[name][1]
    m = num_objectives(name)
    with threadpool_limits(1), tempfile.TemporaryDirectory() as tmp:
        driver = MultiObjectiveBayesianDriver(max_infill=infill, seed=seed, ref_point=ref,
                                              n_validate=0, ledger_file=f"{tmp}/ledger.jsonl",
                                              **options)
        prob, _ = build_problem(name, driver)
        t0 = time.perf_counter()
        prob.run_driver()
        wall = time.perf_counter() - t0
    F = np.column_stack([driver.pareto["F"][f"f{j + 1}"] for j in range(m)])
    steps = driver.timing[1:-1]
    fit = np.array([t["fit"] for t in steps])
    acq = np.array([t["acquisition"] for t in steps])
    feasible = sum(bool(e["success"]) and bool(np.all(e["G"] <= 0)) for e in driver.evaluations)
    doe = [e["F"] for e in driver.evaluations if e["phase"] == "doe" and e["success"]
           and np.all(e["G"] <= 0)]
    return dict(hv=hypervolume(F, ref) / true_hypervolume(name), wall=wall,
                bound_doe=best_front_hypervolume(name, infill, np.array(doe).reshape(-1, m)),
                fit=fit.mean(), acq=acq.mean(), fit_last=fit[-10:].mean(),
                acq_last=acq[-10:].mean(), n=len(driver.evaluations), feasible=feasible)


def run_nsga2(name, seed, budget, pop_size):
    """NSGA-II on the true functions; hypervolume ratio of every evaluation's front."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.optimize import minimize

    lo, hi = bounds(name)
    m, n_con = num_objectives(name), num_constraints(name)
    upper = constraint_upper(name)
    seen = []

    class _P(Problem):
        def __init__(self):
            super().__init__(n_var=lo.size, n_obj=m, n_ieq_constr=n_con, xl=lo, xu=hi)

        def _evaluate(self, x, out, *args, **kwargs):
            F = np.array([evaluate(name, xi) for xi in x])
            out["F"] = F
            if n_con:
                G = np.array([constraints(name, xi) for xi in x]) - upper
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


def _options(pairs):
    out = {}
    for pair in pairs:
        key, _, value = pair.partition("=")
        out[key] = json.loads(value)
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--infill", type=int, default=100)
    parser.add_argument("--problems", default=f"{TODAY},{WIDER}",
                        help=f"comma-separated; 'today' = {TODAY}, 'wider' = {WIDER}")
    parser.add_argument("--option", action="append", default=[],
                        help="driver option name=JSON value (repeatable)")
    parser.add_argument("--jobs", type=int, default=1, help="driver runs at a time")
    parser.add_argument("--no-nsga2", action="store_true", help="driver runs only")
    args = parser.parse_args()
    names = args.problems.replace("today", TODAY).replace("wider", WIDER).split(",")
    options = _options(args.option)
    print(f"driver options: {options or 'defaults'}; seeds 0-{args.seeds - 1}; "
          f"infill {args.infill}")
    print(f"{'problem':<14} | {'MOBO HV/true':>22} | {'NSGA-II same':>22} | "
          f"{'NSGA-II 10x':>22} | bound (given DoE) | fit s/it (last 10) | "
          f"acq s/it (last 10) | run s | feas")
    with ProcessPoolExecutor(args.jobs) as pool:
        for name in names:
            dim = PROBLEMS[name][0]
            budget = 11 * dim - 5 + args.infill
            futures = [pool.submit(run_driver, name, s, args.infill, options)
                       for s in range(args.seeds)]
            if args.no_nsga2:
                same = ten = [np.nan]
            else:
                same = [run_nsga2(name, s, budget, 20) for s in range(args.seeds)]
                ten = [run_nsga2(name, s, 10 * budget, 50) for s in range(args.seeds)]
            runs = [f.result() for f in futures]
            line = (f"{name:<14} | {summary([r['hv'] for r in runs]):>22} | "
                    f"{summary(same):>22} | {summary(ten):>22} | "
                    f"{best_front_hypervolume(name, budget):.4f} "
                    f"({np.median([r['bound_doe'] for r in runs]):.4f})   | "
                    f"{np.mean([r['fit'] for r in runs]):5.2f} "
                    f"({np.mean([r['fit_last'] for r in runs]):5.2f})     | "
                    f"{np.mean([r['acq'] for r in runs]):5.2f} "
                    f"({np.mean([r['acq_last'] for r in runs]):5.2f})     | "
                    f"{np.mean([r['wall'] for r in runs]):5.0f} | "
                    f"{np.median([r['feasible'] for r in runs]):4.0f}")
            ratio = np.median([r["hv"] for r in runs]) / np.median(ten)
            print(line + f" | MOBO/NSGA-II 10x {ratio:.4f}"
                  + ("" if ratio >= 1 else "  (below)"), flush=True)


if __name__ == "__main__":
    main()
