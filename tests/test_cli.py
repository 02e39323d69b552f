"""The uas-codesign command line."""

import json
import os
import re
import shutil
import subprocess
import sys

import pytest

from uas_codesign_mdao.aero import NAMED_DESIGNS, analyze_design
from uas_codesign_mdao.cli import main


def test_help_loads_no_numerical_stack():
    # the parser's bounds and defaults come from light modules; a command loads the rest
    script = ("import sys; from uas_codesign_mdao.cli import main\n"
              "for argv in ([], ['run', '--help'], ['trajectory', '--help']):\n"
              "    try:\n"
              "        main(argv)\n"
              "    except SystemExit:\n"
              "        pass\n"
              "heavy = ('openmdao', 'scipy', 'casadi', 'matplotlib', 'smt', 'pymoo', 'yaml')\n"
              "print(sorted(m for m in sys.modules if m.split('.')[0] in heavy))")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         check=True).stdout
    assert "--num-points NUM_POINTS" in out and "(default 101)" in out
    assert "IPOPT iterations per solve, in [0, 100000] (default 200" in " ".join(out.split())
    assert out.strip().splitlines()[-1] == "[]"


def test_designs_prints_the_named_designs_table(capsys):
    assert main(["designs", "--chordwise", "6", "--spanwise", "16"]) == 0
    out = capsys.readouterr().out
    for name in NAMED_DESIGNS:
        assert name in out
    ref = analyze_design(**NAMED_DESIGNS["default"], num_chordwise=6, num_spanwise=16)
    assert f"{ref['CL']:.4f}" in out and f"{ref['Cn_beta']:+.5f}" in out


def test_designs_json_carries_aero_and_coefficients(capsys):
    assert main(["designs", "--chordwise", "4", "--spanwise", "12", "--json",
                 "--coefficient-model", "vlm", "--calibration", "paper"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert set(data) == set(NAMED_DESIGNS)
    assert data["default"]["coefficients"]["kL"] == pytest.approx(6.14e-2, rel=1e-10)


def test_aero_one_design(capsys):
    assert main(["aero", "--sweep-le", "20", "--json", "--chordwise", "4",
                 "--spanwise", "12"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["design"]["sweep_le"] == 20.0
    # 20 deg of sweep is not enough for pitch stability at the fixed CG
    assert data["aero"]["Cm_alpha"] > 0


def test_aero_prints_the_drag_and_the_flat_models_level_flight(capsys):
    assert main(["aero", "--chordwise", "4", "--spanwise", "12"]) == 0
    out = capsys.readouterr().out
    for label in ("CD0", "S_wet", "kD", "alpha_0", "L/D at 22 m/s", "best L/D",
                  "trim angle of attack at 22 m/s", "thrust at 22 m/s"):
        assert label in out, label
    assert re.search(r"kD\s+0\.00\d+ kg/m", out) and re.search(r"alpha_0\s+0\.8\d+ deg", out)
    assert re.search(r"best L/D\s+15\.\d+\n", out)
    assert main(["aero", "--chordwise", "4", "--spanwise", "12", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["units"]["kD"] == "kg/m" and data["units"]["alpha_trim"] == "deg"
    assert 4 < data["performance"]["LD_max"] < 25 and 0.01 < data["drag"]["CD0"] < 0.02
    q = 0.5 * 1.225 * data["aero"]["S"]
    assert data["coefficients"]["kD"] == pytest.approx(q * data["drag"]["CD0"], rel=1e-12)
    # the paper's flat model, and a given CD0
    assert main(["aero", "--chordwise", "4", "--spanwise", "12", "--json", "--drag-model",
                 "paper", "--zero-lift-angle", "none", "--leading-edge-suction", "0"]) == 0
    paper = json.loads(capsys.readouterr().out)
    assert paper["drag"] == {} and paper["coefficients"]["alpha_0"] == 0.0
    assert paper["performance"]["LD_max"] < 3
    assert main(["aero", "--chordwise", "4", "--spanwise", "12", "--json", "--cd0",
                 "0.02"]) == 0
    given = json.loads(capsys.readouterr().out)
    assert given["coefficients"]["kD"] == pytest.approx(q * 0.02, rel=1e-12)


def test_bad_input_is_one_clear_line(capsys):
    assert main(["aero", "--taper", "0"]) == 2
    err = capsys.readouterr().err
    assert err.strip() == "uas-codesign aero: error: --taper must lie in [0.05, 1.0]; got 0"
    assert main(["aero", "--spanwise", "2"]) == 2
    assert capsys.readouterr().err.strip() == (
        "uas-codesign aero: error: --spanwise must be an integer in [4, 400]; got 2")
    for flags, message in ((["--cd0", "0.5"], "--cd0 (zero-lift drag coefficient) must be a "
                                              "number in [0.0001, 0.2]; got 0.5"),
                           (["--cd0", "0.01", "--drag-model", "paper"],
                            "--cd0 applies to drag_model='profile' only"),
                           (["--leading-edge-suction", "1.5"],
                            "--leading-edge-suction must be a number in [0, 1]")):
        for command in ("aero", "designs", "sequential", "run", "trajectory"):
            assert main([command, *flags]) == 2
            err = capsys.readouterr().err
            assert err.startswith(f"uas-codesign {command}: error: {message}"), err
            assert len(err.strip().splitlines()) == 1


def test_compare_avl(capsys):
    assert main(["designs", "--chordwise", "4", "--spanwise", "12", "--compare-avl"]) == 0
    assert "real AVL" in capsys.readouterr().out


def _no_model(*args, **kwargs):
    raise AssertionError("the problem was built before the settings were checked")


@pytest.mark.parametrize("flags, message", [
    (["--initial", "2"], "--initial must be an integer >= 6 (a linear Kriging trend in 4 "
                         "design variables has 5 terms); got 2"),
    (["--infill", "0"], "--infill must be an integer >= 1; got 0"),
    (["--validate", "-1"], "--validate must be an integer >= 0; got -1"),
    (["--seed", "-1"], "--seed must be an integer in [0, 4294967295]; got -1"),
    (["--batch", "0"], "--batch must be an integer >= 1; got 0"),
    (["--workers", "0"], "--workers must be an integer >= 1; got 0"),
    (["--procs-per-model", "0"], "--procs-per-model must be an integer >= 1; got 0"),
    (["--mission", "no_such_mission.yaml"], "cannot read mission file 'no_such_mission.yaml'"),
    (["--time-budget", "0"], "--time-budget must be a number in [0.001, 36000]; got 0"),
    (["--num-points", "5"], "--num-points must be an integer in [11, 2001]; got 5"),
])
def test_run_with_invalid_settings_is_one_line_and_leaves_no_folder(tmp_path, capsys,
                                                                    monkeypatch, flags,
                                                                    message):
    from uas_codesign_mdao import study

    monkeypatch.setattr(study.runner, "build_codesign_problem", _no_model)  # no work before checks
    out = tmp_path / "study"
    assert main(["run", *flags, "--quiet", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("uas-codesign run: error: ")
    assert message in err[0]
    assert not out.exists()


def test_an_unwritable_out_is_one_line_before_any_work(tmp_path, capsys, monkeypatch):
    from uas_codesign_mdao import study

    monkeypatch.setattr(study.runner, "build_codesign_problem", _no_model)
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    for command in (["run", "--quiet"], ["xdsm"]):
        assert main([*command, "--out", str(blocker / "out")]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert err == [f"uas-codesign {command[0]}: error: cannot make output folder "
                       f"'{blocker / 'out'}': '{blocker}' is a file, not a folder"]
    assert blocker.read_text() == "not a folder"


def test_xdsm_without_pyxdsm_names_the_install_command_and_leaves_no_folder(tmp_path):
    out = tmp_path / "xdsm"
    code = ("import sys; sys.modules['pyxdsm'] = None  # as if not installed\n"
            "from uas_codesign_mdao.cli import main; sys.exit(main(sys.argv[1:]))")
    res = subprocess.run([sys.executable, "-c", code, "xdsm", "--out", str(out)],
                         capture_output=True, text=True)
    assert res.returncode == 2
    assert res.stderr.splitlines() == [
        "uas-codesign xdsm: error: the XDSM diagrams need pyXDSM, which is not installed: "
        'pip install "uas-codesign-mdao[xdsm]" (from a checkout: pip install ".[xdsm]")']
    assert not out.exists()


def _path_without(folder, program):
    """A PATH holding every program of this one but ``program`` (symbolic links)."""
    folder.mkdir()
    for directory in os.environ.get("PATH", "").split(os.pathsep):
        try:
            names = os.listdir(directory)
        except OSError:
            continue
        for name in names:
            target = os.path.join(directory, name)
            if (name != program and not (folder / name).exists()
                    and os.path.isfile(target) and os.access(target, os.X_OK)):
                (folder / name).symlink_to(target)
    return str(folder)


def test_xdsm_without_pdflatex_says_the_pdfs_were_not_built(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("PATH", _path_without(tmp_path / "bin", "pdflatex"))
    assert shutil.which("pdflatex") is None
    out = tmp_path / "xdsm"
    assert main(["xdsm", "--out", str(out)]) == 0
    captured = capsys.readouterr()
    notes = [line for line in captured.err.splitlines() if line.startswith("uas-codesign")]
    assert notes == ["uas-codesign xdsm: PDFs not built: pdflatex not found (install a LaTeX "
                     "distribution with TikZ, e.g. TeX Live; or pass --no-pdf); the .tex files "
                     "are written"]
    names = ("codesign", "codesign_nested", "sequential")
    assert captured.out.split() == [str(out / f"{name}.tex") for name in names]
    for name in names:
        assert r"\begin{document}" in (out / f"{name}.tex").read_text()
        assert not (out / f"{name}.pdf").exists()
    # --no-pdf asks for none: nothing to say
    assert main(["xdsm", "--out", str(out), "--no-pdf"]) == 0
    assert "uas-codesign" not in capsys.readouterr().err


def test_check_mission_on_the_survey_finds_nothing_and_flies_both(capsys):
    """The packaged survey: no finding, both objectives converge with the numbers of
    docs/trajectories.md (the co-design's settings, the default design)."""
    from uas_codesign_mdao.flight.mission import SUITE_SURVEY, suite_missions

    assert main(["check-mission", str(suite_missions()[SUITE_SURVEY])]) == 0
    out = capsys.readouterr().out
    assert "pre-check: no finding" in out
    assert "tightest steady level turn 19.8 m at 26.9 m/s, bank 75 deg" in out
    assert re.search(r"effectiveness: converged: T_f 13\.99\d s", out), out
    assert re.search(r"efficiency: converged: T_f 17\.7\d\d s, energy 39\.8\d N s", out), out


def test_check_mission_refuses_an_impossible_mission_before_any_solve(tmp_path, capsys):
    path = tmp_path / "far.yaml"
    path.write_text("name: far\ninlet: [0, 0, 5]\noutlet: [0, 40000, 5]\ntargets: []\n"
                    "altitude: {min: 1, max: 30}\n")
    assert main(["check-mission", str(path)]) == 2
    captured = capsys.readouterr()
    assert "pre-check: impossible: the path through the waypoints is at least 40000 m" \
        in captured.out
    assert "converged" not in captured.out and "FAILED" not in captured.out
    assert captured.err.strip().endswith("refused: the mission cannot be flown (the "
                                         "impossible findings above)")


def test_check_mission_says_what_a_hairpin_needs(tmp_path, capsys):
    """A reversal 13 m after a target: the turn and loop findings in metres, and a failed
    solve listed with its violations (limit, amount, time, leg)."""
    path = tmp_path / "hairpin.yaml"
    path.write_text("name: hairpin\ninlet: [0, 0, 5]\noutlet: [0, 120, 5]\ntargets:\n"
                    "  - position: [0, 60, 5]\n  - position: [8, 50, 5]\n"
                    "altitude: {min: 1, max: 30}\n")
    code = main(["check-mission", str(path), "--time-budget", "5"])
    out = capsys.readouterr().out
    assert "pre-check: hard: targets[1] lies 13 m after a 141 deg reversal" in out
    assert re.search(r"pre-check: hard: the shortest path through the waypoints in steady "
                     r"turns of 19\.8 m .* is 2\d\d m in plan, 1\.\d times the 143 m", out), out
    if code == 1:
        failed = out.split("FAILED", 1)[1]
        assert re.search(r"exceeds its range \[.*\] .* at t = [\d.]+ s, position .* between ",
                         failed), failed
    else:
        assert code == 0


def test_check_mission_of_a_bad_file_is_one_line(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text("name: bad\ninlet: [0, 0, 5]\noutlet: [0, 100, 5]\n")
    assert main(["check-mission", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ["uas-codesign check-mission: error: targets: missing (required)"]
