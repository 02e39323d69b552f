"""Run under ``mpirun -n 2`` by test_mpi.py: the MOBO driver over MPI colours.

Usage: mpirun -n 2 python mpi_script.py analytic OUT
       mpirun -n 2 python mpi_script.py codesign OUT   (procs_per_model=2)
"""

import json
import sys

import numpy as np
import openmdao.api as om
from openmdao.utils.mpi import MPI

from uas_codesign_mdao.codesign import build_codesign_problem
from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver, infill
from uas_codesign_mdao.drivers.problems import build_problem

kind, out = sys.argv[1], sys.argv[2]
rank = MPI.COMM_WORLD.rank
fits = []  # the surrogates whose likelihood this process fitted
_fitted = infill.fitted


def counted(model, X, y, full, part, parts):
    fits.append(model.seed)
    return _fitted(model, X, y, full, part, parts)


infill.fitted = counted
if kind == "analytic":
    driver = MultiObjectiveBayesianDriver(n_initial=8, max_infill=6, batch_size=2, seed=4,
                                          ref_point=(11.0, 11.0), n_validate=2,
                                          front_generations=20, corr="matern52",
                                          ledger_file=f"{out}/ledger.jsonl")
    prob, _ = build_problem("zdt1", driver)
    driver.add_recorder(om.SqliteRecorder(f"{out}/cases.sql"))
    prob.setup()
    owners = {}
else:
    options = dict(n_initial=6, max_infill=1, n_validate=0, seed=3, procs_per_model=2,
                   ledger_file=f"{out}/ledger.jsonl")
    prob = build_codesign_problem(driver_options=options, recorder=f"{out}/cases.sql")
    driver = prob.driver
    par = prob.model.trajectories
    owners = {s.name: rank for s in par.system_iter(recurse=False)}  # the local ones
prob.run_driver()
prob.cleanup()
owners = MPI.COMM_WORLD.gather(owners, root=0)
fits = MPI.COMM_WORLD.gather(fits, root=0)
thetas = [m.theta.tolist() for m in driver.surrogates.models]
same_models = MPI.COMM_WORLD.gather(thetas, root=0)
if rank == 0:
    result = {"x": [np.asarray(e["x"]).tolist() for e in driver.evaluations],
              "F": [np.asarray(e["F"]).tolist() for e in driver.evaluations],
              "success": [bool(e["success"]) for e in driver.evaluations],
              "colors": driver.n_colors, "owners": owners, "fits": fits,
              "thetas": thetas, "same_models": all(t == thetas for t in same_models),
              "model_comm_size": prob.model.comm.size}
    with open(f"{out}/result.json", "w") as fh:
        json.dump(result, fh)
