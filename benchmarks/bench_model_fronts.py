"""Benchmark: the paper-scale co-design under each flat-model variant, and the sequential design.

``study.run``'s defaults (seed 0, the paper's budget) with one aircraft-model setting
changed per run: the lattice's own torque coefficients (``coefficient_model='vlm'``),
eq. 6a's tilt instead of the drag polar (``leading_edge_suction=0``) and the paper's
flat model as written (``drag_model='paper', zero_lift_angle='none',
leading_edge_suction=0``); the default model's run is bench_codesign's (record
``codesign.json``). Per run: the counts, the Pareto front's two ends, the default
design's objectives (bench_codesign's ``study_record``). Then the sequential design
(``uas-codesign sequential``: maximum flat-model L/D at 22 m/s under the stability
constraints, then its trajectories) with the default model.

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/bench_model_fronts.py
[--models vlm,tilt,paper] [--json benchmarks/results/model_fronts.json]`` (about 1.5 min
per run on two cores).
"""

import argparse
import json
import pathlib
import tempfile
import time

from _common import write_record
from bench_codesign import study_record

from uas_codesign_mdao import study
from uas_codesign_mdao.codesign import build_sequential, design_of

MODELS = {"vlm": dict(coefficient_model="vlm"),
          "tilt": dict(leading_edge_suction=0.0),
          "paper": dict(drag_model="paper", zero_lift_angle="none", leading_edge_suction=0.0)}


def front_run(name, settings, seed):
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        study.run(f"{tmp}/run", seed=seed, progress=False, figures=False, **settings)
        wall = time.perf_counter() - t0
        driver = json.loads(pathlib.Path(f"{tmp}/run/driver.json").read_text())
        summary = json.loads(pathlib.Path(f"{tmp}/run/summary.json").read_text())
    return dict(model=name, settings=settings, seconds=wall,
                study=study_record(summary, driver))


def sequential():
    prob = build_sequential()
    prob.run_model()
    return dict(design_of(prob), converged=bool(prob.model.airframe.problem.driver.result.success),
                LD_cruise=float(prob.get_val("LD_cruise")[0]),
                LD_max=float(prob.get_val("LD_max")[0]),
                J_energy=float(prob.get_val("J_energy")[0]),
                J_time=float(prob.get_val("J_time")[0]))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--models", default=",".join(MODELS))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", default=None, help="write the record to this JSON file")
    args = parser.parse_args()
    rows = []
    for name in args.models.split(","):
        row = front_run(name, MODELS[name], args.seed)
        rows.append(row)
        s = row["study"]
        print(f"{name}: {s['n_pareto']} Pareto designs of {s['n_evaluations']}; energy end "
              f"{s['chosen']['best J_energy']['J_energy']:.2f} N s, time end "
              f"{s['chosen']['best J_time']['J_time']:.3f} s; default design "
              f"{s['default']['J_energy']:.2f} N s, {s['default']['J_time']:.3f} s "
              f"({row['seconds']:.0f} s)")
        write_record(args.json, "bench_model_fronts", dict(seed=args.seed), rows)
    seq = sequential()
    print(f"sequential: {seq}")
    write_record(args.json, "bench_model_fronts", dict(seed=args.seed), rows, sequential=seq)


if __name__ == "__main__":
    main()
