"""Benchmark: the forward simulation that checks a trajectory is flyable.

``TrajectoryResult.simulate`` integrates the forward model (eqs. 5-6, DOP853 at
rtol = atol = 1e-10) with the optimum's inputs. The integrator asks for the inputs
(omega, delta1, delta2) and the virtual yaw torque r_z at the same time, one after the
other and one time at a time; the package evaluates the flat map once per time for
both, with the basis from its piecewise-polynomial form
(``BSplineBasis.polynomial_matrices``, ~3x cheaper for one time than de Boor's
recursion, which the NLP's grids keep). The baseline, built here in the same run, is
the way the package did it first: one full ``sample`` (states, inputs and angles, the
basis by de Boor) for the inputs and another for r_z. Both must give the same
trajectory to the integration's accuracy (the largest state difference is printed and
recorded; an open-loop flight amplifies rounding to a few 1e-6), so the ratio is the
speed-up alone.

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/bench_simulate.py
[--repeat 3] [--json benchmarks/results/simulate.json]``.
"""

import argparse
import datetime
import json
import os
import platform
import time
import warnings

import numpy as np
from _common import git_commit

import uas_codesign_mdao.api as uas
from uas_codesign_mdao.flight import get_optimizer, simulate

#: the default design through the co-design's aero chain (uas-codesign aero)
K_DEFAULT = dict(kL=0.5178, kD=0.001909, k_l=0.1257, k_m=0.0855, k_n=0.00613,
                 alpha_0=0.01548, kDi=0.528, suction=1.0)


def baseline(res, num_points=201):
    """The former way: a full sample() for u(t) and another for r_z(t)."""
    Tf = res.flight_time
    t_eval = np.linspace(0.0, Tf, num_points)
    smp = res.sample(t_eval)
    reference = np.column_stack([smp["position"], smp["attitude"], smp["velocity"],
                                 smp["body_rates"]]).T

    def u_of_t(t):
        s = res.sample([min(max(t, 0.0), Tf)])
        return np.array([s["omega"][0], s["delta1"][0], s["delta2"][0]])

    def rz_of_t(t):
        return res.sample([min(max(t, 0.0), Tf)])["yaw_torque"][0]

    vehicle = get_optimizer(objective=res.objective).vehicle  # the survey's (public)
    sol = simulate(reference[:, 0], u_of_t, (0.0, Tf), res.design_coefficients, vehicle,
                   rz_of_t, t_eval)
    return sol.y


def timed(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", help="write the figures to this JSON file")
    args = parser.parse_args()
    warnings.simplefilter("ignore")
    rows = []
    for objective in ("effectiveness", "efficiency"):
        res = uas.solve_trajectory(K_DEFAULT, objective=objective)
        assert res.success, res.message
        t_new, sim = timed(res.simulate, args.repeat)
        t_old, y_old = timed(lambda: baseline(res), args.repeat)
        diff = float(np.max(np.abs(sim["states"] - y_old)))
        rows.append(dict(objective=objective, simulate_s=t_new, baseline_s=t_old,
                         speedup=t_old / t_new, max_state_difference=diff,
                         position_error_m=sim["position_error"]))
        print(f"{objective:13s} simulate {t_new:6.2f} s   baseline {t_old:6.2f} s   "
              f"{t_old / t_new:4.2f}x   largest state difference {diff:.1e}   position "
              f"error {sim['position_error']:.2e} m")
        # an open-loop flight amplifies rounding: the states agree to the integration's
        # own accuracy (the position error, a few 1e-6 m), far below the flyability check
        assert diff < 1e-4, "the simulation changed, not only its speed"
    if args.json:
        payload = dict(commit=git_commit(), date=datetime.date.today().isoformat(),
                       machine=dict(cpus=os.cpu_count(), load_average=os.getloadavg(),
                                    python=platform.python_version()),
                       settings=dict(repeat=args.repeat, design="default",
                                     mission="survey", num_points=201), rows=rows)
        with open(args.json, "w") as fh:
            json.dump(payload, fh, indent=1)


if __name__ == "__main__":
    main()
