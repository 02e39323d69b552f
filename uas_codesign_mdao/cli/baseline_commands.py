"""``uas-codesign sequential`` and ``xdsm``: the paper's Fig. 1 baseline and the diagrams."""

import json
import pathlib
import sys

from .arguments import check_model_args, model_settings


def cmd_sequential(args):
    """The paper's Fig. 1 baseline, sequential design.

    The airframe alone for the flat model's maximum L/D in level flight at 22 m/s, subject
    to stability (SLSQP), then that design's two trajectory optimizations: the same
    aircraft model (drag, zero-lift angle, coefficients) in both steps. With --out:
    sequential.json (the design, both steps' results with their units, the aircraft
    model's settings, the mission) and, per objective, trajectory_OBJECTIVE.csv and
    .json (as the trajectory command writes them).
    """
    import openmdao.api as om

    from .._om_compat import restoring_failed_steps
    from ..codesign import build_sequential, design_of

    check_model_args(args)
    settings = model_settings(args)
    # one problem: the airframe's SLSQP (a SubmodelComp), then the two trajectories
    prob = build_sequential(mission=args.mission, **settings)
    res = dict(success=True, message="")
    with restoring_failed_steps():  # a failed step of SLSQP's derivatives leaves no trace
        try:
            prob.run_model()
        except om.AnalysisError as exc:  # a trajectory optimization failed
            res.update(success=False, message=str(exc))
    airframe = prob.model.airframe.problem
    ok = bool(airframe.driver.result.success)
    design = design_of(prob)
    print(f"step 1 (airframe, max L/D at 22 m/s): {'converged' if ok else 'NOT converged'}; "
          f"flat-model L/D {prob.get_val('LD_cruise')[0]:.3f} at alpha "
          f"{prob.get_val('alpha_trim', units='deg')[0]:.2f} deg (best "
          f"{prob.get_val('LD_max')[0]:.3f}); the lattice's CL / (CD0 + CDi) at 6 deg "
          f"{prob.get_val('LD_lattice')[0]:.3f}; " + ", ".join(f"{k} {v:.4g}" for k, v in
                                                                design.items()))
    for name in ("Cm_alpha", "Cn_beta"):
        res[name] = float(prob.get_val(name)[0])
    for objective, name in (("efficiency", "J_energy"), ("effectiveness", "J_time")):
        comp = getattr(prob.model.trajectories, objective)
        res[name] = float(prob.get_val(name)[0]) if res["success"] else float("nan")
        res[f"{objective}_result"] = comp.last_result if res["success"] else None
    if args.out is not None:
        step1 = dict(converged=bool(ok), LD_cruise=float(prob.get_val("LD_cruise")[0]),
                     alpha_trim=float(prob.get_val("alpha_trim", units="deg")[0]),
                     LD_max=float(prob.get_val("LD_max")[0]),
                     LD_lattice=float(prob.get_val("LD_lattice")[0]))
        for path in _write_sequential(pathlib.Path(args.out), design, step1, res, settings,
                                      args.mission):
            print(f"wrote {path}")
    if not res["success"]:
        print(f"step 2 (trajectories): {res['message']}")
        return 1
    print(f"step 2 (trajectories): J_energy {res['J_energy']:.2f} N s, J_time "
          f"{res['J_time']:.3f} s")
    return 0


#: units of what sequential.json holds (the rest is dimensionless)
SEQUENTIAL_UNITS = {"sweep_le": "deg", "twist_tip": "deg", "alpha_trim": "deg",
                    "J_energy": "N*s", "J_time": "s", "Cm_alpha": "1/rad", "Cn_beta": "1/rad"}


def _write_sequential(out, design, step1, res, settings, mission):
    """sequential.json and the trajectories' CSV and JSON files in ``out``."""
    from ..flight import load_mission
    from ..trajectory_io import write_trajectory

    out.mkdir(parents=True, exist_ok=True)
    step2 = {name: res[name] for name in ("success", "message", "J_energy", "J_time",
                                          "Cm_alpha", "Cn_beta")}
    step2 = {k: (None if isinstance(v, float) and v != v else v) for k, v in step2.items()}
    flown = load_mission(mission)
    record = {"design": design, "step1_airframe": step1, "step2_trajectories": step2,
              "aircraft_model": settings, "mission": flown.name, "units": SEQUENTIAL_UNITS}
    path = out / "sequential.json"
    path.write_text(json.dumps(record, indent=2) + "\n")
    written = [path]
    for objective in ("efficiency", "effectiveness"):
        result = res.get(f"{objective}_result")
        if result is None:
            continue
        extra = {"design": design, **settings, "architecture": "sequential"}
        written += write_trajectory(result, out / f"trajectory_{objective}", flown, 201,
                                    result.optimizer.settings.as_dict(), extra)
    return written


def cmd_xdsm(args):
    """Write the XDSM diagrams of both architectures.

    The nested multi-objective co-design (codesign: each trajectory optimization one
    block; codesign_nested: each drawn as its inner loop, the trajectory optimizer with
    the flat map and flight model) and the sequential approach (paper Fig. 1), as .tex,
    and PDF when pdflatex exists. 'openmdao uas_xdsm script.py' draws any script's
    problem.
    """
    from ..xdsm import write_diagrams

    def note(text):
        print(f"uas-codesign xdsm: {text}", file=sys.stderr)

    for path in write_diagrams(args.out, pdf=not args.no_pdf, note=note):
        print(path)
    return 0
