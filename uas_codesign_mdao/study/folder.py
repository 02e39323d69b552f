"""The study folder: its settings, its own copy of the mission, versions and lock."""

import importlib.metadata
import importlib.resources
import json
import os
import pathlib
import platform
import tempfile
import warnings

import yaml

from ..codesign import DESIGN_UNITS, mission_record
from ..flight.mission import load_mission
from ..spec import CodesignSpec, SpecError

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


class StudyError(RuntimeError):
    """The output folder cannot be used (message says why)."""


class StudyWarning(UserWarning):
    """Something about a study the user should know; the work goes on."""


def settings_path(out):
    """The study's ``settings.json``."""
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


def mission_copy(mission):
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


def check_format(out, settings):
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


def stored_mission(out, settings):
    """The study's own copy of its mission (parsed ``mission.yaml``), checked."""
    out = pathlib.Path(out)
    check_format(out, settings)
    try:
        data = yaml.safe_load((out / "mission.yaml").read_text())
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        raise StudyError(f"{str(out / 'mission.yaml')!r} cannot be read ({exc})") from None
    stored = load_json(out / "mission.json")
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


def warn_versions(out):
    """Warn (StudyWarning) when the study was started with other package versions."""
    stored = load_json(pathlib.Path(out) / "versions.json") or {}
    now = package_versions()
    changed = [f"{k} {stored.get(k)} -> {now[k]}" for k in now if stored.get(k) != now[k]]
    if changed:
        warnings.warn(f"{str(out)!r} was started with other versions ({', '.join(changed)}): "
                      "evaluations before and after this resume may differ", StudyWarning,
                      stacklevel=3)


class FolderLock:
    """An exclusive lock on ``<out>/study.lock`` while a process works on the folder.

    A POSIX record lock (``lockf``): the kernel releases it when the process ends, killed
    or not, and forked evaluation workers do not inherit it. Not available on Windows
    (there the folder is unguarded).
    """

    def __init__(self, out):
        self.path = pathlib.Path(out) / "study.lock"
        self._fh = None

    def acquire(self):
        """Lock the folder, or raise StudyError naming the process that holds it."""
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
        """Unlock the folder (nothing when it is not locked)."""
        if self._fh is not None:
            import fcntl

            fcntl.lockf(self._fh, fcntl.LOCK_UN)
            self._fh.close()
            self._fh = None


def load_json(path):
    """A JSON file's value, or None when it is missing or unreadable."""
    try:
        return json.loads(pathlib.Path(path).read_text())
    except (OSError, json.JSONDecodeError):
        return None


def spec_of(out, settings):
    """The study's specification, or a StudyError saying why its settings cannot run."""
    try:
        return study_spec(settings)
    except SpecError as exc:
        raise StudyError(f"the settings of {str(out)!r} cannot run ({exc})") from None
