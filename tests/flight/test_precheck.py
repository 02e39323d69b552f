"""Feasibility pre-check: each finding's numbers against a hand computation, no false alarms."""

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

from uas_codesign_mdao.aero import (
    NAMED_DESIGNS,
)
from uas_codesign_mdao.codesign import analyze_aircraft
from uas_codesign_mdao.flight import BSplineBasis, Mission, MissionError, Ridge, Target
from uas_codesign_mdao.flight.envelope import steady_envelope
from uas_codesign_mdao.flight.mission import suite_missions
from uas_codesign_mdao.flight.precheck import InfeasibleMissionError, precheck, raise_if_infeasible

# the default design's coefficients under drag_model='paper' (eq. 6a: no zero-lift
# angle, no suction), where every steady relation has a closed form
K = dict(kL=0.5178, kD=0.02527, k_l=0.1257, k_m=0.08554, k_n=0.006133)
KL, KD = K["kL"], K["kD"]
M, G = 2.5, 9.81
W = M * G
ALPHA, BANK = math.radians(15.0), math.radians(75.0)
SURVEY_TARGETS = [[30.0, 40.0, 5.0], [-30.0, 80.0, 5.0], [-40.0, 20.0, 5.0], [40.0, 60.0, 5.0]]


def survey(**changes):
    data = dict(name="test", inlet=[0.0, 0.0, 5.0], outlet=[0.0, 100.0, 5.0],
                targets=[{"position": list(p)} for p in SURVEY_TARGETS])
    data.update(changes)
    return data


def polyline(points):
    return float(np.sum(np.linalg.norm(np.diff(np.asarray(points), axis=0), axis=1)))


SURVEY_LENGTH = polyline([[0, 0, 5]] + SURVEY_TARGETS + [[0, 100, 5]])


def steady_thrust(V, a):
    # steady flight along the body's symmetry plane, F_t = 0 (eq. 6a's forces)
    return V ** 2 * (KD * math.cos(a) + KL * math.sin(a) ** 2 / math.cos(a))


def steady_climb(V, thrust_max):
    # the two steady-climb equations (eq. 6a's forces) at full thrust: (alpha, gamma)
    def eqs(x):
        a, gam = x
        return [thrust_max * np.cos(a) - KD * V ** 2 * np.cos(a) ** 2
                - KL * V ** 2 * np.sin(a) ** 2 - W * np.sin(gam),
                thrust_max * np.sin(a) + (KL - KD) * V ** 2 * np.sin(a) * np.cos(a)
                - W * np.cos(gam)]
    a, gam = fsolve(eqs, [0.1, 0.5], xtol=1e-12)
    return a, gam


def test_envelope_matches_the_steady_flight_relations():
    env = steady_envelope(K)
    v_min = math.sqrt(W / (KL * math.tan(ALPHA)))
    assert env.v_level_min == pytest.approx(v_min, rel=1e-12)
    assert v_min == pytest.approx(13.3, abs=0.05)
    # least level thrust and fastest level flight, by brute force over the speed
    speeds = np.linspace(v_min, 40.0, 200001)
    level = np.array([steady_thrust(V, math.atan(W / (KL * V * V))) for V in speeds[::100]])
    assert env.thrust_level_min == pytest.approx(level.min(), rel=1e-4)
    assert env.thrust_level_min == pytest.approx(10.6, abs=0.05)
    assert env.v_thrust_min == pytest.approx(14.3, abs=0.05)
    v_max = brentq(lambda V: steady_thrust(V, math.atan(W / (KL * V * V))) - 25.0, 20, 40)
    assert env.v_level_max == pytest.approx(v_max, abs=0.01)
    assert v_max == pytest.approx(30.7, abs=0.05)
    # level turn at bank_max held at alpha_max: kL V^2 tan(alpha_max) = W / cos(bank_max)
    v_b = math.sqrt(W / (math.cos(BANK) * KL * math.tan(ALPHA)))
    assert env.v_bank == pytest.approx(v_b, rel=1e-12)
    assert env.r_bank == pytest.approx(v_b ** 2 / (G * math.tan(BANK)), rel=1e-12)
    assert (env.v_bank, env.r_bank) == pytest.approx((26.13, 18.65), abs=0.01)

    # tightest sustained turn, brute force: alpha limited by alpha_max and by thrust_max
    def sustained(V):
        a_t = brentq(lambda a: steady_thrust(V, a) - 25.0, 0.0, 1.2)
        n = min(1 / math.cos(BANK), KL * V ** 2 * math.tan(min(ALPHA, a_t)) / W)
        return V ** 2 / (G * math.sqrt(n * n - 1)) if n > 1 else math.inf
    radii = [sustained(V) for V in np.linspace(14.0, 30.0, 3201)]
    # the optimum sits on a kink (alpha limit meets thrust limit): the grid lies above it
    assert min(radii) - 2e-3 < env.r_sustained <= min(radii)
    assert (env.r_sustained, env.v_sustained) == pytest.approx((19.9, 20.4), abs=0.05)
    # steepest steady climb at V >= v_min: the two equations, maximized over V
    best = max((steady_climb(V, 25.0) for V in np.linspace(v_min, 30.0, 400)),
               key=lambda x: x[1])
    assert best[0] <= ALPHA + 1e-9
    assert env.climb_max == pytest.approx(best[1], abs=math.radians(0.05))
    assert math.degrees(steady_climb(20.0, 25.0)[1]) == pytest.approx(32.1, abs=0.05)


def _trim_by_the_forward_model(k, V):
    """Level flight at V from the forward model (state_derivative), not the relations:
    the thrust that zeroes the horizontal acceleration, and the alpha that zeroes the
    vertical one."""
    from uas_codesign_mdao.flight import state_derivative

    def accelerations(a, thrust):
        x = np.zeros(12)
        x[5] = -a  # pitched nose up by a (theta > 0 is nose down) on a level velocity
        x[6] = V
        return state_derivative(x, [math.sqrt(thrust / 2.5e-5), 0.0, 0.0], k)[6:9]

    def thrust_at(a):
        return brentq(lambda t: accelerations(a, t)[0], 1e-9, 1e6)

    a = brentq(lambda a: accelerations(a, thrust_at(a))[2], 1e-4, math.radians(40.0))
    return a, thrust_at(a)


def test_envelope_with_a_zero_lift_angle():
    """The default design's coefficients (alpha_0 = 0.887 deg): every relation holds
    against the forward model's own trim."""
    k = dict(kL=0.5178, kD=0.001909, k_l=0.1257, k_m=0.0855, k_n=0.00613, alpha_0=0.01548)
    t0 = math.tan(k["alpha_0"])
    env = steady_envelope(k)
    v_min = math.sqrt(W / (k["kL"] * (math.tan(ALPHA) - t0)))
    assert env.v_level_min == pytest.approx(v_min, rel=1e-12)
    a, _ = _trim_by_the_forward_model(k, v_min)
    assert a == pytest.approx(ALPHA, rel=1e-7)
    thrusts = {V: _trim_by_the_forward_model(k, V)[1] for V in np.linspace(20.0, 36.0, 33)}
    v_best = min(thrusts, key=thrusts.get)
    assert env.thrust_level_min == pytest.approx(thrusts[v_best], rel=2e-3)
    assert env.v_thrust_min == pytest.approx(v_best, abs=0.5)
    v_max = brentq(lambda V: _trim_by_the_forward_model(k, V)[1] - 25.0, 60.0, 200.0)
    assert env.v_level_max == pytest.approx(v_max, rel=1e-3)
    # the energy bound's drag floor is the least drag power over every direction of v_b
    from uas_codesign_mdao.flight.envelope import drag_floor
    angles = np.linspace(0.0, 2 * math.pi, 200001)
    vx, vz = np.cos(angles), np.sin(angles)
    power = k["kD"] * vx ** 2 + k["kL"] * vz ** 2 + k["kL"] * t0 * vx * vz
    floor = drag_floor(k["kL"], k["kD"], t0)
    assert floor <= power.min() + 1e-15 and floor == pytest.approx(power.min(), rel=1e-7)
    assert floor < k["kD"]  # the zero-lift angle lowers it below kD


def test_default_aircraft_envelope_against_the_forward_model():
    """The co-design's default aircraft (polar drag, alpha_0): the bounds
    docs/missions.md quotes, each checked against the forward model's own trim."""
    k = _named_coefficients(NAMED_DESIGNS["default"])
    assert k["suction"] == 1.0 and k["kDi"] > 0
    env = steady_envelope(k)
    assert env.v_level_min == pytest.approx(13.7, abs=0.05)
    a, _ = _trim_by_the_forward_model(k, env.v_level_min)
    assert a == pytest.approx(ALPHA, rel=1e-7)
    thrusts = {V: _trim_by_the_forward_model(k, V)[1] for V in np.linspace(18.0, 22.0, 41)}
    v_best = min(thrusts, key=thrusts.get)
    assert env.thrust_level_min == pytest.approx(thrusts[v_best], rel=1e-4)
    assert (env.thrust_level_min, env.v_thrust_min) == pytest.approx((1.56, 20.1), abs=0.05)
    v_max = brentq(lambda V: _trim_by_the_forward_model(k, V)[1] - 25.0, 60.0, 200.0)
    assert env.v_level_max == pytest.approx(v_max, rel=1e-3)
    assert env.v_level_max == pytest.approx(114.0, abs=0.5)
    assert (env.r_sustained, env.v_sustained) == pytest.approx((19.8, 26.9), abs=0.05)
    assert math.degrees(env.climb_max) == pytest.approx(89.1, abs=0.05)


def reversal_mission(leg, turn_deg=170.0):
    # north 80 m to targets[0], then `leg` m back at `turn_deg` off the heading
    d = math.radians(90.0 + turn_deg)
    back = [leg * math.cos(d), 80.0 + leg * math.sin(d), 5.0]
    return dict(name="reversal", inlet=[0.0, 0.0, 5.0], outlet=[-60.0, 0.0, 5.0],
                targets=[{"position": [0.0, 80.0, 5.0]}, {"position": back}])


def test_the_issues_22_m_leg_after_a_reversal_is_refused_as_hard():
    found = precheck(reversal_mission(22.0), K, hard=True)
    assert [f.kind for f in found] == ["turn"]
    f = found[0]
    r_b = W / (math.cos(BANK) * KL * math.tan(ALPHA)) / (G * math.tan(BANK))
    assert f.severity == "hard" and f.where == "targets[1]"
    assert f.value == pytest.approx(22.0)
    assert f.bound == pytest.approx(r_b * math.radians(170.0), rel=1e-9)    # 55.4 m of arc
    assert f.message.startswith("targets[1] lies 22 m after a 170 deg reversal at "
                                "targets[0]; at bank 75 deg and 26.1 m/s")
    assert "18.7 m" in f.message and "needs 55 m" in f.message
    with pytest.raises(InfeasibleMissionError) as err:
        raise_if_infeasible(reversal_mission(22.0), K, hard=True)
    assert isinstance(err.value, MissionError) and err.value.findings == (f,)
    assert f.message in str(err.value)
    # not impossible: a loop before targets[0] (steady turns of 20 m) flies it
    assert precheck(reversal_mission(22.0), K) == []
    assert raise_if_infeasible(reversal_mission(22.0), K) == []


def test_turn_threshold_is_the_arc_of_the_bank_limit_turn():
    r_b = steady_envelope(K).r_bank
    arc = r_b * math.radians(120.0)
    assert precheck(reversal_mission(arc - 0.5, 120.0), K, hard=True)[0].kind == "turn"
    assert precheck(reversal_mission(arc + 0.5, 120.0), K, hard=True) == []


def test_climb_steeper_than_the_thrust_allows():
    # thrust_max 20 N < weight 24.5 N: climbs are bounded
    lim = dict(thrust_max=20.0)
    steep = survey(targets=[{"position": [0.0, 50.0, 5.0]}, {"position": [0.0, 100.0, 40.0]}],
                   outlet=[0.0, 200.0, 40.0], altitude=dict(min=1.0, max=60.0), limits=lim)
    found = precheck(steep, K, hard=True)
    assert [f.kind for f in found] == ["climb"]
    f = found[0]
    best = max((steady_climb(V, 20.0) for V in np.linspace(13.3, 25.0, 300)),
               key=lambda x: x[1])
    assert f.where == "targets[1]"
    assert f.value == pytest.approx(math.degrees(math.atan2(35.0, 50.0)), abs=1e-9)
    assert f.bound == pytest.approx(math.degrees(best[1]), abs=0.05)   # 27.7 deg
    assert "is 35 deg (35.0 m over 50.0 m); at thrust_max 20 N" in f.message
    assert "at most 28 deg in steady flight at or above 13.3 m/s" in f.message
    gentle = survey(targets=[{"position": [0.0, 50.0, 5.0]}, {"position": [0.0, 100.0, 25.0]}],
                    outlet=[0.0, 200.0, 25.0], altitude=dict(min=1.0, max=60.0), limits=lim)
    assert precheck(gentle, K, hard=True) == []                       # 21.8 deg


def test_thrust_below_the_least_level_thrust():
    found = precheck(survey(limits=dict(thrust_max=8.0)), K, hard=True)
    assert [f.kind for f in found] == ["level_thrust"]
    assert found[0].bound == pytest.approx(steady_envelope(K).thrust_level_min)
    assert "thrust_max 8 N is below the least thrust of steady level flight, 10.6 N at " \
           "14.3 m/s" in found[0].message


def test_ridge_narrower_than_the_grid_resolves():
    # docs/missions.md measured this ridge on the survey: it fails at 101 grid points
    # (limits exceeded between grid points) and converges at 201
    ridge = dict(clearance=1.0, ridges=[dict(start=[-50.0, 50.0], end=[50.0, 50.0],
                                             height=3.0, width=10.0)])
    found = precheck(survey(terrain=ridge), K, num_points=101, hard=True)
    assert [f.kind for f in found] == ["ridge_grid"]
    h = SURVEY_LENGTH / 100
    tol = 1e-3 * 49.0
    assert f"grid spacing is at least {h:.2f} m" in found[0].message
    assert f"dips {3.0 * h * h / 400.0:.3g} m" in found[0].message       # 0.081 m > 0.049
    need = math.ceil(SURVEY_LENGTH / (2 * 10.0 * math.sqrt(tol / 3.0))) + 1
    assert found[0].message.endswith(f"raise num_points to at least {need}")
    assert precheck(survey(terrain=ridge), K, num_points=need, hard=True) == []
    assert precheck(survey(terrain=ridge), K, num_points=201, hard=True) == []
    # a ridge too narrow even for the 1001-point limit check
    ridge["ridges"][0]["width"] = 0.2
    found = precheck(survey(terrain=ridge), K, hard=True)
    assert [f.kind for f in found] == ["ridge_grid", "ridge_check"]
    assert "dips 3 m below it" in found[0].message          # the grid steps over it
    assert found[1].bound == pytest.approx(SURVEY_LENGTH / 1000)
    # a ridge inside the altitude margin (0.49 m) cannot hold the path down
    low = dict(clearance=0.0, ridges=[dict(start=[-50.0, 50.0], end=[50.0, 50.0],
                                           height=0.4, width=0.2)])
    assert precheck(survey(terrain=low), K, hard=True) == []


def test_target_inside_the_grids_altitude_margin():
    # docs/missions.md measured: targets[0] at 1 m fails, at 1.5 m solves (band 1-50 m)
    low = [dict(position=[30.0, 40.0, 1.0])] + [dict(position=p) for p in SURVEY_TARGETS[1:]]
    found = precheck(survey(targets=low), K, hard=True)
    assert [(f.kind, f.where) for f in found] == [("target_margin", "targets[0]")]
    assert found[0].bound == pytest.approx(1.0 + 0.01 * 49.0)
    low[0]["position"][2] = 1.5
    assert precheck(survey(targets=low), K, hard=True) == []
    assert precheck(survey(targets=low), K) == []


def test_end_inside_the_grids_altitude_margin_is_impossible():
    # the inlet and outlet are the clamped spline's end coefficients: grid points 0, N-1
    basis = BSplineBasis(6, 8, 5.0).matrices([0.0, 5.0], 0)[0]
    np.testing.assert_array_equal(basis, np.eye(13)[[0, 12]])
    found = precheck(survey(inlet=[0.0, 0.0, 1.2]), K)
    assert [(f.kind, f.severity, f.where) for f in found] == [
        ("end_margin", "impossible", "inlet")]
    assert found[0].bound == pytest.approx(1.49)
    assert "needs at least 1.49 m" in found[0].message
    assert precheck(survey(inlet=[0.0, 0.0, 1.2]), K, margin=0.0) == []
    top = precheck(survey(outlet=[0.0, 100.0, 49.8]), K)
    assert [(f.where, f.bound) for f in top] == [("outlet", pytest.approx(49.51))]


def test_waypoints_outside_the_band_of_an_unvalidated_mission():
    # a Mission built directly skips load_mission's validation; the pre-check repeats it
    m = Mission(targets=(Target((30.0, 40.0, 60.0)), Target((-30.0, 80.0, 0.5)),
                         Target((-40.0, 20.0, 0.5), radius=1.0), Target((0.0, 50.0, 2.0))),
                ridges=(Ridge((-50.0, 50.0), (50.0, 50.0), 3.0, 10.0),), clearance=1.0)
    found = precheck(m, K)
    assert [(f.kind, f.where) for f in found] == [
        ("ceiling", "targets[0]"), ("floor", "targets[1]"), ("terrain", "targets[2]"),
        ("terrain", "targets[3]")]
    # under a radius the floor is at least altitude.min + clearance (terrain >= 0)
    assert found[2].value == pytest.approx(1.5) and found[2].bound == pytest.approx(2.0)
    assert found[3].bound == pytest.approx(1.0 + 1.0 + 3.0)          # on the crest
    # without ridges the 1 m radius reaches the 1 m floor
    flat = Mission(targets=(Target((-40.0, 20.0, 0.5), radius=1.0),))
    assert precheck(flat, K) == []
    with pytest.raises(InfeasibleMissionError, match=r"^mission 'survey' cannot be flown: "
                       r"targets\[0\] at altitude 60 m lies above the ceiling altitude.max "
                       r"50 m; targets\[1\]"):
        raise_if_infeasible(m, K)


def test_path_too_long_or_climb_too_high_for_the_flight_time():
    c = KD * math.cos(math.radians(10.0)) ** 2        # |beta| up to twice beta_max
    thrust = 1.01 * 25.0                              # thrust 1 % above thrust_max
    s_max = 200.0 * math.sqrt(thrust / c)             # level: T S = c S^3 / T_f^2
    assert s_max > steady_envelope(K).v_level_max * 200.0   # steady flight is not refused
    far = dict(name="far", inlet=[0.0, 0.0, 5.0], outlet=[0.0, 6500.0, 5.0], targets=[])
    found = precheck(far, K)
    assert [(f.kind, f.severity) for f in found] == [("flight_time", "impossible")]
    assert found[0].bound == pytest.approx(s_max, rel=1e-9)
    assert f"at most {s_max:.0f} m" in found[0].message and "6500 m" in found[0].message
    assert precheck(dict(far, outlet=[0.0, 6000.0, 5.0]), K) == []
    # the free entry speed pays for anything without equal end speeds
    assert precheck(dict(far, equal_end_speeds=False), K) == []
    # climb: thrust S - c S^3 / T_f^2 is at most (2/3) thrust S* at S* = T_f sqrt(T/(3c))
    dz_max = 2.0 / 3.0 * thrust * 200.0 * math.sqrt(thrust / (3 * c)) / W
    high = dict(name="high", inlet=[0.0, 0.0, 40.0], outlet=[0.0, 100.0, 3000.0], targets=[],
                altitude=dict(min=1.0, max=3100.0))
    found = precheck(high, K)
    assert [f.kind for f in found] == ["flight_time"]
    assert found[0].bound == pytest.approx(dz_max, rel=1e-9)            # 2.5 km
    assert precheck(dict(high, outlet=[0.0, 100.0, 2000.0]), K) == []


def test_bad_options_name_the_option():
    with pytest.raises(ValueError, match=r"num_points must be an integer in \[11, 2001\]; got 5"):
        precheck(None, K, num_points=5)
    with pytest.raises(ValueError, match=r"margin must be a number in \[0, 0.5\); got 0.7"):
        precheck(None, K, margin=0.7)


def _named_coefficients(design):
    # what the co-design's AeroGroup computes by default (alpha_0 in the core's rad)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")   # design3's -6.083 deg twist is the paper's
        craft = analyze_aircraft(design)
    k = {name: craft[name][0] for name in ("kL", "kD", "k_l", "k_m", "k_n", "kDi", "suction")}
    return dict(k, alpha_0=math.radians(craft["alpha_0"][0]))


#: the suite's hard findings, each on a pair that does fail (benchmarks/bench_missions.py,
#: benchmarks/results/missions_new.json): design 3's sustained turn is the widest (22.2 m),
#: so the gentle zigzag's 31-34 m legs make it circle; both its solves fail there
EXPECTED_FINDINGS = {("zigzag_gentle", "design3"): [("loop", "mission")]}


@pytest.mark.parametrize("design", sorted(NAMED_DESIGNS))
def test_no_false_alarms_on_the_suite(design):
    k = _named_coefficients(NAMED_DESIGNS[design])
    env = steady_envelope(k)
    assert 19.0 < env.r_bank < 22.5 and 19.0 < env.r_sustained < 22.5   # mission headers
    for name, path in suite_missions().items():
        found = [(f.kind, f.where) for f in precheck(path, k, hard=True)]
        assert found == EXPECTED_FINDINGS.get((name, design), []), name
