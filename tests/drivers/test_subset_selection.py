"""Exact hypervolume subset selection (two objectives) and the benchmark's bound."""

import itertools

import numpy as np
import pytest

from uas_codesign_mdao.drivers.pareto import best_subset_hypervolume, hypervolume
from uas_codesign_mdao.drivers.problems import (
    PROBLEMS,
    best_front_hypervolume,
    true_front,
    true_hypervolume,
)


def _brute_force(P, k, ref, start):
    best = hypervolume(start, ref) if start is not None else 0.0
    for j in range(1, k + 1):
        for c in itertools.combinations(range(len(P)), j):
            S = P[list(c)] if start is None else np.vstack([P[list(c)], start])
            best = max(best, hypervolume(S, ref))
    return best


@pytest.mark.parametrize("seed", range(12))
def test_dynamic_programming_equals_every_subset(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(4, 9))
    t = rng.random(n)
    # a noisy convex front, some points dominated, unsorted
    P = np.column_stack([t, 1.0 - np.sqrt(t) + 0.1 * rng.random(n)])
    start = rng.random((int(rng.integers(1, 4)), 2)) * 1.1 if seed % 2 else None
    ref = np.array([1.1, 1.2])
    k = int(rng.integers(1, n))
    value, chosen = best_subset_hypervolume(P, k, ref, start, return_chosen=True)
    assert value == pytest.approx(_brute_force(P, k, ref, start), abs=1e-12)
    assert 1 <= len(chosen) <= k
    S = P[chosen] if start is None else np.vstack([P[chosen], start])
    assert hypervolume(S, ref) == pytest.approx(value, abs=1e-12)


@pytest.mark.parametrize("k", [1, 4, 9])
def test_linear_front_gets_its_equally_spaced_optimum(k):
    # f2 = 1 - f1, reference (1, 1): the optimal k points are f1 = i / (k + 1), whose
    # hypervolume is k / (2 (k + 1)); the sample contains them, no other subset is better
    t = np.linspace(0.0, 1.0, 6 * (k + 1) + 1)
    P = np.column_stack([t, 1.0 - t])
    value, chosen = best_subset_hypervolume(P, k, [1.0, 1.0], return_chosen=True)
    assert value == pytest.approx(k / (2.0 * (k + 1)), rel=1e-12)
    np.testing.assert_allclose(np.sort(P[chosen, 0]), np.arange(1, k + 1) / (k + 1))


def test_points_a_start_set_dominates_add_nothing():
    start = np.array([[0.0, 0.0]])
    P = np.array([[0.2, 0.3], [0.5, 0.1]])
    assert best_subset_hypervolume(P, 2, [1.0, 1.0], start) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="two objectives"):
        best_subset_hypervolume(np.ones((3, 3)), 2, [2.0, 2.0, 2.0])


def test_bound_exceeds_any_feasible_set_and_reaches_the_true_hypervolume():
    F, ref = true_front("zdt1"), PROBLEMS["zdt1"][1]
    true = true_hypervolume("zdt1")
    # as many points as it chooses from: all of them
    sample = F[np.linspace(0, len(F) - 1, 300).round().astype(int)]
    assert best_front_hypervolume("zdt1", 300, max_points=300) == pytest.approx(
        hypervolume(sample, ref) / true, rel=1e-12)
    # few: strictly less than the whole front, more than an even spread of as many
    few = best_front_hypervolume("zdt1", 10)
    spread = F[np.linspace(0, len(F) - 1, 10).round().astype(int)]
    assert hypervolume(spread, ref) / true < few < 1.0
    assert np.isnan(best_front_hypervolume("dtlz2_3", 10))
