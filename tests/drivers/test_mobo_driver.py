"""The MOBO driver on analytic problems: budgets, constraints, failures, recording."""

import json
import pathlib

import numpy as np
import openmdao.api as om
import pytest

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.problems import (
    PROBLEMS,
    build_problem,
    evaluate,
    true_hypervolume,
)

#: for the tests of bookkeeping (records, resume, seeds, batches), not of search quality:
#: the paper's kernel alone, which the co-design uses, instead of the default "auto",
#: which fits three kernels per response (twice the run time; the search tests and
#: test_kernel_choice.py keep "auto")
ONE_KERNEL = dict(corr="matern52")


def _driver(tmp_path, **options):
    options.setdefault("ledger_file", str(tmp_path / "ledger.jsonl"))
    return MultiObjectiveBayesianDriver(**options)


def _sweep_hv(F, ref):
    """Independent 2-D hypervolume (minimization): the staircase under the sorted points."""
    F = F[np.all(F < ref, axis=1)]
    F = F[np.lexsort((F[:, 1], F[:, 0]))]
    hv, best = 0.0, ref[1]
    for (a, b), a_next in zip(F, np.append(F[1:, 0], ref[0])):
        best = min(best, b)
        hv += (a_next - a) * (ref[1] - best)
    return hv


@pytest.mark.parametrize("name, infill", [("zdt1", 20), ("branin_currin", 50)])
def test_reaches_98_percent_of_the_true_front_hypervolume(tmp_path, name, infill):
    dim, ref, _ = PROBLEMS[name]
    # batches of 2 (Kriging believer): half the surrogate fits and acquisitions of q = 1
    # (docs/departures.md: q = 2 loses <= 0.1 %). A fifth and a half of the benchmark's 100
    # infills (measured, seed 0: 0.9998 after 20 on ZDT1, 0.9883 after 50 on
    # Branin-Currin; 1.0000 and 0.9947 after 100)
    driver = _driver(tmp_path, max_infill=infill, batch_size=2, seed=0, ref_point=ref,
                     n_validate=0)
    prob, comp = build_problem(name, driver)
    assert prob.run_driver().success
    assert len(driver.evaluations) == comp.evaluations == 11 * dim - 5 + infill
    F = np.column_stack([driver.pareto["F"]["f1"], driver.pareto["F"]["f2"]])
    ratio = _sweep_hv(F, np.array(ref)) / true_hypervolume(name)
    assert ratio >= 0.98, ratio
    # the history is the hypervolume of everything evaluated so far, after the DoE and
    # each batch of two infills: recomputed here from the objectives of the designs (the
    # model's formula at x, not the driver's records) with the independent sweep
    X = np.array([driver.layout.to_physical(e["x"]) for e in driver.evaluations])
    F_all = np.array([evaluate(name, x) for x in X])
    n_doe = 11 * dim - 5
    expected = [_sweep_hv(F_all[:n_doe + k], np.array(ref)) for k in range(0, infill + 1, 2)]
    expected.append(expected[-1])  # after the validation phase (no designs here)
    np.testing.assert_allclose(driver.hv_history, expected, rtol=1e-12, atol=0)
    phases = [e["phase"] for e in driver.evaluations]
    assert phases.count("doe") == 11 * dim - 5 and phases.count("infill") == infill


def test_constrained_srn_reports_only_feasible_designs_and_validates_the_front(tmp_path):
    driver = _driver(tmp_path, max_infill=15, seed=1, n_validate=4)
    prob, _ = build_problem("srn", driver)
    assert prob.run_driver().success
    x = driver.pareto["X"]["x"]
    assert len(x) >= 3
    assert np.all(x[:, 0] ** 2 + x[:, 1] ** 2 <= 225.0 + 1e-9)
    assert np.all(x[:, 0] - 3 * x[:, 1] + 10.0 <= 1e-9)
    # derived reference point: the feasible DoE designs' worst plus 10 % of their range,
    # recomputed from the designs with SRN's own formulas
    X = np.array([driver.layout.to_physical(e["x"]) for e in driver.evaluations
                  if e["phase"] == "doe"])
    feasible = (X[:, 0] ** 2 + X[:, 1] ** 2 <= 225.0) & (X[:, 0] - 3 * X[:, 1] + 10.0 <= 0)
    assert 0 < feasible.sum() < len(X)
    F = np.array([evaluate("srn", x) for x in X[feasible]])
    expected = F.max(axis=0) + 0.1 * (F.max(axis=0) - F.min(axis=0))
    np.testing.assert_allclose(driver.ref_point, expected, rtol=1e-12)
    assert driver.hv_history[0] == pytest.approx(_sweep_hv(F, expected), rel=1e-12)
    v = driver.validated_front
    assert len(v["index"]) == 4 and v["X"]["x"].shape == (4, 2)
    assert [driver.evaluations[i]["phase"] for i in v["index"]] == ["validation"] * 4
    # the predicted front is predicted feasible and close to the true one (x1 = -2.5)
    assert np.median(np.abs(driver.predicted_front["X"]["x"][:, 0] + 2.5)) < 1.5
    assert np.sum(v["feasible"]) >= 2


def test_failed_evaluations_are_recorded_and_avoided(tmp_path):
    driver = _driver(tmp_path, max_infill=12, seed=2, ref_point=(11.0, 11.0), n_validate=0,
                     **ONE_KERNEL)
    prob, _ = build_problem("zdt1", driver, fail_region=(0.6, 1.0))
    recorder = om.SqliteRecorder(str(tmp_path / "cases.sql"))
    driver.add_recorder(recorder)
    prob.setup()
    assert prob.run_driver().success
    failed = [e for e in driver.evaluations if not e["success"]]
    assert failed and all("failing region" in e["msg"] for e in failed)
    assert all(np.all(np.isnan(e["F"])) for e in failed)
    infill = [e for e in driver.evaluations if e["phase"] == "infill"]
    # the success model steers the infill away from the failing region
    assert sum(not e["success"] for e in infill) <= 3
    assert np.all(driver.pareto["X"]["x"][:, 0] < 0.6)
    prob.cleanup()
    cases = om.CaseReader(str(tmp_path / "cases.sql")).get_cases("driver")
    assert len(cases) == len(driver.evaluations)
    assert [bool(c.success) for c in cases] == [e["success"] for e in driver.evaluations]
    assert all("failing region" in c.msg for c in cases if not c.success)


def test_recorder_round_trip_and_case_names(tmp_path):
    driver = _driver(tmp_path, max_infill=3, seed=3, n_initial=6, ref_point=(11.0, 11.0),
                     n_validate=2, **ONE_KERNEL)
    prob, _ = build_problem("zdt1", driver)
    driver.add_recorder(om.SqliteRecorder(str(tmp_path / "cases.sql")))
    driver.recording_options["includes"] = ["*"]
    prob.setup()
    prob.run_driver()
    prob.cleanup()
    reader = om.CaseReader(str(tmp_path / "cases.sql"))
    names = reader.list_cases("driver", out_stream=None)
    assert len(names) == 6 + 3 + 2
    assert sum("_doe" in n for n in names) == 6 and sum("_infill" in n for n in names) == 3
    assert sum("_validation" in n for n in names) == 2
    for case, entry in zip(reader.get_cases("driver"), driver.evaluations):
        x = driver.layout.to_physical(entry["x"])
        np.testing.assert_allclose(case.get_design_vars()["x"], x, rtol=1e-12)
        np.testing.assert_allclose([case["f1"][0], case["f2"][0]], entry["F"], rtol=1e-12)
    ledger = [json.loads(line) for line in (tmp_path / "ledger.jsonl").read_text().splitlines()]
    assert ledger[0]["event"] == "header"
    # one start and one done record per evaluation, the start first (a batch's starts
    # are all written before its designs run)
    events = [(r["index"], r["event"]) for r in ledger[1:]]
    assert sorted(events) == sorted([(i, e) for i in range(11) for e in ("start", "done")])
    assert all(events.index((i, "start")) < events.index((i, "done")) for i in range(11))
    checkpoint = json.loads((tmp_path / "ledger.checkpoint.json").read_text())
    assert checkpoint["final"] and checkpoint["evaluations"] == 11


def test_same_seed_same_run_different_seed_different_run(tmp_path):
    def run(seed, sub):
        (tmp_path / sub).mkdir()
        d = MultiObjectiveBayesianDriver(max_infill=3, seed=seed, n_initial=8, n_validate=0,
                                         ref_point=(11.0, 11.0), **ONE_KERNEL,
                                         ledger_file=str(tmp_path / sub / "l.jsonl"))
        prob, _ = build_problem("zdt1", d)
        prob.run_driver()
        return np.array([e["x"] for e in d.evaluations])

    a, b, c = run(4, "a"), run(4, "b"), run(5, "c")
    np.testing.assert_array_equal(a, b)
    assert not np.allclose(a, c)


def test_batches_propose_distinct_designs(tmp_path):
    driver = _driver(tmp_path, max_infill=7, batch_size=3, seed=6, n_initial=8, n_validate=0,
                     ref_point=(11.0, 11.0), **ONE_KERNEL)
    prob, comp = build_problem("zdt1", driver)
    prob.run_driver()
    infill = [e for e in driver.evaluations if e["phase"] == "infill"]
    assert len(infill) == 7 == comp.evaluations - 8
    X = np.array([e["x"] for e in infill])
    gaps = np.linalg.norm(X[:, None] - X[None], axis=2) + np.eye(7)
    assert gaps.min() > 1e-6
    assert len(driver.timing) == 1 + 3 + 1  # DoE, three batches (3, 3, 1), validation


def _problem(tmp_path, **kwargs):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", om.ExecComp(["f1 = x**2", "f2 = (x - 2)**2", "h = x"]),
                             promotes=["*"])
    kwargs.setdefault("dv", dict(lower=-1.0, upper=3.0))
    prob.model.add_design_var("x", **kwargs["dv"])
    for name in kwargs.get("objectives", ["f1", "f2"]):
        prob.model.add_objective(name)
    if "constraint" in kwargs:
        prob.model.add_constraint("h", **kwargs["constraint"])
    prob.driver = _driver(tmp_path, **kwargs.get("options", {}))
    prob.setup()
    return prob


@pytest.mark.parametrize("kwargs, message", [
    (dict(dv=dict(lower=-1.0)), r"design variable 'x' needs finite lower and upper bounds"),
    (dict(objectives=["f1"]), r"needs two or more objectives"),
    (dict(constraint=dict(equals=1.0)), r"equality constraint|does not support equality"),
    (dict(options=dict(max_infill=0)), r"max_infill \(the infill budget\) must be >= 1"),
    (dict(options=dict(doe_points=np.zeros((0, 1)))), r"doe_points must hold at least 2 designs"),
    (dict(options=dict(ref_point=[1.0, 2.0, 3.0])), r"ref_point needs 2 finite values"),
    (dict(options=dict(n_initial=2)), r"linear Kriging trend in 1 dimensions needs at least 3"),
    (dict(options=dict(doe_points=[[5.0], [0.0]])), r"doe_points lie outside"),
])
def test_clear_errors(tmp_path, kwargs, message):
    # raised at final_setup, before anything runs (and again by run_driver)
    prob = _problem(tmp_path, **kwargs)
    with pytest.raises((ValueError, RuntimeError), match=message):
        prob.final_setup()
    with pytest.raises((ValueError, RuntimeError), match=message):
        prob.run_driver()


@pytest.mark.parametrize("seed, message", [
    (-1, r"Value \(-1\) of option 'seed' is less than minimum allowed value of 0"),
    (2**32, r"option 'seed' exceeds maximum allowed value of 4294967295"),
    (1.5, r"Value \(1.5\) of option 'seed' has type 'float'"),
])
def test_a_bad_seed_names_the_option(seed, message):
    with pytest.raises((ValueError, TypeError), match=message):
        MultiObjectiveBayesianDriver(seed=seed)


def test_a_ref_point_no_doe_design_dominates_is_named_after_the_doe(tmp_path):
    from openmdao.utils.om_warnings import DriverWarning

    # ZDT1: f1 in [0, 1], f2 >= 1 - sqrt(f1) > 0.8 there; nothing beats (0.01, 0.01)
    driver = _driver(tmp_path, max_infill=1, n_initial=6, n_validate=0,
                     ref_point=(0.01, 0.01), **ONE_KERNEL)
    prob, _ = build_problem("zdt1", driver)
    with pytest.warns(DriverWarning, match=r"no feasible DoE design dominates ref_point "
                                           r"\[0.01, 0.01\] \(model units\)"):
        prob.run_driver()
    assert driver.hv_history[0] == 0.0  # and the run went on


def test_user_doe_points_replace_the_lhs(tmp_path):
    prob = _problem(tmp_path, options=dict(doe_points={"x": [[-1.0], [0.5], [3.0]]},
                                           max_infill=2, n_validate=0))
    prob.run_driver()
    doe = [prob.driver.layout.to_physical(e["x"])[0] for e in prob.driver.evaluations[:3]]
    np.testing.assert_allclose(doe, [-1.0, 0.5, 3.0])
    # x = -1 (f = 1, 9) is dominated by x = 0.5 (0.25, 2.25); x = 3 (9, 1) by any x in
    # (1, 3) the infill finds
    front = prob.driver.pareto["X"]["x"].ravel()
    assert 0.5 in front and -1.0 not in front
    assert len(front) >= 2


def test_killed_run_resumes_without_repeating_evaluations(tmp_path):
    import subprocess
    import sys

    script = str(pathlib.Path(__file__).with_name("resume_script.py"))

    def run(*args):
        return subprocess.run([sys.executable, script, *args], capture_output=True, text=True,
                              timeout=600)

    whole = run(str(tmp_path / "whole.jsonl"), str(tmp_path / "whole.json"))
    assert whole.returncode == 0, whole.stderr[-2000:]
    killed = run(str(tmp_path / "crash.jsonl"), str(tmp_path / "never.json"), "--kill-at", "11")
    assert killed.returncode == -9  # SIGKILL in the middle of evaluation 11 (an infill)
    resumed = run(str(tmp_path / "crash.jsonl"), str(tmp_path / "resumed.json"), "--resume")
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    a = json.loads((tmp_path / "whole.json").read_text())
    b = json.loads((tmp_path / "resumed.json").read_text())
    budget = 8 + 6 + 2
    assert len(b["x"]) == budget and b["resumed"] == 10
    # the resumed process evaluated the design in flight and the rest, nothing else
    assert b["model_evaluations"] == budget - 10
    records = [json.loads(line) for line in (tmp_path / "crash.jsonl").read_text().splitlines()]
    done = [r["index"] for r in records if r["event"] == "done"]
    assert sorted(done) == list(range(budget))
    np.testing.assert_allclose(b["x"], a["x"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(b["front"], a["front"], rtol=0, atol=1e-12)


def test_restart_from_a_different_problem_is_refused(tmp_path):
    first = _driver(tmp_path, max_infill=1, n_initial=6, n_validate=0, ref_point=(11.0, 11.0),
                    **ONE_KERNEL)
    prob, _ = build_problem("zdt1", first)
    prob.run_driver()
    other = MultiObjectiveBayesianDriver(max_infill=2, n_initial=6, n_validate=0,
                                         ref_point=(11.0, 11.0), **ONE_KERNEL,
                                         restart_from=str(tmp_path / "ledger.jsonl"))
    prob, _ = build_problem("zdt1", other)
    with pytest.raises(RuntimeError, match=r"different problem or settings \(differs in: "
                                           r"max_infill\)"):
        prob.run_driver()


def test_duplicate_and_near_duplicate_doe_designs_are_named_and_the_run_completes(tmp_path):
    rng = np.random.default_rng(8)
    doe = rng.random((12, 4))
    doe[5] = doe[2] + 1e-12  # near-duplicate
    doe[7] = doe[3]  # exact duplicate
    driver = _driver(tmp_path, doe_points=doe, max_infill=4, batch_size=2, seed=8,
                     ref_point=(11.0, 11.0), n_validate=2, front_generations=20, **ONE_KERNEL)
    with pytest.warns(UserWarning, match=r"doe_points rows 2 and 5, 3 and 7 are the same "
                                         r"design"):
        prob, _ = build_problem("zdt1", driver)
        assert prob.run_driver().success
    assert len(driver.evaluations) == 12 + 4 + 2 and all(e["success"] for e in driver.evaluations)
    F = np.array([e["F"] for e in driver.evaluations])
    np.testing.assert_array_equal(F[7], F[3])
    np.testing.assert_allclose(F[5], F[2], rtol=1e-10)
    # the surrogates, fitted to all the data, interpolate at both copies
    X = np.array([e["x"] for e in driver.evaluations])
    for j, model in enumerate(driver.surrogates.models):
        mean, sd = model.predict(X[[2, 3, 5, 7]])
        np.testing.assert_allclose(mean, F[[2, 3, 5, 7], j], rtol=1e-6, atol=1e-6)
    # no design evaluated twice by the infill or the validation
    gaps = np.linalg.norm(X[12:, None] - X[None], axis=2)
    gaps[np.arange(6), np.arange(12, 18)] = np.inf
    assert gaps.min() > 1e-9
