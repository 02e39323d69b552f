"""The fast universal-Kriging posterior against SMT and the textbook formula."""

import numpy as np
import pytest
from scipy.linalg import solve_triangular

from uas_codesign_mdao.drivers.doe import maximin_lhs
from uas_codesign_mdao.drivers.surrogate import (
    CORR,
    POLY,
    KrigingSurrogate,
    best_fit,
    correlation,
    regression,
)


def _data(n=25, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.random((n, 3))
    y = 3.0 * np.sin(4.0 * X[:, 0]) + X[:, 1] ** 2 - 2.0 * X[:, 2] + 7.0
    return X, y


KINDS = [(poly, corr) for poly in POLY for corr in CORR]


def _wavy(n, seed=0):
    # no dimension a quadratic trend captures (else its length scale runs to SMT's
    # bound and the variance is rounding)
    rng = np.random.default_rng(seed)
    X = rng.random((n, 3))
    y = 3.0 * np.sin(4.0 * X[:, 0]) + np.cos(5.0 * X[:, 1]) + np.sin(6.0 * X[:, 2]) * X[:, 0]
    return X, y + 7.0


@pytest.mark.parametrize("poly, corr", KINDS)
def test_mean_and_variance_equal_smts_prediction_for_every_trend_and_kernel(poly, corr):
    X, y = _wavy(22)
    model = KrigingSurrogate(n_start=1, seed=1, poly=poly, corr=corr).fit(X, y)
    assert model.smt_model.options["poly"] == poly and model.smt_model.options["corr"] == corr
    P = np.random.default_rng(1).random((200, 3))
    mean, sd = model.predict(P)
    smt_mean, smt_sd = model.smt_predict(P)
    post = model.posterior
    # to rounding: 1e-7 (one point of 200 differs by 2.9e-8 with scipy 1.15, the declared
    # minimum; a wrong trend or kernel is off by 4-120 % of the range)
    np.testing.assert_allclose(mean, smt_mean, rtol=1e-7, atol=1e-8 * np.ptp(y))
    # SMT's variance solves with G^T as if it were upper triangular (G is R of the QR
    # of the trend): with a one-column (constant) trend that is exact, and ours equals
    # SMT's; with more columns SMT's is off (up to 40 % here, quadratic), and SMT's
    # value is reproduced from our factors with SMT's solve: the only difference
    Pn = (P - post.x_offset) / post.x_scale
    r = correlation(corr, Pn, post.Xn, model.theta)
    rt = post.C_inv @ r.T
    u_smt = solve_triangular(post.G.T, post.Ft.T @ rt - regression(poly, Pn).T,
                             lower=False)
    terms = np.sum(rt ** 2, axis=0), np.sum(u_smt ** 2, axis=0)
    mse_smt = post.sigma2 * (1.0 - terms[0] + terms[1])
    scale2 = post.scale ** 2
    # the variance is a difference of terms up to 1e6 times larger here (ill-conditioned
    # R): compare to rounding of those terms
    rounding = 1e-10 * post.sigma2 * scale2 * (1.0 + terms[0] + terms[1])
    np.testing.assert_array_less(np.abs(np.maximum(mse_smt, 0.0) * scale2 - smt_sd ** 2),
                                 rounding)
    if poly == "constant":
        assert np.all(np.abs(sd ** 2 - smt_sd ** 2) < rounding)
    mean_at_data, sd_at_data = model.predict(X)
    np.testing.assert_allclose(mean_at_data, y, atol=1e-5 * np.ptp(y))
    assert np.all(sd_at_data < 1e-3 * sd.max())


@pytest.mark.parametrize("poly, corr", KINDS)
def test_variance_is_the_universal_kriging_formula(poly, corr):
    X, y = _data(15, seed=2)
    model = KrigingSurrogate(n_start=1, poly=poly, corr=corr).fit(X, y)
    model.theta = np.array([3.0, 2.0, 4.0])  # well conditioned for the dense check
    model.smt_nugget = 1e-10
    model.fit(X, y, full=False)
    P = np.random.default_rng(3).random((20, 3))
    _, sd = model.predict(P)
    post = model.posterior
    Xn = post.Xn
    R = correlation(corr, Xn, Xn, model.theta) + model.smt_nugget * np.eye(len(X))
    F = regression(poly, Xn)
    Pn = (P - post.x_offset) / post.x_scale
    r = correlation(corr, Pn, Xn, model.theta)
    f = regression(poly, Pn)
    Ri = np.linalg.inv(R)
    A = F.T @ Ri @ F
    w = f - r @ Ri @ F
    mse = post.sigma2 * (1 - np.einsum("ij,jk,ik->i", r, Ri, r)
                           + np.einsum("ij,jk,ik->i", w, np.linalg.inv(A), w))
    expected = np.sqrt(mse) * post.scale
    np.testing.assert_allclose(sd, expected, rtol=1e-7)


def test_kernels_and_trends_are_smts_formulas():
    rng = np.random.default_rng(5)
    A, B, theta = rng.random((4, 2)), rng.random((3, 2)), np.array([0.7, 2.5])
    d = np.abs(A[:, None, :] - B[None])
    ll = theta * d
    expected = {
        "matern52": np.prod(1 + np.sqrt(5) * ll + 5 / 3 * ll ** 2, axis=2)
        * np.exp(-np.sqrt(5) * ll.sum(axis=2)),
        "matern32": np.prod(1 + np.sqrt(3) * ll, axis=2) * np.exp(-np.sqrt(3) * ll.sum(axis=2)),
        "squar_exp": np.exp(-np.sum(theta * d ** 2, axis=2)),
        "abs_exp": np.exp(-ll.sum(axis=2)),
    }
    for corr in CORR:
        np.testing.assert_allclose(correlation(corr, A, B, theta), expected[corr], rtol=1e-13)
    x = np.array([[2.0, 3.0]])
    np.testing.assert_array_equal(regression("constant", x), [[1.0]])
    np.testing.assert_array_equal(regression("linear", x), [[1.0, 2.0, 3.0]])
    np.testing.assert_array_equal(regression("quadratic", x), [[1.0, 2.0, 3.0, 4.0, 6.0, 9.0]])
    with pytest.raises(ValueError, match=r"corr must be one of .*got 'pow_exp'"):
        KrigingSurrogate(corr="pow_exp")
    with pytest.raises(ValueError, match=r"poly must be one of .*got 'cubic'"):
        KrigingSurrogate(poly="cubic")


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
        np.testing.assert_array_equal(best.posterior.gamma, whole.posterior.gamma)
        assert best.rlf == whole.rlf
    # the parts really are different starts: not every part finds the best
    assert len({tuple(p.theta) for p in pieces}) > 1


def test_a_correlation_matrix_that_does_not_factorize_gets_more_nugget_not_an_error():
    # exact duplicate designs with no nugget: R is singular, its Cholesky fails
    X, y = _data(12, seed=6)
    X, y = np.vstack([X, X[:2]]), np.append(y, y[:2])
    model = KrigingSurrogate(n_start=1)
    model.theta, model.smt_nugget = np.array([1.0, 2.0, 0.5]), 0.0
    with pytest.warns(RuntimeWarning, match=r"not positive definite with SMT's nugget 0\.0e\+00"):
        model.fit(X, y, full=False)
    assert 0.0 < model.nugget <= 1e-12
    mean, sd = model.predict(X)
    np.testing.assert_allclose(mean, y, atol=1e-6 * np.ptp(y))
    assert np.all(np.isfinite(sd))
    # SMT's own nugget needs no more (what every fit uses)
    model.smt_nugget = 100 * np.finfo(float).eps
    model.fit(X, y, full=False)
    assert model.nugget == model.smt_nugget


def test_predictions_sharing_distances_equal_each_models_own():
    # models of the same designs share the candidates' distances (the driver's
    # predict_all); models of other designs compute their own
    from uas_codesign_mdao.drivers.surrogate import KrigingSurrogate, predict_all

    rng = np.random.default_rng(4)
    X = rng.random((20, 3))
    models = [KrigingSurrogate(seed=j).fit(X, np.sin(3 * X[:, j]) + X[:, (j + 1) % 3])
              for j in range(3)]
    other = KrigingSurrogate(seed=9).fit(X[:15], X[:15, 0] ** 2)
    P = rng.random((50, 3))
    for (mean, sd), m in zip(predict_all(models + [other], P), models + [other]):
        own_mean, own_sd = m.predict(P)
        np.testing.assert_array_equal(mean, own_mean)
        np.testing.assert_array_equal(sd, own_sd)
    assert not np.allclose(predict_all(models, P)[0][0], predict_all(models, P)[1][0])
