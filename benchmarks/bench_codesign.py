"""Benchmark: the paper-scale co-design run, where its time goes, old behaviour vs new defaults.

Runs ``uas_codesign_mdao.study.run`` (default: the paper's 39 initial designs, 100
infills and 5 validations, i.e. 144 designs and 288 trajectory optimizations) twice in
one process, one after the other, report and figures included:

* ``before``: the earlier defaults: one worker, one design per infill
  iteration, every trajectory optimization started cold
  (``workers=1, batch_size=1, warm_start=False``);
* ``after``: ``study.run``'s defaults (every usable core, batches of
  ``DriverSpec.batch_size``, warm starts across designs).

For each it prints the wall time and its split: the aero chain and the trajectory
optimizations (seconds of compute summed over every process that ran them: the
workers' time is counted too), the surrogate fits, the acquisition, the DoE, infill and
validation evaluations (wall), and the report (the rest: building the problem, the
default design and the chosen designs re-solved, the figures); the hypervolume of the
evaluated front (model units, reference point of each run's own DoE); and the ratio of
the run's wall time to one cold evaluation of the default design (aero chain and both
trajectory optimizations, the NLPs already built) measured in the same process.

Target: ``after`` at most 2 minutes on the 2-core machine, hypervolume within
1 % of ``before``.

The figures go to the screen and to ``--json`` (default
``benchmarks/results/codesign.json``), which docs/codesign.md renders.

Run: ``python3 benchmarks/bench_codesign.py [--initial 39] [--infill 100] [--validate 5]
[--seed 0] [--only after] [--json path|none]``
"""

import argparse
import json
import multiprocessing
import pathlib
import tempfile
import time

from _common import write_record

from uas_codesign_mdao import components, study
from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import evaluate_design
from uas_codesign_mdao.execution import usable_cores
from uas_codesign_mdao.flight import OPTIMIZERS

# compute seconds per kind, shared with the forked workers (fork inherits the mapping)
TIMES = {"aero chain": multiprocessing.Value("d", 0.0),
         "trajectories": multiprocessing.Value("d", 0.0)}


def _timed(cls, label):
    compute = cls.compute

    def wrapper(self, *args, **kwargs):
        t0 = time.perf_counter()
        try:
            return compute(self, *args, **kwargs)
        finally:
            with TIMES[label].get_lock():
                TIMES[label].value += time.perf_counter() - t0

    cls.compute = wrapper


def cold_evaluation():
    """Seconds of one cold evaluation of the default design (NLPs built beforehand)."""
    evaluate_design(NAMED_DESIGNS["default"])  # builds the NLPs
    OPTIMIZERS.forget_solves()  # a real cold solve, not the cached one
    t0 = time.perf_counter()
    result = evaluate_design(NAMED_DESIGNS["default"])
    elapsed = time.perf_counter() - t0
    if not result["success"]:
        raise SystemExit(f"the default design failed: {result['message']}")
    return elapsed


def _span(points):
    """(min, max) of J_energy and of J_time over ``points`` (dicts or F pairs)."""
    F = [(p["J_energy"], p["J_time"]) if isinstance(p, dict) else p for p in points]
    if not F:
        return None
    e, t = zip(*F)
    return dict(J_energy=[min(e), max(e)], J_time=[min(t), max(t)])


def study_record(summary, driver):
    """What the docs quote of a run: counts, the default and chosen designs, fronts."""
    validated = set(driver["validated_index"])
    return dict(
        n_evaluations=summary["n_evaluations"], n_failed=summary["n_failed"],
        n_infeasible=summary["n_infeasible"], n_pareto=len(summary["pareto"]),
        dominates_default=len(summary["dominates_default"]),
        default=summary["default"], chosen=summary["chosen"],
        pareto_span=_span(summary["pareto"]),
        time_spread=(max(p["J_time"] for p in summary["pareto"])
                     / min(p["J_time"] for p in summary["pareto"]) - 1.0),
        predicted_span=_span(driver["predicted_front"]),
        validated_span=_span([e["F"] for e in driver["evaluations"]
                              if e["index"] in validated and e["success"]]),
        wall_time_s=summary["wall_time_s"])


def run(label, args, **settings):
    for value in TIMES.values():
        value.value = 0.0
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        summary = study.run(f"{tmp}/run", n_initial=args.initial, max_infill=args.infill,
                            n_validate=args.validate, seed=args.seed, progress=False,
                            **settings)
        total = time.perf_counter() - t0
        driver = json.loads(pathlib.Path(f"{tmp}/run/driver.json").read_text())
        study_summary = json.loads(pathlib.Path(f"{tmp}/run/summary.json").read_text())
    timing = driver["timing"]
    evaluation = {"doe": timing[0]["evaluation"],
                  "infill": sum(t["evaluation"] for t in timing[1:-1]),
                  "validation": timing[-1]["evaluation"]}
    iterations = len(timing) - 2
    fit = sum(t["fit"] for t in timing)
    acquisition = sum(t["acquisition"] for t in timing)
    return dict(label=label, settings=settings, total=total, driver=summary["wall_time_s"],
                study=study_record(study_summary, driver),
                fit=fit, acquisition=acquisition, evaluation=evaluation,
                iterations=iterations, overhead=(fit + acquisition) / max(iterations, 1),
                aero=TIMES["aero chain"].value, trajectories=TIMES["trajectories"].value,
                hv=summary["hypervolume"], failed=summary["n_failed"],
                n=summary["n_evaluations"], workers=settings.get("workers") or
                usable_cores())


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--initial", type=int, default=39)
    parser.add_argument("--infill", type=int, default=100)
    parser.add_argument("--validate", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--only", choices=("before", "after"), default=None)
    parser.add_argument("--json", default=str(pathlib.Path(__file__).parent / "results"
                                              / "codesign.json"),
                        help="where to write the record ('none': not written)")
    args = parser.parse_args()
    for cls in (components.GeometryComp, components.VortexLatticeComp,
                components.AeroCoefficientsComp, components.StabilityComp):
        _timed(cls, "aero chain")
    _timed(components.TrajectoryComp, "trajectories")
    cold = cold_evaluation()
    variants = [("before", dict(workers=1, batch_size=1, warm_start=False)),
                ("after", {})]
    rows = [run(label, args, **settings) for label, settings in variants
            if args.only in (None, label)]
    n = args.initial + args.infill + args.validate
    print(f"paper co-design, seed {args.seed}: {args.initial} DoE + {args.infill} infill + "
          f"{args.validate} validation = {n} designs; {usable_cores()} usable cores")
    print(f"one cold evaluation of the default design: {cold:.2f} s")
    print(f"{'':34s}" + "".join(f"{r['label']:>12s}" for r in rows))
    lines = [
        ("settings", lambda r: ", ".join(f"{k}={v}" for k, v in r["settings"].items())
         or "defaults"),
        ("workers", lambda r: f"{r['workers']}"),
        ("wall time, total [s]", lambda r: f"{r['total']:.1f}"),
        ("  driver run [s]", lambda r: f"{r['driver']:.1f}"),
        ("    DoE evaluations (wall) [s]", lambda r: f"{r['evaluation']['doe']:.1f}"),
        ("    infill evaluations (wall) [s]", lambda r: f"{r['evaluation']['infill']:.1f}"),
        ("    validations (wall) [s]", lambda r: f"{r['evaluation']['validation']:.1f}"),
        ("    surrogate fits [s]", lambda r: f"{r['fit']:.1f}"),
        ("    acquisition [s]", lambda r: f"{r['acquisition']:.1f}"),
        ("  report, set-up, figures [s]", lambda r: f"{r['total'] - r['driver']:.1f}"),
        ("aero chain (compute, all procs) [s]", lambda r: f"{r['aero']:.1f}"),
        ("trajectories (compute, all procs) [s]", lambda r: f"{r['trajectories']:.1f}"),
        ("infill iterations", lambda r: f"{r['iterations']}"),
        ("fit + acquisition per iteration [s]", lambda r: f"{r['overhead']:.2f}"),
        ("failed evaluations", lambda r: f"{r['failed']} of {r['n']}"),
        ("hypervolume", lambda r: f"{r['hv']:.6g}"),
        ("total / one cold evaluation", lambda r: f"{r['total'] / cold:.0f}"),
    ]
    for name, fmt in lines:
        cells = [fmt(r) for r in rows]
        if name == "settings":
            for r, c in zip(rows, cells):
                print(f"  {r['label']}: {c}")
            continue
        print(f"{name:34s}" + "".join(f"{c:>12s}" for c in cells))
    if len(rows) == 2:
        before, after = rows
        print(f"after / before: wall {after['total'] / before['total']:.3f} "
              f"({before['total'] / after['total']:.2f}x faster), hypervolume "
              f"{after['hv'] / before['hv']:.4f}")
    for r in rows:
        r["report"] = r["total"] - r["driver"]
        r["total_per_cold"] = r["total"] / cold
        r["settings"] = {k: str(v) for k, v in r["settings"].items()}
    extra = {}
    if len(rows) == 2:
        extra = dict(speedup=rows[0]["total"] / rows[1]["total"],
                     hv_ratio=rows[1]["hv"] / rows[0]["hv"])
    write_record(None if args.json == "none" else args.json, "bench_codesign",
                 dict(initial=args.initial, infill=args.infill, validate=args.validate,
                      seed=args.seed, usable_cores=usable_cores()), rows,
                 cold_evaluation_s=cold, **extra)


if __name__ == "__main__":
    main()
