"""Steady level flight of the flat model: closed forms against an independent force
balance, the flat map and the default design's pinned values."""

import math
import warnings

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar

from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import FlatModelWarning, analyze_aircraft, evaluate_design
from uas_codesign_mdao.flight import Vehicle
from uas_codesign_mdao.flight.flatness import evaluate
from uas_codesign_mdao.flight.performance import flat_performance, sanity_findings

M, G, V = 2.5, 9.81, 22.0


def _hand_level_flight(kL, kD, alpha_0, speed, kDi=None, suction=1.0):
    """Level flight by brute force: the body force of eq. 6a (about the zero-lift line)
    at angle of attack a, the thrust along the body x axis, and the two force balances
    in world axes solved numerically (nothing of the closed forms). ``kDi``: the axial
    force that makes the drag kD V^2 + kDi N^2 / V^2 (the lattice's polar), blended with
    eq. 6a's by the suction."""

    def forces(a):
        vb = speed * np.array([math.cos(a), 0.0, -math.sin(a)])  # body axes, level path
        normal = -kL * speed * (vb[2] + math.tan(alpha_0) * vb[0])
        axial = -kD * speed * vb[0]
        if kDi is not None:
            polar = -(kD * speed ** 3 + normal * vb[2] + kDi * normal ** 2 / speed) / vb[0]
            axial = (1 - suction) * axial + suction * polar
        aero = np.array([axial, 0.0, normal])
        # body to world for a pitch-up of a (nose above the horizontal velocity)
        c, s = math.cos(a), math.sin(a)
        to_world = np.array([[c, 0, -s], [0, 1, 0], [s, 0, c]])
        return to_world, aero

    def thrust_for_level(a):
        R, aero = forces(a)
        # horizontal balance: T cos(a) + (R aero)_x = 0
        return -(R @ aero)[0] / math.cos(a)

    def vertical(a):
        R, aero = forces(a)
        return thrust_for_level(a) * math.sin(a) + (R @ aero)[2] - M * G

    a = brentq(vertical, 1e-6 + alpha_0 if alpha_0 > 0 else 1e-6, math.radians(40))
    R, aero = forces(a)
    world = R @ aero
    # the airframe's own lift and drag (the thrust excluded): drag along -x, lift up
    return a, world[2] / -world[0], thrust_for_level(a)


def _hand_best(kL, kD, alpha_0, kDi=None, suction=1.0):
    def ratio(a):
        c, s = math.cos(a), math.sin(a)
        normal = kL * (s - c * math.tan(alpha_0))
        axial = -kD * c
        if kDi is not None:
            axial = (1 - suction) * axial + suction * (normal * s - kD - kDi * normal ** 2) / c
        return (axial * s + normal * c) / (-axial * c + normal * s)

    res = minimize_scalar(lambda a: -ratio(a), bounds=(alpha_0 + 1e-4, 0.69), method="bounded",
                          options=dict(xatol=1e-12))
    return res.x, -res.fun


@pytest.mark.parametrize("k", [
    dict(kL=0.5178, kD=0.001909, alpha_0=0.01548),   # the default design
    dict(kL=0.5178, kD=0.02527, alpha_0=0.0),        # its paper model
    dict(kL=0.40, kD=0.004, alpha_0=-0.03),          # twist up: lift at zero alpha
])
@pytest.mark.parametrize("suction", [0.0, 1.0, 0.6])
def test_closed_forms_equal_an_independent_force_balance(k, suction):
    coefficients = dict(k, k_l=0.1, k_m=0.1, k_n=0.01, kDi=0.528, suction=suction)
    kDi = 0.528 if suction else None
    p = flat_performance(coefficients, Vehicle(), V)
    a, ld, thrust = _hand_level_flight(k["kL"], k["kD"], k["alpha_0"], V, kDi, suction)
    assert p.alpha_trim == pytest.approx(a, rel=1e-10)
    assert p.LD_cruise == pytest.approx(ld, rel=1e-10)
    assert p.thrust_cruise == pytest.approx(thrust, rel=1e-10)
    a_best, best = _hand_best(k["kL"], k["kD"], k["alpha_0"], kDi, suction)
    assert p.LD_max == pytest.approx(best, rel=1e-9)
    assert p.alpha_LD_max == pytest.approx(a_best, abs=1e-5)
    assert p.LD_max >= p.LD_cruise
    # the best-glide speed holds level flight at the best L/D's angle of attack
    at_best = flat_performance(coefficients, Vehicle(), p.speed_LD_max)
    assert at_best.alpha_trim == pytest.approx(p.alpha_LD_max, rel=1e-10)
    if suction == 1.0:  # the lattice's polar: near the parabolic polar's best L/D
        q = 0.5 * 1.225 * 0.2364
        assert p.LD_max == pytest.approx(0.5 / math.sqrt(k["kD"] / q * kDi * q), rel=0.02)


def test_the_flat_map_flies_the_same_trim():
    """A straight level line at 22 m/s through the flat map: its alpha and thrust."""
    k = dict(kL=0.5178, kD=0.001909, k_l=0.1257, k_m=0.0855, k_n=0.00613, alpha_0=0.01548)
    jet = np.zeros((1, 15))
    jet[0, 0] = V
    out = evaluate(jet, 1.0, k)
    p = flat_performance(k)
    assert out["alpha"][0] == pytest.approx(p.alpha_trim, rel=1e-12)
    assert out["thrust"][0] == pytest.approx(p.thrust_cruise, rel=1e-12)


def test_default_design_pinned_against_the_hand_computation():
    """The aero chain's default design: its level flight (issue's regression values)."""
    craft = analyze_aircraft(NAMED_DESIGNS["default"])
    kL, kD, a0, kDi = (craft[n][0] for n in ("kL", "kD", "alpha_0", "kDi"))
    assert craft["suction"][0] == 1.0  # the lattice's polar, the default
    a, ld, thrust = _hand_level_flight(kL, kD, math.radians(a0), V, kDi)
    assert craft["alpha_trim"][0] == pytest.approx(math.degrees(a), rel=1e-9)
    assert craft["LD_cruise"][0] == pytest.approx(ld, rel=1e-9)
    assert craft["thrust_cruise"][0] == pytest.approx(thrust, rel=1e-9)
    assert craft["LD_max"][0] == pytest.approx(_hand_best(kL, kD, math.radians(a0), kDi)[1],
                                               rel=1e-8)
    # the lattice's polar: CD0 + CL^2 / (pi e AR) with the lattice's e and AR
    q = 0.5 * 1.225 * craft["S"][0]
    assert kDi == pytest.approx(1 / (q * math.pi * craft["e"][0] * craft["AR"][0]), rel=1e-12)
    # the values docs/departures.md section 20 quotes (12 x 40 lattice)
    assert craft["CD0"][0] == pytest.approx(0.01318, abs=1e-5)
    assert craft["alpha_0"][0] == pytest.approx(0.887, abs=1e-3)
    assert craft["alpha_trim"][0] == pytest.approx(6.467, abs=1e-3)
    assert craft["LD_cruise"][0] == pytest.approx(15.492, abs=1e-3)
    assert craft["LD_max"][0] == pytest.approx(15.756, abs=1e-3)
    # an aircraft: inside the sanity window, and trimmed well inside the alpha limit
    assert 4 < craft["LD_max"][0] < 25 and craft["alpha_trim"][0] < 15
    # without suction (eq. 6a's tilt) the same wing: L/D 6.594 at 22 m/s, best 7.271
    tilt = analyze_aircraft(NAMED_DESIGNS["default"], leading_edge_suction=0.0)
    a, ld, _ = _hand_level_flight(kL, kD, math.radians(a0), V)
    assert tilt["LD_cruise"][0] == pytest.approx(ld, rel=1e-9)
    assert (tilt["LD_cruise"][0], tilt["LD_max"][0]) == pytest.approx((6.594, 7.271), abs=1e-3)


def test_sanity_names_the_design_and_the_numbers():
    paper = flat_performance(dict(kL=0.5178, kD=0.02527, k_l=1, k_m=1, k_n=1))
    found = sanity_findings(paper, math.radians(15), "design X")
    assert len(found) == 1 and found[0].startswith("design X: the flat model's best L/D is "
                                                   "2.15, outside the 4-25")
    small_wing = flat_performance(dict(kL=0.08, kD=0.0005, k_l=1, k_m=1, k_n=1))
    found = sanity_findings(small_wing, math.radians(15), "design Y")
    assert any("needs alpha 32.3 deg, beyond the alpha limit 15 deg" in f for f in found)
    assert sanity_findings(flat_performance(dict(kL=0.5, kD=0.002, k_l=1, k_m=1, k_n=1)),
                           math.radians(15)) == []


def test_evaluate_design_warns_once_naming_the_design():
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        res = evaluate_design(NAMED_DESIGNS["default"], drag_model="paper",
                              zero_lift_angle="none", leading_edge_suction=0.0)
    flat = [w for w in caught if issubclass(w.category, FlatModelWarning)]
    assert len(flat) == 1
    assert str(flat[0].message).startswith("taper 0.47, sweep 37.5 deg, twist -4.5 deg, f_C "
                                           "0.7: the flat model's best L/D is 2.15")
    assert res["findings"] == [str(flat[0].message)]
    # the default model is an aircraft: no warning
    with warnings.catch_warnings():
        warnings.simplefilter("error", FlatModelWarning)
        assert evaluate_design(NAMED_DESIGNS["default"])["findings"] == []


def test_twist_acts_through_the_zero_lift_angle_not_the_drag():
    """Washout to wash-in: kD (the zero-lift drag) is the planform's, alpha_0 moves."""
    down = analyze_aircraft(dict(NAMED_DESIGNS["default"], twist_tip=-5.0))
    up = analyze_aircraft(dict(NAMED_DESIGNS["default"], twist_tip=5.0))
    assert down["kD"][0] == up["kD"][0] and down["kL"][0] == pytest.approx(up["kL"][0],
                                                                            rel=1e-2)
    assert down["alpha_0"][0] > 0.5 > -0.5 > up["alpha_0"][0]
    # so the trim attitude follows the twist: washout flies nose higher
    assert down["alpha_trim"][0] - up["alpha_trim"][0] == pytest.approx(
        down["alpha_0"][0] - up["alpha_0"][0], rel=0.05)
