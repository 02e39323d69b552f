"""``uas-codesign sequential`` and ``xdsm``: the paper's Fig. 1 baseline and the diagrams."""

import sys

from .arguments import check_model_args, model_settings


def cmd_sequential(args):
    """The paper's Fig. 1 baseline, sequential design.

    The airframe alone for the flat model's maximum L/D in level flight at 22 m/s, subject
    to stability (SLSQP), then that design's two trajectory optimizations: the same
    aircraft model (drag, zero-lift angle, coefficients) in both steps.
    """
    from .._om_compat import restoring_failed_steps
    from ..codesign import build_sequential_problem, design_of, evaluate_design

    check_model_args(args)
    settings = model_settings(args)
    prob = build_sequential_problem(mission=args.mission, **settings)
    with restoring_failed_steps():  # a failed step of SLSQP's derivatives leaves no trace
        ok = prob.run_driver().success
    design = design_of(prob)
    print(f"step 1 (airframe, max L/D at 22 m/s): {'converged' if ok else 'NOT converged'}; "
          f"flat-model L/D {prob.get_val('LD_cruise')[0]:.3f} at alpha "
          f"{prob.get_val('alpha_trim', units='deg')[0]:.2f} deg (best "
          f"{prob.get_val('LD_max')[0]:.3f}); the lattice's CL / (CD0 + CDi) at 6 deg "
          f"{prob.get_val('LD_lattice')[0]:.3f}; " + ", ".join(f"{k} {v:.4g}" for k, v in
                                                                design.items()))
    res = evaluate_design(design, mission=args.mission, **settings)
    if not res["success"]:
        print(f"step 2 (trajectories): {res['message']}")
        return 1
    print(f"step 2 (trajectories): J_energy {res['J_energy']:.2f} N s, J_time "
          f"{res['J_time']:.3f} s")
    return 0


def cmd_xdsm(args):
    """Write the XDSM diagrams of both architectures.

    The sequential approach (paper Fig. 1) and the nested multi-objective co-design, as
    .tex, and PDF when pdflatex exists.
    """
    from ..xdsm import write_diagrams

    def note(text):
        print(f"uas-codesign xdsm: {text}", file=sys.stderr)

    for path in write_diagrams(args.out, pdf=not args.no_pdf, note=note):
        print(path)
    return 0
