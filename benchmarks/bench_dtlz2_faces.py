"""Benchmark: where the driver's infills go on DTLZ2, and what its face designs are worth.

DTLZ2 (d = 4, m = 2): f1 = (1 + g) cos(pi x1 / 2), f2 = (1 + g) sin(pi x1 / 2) with
g = sum (x_i - 0.5)^2. On the faces x1 = 0 and x1 = 1 one objective is identically zero,
and only there do the front's two ends lie (at g = 0). One run of the driver at its
defaults (seed 0, 100 infills, no validations, reference point (1.1, 1.1)) prints every
infill on a face, its g, its hypervolume gain, and the hypervolume with and without the
face infills, so that the infills on faces can be told apart: the ones that found the
front's ends, and the dominated ones (a face design with a larger g than the best one on
that face adds nothing).

The figures go to the screen and to ``--json`` (default
``benchmarks/results/dtlz2_faces.json``), which docs/mobo.md quotes.

Run: ``python3 benchmarks/bench_dtlz2_faces.py [--seed 0] [--infill 100] [--json path|none]``
"""

import argparse
import pathlib
import tempfile

import numpy as np
from _common import write_record
from threadpoolctl import threadpool_limits

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.pareto import hypervolume, non_dominated
from uas_codesign_mdao.drivers.problems import PROBLEMS, build_problem, true_hypervolume


def _hv(F, ref):
    return hypervolume(F[non_dominated(F)], ref) if len(F) else 0.0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--infill", type=int, default=100)
    parser.add_argument("--json", default=str(pathlib.Path(__file__).parent / "results"
                                              / "dtlz2_faces.json"))
    args = parser.parse_args()
    ref = PROBLEMS["dtlz2"][1]
    with threadpool_limits(1), tempfile.TemporaryDirectory() as tmp:
        driver = MultiObjectiveBayesianDriver(max_infill=args.infill, seed=args.seed,
                                              ref_point=ref, n_validate=0,
                                              ledger_file=f"{tmp}/ledger.jsonl")
        prob, _ = build_problem("dtlz2", driver)
        prob.run_driver()
    ev = driver.evaluations
    X = np.array([e["x"] for e in ev])
    F = np.array([e["F"] for e in ev])
    infill = np.array([e["phase"] == "infill" for e in ev])
    on_face = infill & ((X[:, 0] <= 1e-9) | (X[:, 0] >= 1.0 - 1e-9))
    g = np.sum((X[:, 1:] - 0.5) ** 2, axis=1)
    hv = np.array([_hv(F[:i + 1], ref) for i in range(len(F))])
    gain = np.diff(np.concatenate([[0.0], hv]))
    true = true_hypervolume("dtlz2")
    rows = [dict(index=int(i), iteration=int(i - np.argmax(infill) + 1),
                 face="x1 = 0" if X[i, 0] < 0.5 else "x1 = 1", g=float(g[i]),
                 f1=float(F[i, 0]), f2=float(F[i, 1]), hv_gain=float(gain[i]),
                 hv_gain_share=float(gain[i] / true)) for i in np.flatnonzero(on_face)]
    print(f"DTLZ2, seed {args.seed}: {int(infill.sum())} infills, {len(rows)} on the faces")
    print(f"{'iteration':>9} {'face':>7} {'g':>8} {'f1':>8} {'f2':>8} {'HV gain':>10}")
    for r in rows:
        print(f"{r['iteration']:9d} {r['face']:>7} {r['g']:8.4f} {r['f1']:8.4f} "
              f"{r['f2']:8.4f} {r['hv_gain']:10.2e}")
    gaining = [r for r in rows if r["hv_gain"] > 1e-12]
    without = _hv(F[~on_face], ref)
    summary = dict(infills=int(infill.sum()), on_faces=len(rows), gaining=len(gaining),
                   dominated=len(rows) - len(gaining),
                   gain_share=float(sum(r["hv_gain"] for r in gaining) / true),
                   hv_ratio=float(hv[-1] / true), hv_ratio_without_faces=float(without / true),
                   interior_gaining=int(np.sum((gain > 1e-12) & infill & ~on_face)),
                   best_g_face=float(min(r["g"] for r in rows)) if rows else None,
                   dominated_g_min=float(min(r["g"] for r in rows if r not in gaining))
                   if len(rows) > len(gaining) else None)
    print(f"{summary['gaining']} face infills gained hypervolume "
          f"({summary['gain_share']:.1%} of the true front's), {summary['dominated']} are "
          f"dominated; hypervolume / true {summary['hv_ratio']:.4f}, without the face "
          f"infills {summary['hv_ratio_without_faces']:.4f}")
    write_record(None if args.json == "none" else args.json, "bench_dtlz2_faces",
                 dict(seed=args.seed, infill=args.infill, ref_point=list(ref),
                      driver_options="defaults"), rows, summary=summary)


if __name__ == "__main__":
    main()
