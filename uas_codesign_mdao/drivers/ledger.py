"""The driver's append-only evaluation ledger and its atomic checkpoint.

OpenMDAO's SqliteRecorder starts a new file on every run and cannot append, so a
crashed run's evaluations would be lost to a resume. The ledger is a JSON-lines file:
a header with the problem's signature, then a ``start`` record before and a ``done``
record after every evaluation, each flushed and fsync'ed. Reading it back gives every
finished evaluation and the one in flight.

A ``start`` record holds the design on the unit cube of the design variables' bounds;
a ``done`` record holds the objectives ``F`` and the constraints ``G`` (as ``g <= 0``,
``g = value - upper`` or ``lower - value``) in model units, the objectives' and
constraints' own units before driver scaling (JSON ``null`` for NaN), with the
``success`` flag and message. What the driver optimized follows from them and the
scalers and adders, which are part of the header's signature: a resume with other
scaling, or of a ledger written before the driver honoured scaling (its signature has
no ``scaling``), is refused.
"""

import base64
import dataclasses
import json
import os
import pathlib
import tempfile
import zlib

import numpy as np

#: options that had a single allowed value and are gone: a ledger written with them at
#: that value resumes (they never changed a result)
RETIRED_OPTIONS = {"acquisition": "ehvi", "constraint_handling": "pof"}
_NOT_RETIRED = object()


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


def encode_value(value):
    """A model value as JSON, exactly: arrays as zlib-compressed base64 of their bytes.

    For the warm-start values a ``done`` record carries (``carry``): dicts, lists,
    numbers, strings, None and numpy arrays, nested; :func:`decode_value` returns an
    equal value, arrays bit for bit (a resume must start from the same point).
    """
    if isinstance(value, np.ndarray):
        data = np.ascontiguousarray(value)
        return {"__ndarray__": base64.b64encode(zlib.compress(data.tobytes(), 6)).decode(),
                "dtype": data.dtype.str, "shape": list(data.shape)}
    if isinstance(value, dict):
        if "__ndarray__" in value:
            raise ValueError("a carried dict must not have the key '__ndarray__'")
        return {str(k): encode_value(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [encode_value(v) for v in value]
    if isinstance(value, np.generic):
        return encode_value(value.item())
    if value is None or isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        # JSON has no NaN or inf: as a 0-d array, exactly
        return value if np.isfinite(value) else encode_value(np.array(value))
    raise TypeError(f"cannot record a value of type {type(value).__name__} in the ledger")


def decode_value(value):
    """The inverse of :func:`encode_value`."""
    if isinstance(value, dict):
        if "__ndarray__" in value:
            raw = zlib.decompress(base64.b64decode(value["__ndarray__"]))
            return np.frombuffer(raw, dtype=np.dtype(value["dtype"])).reshape(
                value["shape"]).copy()
        return {k: decode_value(v) for k, v in value.items()}
    if isinstance(value, list):
        return [decode_value(v) for v in value]
    return value


def _records(path):
    """The records of a ledger file (a torn last line ignored), its header checked."""
    path = pathlib.Path(path)
    try:
        lines = path.read_text().splitlines()
    except OSError as exc:
        raise LedgerError(f"cannot read ledger {str(path)!r}: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise LedgerError(f"ledger {str(path)!r} is not text (corrupted?)") from None
    records = []
    for number, line in enumerate(lines, 1):
        try:
            records.append(json.loads(line))
        except json.JSONDecodeError:
            if number == len(lines):
                break  # a torn last line from the crash: ignore it
            raise LedgerError(f"ledger {str(path)!r} line {number} is corrupt") from None
    if not records or not isinstance(records[0], dict) or records[0].get(
            "event") != "header" or "signature" not in records[0]:
        raise LedgerError(f"{str(path)!r} is not a driver ledger (no header)")
    return records


def _index(records, path):
    """``(started, done)`` by evaluation index, accepting only what a driver could write."""
    where = f"ledger {str(path)!r}"
    started, done = {}, {}
    for number, rec in enumerate(records, 2):
        event = rec.get("event") if isinstance(rec, dict) else None
        needed = {"start": ("index", "phase", "x"),
                  "done": ("index", "phase", "F", "G", "success", "msg")}.get(event)
        if needed is None or any(key not in rec for key in needed):
            raise LedgerError(f"{where} line {number} is not a start or done record "
                              "(edited or corrupted?)")
        index = rec["index"]
        if not isinstance(index, int) or index < 0:
            raise LedgerError(f"{where} line {number}: bad evaluation index {index!r}")
        if event == "start":
            if index in started:
                if started[index]["x"] == rec["x"]:
                    continue  # restarted in flight (earlier versions wrote it again)
                raise LedgerError(f"{where} line {number}: evaluation {index} started "
                                  "twice, with different designs")
            if index != len(started):
                raise LedgerError(f"{where} line {number}: evaluation {index} starts "
                                  f"after {len(started)} evaluations (records missing)")
            started[index] = rec
        else:
            if index not in started:
                raise LedgerError(f"{where} line {number}: evaluation {index} finished "
                                  "but never started")
            if index in done:
                raise LedgerError(f"{where} line {number}: evaluation {index} finished "
                                  "twice")
            done[index] = rec
    return started, done


@dataclasses.dataclass(frozen=True)
class LedgerRecords:
    """A ledger file as read, checked as a resume checks it (:func:`read_ledger`).

    Attributes
    ----------
    signature : dict
        The header's signature (design variables, responses, options, metadata).
    started, done : dict
        Evaluation index -> its ``start`` record (``phase``, unit-cube design ``x``) and
        its ``done`` record (``F``, ``G`` in model units, JSON null for NaN,
        ``success``, ``msg``; ``carry`` when warm starts are recorded).
    """

    signature: dict
    started: dict
    done: dict

    @property
    def in_flight(self):
        """The indices started but not finished (what a crash interrupted)."""
        return sorted(set(self.started) - set(self.done))

    def carry(self, index):
        """The warm-start values evaluation ``index`` carried (decoded), or None."""
        record = self.done.get(index, {})
        return decode_value(record["carry"]) if record.get("carry") else None


def read_ledger(path):
    """Read a driver's ledger without changing it (for reports, resumes and tests).

    Raises
    ------
    LedgerError
        The file is not a ledger a driver could have written (message says why).
    """
    records = _records(path)
    started, done = _index(records[1:], path)
    return LedgerRecords(signature=records[0]["signature"], started=started, done=done)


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
        records = _records(self.path)
        theirs = {k: v for k, v in records[0]["signature"].items()
                  if RETIRED_OPTIONS.get(k, _NOT_RETIRED) != v}
        if theirs != self.signature:
            diff = sorted(k for k in set(theirs) | set(self.signature)
                          if theirs.get(k) != self.signature.get(k))
            raise LedgerError(f"restart_from {str(self.path)!r}: the ledger belongs to a "
                              f"different problem or settings (differs in: {', '.join(diff)})")
        self.started, self.done = _index(records[1:], self.path)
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


def _umask():
    """The process's file-creation mask (read by setting it, then restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_checkpoint(path, state):
    """Write ``state`` as JSON atomically (temporary file, fsync, rename).

    The file gets the permissions ``open`` would give it (0666 less the umask), not
    the temporary file's private 0600.
    """
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    os.fchmod(fd, 0o666 & ~_umask())
    with os.fdopen(fd, "w") as fh:
        json.dump(_clean(state), fh)
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


class LedgerView:
    """What another MPI process's :class:`Ledger` read (rank 0 alone writes the file)."""

    def __init__(self, started, done):
        self.started, self.done = dict(started), dict(done)
