"""Benchmark: the nested trajectory solve, ours against the paper's way of solving it.

For the default survey mission and several coefficient sets, both objectives, this
prints in one run:

* ours: IPOPT with exact derivatives (Hessian included) on the lifted NLP, cold from
  the Fourier guess, and warm from a neighbouring design's solution (kL 3 % off);
* ours with CasADi's own (interpreted) Jacobian and Hessian instead of the structured,
  compiled grid-point blocks (``derivatives='casadi'``), cold, to show what they buy;
* the baseline: the paper's way (fmincon's SQP with finite-difference gradients),
  here SciPy's SLSQP without analytic Jacobians, on the same NLP without lifting
  (57 variables), from the same Fourier guess;
* median wall time per solve, iterations, objective, and the ratio baseline / ours.

Target: median <= 2 s cold and <= 1 s warm on one core, >= 5x faster
than the finite-difference SQP, same optimum within 0.1 %.

The figures go to the screen and to ``--json`` (default
``benchmarks/results/trajectory.json``), which docs/trajectories.md renders.

Run: ``python3 benchmarks/bench_trajectory.py [--quick] [--no-baseline] [--json path|none]``
"""

import argparse
import pathlib
import time

import numpy as np
from _common import write_record
from scipy.optimize import minimize
from threadpoolctl import threadpool_limits

from uas_codesign_mdao.flight import TrajectoryOptimizer, coefficient_vector

#: the default design as the aero chain computes it (profile drag, the lattice's
#: zero-lift angle [rad] and polar, full leading-edge suction), and sets around it
DEFAULT = dict(kL=0.5178, kD=0.001909, k_l=0.1257, k_m=0.0855, k_n=0.00613,
               alpha_0=0.01548, kDi=0.528, suction=1.0)
SETS = {
    "A aero default": DEFAULT,
    "B prototype": dict(kL=0.49, kD=2.66e-4, k_l=4.29e-2, k_m=1.46e-2, k_n=2.3e-3),
    "C kL x0.8": dict(DEFAULT, kL=0.8 * DEFAULT["kL"]),
    "D kL x1.2 kD x1.5": dict(DEFAULT, kL=1.2 * DEFAULT["kL"], kD=1.5 * DEFAULT["kD"]),
    "E vlm torques": dict(DEFAULT, k_l=0.0165, k_m=0.00862, k_n=-0.00124),
    "F paper's model": dict(kL=0.5178, kD=0.02527, k_l=0.1257, k_m=0.0855, k_n=0.00613),
}


def slsqp_baseline(opt, k, margin, max_iter=300):
    """SLSQP with finite-difference gradients on the unlifted NLP (the paper's way).

    It solves once, with the limit margin our solve ended with after its fine-grid
    refinements, so both optima belong to the same NLP (and SLSQP's time is one solve).
    """
    guess = opt.initial_guess(k)
    kvec = coefficient_vector(k)
    data = opt.problem_data(kvec, guess, margin=margin)
    fg = opt.nlp.functions
    x0, p = np.asarray(data["x0"]).ravel(), data["p"]
    lbx, ubx = data["lbx"], data["ubx"]
    free = lbx < ubx
    xfix = x0.copy()
    xfix[~free] = lbx[~free]
    lbg, ubg = data["lbg"], data["ubg"]
    eq = np.isclose(lbg, ubg)
    lo = ~eq & np.isfinite(lbg)
    hi = ~eq & np.isfinite(ubg)

    def full(y):
        x = xfix.copy()
        x[free] = y
        return x

    cache = {}

    def evaluate(y):
        key = y.tobytes()
        if key not in cache:
            f, g = fg(full(y), p)
            cache.clear()
            cache[key] = (float(f), np.array(g).ravel())
        return cache[key]

    cons = [
        {"type": "eq", "fun": lambda y: evaluate(y)[1][eq] - lbg[eq]},
        {"type": "ineq", "fun": lambda y: np.concatenate(
            [evaluate(y)[1][lo] - lbg[lo], ubg[hi] - evaluate(y)[1][hi]])},
    ]
    bounds = list(zip(np.where(np.isfinite(lbx[free]), lbx[free], None),
                      np.where(np.isfinite(ubx[free]), ubx[free], None)))
    t0 = time.perf_counter()
    res = minimize(lambda y: evaluate(y)[0], x0[free], method="SLSQP", bounds=bounds,
                   constraints=cons, options={"maxiter": max_iter, "ftol": 1e-9})
    elapsed = time.perf_counter() - t0
    z = full(res.x) * data["D"]
    J = float(opt.nlp.evaluate(z, kvec)[0])
    return res.success, res.nit, elapsed, J


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="two coefficient sets only")
    parser.add_argument("--no-baseline", action="store_true", help="skip SLSQP")
    parser.add_argument("--objective", choices=("effectiveness", "efficiency"),
                        help="one objective only (default: both)")
    parser.add_argument("--json", default=str(pathlib.Path(__file__).parent / "results"
                                              / "trajectory.json"),
                        help="where to write the record ('none': not written)")
    args = parser.parse_args()
    sets = dict(list(SETS.items())[:2]) if args.quick else SETS
    rows, summaries = [], []
    with threadpool_limits(1):  # one core, as the targets say
        for objective in [args.objective] if args.objective else ("effectiveness",
                                                                   "efficiency"):
            t0 = time.perf_counter()
            opt = TrajectoryOptimizer(objective=objective)
            build = time.perf_counter() - t0
            base = None if args.no_baseline else TrajectoryOptimizer(objective=objective,
                                                                      lifted=False)
            plain = TrajectoryOptimizer(objective=objective, derivatives="casadi")
            print(f"\n== {objective} (NLP build {build:.1f} s, once per process) ==")
            print(f"{'set':<18} | {'cold s':>7} {'its':>4} | {'warm s':>6} {'its':>4} | "
                  f"{'objective':>10} {'T_f s':>7} {'E N s':>7} | {'AD s':>5} | "
                  f"{'SLSQP-FD s':>10} {'its':>4}"
                  f" {'objective':>10} | {'ratio':>6}")
            cold_t, warm_t, ratios, plain_t = [], [], [], []
            for name, k in sets.items():
                cold = opt.solve(k)
                near = dict(k, kL=1.03 * k["kL"])
                neighbour = opt.solve(near, initial_guess=cold) if cold.success else None
                warm = opt.solve(k, initial_guess=neighbour) if neighbour is not None else None
                cold_t.append(cold.solve_time)
                row = dict(objective=objective, set=name, cold_s=cold.solve_time,
                           cold_iterations=cold.iterations, success=bool(cold.success),
                           objective_value=cold.objective_value,
                           flight_time=cold.flight_time, J_energy=cold.J_energy,
                           warm_s=warm.solve_time if warm else None,
                           warm_iterations=warm.iterations if warm else None)
                rows.append(row)
                if warm is not None:
                    warm_t.append(warm.solve_time)
                line = (f"{name:<18} | {cold.solve_time:7.2f} {cold.iterations:4d} | "
                        + (f"{warm.solve_time:6.2f} {warm.iterations:4d}" if warm else
                           f"{'-':>6} {'-':>4}")
                        + f" | {cold.objective_value:10.5f} {cold.flight_time:7.3f} "
                          f"{cold.J_energy:7.2f}" + ("" if cold.success else " FAILED"))
                ad = plain.solve(k)
                plain_t.append(ad.solve_time)
                row["casadi_ad_s"] = ad.solve_time
                line += f" | {ad.solve_time:5.2f}"
                if base is not None:
                    ok, nit, t_b, J_b = slsqp_baseline(base, k, cold.margin)
                    gap = (J_b - cold.objective_value) / abs(cold.objective_value)
                    ratios.append(t_b / cold.solve_time)
                    row.update(slsqp_s=t_b, slsqp_iterations=nit, slsqp_success=bool(ok),
                               slsqp_objective=J_b, slsqp_gap=gap,
                               slsqp_ratio=t_b / cold.solve_time)
                    line += (f" | {t_b:10.2f} {nit:4d} {J_b:10.5f} | {t_b / cold.solve_time:5.1f}x"
                             + ("" if ok else " (SLSQP failed)") + f"  gap {gap:+.2%}")
                print(line, flush=True)
            print(f"median cold {np.median(cold_t):.2f} s, warm "
                  f"{np.median(warm_t) if warm_t else float('nan'):.2f} s, CasADi AD cold "
                  f"{np.median(plain_t):.2f} s ({np.median(plain_t) / np.median(cold_t):.1f}x)"
                  + (f", SLSQP-FD / ours median {np.median(ratios):.1f}x" if ratios else ""))
            its = [r["cold_iterations"] for r in rows if r["objective"] == objective]
            gaps = [r["slsqp_gap"] for r in rows
                    if r["objective"] == objective and "slsqp_gap" in r]
            summaries.append(dict(
                objective=objective, build_s=build, cold_s=float(np.median(cold_t)),
                cold_iterations_min=int(min(its)), cold_iterations_max=int(max(its)),
                warm_s=float(np.median(warm_t)) if warm_t else None,
                casadi_ad_s=float(np.median(plain_t)),
                casadi_ad_ratio=float(np.median(plain_t) / np.median(cold_t)),
                slsqp_ratio=float(np.median(ratios)) if ratios else None,
                slsqp_gap_max=float(max(gaps)) if gaps else None,
                slsqp_gap_min=float(min(gaps)) if gaps else None))
    write_record(None if args.json == "none" else args.json, "bench_trajectory",
                 dict(sets=list(sets), baseline=not args.no_baseline, threads=1), rows,
                 summary=summaries)


if __name__ == "__main__":
    main()
