"""Subprocess for the kill-and-resume test: a small ZDT1 run, optionally killed.

Usage: python resume_script.py LEDGER OUT [--kill-at N] [--resume]
"""

import json
import os
import signal
import sys

import numpy as np

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.problems import AnalyticComp, build_problem

ledger, out = sys.argv[1], sys.argv[2]
kill_at = int(sys.argv[sys.argv.index("--kill-at") + 1]) if "--kill-at" in sys.argv else None
resume = "--resume" in sys.argv

compute = AnalyticComp.compute


def dying_compute(self, inputs, outputs):
    # the N-th evaluation of this process dies mid-way, as in a crash
    if kill_at is not None and self.evaluations + 1 == kill_at:
        os.kill(os.getpid(), signal.SIGKILL)
    compute(self, inputs, outputs)


AnalyticComp.compute = dying_compute
# the paper's kernel alone (test_mobo_driver.ONE_KERNEL): a test of bookkeeping
options = dict(n_initial=8, max_infill=6, seed=11, ref_point=(11.0, 11.0), n_validate=2,
               front_generations=20, corr="matern52")
if resume:
    options["restart_from"] = ledger
else:
    options["ledger_file"] = ledger
driver = MultiObjectiveBayesianDriver(**options)
prob, comp = build_problem("zdt1", driver)
prob.run_driver()
with open(out, "w") as fh:
    json.dump({"front": np.column_stack([driver.pareto["F"]["f1"],
                                         driver.pareto["F"]["f2"]]).tolist(),
               "x": [e["x"].tolist() for e in driver.evaluations],
               "model_evaluations": comp.evaluations,
               "resumed": sum(e["resumed"] for e in driver.evaluations)}, fh)
