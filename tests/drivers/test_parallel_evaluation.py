"""Batches evaluated by a local process pool: same results as in process, one case file,
and a worker that dies costs one failed design, not the run."""

import json
import os
import signal

import numpy as np
import openmdao.api as om
import pytest

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver, evaluators, infill
from uas_codesign_mdao.drivers.problems import AnalyticComp, build_problem

OPTIONS = dict(n_initial=8, max_infill=6, batch_size=3, seed=2, ref_point=(11.0, 11.0),
               n_validate=3, front_generations=20)


def _run(tmp_path, sub, problem="zdt1", **options):
    folder = tmp_path / sub
    folder.mkdir()
    driver = MultiObjectiveBayesianDriver(**{**OPTIONS, **options},
                                          ledger_file=str(folder / "ledger.jsonl"))
    prob, comp = build_problem(problem, driver)
    driver.add_recorder(om.SqliteRecorder(str(folder / "cases.sql")))
    prob.setup()
    prob.run_driver()
    prob.cleanup()
    return driver, comp, folder


def test_pool_gives_the_in_process_results_and_records_every_case(tmp_path):
    serial, serial_comp, _ = _run(tmp_path, "serial", workers=1)
    pooled, pooled_comp, folder = _run(tmp_path, "pool", workers=2)
    assert serial_comp.evaluations == 8 + 6 + 3
    assert pooled_comp.evaluations == 0  # the parent evaluated nothing itself
    for a, b in zip(serial.evaluations, pooled.evaluations):
        np.testing.assert_array_equal(a["x"], b["x"])
        np.testing.assert_array_equal(a["F"], b["F"])
    np.testing.assert_array_equal(serial.pareto["index"], pooled.pareto["index"])
    # the parent recorded the workers' cases: values of the right design, in one file
    reader = om.CaseReader(str(folder / "cases.sql"))
    cases = reader.get_cases("driver")
    assert len(cases) == 17
    by_x = {tuple(np.round(pooled.layout.to_physical(e["x"]), 12)): e for e in pooled.evaluations}
    for case in cases:
        entry = by_x[tuple(np.round(case.get_design_vars()["x"], 12))]
        np.testing.assert_allclose([case["f1"][0], case["f2"][0]], entry["F"], rtol=1e-12)
        assert case.success
    ledger = [json.loads(ln) for ln in (folder / "ledger.jsonl").read_text().splitlines()]
    done = [r["index"] for r in ledger if r["event"] == "done"]
    assert sorted(done) == list(range(17))


_FIT_LOG = []  # [path]: where _logged_fit writes the pid of the process fitting


def _logged_fit(model, X, y, full, part, parts):
    with open(_FIT_LOG[0], "a") as fh:  # from whichever process fits
        fh.write(f"{os.getpid()} {part} {parts}\n")
    return _FITTED(model, X, y, full, part, parts)


_FITTED = infill.fitted


def test_the_likelihood_fits_run_in_the_workers_and_give_the_in_process_models(
        tmp_path, monkeypatch):
    log = tmp_path / "fits.txt"
    _FIT_LOG[:] = [log]
    monkeypatch.setattr(infill, "fitted", _logged_fit)
    serial, _, _ = _run(tmp_path, "serial", workers=1, problem="branin_currin")
    in_process = [line.split() for line in log.read_text().splitlines()]
    log.unlink()
    pooled, _, _ = _run(tmp_path, "pool", workers=2, problem="branin_currin")
    in_pool = [line.split() for line in log.read_text().splitlines()]
    assert {pid for pid, _, _ in in_process} == {str(os.getpid())}
    assert {parts for _, _, parts in in_process} == {"1"}
    # in the pool: none in the parent, each surrogate's starts in two parts
    assert in_pool and str(os.getpid()) not in {pid for pid, _, _ in in_pool}
    assert {(part, parts) for _, part, parts in in_pool} == {("0", "2"), ("1", "2")}
    for a, b in zip(serial.surrogates.models, pooled.surrogates.models):
        np.testing.assert_array_equal(a.theta, b.theta)
        np.testing.assert_array_equal(a._gamma, b._gamma)
    for a, b in zip(serial.evaluations, pooled.evaluations):
        np.testing.assert_array_equal(a["x"], b["x"])


def _pid_square(v):
    return os.getpid(), v * v


def _fail(v):
    raise ValueError(f"bad task {v}")


def _die(v):
    if os.getpid() != PARENT:
        os.kill(os.getpid(), signal.SIGKILL)
    return os.getpid(), v


PARENT = os.getpid()


def test_pool_map_spreads_tasks_raises_their_errors_and_survives_a_dying_worker():
    driver = MultiObjectiveBayesianDriver()
    prob, _ = build_problem("zdt1", driver)  # the workers' initializer needs the problem
    pool = evaluators.PoolEvaluator(driver, 2)
    try:
        out = pool.map(_pid_square, [(k,) for k in range(6)])
        assert [v for _, v in out] == [0, 1, 4, 9, 16, 25]
        assert PARENT not in {pid for pid, _ in out}  # done by the workers
        with pytest.raises(ValueError, match="bad task 1"):
            pool.map(_fail, [(1,), (2,)])
        # a worker dies: the (pure) tasks are done in this process instead
        assert pool.map(_die, [(3,), (4,)]) == [(PARENT, 3), (PARENT, 4)]
        out = pool.map(_pid_square, [(2,), (3,)])  # a fresh pool afterwards
        assert [v for _, v in out] == [4, 9] and PARENT not in {pid for pid, _ in out}
    finally:
        pool.close()
        del prob


def test_a_dying_worker_fails_its_design_and_the_run_goes_on(tmp_path, monkeypatch):
    compute = AnalyticComp.compute
    test_process = os.getpid()

    def dying(self, inputs, outputs):
        if inputs["x"][0] < 0.02:  # this design kills the (worker) process evaluating it
            # never the test's own process: that would take the test runner down
            assert os.getpid() != test_process, "the parent evaluated a design itself"
            os.kill(os.getpid(), signal.SIGKILL)
        compute(self, inputs, outputs)

    monkeypatch.setattr(AnalyticComp, "compute", dying)
    rng = np.random.default_rng(0)
    doe = rng.uniform(0.1, 1.0, (8, 4))
    doe[3, 0] = 0.01
    driver, _, folder = _run(tmp_path, "dying", workers=2, doe_points=doe, max_infill=2,
                             batch_size=2, n_validate=0)
    failed = [e for e in driver.evaluations if not e["success"]]
    assert [e["index"] for e in failed] == [3]
    assert "worker process evaluating this design died" in failed[0]["msg"]
    assert all(e["success"] for e in driver.evaluations if e["index"] != 3)
    assert len(driver.evaluations) == 10
    reader = om.CaseReader(str(folder / "cases.sql"))
    assert len(reader.list_cases("driver", out_stream=None)) == 9  # the dead one has no case


def test_workers_must_be_positive(tmp_path):
    with pytest.raises(ValueError, match=r"workers"):
        MultiObjectiveBayesianDriver(workers=0)
