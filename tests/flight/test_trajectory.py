"""Trajectory optimization: flyability, limits on an independent grid, coupling, failures."""

import dataclasses

import numpy as np
import pytest

from uas_codesign_mdao.flight import get_optimizer, solve_trajectory
from uas_codesign_mdao.flight.trajectory import TrajectoryOptimizer

from ..regression import regression

#: the aero chain's default-design coefficients (its defaults: profile drag, the lattice's
#: zero-lift angle [rad] and polar, full leading-edge suction, paper torque model, 12 x 40
#: lattice)
AERO = dict(kL=0.5178, kD=0.001909, k_l=0.1257, k_m=0.0855, k_n=0.00613, alpha_0=0.01548,
            kDi=0.528, suction=1.0)
#: the same design in the paper's flat model (kD = q dCDi/dalpha, no zero-lift angle)
PAPER_FLAT = dict(kL=0.5178, kD=0.02527, k_l=0.1257, k_m=0.0855, k_n=0.00613)
#: the research prototype's set: kL 0.49 with the paper's other published values
PROTO = dict(kL=0.49, kD=2.66e-4, k_l=4.29e-2, k_m=1.46e-2, k_n=2.3e-3)
PAPER = dict(kL=6.14e-2, kD=2.66e-4, k_l=4.29e-2, k_m=1.46e-2, k_n=2.3e-3)


CASES = [("efficiency", "aero"), ("efficiency", "proto"), ("effectiveness", "aero"),
         ("effectiveness", "proto")]


@pytest.fixture(scope="module")
def solutions():
    ks = {"aero": AERO, "proto": PROTO}
    return {(objective, name): solve_trajectory(ks[name], objective=objective)
            for objective, name in CASES}


@pytest.mark.parametrize("objective, name", CASES)
def test_default_mission_solves_and_every_constraint_holds_on_a_fine_grid(solutions, objective,
                                                                        name):
    res = solutions[objective, name]
    assert res.success, res.message
    viol = res.check(1001)
    opt = get_optimizer(objective=objective)
    # every limit within 0.1 % of its own range (rad, N, N m and m alike)
    for key in ("alpha", "beta", "thrust", "bank", "deflection", "yaw_torque", "altitude"):
        assert opt.relative_violation({key: viol[key]}) <= 1e-3, (key, viol[key])
    assert viol["target_miss"] < 1e-6
    assert viol["inlet"] < 1e-9 and viol["outlet"] < 1e-9
    assert viol["end_speeds"] < 1e-6
    # the targets are touched in order
    assert np.all(np.diff(res.target_times) > 0)
    assert 0 < res.target_times[0] and res.target_times[-1] < res.flight_time


@pytest.mark.parametrize("objective, name", CASES)
def test_optimized_trajectories_are_flyable(solutions, objective, name):
    """Integrate eqs. 5-6 with the returned inputs and r_z from x(0) (DOP853, 1e-10)."""
    res = solutions[objective, name]
    sim = res.simulate(num_points=101)
    assert sim["integrator_success"]
    assert sim["position_error"] < 1e-3
    assert np.degrees(sim["attitude_error"]) < 1e-3
    # without the yaw row the same inputs miss
    assert res.simulate(num_points=21, with_yaw_torque=False)["position_error"] > 1.0


def test_reproduces_the_prototype_optimum_with_the_papers_free_ends():
    """The research prototype's effectiveness optimum, kL = 0.49, free ends.

    docs/modelling.md section 7.
    """
    fast = get_optimizer(objective="effectiveness", level_ends=False).solve(PROTO)
    assert fast.success, fast.message
    assert fast.flight_time == pytest.approx(11.8, rel=0.01)
    assert fast.J_energy == pytest.approx(101.7, rel=0.01)
    # full thrust: the fastest survey is thrust-limited
    assert fast.maxima["thrust"] == pytest.approx(25.0, rel=0.02)


@pytest.mark.parametrize("objective", ["efficiency", "effectiveness"])
def test_without_suction_eq_6a_flies_its_own_trajectories_at_more_energy(solutions,
                                                                          objective):
    """Suction 0 (eq. 6a's tilt of the normal force): the same checks; the lift-dependent
    drag is CL^2 / CL_alpha + CL alpha_0, not the lattice's, so far more energy."""
    k = dict(AERO, suction=0.0)
    opt = get_optimizer(objective=objective)
    res = opt.solve(k)
    assert res.success, res.message
    viol = res.check(1001)
    for key in ("alpha", "beta", "thrust", "bank", "deflection", "yaw_torque", "altitude"):
        assert opt.relative_violation({key: viol[key]}) <= 1e-3, (key, viol[key])
    sim = res.simulate(num_points=101)
    assert sim["position_error"] < 1e-3 and np.degrees(sim["attitude_error"]) < 1e-3
    # the forward model with full suction does not fly these inputs
    other = res.simulate(num_points=2, coefficients=AERO)
    assert other["integrator_success"]
    assert np.linalg.norm(other["states"][:3, -1] - other["reference"][:3, -1]) > 1.0
    # without suction the cruise drag more than doubles: far more energy (measured 109.6
    # against 39.8 N s for the efficiency optimum)
    assert res.J_energy > 1.6 * solutions[objective, "aero"].J_energy
    with pytest.raises(ValueError, match=r"kDi .* must be positive with a leading-edge "
                                         r"suction above 0"):
        opt.solve(dict(AERO, kDi=0.0))


def test_efficiency_trades_time_for_energy(solutions):
    eff, fast = solutions["efficiency", "aero"], solutions["effectiveness", "aero"]
    # measured: 39.8 against 45.1 N s, 17.7 against 14.0 s (with the paper's drag formula
    # both optima were drag-bound: 277.9 against 342.8 N s)
    assert eff.J_energy < 0.95 * fast.J_energy
    assert eff.flight_time > 1.2 * fast.flight_time
    # neither is thrust-bound: the zero-lift drag is small
    assert eff.maxima["thrust"] < 0.9 * 25.0 and fast.maxima["thrust"] < 0.9 * 25.0
    # regression values (tests/regression/values.json: command, commit and versions)
    assert eff.J_energy == pytest.approx(
        regression("trajectory.efficiency.aero.level.J_energy"), rel=1e-3)
    assert fast.flight_time == pytest.approx(
        regression("trajectory.effectiveness.aero.level.flight_time"), rel=1e-4)
    # efficiency climbs and comes back down: altitude stores energy
    z = eff.sample(np.linspace(0, eff.flight_time, 201))["position"][:, 2]
    assert z.max() > 8.0
    proto = solutions["efficiency", "proto"]
    assert proto.J_energy == pytest.approx(
        regression("trajectory.efficiency.proto.level.J_energy"), rel=1e-3)


def test_coupling_lift_and_drag_move_the_efficiency_optimum(solutions):
    base = solutions["efficiency", "aero"]
    opt = get_optimizer(objective="efficiency")
    more_drag = opt.solve(dict(AERO, kD=1.05 * AERO["kD"]), initial_guess=base)
    more_induced = opt.solve(dict(AERO, kDi=1.05 * AERO["kDi"]), initial_guess=base)
    assert more_drag.success and more_induced.success
    # measured: +2.0 % energy for 5 % more zero-lift drag, and more for more induced drag
    assert base.J_energy < more_induced.J_energy and 1.01 < more_drag.J_energy / base.J_energy


def test_warm_start_converges_in_a_few_iterations(solutions):
    base = solutions["effectiveness", "aero"]
    opt = get_optimizer(objective="effectiveness")
    near = dict(AERO, kL=1.02 * AERO["kL"])
    warm = opt.solve(near, initial_guess=base)
    cold = opt.solve(near)
    assert warm.success and cold.success
    assert warm.iterations < cold.iterations / 2
    assert warm.flight_time == pytest.approx(cold.flight_time, rel=1e-5)


def test_objective_sensitivity_matches_resolves(solutions):
    """Post-optimality: d J*/d k = -lam_p, against central differences of re-solves."""
    base = solutions["effectiveness", "aero"]
    opt = get_optimizer(objective="effectiveness")
    for name, rel in (("kL", 0.01), ("kD", 0.05)):
        h = 1e-3 * AERO[name]
        up = opt.solve(dict(AERO, **{name: AERO[name] + h}), initial_guess=base)
        down = opt.solve(dict(AERO, **{name: AERO[name] - h}), initial_guess=base)
        fd = (up.objective_value - down.objective_value) / (2 * h)
        assert base.objective_sensitivity[name] == pytest.approx(fd, rel=rel)
    # neither is zero (no sign is claimed: the fastest survey is held by the sideslip
    # limit and by thrust >= 0 before its turns, where drag helps to slow down)
    assert base.objective_sensitivity["kL"] != 0 and base.objective_sensitivity["kD"] != 0


def test_sample_units_and_shapes(solutions):
    res = solutions["effectiveness", "aero"]
    t = np.linspace(0, res.flight_time, 7)
    smp = res.sample(t)
    assert smp["position"].shape == (7, 3) and smp["attitude"].shape == (7, 3)
    np.testing.assert_allclose(smp["position"][0], (0, 0, 5), atol=1e-9)
    np.testing.assert_allclose(smp["position"][-1], (0, 100, 5), atol=1e-9)
    # thrust and rotor speed agree through kT; speed is the velocity's norm
    np.testing.assert_allclose(smp["thrust"], 2.5e-5 * smp["omega"] ** 2, rtol=1e-10)
    np.testing.assert_allclose(smp["speed"], np.linalg.norm(smp["velocity"], axis=1))
    assert np.all(np.abs(smp["alpha"]) < np.radians(15.01))
    with pytest.raises(ValueError, match=r"t must lie in \[0, flight_time"):
        res.sample([res.flight_time + 1.0])


def test_energy_integral_matches_the_sampled_thrust(solutions):
    res = solutions["efficiency", "aero"]
    t = np.linspace(0, res.flight_time, 4001)
    assert res.J_energy == pytest.approx(np.trapezoid(res.sample(t)["thrust"], t), rel=1e-5)


def test_paper_coefficients_need_far_more_speed():
    """docs/departures.md section 3: kL = 6.14e-2 lifts only 3.1 N at 22 m/s and 6 deg.

    Measured: the solve does not fail (the prototype's did). Level flight at
    alpha <= 15 deg needs about 40 m/s on lift alone (38.6 with the thrust's
    share), and with their tiny drag (kD = 2.66e-4) speed is cheap, so the fastest
    survey flies at a mean 73 m/s on a 3 km detour and takes 43 s, three times the
    physical wing's 15 s.
    """
    res = solve_trajectory(PAPER, objective="effectiveness")
    assert res.success, res.message
    smp = res.sample(np.linspace(0, res.flight_time, 401))
    lift_at_cruise = PAPER["kL"] * 22.0 ** 2 * np.sin(np.radians(6.0))
    assert lift_at_cruise == pytest.approx(3.1, abs=0.05)
    level_speed = np.sqrt(2.5 * 9.81 / (PAPER["kL"] * np.sin(np.radians(15)) *
                                        np.cos(np.radians(15))))
    assert level_speed == pytest.approx(40.0, abs=0.5)
    assert np.mean(smp["speed"]) > level_speed
    assert res.flight_time > 2 * regression("trajectory.effectiveness.aero.level.flight_time")


def test_hopeless_design_fails_cleanly():
    opt = TrajectoryOptimizer(objective="effectiveness", max_iter=150)
    res = opt.solve(dict(kL=0.02, kD=2.0, k_l=0.05, k_m=0.05, k_n=0.001))
    assert not res.success
    assert res.message and res.iterations > 0


def test_bad_options_and_coefficients():
    with pytest.raises(ValueError, match=r"objective must be one of"):
        TrajectoryOptimizer(objective="fastest")
    with pytest.raises(ValueError, match=r"yaw_model must be one of"):
        TrajectoryOptimizer(yaw_model="rudder")
    with pytest.raises(ValueError, match=r"num_points must be an integer in \[11, 2001\]; "
                                         r"got 5"):
        TrajectoryOptimizer(num_points=5)
    with pytest.raises(TypeError, match=r"unknown trajectory settings \['grid'\]"):
        TrajectoryOptimizer(grid=5)
    with pytest.raises(ValueError, match=r"settings must be a TrajectorySettings; got dict"):
        TrajectoryOptimizer(settings={"num_points": 51})
    opt = get_optimizer(objective="effectiveness")
    with pytest.raises(ValueError, match=r"coefficient kD must be positive"):
        opt.solve(dict(AERO, kD=0.0))
    with pytest.raises(ValueError, match=r"coefficients must be finite"):
        opt.solve(dict(AERO, k_n=float("nan")))


def test_level_ends_cost_little_against_the_papers_free_ends():
    """Our default enters and leaves wings level and not rotating (a departure).

    With the paper's free end attitude the efficiency optimum banks steeply inside
    the first and last grid interval and cold solves fail on most coefficient sets;
    on the paper's flat model of the default design, where the free-end problem
    converges quickly, level ends cost about 1 % of energy. (With the default
    coefficients it took 2070 iterations and 55 s, at the edge of the 60 s budget,
    with the elevons on their limit at the ends: 106.6 N s, level ends 2.8 % more.)
    """
    level = get_optimizer(objective="efficiency").solve(PAPER_FLAT)
    free = get_optimizer(objective="efficiency", level_ends=False).solve(PAPER_FLAT)
    assert free.success, free.message
    assert free.J_energy == pytest.approx(
        regression("trajectory.efficiency.paper_flat.free.J_energy"), rel=1e-3)
    assert 0 < level.J_energy / free.J_energy - 1 < 0.02
    ends = level.sample([0.0, level.flight_time])
    np.testing.assert_allclose(ends["attitude"][:, 1], 0.0, atol=1e-6)
    np.testing.assert_allclose(ends["body_rates"], 0.0, atol=1e-6)


def test_efficiency_warmed_up_from_the_effectiveness_optimum(solutions):
    opt = get_optimizer(objective="efficiency", warmup="effectiveness")
    res = opt.solve(AERO)
    assert res.success, res.message
    assert res.guess_source == "effectiveness optimum"
    assert res.iterations < 100  # warm-up included (measured 68)
    assert res.J_energy == pytest.approx(solutions["efficiency", "aero"].J_energy, rel=0.01)
    with pytest.raises(ValueError, match=r"applies to objective='efficiency' only"):
        TrajectoryOptimizer(objective="effectiveness", warmup="effectiveness")


def _sabotaged_first_guess(monkeypatch, opt):
    """The optimizer's first cold guess flies the survey 8x too slowly, so that start fails.

    With the paper's inertias no design met so far fails from the Fourier guess under
    the co-design's 200-iteration cap (60 random designs scanned), so the failure is
    injected: the fallbacks then really have to recover.
    """
    calls = []
    honest = opt.guesses.initial_guess

    def guess(k):
        base = honest(k)
        calls.append(base.source)
        if len(calls) > 1:
            return base
        return dataclasses.replace(base, flight_time=8.0 * base.flight_time,
                                   coefficients=base.coefficients[::-1].copy())

    # the start the solve policy asks the optimizer's guesses for
    monkeypatch.setattr(opt.guesses, "initial_guess", guess)
    return calls


def test_a_failed_cold_start_falls_back_to_other_starts(monkeypatch):
    k = dict(AERO, kL=1.01 * AERO["kL"])  # not a cached cold solve
    opt = TrajectoryOptimizer(objective="efficiency", max_iter=60)
    calls = _sabotaged_first_guess(monkeypatch, opt)
    res = opt.solve(k)
    assert res.success, res.message
    assert len(calls) >= 2
    assert res.guess_source.endswith("after a failed cold start")
    assert res.iterations > 60  # the failed attempt's iterations are counted
    honest = TrajectoryOptimizer(objective="efficiency").solve(k)
    assert honest.success and res.check()["target_miss"] < 1e-6
    # a real optimum, no worse than the honest cold start's (measured: 1.1 % better,
    # 277.1 against 280.1 N s: the cold start's optimum is a local one)
    assert res.J_energy <= honest.J_energy * (1 + 1e-3)
    # without fallbacks the sabotaged start is the answer: a failure
    cold_only = TrajectoryOptimizer(objective="efficiency", fallback=False, max_iter=60)
    _sabotaged_first_guess(monkeypatch, cold_only)
    assert not cold_only.solve(k).success


def test_efficiency_warm_up_poses_the_same_problem():
    """The effectiveness twin of a warm-up takes every setting but objective and warm-up."""
    # settings other than the defaults, each of which the old twin dropped or kept
    settings = dict(margin=0.015, limit_tolerance=2e-3, max_refinements=2,
                    check_points=801, fallback=False, max_iter=300,
                    solver_options={"ipopt.tol": 1e-7})
    opt = TrajectoryOptimizer(objective="efficiency", warmup="effectiveness", **settings)
    assert opt.settings.changed() == dict(settings, warmup="effectiveness")
    res = opt.solve(AERO)
    assert res.success, res.message
    # the warm-up's own solve is the cached cold solve of the effectiveness problem with
    # every one of those settings (an optimizer of other settings has none)
    twin = get_optimizer(opt.mission, "effectiveness", **settings)
    assert twin.settings == opt.settings.replace(warmup=None)
    assert twin.cached_cold_solve(AERO) is not None
    for name in ("margin", "max_iter", "solver_options"):
        other = dict(settings)
        del other[name]
        assert get_optimizer(opt.mission, "effectiveness", **other).cached_cold_solve(
            AERO) is None, name
