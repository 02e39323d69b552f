"""Benchmark: the MOBO driver's own time per iteration (surrogate fits + acquisition).

On problems with known fronts, at the co-design's budget (39 initial designs, 100
infills: 139 points at the end), one design per iteration (``batch_size=1``) and two
(``batch_size=2``, the co-design's default), in one process, with the co-design's
kernel and acquisition seeding (``codesign.PAPER_DRIVER_OPTIONS``):

* SRN (Srinivas & Deb, 2 variables, 2 constraints);
* SRN with four more constraints, inactive on the whole domain (``x1 <= 25``, ``x2 <=
  25``, ``x1 + x2 <= 45`` and ``x1 - x2 <= 45``): six constraints, the same front, so
  the same hypervolume is expected and the surrogates' cost of more constraints shows.

It prints per iteration the median and mean of fit + acquisition and of each, the
largest, and the hypervolume over the true front's (reference point (250, 0)).

Target: at most 0.5 s per iteration with two constraints, 1 s with six.

With ``--workers 2`` (what ``study.run`` uses on two cores) the likelihood starts are
spread over two processes.

Run: ``python3 benchmarks/bench_driver_overhead.py [--infill 100] [--initial 39]
[--workers 1,2] [--batches 1,2]``
"""

import argparse
import tempfile
import time

import numpy as np
import openmdao.api as om

from uas_codesign_mdao.codesign import PAPER_DRIVER_OPTIONS
from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.problems import PROBLEMS, build_problem, true_hypervolume


def run(extra, batch, workers, args, ledger):
    driver = MultiObjectiveBayesianDriver(n_initial=args.initial, max_infill=args.infill,
                                          batch_size=batch, seed=0, n_validate=0,
                                          workers=workers,
                                          ref_point=list(PROBLEMS["srn"][1]),
                                          ledger_file=ledger,
                                          # the co-design's kernel and seeding: this
                                          # is its driver's overhead
                                          **PAPER_DRIVER_OPTIONS)
    if extra:
        prob, _ = build_problem("srn", driver=driver, setup=False)
        prob.model.add_subsystem("more", om.ExecComp(
            ["h = [x[0] - 25.0, x[1] - 25.0, x[0] + x[1] - 45.0, x[0] - x[1] - 45.0]"],
            x=np.full(2, 0.5), h=np.zeros(4)), promotes=["*"])
        prob.model.add_constraint("h", upper=0.0)
        prob.setup()
    else:
        prob, _ = build_problem("srn", driver=driver)
    t0 = time.perf_counter()
    prob.run_driver()
    wall = time.perf_counter() - t0
    d = prob.driver
    timing = d.timing[1:]
    fit = np.array([t["fit"] for t in timing])
    acq = np.array([t["acquisition"] for t in timing])
    return dict(constraints=d.layout.n_con, batch=batch, workers=workers, wall=wall, fit=fit,
                acq=acq, hv=d.hv_history[-1] / true_hypervolume("srn"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--initial", type=int, default=39)
    parser.add_argument("--infill", type=int, default=100)
    parser.add_argument("--workers", default="1,2",
                        help="worker counts to run (the likelihood fits are spread over them)")
    parser.add_argument("--batches", default="1,2", help="batch sizes to run")
    args = parser.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for extra in (False, True):
            for batch in [int(b) for b in args.batches.split(",")]:
                for workers in [int(w) for w in args.workers.split(",")]:
                    rows.append(run(extra, batch, workers, args,
                                    f"{tmp}/l{extra}{batch}{workers}.jsonl"))
    print(f"SRN, {args.initial} initial designs + {args.infill} infills, seed 0; seconds per "
          "iteration")
    print("constraints  batch  workers  fit+acq median  mean   max | fit mean  acq mean | "
          "HV / true  wall")
    for r in rows:
        both = r["fit"] + r["acq"]
        print(f"{r['constraints']:11d}  {r['batch']:5d}  {r['workers']:7d}  "
              f"{np.median(both):14.3f}  "
              f"{both.mean():5.3f}  {both.max():5.2f} | {r['fit'].mean():8.3f}  "
              f"{r['acq'].mean():8.3f} | {r['hv']:9.4f}  {r['wall']:5.1f}")


if __name__ == "__main__":
    main()
