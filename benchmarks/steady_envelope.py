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

With ``--survey`` it also solves the default design's two survey optima (the
co-design's trajectory settings) and prints what they fly: the speed range, the
tightest horizontal turn radius and the largest bank, the largest virtual yaw torque
r_z, and how far a forward simulation of their inputs ends without r_z.

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/steady_envelope.py
[--drag-model profile] [--zero-lift-angle lattice] [--leading-edge-suction 1] [--survey]``
"""

import argparse
import math
import warnings

import numpy as np
from scipy.optimize import brentq

from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import analyze_aircraft
from uas_codesign_mdao.flight import load_mission, steady_envelope
from uas_codesign_mdao.flight.performance import flat_performance

SPEEDS = (15.0, 17.5, 20.0, 22.5, 25.0, 27.5, 30.0)


def coefficients(design, args):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # design3's -6.083 deg twist is the paper's
        craft = analyze_aircraft(design, drag_model=args.drag_model,
                                 zero_lift_angle=args.zero_lift_angle,
                                 leading_edge_suction=args.leading_edge_suction)
    k = {n: craft[n][0] for n in ("kL", "kD", "k_l", "k_m", "k_n", "kDi", "suction")}
    k["alpha_0"] = math.radians(craft["alpha_0"][0])
    return k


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
    for a in np.linspace(1e-4, lim.alpha_max, 3001):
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
    parser.add_argument("--survey", action="store_true")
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
    envelopes = {}
    for name, design in NAMED_DESIGNS.items():
        k = coefficients(design, args)
        env = steady_envelope(k, mission)
        perf = flat_performance(k, mission.vehicle, 22.0)
        envelopes[name] = (k, env)
        cells = [k["kL"], k["kD"], math.degrees(k["alpha_0"]), env.v_level_min,
                 math.degrees(perf.alpha_trim), perf.thrust_cruise, perf.LD_cruise,
                 env.thrust_level_min, env.v_thrust_min, env.v_level_max, env.v_bank,
                 env.r_bank, env.r_sustained, env.v_sustained, math.degrees(env.climb_max),
                 env.v_climb]
        print(f"{name:>8} " + " ".join(f"{c:8.4g}" for c in cells))
    for label, field in (("slowest level flight", "v_level_min"),
                         ("bank-limit turn speed", "v_bank"), ("its radius", "r_bank"),
                         ("tightest sustained turn", "r_sustained"),
                         ("its speed", "v_sustained")):
        values = [getattr(env, field) for _, env in envelopes.values()]
        print(f"range over the named designs, {label}: {min(values):.1f}-{max(values):.1f}")
    k, env = envelopes["default"]
    print("\ndefault design, per speed: level turn at the bank limit, the tightest sustained "
          "turn (and what limits it), the steepest sustained climb")
    print(f"{'V':>6} {'R bank':>7} {'R sust':>7} {'bank':>6} {'limit':>7} {'climb':>6}")
    for V, r_bank, radius, bank, limit, climb in tables(k, mission):
        print(f"{V:6.1f} {r_bank:7.1f} {radius:7.1f} {bank:6.1f} {limit:>7} {climb:6.1f}")
    if args.survey:
        survey(k, args)


def survey(k, args):
    """What the default design's survey optima fly (the co-design's settings)."""
    from uas_codesign_mdao.codesign import trajectory_settings
    from uas_codesign_mdao.flight import get_optimizer

    print("\ndefault design, survey optima (co-design trajectory settings)")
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


if __name__ == "__main__":
    main()
