"""Which exceptions are failed designs: om.AnalysisError, the driver's failure_exceptions and
non-finite outputs. Anything else (a programming error) stops the run with its traceback, in
process and from a pool worker, and the ledger then resumes once the code is fixed."""

import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

from tests.conftest import mpi_launcher
from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.evaluators import RemoteTraceback
from uas_codesign_mdao.drivers.problems import AnalyticComp, build_problem

# the paper's kernel alone (corr='auto' fits three): a test of bookkeeping, not of search
OPTIONS = dict(n_initial=8, max_infill=6, batch_size=2, seed=9, ref_point=(11.0, 11.0),
               n_validate=2, front_generations=20, corr="matern52")
BAD = 10  # the evaluation the bug hits: the first design of the second infill batch


def _run(ledger, workers=1, **options):
    driver = MultiObjectiveBayesianDriver(**{**OPTIONS, **options}, workers=workers)
    if "restart_from" not in options:
        driver.options["ledger_file"] = str(ledger)
    prob, comp = build_problem("zdt1", driver)
    prob.run_driver()
    return driver, comp


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    driver, _ = _run(tmp_path_factory.mktemp("reference") / "ledger.jsonl")
    return driver


def _records(path):
    return [json.loads(ln) for ln in path.read_text().splitlines()]


@pytest.mark.parametrize("workers", [1, 2])
def test_a_programming_error_stops_the_run_and_the_fixed_code_resumes_it(
        tmp_path, monkeypatch, reference, workers):
    bad_x = reference.layout.to_physical(reference.evaluations[BAD]["x"])
    compute = AnalyticComp.compute

    def buggy(self, inputs, outputs):
        if np.array_equal(inputs["x"], bad_x):  # a bug on one design: a wrong name
            return compute(self, inputs["missing"], outputs)
        compute(self, inputs, outputs)

    monkeypatch.setattr(AnalyticComp, "compute", buggy)
    ledger = tmp_path / "ledger.jsonl"
    with pytest.raises(KeyError, match="missing") as info:
        _run(ledger, workers)
    notes = "\n".join(info.value.__notes__)
    assert f"raised evaluating design {BAD} (MultiObjectiveBayesian_infill)" in notes
    assert f"restart_from={str(ledger)!r} continues the run" in notes
    if workers > 1:  # the worker's traceback, as the cause
        assert isinstance(info.value.__cause__, RemoteTraceback)
        assert 'in buggy\n    return compute(self, inputs["missing"], outputs)' in (
            info.value.__cause__.text)
    records = _records(ledger)
    started = {r["index"] for r in records if r["event"] == "start"}
    done = {r["index"] for r in records if r["event"] == "done"}
    # nothing after the batch started, nothing finished twice; the bad design in flight
    assert started == set(range(BAD + 2))
    assert BAD not in done and set(range(BAD)) <= done
    # in the pool the batch's other design finished alongside and was kept
    assert (BAD + 1 in done) == (workers > 1)
    assert all(r["success"] for r in records if r["event"] == "done")

    monkeypatch.setattr(AnalyticComp, "compute", compute)  # the fix
    resumed, comp = _run(ledger, workers, restart_from=str(ledger))
    assert sum(e["resumed"] for e in resumed.evaluations) == len(done)
    if workers == 1:
        assert comp.evaluations == 16 - len(done)
    assert len(resumed.evaluations) == len(reference.evaluations) == 16
    for a, b in zip(resumed.evaluations, reference.evaluations):
        np.testing.assert_array_equal(a["x"], b["x"])
        np.testing.assert_array_equal(a["F"], b["F"])
    np.testing.assert_array_equal(resumed.pareto["index"], reference.pareto["index"])
    assert sorted(r["index"] for r in _records(ledger) if r["event"] == "done") == list(
        range(16))


class SolverDiverged(Exception):
    """A named numerical failure of the user's own code."""


@pytest.mark.parametrize("workers", [1, 2])
def test_named_failure_classes_are_failed_designs_and_the_run_goes_on(
        tmp_path, monkeypatch, workers):
    compute = AnalyticComp.compute

    def diverging(self, inputs, outputs):
        if inputs["x"][0] > 0.8:
            raise SolverDiverged(f"no convergence at x0 = {inputs['x'][0]:.3f}")
        compute(self, inputs, outputs)

    monkeypatch.setattr(AnalyticComp, "compute", diverging)
    driver, _ = _run(tmp_path / "ledger.jsonl", workers, failure_exceptions=(SolverDiverged,))
    x0 = np.array([driver.layout.to_physical(e["x"])[0] for e in driver.evaluations])
    ok = np.array([e["success"] for e in driver.evaluations])
    assert np.any(x0 > 0.8)
    np.testing.assert_array_equal(ok, x0 <= 0.8)
    for e in driver.evaluations:
        if not e["success"]:
            assert e["msg"].startswith("SolverDiverged: ") and "no convergence" in e["msg"]
    # without naming it, the same exception stops the run at the first such design
    with pytest.raises(SolverDiverged):
        _run(tmp_path / "other.jsonl", workers)


def test_failure_exceptions_must_be_exception_classes(tmp_path):
    with pytest.raises(ValueError, match=r"failure_exceptions must hold exception classes"):
        _run(tmp_path / "l.jsonl", failure_exceptions=("ValueError",))


@pytest.mark.requires("mpi", "petsc")
def test_under_mpi_an_error_on_one_colour_stops_every_rank_and_the_fix_resumes(
        tmp_path, reference):
    # colour 0 evaluates design 10, colour 1 design 11 of the same batch
    bad_x = reference.layout.to_physical(reference.evaluations[BAD]["x"]).tolist()
    script = str(pathlib.Path(__file__).with_name("mpi_error_script.py"))
    env = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
           "OMPI_MCA_rmaps_base_oversubscribe": "1",
           "PRTE_MCA_rmaps_default_mapping_policy": ":oversubscribe"}

    def mpirun(*args):
        proc = subprocess.run([mpi_launcher(), "-n", "2", sys.executable, script,
                               str(tmp_path), json.dumps(bad_x), *args], env=env,
                              capture_output=True, text=True, timeout=600)
        assert proc.returncode == 0, proc.stderr[-3000:]

    mpirun()
    for rank in (0, 1):  # the same error on both ranks, the colour-0 traceback as cause
        stopped = json.loads((tmp_path / f"stopped_{rank}.json").read_text())
        assert stopped["type"] == "KeyError"
        assert any(f"raised evaluating design {BAD}" in n for n in stopped["notes"])
        assert "(on MPI rank 0)" in stopped["cause"] and 'inputs["missing"]' in stopped["cause"]
    records = _records(tmp_path / "ledger.jsonl")
    done = {r["index"] for r in records if r["event"] == "done"}
    assert done == set(range(BAD)) | {BAD + 1}  # the other colour's design was kept
    mpirun("--resume")
    resumed = json.loads((tmp_path / "resumed_0.json").read_text())
    assert resumed["resumed"] == BAD + 1
    np.testing.assert_array_equal(resumed["x"], [e["x"] for e in reference.evaluations])
    np.testing.assert_array_equal(resumed["F"], [e["F"] for e in reference.evaluations])
