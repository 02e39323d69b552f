"""The ask/tell core: the driver's algorithm without OpenMDAO, bitwise the driver's."""

import numpy as np
import pytest

from uas_codesign_mdao.drivers.core import (
    AcquisitionSettings,
    AllDesignsFailedError,
    BayesianOptimizer,
    FrontSettings,
    MOBOSettings,
    SurrogateSettings,
)
from uas_codesign_mdao.drivers.doe import maximin_lhs

#: small but real: a batch of two, the believer, a refit, validations
SETTINGS = MOBOSettings(max_infill=6, batch_size=2, seed=1,
                        acquisition=AcquisitionSettings(ga_pop_size=20, ga_generations=10),
                        front=FrontSettings(pop_size=20, generations=20, n_validate=3))


def _zdt1(X):
    """ZDT1 on the unit cube (d = X.shape[1]): F (n, 2), no constraints, all succeed."""
    f1 = X[:, 0]
    g = 1.0 + 9.0 * np.mean(X[:, 1:], axis=1)
    F = np.column_stack([f1, g * (1.0 - np.sqrt(f1 / g))])
    return F, np.zeros((len(X), 0)), np.ones(len(X), bool)


def _run(opt, model, stop_after=None):
    asks = []
    while not opt.done and (stop_after is None or len(asks) < stop_after):
        ask = opt.ask()
        asks.append(ask)
        opt.tell(ask.X, *model(ask.X))
    return asks


def test_the_core_runs_the_drivers_algorithm_bitwise():
    """The same DoE and settings: the driver's evaluations are the core's asks."""
    from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
    from uas_codesign_mdao.drivers.problems import build_problem, evaluate

    driver = MultiObjectiveBayesianDriver(
        n_initial=8, max_infill=6, batch_size=2, seed=1, ga_pop_size=20, ga_generations=10,
        front_pop_size=20, front_generations=20, n_validate=3)
    prob, _ = build_problem("zdt1", driver)
    prob.setup()
    prob.run_driver()
    assert driver.core_settings() == SETTINGS  # the options, grouped
    layout = driver.layout
    opt = BayesianOptimizer(maximin_lhs(8, layout.dim, seed=1), 2, 0, SETTINGS)

    def model(U):
        # the driver's problem itself (ZDT1 on its bounds), through its layout
        F = np.array([evaluate("zdt1", x) for x in layout.to_physical(U)])
        return F, np.zeros((len(U), 0)), np.ones(len(U), bool)

    asks = _run(opt, model)
    X = np.vstack([a.X for a in asks])
    np.testing.assert_array_equal(X, np.array([e["x"] for e in driver.evaluations]))
    np.testing.assert_array_equal(opt.F, np.array([e["F"] for e in driver.evaluations]))
    assert [a.phase for a in asks] == ["doe"] + ["infill"] * 3 + ["validation"]
    assert [a.iteration for a in asks] == [0, 1, 2, 3, 4]
    np.testing.assert_array_equal(np.array(opt.hv_history) / layout.volume_scale(),
                                  driver.hv_history)


def test_asking_again_and_telling_the_record_rebuilds_the_run():
    """A run rebuilt from its told results (a resume) asks exactly what the first asked
    next: the state is the tells."""
    doe = maximin_lhs(8, 3, seed=0)
    first = BayesianOptimizer(doe, 2, 0, SETTINGS)
    record = [(a, _zdt1(a.X)) for a in _run(first, _zdt1, stop_after=3)]
    following = first.ask()
    again = BayesianOptimizer(doe, 2, 0, SETTINGS)
    for ask, told in record:
        np.testing.assert_array_equal(again.ask().X, ask.X)
        again.tell(ask.X, *told)
    np.testing.assert_array_equal(again.ask().X, following.X)


def test_the_core_finds_the_zdt1_front():
    """Analytic front f2 = 1 - sqrt(f1): the infills land on it."""
    opt = BayesianOptimizer(maximin_lhs(10, 3, seed=0), 2, 0,
                            MOBOSettings(max_infill=12, batch_size=2, seed=0))
    _run(opt, _zdt1)
    infill = opt.F[10:10 + 12]
    gap = infill[:, 1] - (1.0 - np.sqrt(infill[:, 0]))
    assert np.median(gap) < 0.05 and opt.hv_history[-1] > opt.hv_history[0]


def test_misuse_and_bad_settings_are_named():
    doe = maximin_lhs(6, 2, seed=0)
    opt = BayesianOptimizer(doe, 2, 0, MOBOSettings(max_infill=0))
    with pytest.raises(RuntimeError, match="nothing was asked"):
        opt.tell(doe, *_zdt1(doe))
    opt.ask()
    with pytest.raises(RuntimeError, match="tell the doe designs asked for"):
        opt.ask()
    with pytest.raises(ValueError, match=r"SurrogateSettings.corr must be one of .*got 'rbf'"):
        SurrogateSettings(corr="rbf")
    with pytest.raises(ValueError, match=r"MOBOSettings.batch_size must be int in \[1, "):
        MOBOSettings(batch_size=0)
    with pytest.raises(ValueError, match=r"AcquisitionSettings.front_sigma must be float"):
        AcquisitionSettings(front_sigma=2.0)
    with pytest.raises(ValueError, match="ref_point needs 2 values"):
        BayesianOptimizer(doe, 2, 0, ref_point=[1.0])


def test_a_doe_where_every_design_failed_stops_the_run():
    doe = maximin_lhs(6, 2, seed=0)
    opt = BayesianOptimizer(doe, 2, 1, MOBOSettings(max_infill=2))
    ask = opt.ask()
    with pytest.raises(AllDesignsFailedError, match="every one of the 6 DoE designs failed"):
        opt.tell(ask.X, np.full((6, 2), np.nan), np.full((6, 1), np.nan), np.zeros(6, bool))


def test_the_docs_example_runs_and_prints_what_it_says(capsys):
    """docs/mobo.md's ask/tell block, executed; its comment is its output."""
    import pathlib
    import re

    text = (pathlib.Path(__file__).parents[2] / "docs" / "mobo.md").read_text()
    section = text.split("## The algorithm without OpenMDAO", 1)[1].split("\n## ", 1)[0]
    code = re.search(r"```python\n(.*?)```", section, re.S)[1]
    exec(compile(code, "docs/mobo.md (ask/tell block)", "exec"), {})
    expected = re.search(r"print\(.*\)\s+# (.*)", code)[1]
    assert capsys.readouterr().out.strip() == expected
