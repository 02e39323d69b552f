"""The solve strategy: one time budget per call, and a one-line diagnosis of failures."""

import dataclasses
import time

import numpy as np
import pytest

from uas_codesign_mdao.flight import OptimizerCache, get_optimizer
from uas_codesign_mdao.flight.strategy import LIMIT_ROWS, SolveCall

#: the aero chain's default-design coefficients (paper model, 12 x 40 lattice)
AERO = dict(kL=0.5178, kD=0.02527, k_l=0.1257, k_m=0.0855, k_n=0.00613)
# alpha_0 = kDi = suction = 0: the paper's eq. 6a
KV = np.array(list(AERO.values()) + [0.0, 0.0, 0.0])


def budget(opt, seconds):
    """The optimizer of ``opt``'s settings with another time budget, in a cache of its own
    (its cold solves never reach the process's optimizers)."""
    return OptimizerCache().get(opt.mission, opt.objective,
                                opt.settings.replace(time_budget=seconds))


def test_the_time_budget_stops_ipopt_and_every_fallback():
    """A budget far below one solve's time: IPOPT is stopped mid-solve, no fallback start
    runs after it, and the result says which option to raise."""
    opt = get_optimizer(objective="effectiveness")
    full = opt.solve(AERO)
    assert full.success and full.iterations > 15 and opt.fallback
    short = budget(opt, 1e-3)
    res = short.solve(AERO)
    # a solve the budget cut short is not cached: the next call solves again
    assert short.cached_cold_solve(AERO) is None
    assert not res.success and res.budget_exhausted
    assert "time budget of 0.001 s used up (time_budget" in res.message
    # stopped in the first iterations (the callback runs once per iteration) and the
    # fallback starts were skipped: their iterations would add up
    assert res.iterations < 5
    assert short.solvers.deadline == np.inf  # nothing left armed after the call
    # each call has its own clock: one given a deadline a minute away converges
    again = short.solve(AERO, initial_guess=full, deadline=time.perf_counter() + 60.0)
    assert again.success and again.objective_value == pytest.approx(full.objective_value,
                                                                     rel=1e-6)


def test_the_budget_covers_the_efficiency_warm_up():
    """The effectiveness warm-up runs on the same clock as the efficiency solve."""
    cache = OptimizerCache()
    opt = cache.get(objective="efficiency", warmup="effectiveness", time_budget=1e-3)
    res = opt.solve(AERO)
    assert not res.success and res.budget_exhausted
    assert res.iterations < 10
    # neither the warm-up's cut-short solve nor this one is kept as a cold solve
    assert len(cache) == 2 and all(o.cached_cold_solve(AERO) is None for o in cache)


def _guess_result(opt):
    """The Fourier guess of the default design flown twice as fast, as a (failed) result:
    limits far exceeded."""
    guess = opt.initial_guess(KV)
    guess = dataclasses.replace(guess, flight_time=0.5 * guess.flight_time)
    z = opt.nlp.primal(guess)
    stats = {"success": False, "return_status": "not solved"}
    return opt.analysis.result(opt, z, KV, stats, 0.0, "guess", 1.0, None, None,
                               np.zeros(opt.nlp.num_params))


def test_a_failed_trajectory_names_the_worst_limit_where_and_by_how_much():
    """The diagnosis's numbers are the independent check's."""
    opt = get_optimizer(objective="effectiveness")
    res = _guess_result(opt)
    line = res.diagnose()
    t, pos, profiles = opt.limit_profiles(res)
    spans = opt.analysis.limit_spans()
    worst = max(profiles, key=lambda name: profiles[name].max() / spans[name])
    assert profiles[worst].max() > 0
    i = int(np.argmax(profiles[worst]))
    amount = profiles[worst][i]
    if worst in ("alpha", "beta", "bank", "deflection"):
        amount = np.degrees(amount)
    assert line.startswith(f"{worst} exceeds its range"), line
    assert f"by {amount:.3g} " in line
    assert f"at t = {t[i]:.3g} s, position ({pos[i][0]:.4g}, " in line
    leg = int(np.searchsorted(res.target_times, t[i]))
    start = "the inlet" if leg == 0 else f"target {leg}"
    assert f"between {start} and " in line
    assert res.check()[worst] == pytest.approx(profiles[worst].max(), rel=1e-12)
    assert "\n" not in line


def test_a_missed_target_is_named_with_its_distance():
    opt = get_optimizer(objective="effectiveness")
    res = _guess_result(opt)
    # move the second target's touch time away from it
    res.target_times = res.target_times.copy()
    res.target_times[1] = 0.5 * (res.target_times[0] + res.target_times[1])
    miss = opt.analysis.target_misses(res)[1]
    assert miss > 1.0
    assert f"; target 2 at (-30, 80, 5) m is missed by {miss:.3g} m" in res.diagnose()


def test_a_converged_trajectory_has_nothing_to_diagnose():
    res = get_optimizer(objective="effectiveness").solve(AERO)
    assert res.success and res.diagnosis == ""
    assert res.diagnose() == "every limit holds on the last iterate"


def test_an_impossible_mission_is_refused_before_any_solve():
    """The inlet inside the grid's altitude margin: the pre-check's one line, no solve,
    and in a co-design a failed design (AnalysisError), not a crash."""
    import openmdao.api as om

    from uas_codesign_mdao.components import TrajectoryComp
    from uas_codesign_mdao.flight import InfeasibleMissionError, load_mission

    survey = load_mission(None)
    mission = dict(name="low inlet", inlet=[0.0, 0.0, 1.2], outlet=list(survey.outlet),
                   targets=[{"position": list(t.position)} for t in survey.targets],
                   altitude={"min": 1.0, "max": 50.0})
    opt = get_optimizer(mission, "effectiveness", fallback=False)
    with pytest.raises(InfeasibleMissionError, match=r"inlet .*1\.2 m.*margin"):
        opt.solve(AERO)
    assert opt.cached_cold_solve(KV) is None
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("t", TrajectoryComp(objective="effectiveness", mission=mission,
                                                 trajectory_options=dict(fallback=False)),
                             promotes=["*"])
    prob.setup()
    for name, value in AERO.items():
        prob.set_val(name, value)
    with pytest.raises(om.AnalysisError, match="low inlet' cannot be flown"):
        prob.run_model()


def test_a_failure_also_says_what_the_mission_makes_hard():
    """A 22 m leg after a reversal: hard, not impossible; the failed solve's message ends
    with the pre-check's numbers."""
    from uas_codesign_mdao.flight import precheck

    mission = dict(name="reversal", inlet=[0.0, 0.0, 5.0], outlet=[0.0, 100.0, 5.0],
                   targets=[{"position": [0.0, 60.0, 5.0]}, {"position": [5.0, 38.0, 5.0]}])
    assert precheck(mission, AERO) == []
    found = precheck(mission, AERO, hard=True)
    # the reversal, and the loop the shortest steady-turn path needs for it
    assert [f.kind for f in found] == ["turn", "loop"]
    assert "it must circle" in found[1].message and found[1].value > 1.5 * found[1].bound
    opt = get_optimizer(mission, "effectiveness", fallback=False)
    res = budget(opt, 1e-3).solve(AERO)
    assert not res.success
    assert res.message.endswith("; likely why: " + "; ".join(f.message for f in found))
    assert "targets[1] lies 23 m after a 167 deg reversal at targets[0]" in res.message


def test_a_basis_that_cannot_bend_through_the_targets_grows():
    """Six targets on a zigzag: the paper's 13 functions miss them by metres already in
    the guess, so the solve starts on the 25-function basis of basis_fallback, converges
    and flies; warm starts from that result stay on its basis."""
    from uas_codesign_mdao.flight import suite_missions

    mission = suite_missions()["six_targets"]
    opt = get_optimizer(mission, "effectiveness", max_iter=200, max_time=60.0)
    assert opt.basis.num_basis == 13 and opt.basis_fallback == (20,)
    assert opt.guess_target_miss(AERO) > 1.0  # measured 2.0 m
    survey = get_optimizer(objective="effectiveness")
    assert survey.guess_target_miss(AERO) < 0.1  # the survey keeps the paper's basis
    res = opt.solve(AERO)
    assert res.success, res.message
    assert res.coefficients.shape == (25, 4)
    assert "on 25 basis functions (the 13-function basis misses the targets" in \
        res.guess_source
    viol = res.check()
    assert res.optimizer.relative_violation(viol) <= 1e-3
    assert viol["target_miss"] < 1e-6
    assert res.simulate()["position_error"] < 1e-2
    # a failure on 13 functions against a result on 25: each scored on its own basis
    bad = _guess_result(opt)
    assert opt.analysis.least_violating(bad, res) is res
    assert opt.analysis.least_violating(res, bad) is res
    assert res.diagnose() == "every limit holds on the last iterate"
    # a warm start from it (TrajectoryComp's finite-difference steps) solves on 25
    nearby = dict(AERO, kL=AERO["kL"] * 1.001)
    warm = opt.solve(nearby, initial_guess=res)
    assert warm.success and warm.coefficients.shape == (25, 4)
    assert warm.flight_time == pytest.approx(res.flight_time, rel=1e-2)
    with pytest.raises(ValueError, match="initial_guess has 25 basis functions; this "
                                         "optimizer's basis has 13"):
        opt.solve(AERO, initial_guess=res.as_guess())


def test_basis_fallback_is_validated():
    from uas_codesign_mdao.flight import TrajectoryOptimizer

    with pytest.raises(ValueError, match=r"basis_fallback must be increasing breakpoint "
                                         r"counts \(integers >= 2\); got \(20, 14\)"):
        TrajectoryOptimizer(objective="effectiveness", basis_fallback=(20, 14))


def test_a_failed_efficiency_warm_up_restarts_from_the_optimum_with_its_multipliers(
        monkeypatch):
    """The warm-up start (the effectiveness optimum's primal point) is made to fail; the
    first fallback is IPOPT's warm start from that optimum with its multipliers, and it
    finds the warm-up's own optimum."""
    k = dict(AERO, kL=1.02 * AERO["kL"])  # not a cached cold solve
    opt = get_optimizer(objective="efficiency", warmup="effectiveness")
    opt.forget_solve()
    honest = opt.solve(k)
    assert honest.success and honest.guess_source == "effectiveness optimum"
    opt.forget_solve()
    real = opt.policy.warm_up_solve

    def sabotaged(call, elapsed, iterations, source):
        # the warm-up's own solve, declared failed (the twin's cold solve stays cached)
        failed = real(call, elapsed, iterations, source)
        failed.success = False
        return failed

    monkeypatch.setattr(opt.policy, "warm_up_solve", sabotaged)
    res = opt.solve(k)
    assert res.success, res.message
    assert res.guess_source == ("effectiveness optimum with its multipliers, after a failed "
                                "cold start")
    assert res.objective_value == pytest.approx(honest.objective_value, rel=5e-3)
    assert res.iterations > honest.iterations  # the failed start's iterations count


def test_the_margin_is_raised_only_where_a_limit_overshoots():
    """Margin refinement is local: the rows of the overshooting limit at the grid points
    next to the overshoot are raised by 1.5 x the overshoot there; every other row keeps
    the optimizer's margin. Then the refined solve passes the independent check."""
    opt = get_optimizer(objective="efficiency", warmup="effectiveness", max_refinements=0,
                        fallback=False)
    first = opt.solve(AERO)
    # the survey's efficiency optimum at the default margin overshoots between grid
    # points (measured: 3.5 % of the sideslip range; four rows are raised), so it is
    # not accepted as is
    assert not first.success and "between grid points" in first.message
    overshoot = first.limit_overshoot
    assert overshoot > opt.limit_tolerance
    rows = opt.policy.refined_margin(opt.margin, first)
    names = opt.nlp.names
    assert rows.shape == names.shape
    raised = rows > opt.margin + 1e-12
    assert raised.any()
    # 1.5 x the overshoot at the worst place, nowhere more
    assert rows.max() == pytest.approx(opt.margin + 1.5 * overshoot, rel=1e-9)
    t, _, profiles = opt.limit_profiles(first, opt.check_points)
    spans = opt.analysis.limit_spans()
    worst = max(profiles, key=lambda name: profiles[name].max() / spans[name])
    # only rows of limits that overshoot, only at grid points near where they do
    over_names = {row for name, v in profiles.items()
                  if (v / spans[name]).max() > opt.limit_tolerance for row in LIMIT_ROWS[name]}
    assert set(names[raised]) <= over_names and set(LIMIT_ROWS[worst]) & set(names[raised])
    h = first.flight_time / (opt.num_points - 1)
    t_over = t[profiles[worst] / spans[worst] > opt.limit_tolerance]
    t_rows = opt.nlp.row_point[raised & np.isin(names, LIMIT_ROWS[worst])] * h
    assert np.all(np.min(np.abs(t_rows[:, None] - t_over[None, :]), axis=1) <= 1.5 * h + 1e-9)
    assert raised.sum() < 0.1 * np.isin(names, list(over_names)).sum()
    # the solve with refinements converges from the same start and passes its check
    refined = get_optimizer(objective="efficiency", warmup="effectiveness").solve(AERO)
    assert refined.success, refined.message
    assert opt.relative_violation(refined.check(opt.check_points)) <= opt.limit_tolerance
    assert opt.margin < refined.margin <= 0.2


def test_an_efficiency_optimum_worse_than_the_effectiveness_optimum_is_not_returned():
    """The sanity rule: both optima satisfy the same constraints, so an efficiency
    optimum whose objective exceeds its value at the effectiveness optimum is a poor
    local one; the solve is repeated from the effectiveness optimum (with multipliers)."""
    opt = get_optimizer(objective="efficiency", warmup="effectiveness")
    good = opt.solve(AERO)
    assert good.success, good.message
    first = opt.policy.twin().cached_cold_solve(KV)
    at_twin = float(opt.nlp.evaluate(first.state()["x"], KV)[0])
    assert good.objective_value <= at_twin  # the rule holds on the survey
    # a poor local optimum is injected (no start on the survey converges to one: even
    # with limits 8 % tighter the optimum is 17 % below its value at the effectiveness
    # optimum): a converged result that claims an objective above that value
    poor = dataclasses.replace(good, objective_value=1.05 * at_twin)
    call = SolveCall(KV, deadline=np.inf)
    fixed = opt.policy.no_worse_than_twin(call, poor)
    assert fixed is not poor and fixed.success
    assert fixed.objective_value <= at_twin
    assert fixed.objective_value == pytest.approx(good.objective_value, rel=1e-3)
    assert fixed.guess_source.startswith("effectiveness optimum with its multipliers")
    assert fixed.iterations > poor.iterations  # the first solve's cost is counted
    # a result that already satisfies the rule is returned as it is
    assert opt.policy.no_worse_than_twin(call, good) is good


def test_the_diagnosis_names_every_violated_limit_when_and_on_which_leg():
    """Beyond the worst limit, every other limit violated beyond limit_tolerance is listed
    with its own amount, time and leg (worst first)."""
    opt = get_optimizer(objective="effectiveness")
    res = _guess_result(opt)
    line = res.diagnose()
    t, _, profiles = opt.limit_profiles(res)
    spans = opt.analysis.limit_spans()
    order = sorted(profiles, key=lambda name: -profiles[name].max() / spans[name])
    others = [name for name in order[1:]
              if profiles[name].max() / spans[name] > opt.limit_tolerance]
    assert others, "the fast guess violates more than one limit"
    listed = line.split("; also ", 1)[1]
    for name in others:
        i = int(np.argmax(profiles[name]))
        assert f"{name} by " in listed and f"at t = {t[i]:.3g} s between " in listed, name
    # worst first
    positions = [listed.index(f"{name} by ") for name in others]
    assert positions == sorted(positions)


def test_of_failed_attempts_the_least_violating_is_returned():
    """violation_score is 0 at a converged optimum and grows with the violation; of two
    failed results the one closer to flyable is kept."""
    opt = get_optimizer(objective="effectiveness")
    good = opt.solve(AERO)
    assert good.success and opt.violation_score(good) == pytest.approx(0.0, abs=2e-3)
    bad = _guess_result(opt)
    assert opt.violation_score(bad) > 1.0
    assert opt.analysis.least_violating(bad, good) is good
    assert opt.analysis.least_violating(good, bad) is good


def test_end_points_refine_the_first_and_last_grid_intervals():
    """end_points=2 splits the first and last interval in three: 105 grid points, the
    same survey optimum to 0.1 %, level ends at the new end rows' neighbours too."""
    from uas_codesign_mdao.flight import TrajectoryOptimizer

    base = get_optimizer(objective="effectiveness")
    opt = TrajectoryOptimizer(objective="effectiveness", end_points=2)
    tau = opt.grid()
    h = base.grid()[1]
    assert len(tau) == 105 and opt.nlp.grid_size == 105
    np.testing.assert_allclose(tau[:4], [0.0, h / 3, 2 * h / 3, h], atol=1e-12)
    np.testing.assert_allclose(tau[-4:], base.basis.tau_end - np.array([h, 2 * h / 3,
                                                                         h / 3, 0.0]),
                               atol=1e-12)
    res, ref = opt.solve(AERO), base.solve(AERO)
    assert res.success and ref.success
    assert res.flight_time == pytest.approx(ref.flight_time, rel=1e-3)
    with pytest.raises(ValueError, match=r"end_points must be an integer in \[0, 20\]; "
                                         r"got -1"):
        TrajectoryOptimizer(objective="effectiveness", end_points=-1)


ZIGZAG = dict(name="gentle zigzag", inlet=[0.0, 0.0, 8.0], outlet=[0.0, 150.0, 8.0],
              targets=[{"position": [8.0, 30.0, 6.0]}, {"position": [-8.0, 60.0, 10.0]},
                       {"position": [8.0, 90.0, 6.0]}, {"position": [-8.0, 120.0, 10.0]}],
              altitude={"min": 1.0, "max": 30.0})


def test_a_limit_swinging_within_a_grid_interval_moves_the_solve_to_a_finer_grid():
    """The default design on a four-target zigzag: on 101 points the efficiency optimum
    overshoots the yaw-torque limit between grid points by 3 % of its range with every
    margin at its 0.2 cap; grid_fallback solves it again on 201 points from there, and
    that optimum passes the independent check and flies."""
    from uas_codesign_mdao.codesign import trajectory_settings
    from uas_codesign_mdao.flight import TrajectoryOptimizer, solve_trajectory

    with pytest.raises(ValueError, match=r"grid_fallback must be increasing grid sizes "
                                         r"\(integers >= 11\); got \(201, 151\)"):
        TrajectoryOptimizer(objective="effectiveness", grid_fallback=(201, 151))
    # the default design through the co-design's aero chain (uas-codesign aero)
    k = dict(kL=0.5178, kD=0.001909, k_l=0.1257, k_m=0.0855, k_n=0.00613,
             alpha_0=0.01548, kDi=0.528, suction=1.0)
    res = solve_trajectory(k, ZIGZAG, "efficiency", **trajectory_settings("efficiency"))
    assert res.success, res.message
    assert res.optimizer.num_points == 201
    assert "on 201 grid points after 101 overshot between them" in res.guess_source
    assert res.optimizer.relative_violation(res.check()) <= 1e-3
    assert res.simulate()["position_error"] < 0.05
