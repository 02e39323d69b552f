"""The uas-codesign command line."""

import json

import pytest

from uas_codesign_mdao.aero import NAMED_DESIGNS, analyze_design
from uas_codesign_mdao.cli import main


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


def test_bad_input_is_one_clear_line(capsys):
    assert main(["aero", "--taper", "0"]) == 2
    err = capsys.readouterr().err
    assert err.strip() == "uas-codesign aero: error: taper must lie in [0.05, 1.0]; got 0.0"
    assert main(["aero", "--spanwise", "2"]) == 2
    assert "num_spanwise must be an integer >= 4" in capsys.readouterr().err


def test_compare_avl(capsys):
    assert main(["designs", "--chordwise", "4", "--spanwise", "12", "--compare-avl"]) == 0
    assert "real AVL" in capsys.readouterr().out
