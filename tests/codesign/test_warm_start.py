"""Warm starts across designs (issue 14): each design's trajectories start from the
optima of the nearest design finished before it was proposed; the results depend on the
seed alone (not on the workers, nor on a crash and resume), and a warm start that fails
falls back to the cold start."""

import json
import os
import shutil

import numpy as np
import openmdao.api as om
import pytest

from uas_codesign_mdao import study
from uas_codesign_mdao.codesign import trajectory_settings
from uas_codesign_mdao.components import TrajectoryComp
from uas_codesign_mdao.drivers.ledger import decode_value, encode_value

# small but real: coarse lattice, the paper's trajectory problem
SMALL = dict(n_initial=8, max_infill=4, n_validate=1, seed=3, lattice=(6, 16),
             progress=False, figures=False)
N = 8 + 4 + 1
#: the default design's coefficients (alpha_0, kDi and suction: the component's defaults,
#: the default design's too)
K_DEFAULT = dict(kL=0.518, kD=0.00191, k_l=0.126, k_m=0.0855, k_n=0.0061)


def _ledger(folder):
    return [json.loads(line) for line in (folder / "ledger.jsonl").read_text().splitlines()]


def _evaluations(folder):
    return json.loads((folder / "driver.json").read_text())["evaluations"]


def _iterations(folder):
    """IPOPT iterations of both trajectory solves per evaluation (the recorded cases)."""
    cases = om.CaseReader(str(folder / "cases.sql")).get_cases("driver")
    return [None if not c.success else
            sum(float(c[f"trajectories.{o}.iterations"][0])
                for o in ("efficiency", "effectiveness")) for c in cases]


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    folder = tmp_path_factory.mktemp("warm") / "serial"
    study.run(folder, workers=1, **SMALL)
    return folder


def _proposed_after(i):
    """How many evaluations had finished when design i was proposed."""
    if i < 8:  # the DoE in waves of 1, 1, 2 and 4 designs
        return {0: 0, 1: 1, 2: 2, 3: 2}.get(i, 4)
    return i if i == N - 1 else (i // 2) * 2  # infills in batches of 2, one validation


def test_warm_started_designs_converge_in_fewer_iterations_to_the_same_kind_of_optima(serial):
    ledger = _ledger(serial)
    starts = {r["index"]: r for r in ledger if r["event"] == "start"}
    evaluations = _evaluations(serial)
    x = {e["index"]: np.asarray(starts[e["index"]]["x"]) for e in evaluations}
    # each from the nearest successful design finished before it was proposed
    for i in range(N):
        done = [e["index"] for e in evaluations[:_proposed_after(i)] if e["success"]]
        nearest = min(done, key=lambda j: (np.linalg.norm(x[j] - x[i]), j)) if done else None
        assert starts[i]["warm_from"] == nearest, i
    assert starts[0]["warm_from"] is None
    its = _iterations(serial)
    cold = its[0]
    warm = [n for i, n in enumerate(its) if n is not None and i > 0]
    # cold: effectiveness from the Fourier guess, efficiency from its optimum (measured
    # 27 + 22 iterations); warm: about 20 in all
    assert cold > 40
    assert np.median(warm) < 0.6 * cold


def test_the_results_do_not_depend_on_the_workers(serial, tmp_path):
    study.run(tmp_path / "two", workers=2, **SMALL)
    for a, b in zip(_evaluations(serial), _evaluations(tmp_path / "two"), strict=True):
        np.testing.assert_array_equal(a["x"], b["x"])
        assert a["success"] == b["success"]
        np.testing.assert_array_equal(np.array(a["F"], float), np.array(b["F"], float))
    assert [r.get("warm_from") for r in _ledger(serial) if r["event"] == "start"] == \
        [r.get("warm_from") for r in _ledger(tmp_path / "two") if r["event"] == "start"]


def test_a_resume_starts_every_design_from_the_same_point(serial, tmp_path):
    folder = tmp_path / "crashed"
    shutil.copytree(serial, folder)
    # a crash with infill 9 in flight: its start record is there, its result is not
    keep = [line for line in (folder / "ledger.jsonl").read_text().splitlines()
            if json.loads(line).get("index", -1) <= 8 or json.loads(line)["event"] == "header"
            or (json.loads(line)["index"] == 9 and json.loads(line)["event"] == "start")]
    (folder / "ledger.jsonl").write_text("\n".join(keep) + "\n")
    (folder / "ledger.checkpoint.json").unlink()
    (folder / "driver.json").unlink()
    study.resume(folder, progress=False, figures=False, workers=2)
    for a, b in zip(_evaluations(serial), _evaluations(folder), strict=True):
        np.testing.assert_array_equal(a["x"], b["x"])
        np.testing.assert_array_equal(np.array(a["F"], float), np.array(b["F"], float))


def _trajectory_problem(objective):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("traj", TrajectoryComp(
        objective=objective, trajectory_options=trajectory_settings(objective)),
        promotes_inputs=["*"])
    prob.setup()
    for name, value in K_DEFAULT.items():
        prob.set_val(name, value)
    return prob


@pytest.mark.parametrize("objective", ["effectiveness", "efficiency"])
def test_a_warm_start_that_fails_falls_back_to_the_cold_start(objective, monkeypatch):
    prob = _trajectory_problem(objective)
    prob.run_model()
    cold = prob.get_val("traj.J_energy")[0], prob.get_val("traj.J_time")[0]
    cold_iterations = prob.model.traj.last_result.iterations
    optimum = prob.get_val("traj.optimum")
    opt = prob.model.traj.optimizer
    assert optimum["x"].shape == opt.nlp.lbx.shape
    # the working warm start: the same optimum in a handful of iterations
    prob.set_val("traj.initial_guess", optimum)
    prob.run_model()
    assert prob.model.traj.last_result.iterations <= 0.6 * cold_iterations
    assert prob.model.traj.last_result.guess_source.startswith("another design's optimum")
    assert prob.get_val("traj.J_energy")[0] == pytest.approx(cold[0], rel=1e-6)
    # injected: every warm-started solve fails
    solve = opt.solve

    def failing(k, initial_guess=None, **kwargs):
        result = solve(k, initial_guess, **kwargs)
        if initial_guess is not None:
            result.success, result.message = False, "injected failure"
        return result

    monkeypatch.setattr(opt, "solve", failing)
    opt.forget_solve()  # a real cold solve behind it
    prob.run_model()
    result = prob.model.traj.last_result
    assert result.success
    assert "after a failed warm start from another design's optimum: injected failure" in \
        result.guess_source
    assert (prob.get_val("traj.J_energy")[0], prob.get_val("traj.J_time")[0]) == \
        pytest.approx(cold, rel=1e-9)
    monkeypatch.undo()
    # a start that cannot be one (non-finite, another basis or mission): the cold start
    cold_source = "effectiveness optimum" if objective == "efficiency" else "fourier"
    for bad in (dict(optimum, x=np.full_like(optimum["x"], np.nan)),
                dict(optimum, num_basis=25), dict(optimum, x=optimum["x"][:-1]), "junk"):
        prob.set_val("traj.initial_guess", bad)
        opt.forget_solve()
        prob.run_model()
        assert prob.model.traj.last_result.guess_source.startswith(cold_source)
        assert prob.get_val("traj.J_energy")[0] == pytest.approx(cold[0], rel=1e-9)


def test_carried_values_round_trip_the_ledger_bit_for_bit():
    rng = np.random.default_rng(0)
    value = {"a": {"x": rng.random(1571), "lam": np.array([0.0, -0.0, 1e-300, np.nan, np.inf]),
                   "n": 13, "t": 14.25, "none": None},
             "b": [rng.random((13, 4)), "text", float("nan")]}
    back = decode_value(json.loads(json.dumps(encode_value(value))))
    np.testing.assert_array_equal(back["a"]["x"], value["a"]["x"])
    assert back["a"]["x"].dtype == np.float64
    assert back["a"]["lam"].tobytes() == value["a"]["lam"].tobytes()
    assert back["a"]["n"] == 13 and back["a"]["t"] == 14.25 and back["a"]["none"] is None
    assert back["b"][0].shape == (13, 4) and back["b"][1] == "text"
    assert np.isnan(back["b"][2])
    with pytest.raises(TypeError, match="cannot record a value of type object"):
        encode_value(object())


def test_the_default_worker_count_follows_the_affinity_mask(monkeypatch):
    from uas_codesign_mdao.execution import usable_cores
    from uas_codesign_mdao.spec import ExecutionSpec

    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 3, 5}, raising=False)
    assert usable_cores() == 3
    assert ExecutionSpec().for_study().workers == 3
    assert ExecutionSpec(workers=1).for_study().workers == 1
    seen = {}

    def build(spec, **kwargs):
        seen["workers"] = spec.execution.workers
        raise RuntimeError("stop here")

    monkeypatch.setattr(study.runner, "build_codesign_problem", build)
    with pytest.raises(RuntimeError, match="stop here"):
        study.run("never_made", progress=False, figures=False)
    assert seen["workers"] == 3


def test_a_warm_start_naming_no_variable_is_refused_before_any_evaluation(tmp_path):
    from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
    from uas_codesign_mdao.drivers.problems import build_problem

    for pairs, bad in (({"nope": "f1"}, "'nope'"), ({"x": "missing.out"}, "'missing.out'")):
        driver = MultiObjectiveBayesianDriver(n_initial=6, max_infill=1, warm_start=pairs,
                                              ledger_file=str(tmp_path / "l.jsonl"))
        prob, _ = build_problem("zdt1", driver=driver)
        with pytest.raises(ValueError, match=f"warm_start names {bad}, which is not a "
                                             "variable of the model"):
            prob.run_driver()
        assert not (tmp_path / "l.jsonl").exists()


def test_a_warm_start_setting_that_is_not_a_bool_is_refused_before_the_folder(tmp_path):
    with pytest.raises(ValueError, match=r"warm_start \(--cold-starts\) must be True or "
                                         r"False; got 'yes'"):
        study.run(tmp_path / "never", warm_start="yes", progress=False, figures=False)
    assert not (tmp_path / "never").exists()
