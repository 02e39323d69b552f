"""Leave-one-out accuracy of the surrogates: closed form, metrics, and the driver's report."""

import json

import numpy as np
import openmdao.api as om
import pytest
from scipy.linalg import cho_factor, cho_solve

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.problems import build_problem
from uas_codesign_mdao.drivers.surrogate import (
    CORR,
    POLY,
    KrigingSurrogate,
    correlation,
    loo_metrics,
    regression,
)


def _gls_predict(model, Xn, Y, at):
    """Universal Kriging with the model's hyperparameters on normalized data (Xn, Y),
    at the normalized points ``at``: GLS trend, MLE process variance, Cholesky solves.
    Mean and standard deviation in the model's output units."""
    n = Xn.shape[0]
    R = correlation(model.corr, Xn, Xn, model.theta)
    R[np.diag_indices(n)] = 1.0 + model.nugget
    c = cho_factor(R, lower=True)
    F = regression(model.poly, Xn)
    RiF = cho_solve(c, F)
    A = F.T @ RiF
    beta = np.linalg.solve(A, RiF.T @ Y)
    rho = Y - F @ beta
    Ri_rho = cho_solve(c, rho)
    sigma2 = rho @ Ri_rho / n
    r = correlation(model.corr, at, Xn, model.theta)
    f = regression(model.poly, at)
    Ri_r = cho_solve(c, r.T)
    mean = f @ beta + r @ Ri_rho
    u = F.T @ Ri_r - f.T
    mse = sigma2 * (1.0 - np.sum(r.T * Ri_r, axis=0) + np.sum(u * np.linalg.solve(A, u), axis=0))
    post = model.posterior
    scale = post.y_std * post.ysd
    return (post.y_mean + post.y_std * (post.ym + post.ysd * mean),
            np.sqrt(np.maximum(mse, 0.0)) * scale)


def _brute_force_loo(model):
    """Refit without point i (hyperparameters, nugget, input normalization fixed)."""
    n = model.posterior.Xn.shape[0]
    means, sds = np.empty(n), np.empty(n)
    for i in range(n):
        keep = np.arange(n) != i
        Xn, Y = model.posterior.Xn, model.posterior.Y
        m, s = _gls_predict(model, Xn[keep], Y[keep], Xn[i:i + 1])
        means[i], sds[i] = m[0], s[0]
    return means, sds


def _data(n=24, seed=0):
    rng = np.random.default_rng(seed)
    X = rng.random((n, 3))
    # smooth plus a little noise: a well-conditioned correlation matrix
    y = np.sin(5.0 * X[:, 0]) + X[:, 1] ** 2 + 0.3 * X[:, 2] + 0.05 * rng.standard_normal(n)
    return X, 40.0 + 7.0 * y


@pytest.mark.parametrize("poly", list(POLY))
@pytest.mark.parametrize("corr", list(CORR))
def test_closed_form_leave_one_out_equals_refitting_without_each_point(poly, corr):
    X, y = _data()
    model = KrigingSurrogate(n_start=2, poly=poly, corr=corr, seed=1).fit(X, y)
    # the reference implementation is the model's own posterior on all the data
    post = model.posterior
    mean, sd = _gls_predict(model, post.Xn, post.Y, (X[:5] + 0.01 - post.x_offset) / post.x_scale)
    ours = model.predict(X[:5] + 0.01)
    np.testing.assert_allclose(mean, ours[0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(sd, ours[1], rtol=0, atol=1e-9)
    closed, closed_sd = model.leave_one_out()
    brute, brute_sd = _brute_force_loo(model)
    np.testing.assert_allclose(closed, brute, rtol=0, atol=1e-8)
    np.testing.assert_allclose(closed_sd, brute_sd, rtol=0, atol=1e-8)
    assert np.all(closed_sd > 0) and np.max(np.abs(closed - y)) > 1e-3  # not interpolating


def test_leave_one_out_of_a_posterior_update_keeps_the_hyperparameters():
    X, y = _data(30, seed=3)
    model = KrigingSurrogate(n_start=2, seed=1).fit(X[:20], y[:20])
    theta = model.theta.copy()
    model.fit(X, y, full=False)  # posterior only: what the driver's accuracy report does
    np.testing.assert_array_equal(model.theta, theta)
    closed, closed_sd = model.leave_one_out()
    brute, brute_sd = _brute_force_loo(model)
    np.testing.assert_allclose(closed, brute, rtol=0, atol=1e-8)
    np.testing.assert_allclose(closed_sd, brute_sd, rtol=0, atol=1e-8)


def test_metrics():
    y = np.array([1.0, 2.0, 3.0, 4.0])
    mean = np.array([1.5, 2.0, 2.0, 4.0])
    sd = np.array([0.2, 0.1, 0.2, 0.1])
    m = loo_metrics(y, mean, sd, scale=2.0)
    rmse = np.sqrt((0.25 + 1.0) / 4.0)
    assert m["loo_rmse"] == pytest.approx(rmse / 2.0)
    assert m["loo_rmse_normalized"] == pytest.approx(rmse / np.std(y))
    assert m["loo_r2"] == pytest.approx(1.0 - 1.25 / 5.0)
    assert m["loo_coverage_95"] == 0.5  # |0.5| > 1.96 * 0.2 and |1| > 1.96 * 0.2
    assert m["n"] == 4
    constant = loo_metrics(np.ones(3), np.ones(3), np.ones(3))
    assert constant["loo_rmse"] == 0.0 and np.isnan(constant["loo_r2"])


class Noise(om.ExplicitComponent):
    """A constraint that is pure noise of the design (a hash of x in [0, 1))."""

    def setup(self):
        self.add_input("x", np.full(4, 0.5))
        self.add_output("noise", 0.0)

    def compute(self, inputs, outputs):
        v = np.sin(1e3 * inputs["x"] @ np.array([12.9898, 78.233, 37.719, 4.581]))
        outputs["noise"] = (v * 43758.5453) % 1.0


def test_the_driver_reports_leave_one_out_accuracy(tmp_path, capsys):
    driver = MultiObjectiveBayesianDriver(n_initial=16, max_infill=4, batch_size=2, seed=4,
                                          n_validate=2, ref_point=(11.0, 11.0), verbose=True,
                                          ledger_file=str(tmp_path / "ledger.jsonl"))
    prob, _ = build_problem("zdt1", driver, setup=False)
    prob.model.add_subsystem("noise", Noise(), promotes=["*"])
    prob.model.add_constraint("noise", upper=0.9, scaler=10.0)
    prob.setup()
    prob.run_driver()
    acc = driver.surrogate_accuracy
    assert list(acc) == ["f1", "f2", "noise"]
    n = len(driver.evaluations)
    assert n == 16 + 4 + 2 and all(a["n"] == n for a in acc.values())
    # f1 = x[0]: linear, the linear trend is exact
    assert acc["f1"]["loo_r2"] > 0.999 and acc["f1"]["loo_rmse"] < 1e-2
    # noise: nothing to learn
    assert acc["noise"]["loo_r2"] < 0.5 and acc["noise"]["loo_rmse_normalized"] > 0.7
    # (f2 = g (1 - sqrt(x0 / g)) is not asserted: its fitted correlation lengths make R
    # nearly singular here, and left-out points are predicted far off, brute force too)
    for a in acc.values():
        assert a["loo_r2"] == pytest.approx(1.0 - a["loo_rmse_normalized"] ** 2)
        assert 0.0 <= a["loo_coverage_95"] <= 1.0
    # RMSE in model units: the noise's scaler 10 is undone (values in [0, 1))
    F = np.array([e["G"] for e in driver.evaluations])[:, 0] + 0.9
    assert acc["noise"]["loo_rmse"] == pytest.approx(
        acc["noise"]["loo_rmse_normalized"] * np.std(F), rel=1e-9)
    # the models the driver fitted are untouched by the report (copies were refitted)
    X = np.array([e["x"] for e in driver.evaluations])
    assert driver.surrogates.models[0].posterior.Xn.shape[0] == len(X) - 2  # before validation
    state = json.loads((tmp_path / "ledger.checkpoint.json").read_text())
    assert state["final"] and state["surrogate_accuracy"] == acc  # JSON floats round-trip
    lines = [ln for ln in capsys.readouterr().out.splitlines() if "leave-one-out" in ln]
    assert len(lines) == 3 and lines[0].startswith("[MOBO] leave-one-out f1: R^2 ")
    assert f"n {n}" in lines[2]


@pytest.mark.parametrize("fail_region", [None, (0.3, 0.5)])
def test_the_success_model_is_reported_when_designs_failed(tmp_path, fail_region):
    # the paper's kernel alone ("auto" fits three): what is reported, not how well
    driver = MultiObjectiveBayesianDriver(n_initial=10, max_infill=4, batch_size=2, seed=3,
                                          n_validate=0, corr="matern52",
                                          ledger_file=str(tmp_path / "ledger.jsonl"))
    prob, _ = build_problem("zdt1", driver, fail_region=fail_region)
    prob.run_driver()
    acc = driver.surrogate_accuracy
    ok = np.array([e["success"] for e in driver.evaluations])
    if fail_region is None:
        assert ok.all() and list(acc) == ["f1", "f2"]
        assert acc["f1"]["loo_r2"] > 0.999
        return
    assert not ok.all()
    assert list(acc) == ["f1", "f2", "success"]
    # the objectives over the successful designs, the success indicator over all
    assert acc["f1"]["n"] == ok.sum() and acc["success"]["n"] == ok.size
    # failed designs enter the objectives' models at the worst value seen: f1 = x[0]
    # is no longer linear next to the failing region, and the report shows it
    assert 0.5 < acc["f1"]["loo_r2"] < 0.99
    # 0/1 indicator; the success model's left-out predictions are within [0, 1] on
    # average, not better than the mean of the indicator (two isolated failures)
    assert 0.0 < acc["success"]["loo_rmse"] < 1.0 and acc["success"]["loo_r2"] < 0.5
