"""``corr="auto"``: each response's Matern kernel chosen by the leave-one-out likelihood."""

import json
import pickle

import numpy as np
import pytest
from scipy.stats import norm

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.infill import Surrogates
from uas_codesign_mdao.drivers.ledger import read_ledger
from uas_codesign_mdao.drivers.problems import build_problem
from uas_codesign_mdao.drivers.surrogate import AUTO_KERNELS, KrigingSurrogate, loo_log_density


class _Serial:
    """The driver's evaluator interface in this process, ``processes`` parts per fit;
    each task gets copies, as a worker process gets its pickled arguments."""

    def __init__(self, processes=1):
        self.processes = processes

    def map(self, fn, tasks):
        return [fn(*pickle.loads(pickle.dumps(task))) for task in tasks]


def _responses(n=40, seed=1):
    """A smooth response and a rough one: an Ornstein-Uhlenbeck path (a Matern 1/2
    sample, continuous but nowhere differentiable) on the same designs."""
    rng = np.random.default_rng(seed)
    X = np.sort(rng.random((n, 1)), axis=0)
    smooth = np.sin(4.0 * X[:, 0])
    K = np.exp(-np.abs(X - X.T) / 0.2)
    rough = np.linalg.cholesky(K + 1e-10 * np.eye(n)) @ rng.standard_normal(n)
    return X, np.column_stack([smooth, rough])


def _fitted(corr, X, F, processes=1):
    surrogates = Surrogates(F.shape[1], 5, "Cobyla", "linear", corr, 0, 5, 25)
    surrogates.fit(X, F, np.zeros((len(X), 0)), np.ones(len(X), bool), 0, _Serial(processes))
    return surrogates


def test_loo_log_density_is_the_sum_of_the_left_out_gaussian_log_densities():
    X, F = _responses()
    model = KrigingSurrogate(n_start=1, seed=0).fit(X, F[:, 0])
    mean, sd = model.leave_one_out()
    assert loo_log_density(model, F[:, 0]) == pytest.approx(
        np.sum(norm.logpdf(F[:, 0], mean, sd)), rel=1e-12)


def test_auto_keeps_the_kernel_of_higher_leave_one_out_likelihood_per_response():
    X, F = _responses()
    auto = _fitted("auto", X, F)
    alone = {k: _fitted(k, X, F) for k in AUTO_KERNELS}
    scores = {k: [loo_log_density(m, F[:, j]) for j, m in enumerate(s.models)]
              for k, s in alone.items()}
    # the smooth response is better predicted by Matern 5/2, the rough path by 3/2
    assert scores["matern52"][0] > scores["matern32"][0] + 10
    assert scores["matern32"][1] > scores["matern52"][1] + 1
    assert auto.kernels_in_use()[:2] == ["matern52", "matern32"]
    # and the kept models are the single-kernel fits, bitwise
    for j, kernel in enumerate(["matern52", "matern32"]):
        np.testing.assert_array_equal(auto.models[j].theta, alone[kernel].models[j].theta)
        U = np.linspace(0, 1, 7)[:, None]
        for a, b in zip(auto.models[j].predict(U), alone[kernel].models[j].predict(U)):
            np.testing.assert_array_equal(a, b)


def test_auto_gives_the_same_models_whatever_the_number_of_processes():
    X, F = _responses()
    one, two = _fitted("auto", X, F, 1), _fitted("auto", X, F, 2)
    assert one.kernels_in_use() == two.kernels_in_use()
    for a, b in zip(one.models, two.models):
        np.testing.assert_array_equal(a.theta, b.theta)


def test_a_driver_run_with_auto_records_each_responses_kernel(tmp_path):
    driver = MultiObjectiveBayesianDriver(max_infill=2, seed=0, n_validate=0, corr="auto",
                                          ref_point=(250.0, 0.0),
                                          ledger_file=str(tmp_path / "ledger.jsonl"))
    prob, _ = build_problem("srn", driver)
    prob.run_driver()
    checkpoint = json.loads((tmp_path / "ledger.checkpoint.json").read_text())
    assert len(checkpoint["corr"]) == 5  # two objectives, two constraints, success
    assert set(checkpoint["corr"]) <= set(AUTO_KERNELS)
    signature = read_ledger(tmp_path / "ledger.jsonl").signature
    assert "auto" in json.dumps(signature)  # a ledger of matern52 runs is not resumed


def test_too_few_points_to_leave_one_out_keep_the_first_kernel():
    # a linear trend in one dimension has two coefficients: three points fit it, but
    # leaving one out would leave the trend exactly determined
    X = np.array([[0.1], [0.5], [0.9]])
    F = np.column_stack([np.sin(3.0 * X[:, 0]), np.cos(3.0 * X[:, 0])])
    with pytest.raises(ValueError, match="leave-one-out needs more than 3 points"):
        _fitted("matern32", X, F).models[0].leave_one_out()
    assert _fitted("auto", X, F).kernels_in_use() == ["matern52"] * 3
