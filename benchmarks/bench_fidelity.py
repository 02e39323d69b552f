"""Benchmark: what the flat model's drag and zero-lift angle do to the aircraft and the front.

For the paper's Table I designs (default, design1-3) and a fixed sample of random
designs (a Latin hypercube over the design bounds, ``--sample`` designs, ``--seed``),
under each aircraft model (:data:`MODELS`):

* ``polar``: the package's default, kD = q CD0 with CD0 from the profile-drag
  build-up, the lattice's zero-lift angle, and the lattice's drag polar (full
  leading-edge suction, ``leading_edge_suction=1``);
* ``tilt``: the same with eq. 6a's axial force (the lift-dependent drag is the tilt of
  the normal force);
* ``paper``: the paper's flat model as written, kD = q 2 CL CL_alpha / (pi e AR), no
  zero-lift angle, eq. 6a's tilt;
* with ``--attribution`` also ``tilt, no alpha_0`` and ``paper + alpha_0`` (each
  change alone);

it prints per design kD, CD0, alpha_0, the flat model's level flight at 22 m/s (trim
alpha, L/D) and best L/D, J1 = J_energy and J2 = J_time (``evaluate_design``: the
co-design's aero chain and trajectory settings, cold starts), and per model: the
Spearman rank correlation of J1 and J2 over the sample (all converged designs, and the
statically stable ones), of J1 and of J2 with kD, the spread of J1 and J2 over the
stable designs, the stable designs that no other stable design dominates (the sample's
Pareto set), and the Table I designs' J1 and J2 against the default design's, beside the
paper's percentages; and washout against wash-in (twist -5 and +5 deg) on the untapered
45 deg planform and on the default one (what the zero-lift angle does to J1 and J2 in
each model). The baseline of every ratio is the default design in the same model,
measured in the same run. ``--study DIR`` (repeatable) adds the Pareto front of finished
``uas-codesign run`` folders (designs, J1, J2, their spread).

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/bench_fidelity.py
[--sample 24] [--seed 0] [--attribution] [--workers 2] [--study DIR] [--json PATH]``
"""

import argparse
import datetime
import json
import multiprocessing
import os
import pathlib
import platform
import subprocess
import time
import warnings

import numpy as np
from scipy.stats import qmc, spearmanr

from uas_codesign_mdao.aero import DESIGN_BOUNDS, NAMED_DESIGNS
from uas_codesign_mdao.codesign import FlatModelWarning, evaluate_design

MODELS = {
    "polar": dict(drag_model="profile", zero_lift_angle="lattice", leading_edge_suction=1.0),
    "tilt": dict(drag_model="profile", zero_lift_angle="lattice", leading_edge_suction=0.0),
    "paper": dict(drag_model="paper", zero_lift_angle="none", leading_edge_suction=0.0),
}
ATTRIBUTION = {
    "tilt, no alpha_0": dict(drag_model="profile", zero_lift_angle="none",
                             leading_edge_suction=0.0),
    "paper + alpha_0": dict(drag_model="paper", zero_lift_angle="lattice",
                            leading_edge_suction=0.0),
}
#: washout against wash-in on two planforms (the zero-lift angle's effect alone)
TWIST_PAIRS = {"untapered": dict(taper=1.0, sweep_le=45.0, control_fraction=0.7),
               "default": dict(taper=0.47, sweep_le=37.499, control_fraction=0.7)}
#: the paper's Table I (J1 in its "kNt", J2 in s)
PAPER_TABLE1 = {"default": (21.917, 25.262), "design1": (17.557, 23.044),
                "design2": (18.211, 22.986), "design3": (18.239, 22.852)}
NAMES = ("taper", "sweep_le", "twist_tip", "control_fraction")
COLUMNS = ("kD", "CD0", "alpha_0", "alpha_trim", "LD_cruise", "LD_max", "J_energy", "J_time")


def sample_designs(n, seed):
    """A fixed Latin hypercube of n designs over the paper's bounds."""
    lo = np.array([DESIGN_BOUNDS[k][0] for k in NAMES])
    hi = np.array([DESIGN_BOUNDS[k][1] for k in NAMES])
    u = qmc.LatinHypercube(d=len(NAMES), seed=seed).random(n)
    return [dict(zip(NAMES, (float(v) for v in lo + row * (hi - lo)))) for row in u]


def evaluate(job):
    label, name, design, settings = job
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # design3's twist; the paper model's L/D warning
        warnings.simplefilter("ignore", FlatModelWarning)
        r = evaluate_design(design, **settings)
    row = {k: r.get(k, float("nan")) for k in COLUMNS}
    row.update(label=label, name=name, design=design, success=r["success"],
               stable=r["Cm_alpha"] < 0 and r["Cn_beta"] > 0, seconds=time.perf_counter() - t0,
               findings=r["findings"])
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


def non_dominated(F):
    F = np.asarray(F, float)
    keep = []
    for i, f in enumerate(F):
        if not any(np.all(g <= f) and np.any(g < f) for j, g in enumerate(F) if j != i):
            keep.append(i)
    return keep


def summarize(rows):
    """Per model: rank correlations, spreads, the sample's Pareto set, Table I."""
    out = {}
    for label in dict.fromkeys(r["label"] for r in rows):
        mine = [r for r in rows if r["label"] == label]
        sample = [r for r in mine if r["name"].startswith("sample") and r["success"]]
        pairs = {r["name"]: r for r in mine if r["name"][:-2] in TWIST_PAIRS}
        stable = [r for r in sample if r["stable"]]

        def rho(a, b, group):
            if len(group) < 3:
                return float("nan")
            return float(spearmanr([r[a] for r in group], [r[b] for r in group])[0])

        F = [(r["J_energy"], r["J_time"]) for r in stable]
        front = [stable[i] for i in non_dominated(F)] if F else []
        table = {r["name"]: r for r in mine if r["name"] in PAPER_TABLE1}
        d = table.get("default")
        out[label] = {
            "converged": f"{sum(r['success'] for r in mine)} of {len(mine)}",
            "rho_J1_J2": rho("J_energy", "J_time", sample),
            "rho_J1_J2_stable": rho("J_energy", "J_time", stable),
            "rho_J1_kD": rho("J_energy", "kD", sample),
            "rho_J2_kD": rho("J_time", "kD", sample),
            "J1_spread_stable": (max(r["J_energy"] for r in stable) / min(
                r["J_energy"] for r in stable) - 1) if stable else float("nan"),
            "J2_spread_stable": (max(r["J_time"] for r in stable) / min(
                r["J_time"] for r in stable) - 1) if stable else float("nan"),
            "LD_max_range": [min(r["LD_max"] for r in mine), max(r["LD_max"] for r in mine)],
            "sample_front": [dict(r["design"], J_energy=r["J_energy"], J_time=r["J_time"])
                             for r in sorted(front, key=lambda r: r["J_energy"])],
            "table1": {name: {"J1_vs_default": r["J_energy"] / d["J_energy"] - 1,
                              "J2_vs_default": r["J_time"] / d["J_time"] - 1}
                       for name, r in table.items() if d and r["success"] and d["success"]},
            # wash-in (+5 deg) against washout (-5 deg): J1, J2 ratios and alpha_0 change
            "twist": {plan: {"J1": pairs[f"{plan}+5"]["J_energy"] / pairs[f"{plan}-5"][
                "J_energy"] - 1, "J2": pairs[f"{plan}+5"]["J_time"] / pairs[f"{plan}-5"][
                "J_time"] - 1, "alpha_0": [pairs[f"{plan}-5"]["alpha_0"],
                                           pairs[f"{plan}+5"]["alpha_0"]]}
                      for plan in TWIST_PAIRS
                      if pairs[f"{plan}-5"]["success"] and pairs[f"{plan}+5"]["success"]},
        }
    return out


def study_front(path):
    s = json.loads((pathlib.Path(path) / "summary.json").read_text())
    front = s["pareto"]
    spread = {k: [min(p[k] for p in front), max(p[k] for p in front)]
              for k in NAMES + ("J_energy", "J_time")} if front else {}
    return {"path": str(path), "drag_model": s.get("drag_model", "paper"),
            "zero_lift_angle": s.get("zero_lift_angle", "none"),
            "coefficient_model": s.get("coefficient_model"), "front": front,
            "spread": spread, "hypervolume": s["hypervolume"], "default": s["default"]}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sample", type=int, default=24)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--attribution", action="store_true")
    parser.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1))
    parser.add_argument("--study", action="append", default=[])
    parser.add_argument("--json", default=None)
    args = parser.parse_args()
    models = dict(MODELS, **(ATTRIBUTION if args.attribution else {}))
    designs = [(name, NAMED_DESIGNS[name]) for name in PAPER_TABLE1]
    designs += [(f"{plan}{twist:+.0f}", dict(d, twist_tip=twist))
                for plan, d in TWIST_PAIRS.items() for twist in (-5.0, 5.0)]
    designs += [(f"sample{i:02d}", d) for i, d in enumerate(sample_designs(args.sample,
                                                                          args.seed))]
    jobs = [(label, name, d, s) for label, s in models.items() for name, d in designs]
    t0 = time.perf_counter()
    with multiprocessing.get_context("fork").Pool(args.workers) as pool:
        rows = pool.map(evaluate, jobs, chunksize=1)
    wall = time.perf_counter() - t0
    summary = summarize(rows)

    print(f"flat-model fidelity: {len(designs)} designs (Table I and a {args.sample}-design "
          f"Latin hypercube, seed {args.seed}) x {len(models)} models, {wall:.0f} s on "
          f"{args.workers} workers; kD kg/m, alpha angles deg, J1 N s, J2 s")
    for label in models:
        print(f"\n== {label}: {models[label]}")
        print(f"{'design':>10} {'taper':>6} {'sweep':>6} {'twist':>6} {'f_C':>5} "
              + " ".join(f"{c:>9}" for c in COLUMNS) + "  stable")
        for r in (r for r in rows if r["label"] == label):
            d = r["design"]
            cells = " ".join(f"{r[c]:9.4g}" for c in COLUMNS)
            print(f"{r['name']:>10} {d['taper']:6.3f} {d['sweep_le']:6.2f} "
                  f"{d['twist_tip']:6.2f} {d['control_fraction']:5.2f} {cells}  "
                  f"{'yes' if r['stable'] else 'no':>6}{'' if r['success'] else ' FAILED'}")
    print("\nper model (sample designs; stable: Cm_alpha < 0 and Cn_beta > 0)")
    keys = [("converged", "{}"), ("rho_J1_J2", "{:+.3f}"), ("rho_J1_J2_stable", "{:+.3f}"),
            ("rho_J1_kD", "{:+.3f}"), ("rho_J2_kD", "{:+.3f}"),
            ("J1_spread_stable", "{:.1%}"), ("J2_spread_stable", "{:.2%}")]
    print(f"{'':22s}" + "".join(f"{label:>22s}" for label in models))
    for key, fmt in keys:
        print(f"{key:22s}" + "".join(f"{fmt.format(summary[m][key]):>22s}" for m in models))
    print(f"{'best L/D range':22s}" + "".join(
        f"{summary[m]['LD_max_range'][0]:>13.2f} - {summary[m]['LD_max_range'][1]:<6.2f}"
        for m in models))
    print("\nTable I designs against the default design (J1, J2)")
    print(f"{'design':>8} {'paper':>18}" + "".join(f"{m:>24s}" for m in models))
    for name, (j1, j2) in PAPER_TABLE1.items():
        pj1, pj2 = j1 / PAPER_TABLE1["default"][0] - 1, j2 / PAPER_TABLE1["default"][1] - 1
        cells = ""
        for m in models:
            t = summary[m]["table1"].get(name)
            cells += (f"{t['J1_vs_default']:>+12.1%}{t['J2_vs_default']:>+12.1%}" if t
                      else f"{'failed':>24s}")
        print(f"{name:>8} {pj1:>+9.1%}{pj2:>+9.1%}{cells}")
    print("\nwash-in (twist +5 deg) against washout (-5 deg), the rest of the planform kept")
    print(f"{'planform':>10}" + "".join(f"{m:>24s}" for m in models))
    for plan in TWIST_PAIRS:
        cells = ""
        for m in models:
            t = summary[m]["twist"].get(plan)
            cells += (f"{t['J1']:>+12.1%}{t['J2']:>+12.2%}" if t else f"{'failed':>24s}")
        print(f"{plan:>10}{cells}")
    for m in models:
        front = summary[m]["sample_front"]
        print(f"\n{m}: the sample's stable Pareto set, {len(front)} designs")
        for p in front:
            print(f"  taper {p['taper']:.3f} sweep {p['sweep_le']:5.2f} twist "
                  f"{p['twist_tip']:+5.2f} f_C {p['control_fraction']:.2f}: J1 "
                  f"{p['J_energy']:7.2f} N s, J2 {p['J_time']:.3f} s")
    studies = [study_front(path) for path in args.study]
    for s in studies:
        print(f"\nstudy {s['path']} (drag_model {s['drag_model']}, zero_lift_angle "
              f"{s['zero_lift_angle']}, coefficient_model {s['coefficient_model']}): "
              f"{len(s['front'])} Pareto designs, hypervolume {s['hypervolume']:.6g}")
        for p in s["front"]:
            print(f"  taper {p['taper']:.3f} sweep {p['sweep_le']:5.2f} twist "
                  f"{p['twist_tip']:+5.2f} f_C {p['control_fraction']:.3f}: J1 "
                  f"{p['J_energy']:7.2f} N s, J2 {p['J_time']:.3f} s")
        for k, (lo, hi) in s["spread"].items():
            print(f"  {k:>16}: {lo:.4g} - {hi:.4g}")
    if args.json:
        record = {"benchmark": "bench_fidelity", "commit": _commit(),
                  "date": datetime.datetime.now(datetime.timezone.utc).isoformat(
                      timespec="seconds"),
                  "machine": {"python": platform.python_version(),
                              "processor": platform.machine(), "cores": os.cpu_count()},
                  "settings": {"sample": args.sample, "seed": args.seed,
                               "models": models, "workers": args.workers},
                  "wall_time_s": wall, "rows": rows, "summary": summary, "studies": studies}
        pathlib.Path(args.json).write_text(json.dumps(record, indent=1, default=float) + "\n")
        print(f"\nwritten to {args.json}")


if __name__ == "__main__":
    main()
