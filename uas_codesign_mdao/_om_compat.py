"""Every use of OpenMDAO's private API, in one place (OpenMDAO 3.44 and 3.45).

The driver reads its design variables, objectives and constraints through the
public ``System.get_design_vars / get_objectives / get_constraints`` (bounds in
the variables' own units), sets values with ``Problem.set_val`` and reads them with
``Driver.get_*_values`` (model units, and driver-scaled to check its own scaling).
What has no public equivalent is here: the weak reference to the problem, running the
model as a driver iteration that the recorders see, the success flag and message
of a recorded case, the driver's ``supports`` flags (locked by a private attribute) and
its list of recorders.

Which exceptions are a failed design is the caller's ``failures`` (a tuple of
classes): those are recorded as failed cases; any other exception is recorded as a
failed case too (with its traceback) and then raised, so that the run stops.

One behaviour of OpenMDAO is changed on request (never at import), on its error path
only: :func:`restoring_failed_steps` (a block) or :func:`restore_after_failed_steps`
(the rest of the process) makes a finite-difference or complex step that
raises put the stepped system's vectors back before the exception leaves OpenMDAO
(OpenMDAO 3.44 and 3.45 leave the stepped value in the model, so every later run would start
from it), and a ``check_totals`` that raises put the model's own derivative settings
back (both leave the model approximating its totals with the check's step).
"""

import contextlib
import functools
import pickle
import traceback

import numpy as np
from openmdao.approximation_schemes.complex_step import ComplexStep
from openmdao.approximation_schemes.finite_difference import FiniteDifference
from openmdao.core.analysis_error import AnalysisError
from openmdao.core.driver import RecordingDebugging
from openmdao.core.problem import Problem
from openmdao.utils.record_util import create_local_meta


def problem_of(driver):
    """The driver's Problem (``Driver._problem`` is a weak reference)."""
    return driver._problem()


def declare_supports(driver, **flags):
    """Set the driver's ``supports`` flags (what OpenMDAO checks the problem against).

    ``Driver.supports`` is an OptionsDictionary that OpenMDAO's own drivers set in their
    ``__init__`` and then lock through its private ``_read_only``; there is no public
    setter. Unlocked, set, locked again, as they do.
    """
    driver.supports._read_only = False
    for name, value in flags.items():
        driver.supports[name] = value
    driver.supports._read_only = True


def driver_recorders(driver):
    """The case recorders attached to the driver (``Driver._rec_mgr``, no public list).

    For per-process recording under MPI: the driver sets each one's public
    ``record_on_process`` before OpenMDAO starts them.
    """
    return list(driver._rec_mgr)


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


def model_value(problem, name):
    """The value of a model variable (continuous or discrete) on every process.

    Raises KeyError (OpenMDAO's) when the model has no variable ``name``.
    """
    value = problem.get_val(name, get_remote=True)
    return value.copy() if isinstance(value, np.ndarray) else value


def _failure_message(exc):
    return f"{type(exc).__name__}: {exc}"


def run_recorded_case(driver, case_name, read, failures=(AnalysisError,)):
    """Run the model once as a recorded driver iteration.

    Parameters
    ----------
    driver : Driver
    case_name : str
        Name of the case in the recording (its iteration coordinate).
    read : callable
        Called after a successful run, before the case is recorded; returns the
        results and a failure message (None when they are usable), so that a case
        with NaN outputs is recorded as failed.
    failures : tuple of exception classes
        What the model may raise for a failed design.

    Returns
    -------
    (bool, str, object)
        Success, the message on failure (``"<class>: <message>"`` of the exception, or
        ``read``'s), and what ``read`` returned (None on failure).

    Raises
    ------
    Exception
        Any exception not in ``failures``, after the case is recorded as failed with
        its traceback.
    """
    meta = create_local_meta(case_name)
    result, error = None, None
    with RecordingDebugging(case_name, driver.iter_count, driver):
        try:
            driver._run_solve_nonlinear()
            result, problem = read()
            if problem:
                meta.update(success=0, msg=problem)
        except failures as exc:
            meta.update(success=0, msg=_failure_message(exc))
        except Exception as exc:  # noqa: BLE001 - recorded, then raised below
            meta.update(success=0, msg=traceback.format_exc())
            error = exc
        driver._case_metadata = meta
    driver.iter_count += 1
    if error is not None:
        raise error
    return bool(meta["success"]), meta["msg"], result


def recorder_metadata(driver, case_name):
    """Metadata for the case being recorded: the last run's success flag and message."""
    meta = create_local_meta(case_name)
    last = getattr(driver, "_case_metadata", None)
    if last is not None:
        meta.update(success=last["success"], msg=last["msg"])
    return meta


def values_of(driver, kind, driver_scaling=False):
    """Objective or constraint values, flattened per name.

    In their own units (``driver_scaling=False``), or as the driver sees them.
    """
    get = driver.get_objective_values if kind == "objective" else driver.get_constraint_values
    return {name: np.asarray(value, dtype=float).ravel()
            for name, value in get(driver_scaling=driver_scaling).items()}


def evaluate_model(driver, read, failures=(AnalysisError,)):
    """Run the model once, unrecorded (in a worker process); never raise.

    Returns
    -------
    (bool, str, object, ndarray, ndarray, tuple or None)
        Success, message, what ``read`` returned, copies of the model's output and
        input vectors (for :func:`record_transferred_case` in the parent process), and
        for an exception not in ``failures`` ``(exception, traceback text)`` (the
        exception itself if it pickles, else a RuntimeError naming it), else None.
    """
    model = problem_of(driver).model
    ok, msg, result, error = True, "", None, None
    try:
        driver._run_solve_nonlinear()
        result, problem = read()
        if problem:
            ok, msg = False, problem
    except failures as exc:
        ok, msg = False, _failure_message(exc)
    except Exception as exc:  # noqa: BLE001 - sent to the parent, which raises it
        ok, msg = False, traceback.format_exc()
        error = (picklable(exc), msg)
    return (ok, msg, result, model._outputs.asarray().copy(), model._inputs.asarray().copy(),
            error)


def picklable(exc):
    """``exc`` if it survives pickling (to the parent process), else a RuntimeError."""
    try:
        pickle.loads(pickle.dumps(exc))
        return exc
    except Exception:  # noqa: BLE001 - any class that cannot be rebuilt
        return RuntimeError(f"{type(exc).__module__}.{type(exc).__qualname__}: {exc}")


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


def _restoring(col_iter):
    """Wrap an approximation scheme's column generator to restore on an exception.

    The system's inputs, outputs and residuals are put back as they were before the
    first step, then the exception propagates.
    """

    @functools.wraps(col_iter)
    def compute_approx_col_iter(self, system, *args, **kwargs):
        saved = [(vector, vector.asarray(copy=True))
                 for vector in (system._inputs, system._outputs, system._residuals)]
        try:
            yield from col_iter(self, system, *args, **kwargs)
        except Exception:
            # the scheme's own ``finally`` has already left complex-step mode, so the
            # vectors are real again and take the real values saved above (not on
            # GeneratorExit: a generator collected later must not rewind the model)
            for vector, values in saved:
                vector.set_val(values)
            raise

    compute_approx_col_iter.restores_after_failure = True
    return compute_approx_col_iter


#: what ``Problem.check_totals`` changes on the model to approximate its totals (and
#: puts back only when it returns)
_APPROX_SETTINGS = ("_owns_approx_jac", "_owns_approx_of", "_owns_approx_wrt",
                    "_owns_approx_jac_meta", "_jacobian", "_subjacs_info", "_approx_schemes")


def _restoring_check(check_totals):
    """Wrap ``Problem.check_totals`` to restore the model's derivative settings.

    On an exception they are put back; otherwise every later ``compute_totals`` would
    approximate with the check's step instead of using the model's own derivatives.
    """

    @functools.wraps(check_totals)
    def wrapper(self, *args, **kwargs):
        model = self.model
        saved = {name: getattr(model, name) for name in _APPROX_SETTINGS}
        saved["_subjacs_info"] = saved["_subjacs_info"].copy()
        try:
            return check_totals(self, *args, **kwargs)
        except Exception:
            for name, value in saved.items():
                setattr(model, name, value)
            raise

    wrapper.restores_after_failure = True
    return wrapper


#: the methods :func:`restore_after_failed_steps` wraps, and how
_WRAPPED = ((FiniteDifference, "compute_approx_col_iter", _restoring),
            (ComplexStep, "compute_approx_col_iter", _restoring),
            (Problem, "check_totals", _restoring_check))
#: how many :func:`restoring_failed_steps` blocks are open, and whether
#: :func:`restore_after_failed_steps` installed the wrappers for good
_STATE = {"open": 0, "permanent": False}


def _install():
    for owner, name, wrap in _WRAPPED:
        method = getattr(owner, name)
        if not getattr(method, "restores_after_failure", False):
            setattr(owner, name, wrap(method))


def _uninstall():
    for owner, name, _ in _WRAPPED:
        method = getattr(owner, name)
        if getattr(method, "restores_after_failure", False):
            setattr(owner, name, method.__wrapped__)


def restore_after_failed_steps():
    """Make OpenMDAO's finite-difference and complex-step schemes undo a failed step.

    For the rest of the process (opt-in: importing this package changes nothing in
    OpenMDAO; :func:`restoring_failed_steps` does the same for one block). A step that
    raises (a design past its bound, a solver that did not converge) leaves the stepped
    value in OpenMDAO's vectors (3.44, 3.45): the next ``run_model`` starts from it. Wrapped
    here, the scheme restores the system's inputs, outputs and residuals before the
    exception propagates, and ``Problem.check_totals`` restores the model's derivative
    settings; nothing changes when they succeed. Idempotent.
    """
    _STATE["permanent"] = True
    _install()


def stop_restoring_failed_steps():
    """Undo :func:`restore_after_failed_steps`: OpenMDAO's own methods are back.

    Unless a :func:`restoring_failed_steps` block is open (then after it).
    """
    _STATE["permanent"] = False
    if not restoring():
        _uninstall()


def restoring():
    """True while failed steps are undone (a block open, or installed for good)."""
    return _STATE["permanent"] or _STATE["open"] > 0


@contextlib.contextmanager
def restoring_failed_steps():
    """Undo failed finite-difference and complex steps within the block.

    A failed step leaves the model as it was (:func:`restore_after_failed_steps`);
    OpenMDAO's own methods are back after the block. Blocks nest; the co-design's own
    gradient-based run (the sequential baseline) uses one.
    """
    _STATE["open"] += 1
    _install()
    try:
        yield
    finally:
        _STATE["open"] -= 1
        if not restoring():
            _uninstall()


def run_script_at_final_setup(path, user_args, post, problem=None):
    """Run a user's script and call ``post(prob)`` after its Problem's final_setup; exit.

    What OpenMDAO's own ``openmdao <command> script.py`` tools do (its private
    ``hooks._register_hook`` and ``file_utils._load_and_exec``): the script runs until
    its problem (the one named ``problem``, or the first) is set up, then ``post`` runs
    and the process ends.
    """
    from openmdao.utils import hooks
    from openmdao.utils.file_utils import _load_and_exec

    # once: drawing the diagram runs final_setup again
    hooks._register_hook("final_setup", "Problem", inst_id=problem, post=post, exit=True,
                         ncalls=1)
    _load_and_exec(path, user_args)
