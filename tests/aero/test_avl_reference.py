"""Our lattice against real AVL: the reference data, and the AVL backend itself."""

import sys
import warnings

import numpy as np
import pytest

from uas_codesign_mdao.aero import DesignOutOfBoundsWarning, analyze_design
from uas_codesign_mdao.aero.avl_backend import avl_input_file

from ..conftest import REFERENCE_KEYS, assert_within_design_tolerance, reference_design_inputs

REF_DENSITY = dict(num_chordwise=16, num_spanwise=60)


def _analyze(design, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DesignOutOfBoundsWarning)
        return analyze_design(**design, **kw)


def _as_reference_names(ours):
    return {name: ours[name] for name in REFERENCE_KEYS}


@pytest.fixture(scope="module")
def builtin_at_reference_density(avl_reference):
    return {e["name"]: _analyze(reference_design_inputs(e), **REF_DENSITY)
            for e in avl_reference["designs"]}


def test_named_designs_within_design_tolerances(avl_reference, builtin_at_reference_density):
    for entry in avl_reference["designs"]:
        ours = builtin_at_reference_density[entry["name"]]
        ref = {name: entry["outputs"][key] for name, key in REFERENCE_KEYS.items()}
        assert_within_design_tolerance(ours, ref, entry["inputs"]["f_C"],
                                       entry["outputs"]["mac"])
        # stability verdicts agree (none of the four is marginal)
        assert (ours["Cm_alpha"] < 0) == entry["stable_long"]
        assert (ours["Cn_beta"] > 0) == entry["stable_dir"]


def test_same_lattice_as_avl_gives_avls_numbers(avl_reference, builtin_at_reference_density):
    """With f_C = 1 the elevon edge falls on a strip edge, so our lattice is AVL's.

    Every quantity then agrees with AVL to 2e-4 (most to 1e-6), which shows the
    solver makes AVL's modelling choices, not just similar ones. The yaw due to
    aileron and the yaw damping, small differences of large terms, agree to 1e-5
    absolute.
    """
    for entry in avl_reference["designs"]:
        if entry["inputs"]["f_C"] != 1.0:
            continue
        ours = builtin_at_reference_density[entry["name"]]
        for name, key in REFERENCE_KEYS.items():
            abs_tol = 1e-5 if name in ("Cn_da", "Cn_da_body", "Cn_r") else 1e-7
            assert ours[name] == pytest.approx(entry["outputs"][key], rel=2e-4,
                                               abs=abs_tol), name


def test_coarse_and_linear_twist_reference_sets(avl_reference):
    for entry in avl_reference["designs"]:
        design = reference_design_inputs(entry)
        coarse = _analyze(design, num_chordwise=8, num_spanwise=20)
        ref = dict(entry["coarse"])
        ref["CDi"] = ref.pop("CDff")
        for name in ("CL", "CDi", "e", "CL_alpha", "Cm_alpha", "x_np", "Cn_beta", "Cl_beta"):
            kind_tol = 0.03 if name != "e" else None
            if kind_tol is None:
                assert coarse[name] == pytest.approx(ref[name], abs=0.02)
            else:
                assert coarse[name] == pytest.approx(ref[name], rel=kind_tol), name
    # AVL's loft against the linear law: CL -7.8 % on the default design
    # (docs/modelling.md section 1)
    entry = avl_reference["designs"][0]
    design = reference_design_inputs(entry)
    linear = _analyze(design, num_chordwise=12, num_spanwise=40, twist_law="linear")
    lofted = _analyze(design, num_chordwise=12, num_spanwise=40)
    assert linear["CL"] == pytest.approx(entry["linear_twist"]["CL"], rel=0.01)
    assert lofted["CL"] / linear["CL"] - 1 == pytest.approx(
        entry["outputs"]["CL"] / entry["linear_twist"]["CL"] - 1, abs=0.01)


# ----------------------------------------------------------------- real AVL (optvl)
def test_avl_backend_reproduces_the_reference_data(avl_reference):
    for entry in avl_reference["designs"]:
        res = _analyze(reference_design_inputs(entry), backend="avl", **REF_DENSITY)
        for name, key in REFERENCE_KEYS.items():
            assert res[name] == pytest.approx(entry["outputs"][key], rel=1e-6, abs=1e-10), name


def test_builtin_against_avl_on_random_designs():
    rng = np.random.default_rng(20261213)
    lows = np.array([0.05, 0.0, -5.0, 0.1])
    highs = np.array([1.0, 45.0, 5.0, 1.0])
    for x in lows + (highs - lows) * rng.random((6, 4)):
        design = dict(zip(("taper", "sweep_le", "twist_tip", "control_fraction"), x))
        ours = _analyze(design, num_chordwise=8, num_spanwise=30)
        avl = _analyze(design, backend="avl", num_chordwise=8, num_spanwise=30)
        assert_within_design_tolerance(ours, avl, design["control_fraction"], ours["mac"])
        for name, scale in (("Cm_alpha", 0.05), ("Cn_beta", 5e-4)):
            if abs(avl[name]) > scale:  # not marginal
                assert np.sign(ours[name]) == np.sign(avl[name]), name


def test_tiny_elevon_avl_needs_more_strips_than_we_do():
    """At f_C = 0.03 AVL's layout gives the elevon one strip; refined, AVL meets us.

    Measured CL_de (8 chordwise): ours 0.00802 / 0.00800 / 0.00800 at 60 / 120 / 240
    strips, AVL 0.01349 / 0.00830 / 0.00808.
    """
    design = dict(taper=0.47, sweep_le=37.499, twist_tip=-4.5, control_fraction=0.03)
    ours = _analyze(design, num_chordwise=8, num_spanwise=60)
    ours_fine = _analyze(design, num_chordwise=8, num_spanwise=120)
    avl_60 = _analyze(design, backend="avl", num_chordwise=8, num_spanwise=60)
    avl_120 = _analyze(design, backend="avl", num_chordwise=8, num_spanwise=120)
    assert ours_fine["CL_de"] == pytest.approx(ours["CL_de"], rel=0.005)
    err_60 = abs(avl_60["CL_de"] / ours["CL_de"] - 1)
    err_120 = abs(avl_120["CL_de"] / ours["CL_de"] - 1)
    assert err_60 > 0.3
    assert err_120 < 0.05


def test_avl_geometry_file_has_the_elevon_section():
    text = avl_input_file(0.47, 37.499, -4.5, 0.7)
    sections = [line for i, line in enumerate(text.splitlines())
                if text.splitlines()[i - 1] == "SECTION"]
    ys = [float(s.split()[1]) for s in sections]
    assert ys == pytest.approx([0.0, 0.1, 0.22, 0.5])
    assert text.count("CONTROL") == 4  # elev and ail on both ends of the elevon interval


def test_missing_optvl_gives_an_install_hint(monkeypatch):
    monkeypatch.setitem(sys.modules, "optvl", None)  # makes "import optvl" fail
    with pytest.raises(ImportError, match=r"pip install 'uas-codesign-mdao\[avl\]'"):
        analyze_design(0.47, 37.5, -4.5, 0.7, backend="avl")


def test_unknown_backend_and_option_are_named():
    with pytest.raises(ValueError, match=r"backend must be one of \('builtin', 'avl'\)"):
        analyze_design(0.47, 37.5, -4.5, 0.7, backend="xfoil")
    with pytest.raises(TypeError, match=r"unknown option\(s\) \['x_cgg'\]"):
        analyze_design(0.47, 37.5, -4.5, 0.7, x_cgg=0.1)
