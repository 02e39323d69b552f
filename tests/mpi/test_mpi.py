"""MPI runs (``mpirun -n 2``, OpenMPI): designs spread over colours give the serial run's
results; with procs_per_model=2 a design's two trajectory solves run on every rank of
the model, since the efficiency solve starts from the effectiveness optimum (a
connection)."""

import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import openmdao.api as om
import pytest

from uas_codesign_mdao.codesign import evaluate_design
from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.ledger import read_ledger
from uas_codesign_mdao.drivers.problems import build_problem

from ..conftest import mpi_launcher

# OpenMDAO refuses to run under MPI without petsc4py's PETScVector
pytestmark = pytest.mark.requires("mpi", "petsc")

HERE = pathlib.Path(__file__).parent
# Open MPI as root, and more ranks than cores (Open MPI 4: OMPI_MCA_..., 5: PRTE_MCA_...)
ENV = {**os.environ, "OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
       "OMPI_MCA_rmaps_base_oversubscribe": "1",
       "PRTE_MCA_rmaps_default_mapping_policy": ":oversubscribe"}


def mpirun(n, *args, timeout=600):
    # the launcher of the MPI library mpi4py loads, never another installation's
    return subprocess.run([mpi_launcher(), "-n", str(n), *args], env=ENV, capture_output=True,
                          text=True, timeout=timeout)


def test_colours_reproduce_the_serial_run_and_record_per_colour(tmp_path):
    proc = mpirun(2, sys.executable, str(HERE / "mpi_script.py"), "analytic", str(tmp_path))
    assert proc.returncode == 0, proc.stderr[-3000:]
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["colors"] == 2 and result["model_comm_size"] == 1
    serial = MultiObjectiveBayesianDriver(n_initial=8, max_infill=6, batch_size=2, seed=4,
                                          ref_point=(11.0, 11.0), n_validate=2,
                                          front_generations=20, corr="matern52",
                                          ledger_file=str(tmp_path / "serial.jsonl"))
    prob, _ = build_problem("zdt1", serial)
    prob.run_driver()
    np.testing.assert_array_equal(result["x"], [e["x"] for e in serial.evaluations])
    # the likelihood fits were spread over both processes, and gave the serial models
    assert all(len(f) > 0 for f in result["fits"]), result["fits"]
    assert result["same_models"]
    np.testing.assert_array_equal(result["thetas"], [m.theta for m in serial.surrogates.models])
    np.testing.assert_array_equal(result["F"], [e["F"] for e in serial.evaluations])
    # OpenMDAO's parallel recording: one file per colour, each case exactly once
    names = []
    for part in ("cases.sql_0", "cases.sql_1"):
        reader = om.CaseReader(str(tmp_path / part))
        names += [c.split("|")[-1] for c in reader.list_cases("driver", out_stream=None)]
    assert len(names) == 16
    # one ledger, written by rank 0: every evaluation started and finished once
    ledger = read_ledger(tmp_path / "ledger.jsonl")
    assert sorted(ledger.done) == list(range(16)) and not ledger.in_flight


def test_procs_per_model_two_and_the_chained_trajectory_solves(tmp_path):
    proc = mpirun(2, sys.executable, str(HERE / "mpi_script.py"), "codesign", str(tmp_path))
    assert proc.returncode == 0, proc.stderr[-3000:]
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["colors"] == 1 and result["model_comm_size"] == 2
    # the efficiency solve needs the effectiveness optimum: both on every rank (with the
    # warm-up off they are a ParallelGroup, tests/flight/test_warmup_flow.py)
    assert all(sorted(o) == ["effectiveness", "efficiency"] for o in result["owners"])
    assert len(result["x"]) == 7
    # a design's objectives equal the serial evaluation of that design
    from uas_codesign_mdao.aero import DESIGN_BOUNDS
    names = ("taper", "sweep_le", "twist_tip", "control_fraction")
    lo = np.array([DESIGN_BOUNDS[n][0] for n in names])
    hi = np.array([DESIGN_BOUNDS[n][1] for n in names])
    index = next(i for i, ok in enumerate(result["success"]) if ok)
    x = lo + np.array(result["x"][index]) * (hi - lo)
    serial = evaluate_design(dict(zip(names, x)))
    np.testing.assert_allclose(result["F"][index], [serial["J_energy"], serial["J_time"]],
                               rtol=1e-9)


def test_processes_not_divisible_by_procs_per_model_is_a_clear_error(tmp_path):
    code = ("from uas_codesign_mdao.codesign import build_codesign_problem;"
            "build_codesign_problem(driver_options=dict(procs_per_model=2))")
    proc = mpirun(3, sys.executable, "-c", code, timeout=300)
    assert proc.returncode != 0
    assert "3 MPI processes cannot be split into models of procs_per_model=2" in proc.stderr
