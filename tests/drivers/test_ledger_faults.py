"""A corrupted, truncated or foreign ledger gives a clear error, never a wrong resume."""

import json

import numpy as np
import pytest

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.ledger import LedgerError, encode_value, read_ledger
from uas_codesign_mdao.drivers.problems import build_problem

# the paper's kernel alone (corr='auto' fits three): a test of bookkeeping, not of search
OPTIONS = dict(n_initial=8, max_infill=3, seed=5, ref_point=(11.0, 11.0), n_validate=0,
               front_generations=10, corr="matern52")


def _run(**options):
    driver = MultiObjectiveBayesianDriver(**{**OPTIONS, **options})
    prob, comp = build_problem("zdt1", driver)
    prob.run_driver()
    return driver, comp


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    path = tmp_path_factory.mktemp("ledger") / "ledger.jsonl"
    driver, _ = _run(ledger_file=str(path))
    return path, path.read_text().splitlines(), driver


def _lines_without(lines, event, index):
    return [ln for ln in lines if not (json.loads(ln).get("event") == event
                                       and json.loads(ln).get("index") == index)]


def _find(lines, event, index):
    return next(ln for ln in lines if json.loads(ln).get("event") == event
                and json.loads(ln).get("index") == index)


def _done_before_start(lines):
    done = _find(lines, "done", 0)
    rest = [ln for ln in lines[1:] if ln != done]
    return lines[:1] + [done] + rest


def _edit(record_lines, index, key, value):
    out = []
    for ln in record_lines:
        rec = json.loads(ln)
        if rec.get("index") == index and rec.get("event") == "start":
            rec[key] = value
        out.append(json.dumps(rec))
    return out


@pytest.mark.parametrize("mutate, message", [
    (lambda lines: lines[:5] + ["{not json"] + lines[5:], r"line 6 is corrupt"),
    (lambda lines: [], r"is not a driver ledger \(no header\)"),
    (lambda lines: ['[1, 2, 3]'] + lines[1:], r"is not a driver ledger"),
    (lambda lines: _lines_without(lines, "start", 3), r"evaluation 4 starts after 3"),
    (lambda lines: lines + [_find(lines, "done", 0)], r"evaluation 0 finished twice"),
    (lambda lines: lines + [json.dumps({**json.loads(_find(lines, "start", 1)),
                                        "x": [0.5, 0.5, 0.5, 0.5]})],
     r"evaluation 1 started twice, with different designs"),
    (_done_before_start, r"evaluation 0 finished but never started"),
    (lambda lines: lines[:3] + ['{"event": "done", "index": 1}'] + lines[3:],
     r"line 4 is not a start or done record"),
    # cut short: the checkpoint knows 11 evaluations finished
    (lambda lines: lines[:-6], r"is truncated: its checkpoint counts 11 finished"),
    (lambda lines: _edit(lines, 2, "x", [0.5, 7.0]), r"evaluation 2 has no valid design"),
])
def test_bad_ledgers_are_refused_with_a_clear_message(finished, tmp_path, mutate, message):
    path, lines, _ = finished
    target = tmp_path / "ledger.jsonl"
    target.write_text("\n".join(mutate(list(lines))) + "\n")
    (tmp_path / "ledger.checkpoint.json").write_text(
        path.with_suffix(".checkpoint.json").read_text())
    with pytest.raises(LedgerError, match=message):
        _run(restart_from=str(target))


def test_binary_garbage_and_a_missing_file(tmp_path):
    garbage = tmp_path / "ledger.jsonl"
    garbage.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(LedgerError, match=r"is not text"):
        _run(restart_from=str(garbage))
    with pytest.raises(LedgerError, match=r"cannot read ledger .*missing\.jsonl"):
        _run(restart_from=str(tmp_path / "missing.jsonl"))


def test_a_torn_last_line_is_the_crash_and_resumes_exactly(finished, tmp_path):
    path, lines, reference = finished
    # killed while writing evaluation 9's done record: 9 must be evaluated again
    torn = [ln for ln in lines if json.loads(ln).get("index", -1) < 9
            or json.loads(ln).get("event") == "header"]
    torn += [_find(lines, "start", 9), _find(lines, "start", 10),
             _find(lines, "done", 9)[:25]]
    target = tmp_path / "ledger.jsonl"
    target.write_text("\n".join(torn))
    driver, comp = _run(restart_from=str(target))
    assert comp.evaluations == 2  # evaluation 9 again, and 10
    X = np.array([e["x"] for e in driver.evaluations])
    np.testing.assert_allclose(X, [e["x"] for e in reference.evaluations], rtol=0, atol=0)
    F = np.array([e["F"] for e in driver.evaluations])
    np.testing.assert_allclose(F, [e["F"] for e in reference.evaluations], rtol=1e-12)


def test_read_ledger_reads_what_the_driver_wrote_and_changes_nothing(finished, tmp_path):
    path, lines, driver = finished
    ledger = read_ledger(path)
    assert path.read_text().splitlines() == lines  # read only
    assert sorted(ledger.done) == sorted(ledger.started) == list(range(11))
    assert ledger.in_flight == [] and ledger.signature == json.loads(lines[0])["signature"]
    for entry in driver.evaluations:
        done = ledger.done[entry["index"]]
        np.testing.assert_array_equal(done["F"], entry["F"])
        np.testing.assert_array_equal(ledger.started[entry["index"]]["x"], entry["x"])
        assert ledger.carry(entry["index"]) is None  # no warm starts in this run
    # a crash: the torn last line is ignored, the evaluation in flight is named
    torn = tmp_path / "torn.jsonl"
    cut = [ln for ln in lines if json.loads(ln).get("index", -1) < 9
           or json.loads(ln).get("event") == "header"] + [_find(lines, "start", 9),
                                                          _find(lines, "done", 9)[:25]]
    torn.write_text("\n".join(cut))
    assert read_ledger(torn).in_flight == [9]
    # the warm-start values a done record carries, decoded bit for bit
    carried = tmp_path / "carry.jsonl"
    optimum = np.linspace(0.0, 1.0, 7) / 3.0
    done = {**json.loads(_find(lines, "done", 0)), "carry": encode_value({"a.b": optimum})}
    carried.write_text("\n".join([*lines[:1], _find(lines, "start", 0), json.dumps(done)]))
    np.testing.assert_array_equal(read_ledger(carried).carry(0)["a.b"], optimum)
    # what a resume refuses, the reader refuses too, with the same message
    bad = tmp_path / "bad.jsonl"
    bad.write_text("\n".join(lines + [_find(lines, "done", 0)]))
    with pytest.raises(LedgerError, match="evaluation 0 finished twice"):
        read_ledger(bad)


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_checkpoints_get_the_permissions_the_umask_gives(tmp_path, umask):
    """Atomic JSON files (settings, summary, checkpoints) are created with 0666 less the
    umask, like any file the user writes, not the temporary file's private 0600."""
    import os

    from uas_codesign_mdao.drivers.ledger import write_checkpoint

    old = os.umask(umask)
    try:
        write_checkpoint(tmp_path / "state.json", {"a": 1})
        with open(tmp_path / "plain.json", "w") as fh:
            fh.write("{}")
    finally:
        os.umask(old)
    mode = (tmp_path / "state.json").stat().st_mode & 0o777
    assert mode == 0o666 & ~umask == (tmp_path / "plain.json").stat().st_mode & 0o777
    assert json.loads((tmp_path / "state.json").read_text()) == {"a": 1}


@pytest.mark.parametrize("acquisition, resumes", [("ehvi", True), ("qnehvi", False)])
def test_a_ledger_with_the_retired_single_value_options_resumes(finished, tmp_path,
                                                                 acquisition, resumes):
    """Ledgers written when ``acquisition`` and ``constraint_handling`` were options (each
    with one allowed value) still resume; any other value was never this driver's."""
    path, lines, reference = finished
    header = json.loads(lines[0])
    header["signature"].update(acquisition=acquisition, constraint_handling="pof")
    target = tmp_path / "ledger.jsonl"
    target.write_text("\n".join([json.dumps(header)] + lines[1:]))
    if not resumes:
        with pytest.raises(LedgerError, match=r"differs in: acquisition"):
            _run(restart_from=str(target))
        return
    driver, comp = _run(restart_from=str(target))
    assert comp.evaluations == 0  # every evaluation from the ledger
    np.testing.assert_array_equal([e["F"] for e in driver.evaluations],
                                  [e["F"] for e in reference.evaluations])
