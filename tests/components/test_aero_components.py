"""OpenMDAO components of the aero chain: partials, wiring, CG transfer, options."""

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

import uas_codesign_mdao.api as uas
from uas_codesign_mdao.aero import NAMED_DESIGNS, analyze_design
from uas_codesign_mdao.aero.coefficients import PAPER_REFERENCE_COEFFICIENTS

COARSE = dict(num_chordwise=4, num_spanwise=12)


def _problem(comp, name="comp"):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem(name, comp, promotes=["*"])
    prob.setup(force_alloc_complex=True)
    return prob


def check_component_partials(prob, method="fd", **kw):
    """The shared partials check: declared (cs or analytic) against an independent FD."""
    prob.run_model()
    data = prob.check_partials(method=method, form="central", step=1e-6, out_stream=None,
                               **kw)
    assert_check_partials(data, atol=1e-6, rtol=1e-5)
    return data


def test_geometry_comp_partials_and_values():
    prob = _problem(uas.GeometryComp(**COARSE))
    prob.set_val("sweep_le", 30.0, units="deg")
    prob.set_val("control_fraction", 0.55)
    check_component_partials(prob)
    assert_near_equal(prob.get_val("S"), 0.06 + 0.12 * 1.47, 1e-14)
    assert prob.get_val("mesh").shape == (5, 13, 3)
    assert prob.get_val("elevon_mask").shape == (12, 4)
    # units are honoured at the interface: sweep in radians gives the same planform
    prob.set_val("sweep_le", np.radians(30.0), units="rad")
    prob.run_model()
    assert_near_equal(prob.get_val("mesh")[0, -1, 0], 0.4 * np.tan(np.radians(30.0)), 1e-12)


def test_vlm_comp_partials_and_values():
    prob = _problem(uas.VortexLatticeComp(**COARSE))
    check_component_partials(prob)
    expected = analyze_design(**NAMED_DESIGNS["default"], **COARSE)
    for name in ("CL", "Cm_alpha", "Cn_beta", "CL_de", "Cl_da"):
        assert_near_equal(prob.get_val(name), expected[name], 1e-12)
    assert prob.model._var_allprocs_abs2meta["output"]["comp.CL_alpha"]["units"] == "1/rad"


def test_coefficients_comp_partials_for_both_models():
    for model in ("paper", "vlm"):
        prob = _problem(uas.AeroCoefficientsComp(coefficient_model=model, **COARSE))
        check_component_partials(prob)


def test_stability_comp_analytic_partials():
    prob = _problem(uas.StabilityComp())
    prob.set_val("x_cg", 0.15)
    check_component_partials(prob, method="cs")


def _aero_group(**kw):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("aero", uas.AeroGroup(**kw), promotes=["*"])
    prob.setup()
    return prob


def test_aero_group_chains_the_pieces():
    prob = _aero_group(**COARSE)
    prob.run_model()
    ref = analyze_design(**NAMED_DESIGNS["default"], **COARSE)
    q = 0.5 * 1.225 * ref["S"]
    assert_near_equal(prob.get_val("kL"), q * ref["CL_alpha"], 1e-12)
    assert_near_equal(prob.get_val("kD"),
                      q * 2 * ref["CL"] * ref["CL_alpha"] / (np.pi * ref["e"] * ref["AR"]),
                      1e-12)
    # at the default CG, the constraints equal the lattice's own derivatives
    assert_near_equal(prob.get_val("Cm_alpha"), ref["Cm_alpha"], 1e-12)
    assert_near_equal(prob.get_val("Cn_beta"), ref["Cn_beta"], 1e-12)
    assert prob.get_val("Cm_alpha")[0] < 0 < prob.get_val("Cn_beta")[0]


def test_moved_cg_equals_rerunning_the_lattice_there():
    prob = _aero_group(**COARSE)
    for x_cg in (0.10, 0.16):
        prob.set_val("x_cg", x_cg)
        prob.run_model()
        rerun = analyze_design(**NAMED_DESIGNS["default"], **COARSE, x_cg=x_cg)
        assert_near_equal(prob.get_val("Cm_alpha"), rerun["Cm_alpha"], 1e-9)
        assert_near_equal(prob.get_val("Cn_beta"), rerun["Cn_beta"], 1e-9)
        assert_near_equal(prob.get_val("static_margin"), rerun["static_margin"], 1e-9)
    # an aft CG destabilizes: far enough aft the default design is unstable in pitch
    prob.set_val("x_cg", 0.2)
    prob.run_model()
    assert prob.get_val("Cm_alpha")[0] > 0


def test_paper_calibration_maps_the_default_design_onto_the_published_values():
    for model in ("paper", "vlm"):
        prob = _aero_group(calibration="paper", coefficient_model=model, **COARSE)
        prob.run_model()
        for name, value in PAPER_REFERENCE_COEFFICIENTS.items():
            assert_near_equal(prob.get_val(name), value, 1e-10)
        # and another design gets the same scale factors (ratios preserved)
        prob.set_val("sweep_le", 20.0, units="deg")
        prob.run_model()
        assert abs(prob.get_val("kL")[0] / 6.14e-2 - 1) > 1e-4


def test_vlm_torque_coefficients_from_the_elevon_derivatives():
    prob = _aero_group(coefficient_model="vlm", **COARSE)
    prob.run_model()
    ref = analyze_design(**NAMED_DESIGNS["default"], **COARSE)
    q = 0.5 * 1.225 * ref["S"]
    assert_near_equal(prob.get_val("k_l"), q * 1.0 * abs(ref["Cl_da_body"]) / 2, 1e-12)
    assert_near_equal(prob.get_val("k_m"), q * ref["mac"] * abs(ref["Cm_de"]) / 2, 1e-12)
    # Cl_da < 0 here, so k_n carries Cn_da's own sign: adverse yaw in body axes
    assert ref["Cl_da_body"] < 0
    assert_near_equal(prob.get_val("k_n"), q * 1.0 * ref["Cn_da_body"] / 2, 1e-12)
    # the paper's approximation overstates roll authority many times over (DESIGN.md)
    paper = _aero_group(**COARSE)
    paper.run_model()
    assert paper.get_val("k_l")[0] / prob.get_val("k_l")[0] > 5


def test_avl_backend_in_the_group():
    prob = _aero_group(backend="avl", num_chordwise=4, num_spanwise=12)
    prob.run_model()
    ours = analyze_design(**NAMED_DESIGNS["default"], num_chordwise=4, num_spanwise=12)
    assert prob.get_val("CL")[0] == pytest.approx(ours["CL"], rel=0.02)


@pytest.mark.parametrize("kwargs, message", [
    (dict(coefficient_model="exact"), "coefficient_model"),
    (dict(calibration="wind-tunnel"), "calibration"),
    (dict(twist_law="spline"), "twist_law"),
    (dict(num_spanwise=-2), "num_spanwise"),
    (dict(backend="xfoil"), "backend"),
])
def test_bad_group_options_name_the_option(kwargs, message):
    with pytest.raises(ValueError, match=message):
        uas.AeroGroup(**kwargs)


def test_bad_design_input_fails_with_the_variable_name():
    prob = _aero_group(**COARSE)
    prob.set_val("taper", 0.0)
    with pytest.raises(ValueError, match=r"taper must lie in \[0.05, 1.0\]"):
        prob.run_model()
