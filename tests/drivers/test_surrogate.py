"""The fast universal-Kriging posterior against SMT and the textbook formula."""

import numpy as np
import pytest

from uas_codesign_mdao.drivers.doe import maximin_lhs
from uas_codesign_mdao.drivers.surrogate import KrigingSurrogate, _matern52, best_fit


def _data(n=25, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.random((n, 3))
    y = 3.0 * np.sin(4.0 * X[:, 0]) + X[:, 1] ** 2 - 2.0 * X[:, 2] + 7.0
    return X, y


def test_mean_equals_smts_prediction_and_interpolates():
    X, y = _data()
    model = KrigingSurrogate(n_start=2, seed=1).fit(X, y)
    P = np.random.default_rng(1).random((200, 3))
    mean, sd = model.predict(P)
    smt_mean, smt_sd = model.smt_predict(P)
    np.testing.assert_allclose(mean, smt_mean, rtol=1e-8, atol=1e-8 * np.ptp(y))
    # SMT solves with G^T as if upper triangular; ours is the exact formula (below)
    np.testing.assert_allclose(sd, smt_sd, atol=0.02 * sd.max())
    mean_at_data, sd_at_data = model.predict(X)
    np.testing.assert_allclose(mean_at_data, y, atol=1e-5 * np.ptp(y))
    assert np.all(sd_at_data < 1e-3 * sd.max())


def test_variance_is_the_universal_kriging_formula():
    X, y = _data(15, seed=2)
    model = KrigingSurrogate(n_start=1).fit(X, y)
    model.theta = np.array([3.0, 2.0, 4.0])  # well conditioned for the dense check
    model._nugget = 1e-10
    model.fit(X, y, full=False)
    P = np.random.default_rng(3).random((20, 3))
    _, sd = model.predict(P)
    Xn = model._Xn
    R = _matern52(Xn, Xn, model.theta) + model._nugget * np.eye(len(X))
    F = np.column_stack([np.ones(len(X)), Xn])
    Pn = (P - model._X_offset) / model._X_scale
    r = _matern52(Pn, Xn, model.theta)
    f = np.column_stack([np.ones(len(P)), Pn])
    Ri = np.linalg.inv(R)
    A = F.T @ Ri @ F
    w = f - r @ Ri @ F
    mse = model._sigma2 * (1 - np.einsum("ij,jk,ik->i", r, Ri, r)
                           + np.einsum("ij,jk,ik->i", w, np.linalg.inv(A), w))
    expected = np.sqrt(mse) * model._y_std * model._ysd
    np.testing.assert_allclose(sd, expected, rtol=1e-7)


def test_posterior_update_keeps_the_hyperparameters():
    X, y = _data(30, seed=4)
    model = KrigingSurrogate(n_start=1).fit(X[:20], y[:20])
    theta = model.theta.copy()
    model.fit(X, y, full=False)
    np.testing.assert_array_equal(model.theta, theta)
    np.testing.assert_allclose(model.predict(X)[0], y, atol=1e-5 * np.ptp(y))
    with pytest.raises(ValueError, match="at least 2 points"):
        KrigingSurrogate().fit(X[:1], y[:1])


def test_maximin_lhs_is_a_latin_hypercube_and_deterministic():
    A = maximin_lhs(39, 4, seed=7)
    np.testing.assert_array_equal(A, maximin_lhs(39, 4, seed=7))
    assert A.shape == (39, 4) and A.min() >= 0 and A.max() <= 1
    # one point per stratum in every dimension
    for j in range(4):
        np.testing.assert_array_equal(np.sort(np.floor(A[:, j] * 39)), np.arange(39))
    assert not np.allclose(A, maximin_lhs(39, 4, seed=8))


@pytest.mark.parametrize("warm", [False, True])
def test_likelihood_starts_run_in_parts_give_the_whole_fit_bitwise(warm):
    # the parts run in separate processes in a parallel run; together they must be
    # SMT's multistart exactly, or the run would depend on the number of processes
    X, y = _data(18, seed=4)
    whole = KrigingSurrogate(n_start=5, seed=3)
    if warm:
        whole.theta = np.array([0.5, 2.0, 1.0])  # a warm start: SMT's two starts
    start = whole.theta
    assert whole.n_starts() == (2 if warm else 7)
    whole.fit(X, y)
    for parts in (2, whole.n_starts()):
        pieces = []
        for part in range(parts):
            m = KrigingSurrogate(n_start=5, seed=3)
            m.theta = start
            pieces.append(m.fit(X, y, part=part, parts=parts))
        best = best_fit(pieces)
        np.testing.assert_array_equal(best.theta, whole.theta)
        np.testing.assert_array_equal(best._gamma, whole._gamma)
        assert best.rlf == whole.rlf
    # the parts really are different starts: not every part finds the best
    assert len({tuple(p.theta) for p in pieces}) > 1
