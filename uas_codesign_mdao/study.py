"""A co-design study on disk: run, resume and report (what ``uas-codesign run`` does).

The output folder holds everything a report or a resume reads; nothing outside it is
read again (editing the mission file after the run changes neither):

* ``settings.json``: the study's settings, its
  :class:`~uas_codesign_mdao.spec.CodesignSpec` but the execution part (``"spec"``, as
  :meth:`~uas_codesign_mdao.spec.CodesignSpec.to_dict` writes it; a resume reuses it);
* ``mission.yaml``: the mission as given (its YAML text; the packaged survey's when
  none was given);
* ``mission.json``: that mission as the code read it (every default filled in, SI
  units, angles in rad) and the SHA-256 of its canonical form;
* ``versions.json``: the Python and package versions that started the study;
* ``study.lock``: locked by the process working on the folder (released when it ends,
  or is killed), so a second process cannot run, resume or report it at the same time;
* ``ledger.jsonl`` and ``ledger.checkpoint.json``: the driver's evaluation ledger (its
  signature holds the mission's hash and the model settings: a resume against another
  mission is refused);
* ``cases.sql`` (``cases_resume<N>.sql`` for resumed parts): OpenMDAO case databases
  (under MPI with several colours, OpenMDAO's parallel files ``cases.sql_<rank>`` and
  ``cases.sql_meta``);
* ``driver.json``: the driver's results (fronts, hypervolume history, timing, the
  surrogates' leave-one-out accuracy);
* ``summary.json``, ``table1.md`` and the PNG figures, rebuilt by :func:`report`.

Every setting, the mission and the output folder are checked before the folder is
made, so a run that is refused leaves nothing behind. Under ``mpirun`` every process
runs the same call; rank 0 alone checks and writes the folder, and the others get its
result (or its error).
"""

import importlib.metadata
import importlib.resources
import json
import os
import pathlib
import platform
import re
import sqlite3
import sys
import tempfile
import time
import warnings

import numpy as np
import yaml

from .aero import DESIGN_BOUNDS, NAMED_DESIGNS
from .codesign import (
    DESIGN_UNITS,
    PERFORMANCE,
    FlatModelWarning,
    analyze_aircraft,
    attach_recorder,
    build_codesign_problem,
    design_name,
    evaluate_design,
    mission_record,
    sanity,
)
from .drivers.evaluators import root_first, world_comm
from .drivers.ledger import decode_value, write_checkpoint
from .drivers.pareto import hypervolume, non_dominated
from .flight.mission import load_mission
from .spec import CodesignSpec, ExecutionSpec, SpecError

DESIGN_NAMES = tuple(DESIGN_UNITS)
OBJECTIVES = ("J_energy", "J_time")
#: layout of the folder; 1 (no ``format`` key) kept the mission by path only
#: folder format: 2 added mission.yaml; 3 the aircraft model's drag, zero-lift angle and
#: leading-edge suction settings (a format-2 study flew the paper's drag formula); 4 the
#: settings as a CodesignSpec (``"spec"``; a format-3 study's flat settings are read as one)
FORMAT = 4
#: folder formats this version reads (and resumes)
READS = (3, 4)
#: packages whose versions a study records (with Python's)
PACKAGES = ("uas-codesign-mdao", "openmdao", "numpy", "scipy", "casadi", "smt", "pymoo")
#: seconds a resume waits for a case file another process holds locked
LOCK_WAIT = 2.0
#: the case files a study writes (not SQLite's -journal files beside them)
_CASE_FILE = re.compile(r"cases(_resume\d+)?\.sql(_\d+|_meta)?")
#: the tables OpenMDAO's SqliteRecorder creates (``metadata`` after the case tables)
_RECORDER_TABLES = {"global_iterations", "driver_iterations", "driver_derivatives",
                    "problem_cases", "system_iterations", "solver_iterations", "metadata",
                    "driver_metadata", "system_metadata", "solver_metadata"}
#: the recorder's tables of metadata (the others hold cases)
_METADATA_TABLES = {"metadata", "driver_metadata", "system_metadata", "solver_metadata"}


class StudyError(RuntimeError):
    """The output folder cannot be used (message says why)."""


class StudyWarning(UserWarning):
    """Something about a study the user should know; the work goes on."""


def _settings_path(out):
    return pathlib.Path(out) / "settings.json"


def package_versions():
    """Python's and the :data:`PACKAGES`' versions (None for a package not installed)."""
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            versions[name] = None
    return versions


# ------------------------------------------------------------------ checks
def check_output_folder(out, what="output folder"):
    """Raise StudyError unless folder ``out`` exists or can be made, and can be written.

    Nothing is created: the nearest existing parent gets a temporary file, removed at once.
    """
    out = pathlib.Path(out)
    if out.exists() and not out.is_dir():
        raise StudyError(f"{what} {str(out)!r} is a file, not a folder")
    parent = out
    while not parent.exists() and parent != parent.parent:
        parent = parent.parent
    if not parent.is_dir():
        raise StudyError(f"cannot make {what} {str(out)!r}: {str(parent)!r} is a file, not a "
                         "folder")
    try:
        tempfile.TemporaryFile(dir=parent).close()
    except OSError as exc:
        raise StudyError(f"cannot write {what} {str(out)!r}: {str(parent)!r} is not writable "
                         f"({exc.strerror or exc})") from None


def study_spec(settings):
    """The :class:`~uas_codesign_mdao.spec.CodesignSpec` of a study's ``settings.json``.

    A format-4 folder stores it (``"spec"``); a format-3 folder's flat settings
    (``n_initial``, ..., ``driver_options``, ``trajectory_options``) are read as one.

    Raises
    ------
    SpecError
        A setting is not allowed (naming it).
    """
    if settings.get("format") == 4:
        return CodesignSpec.from_dict(settings.get("spec"))
    flat = {k: v for k, v in settings.items() if k not in ("format", "mission_source")}
    flat["lattice"] = tuple(flat["lattice"]) if flat.get("lattice") else None
    flat["trajectory_options"] = flat.get("trajectory_options") or None
    flat.setdefault("warm_start", False)  # written before warm starts existed: ran cold
    try:
        return CodesignSpec.from_keywords(**flat)
    except TypeError as exc:
        raise SpecError("settings", str(exc)) from None


def _mission_copy(mission):
    """The mission as given, read once: (YAML text, where it came from, parsed data)."""
    if mission is None:
        text = importlib.resources.files("uas_codesign_mdao").joinpath(
            "missions/survey.yaml").read_text()
        source = None
    elif isinstance(mission, dict):
        text = yaml.safe_dump(mission, sort_keys=False)
        source = "dict"
    elif isinstance(mission, (str, os.PathLike)):
        path = pathlib.Path(mission)
        load_mission(path)  # a bad file fails here, its messages naming the file
        text = path.read_text()
        source = str(path.resolve())
    else:
        raise TypeError("mission must be None (the paper's survey), a YAML file or a dict: a "
                        f"study stores its mission as YAML; got {type(mission).__name__}")
    data = yaml.safe_load(text)
    record, sha256 = mission_record(data)  # what was read is what is validated and stored
    return dict(text=text, source=source, data=data, record=record, sha256=sha256)


def _flat(value, prefix=""):
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            out.update(_flat(v, f"{prefix}{k}."))
        return out
    return {prefix.rstrip("."): value}


def _check_format(out, settings):
    """Refuse a folder of another layout (before anything is written into it)."""
    out = pathlib.Path(out)
    version = settings.get("format", 1)
    if isinstance(version, int) and not isinstance(version, bool) and version > FORMAT:
        raise StudyError(f"{str(out)!r} was written by a newer version of uas-codesign-mdao "
                         f"(folder format {version}; this one reads {FORMAT}): use that one")
    if version == 2 and (out / "mission.yaml").exists():
        raise StudyError(
            f"{str(out)!r} was written by an earlier version of uas-codesign-mdao (folder "
            "format 2), whose flat model took the paper's written drag formula and no "
            "zero-lift angle and has no settings for them: it can be neither reported nor "
            "resumed; run it again (--drag-model paper --zero-lift-angle none gives that "
            "model)")
    if version not in READS or not (out / "mission.yaml").exists():
        raise StudyError(
            f"{str(out)!r} was written by an earlier version of uas-codesign-mdao that kept "
            "the mission by path only (no mission.yaml), and that file may have changed "
            "since: such a study can be neither reported nor resumed; run it again")


def _stored_mission(out, settings):
    """The study's own copy of its mission (parsed ``mission.yaml``), checked."""
    out = pathlib.Path(out)
    _check_format(out, settings)
    try:
        data = yaml.safe_load((out / "mission.yaml").read_text())
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        raise StudyError(f"{str(out / 'mission.yaml')!r} cannot be read ({exc})") from None
    stored = _load_json(out / "mission.json")
    if not isinstance(stored, dict) or "sha256" not in stored:
        raise StudyError(f"{str(out / 'mission.json')!r} is missing or corrupt")
    record, sha256 = mission_record(data)
    if sha256 != stored["sha256"]:
        theirs, ours = _flat(stored.get("mission") or {}), _flat(record)
        diff = sorted(k for k in set(theirs) | set(ours) if theirs.get(k) != ours.get(k))
        raise StudyError(
            f"the mission of {str(out)!r} (mission.yaml) reads differently with this version "
            f"of the code than when the study started (differs in: {', '.join(diff) or '?'}); "
            "use the versions in versions.json")
    return data


def _warn_versions(out):
    stored = _load_json(pathlib.Path(out) / "versions.json") or {}
    now = package_versions()
    changed = [f"{k} {stored.get(k)} -> {now[k]}" for k in now if stored.get(k) != now[k]]
    if changed:
        warnings.warn(f"{str(out)!r} was started with other versions ({', '.join(changed)}): "
                      "evaluations before and after this resume may differ", StudyWarning,
                      stacklevel=3)


class _FolderLock:
    """An exclusive lock on ``<out>/study.lock`` while a process works on the folder.

    A POSIX record lock (``lockf``): the kernel releases it when the process ends, killed
    or not, and forked evaluation workers do not inherit it. Not available on Windows
    (there the folder is unguarded).
    """

    def __init__(self, out):
        self.path = pathlib.Path(out) / "study.lock"
        self._fh = None

    def acquire(self):
        try:
            import fcntl
        except ImportError:  # pragma: no cover - Windows
            return
        try:
            fh = open(self.path, "a+")
        except OSError as exc:
            raise StudyError(f"cannot write {str(self.path)!r} ({exc.strerror or exc})") from None
        try:
            fcntl.lockf(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.seek(0)
            pid = fh.read().strip()
            fh.close()
            raise StudyError(f"{str(self.path.parent)!r} is in use by another process"
                             f"{f' (pid {pid})' if pid else ''}: wait until it ends, or stop "
                             "it") from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"{os.getpid()}\n")
        fh.flush()
        self._fh = fh

    def release(self):
        if self._fh is not None:
            import fcntl

            fcntl.lockf(self._fh, fcntl.LOCK_UN)
            self._fh.close()
            self._fh = None


# ------------------------------------------------------------- run, resume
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
        if _settings_path(out).exists():
            raise StudyError(f"{str(out)!r} already holds a study: use 'resume' or another "
                             "--out")
        check_output_folder(out)
        return _mission_copy(mission)

    copy = root_first(comm, check)
    settings["mission_source"] = copy["source"]
    # the model's own checks (mission, lattice, trajectory options) before the folder
    prob = _build(out, spec, copy["data"], False)
    lock = _FolderLock(out)

    def create():
        out.mkdir(parents=True, exist_ok=True)
        lock.acquire()
        if _settings_path(out).exists():  # another process made it meanwhile
            lock.release()
            raise StudyError(f"{str(out)!r} already holds a study: use 'resume' or another "
                             "--out")
        (out / "mission.yaml").write_text(copy["text"])
        write_checkpoint(out / "mission.json", {"sha256": copy["sha256"],
                                                "mission": copy["record"]})
        write_checkpoint(out / "versions.json", package_versions())
        write_checkpoint(_settings_path(out), settings)  # last: a study exists from here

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
    lock = _FolderLock(out)

    def read():
        try:
            settings = json.loads(_settings_path(out).read_text())
        except FileNotFoundError:
            raise StudyError(f"{str(out)!r} holds no study (no settings.json)") from None
        except OSError as exc:
            raise StudyError(f"cannot read {str(_settings_path(out))!r} "
                             f"({exc.strerror})") from None
        except json.JSONDecodeError as exc:
            raise StudyError(f"{str(_settings_path(out))!r} is corrupt ({exc})") from None
        _check_format(out, settings)
        lock.acquire()
        try:
            data = _stored_mission(out, settings)
            if (out / "driver.json").exists():
                # finished (the driver's results are written once, at its end)
                return settings, data, "complete", None
            _spec(out, settings)
            _warn_versions(out)
            # killed before the driver wrote its ledger: nothing was evaluated, start afresh
            started = (out / "ledger.jsonl").exists()
            cases = out / "cases.sql"
            if started:
                _drop_unstarted_case_files(out)
                cases = out / f"cases_resume{_resume_part(out)}.sql"
            return settings, data, started, cases
        except BaseException:
            lock.release()
            raise

    settings, data, started, cases = root_first(comm, read)
    if started == "complete":
        lock.release()
        summary = _load_json(out / "summary.json")
        if summary is None:
            raise StudyError(f"the study in {str(out)!r} is complete but its summary.json is "
                             f"missing or unreadable: 'uas-codesign report {out}' rebuilds it")
        return dict(summary, already_complete=True)
    try:
        spec = _spec(out, settings).replace(execution=execution)
        prob = _build(out, spec, data, started)
        return _execute(out, prob, cases, started, progress, figures)
    finally:
        lock.release()


def _drop_unstarted_case_files(out, wait=LOCK_WAIT):
    """Remove the case files of processes killed while their recorder was being set up.

    OpenMDAO's SqliteRecorder creates its tables one statement at a time, the
    ``metadata`` table after the case tables; a process killed before that leaves a
    file that holds no case and that no CaseReader opens, and so does one killed after
    the ``metadata`` row but before the variable maps the driver's start-up writes into
    it. Only such a file is removed, and only when that is proven: SQLite opens it, no
    other process holds a lock on it (this one takes SQLite's write lock, waiting up to
    ``wait`` s), it has only the recorder's tables, no row in any case table, and no
    ``metadata`` table or one whose ``conns`` were never written. A file SQLite
    reports as locked stops the resume (another process is using it); any other file
    SQLite cannot read is kept, with a warning.

    Raises
    ------
    StudyError
        A case file is locked by another process (nothing is removed).
    """
    for path in sorted(pathlib.Path(out).iterdir()):
        if not (_CASE_FILE.fullmatch(path.name) and path.is_file()):
            continue
        verdict, error = _case_file_verdict(path, wait)
        if verdict == "unstarted":
            path.unlink()
        elif verdict == "locked":
            raise StudyError(f"case file {str(path)!r} is locked by another process (SQLite: "
                             f"{error}); is it still running? Nothing was removed; resume "
                             "when it has ended")
        elif verdict == "unreadable":
            warnings.warn(f"case file {str(path)!r} is not readable (SQLite: {error}); kept "
                          "as it is", StudyWarning, stacklevel=2)


def _is_lock_error(exc):
    code = getattr(exc, "sqlite_errorcode", None)  # Python >= 3.11
    if code is not None:
        return code & 0xFF in (sqlite3.SQLITE_BUSY, sqlite3.SQLITE_LOCKED)
    return "locked" in str(exc) or "busy" in str(exc)


def _case_file_verdict(path, wait):
    """``('kept' | 'unstarted' | 'locked' | 'unreadable', SQLite error or None)``."""
    try:
        # mode=rw: never creates a file; a hot journal left by a killed writer is
        # rolled back on opening, as any SQLite reader does
        con = sqlite3.connect(pathlib.Path(path).resolve().as_uri() + "?mode=rw", uri=True,
                              timeout=wait, isolation_level=None)
    except sqlite3.Error as exc:
        return ("locked" if _is_lock_error(exc) else "unreadable"), exc
    try:
        con.execute("BEGIN IMMEDIATE")  # SQLite's write lock: no live writer holds one
        tables = {row[0] for row in con.execute(
            "SELECT name FROM sqlite_master WHERE type = 'table'")}
        if not tables <= _RECORDER_TABLES:
            return "kept", None
        if "metadata" in tables:
            # killed between the recorder's metadata row and its variable maps (conns,
            # written at the driver's start-up, before any case): no CaseReader opens it
            columns = {row[1] for row in con.execute("PRAGMA table_info(metadata)")}
            if "conns" not in columns or con.execute(
                    "SELECT count(*) FROM metadata WHERE conns IS NOT NULL").fetchone()[0]:
                return "kept", None
        rows = sum(con.execute(f'SELECT count(*) FROM "{name}"').fetchone()[0]
                   for name in tables - _METADATA_TABLES)
        return ("unstarted" if rows == 0 else "kept"), None
    except sqlite3.Error as exc:
        return ("locked" if _is_lock_error(exc) else "unreadable"), exc
    finally:
        con.close()  # rolls the (empty) transaction back


def _case_files(out):
    return sorted(p.name for p in pathlib.Path(out).iterdir() if _CASE_FILE.fullmatch(p.name))


def _resume_part(out):
    parts = [int(m.group(1)) for p in out.glob("cases_resume*.sql*")
             if (m := re.match(r"cases_resume(\d+)\.sql", p.name))]
    return 1 + max(parts, default=0)


def _spec(out, settings):
    """The study's specification, or a StudyError saying why its settings cannot run."""
    try:
        return study_spec(settings)
    except SpecError as exc:
        raise StudyError(f"the settings of {str(out)!r} cannot run ({exc})") from None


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
    previous = _load_json(out / "driver.json") or {}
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
        "case_files": _case_files(out),
    }
    write_checkpoint(out / "driver.json", results)
    return _report(out, figures)


def _load_json(path):
    try:
        return json.loads(pathlib.Path(path).read_text())
    except (OSError, json.JSONDecodeError):
        return None


def _front_dict(front):
    X, F = front.get("X", {}), front.get("F", {})
    if not X:
        return []
    n = len(next(iter(X.values())))
    return [{**{k: float(np.ravel(v[i])[0]) for k, v in X.items()},
             **{k: float(np.ravel(v[i])[0]) for k, v in F.items()}} for i in range(n)]


def choose_designs(front):
    """The two extremes and the knee of a two-objective front (rows of F).

    The knee is the design closest to the utopia point in objectives normalized by
    the front's range.

    Returns
    -------
    dict
        ``'best J_energy'``, ``'best J_time'``, ``'knee'`` -> row index.
    """
    F = np.asarray(front, dtype=float)
    span = np.maximum(F.max(axis=0) - F.min(axis=0), 1e-12)
    Z = (F - F.min(axis=0)) / span
    return {"best J_energy": int(np.argmin(F[:, 0])), "best J_time": int(np.argmin(F[:, 1])),
            "knee": int(np.argmin(np.linalg.norm(Z, axis=1)))}


# ------------------------------------------------------------------ report
def report(out, figures=True):
    """Rebuild ``summary.json``, ``table1.md`` and the figures of a study from its records.

    The default design and the chosen designs are solved with the folder's own copy of
    the mission (``mission.yaml``), never the file the study was started with.

    Returns
    -------
    dict
        The summary.
    """
    out = pathlib.Path(out)
    settings = _load_json(_settings_path(out))
    if settings is None or _load_json(out / "driver.json") is None:
        raise StudyError(f"{str(out)!r} holds no finished study (settings.json, driver.json)")
    _check_format(out, settings)
    lock = _FolderLock(out)
    lock.acquire()
    try:
        return _report(out, figures)
    finally:
        lock.release()


def _report(out, figures):
    settings = _load_json(_settings_path(out))
    results = _load_json(out / "driver.json")
    if settings is None or results is None:
        raise StudyError(f"{str(out)!r} holds no finished study (settings.json, driver.json)")
    mission = _stored_mission(out, settings)
    spec = _spec(out, settings)
    evals = results["evaluations"]
    feasible = [e for e in evals if e["success"] and all(g is not None and g <= 0
                                                         for g in e["G"])]
    F = np.array([e["F"] for e in feasible], dtype=float).reshape(-1, 2)
    front_idx = non_dominated(F) if len(F) else np.zeros(0, int)
    front = [feasible[i] for i in front_idx]
    front.sort(key=lambda e: e["F"][0])
    default = evaluate_design(NAMED_DESIGNS["default"], mission=mission, spec=spec)
    ref = np.asarray(results["ref_point"], dtype=float)
    pareto = [dict(zip(DESIGN_NAMES, e["x"]), J_energy=e["F"][0], J_time=e["F"][1],
                   index=e["index"]) for e in front]
    findings = list(default["findings"])
    alpha_max = load_mission(mission).limits.alpha_max
    for p in pareto:  # the flat model's level flight of every Pareto design (no solve)
        craft = analyze_aircraft({k: p[k] for k in DESIGN_NAMES}, mission=mission,
                                 **spec.aero.as_dict())
        p.update({name: craft[name][0] for name in PERFORMANCE if name in craft})
        for finding in sanity(p, alpha_max, f"Pareto design {p['index']} ({design_name(p)})"):
            warnings.warn(finding, FlatModelWarning, stacklevel=2)
            findings.append(finding)
    chosen = choose_designs([[p["J_energy"], p["J_time"]] for p in pareto]) if pareto else {}
    summary = {
        "default": {**{k: NAMED_DESIGNS["default"][k] for k in DESIGN_NAMES},
                    "J_energy": default["J_energy"], "J_time": default["J_time"],
                    "Cm_alpha": default["Cm_alpha"], "Cn_beta": default["Cn_beta"],
                    **{name: default[name] for name in PERFORMANCE}},
        "flat_model_findings": findings,
        "pareto": pareto,
        "chosen": {name: pareto[i] for name, i in chosen.items()},
        "n_evaluations": len(evals),
        "n_failed": sum(not e["success"] for e in evals),
        "n_infeasible": sum(e["success"] for e in evals) - len(feasible),
        "hypervolume": hypervolume(np.array([[p["J_energy"], p["J_time"]] for p in pareto]),
                                   ref) if pareto else 0.0,
        "ref_point": ref.tolist(),
        "seed": spec.driver.seed,
        **{k: v for k, v in spec.aero.as_dict().items() if k != "lattice"},
        "spec_sha256": spec.sha256(),
        "mission_sha256": (_load_json(out / "mission.json") or {}).get("sha256"),
        "versions": _load_json(out / "versions.json"),
        "wall_time_s": results["wall_time_s"],
        "case_files": results["case_files"],
        "dominates_default": [p["index"] for p in pareto
                              if p["J_energy"] < default["J_energy"]
                              and p["J_time"] < default["J_time"]],
    }
    write_checkpoint(out / "summary.json", summary)
    (out / "table1.md").write_text(table1(summary))
    if figures:
        _figures(out, summary, results, default, mission, spec)
    return summary


def table1(summary):
    """The paper's Table I for the default design and the chosen Pareto designs.

    With the flat model's lift-to-drag ratios beside the objectives (level flight at
    22 m/s, and the best), where the study reports them.
    """
    d = summary["default"]
    rows = [("default", d)] + list(summary["chosen"].items())
    lines = ["| design | taper | sweep_le [deg] | twist_tip [deg] | f_C | J1 = J_energy [N s] "
             "| J2 = J_time [s] | J1 vs default | J2 vs default | L/D at 22 m/s | best L/D |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, r in rows:
        dj1 = (r["J_energy"] / d["J_energy"] - 1) if d["J_energy"] == d["J_energy"] else np.nan
        dj2 = (r["J_time"] / d["J_time"] - 1) if d["J_time"] == d["J_time"] else np.nan
        ld = [f"{r[k]:.2f}" if k in r else "-" for k in ("LD_cruise", "LD_max")]
        lines.append(f"| {name} | {r['taper']:.3f} | {r['sweep_le']:.2f} | "
                     f"{r['twist_tip']:.2f} | {r['control_fraction']:.3f} | "
                     f"{r['J_energy']:.2f} | {r['J_time']:.3f} | {dj1:+.1%} | {dj2:+.1%} | "
                     f"{ld[0]} | {ld[1]} |")
    return "\n".join(lines) + "\n"


def _figures(out, summary, results, default, mission, spec):
    from . import plots

    evals = [dict(phase=e["phase"], F=e["F"], success=e["success"],
                  feasible=e["success"] and all(g is not None and g <= 0 for g in e["G"]))
             for e in results["evaluations"]]
    front = np.array([[p["J_energy"], p["J_time"]] for p in summary["pareto"]]).reshape(-1, 2)
    predicted = np.array([[p["J_energy"], p["J_time"]] for p in results["predicted_front"]
                          ]).reshape(-1, 2)
    chosen = {name: (p["J_energy"], p["J_time"]) for name, p in summary["chosen"].items()}
    plots.pareto_plot(out / "pareto.png", evals, front, predicted,
                      (default["J_energy"], default["J_time"]), chosen)
    plots.hypervolume_plot(out / "hypervolume.png", results["hv_history"])
    designs = {"default": summary["default"], **summary["chosen"]}
    plots.planform_plot(out / "planforms.png", designs)
    flown = load_mission(mission)
    solved = {"default": default}
    optima = _ledger_optima(out, [p["index"] for p in summary["chosen"].values()])
    for name, p in summary["chosen"].items():
        # from the optima the run found for this design (a few iterations), if kept
        solved[name] = evaluate_design({k: p[k] for k in DESIGN_NAMES}, mission=mission,
                                       initial_guess=optima.get(p["index"]), spec=spec)
    for objective in ("efficiency", "effectiveness"):
        trajectories = {name: r[f"{objective}_result"] for name, r in solved.items()
                        if r["success"]}
        plots.trajectory_plot(out / f"trajectories_{objective}.png", trajectories,
                              [t.position for t in flown.targets], flown.inlet,
                              flown.outlet, title=f"{objective} optimum")


def _ledger_optima(out, indices):
    """The trajectory optima the ledger keeps for evaluations ``indices`` (warm starts).

    ``{index: {'efficiency': optimum, 'effectiveness': optimum}}``; a study run with
    cold starts keeps none.
    """
    wanted, found = set(indices), {}
    try:
        lines = (out / "ledger.jsonl").read_text().splitlines()
    except OSError:
        return found
    for line in lines:
        if not wanted or '"done"' not in line[:40]:
            continue
        try:
            rec = json.loads(line)
        except json.JSONDecodeError:
            continue
        if rec.get("index") in wanted and rec.get("carry"):
            carry = decode_value(rec["carry"])
            found[rec["index"]] = {objective: carry[f"trajectories.{objective}.optimum"]
                                   for objective in ("efficiency", "effectiveness")
                                   if f"trajectories.{objective}.optimum" in carry}
    return found


class ProgressBar:
    """One-line progress display for the driver's callback (stderr)."""

    def __init__(self, stream=None, width=30):
        self.stream = stream or sys.stderr
        self.width = width
        self.t0 = time.perf_counter()
        self.fresh = 0

    def __call__(self, driver, entry):
        """Redraw the line after one evaluation."""
        evaluations = driver.evaluations
        done = len(evaluations)
        total = max(driver.budget, done)
        if not entry.get("resumed"):
            self.fresh += 1
        elapsed = time.perf_counter() - self.t0
        rate = elapsed / self.fresh if self.fresh else 0.0
        eta = rate * (total - done)
        filled = int(self.width * done / total)
        F = np.array([np.asarray(e["F"], dtype=float) for e in evaluations]).reshape(done, -1)
        feas = np.array([bool(e["success"]) and bool(np.all(np.nan_to_num(
            np.asarray(e["G"], dtype=float), nan=1.0) <= 0.0)) for e in evaluations], bool)
        best = (f"best J_energy {np.nanmin(F[feas, 0]):.1f} N s, J_time "
                f"{np.nanmin(F[feas, 1]):.2f} s" if np.any(feas) else "no feasible design yet")
        hv = f"HV {driver.hv_history[-1]:.4g}  " if driver.hv_history else ""
        failed = sum(not e["success"] for e in evaluations)
        self.stream.write(f"\r[{'#' * filled}{'.' * (self.width - filled)}] {done}/{total} "
                          f"ETA {int(eta // 60)}m{int(eta % 60):02d}s  {hv}{best}"
                          f"  failed {failed}   ")
        self.stream.flush()

    def close(self):
        """End the progress line."""
        self.stream.write("\n")
        self.stream.flush()
