"""Dubins paths: exact end configurations, known lengths, and the route through waypoints."""

import numpy as np
import pytest

from uas_codesign_mdao.flight.dubins import (
    _TURN,
    WORDS,
    _advance,
    _normalized,
    _pieces,
    _words,
    dubins_lengths,
    route,
)


def _end(start, heading, pieces, radius):
    pos, head = np.asarray(start, float), heading
    for sign, length in pieces:
        pos, head = _advance(pos, head, sign / radius, length)
    return pos, head


def _angle(a):
    return abs(np.remainder(a + np.pi, 2 * np.pi) - np.pi)


def test_every_word_ends_on_the_goal_configuration():
    rng = np.random.default_rng(1)
    checked = dict.fromkeys(WORDS, 0)
    for _ in range(500):
        a, b = rng.uniform(-60, 60, 2), rng.uniform(-60, 60, 2)
        h0, h1 = rng.uniform(-np.pi, np.pi, 2)
        radius = rng.uniform(5, 40)
        pieces = _words(*_normalized(a, b, h0, h1, radius))
        for w, word in enumerate(WORDS):
            if np.isnan(pieces[w, 0]):
                continue
            legs = [(_TURN[c], pieces[w, i] * radius) for i, c in enumerate(word)]
            pos, head = _end(a, h0, legs, radius)
            assert np.linalg.norm(pos - b) < 1e-8 and _angle(head - h1) < 1e-9, word
            checked[word] += 1
    assert min(checked.values()) > 20  # every word was exercised


def test_known_lengths():
    R = 10.0
    # straight ahead: the distance
    L, _ = dubins_lengths([0, 0], [50, 0], 0.0, 0.0, R)
    assert L == pytest.approx(50.0)
    # a U-turn onto the parallel track 2R to the left: half a circle
    L, word = dubins_lengths([0, 0], [0, 2 * R], 0.0, np.pi, R)
    assert L == pytest.approx(np.pi * R) and WORDS[word] in ("LSL", "LRL", "LSR")
    # never shorter than the straight line, and the shortest word is returned
    rng = np.random.default_rng(2)
    for _ in range(200):
        a, b = rng.uniform(-50, 50, 2), rng.uniform(-50, 50, 2)
        h0, h1 = rng.uniform(-np.pi, np.pi, 2)
        L, _ = dubins_lengths(a, b, h0, h1, R)
        assert L >= np.linalg.norm(b - a) - 1e-9
        pos, head = _end(a, h0, _pieces(a, b, h0, h1, R), R)
        assert np.linalg.norm(pos - b) < 1e-8
        assert L == pytest.approx(sum(length for _, length in _pieces(a, b, h0, h1, R)))


def test_a_route_passes_through_every_waypoint_with_bounded_curvature():
    w = np.array([[0, 0], [30, 40], [-30, 80], [-40, 20], [40, 60], [0, 100]], float)
    r = route(w, 20.0)
    s = np.concatenate([[0.0], np.cumsum(r.leg_lengths)])
    pos, head, kappa = r.sample(s)
    assert np.abs(pos - w).max() < 1e-9
    assert np.all(np.abs(kappa) <= 1 / 20.0 + 1e-12)
    # the chain's legs are each no shorter than the straight line between the waypoints
    assert np.all(r.leg_lengths >= np.linalg.norm(np.diff(w, axis=0), axis=1) - 1e-9)
    # a tighter radius never gives a longer chain (the heading grid is shared)
    assert route(w, 10.0).length <= r.length + 1e-9


def test_the_envelope_start_flies_the_dubins_chain_at_a_steady_turn_speed():
    """The default aircraft on the survey: the envelope start's speed and radius obey the
    level-turn relations, its flight time is its path over that speed, it passes the
    targets within a metre on 25 functions; the Fourier start stays the least violating
    there (bench_guesses: summed relative violation 0.36, thrust the worst)."""
    import math

    from uas_codesign_mdao.flight import get_optimizer

    k = dict(kL=0.5178, kD=0.001909, k_l=0.1257, k_m=0.0855, k_n=0.00613,
             alpha_0=0.01548, kDi=0.528, suction=1.0)
    opt = get_optimizer(objective="effectiveness", num_breakpoints=20, basis_fallback=())
    lim, veh = opt.mission.limits, opt.vehicle
    speed, radius = opt.envelope_turn(k, 0.6, 0.85)
    bank, alpha = 0.6 * lim.bank_max, 0.85 * lim.alpha_max
    lift = k["kL"] * (math.tan(alpha) - math.tan(k["alpha_0"]))
    # the turn at alpha, no slower than 1.1 x the stall speed at that load factor
    from uas_codesign_mdao.flight.envelope import steady_envelope

    v_min = steady_envelope(k, opt.mission).v_level_min
    assert speed == pytest.approx(max(math.sqrt(veh.mass * veh.g / (math.cos(bank) * lift)),
                                      1.1 * v_min / math.sqrt(math.cos(bank))))
    assert speed > 1.1 * v_min / math.sqrt(math.cos(bank)) - 1e-9
    assert radius == pytest.approx(speed ** 2 / (veh.g * math.tan(bank)))
    guess = opt.envelope_guess(k, 0.6, 0.85)
    w = opt.mission.waypoints
    plan = route(w, radius)
    path = np.sum(np.hypot(plan.leg_lengths, np.diff(w[:, 2])))
    assert guess.flight_time == pytest.approx(path / speed)
    assert opt.guess_violation(guess, k)["target_miss"] < 1.0
    fourier = opt.guess_violation(opt.fourier_guess(k), k)
    assert max((n for n in fourier if n != "target_miss"), key=fourier.get) == "thrust"
    assert sum(v for n, v in fourier.items() if n != "target_miss") == pytest.approx(0.36,
                                                                                      abs=0.01)
    assert opt.least_violation_start(k).source == "fourier"
