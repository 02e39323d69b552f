"""The steady-flight envelope of the named designs: the numbers docs/missions.md and the
suite's mission headers quote.

For each of the paper's named designs (the co-design's aero chain with its defaults, or
``--drag-model`` / ``--zero-lift-angle`` / ``--leading-edge-suction``), the default vehicle and
limits: level flight (slowest at alpha_max, cruise trim at 22 m/s, least thrust, fastest
at thrust_max), the level turn at the bank and alpha limits, the tightest sustained turn,
the steepest sustained climb (``uas_codesign_mdao.flight.steady_envelope``), and for the
default design the tables of sustained turns and climbs per speed, computed here from
the relations of ``flight/precheck.py`` (lift and drag per V^2, ``A(a)`` and ``B(a)``)
by brute force over the angle of attack. The ranges over the designs are what the
suite's headers state.

With ``--headers`` it prints the envelope lines the suite's mission headers carry
(ranges over the named designs). With ``--survey`` it also solves the default design's
two survey optima (the
co-design's trajectory settings) and prints what they fly: the speed range, the
tightest horizontal turn radius and the largest bank, the largest virtual yaw torque
r_z, and how far a forward simulation of their inputs ends without r_z.

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/steady_envelope.py
[--drag-model profile] [--zero-lift-angle lattice] [--leading-edge-suction 1] [--headers]
[--survey] [--json PATH]``; the documentation quotes the records
``benchmarks/results/steady_envelope.json`` (``--survey``), ``steady_envelope_tilt.json``
(``--leading-edge-suction 0``) and ``steady_envelope_paper.json`` (``--drag-model paper
--zero-lift-angle none --leading-edge-suction 0``)
"""

import argparse
import math
import warnings

import numpy as np
from _common import write_record
from scipy.optimize import brentq

from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import analyze_aircraft
from uas_codesign_mdao.flight import load_mission, steady_envelope
from uas_codesign_mdao.flight.dynamics import PAPER_INERTIA, coefficient_vector, plate_inertia
from uas_codesign_mdao.flight.guesses import guess_speed
from uas_codesign_mdao.flight.performance import flat_performance
from uas_codesign_mdao.flight.precheck import energy_reach

SPEEDS = (15.0, 17.5, 20.0, 22.5, 25.0, 27.5, 30.0)


def coefficients(design, args):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # design3's -6.083 deg twist is the paper's
        craft = analyze_aircraft(design, drag_model=args.drag_model,
                                 zero_lift_angle=args.zero_lift_angle,
                                 leading_edge_suction=args.leading_edge_suction)
    k = {n: craft[n][0] for n in ("kL", "kD", "k_l", "k_m", "k_n", "kDi", "suction")}
    k["alpha_0"] = math.radians(craft["alpha_0"][0])
    return k, float(craft["CD0"][0]) if "CD0" in craft else None  # none under the paper model


def lift_drag(a, k):
    """Drag A(a) and lift B(a) of the airframe per V^2 (flight/precheck.py's relations):
    eq. 6a's tilt blended with the lattice's polar by the leading-edge suction."""
    t0 = math.tan(k["alpha_0"])
    c, s = math.cos(a), math.sin(a)
    drag = k["kD"] * c * c + k["kL"] * s * s - k["kL"] * t0 * s * c
    lift = (k["kL"] - k["kD"]) * s * c - k["kL"] * t0 * c * c
    n = k["kL"] * (s - t0 * c)
    polar = k["kD"] + k["kDi"] * n * n
    S = k["suction"]
    return (1 - S) * drag + S * polar, (1 - S) * lift + S * (n - polar * s) / c


def tables(k, mission):
    lim, veh = mission.limits, mission.vehicle
    W, g = veh.mass * veh.g, veh.g
    t0 = math.tan(k["alpha_0"])
    rows = []
    for V in SPEEDS:
        # sustained level turn: alpha by the alpha limit or the thrust limit, bank <= max
        def thrust_excess(a):
            drag, _ = lift_drag(a, k)
            return V * V * drag / math.cos(a) - lim.thrust_max
        lo = max(0.0, math.atan(t0))
        a_t = brentq(thrust_excess, lo, 1.4) if thrust_excess(lo) < 0 < thrust_excess(1.4) \
            else (lo if thrust_excess(lo) >= 0 else 1.4)
        a = min(lim.alpha_max, a_t)
        n = min(1 / math.cos(lim.bank_max), k["kL"] * V * V * (math.tan(a) - t0) / W)
        radius = V * V / (g * math.sqrt(n * n - 1)) if n > 1 else math.inf
        limit = "bank" if n >= 1 / math.cos(lim.bank_max) - 1e-12 else (
            "alpha" if lim.alpha_max <= a_t else "thrust")
        climb = _climb_at(V, k, lim, W)
        rows.append((V, V * V / (g * math.tan(lim.bank_max)), radius,
                     math.degrees(math.acos(1 / n)) if n > 1 else 0.0, limit, climb))
    return rows


def _climb_at(V, k, lim, W):
    """Steepest steady climb at speed V with thrust <= thrust_max: the flight-path angle
    gamma with F_t = W sin(gamma), F_n = W cos(gamma), maximized over alpha."""
    best = -math.inf
    # angles of attack that lift (the normal force is negative below alpha_0)
    for a in np.linspace(max(1e-4, k["alpha_0"]), lim.alpha_max, 3001):
        drag, lift = lift_drag(a, k)
        # F_t^2 + F_n^2 = W^2 for T: T^2 + 2 T V^2 (lift sin a - drag cos a) + V^4 (...) = W^2
        p = V * V * (lift * math.sin(a) - drag * math.cos(a))
        disc = p * p - V ** 4 * (lift * lift + drag * drag) + W * W
        if disc < 0:
            continue
        for T in (-p + math.sqrt(disc), -p - math.sqrt(disc)):
            if lim.thrust_min <= T <= lim.thrust_max:
                ft = T * math.cos(a) - V * V * drag
                fn = T * math.sin(a) + V * V * lift
                best = max(best, math.atan2(ft, fn))
    return math.degrees(best)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--drag-model", default="profile")
    parser.add_argument("--zero-lift-angle", default="lattice")
    parser.add_argument("--leading-edge-suction", type=float, default=1.0)
    parser.add_argument("--headers", action="store_true")
    parser.add_argument("--survey", action="store_true")
    parser.add_argument("--json", default=None, help="write every figure to this JSON record")
    args = parser.parse_args()
    mission = load_mission(None)
    print(f"steady envelope: drag_model {args.drag_model}, zero_lift_angle "
          f"{args.zero_lift_angle}, leading_edge_suction {args.leading_edge_suction:g}; "
          f"vehicle m = "
          f"{mission.vehicle.mass:g} kg, default limits (speeds m/s, radii m, angles deg, "
          "thrust N)")
    header = ("design", "kL", "kD", "alpha_0", "v_min", "trim22", "T22", "LD22", "T_min",
              "at V", "v_max", "v_bank", "r_bank", "r_sust", "at V", "climb", "at V")
    print(" ".join(f"{h:>8}" for h in header))
    envelopes, rows = {}, []
    for name, design in NAMED_DESIGNS.items():
        k, cd0 = coefficients(design, args)
        env = steady_envelope(k, mission)
        perf = flat_performance(k, mission.vehicle, 22.0)
        envelopes[name] = (k, env)
        row = dict(design=name, kL=k["kL"], kD=k["kD"], kDi=k["kDi"], CD0=cd0,
                   alpha_0=math.degrees(k["alpha_0"]), v_level_min=env.v_level_min,
                   alpha_trim22=math.degrees(perf.alpha_trim), thrust22=perf.thrust_cruise,
                   LD22=perf.LD_cruise, LD_max=perf.LD_max, speed_LD_max=perf.speed_LD_max,
                   thrust_level_min=env.thrust_level_min, v_thrust_min=env.v_thrust_min,
                   v_level_max=env.v_level_max, v_bank=env.v_bank, r_bank=env.r_bank,
                   r_sustained=env.r_sustained, v_sustained=env.v_sustained,
                   bank_sustained=math.degrees(env.bank_sustained),
                   climb_max=math.degrees(env.climb_max), v_climb=env.v_climb,
                   guess_speed=guess_speed(coefficient_vector(k), mission.vehicle))
        rows.append(row)
        cells = [row[c] for c in ("kL", "kD", "alpha_0", "v_level_min", "alpha_trim22",
                                  "thrust22", "LD22", "thrust_level_min", "v_thrust_min",
                                  "v_level_max", "v_bank", "r_bank", "r_sustained",
                                  "v_sustained", "climb_max", "v_climb")]
        print(f"{name:>8} " + " ".join(f"{c:8.4g}" for c in cells))
    ranges = {}
    for label, field in (("slowest level flight", "v_level_min"),
                         ("bank-limit turn speed", "v_bank"), ("its radius", "r_bank"),
                         ("tightest sustained turn", "r_sustained"),
                         ("its speed", "v_sustained")):
        values = [getattr(env, field) for _, env in envelopes.values()]
        ranges[field] = dict(min=min(values), max=max(values))
        print(f"range over the named designs, {label}: {min(values):.1f}-{max(values):.1f}")
    k, env = envelopes["default"]
    bound = energy_bound(k, mission)
    print(f"\ndefault design, pre-check energy bound in {bound['flight_time']:g} s: a level "
          f"path of at most {bound['path_km']:.1f} km, a climb of at most "
          f"{bound['climb_km']:.1f} km")
    print("\ndefault design, per speed: level turn at the bank limit, the tightest sustained "
          "turn (and what limits it), the steepest sustained climb")
    print(f"{'V':>6} {'R bank':>7} {'R sust':>7} {'bank':>6} {'limit':>7} {'climb':>6}")
    speeds = []
    for V, r_bank, radius, bank, limit, climb in tables(k, mission):
        speeds.append(dict(V=V, r_bank=r_bank, r_sustained=radius, bank=bank, limit=limit,
                           climb=climb))
        print(f"{V:6.1f} {r_bank:7.1f} {radius:7.1f} {bank:6.1f} {limit:>7} {climb:6.1f}")
    extra = {}
    if args.headers:
        headers(envelopes, mission)
    if args.survey:
        extra["survey"] = survey(k, args)
    plate = plate_inertia(mission.vehicle.mass)
    write_record(args.json, "steady_envelope",
                 dict(drag_model=args.drag_model, zero_lift_angle=args.zero_lift_angle,
                      leading_edge_suction=args.leading_edge_suction,
                      mass=mission.vehicle.mass, weight=mission.vehicle.mass * mission.vehicle.g),
                 rows, ranges=ranges, energy_bound=bound, speeds=speeds,
                 plate_inertia=dict(zip(("Ixx", "Iyy", "Izz"), plate)),
                 plate_over_paper=[a / b for a, b in zip(plate, PAPER_INERTIA)], **extra)


def energy_bound(k, mission, flight_time=200.0):
    """The pre-check's certain energy bound (equal end speeds), in km."""
    reach = energy_reach(coefficient_vector(k), mission.limits, mission.vehicle, flight_time)
    return dict(flight_time=flight_time, path_km=reach["path"] / 1e3,
                climb_km=reach["climb"] / 1e3)


def headers(envelopes, mission):
    """The suite headers' envelope lines: ranges over the named designs."""
    lim, veh = mission.limits, mission.vehicle
    W = veh.mass * veh.g

    def span(values, fmt="{:.1f}"):
        lo, hi = min(values), max(values)
        return fmt.format(lo) if fmt.format(lo) == fmt.format(hi) else \
            f"{fmt.format(lo)}-{fmt.format(hi)}"

    envs = [env for _, env in envelopes.values()]
    climbs = {V: [_climb_at(V, k, lim, W) for k, _ in envelopes.values()] for V in (20.0, 25.0)}
    top = [env.v_level_max for env in envs]
    print("\nsuite header lines (named designs):")
    print(f"#   - level flight at alpha_max {math.degrees(lim.alpha_max):g} deg needs at least "
          f"{span([e.v_level_min for e in envs])} m/s, and thrust_max "
          f"{lim.thrust_max:g} N holds it up to {span(top, '{:.0f}')} m/s;")
    print(f"#   - a level turn at bank_max {math.degrees(lim.bank_max):g} deg held at alpha_max "
          f"needs {span([e.v_bank for e in envs])} m/s and has a")
    print(f"#     radius of {span([e.r_bank for e in envs])} m;")
    print(f"#   - the tightest sustained turn is {span([e.r_sustained for e in envs])} m at "
          f"{span([e.v_sustained for e in envs])} m/s, so a leg after a")
    print("#     heading change of more than 90 deg wants at least a turn diameter, "
          f"{span([2 * e.r_sustained for e in envs], '{:.0f}')} m;")
    print(f"#   - the steepest sustained climb at thrust_max {lim.thrust_max:g} N is "
          f"{span(climbs[25.0], '{:.0f}')} deg at 25 m/s and")
    print(f"#     {span(climbs[20.0], '{:.0f}')} deg at 20 m/s (thrust_max > weight {W:.1f} N: "
          "slow climbs are steeper).")


def survey(k, args):
    """What the default design's survey optima fly (the co-design's settings)."""
    from uas_codesign_mdao.codesign import trajectory_settings
    from uas_codesign_mdao.flight import get_optimizer

    print("\ndefault design, survey optima (co-design trajectory settings)")
    out = {}
    for objective in ("effectiveness", "efficiency"):
        options = trajectory_settings(objective)
        res = get_optimizer(None, objective, **options).solve(k)
        t = np.linspace(0.0, res.flight_time, 4001)
        smp = res.sample(t)
        vel = smp["velocity"]
        acc = np.gradient(vel, t, axis=0)
        horizontal = np.hypot(vel[:, 0], vel[:, 1])
        curvature = np.abs(vel[:, 0] * acc[:, 1] - vel[:, 1] * acc[:, 0]) / horizontal ** 3
        miss = res.simulate(num_points=101, with_yaw_torque=False)["position_error"]
        print(f"  {objective}: {'converged' if res.success else 'FAILED'}, J_energy "
              f"{res.J_energy:.2f} N s, T_f {res.flight_time:.3f} s; speed "
              f"{smp['speed'].min():.1f}-{smp['speed'].max():.1f} m/s; tightest turn "
              f"{1.0 / curvature.max():.1f} m; bank up to "
              f"{np.degrees(res.maxima['bank']):.1f} deg; thrust "
              f"{smp['thrust'].min():.2f}-{res.maxima['thrust']:.2f} N; alpha up to "
              f"{np.degrees(res.maxima['alpha']):.1f} deg; |beta| up to "
              f"{np.degrees(res.maxima['beta']):.2f} deg; elevons up to "
              f"{np.degrees(res.maxima['deflection']):.3f} deg; r_z up to "
              f"{res.maxima['yaw_torque']:.4f} N m; simulated without r_z it ends "
              f"{miss:.0f} m away")
        out[objective] = dict(
            success=bool(res.success), J_energy=res.J_energy, flight_time=res.flight_time,
            speed_min=smp["speed"].min(), speed_max=smp["speed"].max(),
            turn_radius_min=1.0 / curvature.max(), bank_max=np.degrees(res.maxima["bank"]),
            thrust_max=res.maxima["thrust"], alpha_max=np.degrees(res.maxima["alpha"]),
            beta_max=np.degrees(res.maxima["beta"]),
            deflection_max=np.degrees(res.maxima["deflection"]),
            yaw_torque_max=res.maxima["yaw_torque"], miss_without_yaw_torque=miss)
    return out


if __name__ == "__main__":
    main()
