"""The acquisition optimizer's candidates near the evaluated front (``front_candidates``)."""

import numpy as np

from uas_codesign_mdao.drivers.infill import around_front, maximize

DIM = 6
CENTRE = np.full(DIM, 0.5)
FRONT_DESIGN = np.array([0.9, 0.1, 0.85, 0.2, 0.95, 0.05])  # a design on the front


def narrow_peak_beside_a_broad_hill(U):
    """A broad hill (maximum 0 at the centre) and a narrow peak (maximum 1 at the front
    design, above the hill only within 0.05 of it): the shape of a log EHVI x PoF whose
    feasible region is a thin sliver along the active constraints."""
    hill = -np.sum((U - CENTRE) ** 2, axis=1)
    peak = 1.0 - np.sum((U - FRONT_DESIGN) ** 2, axis=1) / 0.05 ** 2
    return np.maximum(hill, peak)


def test_candidates_are_normal_steps_around_the_front_designs_in_the_cube():
    rng = np.random.default_rng(0)
    front_X = np.array([[0.2, 0.5, 0.8], [0.0, 1.0, 0.5]])
    local = around_front(rng, front_X, 20000, 0.05)
    assert local.shape == (20000, 3)
    assert local.min() >= 0.0 and local.max() <= 1.0
    # every candidate belongs to its nearest front design; the steps are N(0, 0.05^2)
    nearest = np.argmin(np.linalg.norm(local[:, None] - front_X[None], axis=2), axis=1)
    inner = local[nearest == 0]                       # the first design is 4 sigma inside
    assert abs(len(inner) / len(local) - 0.5) < 0.02  # each design drawn equally often
    np.testing.assert_allclose(inner.mean(axis=0), front_X[0], atol=2e-3)
    np.testing.assert_allclose(inner.std(axis=0), 0.05, rtol=0.03)
    # none without a front, or when none are asked for
    assert around_front(rng, None, 10, 0.05).shape[0] == 0
    assert around_front(rng, front_X, 0, 0.05).shape == (0, 3)


def test_front_candidates_find_the_narrow_peak_that_random_candidates_miss():
    exclude = np.zeros((0, DIM))
    settings = dict(dim=DIM, n_candidates=2000, pop_size=50, generations=20)
    rng = np.random.default_rng(3)
    alone = maximize(narrow_peak_beside_a_broad_hill, rng, exclude, **settings)
    # 2000 random candidates in six dimensions: the peak's 0.05-ball is 8e-8 of the
    # cube, so the GA climbs the hill
    np.testing.assert_allclose(alone, CENTRE, atol=1e-3)
    rng = np.random.default_rng(3)
    local = around_front(rng, FRONT_DESIGN[None], 500, 0.05)
    seeded = maximize(narrow_peak_beside_a_broad_hill, rng, exclude, **settings, local=local)
    np.testing.assert_allclose(seeded, FRONT_DESIGN, atol=1e-3)
    assert narrow_peak_beside_a_broad_hill(seeded[None])[0] > 0.99


def two_basins(U):
    """Log-acquisition shape of a front's far end: a broad basin (maximum 0 at A) where
    the candidates score best, and a higher, steep one (maximum 5 at B) whose
    candidate scores below them."""
    a = -np.sum((U - 0.2) ** 2, axis=1) / 0.3 ** 2
    b = 5.0 - np.sum((U - 0.8) ** 2, axis=1) / 0.1 ** 2
    return np.maximum(a, b)


def test_polish_starts_reach_a_higher_basin_the_ga_and_one_polish_miss():
    exclude = np.zeros((0, 2))
    # a starved GA (4 x 1) seeded from three candidates: two near A, one in B's basin
    # (0.23 from B: it scores -0.12, below the candidates near A)
    local = np.array([[0.21, 0.2], [0.2, 0.22], [0.64, 0.64]])
    settings = dict(dim=2, n_candidates=1, pop_size=4, generations=1, local=local)
    assert two_basins(local[2:])[0] < two_basins(local[:2]).min()
    one = maximize(two_basins, np.random.default_rng(0), exclude, **settings)
    np.testing.assert_allclose(one, 0.2, atol=1e-3)   # one polish: the GA's basin, A
    three = maximize(two_basins, np.random.default_rng(0), exclude, **settings, starts=3)
    np.testing.assert_allclose(three, 0.8, atol=1e-3)  # a start in B's basin wins
    assert two_basins(three[None])[0] > 4.99
