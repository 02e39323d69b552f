"""How the driver evaluates a batch of designs: in process, process pool or MPI colours.

All three take a list of jobs ``(index, x, case_name, carry)`` (``x`` in physical
units, ``carry`` the warm_start inputs' values or None) and yield ``(job, ok, msg, F,
G, carried)`` as evaluations finish (``carried``: the warm_start outputs, None if
failed), every one recorded as a driver case. A design fails (``ok`` False) on
``om.AnalysisError``, the driver's ``failure_exceptions`` or non-finite outputs; any
other exception from the model is raised by ``run`` (in the parent process, from a
worker or from any MPI colour, with the traceback where it happened as its cause) once
the designs evaluated alongside it have been yielded, so that their results are kept.

Their ``map(fn, tasks)`` spreads other independent work (the surrogates' likelihood
fits) over the same processes, so the driver's own work between batches runs in
parallel too. The driver writes the ledger and keeps the evaluations in index order,
so the results do not depend on which evaluator ran them, nor on the order they
finished in.

* :class:`SerialEvaluator`: the model in this process.
* :class:`PoolEvaluator`: ``workers`` forked processes, each with its own copy of the
  set-up problem (fork shares it without pickling the model). A worker evaluates
  unrecorded and sends back the outputs and the model's vectors; the parent loads them
  into its model and records the case, so there is one case file, written by one
  process. A worker that dies (segfault, OOM killer) breaks the pool: its unfinished
  designs are retried one at a time in a fresh pool, and the one that kills its worker
  again is recorded as failed.
* :class:`MPIEvaluator`: OpenMDAO's convention for parallel cases (DOEDriver's
  ``run_parallel``): the problem's processes are split into colours of
  ``procs_per_model`` processes, colour ``c`` evaluates the jobs ``c, c + n_colours,
  ...`` and records them in its own case file (``cases.sql_<rank>``, OpenMDAO's
  parallel recording), and the results are all-gathered.
"""

import concurrent.futures as cf
import multiprocessing
import os
import threading
import time

import numpy as np

from .. import _om_compat as compat

_WORKER_DRIVER = None  # the driver a forked worker evaluates with
_PARENT_PID = None  # the process that forked the workers
#: how often [s] a worker checks that the process that forked it still runs
PARENT_CHECK_INTERVAL = 1.0


class RemoteTraceback(Exception):
    """The traceback text of an exception raised in another process (its ``__cause__``)."""

    def __init__(self, text):
        super().__init__(text)
        self.text = text

    def __str__(self):
        return "\n" + self.text


def _raise_from(job, exc, text=None):
    """Raise ``exc`` of design ``job``; ``text`` is its traceback in another process."""
    exc.add_note(f"raised evaluating design {job[0]} ({job[2]}) at {np.asarray(job[1])}")
    if text is None:
        raise exc
    raise exc from RemoteTraceback(text)


class SerialEvaluator:
    """Evaluate in this process, one design after the other."""

    parallel = 1  # designs evaluated at once
    processes = 1  # processes ``map`` spreads its tasks over

    def __init__(self, driver):
        self.driver = driver

    def run(self, jobs):
        """Evaluate ``jobs``; yield ``(job, ok, msg, F, G)`` as each finishes."""
        driver = self.driver
        for job in jobs:
            driver.model_io.set_design(job[1], job[3])
            try:
                ok, msg, values = compat.run_recorded_case(driver, job[2],
                                                           driver.model_io.read_responses,
                                                           driver.model_io.failures)
            except Exception as exc:  # noqa: BLE001 - not a failed design: stop the run
                _raise_from(job, exc)
            yield (job, ok, msg) + driver.model_io.responses_or_nan(ok, values)

    @staticmethod
    def map(fn, tasks):
        """``[fn(*task) for task in tasks]``."""
        return [fn(*task) for task in tasks]

    def close(self):
        """Nothing to release."""


def _work(x, carry):
    driver = _WORKER_DRIVER
    driver.model_io.set_design(x, carry)
    return compat.evaluate_model(driver, driver.model_io.read_responses, driver.model_io.failures)


def _watch_parent(parent):
    """Exit when ``parent`` is gone (killed: nobody will read what this worker computes).

    A forked worker holds both ends of the pool's pipes, so a SIGKILLed parent never
    closes them: without this the workers of a killed run wait for work forever
    (measured: six idle workers of 240-350 MB each, orphaned by a fault campaign).
    """
    while True:
        time.sleep(PARENT_CHECK_INTERVAL)
        if os.getppid() != parent:
            os._exit(1)


def _init_worker():
    threading.Thread(target=_watch_parent, args=(_PARENT_PID,), daemon=True,
                     name="uas-codesign parent watch").start()
    # one BLAS thread per worker: the workers already fill the cores
    from threadpoolctl import threadpool_limits

    threadpool_limits(1)
    compat.silence_model_recorders(compat.problem_of(_WORKER_DRIVER))


class PoolEvaluator:
    """Evaluate in ``workers`` forked processes (Linux, macOS with fork).

    A worker exits on its own within PARENT_CHECK_INTERVAL of its parent's death (a
    killed run leaves no process behind).

    Parameters
    ----------
    driver : MultiObjectiveBayesianDriver
    workers : int
    """

    def __init__(self, driver, workers):
        if "fork" not in multiprocessing.get_all_start_methods():
            raise RuntimeError(f"{driver.msginfo}: workers > 1 needs the 'fork' start method "
                               "(not available on this platform); use MPI instead")
        self.driver = driver
        self.parallel = self.processes = int(workers)
        self._pool = None

    def _executor(self, workers):
        global _WORKER_DRIVER, _PARENT_PID
        _WORKER_DRIVER, _PARENT_PID = self.driver, os.getpid()
        return cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"),
                                      initializer=_init_worker)

    def _finish(self, job, result, errors):
        """Record a worker's case; its error (not a failed design) goes to ``errors``."""
        driver = self.driver
        ok, msg, values, outputs, inputs, error = result
        compat.record_transferred_case(driver, job[2], ok, msg, outputs, inputs)
        if error is not None:
            errors.append((job, *error))
            return None
        return (job, ok, msg) + driver.model_io.responses_or_nan(ok, values)

    def run(self, jobs):
        """Evaluate ``jobs`` concurrently; yield ``(job, ok, msg, F, G)`` as each finishes.

        An exception that is not a failed design is raised (the lowest design index's,
        its worker's traceback as its cause) after the other designs finished.
        """
        errors = []
        yield from (r for r in self._run(jobs, errors) if r is not None)
        if errors:
            job, exc, text = min(errors, key=lambda e: e[0][0])
            _raise_from(job, exc, text)

    def _run(self, jobs, errors):
        if self._pool is None:
            self._pool = self._executor(self.parallel)
        futures = {self._pool.submit(_work, job[1], job[3]): job for job in jobs}
        unfinished = []
        for future in cf.as_completed(futures):
            try:
                result = future.result()
            except cf.process.BrokenProcessPool:
                unfinished.append(futures[future])
                continue
            yield self._finish(futures[future], result, errors)
        if unfinished:
            # a worker died: find which design kills it, one design per fresh pool
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
            for job in sorted(unfinished):
                with self._executor(1) as solo:
                    try:
                        result = solo.submit(_work, job[1], job[3]).result()
                    except cf.process.BrokenProcessPool as exc:
                        msg = f"the worker process evaluating this design died ({exc})"
                        driver = self.driver
                        yield (job, False, msg) + driver.model_io.responses_or_nan(False, None)
                        continue
                yield self._finish(job, result, errors)

    def map(self, fn, tasks):
        """``[fn(*task) for task in tasks]``, the tasks spread over the workers.

        ``fn`` must be a module-level function and the tasks picklable. If a worker
        dies the tasks are done in this process (they are pure functions).
        """
        if len(tasks) < 2:
            return [fn(*task) for task in tasks]
        if self._pool is None:
            self._pool = self._executor(self.parallel)
        try:
            return list(self._pool.map(_call, [(fn, task) for task in tasks]))
        except cf.process.BrokenProcessPool:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
            return [fn(*task) for task in tasks]

    def close(self):
        """Shut the worker processes down."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class MPIEvaluator:
    """Evaluate over the driver's MPI colours (``procs_per_model`` processes each)."""

    def __init__(self, driver):
        self.driver = driver
        self.comm = driver._problem_comm
        self.parallel = driver.n_colors
        self.processes = self.comm.size

    def run(self, jobs):
        """Evaluate this colour's share of ``jobs``, gather all; yield in index order.

        An exception that is not a failed design stops that colour's share (every
        colour still reaches the all-gather, so none waits forever); the finished
        designs are yielded, then every process raises the lowest index's exception,
        with the traceback of the process where it happened as its cause.
        """
        import traceback

        driver = self.driver
        mine, error = [], None
        for k, job in enumerate(jobs):
            if k % self.parallel != driver._color:
                continue
            driver.model_io.set_design(job[1], job[3])
            try:
                ok, msg, values = compat.run_recorded_case(driver, job[2],
                                                           driver.model_io.read_responses,
                                                           driver.model_io.failures)
            except Exception as exc:  # noqa: BLE001 - raised on every process below
                error = (job[0], compat.picklable(exc), traceback.format_exc(),
                         self.comm.rank)
                break
            F, G, carried = driver.model_io.responses_or_nan(ok, values)
            mine.append((job[0], ok, msg, F, G, carried))
        # every process of a colour holds the same values; its first one reports them
        # (errors from any process: one rank of a colour may fail alone)
        report = (mine if driver.comm.rank == 0 else [], error)
        gathered, errors = {}, []
        for part, err in self.comm.allgather(report):
            for index, ok, msg, F, G, carried in part:
                gathered[index] = (ok, msg, F, G, carried)
            if err is not None:
                errors.append(err)
        for job in jobs:
            if job[0] not in gathered:
                continue  # not evaluated: an error stopped its colour
            ok, msg, F, G, carried = gathered[job[0]]
            yield job, ok, msg, np.asarray(F), np.asarray(G), carried
        if errors:
            index, exc, text, rank = min(errors, key=lambda e: (e[0], e[3]))
            job = next(j for j in jobs if j[0] == index)
            _raise_from(job, exc, f"(on MPI rank {rank})\n{text}")

    def map(self, fn, tasks):
        """``[fn(*task) for task in tasks]``, task k on process k mod size, all-gathered.

        Every process of the problem takes part (not only one per colour) and gets
        every result; an exception on any process is raised on all of them.
        """
        comm = self.comm
        mine = []
        for k in range(comm.rank, len(tasks), comm.size):
            try:
                mine.append((k, fn(*tasks[k]), None))
            except Exception as exc:  # noqa: BLE001 - re-raised on every rank below
                mine.append((k, None, exc))
        results = [None] * len(tasks)
        for part in comm.allgather(mine):
            for k, value, error in part:
                if error is not None:
                    raise error
                results[k] = value
        return results

    def close(self):
        """Nothing to release."""


def _call(fn_task):
    fn, task = fn_task
    return fn(*task)


def split_colours(comm, procs_per_model, where="driver"):
    """Split ``comm`` into colours of ``procs_per_model`` processes (OpenMDAO's convention).

    Returns
    -------
    (comm, int, int)
        This process's colour's communicator, its colour, the number of colours
        (``comm``, 0, 1 without MPI or on one process).
    """
    from openmdao.utils.mpi import MPI

    if not MPI or comm.size == 1:
        return comm, 0, 1
    ppm = procs_per_model
    if comm.size % ppm:
        raise RuntimeError(f"{where}: {comm.size} MPI processes cannot be split "
                           f"into models of procs_per_model={ppm}; use a multiple of "
                           f"{ppm} processes or another procs_per_model")
    n_colors = comm.size // ppm
    color = comm.rank % n_colors
    return comm.Split(color), color, n_colors


def for_driver(driver):
    """The evaluator a driver's run uses: MPI colours, a process pool, or this process."""
    if driver._under_mpi:
        return MPIEvaluator(driver)
    if driver.options["workers"] > 1:
        return PoolEvaluator(driver, driver.options["workers"])
    return SerialEvaluator(driver)


def world_comm():
    """MPI's COMM_WORLD when running under mpirun with more than one process, else None."""
    from openmdao.utils.mpi import MPI

    if MPI is not None and MPI.COMM_WORLD.size > 1:
        return MPI.COMM_WORLD
    return None


def root_first(comm, make):
    """``make()`` on rank 0 of ``comm``, its value (or its exception) on every rank.

    With ``comm`` None (no MPI) it is just ``make()``. Files are written by rank 0
    alone this way, and an error there (bad input, a used folder) stops every rank
    with the same message instead of leaving the others waiting.
    """
    if comm is None or comm.size == 1:
        return make()
    value, error = None, None
    if comm.rank == 0:
        try:
            value = make()
        except Exception as exc:  # noqa: BLE001 - re-raised on every rank below
            error = exc
    value, error = comm.bcast((value, error), root=0)
    if error is not None:
        raise error
    return value
