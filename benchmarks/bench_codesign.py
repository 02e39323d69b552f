"""Benchmark: the full paper-scale co-design run and where its time goes.

Runs ``uas_codesign_mdao.study.run`` (default: the paper's 39 initial designs, 100
infills and 5 validations, i.e. 144 designs and 288 trajectory optimizations) and
prints, from the same run:

* wall time of the driver run, and of the report (default design and the three
  chosen designs re-solved for the figures);
* the split: aero chain (geometry, lattice, coefficients, stability), the two
  trajectory components, and the driver's own surrogate fits and acquisition;
* the baseline measured in the same run: the model evaluations alone, and the ratio
  run / model evaluations (the driver's overhead factor).

Target (issue 5): <= 10 minutes on the 2-core development machine.

Run: ``python3 benchmarks/bench_codesign.py [--initial 39] [--infill 100] [--validate 5]
[--coefficient-model paper]``
"""

import argparse
import collections
import tempfile
import time

from uas_codesign_mdao import components, study

TIMES = collections.Counter()


def _timed(cls, label):
    compute = cls.compute

    def wrapper(self, *args, **kwargs):
        t0 = time.perf_counter()
        try:
            return compute(self, *args, **kwargs)
        finally:
            TIMES[label] += time.perf_counter() - t0

    cls.compute = wrapper


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--initial", type=int, default=39)
    parser.add_argument("--infill", type=int, default=100)
    parser.add_argument("--validate", type=int, default=5)
    parser.add_argument("--coefficient-model", default="paper", choices=("paper", "vlm"))
    args = parser.parse_args()
    for cls in (components.GeometryComp, components.VortexLatticeComp,
                components.AeroCoefficientsComp, components.StabilityComp):
        _timed(cls, "aero chain")
    _timed(components.TrajectoryComp, "trajectories")
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        summary = study.run(f"{tmp}/run", n_initial=args.initial, max_infill=args.infill,
                            n_validate=args.validate,
                            coefficient_model=args.coefficient_model, progress=False)
        total = time.perf_counter() - t0
        driver = study._load_json(f"{tmp}/run/driver.json")
    fit = sum(t["fit"] for t in driver["timing"])
    acq = sum(t["acquisition"] for t in driver["timing"])
    run_wall = summary["wall_time_s"]
    model = TIMES["aero chain"] + TIMES["trajectories"]
    print(f"designs evaluated: {summary['n_evaluations']} ({summary['n_failed']} failed, "
          f"{summary['n_infeasible']} unstable), Pareto designs {len(summary['pareto'])}")
    print(f"driver run        {run_wall:8.1f} s  ({run_wall / 60:.1f} min; target <= 10 min)")
    print(f"  aero chain      {TIMES['aero chain']:8.1f} s  (including the report's)")
    print(f"  trajectories    {TIMES['trajectories']:8.1f} s  (including the report's)")
    print(f"  surrogate fits  {fit:8.1f} s")
    print(f"  acquisition     {acq:8.1f} s")
    print(f"report            {total - run_wall:8.1f} s")
    print(f"total             {total:8.1f} s; model evaluations {model:.1f} s; "
          f"run / model evaluations {total / model:.2f}x")


if __name__ == "__main__":
    main()
