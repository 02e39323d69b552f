"""Batches evaluated by a local process pool: same results as in process, one case file,
and a worker that dies costs one failed design, not the run."""

import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import openmdao.api as om
import pytest

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver, evaluators, infill
from uas_codesign_mdao.drivers.ledger import read_ledger
from uas_codesign_mdao.drivers.problems import build_problem

# the paper's kernel alone (corr='auto' fits three): a test of bookkeeping, not of search
OPTIONS = dict(n_initial=8, max_infill=6, batch_size=3, seed=2, ref_point=(11.0, 11.0),
               n_validate=3, front_generations=20, corr="matern52")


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
    ledger = read_ledger(folder / "ledger.jsonl")
    assert sorted(ledger.done) == list(range(17)) and not ledger.in_flight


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
        np.testing.assert_array_equal(a.posterior.gamma, b.posterior.gamma)
    for a, b in zip(serial.evaluations, pooled.evaluations):
        np.testing.assert_array_equal(a["x"], b["x"])


def _pid_square(v):
    return os.getpid(), v * v


def _fail(v):
    raise ValueError(f"bad task {v}")


PARENT = os.getpid()
SCRIPT = pathlib.Path(__file__).with_name("dying_worker_script.py")


def test_pool_map_spreads_tasks_and_raises_their_errors():
    driver = MultiObjectiveBayesianDriver()
    prob, _ = build_problem("zdt1", driver)  # the workers' initializer needs the problem
    pool = evaluators.PoolEvaluator(driver, 2)
    try:
        out = pool.map(_pid_square, [(k,) for k in range(6)])
        assert [v for _, v in out] == [0, 1, 4, 9, 16, 25]
        assert PARENT not in {pid for pid, _ in out}  # done by the workers
        with pytest.raises(ValueError, match="bad task 1"):
            pool.map(_fail, [(1,), (2,)])
    finally:
        pool.close()
        del prob


def _in_own_process(mode, tmp_path):
    """Run dying_worker_script.py (workers that die are forked apart from pytest)."""
    proc = subprocess.run([sys.executable, str(SCRIPT), mode, str(tmp_path)],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, f"exit {proc.returncode}: {proc.stderr[-3000:]}"
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_a_dying_pool_worker_leaves_its_pure_tasks_to_this_process(tmp_path):
    out = _in_own_process("map", tmp_path)
    assert out["died"] == [[True, 3], [True, 4]]  # done in the script's own process
    assert out["after"] == [[False, 4], [False, 9]]  # a fresh pool afterwards


def test_a_dying_worker_fails_its_design_and_the_run_goes_on(tmp_path):
    out = _in_own_process("run", tmp_path)
    evaluations = out["evaluations"]
    failed = [e for e in evaluations if not e["success"]]
    assert [e["index"] for e in failed] == [3]
    assert "worker process evaluating this design died" in failed[0]["msg"]
    assert len(evaluations) == 10
    assert out["cases"] == 9  # the dead one has no case


def test_workers_must_be_positive(tmp_path):
    with pytest.raises(ValueError, match=r"workers"):
        MultiObjectiveBayesianDriver(workers=0)
