"""The driver's append-only evaluation ledger and its atomic checkpoint.

OpenMDAO's SqliteRecorder starts a new file on every run and cannot append, so a
crashed run's evaluations would be lost to a resume. The ledger is a JSON-lines file:
a header with the problem's signature, then a ``start`` record before and a ``done``
record after every evaluation, each flushed and fsync'ed. Reading it back gives every
finished evaluation and the one in flight.
"""

import json
import os
import pathlib
import tempfile

import numpy as np


class LedgerError(RuntimeError):
    """The ledger cannot be used to resume this run (message says why)."""


def _clean(value):
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.ndarray):
        return _clean(value.tolist())
    if isinstance(value, (np.floating, float)):
        value = float(value)
        return value if np.isfinite(value) else None  # JSON has no NaN
    if isinstance(value, (np.integer,)):
        return int(value)
    return value


class Ledger:
    """Append-only, fsync'ed JSON-lines record of a run's evaluations.

    Parameters
    ----------
    path : str or path
    signature : dict
        What must be equal for a resume (design variables, responses, options, seed).
    resume : bool
        Keep and read an existing file (checking the signature) instead of starting
        a new one.
    """

    def __init__(self, path, signature, resume=False):
        self.path = pathlib.Path(path)
        self.signature = _clean(signature)
        self.started, self.done = {}, {}
        if resume:
            self._read()
        else:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with open(self.path, "w") as fh:
                self._write(fh, {"event": "header", "signature": self.signature})

    def _read(self):
        try:
            lines = self.path.read_text().splitlines()
        except OSError as exc:
            raise LedgerError(f"cannot read ledger {str(self.path)!r}: {exc.strerror}") from None
        records = []
        for number, line in enumerate(lines, 1):
            try:
                records.append(json.loads(line))
            except json.JSONDecodeError:
                if number == len(lines):
                    break  # a torn last line from the crash: ignore it
                raise LedgerError(f"ledger {str(self.path)!r} line {number} is corrupt") from None
        if not records or records[0].get("event") != "header":
            raise LedgerError(f"{str(self.path)!r} is not a driver ledger (no header)")
        theirs = records[0]["signature"]
        if theirs != self.signature:
            diff = sorted(k for k in set(theirs) | set(self.signature)
                          if theirs.get(k) != self.signature.get(k))
            raise LedgerError(f"restart_from {str(self.path)!r}: the ledger belongs to a "
                              f"different problem or settings (differs in: {', '.join(diff)})")
        for rec in records[1:]:
            if rec["event"] == "start":
                self.started[rec["index"]] = rec
            elif rec["event"] == "done":
                self.done[rec["index"]] = rec
        # continue appending after the last complete line
        with open(self.path, "w") as fh:
            for rec in records:
                fh.write(json.dumps(rec) + "\n")
            fh.flush()
            os.fsync(fh.fileno())

    @staticmethod
    def _write(fh, record):
        fh.write(json.dumps(_clean(record)) + "\n")
        fh.flush()
        os.fsync(fh.fileno())

    def append(self, record):
        """Append one record durably."""
        with open(self.path, "a") as fh:
            self._write(fh, record)
        target = self.started if record["event"] == "start" else self.done
        target[record["index"]] = _clean(record)


def write_checkpoint(path, state):
    """Write ``state`` as JSON atomically (temporary file, fsync, rename)."""
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(_clean(state), fh)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


class LedgerView:
    """What another MPI process's :class:`Ledger` read (rank 0 alone writes the file)."""

    def __init__(self, started, done):
        self.started, self.done = dict(started), dict(done)
