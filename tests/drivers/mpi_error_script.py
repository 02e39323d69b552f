"""Run under ``mpirun -n 2`` by test_model_errors.py: a programming error on one design
stops an MPI run on every rank; the fixed code resumes it.

Usage: mpirun -n 2 python mpi_error_script.py OUT BAD_X_JSON [--resume]
"""

import json
import sys

import numpy as np
from openmdao.utils.mpi import MPI

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.problems import AnalyticComp, build_problem

out, bad_x, resume = sys.argv[1], np.array(json.loads(sys.argv[2])), "--resume" in sys.argv
rank = MPI.COMM_WORLD.rank
compute = AnalyticComp.compute


def buggy(self, inputs, outputs):
    if np.array_equal(inputs["x"], bad_x):  # a bug on one design: a wrong name
        return compute(self, inputs["missing"], outputs)
    compute(self, inputs, outputs)


# test_model_errors.OPTIONS
options = dict(n_initial=8, max_infill=6, batch_size=2, seed=9, ref_point=(11.0, 11.0),
               n_validate=2, front_generations=20, corr="matern52")
if resume:
    options["restart_from"] = f"{out}/ledger.jsonl"
else:
    AnalyticComp.compute = buggy
    options["ledger_file"] = f"{out}/ledger.jsonl"
driver = MultiObjectiveBayesianDriver(**options)
prob, _ = build_problem("zdt1", driver)
try:
    prob.run_driver()
    report = {"x": [e["x"].tolist() for e in driver.evaluations],
              "F": [e["F"].tolist() for e in driver.evaluations],
              "resumed": sum(e["resumed"] for e in driver.evaluations)}
except Exception as exc:  # noqa: BLE001 - what every rank raised is the test's subject
    report = {"type": type(exc).__name__, "notes": getattr(exc, "__notes__", []),
              "cause": getattr(exc.__cause__, "text", None)}
with open(f"{out}/{'resumed' if resume else 'stopped'}_{rank}.json", "w") as fh:
    json.dump(report, fh)
