"""The study folder: self-contained (its own copy of the mission), nothing half-made, case
files of killed processes removed only when that is proven, one process at a time."""

import json
import shutil
import sqlite3
import subprocess
import sys
import textwrap
from types import SimpleNamespace

import numpy as np
import openmdao
import openmdao.api as om
import pytest
import yaml

from uas_codesign_mdao import study
from uas_codesign_mdao.aero import NAMED_DESIGNS
from uas_codesign_mdao.codesign import (
    build_codesign_problem,
    evaluate_design,
    ledger_metadata,
    mission_record,
)
from uas_codesign_mdao.drivers.ledger import LedgerError
from uas_codesign_mdao.flight.mission import MissionError
from uas_codesign_mdao.spec import CodesignSpec
from uas_codesign_mdao.study import StudyError, StudyWarning

# small but real: the fewest designs the linear Kriging trend takes, a coarse lattice
DRIVER = dict(n_initial=6, max_infill=1, n_validate=0, seed=1)
SMALL = dict(**DRIVER, lattice=(6, 16), progress=False, figures=False)
N = 6 + 1


def _survey_text():
    import importlib.resources

    return importlib.resources.files("uas_codesign_mdao").joinpath(
        "missions/survey.yaml").read_text()


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A finished study whose mission file was edited afterwards (a heavier vehicle)."""
    root = tmp_path_factory.mktemp("study")
    mission = root / "my_mission.yaml"
    text = "# my copy of the survey\n" + _survey_text()
    mission.write_text(text)
    summary = study.run(root / "run", mission=mission, **SMALL)
    evaluations = json.loads((root / "run" / "driver.json").read_text())["evaluations"]
    edited = yaml.safe_load(text)
    edited["vehicle"]["mass"] = 2.75
    mission.write_text(yaml.safe_dump(edited))
    return SimpleNamespace(folder=root / "run", mission=mission, text=text, summary=summary,
                           evaluations=evaluations)


def _copy(finished, tmp_path):
    folder = tmp_path / "copy"
    shutil.copytree(finished.folder, folder)
    return folder


def test_the_folder_keeps_the_mission_as_given_and_the_versions(finished):
    folder = finished.folder
    assert (folder / "mission.yaml").read_text() == finished.text  # comment included
    stored = json.loads((folder / "mission.json").read_text())
    record, sha256 = mission_record(yaml.safe_load(finished.text))
    assert stored == {"sha256": sha256, "mission": record}
    assert record["targets"][0]["position"] == [30.0, 40.0, 5.0]
    assert record["limits"]["alpha_max"] == pytest.approx(np.radians(15.0), rel=1e-15)
    versions = json.loads((folder / "versions.json").read_text())
    assert versions == study.package_versions()
    assert versions["numpy"] == np.__version__
    assert versions["openmdao"] == openmdao.__version__
    assert set(versions) == {"python", *study.PACKAGES}
    settings = json.loads((folder / "settings.json").read_text())
    assert settings["format"] == study.FORMAT
    assert settings["mission_source"] == str(finished.mission.resolve())
    assert finished.summary["mission_sha256"] == sha256


def test_report_after_the_mission_file_was_edited_gives_the_same_numbers(finished, tmp_path):
    folder = _copy(finished, tmp_path)
    (folder / "summary.json").unlink()
    rebuilt = study.report(folder, figures=False)
    for key in ("default", "pareto", "chosen", "hypervolume", "dominates_default"):
        assert rebuilt[key] == finished.summary[key], key
    assert (folder / "table1.md").read_text() == study.table1(finished.summary)
    # the edit matters: 10 % more mass costs the default design more energy
    moved = evaluate_design(NAMED_DESIGNS["default"], mission=finished.mission, lattice=(6, 16))
    assert moved["success"]
    assert moved["J_energy"] / finished.summary["default"]["J_energy"] - 1 > 0.05


def _crash_after(folder, index):
    """The ledger as a crash in the DoE leaves it: evaluation ``index`` in flight."""
    records = [json.loads(line) for line in (folder / "ledger.jsonl").read_text().splitlines()]
    keep = [r for r in records if r["event"] == "header" or r["index"] < index
            or (r["index"] == index and r["event"] == "start")]
    (folder / "ledger.jsonl").write_text("".join(json.dumps(r) + "\n" for r in keep))
    (folder / "ledger.checkpoint.json").unlink()
    (folder / "driver.json").unlink()


def test_resume_after_the_mission_file_was_edited_uses_the_stored_copy(finished, tmp_path):
    folder = _copy(finished, tmp_path)
    _crash_after(folder, 5)
    study.resume(folder, progress=False, figures=False)
    resumed = json.loads((folder / "driver.json").read_text())["evaluations"]
    assert len(resumed) == len(finished.evaluations) == N
    for a, b in zip(resumed, finished.evaluations):
        np.testing.assert_array_equal(a["x"], b["x"])
        assert a["success"] == b["success"]
        # evaluations 5 and 6 were solved again, on the study's own mission
        np.testing.assert_allclose(np.array(a["F"], float), np.array(b["F"], float),
                                   rtol=1e-9)
    assert len(om.CaseReader(str(folder / "cases_resume1.sql")).get_cases("driver")) == 2


def _restart(folder, **model):
    options = dict(DRIVER, restart_from=str(folder / "ledger.jsonl"))
    return build_codesign_problem(lattice=model.pop("lattice", (6, 16)), driver_options=options,
                                  **model)


def test_a_ledger_resumed_against_another_mission_is_refused(finished, tmp_path):
    folder = _copy(finished, tmp_path)
    ledger = (folder / "ledger.jsonl").read_bytes()
    for model, field in ((dict(mission=finished.mission), "metadata.mission_sha256"),
                         (dict(mission=folder / "mission.yaml",
                               trajectory_options={"max_iter": 150}),
                          "metadata.trajectory_options")):
        with pytest.raises(LedgerError) as err:
            _restart(folder, **model).run_driver()
        assert str(err.value).endswith(f"(differs in: {field})")
        assert "\n" not in str(err.value)
        assert (folder / "ledger.jsonl").read_bytes() == ledger  # untouched
    # the mission's content counts, not its file: another layout signs the same
    again = tmp_path / "same_mission.yaml"
    again.write_text(yaml.safe_dump(yaml.safe_load(finished.text), default_flow_style=True))
    assert again.read_text() != finished.text
    assert ledger_metadata(again, lattice=(6, 16)) == ledger_metadata(
        folder / "mission.yaml", lattice=(6, 16)) != ledger_metadata(finished.mission,
                                                                     lattice=(6, 16))
    header = json.loads(ledger.splitlines()[0])["signature"]
    assert header["metadata.mission_sha256"] == mission_record(again)[1]


def test_a_folder_of_the_earlier_format_is_refused(finished, tmp_path):
    folder = _copy(finished, tmp_path)
    for name in ("mission.yaml", "mission.json", "study.lock"):
        (folder / name).unlink(missing_ok=True)
    settings = json.loads((folder / "settings.json").read_text())
    settings.pop("format", None)
    settings.pop("mission_source", None)
    settings["mission"] = str(finished.mission)  # the earlier format: a path
    (folder / "settings.json").write_text(json.dumps(settings))
    before = sorted(p.name for p in folder.iterdir())
    for call in (lambda: study.report(folder, figures=False),
                 lambda: study.resume(folder, progress=False, figures=False)):
        with pytest.raises(StudyError, match="earlier version .* can be neither reported nor "
                                             "resumed; run it again"):
            call()
    assert sorted(p.name for p in folder.iterdir()) == before


def _format3(settings):
    """A format-4 ``settings.json`` in the flat layout of format 3 (the version before)."""
    spec = settings["spec"]
    driver = dict(spec["driver"])
    return dict(format=3, mission_source=settings["mission_source"], **spec["aero"],
                **{k: v for k, v in driver.items() if k != "options"},
                driver_options=driver["options"],
                trajectory_options=spec["trajectory"]["options"])


def test_the_settings_are_the_spec_and_a_format_3_folder_resumes_as_one(finished, tmp_path):
    settings = json.loads((finished.folder / "settings.json").read_text())
    assert settings["format"] == 4
    spec = study.study_spec(settings)
    assert spec == CodesignSpec.from_keywords(**DRIVER, lattice=(6, 16))
    assert settings["spec"] == spec.to_dict(execution=False)
    assert finished.summary["spec_sha256"] == spec.sha256()
    assert study.study_spec(_format3(settings)) == spec
    # a study written by the previous version (flat settings) resumes, bitwise as before
    folder = _copy(finished, tmp_path)
    (folder / "settings.json").write_text(json.dumps(_format3(settings)))
    _crash_after(folder, N - 1)
    study.resume(folder, progress=False, figures=False, workers=1)
    resumed = json.loads((folder / "driver.json").read_text())["evaluations"]
    assert [e["x"] for e in resumed] == [e["x"] for e in finished.evaluations]
    assert [e["F"] for e in resumed] == [e["F"] for e in finished.evaluations]
    assert json.loads((folder / "settings.json").read_text())["format"] == 3  # untouched
    # a setting a format-3 folder cannot run with names itself
    bad = dict(_format3(settings), max_infill=0)
    (folder / "settings.json").write_text(json.dumps(bad))
    (folder / "driver.json").unlink()
    with pytest.raises(StudyError, match=r"cannot run \(max_infill \(--infill\) must be an "
                                         r"integer >= 1; got 0\)"):
        study.resume(folder, progress=False, figures=False)


def test_a_study_of_the_papers_drag_formula_is_refused(finished, tmp_path):
    """Format 2 flew the paper's drag formula without a setting for it: never resumed or
    reported with today's aircraft (the folder stays as it was)."""
    folder = _copy(finished, tmp_path)
    (folder / "study.lock").unlink(missing_ok=True)
    settings = _format3(json.loads((folder / "settings.json").read_text()))
    assert settings["format"] == 3 and settings["drag_model"] == "profile"
    for name in ("drag_model", "cd0", "zero_lift_angle", "leading_edge_suction"):
        settings.pop(name)
    settings["format"] = 2
    (folder / "settings.json").write_text(json.dumps(settings))
    before = sorted(p.name for p in folder.iterdir())
    for call in (lambda: study.report(folder, figures=False),
                 lambda: study.resume(folder, progress=False, figures=False)):
        with pytest.raises(StudyError, match=r"folder format 2\), whose flat model took the "
                                             r"paper's written drag formula .* run it again "
                                             r"\(--drag-model paper --zero-lift-angle none"):
            call()
    assert sorted(p.name for p in folder.iterdir()) == before


def test_a_mission_that_reads_differently_now_is_refused(finished, tmp_path):
    """The stored text resolved by today's code must be the stored resolved mission."""
    folder = _copy(finished, tmp_path)
    stored = json.loads((folder / "mission.json").read_text())
    stored["mission"]["vehicle"]["Ixx"] *= 2  # as if the code's default had changed since
    stored["sha256"] = "0" * 64
    (folder / "mission.json").write_text(json.dumps(stored))
    with pytest.raises(StudyError, match=r"reads differently .* \(differs in: vehicle.Ixx\)"):
        study.report(folder, figures=False)


_HOLD_LOCK = textwrap.dedent("""
    import sqlite3, sys
    con = sqlite3.connect(sys.argv[1], isolation_level=None)
    con.execute("BEGIN EXCLUSIVE")  # no other connection can read or write
    print("locked", flush=True)
    sys.stdin.read()  # until the test closes stdin
""")


_HOLD_FOLDER = textwrap.dedent("""
    import sys
    from uas_codesign_mdao.study.folder import FolderLock
    lock = FolderLock(sys.argv[1])
    lock.acquire()
    print("held", flush=True)
    sys.stdin.read()
""")


def _holder(code, *args):
    proc = subprocess.Popen([sys.executable, "-c", code, *map(str, args)],
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() in ("locked", "held")
    return proc


def test_a_locked_case_file_is_kept_and_the_resume_refused(finished, tmp_path):
    folder = _copy(finished, tmp_path)
    _crash_after(folder, 5)
    size = (folder / "cases.sql").stat().st_size
    proc = _holder(_HOLD_LOCK, folder / "cases.sql")
    try:
        with pytest.raises(StudyError, match="cases.sql' is locked by another process .* "
                                             "Nothing was removed"):
            study.resume(folder, progress=False, figures=False)
        assert (folder / "cases.sql").stat().st_size == size
    finally:
        proc.stdin.close()
        proc.wait()
    assert not list(folder.glob("cases_resume*"))
    assert len(om.CaseReader(str(folder / "cases.sql")).get_cases("driver")) == N
    # the refused resume let go of the folder: another process can take it
    _holder(_HOLD_FOLDER, folder).communicate("")


def test_a_folder_in_use_by_another_process_is_refused(finished, tmp_path):
    folder = _copy(finished, tmp_path)
    proc = _holder(_HOLD_FOLDER, folder)
    try:
        for call in (lambda: study.resume(folder, progress=False, figures=False),
                     lambda: study.report(folder, figures=False)):
            with pytest.raises(StudyError, match=rf"is in use by another process \(pid "
                                                 rf"{proc.pid}\)"):
                call()
    finally:
        proc.stdin.close()
        proc.wait()
    study.report(folder, figures=False)  # released with the process


def _tables(path, names, rows=0):
    con = sqlite3.connect(path)
    for name in names:
        con.execute(f"CREATE TABLE {name}(id INTEGER PRIMARY KEY, counter INT)")
    for i in range(rows):
        con.execute(f"INSERT INTO {names[0]}(counter) VALUES (?)", (i,))
    con.commit()
    con.close()


def test_only_case_files_of_killed_recorder_set_ups_are_removed(tmp_path):
    # killed before SQLite wrote a page, and after the first case tables (OpenMDAO creates
    # its tables one statement at a time, metadata last): no case, no CaseReader opens them
    (tmp_path / "cases_resume1.sql").write_bytes(b"")
    _tables(tmp_path / "cases_resume2.sql", ["global_iterations", "driver_iterations"])
    # an MPI colour's file holds its cases without a metadata table (cases.sql_meta has it)
    _tables(tmp_path / "cases.sql_1", ["global_iterations", "driver_iterations"], rows=3)
    _tables(tmp_path / "cases.sql_meta", ["metadata", "driver_metadata"], rows=1)
    # killed after the metadata row, before the driver's start-up wrote the variable maps
    # (conns): no case, no CaseReader opens it; with them written it is a study's file
    for name, conns in (("cases_resume5.sql", None), ("cases_resume6.sql", b"x")):
        _tables(tmp_path / name, ["global_iterations", "driver_iterations"])
        con = sqlite3.connect(tmp_path / name)
        con.execute("CREATE TABLE metadata(format_version INT, openmdao_version TEXT, "
                    "abs2prom BLOB, prom2abs BLOB, abs2meta BLOB, var_settings BLOB, "
                    "conns BLOB)")
        con.execute("INSERT INTO metadata(format_version, conns) VALUES (15, ?)", (conns,))
        con.commit()
        con.close()
    # a table the recorder does not write: not OpenMDAO's file in set-up
    _tables(tmp_path / "cases_resume3.sql", ["my_notes"])
    # not a database (torn, or something else): may hold cases, kept
    (tmp_path / "cases_resume4.sql").write_bytes(b"\x00not sqlite\xff" * 100)
    # SQLite's journal beside a database is part of it, never a case file
    (tmp_path / "cases.sql-journal").write_bytes(b"\xd9\xd5\x05\xf9\x20\xa1\x63\xd7" * 64)
    journal = (tmp_path / "cases.sql-journal").read_bytes()
    with pytest.warns(StudyWarning, match="cases_resume4.sql' is not readable"):
        study.drop_unstarted_case_files(tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "cases.sql-journal", "cases.sql_1", "cases.sql_meta", "cases_resume3.sql",
        "cases_resume4.sql", "cases_resume6.sql"]
    assert (tmp_path / "cases.sql-journal").read_bytes() == journal
    con = sqlite3.connect(tmp_path / "cases.sql_1")
    assert con.execute("SELECT count(*) FROM global_iterations").fetchone()[0] == 3
    con.close()


def test_a_locked_unstarted_case_file_is_not_removed(tmp_path):
    """Even a file that looks unstarted stays while another process holds it locked."""
    _tables(tmp_path / "cases_resume1.sql", ["global_iterations"])
    proc = _holder(_HOLD_LOCK, tmp_path / "cases_resume1.sql")
    try:
        with pytest.raises(StudyError, match="locked by another process"):
            study.drop_unstarted_case_files(tmp_path, wait=0.1)
        assert (tmp_path / "cases_resume1.sql").exists()
    finally:
        proc.stdin.close()
        proc.wait()
    study.drop_unstarted_case_files(tmp_path)
    assert not (tmp_path / "cases_resume1.sql").exists()


def test_a_run_the_model_refuses_leaves_no_folder(tmp_path):
    out = tmp_path / "run"
    with pytest.raises(ValueError, match=r"trajectory_options has unknown settings "
                                         r"\[.no_such_option.\]"):
        study.run(out, trajectory_options={"no_such_option": 1}, **SMALL)
    assert not out.exists()
    bad = tmp_path / "bad.yaml"
    bad.write_text("inlet: [0.0, 0.0, 5.0]\noutlet: [0.0, 100.0, 5.0]\n")
    with pytest.raises(MissionError, match="targets: missing"):
        study.run(out, mission=bad, **SMALL)
    assert not out.exists()
