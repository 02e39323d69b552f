"""Benchmark: how far each cold start is from flyable, on every suite mission.

For every mission of the suite (``suite_missions()``) and the default design (the
co-design's aero chain), this builds the starts of the trajectory NLP and measures
their limit violations on a 401-point grid (``guess_violation``: per limit, the largest
violation as a fraction of the limit's range; ``target_miss`` in m):

* ``fourier``: today's start, a Fourier series through the targets fitted onto the
  basis (the baseline of the ratio);
* ``envelope b/a``: the steady-flight-envelope start (``envelope_guess``), a Dubins
  path of straight legs and turns flown at the speed of a steady level turn at b x
  bank_max and a x alpha_max, for every turn of ``ENVELOPE_TURNS``;
* ``least``: the start ``least_violation_start`` picks among them.

Printed per mission and start: the summed violation (the ratio's quantity), the worst
limit, the target miss, the flight time; then per basis size (``--breakpoints``) the
count of missions on which the best envelope start violates less than the Fourier one.

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/bench_guesses.py
[--breakpoints 8,14,20] [--json PATH]``.
"""

import argparse
import json
import math
import pathlib
import time
import warnings

import numpy as np
from _common import git_commit

from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import analyze_aircraft, trajectory_settings
from uas_codesign_mdao.flight import TrajectoryOptimizer
from uas_codesign_mdao.flight.guesses import ENVELOPE_TURNS
from uas_codesign_mdao.flight.mission import suite_missions


def coefficients():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        craft = analyze_aircraft(NAMED_DESIGNS["default"])
    k = {n: float(craft[n][0]) for n in ("kL", "kD", "k_l", "k_m", "k_n", "kDi", "suction")}
    k["alpha_0"] = math.radians(craft["alpha_0"][0])
    return k


def summed(violation):
    return float(sum(v for name, v in violation.items() if name != "target_miss"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--breakpoints", default="8", help="basis sizes, comma separated")
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    sizes = [int(n) for n in args.breakpoints.split(",")]
    k = coefficients()
    rows = []
    for num_breakpoints in sizes:
        print(f"\nbasis of {num_breakpoints} breakpoints: summed relative violation "
              "(worst limit), target miss [m], flight time [s]")
        wins = 0
        for name, mission in suite_missions().items():
            opt = TrajectoryOptimizer(mission, "effectiveness", **dict(
                trajectory_settings("effectiveness"), num_breakpoints=num_breakpoints,
                basis_fallback=()))
            t0 = time.perf_counter()
            starts = {"fourier": opt.fourier_guess(k)}
            for b, a in ENVELOPE_TURNS:
                guess = opt.envelope_guess(k, b, a)
                if guess is not None:
                    starts[f"envelope {b:g}/{a:g}"] = guess
            build = time.perf_counter() - t0
            least = opt.least_violation_start(k)
            out = {}
            for label, guess in starts.items():
                v = opt.guess_violation(guess, k)
                worst = max((n for n in v if n != "target_miss"), key=lambda n: v[n])
                out[label] = dict(summed=summed(v), worst=worst, worst_value=v[worst],
                                  target_miss=v["target_miss"],
                                  flight_time=guess.flight_time, picked=guess is least
                                  or guess.source == least.source)
            base = out["fourier"]["summed"]
            best_env = min((r["summed"] for lab, r in out.items() if lab != "fourier"),
                           default=np.inf)
            wins += best_env < base
            for label, r in out.items():
                mark = " <- least_violation_start" if r["picked"] else ""
                ratio = r["summed"] / base if base > 0 else float("inf")
                print(f"{name:>22} {label:>17}: {r['summed']:9.3f} ({r['worst']} "
                      f"{r['worst_value']:.3f}) ratio {ratio:7.2f} miss "
                      f"{r['target_miss']:5.2f} T {r['flight_time']:5.1f}{mark}")
            rows.append(dict(mission=name, num_breakpoints=num_breakpoints, starts=out,
                             build_seconds=build))
        print(f"basis of {num_breakpoints} breakpoints: an envelope start violates less "
              f"than the Fourier start on {wins} of {len(suite_missions())} missions")
    if args.json:
        record = {"benchmark": "bench_guesses", "commit": git_commit(),
                  "date": time.strftime("%Y-%m-%d %H:%M:%S"), "design": "default",
                  "envelope_turns": ENVELOPE_TURNS, "breakpoints": sizes, "rows": rows}
        pathlib.Path(args.json).write_text(json.dumps(record, indent=1, default=float) + "\n")


if __name__ == "__main__":
    main()
