"""``uas-codesign trajectory`` and ``check-mission``: one design's flights."""

import json
import sys

import numpy as np

from ..aero.coefficients import COEFFICIENT_NAMES
from ..aero.designs import NAMED_DESIGNS
from ..aero.geometry import DESIGN_BOUNDS
from ..flight.settings import TrajectorySettings
from .arguments import (
    aircraft_of_args,
    check_solver_flags,
    check_trajectory_args,
    model_settings,
    trajectory_options_of_args,
    values_of,
)


def flat_coefficients(design, args):
    """The flat-model coefficients and the stability derivatives from the aero chain."""
    craft = aircraft_of_args(design, args)
    k = values_of(craft, COEFFICIENT_NAMES)
    k["alpha_0"] = float(np.radians(k["alpha_0"]))  # the flight core's unit (as
    # codesign.flight_coefficients reads it from a problem)
    stability = values_of(craft, ("Cm_alpha", "Cn_beta"))
    return k, stability


def read_coefficients_file(path):
    """The flat-model coefficients of a JSON file, as the flight core takes them.

    The file holds them by name (alpha_0 in deg, the interface's unit), flat or under
    ``"coefficients"`` as ``uas-codesign aero --json`` prints them; kL, kD, k_l, k_m, k_n
    are needed, alpha_0, kDi and suction may be left out (0, the paper's eq. 6a).
    """
    from ..flight.dynamics import coefficient_vector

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

    from .. import plots
    from ..flight import get_optimizer, load_mission
    from ..trajectory_io import write_trajectory

    check_trajectory_args(args)
    mission = load_mission(args.mission)
    out = pathlib.Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"--out {str(out)!r}: cannot create the folder ({exc.strerror})"
                         ) from None
    if args.coefficients is not None:  # the user's aircraft, not the aero chain's
        design, stability = None, None
        k = read_coefficients_file(args.coefficients)
    else:
        design = {name: getattr(args, name) for name in DESIGN_BOUNDS}
        k, stability = flat_coefficients(design, args)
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
        extra = ({"design": design, **model_settings(args), "stability": stability}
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

    from ..flight import get_optimizer, load_mission
    from ..flight.envelope import steady_envelope
    from ..flight.precheck import precheck

    check_solver_flags(args)
    mission = load_mission(args.mission_file)
    design = dict(NAMED_DESIGNS["default"])
    k, _ = flat_coefficients(design, args)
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
