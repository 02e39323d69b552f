"""The ``uas-codesign`` command line.

Sub-commands
------------
run         the nested multi-objective co-design (paper section IV) into a folder
resume      continue a crashed or interrupted run
report      rebuild summary, Table I and figures of a run from its records
designs     analyse the paper's four named designs and print a table (optionally
            side by side with real AVL)
aero        analyse one design: aerodynamics, stability and flat-model coefficients
trajectory  optimize one design's trajectories, write them (CSV, JSON) and plot them
sequential  the paper's Fig. 1 baseline: airframe for maximum L/D, then trajectories
check-mission
            a mission file's pre-check and one default-design solve of each objective
xdsm        write the XDSM diagrams of both architectures
"""

import argparse
import json
import sys
import warnings

import numpy as np

# light imports only (the parser's bounds and defaults): the numerical stack, OpenMDAO
# and CasADi load when a command runs, so '--help' answers at once
from .aero.coefficients import COEFFICIENT_NAMES
from .aero.designs import NAMED_DESIGNS
from .aero.geometry import DESIGN_BOUNDS
from .execution import usable_cores
from .flight.settings import TrajectorySettings, bounds
from .spec import (
    LATTICE_RANGE,
    SOLVER_FLAGS,
    AeroSpec,
    CodesignSpec,
    DriverSpec,
    ExecutionSpec,
    SpecError,
    TrajectorySpec,
    codesign_defaults,
    flag_fields,
    trajectory_settings,
)

_TABLE_COLUMNS = [
    # key, header, format
    ("CL", "CL", "{:.4f}"),
    ("CL_alpha", "CL_a", "{:.3f}"),
    ("CDi", "CDi", "{:.5f}"),
    ("e", "e", "{:.4f}"),
    ("Cm_alpha", "Cm_a", "{:+.4f}"),
    ("x_np", "x_np[m]", "{:.4f}"),
    ("static_margin", "SM", "{:+.3f}"),
    ("Cn_beta", "Cn_b", "{:+.5f}"),
    ("Cl_beta", "Cl_b", "{:+.4f}"),
    ("CL_de", "CL_de", "{:.3f}"),
    ("Cm_de", "Cm_de", "{:+.3f}"),
    ("Cl_da", "Cl_da", "{:+.4f}"),
    ("Cn_da", "Cn_da", "{:+.5f}"),
]


def _design_args(parser):
    for name, (low, high) in DESIGN_BOUNDS.items():
        unit = " [deg]" if name in ("sweep_le", "twist_tip") else " [-]"
        default = NAMED_DESIGNS["default"][name]
        parser.add_argument(f"--{name.replace('_', '-')}", dest=name, type=float,
                            default=default,
                            help=f"{name}{unit}, in [{low}, {high}] (default {default})")


def _lattice_args(parser, chordwise=12, spanwise=40):
    parser.add_argument("--chordwise", type=int, default=chordwise,
                        help=f"chordwise vortices per strip (default {chordwise})")
    parser.add_argument("--spanwise", type=int, default=spanwise,
                        help=f"strips per semispan (default {spanwise})")
    parser.add_argument("--twist-law", choices=("avl", "linear"), default="avl",
                        help="tip-twist lofting: AVL's (default) or linear in angle")


def _spec_args(p, part, extra_help=None):
    """The command-line flags of a specification part, from its declarations."""
    for f in flag_fields(part):
        meta = f.metadata
        text = meta["help"] + (extra_help or {}).get(f.name, "")
        if meta["negate"]:  # a switch that turns the (boolean) setting off
            p.add_argument(meta["flag"], dest=f.name, action="store_false", help=text)
            continue
        kind = meta["kind"] or (int if isinstance(f.default, int) else str)
        p.add_argument(meta["flag"], dest=f.name, type=kind, choices=meta["choices"],
                       default=f.default, help=text)


def _part_of_args(part, args):
    """A specification part's settings from the flags that were declared for it."""
    return {f.name: getattr(args, f.name) for f in flag_fields(part) if hasattr(args, f.name)}


def _aero_spec(args):
    """The aircraft model of the flags (:class:`~uas_codesign_mdao.spec.AeroSpec`).

    The lattice flags (``--chordwise``, ``--spanwise``) are checked here, naming the flag;
    the other settings by the specification.
    """
    lattice = None
    if getattr(args, "chordwise", None) is not None:
        for flag, (low, high) in zip(("chordwise", "spanwise"), LATTICE_RANGE):
            value = getattr(args, flag)
            if not low <= value <= high:
                raise ValueError(f"--{flag} must be an integer in [{low}, {high}]; got {value}")
        lattice = (args.chordwise, args.spanwise)
    return AeroSpec(**_part_of_args(AeroSpec, args), lattice=lattice)


def _model_settings(args):
    """The aircraft model's settings from the flags (codesign.AERO_SETTINGS' keywords)."""
    return _aero_spec(args).as_dict()


def _check_model_args(args):
    """Check the aircraft model's and lattice's flags before any work, naming the flag."""
    _aero_spec(args)


def spec_of_args(args):
    """The co-design's specification of ``run``'s flags (checked: a SpecError names one).

    Parameters
    ----------
    args : argparse.Namespace
        ``build_parser().parse_args(["run", ...])``.

    Returns
    -------
    CodesignSpec
    """
    return CodesignSpec(aero=_aero_spec(args),
                        trajectory=TrajectorySpec(options=_solver_options(args)),
                        driver=DriverSpec(**_part_of_args(DriverSpec, args)),
                        execution=ExecutionSpec(**_part_of_args(ExecutionSpec, args)))


def _aircraft(design, args, backend="builtin", x_cg=None):
    """Name -> (value, units) of the co-design's aero chain (one path for every command)."""
    from .codesign import analyze_aircraft

    _check_model_args(args)
    return analyze_aircraft(design, mission=getattr(args, "mission", None), x_cg=x_cg,
                            backend=backend, twist_law=getattr(args, "twist_law", "avl"),
                            **_model_settings(args))


def _model_args(p):
    """The aircraft model's flags, shared by aero, designs, run, trajectory, sequential."""
    _spec_args(p, AeroSpec)


def _format_table(rows, title):
    headers = ["design", "taper", "sweep", "twist", "f_C"] + [h for _, h, _ in _TABLE_COLUMNS]
    body = []
    for name, design, res in rows:
        cells = [name, f"{design['taper']:.3f}", f"{design['sweep_le']:.3f}",
                 f"{design['twist_tip']:+.3f}", f"{design['control_fraction']:.3f}"]
        cells += [fmt.format(res[key]) for key, _, fmt in _TABLE_COLUMNS]
        body.append(cells)
    widths = [max(len(r[i]) for r in [headers] + body) for i in range(len(headers))]
    line = "  ".join(h.rjust(w) for h, w in zip(headers, widths))
    out = [title, line, "-" * len(line)]
    out += ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in body]
    return "\n".join(out)


def _values(aircraft, names):
    return {name: aircraft[name][0] for name in names if name in aircraft}


def _lattice_names(aircraft):
    from .aero import VLM_OUTPUTS

    return [name for name in list(VLM_OUTPUTS) + ["S", "b", "AR", "MAC", "x_le_mac"]
            if name in aircraft]


#: the flat model's level flight, as printed: name -> (label, format)
_PERFORMANCE = {
    "alpha_trim": ("trim angle of attack at {speed:g} m/s", "{:.3f}"),
    "LD_cruise": ("L/D at {speed:g} m/s", "{:.3f}"),
    "thrust_cruise": ("thrust at {speed:g} m/s", "{:.3f}"),
    "LD_max": ("best L/D", "{:.3f}"),
    "alpha_LD_max": ("angle of attack of the best L/D", "{:.3f}"),
    "speed_LD_max": ("speed of the best L/D", "{:.2f}"),
}


def _unit(units):
    return f" {units}" if units else ""


def cmd_designs(args):
    """Analyse the paper's four named designs and print a table."""
    from .aero import analyze_design

    opts = dict(num_chordwise=args.chordwise, num_spanwise=args.spanwise,
                twist_law=args.twist_law)
    rows, avl_rows, payload = [], [], {}
    for name, design in NAMED_DESIGNS.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # design3's -6.083 deg twist is the paper's
            craft = _aircraft(design, args)
            if args.compare_avl:
                avl_rows.append((name, design, analyze_design(**design, **opts,
                                                              backend="avl")))
        res = _values(craft, _lattice_names(craft))
        rows.append((name, design, res))
        payload[name] = {"design": design, "aero": res,
                         "coefficients": _values(craft, COEFFICIENT_NAMES),
                         "performance": _values(craft, ["CD0", *_PERFORMANCE]),
                         "units": {n: u for n, (_, u) in craft.items()}}
    if args.json:
        print(json.dumps(payload, indent=2))
        return 0
    title = (f"Named designs at alpha 6 deg, x_cg 0.13 m, {args.chordwise} x {args.spanwise} "
             "vortices per semispan (derivatives per rad; stable: Cm_a < 0, Cn_b > 0)")
    print(_format_table(rows, title))
    if avl_rows:
        print()
        print(_format_table(avl_rows, "Same designs, real AVL (optvl), same lattice density"))
    print()
    print(f"Flat-model coefficients (coefficient_model={args.coefficient_model!r}, "
          f"drag_model={args.drag_model!r}, cd0={args.cd0!r}, zero_lift_angle="
          f"{args.zero_lift_angle!r}, calibration={args.calibration!r}; kL, kD kg/m, k_l, "
          "k_m, k_n kg, alpha_0 deg) and level flight at 22 m/s")
    extra = ("CD0", "LD_cruise", "LD_max")
    print(f"{'design':>8}  " + "  ".join(f"{n:>10}" for n in COEFFICIENT_NAMES + extra)
          + "  stable")
    for name, _, res in rows:
        k = {**payload[name]["coefficients"], **payload[name]["performance"]}
        stable = "yes" if res["Cm_alpha"] < 0 and res["Cn_beta"] > 0 else "no"
        print(f"{name:>8}  " + "  ".join(f"{k.get(n, float('nan')):10.4g}"
                                         for n in COEFFICIENT_NAMES + extra)
              + f"  {stable:>6}")
    return 0


def cmd_aero(args):
    """Analyse one design: lattice, profile drag, flat-model coefficients, level flight."""
    _check_design_args(args)
    design = {name: getattr(args, name) for name in DESIGN_BOUNDS}
    craft = _aircraft(design, args, backend=args.backend, x_cg=args.x_cg)
    lattice = _lattice_names(craft)
    drag = [n for n in ("CD0", "S_wet", "Re_wing") if n in craft]
    units = {n: u for n, (_, u) in craft.items()}
    if args.json:
        print(json.dumps({"design": design, "aero": _values(craft, lattice),
                          "drag": _values(craft, drag),
                          "coefficients": _values(craft, COEFFICIENT_NAMES),
                          "performance": _values(craft, _PERFORMANCE), "units": units},
                         indent=2))
        return 0
    print("design: " + ", ".join(f"{n}={v:g}" for n, v in design.items()))
    width = max(len(n) for n in craft)
    print(f"lattice ({args.backend}, alpha 6 deg, x_cg {args.x_cg:g} m):")
    for name in lattice:
        print(f"  {name:<{width}}  {craft[name][0]: .6g}{_unit(units[name])}")
    where = ("build-up: skin friction, form factor, wetted area" if "S_wet" in craft
             else "given" if args.drag_model == "profile" else "not used by drag_model 'paper'")
    print(f"profile drag ({where}):")
    for name in drag:
        print(f"  {name:<{width}}  {craft[name][0]: .6g}{_unit(units[name])}")
    print(f"flat-model coefficients (coefficient_model {args.coefficient_model!r}, drag_model "
          f"{args.drag_model!r}, zero_lift_angle {args.zero_lift_angle!r}, calibration "
          f"{args.calibration!r}):")
    for name in COEFFICIENT_NAMES:
        print(f"  {name:<{width}}  {craft[name][0]: .6g}{_unit(units[name])}")
    print(f"flat model in level flight (wings level, the airframe's lift and drag; "
          f"leading_edge_suction {args.leading_edge_suction:g}):")
    for name, (label, fmt) in _PERFORMANCE.items():
        print(f"  {label.format(speed=22.0):<40}  {fmt.format(craft[name][0])}"
              f"{_unit(units[name])}")
    stable = craft["Cm_alpha"][0] < 0 and craft["Cn_beta"][0] > 0
    print(f"  statically stable (Cm_alpha < 0 and Cn_beta > 0): {'yes' if stable else 'no'}")
    return 0


#: what a run writes into its folder (the figures unless --no-figures)
_RUN_FILES = ("summary.json", "table1.md", "cases*.sql", "ledger.jsonl",
              "the study's own copy of its mission (mission.yaml, mission.json)",
              "versions.json")
_FIGURES = ("pareto.png", "trajectories_*.png", "planforms.png", "hypervolume.png")


def _study_summary(summary, out, written):
    from .drivers.evaluators import world_comm

    comm = world_comm()
    if comm is not None and comm.rank != 0:
        return  # under mpirun: rank 0 speaks
    d = summary["default"]
    print(f"\n{summary['n_evaluations']} evaluations ({summary['n_failed']} failed, "
          f"{summary['n_infeasible']} unstable), {summary['wall_time_s'] / 60:.1f} min; "
          f"hypervolume {summary['hypervolume']:.6g} at reference {summary['ref_point']}")
    print(f"{len(summary['pareto'])} Pareto designs, {len(summary['dominates_default'])} "
          f"better than the default design in both objectives\n")
    with open(f"{out}/table1.md") as fh:
        print(fh.read())
    print(f"default design: J_energy {d['J_energy']:.2f} N s, J_time {d['J_time']:.3f} s")
    if "LD_max" in d:
        print(f"  its flat model in level flight: L/D {d['LD_cruise']:.2f} at 22 m/s (alpha "
              f"{d['alpha_trim']:.2f} deg, thrust {d['thrust_cruise']:.2f} N), best "
              f"{d['LD_max']:.2f} at {d['speed_LD_max']:.1f} m/s")
    print(f"written to {out}: {', '.join(written)}")


def _written(args, files):
    """``files`` and, unless --no-figures, the figures."""
    return list(files) + ([] if args.no_figures else list(_FIGURES))


def cmd_run(args):
    """Run the nested multi-objective co-design into --out.

    The MOBO driver over the aero chain and both trajectory optimizations; a progress
    bar, then a summary table.
    """
    from .study import run

    _check_solver_flags(args)
    summary = run(args.out, spec_of_args(args), mission=args.mission,
                  progress=not args.quiet, figures=not args.no_figures)
    _study_summary(summary, args.out, _written(args, _RUN_FILES))
    return 0


def cmd_resume(args):
    """Continue a crashed or interrupted run from its ledger.

    No finished evaluation is repeated; the design in flight is evaluated again.
    """
    from .study import resume

    summary = resume(args.dir, progress=not args.quiet, figures=not args.no_figures,
                     workers=args.workers, procs_per_model=args.procs_per_model)
    if summary.get("already_complete"):
        print(f"the study in {args.dir} is complete ({summary['n_evaluations']} evaluations, "
              f"{len(summary['pareto'])} Pareto designs): nothing to resume, nothing "
              f"changed; 'uas-codesign report {args.dir}' rebuilds its tables and figures")
        return 0
    _study_summary(summary, args.dir, _written(args, _RUN_FILES))
    return 0


def cmd_report(args):
    """Rebuild summary.json, table1.md and the figures of a run from its records."""
    from .study import report

    summary = report(args.dir, figures=not args.no_figures)
    _study_summary(summary, args.dir, _written(args, ("summary.json", "table1.md")))
    return 0


def _check_design_args(args):
    """The design flags checked before any work: one line naming flag and range."""
    for name, (low, high) in DESIGN_BOUNDS.items():
        value = getattr(args, name)
        if not (np.isfinite(value) and low <= value <= high):
            raise ValueError(f"--{name.replace('_', '-')} must lie in [{low}, {high}]; "
                             f"got {value:g}")


def _check_solver_flags(args):
    """The trajectory solver's flags (``trajectory``, ``run``): one line naming flag and range."""
    TrajectorySpec(options=_solver_options(args))


def _solver_options(args):
    """The trajectory solver's flags that were given, as TrajectoryOptimizer options."""
    return {name: getattr(args, name) for name in SOLVER_FLAGS
            if getattr(args, name, None) is not None}


def _check_trajectory_args(args):
    """Every ``trajectory`` flag checked before any work: one line naming flag and range."""
    _check_design_args(args)
    _check_solver_flags(args)
    if not 2 <= args.num_samples <= 100001:
        raise ValueError(f"--num-samples must be an integer in [2, 100001]; "
                         f"got {args.num_samples}")


def trajectory_options_of_args(objective, args):
    """TrajectoryOptimizer options of one objective: the co-design's, where no flag is set.

    Parameters
    ----------
    objective : {'efficiency', 'effectiveness'}
    args : argparse.Namespace
        A command's parsed solver flags (``trajectory``, ``run``, ``sequential``).

    Returns
    -------
    dict
    """
    return trajectory_settings(objective, _solver_options(args))


def _flat_coefficients(design, args):
    """The flat-model coefficients and the stability derivatives from the aero chain."""
    craft = _aircraft(design, args)
    k = _values(craft, COEFFICIENT_NAMES)
    k["alpha_0"] = float(np.radians(k["alpha_0"]))  # the flight core's unit (as
    # codesign.flight_coefficients reads it from a problem)
    stability = _values(craft, ("Cm_alpha", "Cn_beta"))
    return k, stability


def _coefficients_file(path):
    """The flat-model coefficients of a JSON file, as the flight core takes them.

    The file holds them by name (alpha_0 in deg, the interface's unit), flat or under
    ``"coefficients"`` as ``uas-codesign aero --json`` prints them; kL, kD, k_l, k_m, k_n
    are needed, alpha_0, kDi and suction may be left out (0, the paper's eq. 6a).
    """
    from .flight.dynamics import coefficient_vector

    try:
        with open(path) as fh:
            data = json.load(fh)
    except OSError as exc:
        raise ValueError(f"--coefficients {path!r}: cannot read it ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"--coefficients {path!r}: not JSON ({exc})") from None
    if isinstance(data, dict) and isinstance(data.get("coefficients"), dict):
        data = data["coefficients"]
    if not isinstance(data, dict):
        raise ValueError(f"--coefficients {path!r}: needs an object of coefficients by name "
                         f"{list(COEFFICIENT_NAMES)}")
    unknown = sorted(set(data) - set(COEFFICIENT_NAMES))
    if unknown:
        raise ValueError(f"--coefficients {path!r}: unknown coefficients {unknown}; the "
                         f"flat model's are {list(COEFFICIENT_NAMES)}")
    k = {name: data[name] for name in COEFFICIENT_NAMES if name in data}
    if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in k.values()):
        raise ValueError(f"--coefficients {path!r}: every coefficient must be a number")
    if "alpha_0" in k:
        k["alpha_0"] = float(np.radians(k["alpha_0"]))
    try:
        coefficient_vector(k)
    except ValueError as exc:
        raise ValueError(f"--coefficients {path!r}: {exc}") from None
    return k


def cmd_trajectory(args):
    """Optimize one design's trajectories, write them as CSV and JSON, and plot them.

    The co-design's own trajectory settings unless a flag says otherwise. Per objective,
    in --out: trajectory_OBJECTIVE.csv and .json (the trajectory sampled uniformly: time,
    position, attitude, velocity, body rates, speed, alpha, beta, thrust, rotor speed,
    elevon deflections, yaw torque r_z; the JSON adds the solver's verdict, objective
    values, coefficients, target times, mission and settings), trajectory_OBJECTIVE.png
    (plan and altitude views with targets, radii, terrain and the altitude band) and
    trajectory_OBJECTIVE_history.png (time histories next to their limits). Exit status 1
    when a solve failed (its files are still written, marked success false).
    """
    import pathlib

    from . import plots
    from .flight import get_optimizer, load_mission
    from .trajectory_io import write_trajectory

    _check_trajectory_args(args)
    mission = load_mission(args.mission)
    out = pathlib.Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"--out {str(out)!r}: cannot create the folder ({exc.strerror})"
                         ) from None
    if args.coefficients is not None:  # the user's aircraft, not the aero chain's
        design, stability = None, None
        k = _coefficients_file(args.coefficients)
    else:
        design = {name: getattr(args, name) for name in DESIGN_BOUNDS}
        k, stability = _flat_coefficients(design, args)
    if stability and not (stability["Cm_alpha"] < 0 and stability["Cn_beta"] > 0):
        print(f"uas-codesign trajectory: note: this design is not statically stable "
              f"(Cm_alpha {stability['Cm_alpha']:+.4f}, Cn_beta {stability['Cn_beta']:+.5f} "
              "per rad); the co-design counts it infeasible", file=sys.stderr)
    # effectiveness first: the efficiency warm-up then reuses its cached optimum
    objectives = (("effectiveness", "efficiency") if args.objective == "both"
                  else (args.objective,))
    failed = 0
    for objective in objectives:
        options = trajectory_options_of_args(objective, args)
        optimizer = get_optimizer(mission, objective, **options)
        result = optimizer.solve(k)
        settings = optimizer.settings.as_dict()
        settings["num_basis"] = settings["num_breakpoints"] - 1 + settings["degree"]
        extra = ({"design": design, **_model_settings(args), "stability": stability}
                 if args.coefficients is None else {"coefficients_file": args.coefficients})
        stem = out / f"trajectory_{objective}"
        write_trajectory(result, stem, mission, args.num_samples, settings, extra)
        verdict = "" if result.success else f" FAILED ({result.message})"
        print(f"{objective:>13}:{verdict} T_f {result.flight_time:.3f} s, energy "
              f"{result.J_energy:.2f} N s, {result.iterations} iterations, "
              f"{result.solve_time:.2f} s; max bank {np.degrees(result.maxima['bank']):.1f} "
              f"deg, max alpha {np.degrees(result.maxima['alpha']):.1f} deg")
        if not result.success:
            failed += 1
            print(f"uas-codesign trajectory: {objective} trajectory did not converge "
                  f"({result.message}, {result.iterations} iterations)", file=sys.stderr)
        if not args.no_figures:
            label = objective if result.success else f"{objective} (NOT converged)"
            plots.trajectory_plot(stem.with_suffix(".png"), {label: result},
                                  [t.position for t in mission.targets], mission.inlet,
                                  mission.outlet, title=label, mission=mission)
            plots.trajectory_history_plot(out / f"trajectory_{objective}_history.png",
                                          {label: result}, mission.limits, title=label)
    figures = "" if args.no_figures else ", trajectory_*.png, trajectory_*_history.png"
    print(f"written to {out}: trajectory_*.csv, trajectory_*.json{figures}")
    return 1 if failed else 0


def cmd_check_mission(args):
    """Check a mission file: the pre-check's findings, then one solve of each objective.

    The aircraft is the default design through the co-design's aero chain (the model
    flags change it); the solves use the co-design's trajectory settings (the solver
    flags change them). Prints the aircraft's steady-flight envelope, every pre-check
    finding (impossible ones refuse the mission: exit 2, no solve), then per objective
    the verdict, flight time, energy, iterations and wall time, and for a failed solve
    its violations (limit, amount, time and leg). Exit status 0 when both converge,
    1 when a solve failed.
    """
    import time

    from .flight import get_optimizer, load_mission
    from .flight.precheck import precheck, steady_envelope

    _check_solver_flags(args)
    mission = load_mission(args.mission_file)
    design = dict(NAMED_DESIGNS["default"])
    k, _ = _flat_coefficients(design, args)
    env = steady_envelope(k, mission)
    lim = mission.limits
    print(f"mission {mission.name!r}: {len(mission.targets)} targets; the default design "
          f"(mass {mission.vehicle.mass:g} kg)")
    print(f"  level flight {env.v_level_min:.1f}-{env.v_level_max:.1f} m/s (alpha_max "
          f"{np.degrees(lim.alpha_max):g} deg, thrust_max {lim.thrust_max:g} N); least thrust "
          f"{env.thrust_level_min:.2f} N at {env.v_thrust_min:.1f} m/s")
    print(f"  tightest steady level turn {env.r_sustained:.1f} m at {env.v_sustained:.1f} m/s, "
          f"bank {np.degrees(env.bank_sustained):.0f} deg; steepest steady climb "
          f"{np.degrees(env.climb_max):.1f} deg at {env.v_climb:.1f} m/s")
    options = {obj: trajectory_options_of_args(obj, args)
               for obj in ("effectiveness", "efficiency")}
    every = TrajectorySettings.of(**options["effectiveness"]).as_dict()
    grid = {name: every[name] for name in ("num_points", "margin", "limit_tolerance",
                                           "check_points", "max_flight_time")}
    findings = precheck(mission, k, hard=True, **grid)
    if not findings:
        print("pre-check: no finding")
    for f in findings:
        print(f"pre-check: {f.severity}: {f.message}")
    if any(f.severity == "impossible" for f in findings):
        print(f"uas-codesign check-mission: {args.mission_file}: refused: the mission cannot "
              "be flown (the impossible findings above)", file=sys.stderr)
        return 2
    failed = 0
    for objective in ("effectiveness", "efficiency"):
        t0 = time.perf_counter()
        res = get_optimizer(mission, objective, **options[objective]).solve(k)
        wall = time.perf_counter() - t0
        head = (f"{objective:>13}: {'converged' if res.success else 'FAILED'}: T_f "
                f"{res.flight_time:.3f} s, energy {res.J_energy:.2f} N s, {res.iterations} "
                f"iterations, {wall:.2f} s")
        if res.success:
            print(f"{head}; limits within {res.limit_overshoot:.2%} of their range between "
                  f"grid points; start: {res.guess_source}")
        else:
            failed += 1
            print(f"{head}; start: {res.guess_source}")
            print(f"{'':>15}{res.diagnosis or res.diagnose()}")
    return 1 if failed else 0


def cmd_sequential(args):
    """The paper's Fig. 1 baseline, sequential design.

    The airframe alone for the flat model's maximum L/D in level flight at 22 m/s, subject
    to stability (SLSQP), then that design's two trajectory optimizations: the same
    aircraft model (drag, zero-lift angle, coefficients) in both steps.
    """
    from ._om_compat import restoring_failed_steps
    from .codesign import build_sequential_problem, design_of, evaluate_design

    _check_model_args(args)
    settings = _model_settings(args)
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
    from .xdsm import write_diagrams

    def note(text):
        print(f"uas-codesign xdsm: {text}", file=sys.stderr)

    for path in write_diagrams(args.out, pdf=not args.no_pdf, note=note):
        print(path)
    return 0


def _trajectory_args(p):
    """The ``trajectory`` command's solver and output flags."""
    p.add_argument("--objective", choices=("both", "efficiency", "effectiveness"),
                   default="both",
                   help="which optimum: efficiency (min energy), effectiveness (min time) or "
                        "both (default)")
    _solver_args(p)
    p.add_argument("--num-samples", type=int, default=201,
                   help="rows of the CSV and JSON, uniform in time over the flight, both "
                        "ends included, in [2, 100001] (default 201)")
    p.add_argument("--no-figures", action="store_true", help="only the CSV and JSON files")
    p.add_argument("--out", default=".",
                   help="folder for the files and figures (default: here)")


def _solver_args(p):
    """The trajectory solver's flags (``trajectory``, ``run``): default the co-design's."""
    defaults = codesign_defaults()

    def what(name):
        low, high, description = bounds(name)
        return f"{description}, in [{low:g}, {high:g}] (default {defaults[name]:g}"

    p.add_argument("--num-points", type=int, default=None, help=what("num_points") + ")")
    p.add_argument("--num-breakpoints", type=int, default=None,
                   help=what("num_breakpoints") + "); the basis has num_breakpoints - 1 + "
                        "degree functions per flat output (default "
                        f"{defaults['num_breakpoints'] - 1 + defaults['degree']})")
    p.add_argument("--degree", type=int, default=None, help=what("degree") + ")")
    p.add_argument("--max-iter", type=int, default=None,
                   help=what("max_iter") + ", the co-design's; then the fallback starts "
                                           "take over)")
    p.add_argument("--max-time", type=float, default=None, help=what("max_time") + ")")
    p.add_argument("--time-budget", type=float, default=None, help=what("time_budget") + ")")


def build_parser():
    """The argument parser of ``uas-codesign``."""
    parser = argparse.ArgumentParser(
        prog="uas-codesign",
        description=("Multi-objective co-design of a tailless blended-wing-body UAS "
                     "(Wauters, Lefebvre, Crevecoeur): airframe and trajectory optimized "
                     "together."),
        epilog=("The main job: 'uas-codesign run' (the paper's budget, 2-3 min on two "
                "cores) or 'uas-codesign run --initial 8 --infill 4' (half a minute); then "
                "look in "
                "codesign_run/ (summary.json, table1.md, *.png). 'uas-codesign COMMAND "
                "--help' for a command's options."))
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    p = sub.add_parser("designs", help="analyse the paper's four named designs (table)",
                       description=cmd_designs.__doc__)
    _lattice_args(p)
    p.add_argument("--compare-avl", action="store_true",
                   help="also run real AVL (needs the 'avl' extra: optvl)")
    _model_args(p)
    p.add_argument("--json", action="store_true", help="print JSON instead of tables")
    p.set_defaults(func=cmd_designs)

    p = sub.add_parser("aero", help="analyse one design", description=cmd_aero.__doc__)
    _design_args(p)
    _lattice_args(p)
    p.add_argument("--x-cg", type=float, default=0.13,
                   help="centre of gravity aft of the root leading edge [m] (default 0.13)")
    p.add_argument("--backend", choices=("builtin", "avl"), default="builtin",
                   help="our vortex lattice (default) or real AVL through optvl")
    _model_args(p)
    p.add_argument("--json", action="store_true", help="print JSON")
    p.set_defaults(func=cmd_aero)

    def study_args(p):
        p.add_argument("--quiet", action="store_true", help="no progress bar")
        p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
        _spec_args(p, ExecutionSpec, {"workers": f" (every usable core: {usable_cores()} "
                                                 "here)"})

    def model_args(p):
        _model_args(p)
        p.add_argument("--mission", default=None,
                       help="mission YAML file (default: the paper's survey)")

    p = sub.add_parser("run", help="run the multi-objective co-design",
                       description=cmd_run.__doc__)
    _spec_args(p, DriverSpec)
    p.add_argument("--out", default="codesign_run", help="output folder (default codesign_run)")
    model_args(p)
    _solver_args(p)
    study_args(p)
    p.set_defaults(func=cmd_run)

    p = sub.add_parser("resume", help="continue a crashed run", description=cmd_resume.__doc__)
    p.add_argument("dir", help="the run's output folder")
    study_args(p)
    p.set_defaults(func=cmd_resume)

    p = sub.add_parser("report", help="rebuild a run's tables and figures",
                       description=cmd_report.__doc__)
    p.add_argument("dir", help="the run's output folder")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG figures")
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("trajectory", help="optimize, write (CSV, JSON) and plot one design's "
                                          "trajectories", description=cmd_trajectory.__doc__)
    _design_args(p)
    p.add_argument("--coefficients", default=None, metavar="FILE",
                   help="fly your own aircraft: a JSON object of flat-model coefficients by "
                        "name (kL, kD, k_l, k_m, k_n; alpha_0 [deg], kDi, suction optional), "
                        "or 'uas-codesign aero --json' output; then the design and aircraft "
                        "model flags are not used")
    model_args(p)
    _trajectory_args(p)
    p.set_defaults(func=cmd_trajectory)

    p = sub.add_parser("check-mission", help="pre-check a mission file and solve it once per "
                                             "objective", description=cmd_check_mission.__doc__)
    p.add_argument("mission_file", help="mission YAML file")
    _model_args(p)
    _solver_args(p)
    p.set_defaults(func=cmd_check_mission)

    p = sub.add_parser("sequential", help="the sequential baseline (paper Fig. 1)",
                       description=cmd_sequential.__doc__)
    model_args(p)
    p.set_defaults(func=cmd_sequential)

    p = sub.add_parser("xdsm", help="write the XDSM diagrams", description=cmd_xdsm.__doc__)
    p.add_argument("--out", default="xdsm", help="output folder (default xdsm)")
    p.add_argument("--no-pdf", action="store_true", help="only the .tex files")
    p.set_defaults(func=cmd_xdsm)
    return parser


def main(argv=None):
    """Entry point of the ``uas-codesign`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    from .drivers.core import AllDesignsFailedError
    from .drivers.ledger import LedgerError
    from .flight.mission import MissionError
    from .study import FlatModelWarning, StudyError, StudyWarning

    show = warnings.showwarning

    def one_line(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, (StudyWarning, FlatModelWarning)):
            print(f"uas-codesign {args.command}: warning: {message}", file=sys.stderr)
        else:
            show(message, category, filename, lineno, file, line)

    warnings.showwarning = one_line
    try:
        return args.func(args)
    except SpecError as exc:  # a setting: the flag that sets it, and why
        print(f"uas-codesign {args.command}: error: {exc.for_command_line()}", file=sys.stderr)
        return 2
    except (ValueError, ImportError, NotImplementedError, StudyError, MissionError,
            LedgerError, AllDesignsFailedError) as exc:
        # bad input: one clear line, no traceback
        print(f"uas-codesign {args.command}: error: {exc}", file=sys.stderr)
        return 2
    finally:
        warnings.showwarning = show


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
