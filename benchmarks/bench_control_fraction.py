"""Benchmark: why the elevon fraction f_C does not move the optimum, and what would.

The default design's planform (taper 0.47, sweep 37.5 deg, twist -4.5 deg) with f_C
from nearly none to the whole outer wing, under the torque models (``'paper'``: the
paper's ``k_l = q b f_C CL_alpha``, ``'vlm'``: the lattice's elevon derivatives) and the
inertias (the paper's, and a uniform plate of the planform, 4-20x larger), on the survey:
per case k_l and k_m, the optimum's J1 (efficiency, N s) and J2 (effectiveness, s), the
largest elevon deflection of both optima against the 25 deg limit, the largest roll
and pitch torques, and the f_C at which the deflection limit would bind (the deflection
scales as 1 / k_l at equal torques). Then what a pitching-moment model would ask of the
elevon: eq. 6b has no aerodynamic moments (the elevons only supply I omega' + omega x I
omega), so a flat model never trims; the lattice's own Cm at the trim angle of attack
and Cm_de give the deflection that steady level flight at 22 m/s would need,
``delta = -Cm(alpha_trim) / Cm_de``, per f_C. The baseline of the ratios is f_C = 0.7
(the paper's default) with the paper's model and inertias, measured in the same run.

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/bench_control_fraction.py
[--fractions 0.02,0.1,0.25,0.5,0.7,1] [--workers 2] [--json PATH]``
"""

import argparse
import datetime
import json
import math
import multiprocessing
import os
import pathlib
import platform
import subprocess
import time
import warnings

import numpy as np

from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import FlatModelWarning, analyze_aircraft, evaluate_design
from uas_codesign_mdao.flight import load_mission

SURVEY = load_mission(None)
INERTIAS = {"paper": None, "plate": "plate"}


def mission(inertia):
    data = {"name": f"survey ({inertia} inertias)", "inlet": list(SURVEY.inlet),
            "outlet": list(SURVEY.outlet),
            "targets": [{"position": list(t.position)} for t in SURVEY.targets]}
    if INERTIAS[inertia]:
        data["vehicle"] = {"mass": 2.5, "inertia": INERTIAS[inertia]}
    return data


def evaluate(job):
    fraction, model, inertia = job
    design = dict(NAMED_DESIGNS["default"], control_fraction=fraction)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FlatModelWarning)
        res = evaluate_design(design, mission=mission(inertia), coefficient_model=model)
        craft = analyze_aircraft(design, coefficient_model=model)
    row = dict(f_C=fraction, model=model, inertia=inertia, success=res["success"],
               k_l=res["k_l"], k_m=res["k_m"], J1=res["J_energy"], J2=res["J_time"],
               seconds=time.perf_counter() - t0)
    deflection, roll, pitch = 0.0, 0.0, 0.0
    for objective in ("efficiency", "effectiveness"):
        r = res.get(f"{objective}_result")
        if r is None:
            continue
        t = np.linspace(0.0, r.flight_time, 2001)
        s = r.sample(t)
        deflection = max(deflection, float(np.degrees(r.maxima["deflection"])))
        # the torques the elevons make: k V v_bx (d1 -/+ d2)
        q = s["speed"] * np.cos(s["alpha"]) * s["speed"]  # V v_bx (beta small)
        roll = max(roll, float(np.max(np.abs(res["k_l"] * q * (s["delta1"] - s["delta2"])))))
        pitch = max(pitch, float(np.max(np.abs(res["k_m"] * q * (s["delta1"] + s["delta2"])))))
    row.update(max_deflection=deflection, max_roll_torque=roll, max_pitch_torque=pitch,
               binding_f_C=fraction * deflection / 25.0 if model == "paper" else float("nan"))
    # trim with a pitching moment: the lattice's Cm about the CG at the trim alpha
    cm = craft["Cm"][0] + craft["Cm_alpha"][0] * math.radians(craft["alpha_trim"][0] - 6.0)
    row["trim_deflection"] = math.degrees(-cm / craft["Cm_de"][0]) if craft["Cm_de"][0] else \
        float("nan")
    row["Cm_trim"], row["Cm_de"] = cm, craft["Cm_de"][0]
    return row


def _commit():
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                             check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "uas_codesign_mdao"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return out + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--fractions", default="0.02,0.1,0.25,0.5,0.7,1")
    parser.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    fractions = [float(v) for v in args.fractions.split(",")]
    jobs = [(f, m, i) for i in INERTIAS for m in ("paper", "vlm") for f in fractions]
    t0 = time.perf_counter()
    with multiprocessing.get_context("fork").Pool(args.workers) as pool:
        rows = pool.map(evaluate, jobs, chunksize=1)
    wall = time.perf_counter() - t0
    base = next((r for r in rows if r["model"] == "paper" and r["inertia"] == "paper"
                 and r["f_C"] == 0.7), None)
    print(f"control fraction on the survey, default planform: {len(rows)} cases, {wall:.0f} s "
          f"on {args.workers} workers (k kg; J1 N s, J2 s; deflections deg; torques N m)")
    head = (f"{'inertia':>7} {'model':>5} {'f_C':>5} {'k_l':>8} {'k_m':>8} {'J1':>8} {'J2':>7} "
            f"{'J1/base':>7} {'J2/base':>7} {'max defl':>8} {'roll':>7} {'pitch':>7} "
            f"{'binds at f_C':>12} {'trim defl':>9}")
    print(head)
    for r in rows:
        ratio = ((r["J1"] / base["J1"], r["J2"] / base["J2"]) if base and r["success"]
                 else (float("nan"),) * 2)
        print(f"{r['inertia']:>7} {r['model']:>5} {r['f_C']:5.2f} {r['k_l']:8.4g} "
              f"{r['k_m']:8.4g} {r['J1']:8.2f} {r['J2']:7.3f} {ratio[0]:7.4f} {ratio[1]:7.4f} "
              f"{r['max_deflection']:8.3f} {r['max_roll_torque']:7.3f} "
              f"{r['max_pitch_torque']:7.3f} {r['binding_f_C']:12.2g} "
              f"{r['trim_deflection']:9.2f}" + ("" if r["success"] else "  FAILED"))
    if args.json:
        record = {"benchmark": "bench_control_fraction", "commit": _commit(),
                  "date": datetime.datetime.now(datetime.timezone.utc).isoformat(
                      timespec="seconds"),
                  "machine": {"python": platform.python_version(),
                              "processor": platform.machine(), "cores": os.cpu_count()},
                  "settings": {"fractions": fractions, "workers": args.workers},
                  "wall_time_s": wall, "rows": rows}
        pathlib.Path(args.json).write_text(json.dumps(record, indent=1, default=float) + "\n")
        print(f"written to {args.json}")


if __name__ == "__main__":
    main()
