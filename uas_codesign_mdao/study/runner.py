"""Run and resume a study: the problem of its specification, recorded, into its folder."""

import json
import pathlib
import time

import numpy as np

from ..aero import DESIGN_BOUNDS
from ..codesign import attach_recorder, build_codesign_problem
from ..drivers.evaluators import root_first, world_comm
from ..drivers.ledger import write_checkpoint
from ..spec import CodesignSpec, ExecutionSpec
from .case_files import case_files, drop_unstarted_case_files, resume_part
from .folder import (
    DESIGN_NAMES,
    FORMAT,
    FolderLock,
    StudyError,
    check_format,
    check_output_folder,
    load_json,
    mission_copy,
    package_versions,
    settings_path,
    spec_of,
    stored_mission,
    warn_versions,
)
from .progress import ProgressBar
from .report import write_report


def run(out, spec=None, *, mission=None, progress=True, figures=True, **settings):
    """Run a co-design study into folder ``out`` (created; must not hold a study).

    ``spec`` is the declared problem (:class:`~uas_codesign_mdao.spec.CodesignSpec`;
    default ``CodesignSpec()``, the paper's budget and settings), or its settings are
    given as flat keywords (``settings``: ``n_initial=39, max_infill=100, seed=0,
    n_validate=5, batch_size=2, warm_start=True, driver_options=None,
    trajectory_options=None, workers=None, procs_per_model=1`` and the aircraft model's,
    :meth:`~uas_codesign_mdao.spec.CodesignSpec.from_keywords`).

    ``mission`` is None (the paper's survey), a YAML file or a dict; the folder keeps
    its content. The execution part (``workers``: local processes, default every usable
    core; ``procs_per_model``: MPI) says how designs are evaluated, not what is computed:
    it is not stored, and a resume may use another. ``batch_size`` and ``warm_start``
    (each design's trajectories start from the nearest earlier design's optima) are
    settings: they change the designs proposed. Every setting, the mission and the
    folder are checked, and the problem is built, before the folder is made: a refused
    run leaves nothing behind.
    """
    out = pathlib.Path(out)
    comm = world_comm()
    if spec is None:
        spec = CodesignSpec.from_keywords(**settings)
    elif not isinstance(spec, CodesignSpec):
        raise TypeError(f"spec must be a CodesignSpec; got {type(spec).__name__}")
    elif settings:
        raise TypeError(f"settings {sorted(settings)} given beside a spec: they belong in it")
    settings = dict(format=FORMAT, spec=spec.to_dict(execution=False))

    def check():
        if settings_path(out).exists():
            raise StudyError(f"{str(out)!r} already holds a study: use 'resume' or another "
                             "--out")
        check_output_folder(out)
        return mission_copy(mission)

    copy = root_first(comm, check)
    settings["mission_source"] = copy["source"]
    # the model's own checks (mission, lattice, trajectory options) before the folder
    prob = _build(out, spec, copy["data"], False)
    lock = FolderLock(out)

    def create():
        out.mkdir(parents=True, exist_ok=True)
        lock.acquire()
        if settings_path(out).exists():  # another process made it meanwhile
            lock.release()
            raise StudyError(f"{str(out)!r} already holds a study: use 'resume' or another "
                             "--out")
        (out / "mission.yaml").write_text(copy["text"])
        write_checkpoint(out / "mission.json", {"sha256": copy["sha256"],
                                                "mission": copy["record"]})
        write_checkpoint(out / "versions.json", package_versions())
        write_checkpoint(settings_path(out), settings)  # last: a study exists from here

    try:
        root_first(comm, create)
        return _execute(out, prob, out / "cases.sql", False, progress, figures)
    finally:
        lock.release()


def resume(out, progress=True, figures=True, workers=None, procs_per_model=1):
    """Continue a crashed or interrupted study in folder ``out``.

    It runs with the folder's own copy of the mission (``mission.yaml``), never the
    file the study was started with. A finished study (its ``driver.json`` written) is
    left untouched: its summary is returned with ``already_complete=True``.
    """
    out = pathlib.Path(out)
    comm = world_comm()
    execution = ExecutionSpec(workers=workers, procs_per_model=procs_per_model)
    lock = FolderLock(out)

    def read():
        try:
            settings = json.loads(settings_path(out).read_text())
        except FileNotFoundError:
            raise StudyError(f"{str(out)!r} holds no study (no settings.json)") from None
        except OSError as exc:
            raise StudyError(f"cannot read {str(settings_path(out))!r} "
                             f"({exc.strerror})") from None
        except json.JSONDecodeError as exc:
            raise StudyError(f"{str(settings_path(out))!r} is corrupt ({exc})") from None
        check_format(out, settings)
        lock.acquire()
        try:
            data = stored_mission(out, settings)
            if (out / "driver.json").exists():
                # finished (the driver's results are written once, at its end)
                return settings, data, "complete", None
            spec_of(out, settings)
            warn_versions(out)
            # killed before the driver wrote its ledger: nothing was evaluated, start afresh
            started = (out / "ledger.jsonl").exists()
            cases = out / "cases.sql"
            if started:
                drop_unstarted_case_files(out)
                cases = out / f"cases_resume{resume_part(out)}.sql"
            return settings, data, started, cases
        except BaseException:
            lock.release()
            raise

    settings, data, started, cases = root_first(comm, read)
    if started == "complete":
        lock.release()
        summary = load_json(out / "summary.json")
        if summary is None:
            raise StudyError(f"the study in {str(out)!r} is complete but its summary.json is "
                             f"missing or unreadable: 'uas-codesign report {out}' rebuilds it")
        return dict(summary, already_complete=True)
    try:
        spec = spec_of(out, settings).replace(execution=execution)
        prob = _build(out, spec, data, started)
        return _execute(out, prob, cases, started, progress, figures)
    finally:
        lock.release()


def _build(out, spec, mission, resume):
    """The study's problem (set up, no recorder yet: nothing is written)."""
    ledger = "restart_from" if resume else "ledger_file"
    spec = spec.replace(execution=spec.execution.for_study())
    return build_codesign_problem(spec, mission=mission,
                                  driver_options={ledger: str(out / "ledger.jsonl")})


def _execute(out, prob, cases, resume, progress, figures):
    comm = world_comm()
    attach_recorder(prob.driver, str(cases))
    bar = ProgressBar() if progress and (comm is None or comm.rank == 0) else None
    if bar is not None:
        prob.driver.options["callback"] = bar
    t0 = time.perf_counter()
    prob.run_driver()
    prob.cleanup()
    wall = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    return root_first(comm, lambda: _finish(out, prob.driver, wall, resume, figures))


def _physical(u):
    """A unit-cube design (the driver's ``evaluations[i]['x']``) in the interface units."""
    lower = np.array([DESIGN_BOUNDS[name][0] for name in DESIGN_NAMES])
    upper = np.array([DESIGN_BOUNDS[name][1] for name in DESIGN_NAMES])
    return lower + np.asarray(u, dtype=float) * (upper - lower)


def _finish(out, driver, wall, resume, figures):
    previous = load_json(out / "driver.json") or {}
    evaluations = driver.evaluations
    # the unit cube maps onto the design bounds: checked on the driver's own front
    for k, index in enumerate(driver.pareto["index"]):
        theirs = [float(np.ravel(driver.pareto["X"][name][k])[0]) for name in DESIGN_NAMES]
        if not np.allclose(_physical(evaluations[index]["x"]), theirs, rtol=1e-9, atol=1e-12):
            raise RuntimeError(f"evaluation {index}: the driver's design {theirs} is not its "
                               "unit-cube design mapped onto the design bounds")
    results = {
        "wall_time_s": wall + (previous.get("wall_time_s", 0.0) if resume else 0.0),
        "ref_point": driver.ref_point,
        "hv_history": driver.hv_history,
        "timing": driver.timing,
        "predicted_front": _front_dict(driver.predicted_front),
        "validated_index": driver.validated_front["index"],
        "surrogate_accuracy": driver.surrogate_accuracy,
        "evaluations": [dict(index=e["index"], phase=e["phase"], x=_physical(e["x"]),
                             F=e["F"], G=e["G"], success=e["success"], msg=e["msg"])
                        for e in evaluations],
        "case_files": case_files(out),
    }
    write_checkpoint(out / "driver.json", results)
    return write_report(out, figures)


def _front_dict(front):
    X, F = front.get("X", {}), front.get("F", {})
    if not X:
        return []
    n = len(next(iter(X.values())))
    return [{**{k: float(np.ravel(v[i])[0]) for k, v in X.items()},
             **{k: float(np.ravel(v[i])[0]) for k, v in F.items()}} for i in range(n)]
