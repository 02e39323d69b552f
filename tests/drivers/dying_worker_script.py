"""Subprocess for the dying-worker tests: worker processes forked by this process die.

Usage: python dying_worker_script.py map|run FOLDER

A process that forks workers which are then killed is run apart from the test runner:
the forked workers inherit every file descriptor of the process that forks them (under
pytest-xdist, its channel to the controller), and the test runner crashed twice in CI
while a worker of its own was being killed (not reproduced in 30 runs here). Prints one
JSON line with what the test checks.
"""

import json
import os
import signal
import sys

import numpy as np
import openmdao.api as om

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver, evaluators
from uas_codesign_mdao.drivers.problems import AnalyticComp, build_problem

PARENT = os.getpid()


def _pid_square(v):
    return os.getpid(), v * v


def _die(v):
    if os.getpid() != PARENT:
        os.kill(os.getpid(), signal.SIGKILL)
    return os.getpid(), v


def pool_map():
    """A dying worker's (pure) tasks are done in this process; a fresh pool after."""
    driver = MultiObjectiveBayesianDriver()
    prob, _ = build_problem("zdt1", driver)  # the workers' initializer needs the problem
    pool = evaluators.PoolEvaluator(driver, 2)
    try:
        died = pool.map(_die, [(3,), (4,)])
        after = pool.map(_pid_square, [(2,), (3,)])
    finally:
        pool.close()
    return {"died": [[pid == PARENT, v] for pid, v in died],
            "after": [[pid == PARENT, v] for pid, v in after]}


def dying_run(folder):
    """Design 3 of the DoE kills the worker evaluating it (SIGKILL)."""
    compute = AnalyticComp.compute

    def dying(self, inputs, outputs):
        if inputs["x"][0] < 0.02:
            # never this process itself: then the run could not go on
            assert os.getpid() != PARENT, "the parent evaluated a design itself"
            os.kill(os.getpid(), signal.SIGKILL)
        compute(self, inputs, outputs)

    AnalyticComp.compute = dying
    rng = np.random.default_rng(0)
    doe = rng.uniform(0.1, 1.0, (8, 4))
    doe[3, 0] = 0.01
    driver = MultiObjectiveBayesianDriver(
        n_initial=8, max_infill=2, batch_size=2, seed=2, ref_point=(11.0, 11.0),
        n_validate=0, front_generations=20, workers=2, doe_points=doe, corr="matern52",
        ledger_file=os.path.join(folder, "ledger.jsonl"))
    prob, _ = build_problem("zdt1", driver, setup=False)
    prob.driver.add_recorder(om.SqliteRecorder(os.path.join(folder, "cases.sql")))
    prob.setup()
    prob.run_driver()
    prob.cleanup()
    reader = om.CaseReader(os.path.join(folder, "cases.sql"))
    return {"evaluations": [{"index": e["index"], "success": bool(e["success"]),
                             "msg": e["msg"]} for e in driver.evaluations],
            "cases": len(reader.list_cases("driver", out_stream=None))}


if __name__ == "__main__":
    mode, folder = sys.argv[1], sys.argv[2]
    result = pool_map() if mode == "map" else dying_run(folder)
    print(json.dumps(result))
