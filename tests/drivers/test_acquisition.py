"""Exact EHVI against Monte Carlo, the closed 2-D form, and hypervolume identities."""

import numpy as np
import pytest
from scipy.stats import norm

from uas_codesign_mdao.drivers.acquisition import (
    ehvi,
    log_ehvi,
    log_h,
    log_probability_of_feasibility,
)
from uas_codesign_mdao.drivers.pareto import box_decomposition, hypervolume, non_dominated


def _front(rng, n, m):
    F = rng.random((4 * n, m))
    return F[non_dominated(F)][:n]


def _hv2d(F, ref):
    """Independent 2-D hypervolume: sorted rectangles."""
    F = F[np.all(F < ref, axis=1)]
    F = F[non_dominated(F)]
    F = F[np.argsort(F[:, 0])]
    x_next = np.append(F[1:, 0], ref[0])
    return float(np.sum((x_next - F[:, 0]) * (ref[1] - F[:, 1])))


def _mc_ehvi(F, ref, mu, sd, rng, n=6000):
    hv0 = hypervolume(F, ref)
    Y = mu + sd * rng.standard_normal((n, mu.size))
    gains = np.array([hypervolume(np.vstack([F, y]), ref) - hv0 for y in Y])
    return gains.mean(), gains.std() / np.sqrt(n)


def test_log_h_matches_the_direct_formula_and_stays_finite_in_the_tails():
    z = np.linspace(-8.0, 8.0, 161)
    np.testing.assert_allclose(log_h(z), np.log(z * norm.cdf(z) + norm.pdf(z)), rtol=1e-12,
                               atol=1e-12)
    tails = log_h(np.array([-1e4, -300.0, -40.0, -30.0, -29.9]))
    assert np.all(np.isfinite(tails)) and np.all(np.diff(tails) > 0)
    # asymptote h ~ phi(z) / z^2
    z = -50.0
    assert log_h(np.array([z]))[0] == pytest.approx(norm.logpdf(z) - 2 * np.log(-z), abs=2e-3)


@pytest.mark.parametrize("m, seed", [(2, 0), (2, 1), (3, 2), (3, 3)])
def test_exact_ehvi_equals_a_monte_carlo_integral(m, seed):
    rng = np.random.default_rng(seed)
    F = _front(rng, 6, m)
    ref = np.full(m, 1.3)
    lower, upper = box_decomposition(F, ref)
    mu = rng.random((3, m)) * 1.1
    sd = 0.05 + 0.3 * rng.random((3, m))
    exact = ehvi(mu, sd, lower, upper)
    for i in range(3):
        mean, err = _mc_ehvi(F, ref, mu[i], sd[i], rng)
        assert abs(exact[i] - mean) < 4 * err + 1e-4, (exact[i], mean, err)


def test_two_objective_ehvi_is_the_closed_form_of_design_section_8():
    rng = np.random.default_rng(4)
    F = _front(rng, 7, 2)
    ref = np.array([1.2, 1.1])
    mu, sd = rng.random((50, 2)), 0.05 + 0.2 * rng.random((50, 2))

    def psi(t, m, s):
        return (t - m) * norm.cdf((t - m) / s) + s * norm.pdf((t - m) / s)

    P = F[np.argsort(F[:, 0])]
    p = np.vstack([[-np.inf, ref[1]], P, [ref[0], -np.inf]])
    closed = np.zeros(50)
    for i in range(len(P) + 1):
        # sentinels: psi(-inf) = 0
        right = psi(p[i + 1, 0], mu[:, 0], sd[:, 0])
        left = psi(p[i, 0], mu[:, 0], sd[:, 0]) if np.isfinite(p[i, 0]) else 0.0
        closed += (right - left) * psi(p[i, 1], mu[:, 1], sd[:, 1])
    np.testing.assert_allclose(ehvi(mu, sd, *box_decomposition(F, ref)), closed, rtol=1e-10)


def test_log_ehvi_keeps_a_slope_where_ehvi_underflows():
    F = np.array([[0.0, 1.0], [1.0, 0.0]])
    lower, upper = box_decomposition(F, np.array([2.0, 2.0]))
    mu = np.column_stack([np.full(5, 3.0), np.linspace(40.0, 60.0, 5)])
    values = log_ehvi(mu, np.full((5, 2), 0.1), lower, upper)
    assert np.all(np.isfinite(values)) and np.all(np.diff(values) < 0)
    assert np.all(ehvi(mu, np.full((5, 2), 0.1), lower, upper) == 0.0)


@pytest.mark.parametrize("m, n", [(2, 8), (3, 8), (3, 40), (4, 12)])
def test_boxes_partition_the_non_dominated_region(m, n):
    rng = np.random.default_rng(5)
    F = _front(rng, n, m)
    ref = np.full(m, 1.5)
    floor = -1.0  # close the open boxes at a finite floor
    lower, upper = box_decomposition(F, ref)
    volume = np.prod(np.maximum(upper - np.maximum(lower, floor), 0.0), axis=1).sum()
    assert volume == pytest.approx((ref[0] - floor) ** m - hypervolume(F, ref), rel=1e-12)
    if m == 2:
        assert len(lower) == len(F) + 1
        assert hypervolume(F, ref) == pytest.approx(_hv2d(F, ref), rel=1e-12)
    else:
        # the grid's cells with the same top along its last axis are merged: far fewer
        # boxes than the (n + 1)^(m - 1) cells (and disjoint: the volume above is exact)
        assert len(lower) < 0.5 * (len(F) + 1) ** (m - 1)


def test_probability_of_feasibility():
    mu = np.array([[0.0, -1.0], [1.0, 2.0]])
    sd = np.array([[1.0, 0.5], [2.0, 1.0]])
    expected = np.log(norm.cdf(-mu / sd)).sum(axis=1)
    np.testing.assert_allclose(log_probability_of_feasibility(mu, sd), expected, rtol=1e-12)
    assert log_probability_of_feasibility(np.zeros((3, 0)), np.zeros((3, 0))).shape == (3,)
