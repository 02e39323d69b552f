"""Benchmark: the trajectory solve on the mission suite x the paper's named designs.

For every mission of the suite (``suite_missions()``: ten missions of different
character and the packaged survey), every named design (``NAMED_DESIGNS``, flat-model
coefficients the co-design's way: built-in lattice at its default size, the 'paper'
coefficient model, no calibration) and both objectives (effectiveness first, then
efficiency, as the co-design solves them), this runs two option sets in one process:

* ``after``: ``codesign.trajectory_settings(objective)``, the co-design's current
  settings, read at run time;
* ``before``: the co-design's earlier settings, frozen in
  :data:`BEFORE` (the baseline of the ratios).

Every measured solve is a real cold solve: the optimizers (NLPs) are built before the
clock starts and kept, but their cold-solve caches are emptied before each design, so
a design is never answered from an earlier run's cache; within a design the
efficiency solve may reuse its effectiveness twin's solve, exactly as in the co-design.

Per solve it prints success, whether the optimum passes its own limit check (limits
within the optimizer's ``limit_tolerance`` of their range on an independent 1001-point
grid; targets, inlet, outlet and end speeds within 1e-3), iterations, the result's
``solve_time`` and the wall time of the ``solve_trajectory`` call, J_energy and
J_time, and the gap to the best of a wide multi-start on the same problem (Fourier
and spline guesses flown at 0.7-1.6 x their flight time, and the other objective's
optima; 1000 iterations, 120 s each). Per design it checks the sanity rule of issue
13 item 3: each optimum no worse on its own objective than the other objective's
optimum (evaluated exactly: zero IPOPT iterations from it), and the efficiency
optimum using no more energy, the effectiveness optimum no more time, than the other.
Totals: convergence rates, gaps, times, rule violations, and the survey's cold solve
times (default design, median of 3) after / before.

Target: >= 95 % of design-mission pairs converge and pass their check;
>= 95 % of solves within 1 % of the multi-start best; survey cold solves no slower
than today (effectiveness 0.52 s, efficiency 1.28 s median on one core).

Run from the repository root: ``PYTHONPATH=. python3 benchmarks/bench_missions.py
[--missions a,b] [--designs d1,d2] [--sets before,after] [--no-multistart]
[--json PATH]`` (without ``PYTHONPATH=.`` an installed copy of the package may be
measured instead of this checkout; the first line printed names the one used).
"""

import argparse
import dataclasses
import json
import os
import pathlib
import subprocess
import time
import warnings

import numpy as np
from threadpoolctl import threadpool_limits

import uas_codesign_mdao
from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import analyze_aircraft, trajectory_settings
from uas_codesign_mdao.flight import (
    OPTIMIZERS,
    Guess,
    TrajectorySettings,
    get_optimizer,
    solve_trajectory,
)
from uas_codesign_mdao.flight.mission import SUITE_SURVEY, suite_missions

OBJECTIVES = ("effectiveness", "efficiency")  # the co-design's order (warm-up reuses the first)

#: The co-design's earlier per-objective trajectory settings
#: (``codesign.trajectory_settings`` at commit 9ccae38), frozen as the "before" baseline.
#: Options the solver gains later get their legacy values here (an entry per objective);
#: a name TrajectoryOptimizer does not know stops the run with an error naming it.
#: Legacy values of options added since: no basis growth, and no budget over the whole
#: call (each IPOPT solve was capped by max_time alone).
_LEGACY = dict(basis_fallback=(), time_budget=3600.0, end_points=0)
BEFORE = {
    "effectiveness": dict(max_iter=200, max_time=60.0, **_LEGACY),
    "efficiency": dict(max_iter=200, max_time=60.0, warmup="effectiveness", **_LEGACY),
}

#: TrajectoryOptimizer's defaults at commit 9ccae38. An option whose default has
#: changed since, and that BEFORE does not set, is pinned to this value in the "before"
#: runs (and said so); an option added since must be given its legacy value in BEFORE.
BEFORE_DEFAULTS = dict(
    num_points=101, degree=6, num_breakpoints=8, tau_end=5.0, yaw_model="augmented",
    margin=0.01, weights=(1e-4, 1e-2, 1e-3, 1e-1), min_forward_speed=1.0,
    max_flight_time=200.0, max_iter=500, max_time=120.0, lifted=True, limit_tolerance=1e-3,
    max_refinements=3, check_points=1001, level_ends=True, warmup=None,
    derivatives="structured", fallback=True, solver_options=None)

#: Multi-start reference: flight-time factors of each guess, and generous solver caps.
TIME_FACTORS = (0.7, 0.85, 1.0, 1.25, 1.6)
MULTISTART_CAPS = dict(max_iter=1000, max_time=120.0)  # and the same time_budget, if any
END_TOLERANCE = 1e-3    # target miss, inlet, outlet [m] and end-speed mismatch [m/s]
RULE_TOLERANCE = 1e-3   # relative slack of the sanity rules (solver tolerance, not physics)
WITHIN = 0.01           # "within 1 % of the multi-start best"
SURVEY_REPEATS = 3
ISSUE_SURVEY_TIMES = {"effectiveness": 0.52, "efficiency": 1.28}  # the earlier cold-solve times [s]


# ---------------------------------------------------------------- settings

def _signature_defaults():
    return TrajectorySettings.defaults()


def _validated(options, where):
    """The options, or one clear error naming any TrajectoryOptimizer does not know."""
    allowed = _signature_defaults()
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise SystemExit(f"{where}: unknown trajectory setting(s) {unknown}; "
                         f"allowed: {sorted(allowed)}")
    return dict(options)


def before_settings(objective, notes):
    """BEFORE[objective], plus today's value of every option whose default moved since."""
    options = _validated(BEFORE[objective], f"BEFORE[{objective!r}]")
    current = _signature_defaults()
    for name, default in current.items():
        if name in options:
            continue
        if name not in BEFORE_DEFAULTS:
            notes.add(f"before: new option {name!r} (default {default!r}) is not set in "
                      f"BEFORE; the before runs use its current default")
        elif repr(default) != repr(BEFORE_DEFAULTS[name]):
            options[name] = BEFORE_DEFAULTS[name]
            notes.add(f"before: {name}={BEFORE_DEFAULTS[name]!r} pinned (current default "
                      f"{default!r})")
    return options


def after_settings(objective):
    """The co-design's current settings (read at run time)."""
    return _validated(trajectory_settings(objective), f"trajectory_settings({objective!r})")


def multistart_settings(options):
    """A set's options with the multi-start's caps (the same problem, more freedom)."""
    settings = {**options, **MULTISTART_CAPS}
    if "time_budget" in _signature_defaults():  # a budget per call must not cut the caps
        settings["time_budget"] = MULTISTART_CAPS["max_time"]
    settings.pop("warmup", None)  # starts are given
    return settings


def _full(options):
    """Options with every default filled in: equal problems give equal keys."""
    full = {**_signature_defaults(), **options}
    return tuple(sorted((name, repr(value)) for name, value in full.items()))


# ---------------------------------------------------------------- designs

def design_coefficients(name):
    """Flat-model k of a named design, as the co-design's aero chain computes them (its
    defaults: profile drag, the lattice's zero-lift angle and polar, the 'paper' torque
    model; alpha_0 in the flight core's rad)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # design3's -6.083 deg twist is the paper's
        craft = analyze_aircraft(NAMED_DESIGNS[name])
    k = {n: float(craft[n][0]) for n in ("kL", "kD", "k_l", "k_m", "k_n", "kDi", "suction")}
    k["alpha_0"] = float(np.radians(craft["alpha_0"][0]))
    return k


# ---------------------------------------------------------------- caches

def forget_cold_solves(k):
    """Forget every built optimizer's last cold solve (the NLPs stay built).

    Checked through the public ``cached_cold_solve``: a solve still cached stops the
    run instead of timing cached answers.
    """
    OPTIMIZERS.forget_solves()
    if any(opt.cached_cold_solve(k) is not None for opt in OPTIMIZERS):
        raise SystemExit("OPTIMIZERS.forget_solves() left a cold solve cached")


# ---------------------------------------------------------------- one solve

def limit_check(opt, result):
    """Own limit check of a result: passes, worst relative limit violation, its name."""
    try:
        viol = result.check()
    except Exception as exc:  # a failed solve can leave a trajectory that cannot be sampled
        return dict(passes=False, rel_violation=float("inf"), worst=f"check failed: {exc}",
                    ends=float("inf"), violations={})
    rel = {name: opt.relative_violation({name: value}) for name, value in viol.items()
           if name not in ("inlet", "outlet", "target_miss", "end_speeds")}
    ends = {name: viol[name] for name in ("inlet", "outlet", "target_miss", "end_speeds")
            if name in viol}
    worst_rel = max(rel.values(), default=0.0)
    worst_end = max(ends.values(), default=0.0)
    if worst_end > END_TOLERANCE and worst_end / END_TOLERANCE > worst_rel / opt.limit_tolerance:
        worst = f"{max(ends, key=ends.get)} {worst_end:.3g} m"
    elif worst_rel > 0:
        worst = f"{max(rel, key=rel.get)} {worst_rel:.2%} of range"
    else:
        worst = "-"
    passes = (bool(np.isfinite(worst_rel)) and worst_rel <= opt.limit_tolerance
              and worst_end <= END_TOLERANCE)
    return dict(passes=bool(passes), rel_violation=float(worst_rel), worst=worst,
                ends=float(worst_end), violations={n: float(v) for n, v in viol.items()})


def summarize(opt, result, wall=None, built=False):
    check = limit_check(opt, result)
    row = dict(success=bool(result.success), message=str(result.message),
               iterations=int(result.iterations), solve_time=float(result.solve_time),
               J=float(result.objective_value), J_energy=float(result.J_energy),
               J_time=float(result.flight_time), guess_source=str(result.guess_source),
               margin=float(result.margin), **check)
    row["ok"] = row["success"] and row["passes"]
    if wall is not None:
        row.update(wall_time=float(wall), built_during_call=bool(built))
    return row


def timed_solve(k, path, objective, options):
    """One solve_trajectory call: the result and the call's wall time."""
    before = len(OPTIMIZERS)
    t0 = time.perf_counter()
    result = solve_trajectory(k, path, objective, **options)
    wall = time.perf_counter() - t0
    return result, wall, len(OPTIMIZERS) > before


def exact_value(k, path, objective, options, other):
    """This objective's value at the other objective's optimum (zero IPOPT iterations)."""
    # on the other optimum's basis (a result on a grown basis has 25 functions)
    basis = {"num_breakpoints": len(other.optimizer.basis.breakpoints)}
    opt = get_optimizer(path, objective, **{**options, "max_iter": 0, "fallback": False,
                                            "warmup": None, **basis})
    start = Guess(other.coefficients.copy(), other.flight_time, other.tau_targets.copy(),
                  source="other objective's optimum, evaluated")
    res = opt.solve(k, initial_guess=start)
    moved = float(np.max(np.abs(res.coefficients - other.coefficients)))
    moved = max(moved, abs(res.flight_time - other.flight_time))
    # zero iterations return the start unless IPOPT pushed it off a bound
    return float(res.objective_value) if moved < 1e-9 else float("nan")


# ---------------------------------------------------------------- multi-start

def multistart(k, path, objective, options, others):
    """Best check-passing objective over the wide multi-start; each start's outcome."""
    opt = get_optimizer(path, objective, **multistart_settings(options))
    starts = []
    for base in (opt.fourier_guess(k), opt.spline_guess(k)):
        for factor in TIME_FACTORS:
            starts.append(dataclasses.replace(base, flight_time=factor * base.flight_time,
                                              source=f"{base.source} x{factor:g}"))
    for label, other in others:
        if other.coefficients.shape == starts[0].coefficients.shape:
            starts.append(Guess(other.coefficients.copy(), other.flight_time,
                                other.tau_targets.copy(),
                                source=f"{other.objective} optimum ({label})"))
    runs = []
    for start in starts:
        t0 = time.perf_counter()
        res = opt.solve(k, initial_guess=start)
        row = summarize(opt, res)
        row.update(start=start.source, wall_time=time.perf_counter() - t0)
        runs.append(row)
    good = [r["J"] for r in runs if r["ok"]]
    return (min(good) if good else None), runs


# ---------------------------------------------------------------- the run

def run_mission(mission, path, designs, sets, ks, do_multistart):
    rows, rules, refs = [], [], {}
    results = {}
    for set_name, options in sets.items():
        for objective in OBJECTIVES:
            get_optimizer(path, objective, **options[objective])  # build off the clock
        for design in designs:
            k = ks[design]
            forget_cold_solves(k)
            for objective in OBJECTIVES:
                opts = options[objective]
                result, wall, built = timed_solve(k, path, objective, opts)
                row = summarize(get_optimizer(path, objective, **opts), result, wall, built)
                row.update(mission=mission, design=design, objective=objective, set=set_name)
                rows.append(row)
                results[set_name, design, objective] = (result, row)
                print(_row_line(row), flush=True)
            rules.append(sanity(mission, design, set_name, k, path, options, results))
    if do_multistart:
        for design in designs:
            for objective in OBJECTIVES:
                other = OBJECTIVES[1 - OBJECTIVES.index(objective)]
                problems = {}
                for set_name, options in sets.items():
                    settings = multistart_settings(options[objective])
                    problems.setdefault(_full(settings), []).append(set_name)
                for names in problems.values():
                    others = [(s, results[s, design, other][0]) for s in names
                              if results[s, design, other][1]["ok"]]
                    t0 = time.perf_counter()
                    best, runs = multistart(ks[design], path, objective,
                                            sets[names[0]][objective], others)
                    refs[design, objective, tuple(names)] = dict(
                        best=best, runs=runs, sets=names, wall_time=time.perf_counter() - t0)
                    for s in names:
                        row = results[s, design, objective][1]
                        row["J_best"] = best
                        row["gap"] = ((row["J"] - best) / abs(best)
                                      if best is not None and row["ok"] else None)
                    n_ok = sum(r["ok"] for r in runs)
                    print(f"  multi-start {mission} {design} {objective} ({','.join(names)}): "
                          f"{n_ok}/{len(runs)} starts pass, best "
                          + (f"{best:.6g}" if best is not None else "none")
                          + f", {time.perf_counter() - t0:.0f} s", flush=True)
    return rows, rules, refs


def sanity(mission, design, set_name, k, path, options, results):
    """Issue 13 item 3 on one design: each optimum no worse than the other one."""
    eff, r_eff = results[set_name, design, "effectiveness"]
    efc, r_efc = results[set_name, design, "efficiency"]
    rule = dict(mission=mission, design=design, set=set_name, checked=False, violations=[])
    if not (r_eff["ok"] and r_efc["ok"]):
        return rule
    rule["checked"] = True
    eff_at_efc = exact_value(k, path, "effectiveness", options["effectiveness"], efc)
    efc_at_eff = exact_value(k, path, "efficiency", options["efficiency"], eff)
    rule.update(effectiveness_J=eff.objective_value, effectiveness_J_at_efficiency_opt=eff_at_efc,
                efficiency_J=efc.objective_value, efficiency_J_at_effectiveness_opt=efc_at_eff,
                energy_efficiency_opt=efc.J_energy, energy_effectiveness_opt=eff.J_energy,
                time_effectiveness_opt=eff.flight_time, time_efficiency_opt=efc.flight_time)

    def worse(own, other, label):
        if np.isfinite(other) and own > other + RULE_TOLERANCE * abs(other):
            rule["violations"].append(f"{label}: {own:.6g} > {other:.6g} "
                                      f"({(own - other) / abs(other):+.2%})")

    worse(eff.objective_value, eff_at_efc, "effectiveness J above its value at the "
                                           "efficiency optimum")
    worse(efc.objective_value, efc_at_eff, "efficiency J above its value at the "
                                           "effectiveness optimum")
    worse(efc.J_energy, eff.J_energy, "efficiency optimum uses more energy [N s]")
    worse(eff.flight_time, efc.flight_time, "effectiveness optimum flies longer [s]")
    return rule


def survey_times(sets, k):
    """Cold solve times of the survey (default design), median of SURVEY_REPEATS.

    The sets take turns within each repeat, so that a busy machine slows both alike.
    """
    path = suite_missions()[SUITE_SURVEY]
    samples = {name: {"effectiveness": [], "efficiency": [], "efficiency alone": []}
               for name in sets}
    for options in sets.values():
        for objective in OBJECTIVES:
            get_optimizer(path, objective, **options[objective])
    for _ in range(SURVEY_REPEATS):
        for set_name, options in sets.items():
            forget_cold_solves(k)
            for objective in OBJECTIVES:  # as in the co-design
                res, wall, _ = timed_solve(k, path, objective, options[objective])
                samples[set_name][objective].append(
                    (res.solve_time, wall, res.iterations, res.success))
            forget_cold_solves(k)  # efficiency with nothing cached (its warm-up counted)
            res, wall, _ = timed_solve(k, path, "efficiency", options["efficiency"])
            samples[set_name]["efficiency alone"].append(
                (res.solve_time, wall, res.iterations, res.success))
    return {set_name: {name: dict(solve_time=float(np.median([s[0] for s in v])),
                                  wall_time=float(np.median([s[1] for s in v])),
                                  iterations=[int(s[2]) for s in v],
                                  success=all(s[3] for s in v), samples=v)
                       for name, v in per_set.items()}
            for set_name, per_set in samples.items()}


# ---------------------------------------------------------------- printing

HEADER = (f"{'mission':<20} {'design':<8} {'objective':<13} {'set':<6} | {'ok':>2} {'chk':>3} "
          f"{'its':>5} {'solve s':>7} {'wall s':>7} | {'objective':>11} {'gap':>8} | "
          f"{'E N s':>8} {'T_f s':>7} | start / message")


def _row_line(r):
    gap = r.get("gap")
    text = (f"{r['mission']:<20} {r['design']:<8} {r['objective']:<13} {r['set']:<6} | "
            f"{'y' if r['success'] else 'n':>2} {'y' if r['passes'] else 'n':>3} "
            f"{r['iterations']:5d} {r['solve_time']:7.2f} {r['wall_time']:7.2f} | "
            f"{r['J']:11.6g} {(f'{gap:+.2%}' if gap is not None else '-'):>8} | "
            f"{r['J_energy']:8.2f} {r['J_time']:7.3f} | {r['guess_source']}")
    if not r["ok"]:
        text += f" | {r['message']}; worst {r['worst']}"
    if r.get("built_during_call"):
        text += " | (an NLP was built during the call)"
    return text


def _pct(n, d):
    return f"{n}/{d} ({n / d:.0%})" if d else "0/0"


def totals(rows, rules, set_name):
    mine = [r for r in rows if r["set"] == set_name]
    out = dict(solves=len(mine), success=sum(r["success"] for r in mine),
               passes=sum(r["ok"] for r in mine))
    pairs = {}
    for r in mine:
        pairs.setdefault((r["mission"], r["design"]), []).append(r["ok"])
    out["built_during_call"] = sum(r.get("built_during_call", False) for r in mine)
    out["pairs"] = len(pairs)
    out["pairs_ok"] = sum(all(v) for v in pairs.values())
    gaps = [r["gap"] for r in mine if r.get("gap") is not None]
    out["with_reference"] = sum(r.get("J_best") is not None for r in mine)
    out["gaps"] = len(gaps)
    if gaps:
        out.update(gap_median=float(np.median(gaps)), gap_max=float(np.max(gaps)),
                   within=sum(g <= WITHIN for g in gaps))
    for objective in OBJECTIVES + (None,):
        sel = [r for r in mine if objective in (None, r["objective"])]
        key = objective or "all"
        out[f"time_{key}"] = dict(
            solve_median=float(np.median([r["solve_time"] for r in sel])),
            solve_total=float(np.sum([r["solve_time"] for r in sel])),
            wall_median=float(np.median([r["wall_time"] for r in sel])),
            wall_total=float(np.sum([r["wall_time"] for r in sel])),
            iterations_median=float(np.median([r["iterations"] for r in sel])))
    my_rules = [u for u in rules if u["set"] == set_name]
    out["rules_checked"] = sum(u["checked"] for u in my_rules)
    out["rule_violations"] = [f"{u['mission']} {u['design']}: {v}" for u in my_rules
                              for v in u["violations"]]
    return out


def print_totals(set_name, t):
    print(f"\n== totals: {set_name} ==")
    print(f"solves converged: {_pct(t['success'], t['solves'])}; converged and passing "
          f"their limit check: {_pct(t['passes'], t['solves'])}")
    print(f"design-mission pairs with both objectives passing: "
          f"{_pct(t['pairs_ok'], t['pairs'])}")
    if t["gaps"]:
        print(f"gap to the multi-start best ({t['gaps']} passing solves with a reference): "
              f"median {t['gap_median']:+.3%}, max {t['gap_max']:+.2%}; within "
              f"{WITHIN:.0%}: {_pct(t['within'], t['gaps'])} "
              f"(of all solves: {_pct(t['within'], t['solves'])})")
    for key in OBJECTIVES + ("all",):
        s = t[f"time_{key}"]
        print(f"time {key:<13}: solve median {s['solve_median']:.2f} s, total "
              f"{s['solve_total']:.1f} s; wall median {s['wall_median']:.2f} s, total "
              f"{s['wall_total']:.1f} s; iterations median {s['iterations_median']:.0f}")
    if t["built_during_call"]:
        print(f"({t['built_during_call']} calls built an NLP (a warm-up twin) inside their "
              "wall time, not their solve_time)")
    print(f"sanity rules checked on {t['rules_checked']} designs (both optima passing); "
          f"violations: {len(t['rule_violations'])}")
    for v in t["rule_violations"]:
        print(f"  {v}")


def print_survey(times):
    print("\n== survey, default design, cold solves, median of "
          f"{SURVEY_REPEATS} (solve_time / wall) ==")
    base = times.get("before")
    for name in ("effectiveness", "efficiency", "efficiency alone"):
        line = f"{name:<17}"
        for set_name, t in times.items():
            s = t[name]
            line += (f" | {set_name}: {s['solve_time']:.2f} / {s['wall_time']:.2f} s, "
                     f"its {s['iterations']}" + ("" if s["success"] else " FAILED"))
        if base is not None and "after" in times:
            ratio = times["after"][name]["solve_time"] / base[name]["solve_time"]
            line += f" | after/before {ratio:.2f}x"
        ceiling = ISSUE_SURVEY_TIMES.get(name)
        if ceiling:
            line += f" | issue ceiling {ceiling:.2f} s"
        print(line)
    print("(efficiency: after the same design's effectiveness solve, as in the co-design; "
          "'alone': nothing cached, a warm-up's solve counted)")


def _provenance():
    root = pathlib.Path(uas_codesign_mdao.__file__).resolve().parents[1]
    try:
        commit = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"],
                                capture_output=True, text=True, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain",
                                "uas_codesign_mdao"], capture_output=True, text=True,
                               check=True).stdout.strip() != ""
    except (OSError, subprocess.CalledProcessError):
        commit, dirty = None, None
    return dict(package=str(root / "uas_codesign_mdao"), commit=commit, dirty=dirty,
                load_average=list(os.getloadavg()), cpus=os.cpu_count())


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, (float, np.floating)):
        return float(value) if np.isfinite(value) else None  # JSON has no inf/nan
    if isinstance(value, (np.integer, np.bool_)):
        return value.item()
    return value


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--missions", help="comma-separated suite names (default: all)")
    parser.add_argument("--designs", help="comma-separated named designs (default: all)")
    parser.add_argument("--sets", default="before,after",
                        help="option sets to run: before, after or both (default)")
    parser.add_argument("--no-multistart", action="store_true",
                        help="skip the multi-start reference (no gaps)")
    parser.add_argument("--json", help="write every number to this JSON file")
    args = parser.parse_args()
    suite = suite_missions()

    def pick(text, allowed, what):
        names = text.split(",") if text else list(allowed)
        bad = [n for n in names if n not in allowed]
        if bad:
            raise SystemExit(f"--{what}: unknown {bad}; allowed: {list(allowed)}")
        return names

    missions = pick(args.missions, suite, "missions")
    designs = pick(args.designs, NAMED_DESIGNS, "designs")
    set_names = pick(args.sets, ("before", "after"), "sets")
    notes = set()
    every = {"before": {o: before_settings(o, notes) for o in OBJECTIVES},
             "after": {o: after_settings(o) for o in OBJECTIVES}}
    sets = {name: every[name] for name in ("before", "after") if name in set_names}
    prov = _provenance()
    here = pathlib.Path(__file__).resolve().parents[1] / "uas_codesign_mdao"
    print(f"package: {prov['package']} (commit {prov['commit']}"
          + (", uncommitted changes" if prov["dirty"] else "") + ")"
          + ("" if pathlib.Path(prov["package"]) == here else
             f"  [not this checkout's {here}]"))
    print(f"load average at start: {prov['load_average']} on {prov['cpus']} cores "
          "(shared machine: times vary)")
    for name, options in sets.items():
        for objective in OBJECTIVES:
            print(f"settings {name} {objective}: {options[objective]}")
    for note in sorted(notes):
        print(f"note: {note}")
    ks = {d: design_coefficients(d) for d in designs}
    rows, rules, refs = [], [], {}
    t_start = time.perf_counter()
    with threadpool_limits(1):  # one core, as the issue's times are
        print("\n" + HEADER)
        for mission in missions:
            r, u, f = run_mission(mission, suite[mission], designs, sets, ks,
                                  not args.no_multistart)
            rows += r
            rules += u
            refs.update({(mission,) + key: value for key, value in f.items()})
        if not args.no_multistart:
            print("\n== table with gaps ==\n" + HEADER)
            for r in rows:
                print(_row_line(r))
        summary = {name: totals(rows, rules, name) for name in sets}
        for name in sets:
            print_totals(name, summary[name])
        survey = survey_times(sets, design_coefficients("default"))
    print_survey(survey)
    print(f"\nbenchmark wall time {time.perf_counter() - t_start:.0f} s; load average at "
          f"end {list(os.getloadavg())}")
    if args.json:
        payload = dict(provenance=prov, settings=sets, notes=sorted(notes),
                       coefficients=ks, rows=rows, sanity=rules,
                       multistart=[dict(mission=key[0], design=key[1], objective=key[2],
                                        **value) for key, value in refs.items()],
                       totals=summary, survey=survey)
        path = pathlib.Path(args.json)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(_jsonable(payload), indent=1, default=repr))
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
