"""The OpenMDAO case files of a study and those a killed process left unstarted.

An unstarted file is removed by the next resume, and only when that is proven.
"""

import pathlib
import re
import sqlite3
import warnings

from .folder import StudyError, StudyWarning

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


def drop_unstarted_case_files(out, wait=LOCK_WAIT):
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
        verdict, error = case_file_verdict(path, wait)
        if verdict == "unstarted":
            path.unlink()
        elif verdict == "locked":
            raise StudyError(f"case file {str(path)!r} is locked by another process (SQLite: "
                             f"{error}); is it still running? Nothing was removed; resume "
                             "when it has ended")
        elif verdict == "unreadable":
            warnings.warn(f"case file {str(path)!r} is not readable (SQLite: {error}); kept "
                          "as it is", StudyWarning, stacklevel=2)


def is_lock_error(exc):
    """Whether an SQLite error says another process holds the file locked."""
    code = getattr(exc, "sqlite_errorcode", None)  # Python >= 3.11
    if code is not None:
        return code & 0xFF in (sqlite3.SQLITE_BUSY, sqlite3.SQLITE_LOCKED)
    return "locked" in str(exc) or "busy" in str(exc)


def case_file_verdict(path, wait):
    """``('kept' | 'unstarted' | 'locked' | 'unreadable', SQLite error or None)``."""
    try:
        # mode=rw: never creates a file; a hot journal left by a killed writer is
        # rolled back on opening, as any SQLite reader does
        con = sqlite3.connect(pathlib.Path(path).resolve().as_uri() + "?mode=rw", uri=True,
                              timeout=wait, isolation_level=None)
    except sqlite3.Error as exc:
        return ("locked" if is_lock_error(exc) else "unreadable"), exc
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
        return ("locked" if is_lock_error(exc) else "unreadable"), exc
    finally:
        con.close()  # rolls the (empty) transaction back


def case_files(out):
    """The names of the case files in folder ``out``, sorted."""
    return sorted(p.name for p in pathlib.Path(out).iterdir() if _CASE_FILE.fullmatch(p.name))


def resume_part(out):
    """The number of the next resumed part's case file (``cases_resume<N>.sql``)."""
    parts = [int(m.group(1)) for p in out.glob("cases_resume*.sql*")
             if (m := re.match(r"cases_resume(\d+)\.sql", p.name))]
    return 1 + max(parts, default=0)
