"""Benchmark: the mission cases docs/missions.md quotes, solved for the default aircraft.

Each case is the paper's survey with one change (a target on the floor, a wide altitude
band, a terrain ridge, more targets, a short mission), solved for both objectives with
the co-design's trajectory settings and the default design's coefficients from the
co-design's aero chain (profile drag, the lattice's zero-lift angle and polar, paper
torque model). Per case and objective it prints whether the solve converged, T_f,
J_energy, the altitude range flown, the margin the limits ended with, the deepest dip
below the floor (ground, or terrain plus clearance) on the 1001-point check grid, and
the solver's diagnosis of a failure. The unchanged survey is solved in the same run, as
the reference.

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/bench_mission_cases.py
[--cases "name;name"] [--json PATH]``
"""

import argparse
import datetime
import json
import math
import pathlib
import platform
import time
import warnings

import numpy as np
from _common import git_commit

from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import analyze_aircraft, trajectory_settings
from uas_codesign_mdao.flight import MissionError, TrajectoryOptimizer, load_mission

SURVEY = load_mission(None)
TARGETS = [list(t.position) for t in SURVEY.targets]


def survey(**changes):
    data = {"name": "case", "inlet": list(SURVEY.inlet), "outlet": list(SURVEY.outlet),
            "targets": [{"position": p} for p in TARGETS],
            "altitude": {"min": 1.0, "max": 50.0}}
    data.update(changes)
    return data


def ridge(height, width, clearance=1.0):
    return {"clearance": clearance, "ridges": [
        {"start": [-50.0, 50.0], "end": [50.0, 50.0], "height": height, "width": width}]}


SIX = [[30.0, 40.0, 5.0], [-30.0, 80.0, 5.0], [-45.0, 50.0, 5.0], [-40.0, 20.0, 5.0],
       [40.0, 60.0, 5.0], [20.0, 85.0, 5.0]]
EIGHT = SIX + [[0.0, 60.0, 5.0], [0.0, 30.0, 5.0]]

#: name -> (mission data, extra trajectory options)
CASES = {
    "survey": (survey(), {}),
    "target at 1.5 m": (survey(targets=[{"position": [30.0, 40.0, 1.5]}]
                               + [{"position": p} for p in TARGETS[1:]]), {}),
    "target on the floor (1 m)": (survey(targets=[{"position": [30.0, 40.0, 1.0]}]
                                         + [{"position": p} for p in TARGETS[1:]]), {}),
    "band 1-200 m": (survey(altitude={"min": 1.0, "max": 200.0}), {}),
    "band 1-1000 m": (survey(altitude={"min": 1.0, "max": 1000.0}), {}),
    "ridge 3 m x 10 m": (survey(terrain=ridge(3.0, 10.0)), {}),
    "ridge 5 m x 8 m": (survey(terrain=ridge(5.0, 8.0)), {}),
    "ridge 3 m x 10 m (201 points)": (survey(terrain=ridge(3.0, 10.0)), {"num_points": 201}),
    "6 targets": (survey(targets=[{"position": p} for p in SIX]), {}),
    "8 targets": (survey(targets=[{"position": p} for p in EIGHT]), {}),
    "8 targets (10 breakpoints)": (survey(targets=[{"position": p} for p in EIGHT]),
                                  {"num_breakpoints": 10}),
    "100 m (no targets)": (survey(targets=[]), {}),
    "300 m (no targets)": (survey(targets=[], outlet=[0.0, 300.0, 5.0]), {}),
    "100 m (one target)": (survey(targets=[{"position": TARGETS[0]}]), {}),
}


def coefficients():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        craft = analyze_aircraft(NAMED_DESIGNS["default"])
    k = {n: craft[n][0] for n in ("kL", "kD", "k_l", "k_m", "k_n", "kDi", "suction")}
    k["alpha_0"] = math.radians(craft["alpha_0"][0])
    return k


def solve(name, objective, k):
    data, extra = CASES[name]
    options = trajectory_settings(objective, extra)
    t0 = time.perf_counter()
    try:
        opt = TrajectoryOptimizer(mission=data, objective=objective, **options)
        res = opt.solve(k)
    except MissionError as exc:  # refused by the pre-check
        return dict(case=name, objective=objective, success=False, refused=str(exc),
                    seconds=time.perf_counter() - t0)
    row = dict(case=name, objective=objective, success=bool(res.success),
               flight_time=res.flight_time, J_energy=res.J_energy,
               iterations=res.iterations, seconds=time.perf_counter() - t0,
               margin=float(np.max(res.margin)) if np.size(res.margin) else float("nan"),
               diagnosis=res.diagnosis)
    z = res.sample(np.linspace(0.0, res.flight_time, 1001))["position"][:, 2]
    row.update(z_min=float(z.min()), z_max=float(z.max()))
    # the floor (ground or terrain plus clearance) on the 1001-point check grid
    row["floor_dip"] = float(res.check(1001)["altitude"])
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--cases", default=";".join(CASES), help="names, separated by ';'")
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    names = [n.strip() for n in args.cases.split(";") if n.strip()]
    unknown = sorted(set(names) - set(CASES))
    if unknown:
        raise SystemExit(f"unknown cases {unknown}; known: {list(CASES)}")
    k = coefficients()
    rows = []
    print("mission cases, default design (co-design aero chain and trajectory settings); "
          "T_f s, J_energy N s, altitudes m")
    for name in names:
        for objective in ("effectiveness", "efficiency"):
            r = solve(name, objective, k)
            rows.append(r)
            if "refused" in r:
                print(f"{name:>30} {objective:>13}: refused by the pre-check: {r['refused']}")
                continue
            verdict = "converged" if r["success"] else "FAILED"
            print(f"{name:>30} {objective:>13}: {verdict:>9} T_f {r['flight_time']:7.3f} "
                  f"J_energy {r['J_energy']:7.2f} z {r['z_min']:.2f}-{r['z_max']:.2f} "
                  f"margin {r['margin']:.3f} below the floor {r['floor_dip']:.3f} m "
                  f"({r['iterations']} iterations, {r['seconds']:.1f} s)"
                  + ("" if r["success"] else f": {r['diagnosis']}"), flush=True)
    if args.json:
        record = {"benchmark": "bench_mission_cases", "commit": git_commit(),
                  "date": datetime.datetime.now(datetime.timezone.utc).isoformat(
                      timespec="seconds"),
                  "machine": {"python": platform.python_version()},
                  "settings": {"cases": names, "coefficients": k}, "rows": rows}
        pathlib.Path(args.json).write_text(json.dumps(record, indent=1, default=float) + "\n")
        print(f"written to {args.json}")


if __name__ == "__main__":
    main()
