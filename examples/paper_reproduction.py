"""Reproduce the paper's nested multi-objective co-design (section IV, Fig. 4, Table I).

Wauters, Lefebvre, Crevecoeur, "Multi-Objective Co-Design for Mission-Specific
Development of Unmanned Aerial Systems": the default survey mission, 39 maximin-LHS
designs and 100 EHVI infills over taper, sweep, tip twist and elevon fraction; J1 =
energy (efficiency trajectory), J2 = flight time (effectiveness trajectory); stability
constraints. Runs both coefficient models ('paper': the paper's torque
approximations; 'vlm': the lattice's elevon derivatives, realistic authority) and the
sequential baseline of Fig. 1, then prints what the paper reports: how much the
front improves on the default design, the design trends (taper, sweep, f_C), and
co-design against sequential design.

Run: ``python3 examples/paper_reproduction.py [--initial 39] [--infill 100]
[--out paper_runs] [--lattice 12 40] [--no-figures]`` (at the paper's budget each
coefficient model is one ``uas-codesign run``: 2-3 minutes on two cores).
"""

import argparse
import pathlib

import numpy as np

from uas_codesign_mdao import study
from uas_codesign_mdao.codesign import build_sequential_problem, design_of, evaluate_design


def trends(summary):
    """Median design variables of the Pareto designs."""
    P = summary["pareto"]
    return {k: float(np.median([p[k] for p in P])) for k in study.DESIGN_NAMES}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--initial", type=int, default=39)
    parser.add_argument("--infill", type=int, default=100)
    parser.add_argument("--validate", type=int, default=5)
    parser.add_argument("--out", default="paper_runs")
    parser.add_argument("--models", default="paper,vlm")
    parser.add_argument("--lattice", type=int, nargs=2, default=None,
                        metavar=("CHORDWISE", "SPANWISE"),
                        help="vortex-lattice panels (default the package's 12 x 40; "
                             "coarser for a quick look)")
    parser.add_argument("--no-figures", action="store_true",
                        help="skip the figures (pareto.png, trajectories_*.png, ...)")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    for model in args.models.split(","):
        folder = out / model
        if (folder / "summary.json").exists():
            summary = study.report(folder, figures=not args.no_figures)
        else:
            summary = study.run(folder, n_initial=args.initial, max_infill=args.infill,
                                n_validate=args.validate, coefficient_model=model,
                                progress=False, figures=not args.no_figures,
                                lattice=args.lattice)
        d = summary["default"]
        best_e = min(p["J_energy"] for p in summary["pareto"])
        best_t = min(p["J_time"] for p in summary["pareto"])
        print(f"[{model}] {summary['n_evaluations']} designs ({summary['n_failed']} failed, "
              f"{summary['n_infeasible']} unstable), {summary['wall_time_s'] / 60:.1f} min")
        print(f"[{model}] default design: J1 {d['J_energy']:.2f} N s, J2 {d['J_time']:.3f} s")
        print(f"[{model}] front: best J1 {best_e:.2f} N s ({best_e / d['J_energy'] - 1:+.1%}), "
              f"best J2 {best_t:.3f} s ({best_t / d['J_time'] - 1:+.1%}); "
              f"{len(summary['dominates_default'])} of {len(summary['pareto'])} Pareto "
              "designs dominate the default design")
        print(f"[{model}] median Pareto design: " + ", ".join(
            f"{k} {v:.3f}" for k, v in trends(summary).items()))
        print((folder / "table1.md").read_text())
        seq = build_sequential_problem(coefficient_model=model, lattice=args.lattice)
        seq.run_driver()
        res = evaluate_design(design_of(seq), coefficient_model=model, lattice=args.lattice)
        if res["success"]:
            dominated = any(p["J_energy"] <= res["J_energy"] and p["J_time"] <= res["J_time"]
                            for p in summary["pareto"])
            print(f"[{model}] sequential (max L/D) design " + ", ".join(
                f"{k} {v:.3f}" for k, v in design_of(seq).items())
                + f": J1 {res['J_energy']:.2f} N s, J2 {res['J_time']:.3f} s; "
                + ("dominated by the co-design front" if dominated else "on or beyond the front"))
        else:
            print(f"[{model}] sequential design: trajectories failed ({res['message']})")


if __name__ == "__main__":
    main()
