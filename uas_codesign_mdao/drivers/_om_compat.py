"""Every use of OpenMDAO's private driver API, in one place (OpenMDAO 3.45).

The driver reads its design variables, objectives and constraints through the
public ``System.get_design_vars / get_objectives / get_constraints`` (bounds in
the variables' own units), sets values with ``Problem.set_val`` and reads them with
``Driver.get_*_values(driver_scaling=False)``. What has no public equivalent is here:
the weak reference to the problem, running the model as a driver iteration that the
recorders see, and the success flag and message of a recorded case.
"""

import traceback

import numpy as np
from openmdao.core.analysis_error import AnalysisError
from openmdao.core.driver import RecordingDebugging
from openmdao.utils.record_util import create_local_meta


def problem_of(driver):
    """The driver's Problem (``Driver._problem`` is a weak reference)."""
    return driver._problem()


def responses_meta(driver):
    """Design variables, objectives and constraints, keyed by the driver's names.

    Returns
    -------
    (dict, dict, dict)
        Each maps a name to its metadata (``size``, ``lower``, ``upper``, ``equals``,
        ``units``, ``source``), bounds in the variable's own units.
    """
    model = problem_of(driver).model
    kwargs = dict(recurse=True, get_sizes=True, use_prom_ivc=True)
    return (model.get_design_vars(**kwargs), model.get_objectives(**kwargs),
            model.get_constraints(**kwargs))


def run_recorded_case(driver, case_name, read):
    """Run the model once as a recorded driver iteration; never raise AnalysisError.

    Parameters
    ----------
    driver : Driver
    case_name : str
        Name of the case in the recording (its iteration coordinate).
    read : callable
        Called after a successful run, before the case is recorded; returns the
        results and a failure message (None when they are usable), so that a case
        with NaN outputs is recorded as failed.

    Returns
    -------
    (bool, str, object)
        Success, the message on failure (the AnalysisError's, or the traceback of any
        other exception from the model), and what ``read`` returned (None on failure).
    """
    meta = create_local_meta(case_name)
    result = None
    with RecordingDebugging(case_name, driver.iter_count, driver):
        try:
            driver._run_solve_nonlinear()
            result, problem = read()
            if problem:
                meta.update(success=0, msg=problem)
        except AnalysisError as exc:
            meta.update(success=0, msg=f"AnalysisError: {exc}")
        except Exception:  # noqa: BLE001 - a failed evaluation must not end the run
            meta.update(success=0, msg=traceback.format_exc())
        driver._case_metadata = meta
    driver.iter_count += 1
    return bool(meta["success"]), meta["msg"], result


def recorder_metadata(driver, case_name):
    """Metadata for the case being recorded: the last run's success flag and message."""
    meta = create_local_meta(case_name)
    last = getattr(driver, "_case_metadata", None)
    if last is not None:
        meta.update(success=last["success"], msg=last["msg"])
    return meta


def values_of(driver, kind):
    """Objective or constraint values in their own units, flattened per name."""
    get = driver.get_objective_values if kind == "objective" else driver.get_constraint_values
    return {name: np.asarray(value, dtype=float).ravel()
            for name, value in get(driver_scaling=False).items()}


def evaluate_model(driver, read):
    """Run the model once, unrecorded (in a worker process); never raise.

    Returns
    -------
    (bool, str, object, ndarray, ndarray)
        Success, message, what ``read`` returned, and copies of the model's output and
        input vectors (for :func:`record_transferred_case` in the parent process).
    """
    model = problem_of(driver).model
    ok, msg, result = True, "", None
    try:
        driver._run_solve_nonlinear()
        result, problem = read()
        if problem:
            ok, msg = False, problem
    except AnalysisError as exc:
        ok, msg = False, f"AnalysisError: {exc}"
    except Exception:  # noqa: BLE001 - a failed evaluation must not end the run
        ok, msg = False, traceback.format_exc()
    return ok, msg, result, model._outputs.asarray().copy(), model._inputs.asarray().copy()


def record_transferred_case(driver, case_name, ok, msg, outputs, inputs):
    """Record a case computed in another process: load its vectors, then record."""
    model = problem_of(driver).model
    model._outputs.set_val(outputs)
    model._inputs.set_val(inputs)
    meta = create_local_meta(case_name)
    with RecordingDebugging(case_name, driver.iter_count, driver):
        meta.update(success=int(ok), msg=msg)
        driver._case_metadata = meta
    driver.iter_count += 1


def silence_model_recorders(problem):
    """Detach system and solver recorders (a forked worker must not write the files)."""
    for system in problem.model.system_iter(include_self=True, recurse=True):
        system._rec_mgr._recorders = []
        for solver in (system.nonlinear_solver, system.linear_solver):
            if solver is not None:
                solver._rec_mgr._recorders = []
