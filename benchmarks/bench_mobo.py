"""Benchmark: the MOBO driver against NSGA-II and BoTorch's qLogNEHVI, held-out protocol.

Problems (``uas_codesign_mdao.drivers.problems``) in two sets:

* ``tuning`` (``TUNING_SET``): the twelve problems the driver's defaults were chosen
  on: ZDT1, ZDT2, Branin-Currin, DTLZ2 (d = 4, m = 2), SRN, OSY, BNH, CTP1, the car side
  impact, DTLZ2 with 3 objectives (d = 6), ZDT3 (d = 6), Kursawe;
* ``test`` (``TEST_SET``): problems no default was chosen on: TNK (d = 2, its front on a
  wavy constraint boundary), DTLZ7 (d = 4, disconnected), MW3 (d = 6, 2 constraints),
  the four-bar truss, the disc brake (4 constraints) and the speed reducer (d = 7, 11
  constraints); the last three from Tanabe & Ishibuchi's real-world suite, objectives
  decades apart.

A change of a default is accepted only if it wins on the tuning set and does not lose
on the test set. For every problem and seed, in one run (``--method``):

* ``driver``: the driver at the base budget (11 d - 5 initial designs + ``--infill``
  infills in batches of ``--batch``; no validation designs, so the budgets are equal);
* ``nsga2``: NSGA-II (population 20) at the same number of evaluations, and NSGA-II
  (population 50) at 10x that number, on the true functions;
* ``botorch``: BoTorch's qLogNEHVI from the same DoE (``benchmarks/_botorch.py``; the
  ``botorch`` extra), batches of ``--batch`` optimized jointly;
* hypervolume of the feasible evaluated front / the true front's (median and range over
  the seeds; the true front: closed form, or the stored reference front, see
  ``benchmarks/reference_fronts.py``) and seconds per iteration (surrogate fits and
  acquisition);
* "bound" (two objectives): the hypervolume ratio of the best ``budget`` points of the
  true front (exact subset selection); "given DoE" (median over the seeds): the best the
  infills can add to the run's own feasible DoE points.

Target (issue 26): on every problem of both sets the driver's median is at least NSGA-II
10x's, or within 0.1 % of "given DoE"; and at least BoTorch's median at the same budget.

``--option name=value`` (repeatable, value as JSON) sets a driver option, to measure a
setting against the defaults; ``--jobs 2`` runs two runs at a time (one BLAS thread
each; the timing columns then share the machine). The figures go to the screen and to
``--json`` (default ``benchmarks/results/mobo_<sets>.json``: commit, date, machine,
settings, one row per problem with every seed's values), which the documentation renders.

Run: ``python3 benchmarks/bench_mobo.py [--problems tuning,test|names] [--seeds 5]
[--infill 100] [--batch 1] [--method driver,nsga2,botorch] [--option key=value]
[--jobs 2] [--json path]``
"""

import argparse
import json
import pathlib
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np
from _common import write_record
from threadpoolctl import threadpool_limits

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.pareto import hypervolume, non_dominated
from uas_codesign_mdao.drivers.problems import (
    PROBLEMS,
    TEST_SET,
    TUNING_SET,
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

SETS = {"tuning": TUNING_SET, "test": TEST_SET}
RESULTS = pathlib.Path(__file__).parent / "results"


def run_driver(name, seed, infill, options, batch=1):
    """One driver run; hypervolume ratio and timing."""
    ref = PROBLEMS[name][1]
    m = num_objectives(name)
    with threadpool_limits(1), tempfile.TemporaryDirectory() as tmp:
        driver = MultiObjectiveBayesianDriver(max_infill=infill, seed=seed, ref_point=ref,
                                              n_validate=0, ledger_file=f"{tmp}/ledger.jsonl",
                                              batch_size=batch, **options)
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
                per_iteration=float((fit + acq).mean()),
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


def run_botorch(name, seed, infill, batch):
    """One qLogNEHVI run (benchmarks/_botorch.py; imported here: torch is optional)."""
    from _botorch import run_botorch as run

    return run(name, seed, infill, q=batch)


def summary(values):
    v = np.asarray(values, dtype=float)
    if not v.size or np.all(np.isnan(v)):
        return "-"
    return f"{np.median(v):.4f} ({v.min():.4f}-{v.max():.4f})"


def _options(pairs):
    out = {}
    for pair in pairs:
        key, _, value = pair.partition("=")
        out[key] = json.loads(value)
    return out


def _stats(values):
    v = np.asarray(values, dtype=float)
    return dict(median=float(np.median(v)), min=float(v.min()), max=float(v.max()),
                seeds=[float(x) for x in v])


def _problem_row(name, args, runs, same, ten, bo):
    """One problem's figures: every method's hypervolume ratio and seconds per iteration."""
    dim = PROBLEMS[name][0]
    budget = 11 * dim - 5 + args.infill
    row = dict(problem=name, set=next((k for k, v in SETS.items() if name in v), "other"),
               d=dim, m=num_objectives(name), c=num_constraints(name), budget=budget,
               bound=float(best_front_hypervolume(name, budget)))
    if runs:
        row.update(driver=_stats([r["hv"] for r in runs]),
                   given_doe=float(np.median([r["bound_doe"] for r in runs])),
                   driver_s_per_it=float(np.mean([r["per_iteration"] for r in runs])),
                   driver_feasible=float(np.median([r["feasible"] for r in runs])))
    if same:
        row.update(nsga2_same=_stats(same), nsga2_10x=_stats(ten))
    if bo:
        row.update(botorch=_stats([r["hv"] for r in bo]),
                   botorch_s_per_it=float(np.mean([r["per_iteration"] for r in bo])),
                   botorch_cpu_s_per_it=float(np.mean([r["cpu_per_iteration"] for r in bo])))
    if runs and same:
        med, target = row["driver"]["median"], row["nsga2_10x"]["median"]
        allows = row["given_doe"]
        row["meets_nsga2_10x"] = bool(med >= target or (np.isfinite(allows)
                                                        and med >= allows * (1 - 1e-3)))
    if runs and bo:
        row["meets_botorch"] = bool(row["driver"]["median"] >= row["botorch"]["median"])
    return row


def _line(row):
    def cell(key):
        return summary(row[key]["seeds"]) if key in row else "-"

    speed = " ".join(f"{row[k]:.2f}" for k in ("driver_s_per_it", "botorch_s_per_it")
                     if k in row)
    flags = [k[6:] for k in ("meets_nsga2_10x", "meets_botorch") if row.get(k) is False]
    return (f"{row['problem']:<14} {row['set']:<6} | {cell('driver'):>22} | "
            f"{cell('botorch'):>22} | {cell('nsga2_same'):>22} | {cell('nsga2_10x'):>22} | "
            f"{row['bound']:.4f} ({row.get('given_doe', np.nan):.4f}) | s/it {speed}"
            + (f"  below: {', '.join(flags)}" if flags else ""))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--infill", type=int, default=100)
    parser.add_argument("--batch", type=int, default=1, help="designs per iteration (q)")
    parser.add_argument("--problems", default="tuning,test",
                        help="comma-separated names, or 'tuning' / 'test' (the sets)")
    parser.add_argument("--method", default="driver,nsga2",
                        help="comma-separated: driver, nsga2, botorch")
    parser.add_argument("--option", action="append", default=[],
                        help="driver option name=JSON value (repeatable)")
    parser.add_argument("--jobs", type=int, default=1, help="runs at a time")
    parser.add_argument("--json", default=None,
                        help="where to write the record (default benchmarks/results/"
                             "mobo_<problems>.json; 'none': not written)")
    args = parser.parse_args()
    names = [n for part in args.problems.split(",") for n in SETS.get(part, [part])]
    unknown = [n for n in names if n not in PROBLEMS]
    methods = args.method.split(",")
    if unknown or set(methods) - {"driver", "nsga2", "botorch"}:
        parser.error(f"unknown problems {unknown} or methods {methods} (problems: "
                     f"{sorted(PROBLEMS)}; methods: driver, nsga2, botorch)")
    options = _options(args.option)
    print(f"driver options: {options or 'defaults'}; seeds 0-{args.seeds - 1}; "
          f"infill {args.infill}; batch {args.batch}; methods {methods}")
    print(f"{'problem':<14} {'set':<6} | {'MOBO HV/true':>22} | {'BoTorch qLogNEHVI':>22} | "
          f"{'NSGA-II same':>22} | {'NSGA-II 10x':>22} | bound (given DoE) | s/it")
    rows = []
    seeds = range(args.seeds)
    path = None if args.json == "none" else pathlib.Path(
        args.json or RESULTS / f"mobo_{args.problems.replace(',', '_')}"
        f"{'_q' + str(args.batch) if args.batch > 1 else ''}.json")
    settings = dict(seeds=args.seeds, infill=args.infill, batch=args.batch,
                    methods=methods, options=options, jobs=args.jobs)
    with ProcessPoolExecutor(args.jobs) as pool:
        for name in names:
            budget = 11 * PROBLEMS[name][0] - 5 + args.infill
            runs = [pool.submit(run_driver, name, s, args.infill, options, args.batch)
                    for s in seeds] if "driver" in methods else []
            bo = [pool.submit(run_botorch, name, s, args.infill, args.batch)
                  for s in seeds] if "botorch" in methods else []
            same = ten = []
            if "nsga2" in methods:
                same = [run_nsga2(name, s, budget, 20) for s in seeds]
                ten = [run_nsga2(name, s, 10 * budget, 50) for s in seeds]
            row = _problem_row(name, args, [f.result() for f in runs], same, ten,
                               [f.result() for f in bo])
            rows.append(row)
            print(_line(row), flush=True)
            # after every problem: an interrupted run keeps what it measured
            write_record(path, "bench_mobo", dict(settings, problems=names), rows,
                         complete=len(rows) == len(names))


if __name__ == "__main__":
    main()
