"""Helpers shared by the benchmark scripts (run from the repository root)."""

import subprocess


def git_commit():
    """The checked-out commit, for a benchmark's JSON record ('unknown' outside git)."""
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _tree_state():
    """The commit checked out when the benchmark started, and whether files differed."""
    commit = git_commit()
    try:
        changed = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                                 capture_output=True, text=True, check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        changed = ""
    return commit, bool(changed)


# read when a benchmark imports this module, i.e. when it starts, not when it writes
START_COMMIT, START_DIRTY = _tree_state()

PACKAGES = ("numpy", "scipy", "openmdao", "smt", "pymoo", "casadi", "botorch", "torch")


def machine():
    """Facts of this machine a benchmark's figures depend on, with package versions."""
    import importlib.metadata
    import os
    import platform

    versions = {}
    for name in PACKAGES:
        try:
            versions[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            pass
    return dict(cpus=os.cpu_count(), platform=platform.platform(),
                python=platform.python_version(), load_average=list(os.getloadavg()),
                **versions)


def write_record(path, benchmark, settings, rows, **extra):
    """Write a benchmark's JSON record (commit, date, machine, settings, rows, extra).

    ``path`` None writes nothing; the documentation renders these records
    (``docs/records.py``), so a page shows what the benchmark measured last.
    """
    import datetime
    import json
    import pathlib
    import sys

    if path is None:
        return None
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    record = dict(benchmark=benchmark, commit=START_COMMIT, uncommitted_changes=START_DIRTY,
                  date=datetime.datetime.now(datetime.timezone.utc).isoformat(
                      timespec="seconds"),
                  machine=machine(),
                  settings=dict(settings, command=" ".join(["python3"] + sys.argv)),
                  rows=rows, **extra)
    path.write_text(json.dumps(record, indent=1, default=float) + "\n")
    return path
