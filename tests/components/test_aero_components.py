"""OpenMDAO components of the aero chain: partials, wiring, CG transfer, options."""

import warnings

import numpy as np
import openmdao.api as om
import pytest
from openmdao.utils.assert_utils import assert_check_partials, assert_near_equal

import uas_codesign_mdao.api as uas
from uas_codesign_mdao.aero import (
    DESIGN_BOUNDS,
    NAMED_DESIGNS,
    VLM_OUTPUTS,
    DesignOutOfBoundsWarning,
    PlanformOptions,
    analyze_design,
    flat_model_coefficients,
    planform_properties,
)
from uas_codesign_mdao.aero.coefficients import COEFFICIENT_NAMES, PAPER_REFERENCE_COEFFICIENTS
from uas_codesign_mdao.aero.drag import profile_drag
from uas_codesign_mdao.api import restoring_failed_steps
from uas_codesign_mdao.codesign import DESIGN_UNITS, set_design
from uas_codesign_mdao.components.checks import check_partials, check_totals

COARSE = dict(num_chordwise=4, num_spanwise=12)
K_NAMES = list(COEFFICIENT_NAMES)


def _problem(comp, name="comp"):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem(name, comp, promotes=["*"])
    prob.setup(force_alloc_complex=True)
    return prob


def test_geometry_comp_partials_and_values():
    prob = _problem(uas.GeometryComp(**COARSE))
    prob.set_val("sweep_le", 30.0, units="deg")
    prob.set_val("control_fraction", 0.55)
    check_partials(prob)
    assert_near_equal(prob.get_val("S"), 0.06 + 0.12 * 1.47, 1e-14)
    # the lattice is no output of the geometry (the vortex lattice builds its own)
    with pytest.raises(KeyError, match="mesh"):
        prob.get_val("mesh")


def test_lattice_mesh_comp_partials_and_values():
    prob = _problem(uas.LatticeMeshComp(**COARSE))
    prob.set_val("sweep_le", 30.0, units="deg")
    prob.set_val("control_fraction", 0.55)
    check_partials(prob)
    assert prob.get_val("mesh").shape == (5, 13, 3)
    assert prob.get_val("elevon_mask").shape == (12, 4)
    # the lattice the vortex lattice solves
    lat = uas.build_lattice(0.47, 30.0, -4.5, 0.55, uas.PlanformOptions(**COARSE))
    np.testing.assert_array_equal(prob.get_val("mesh"), lat.mesh)
    # units are honoured at the interface: sweep in radians gives the same planform
    prob.set_val("sweep_le", np.radians(30.0), units="rad")
    prob.run_model()
    assert_near_equal(prob.get_val("mesh")[0, -1, 0], 0.4 * np.tan(np.radians(30.0)), 1e-12)


def test_the_aero_group_outputs_the_lattice_only_when_asked():
    plain = om.Problem(reports=False)
    plain.model.add_subsystem("aero", uas.AeroGroup(**COARSE), promotes=["*"])
    plain.setup()
    for name in ("mesh", "elevon_mask"):
        with pytest.raises(KeyError, match=name):
            plain.get_val(name)
    asked = om.Problem(reports=False)
    asked.model.add_subsystem("aero", uas.AeroGroup(**COARSE, lattice_outputs=True),
                              promotes=["*"])
    asked.setup()
    asked.run_model()
    assert asked.get_val("mesh").shape == (5, 13, 3)


def test_vlm_comp_partials_and_values():
    prob = _problem(uas.VortexLatticeComp(**COARSE))
    check_partials(prob)
    expected = analyze_design(**NAMED_DESIGNS["default"], **COARSE)
    for name in ("CL", "Cm_alpha", "Cn_beta", "CL_de", "Cl_da"):
        assert_near_equal(prob.get_val(name), expected[name], 1e-12)
    meta = prob.model.get_io_metadata(iotypes="output", metadata_keys=["units"])
    assert meta["comp.CL_alpha"]["units"] == "1/rad"


def test_coefficients_comp_partials_for_both_models():
    for model in ("paper", "vlm"):
        for drag, zero_lift in (("profile", "lattice"), ("paper", "none")):
            prob = _problem(uas.AeroCoefficientsComp(coefficient_model=model, drag_model=drag,
                                                     zero_lift_angle=zero_lift, **COARSE))
            data = check_partials(prob)
            # every declared dependence is there, none silently missing
            pairs = {key for key in data["comp"]}
            assert (("kD", "CD0") in pairs) == (drag == "profile")
            assert (("alpha_0", "CL") in pairs) == (zero_lift == "lattice")


def test_profile_drag_and_performance_partials():
    prob = _problem(uas.ProfileDragComp(**COARSE))
    prob.set_val("taper", 0.3)
    prob.set_val("sweep_le", 20.0, units="deg")
    check_partials(prob)
    prob = _problem(uas.FlatPerformanceComp())
    prob.set_val("alpha_0", 0.9, units="deg")
    prob.set_val("suction", 0.0)  # eq. 6a's tilt, closed forms (complex steps in suction)
    check_partials(prob)
    # the polar's best L/D comes from a maximization (to about 1e-13 in tan(alpha)): a
    # larger difference step keeps that noise out of the reference
    prob = _problem(uas.FlatPerformanceComp())
    prob.set_val("alpha_0", 0.9, units="deg")
    prob.set_val("suction", 0.8)
    prob.run_model()
    data = prob.check_partials(method="fd", form="central", step=1e-4,
                               step_calc="rel_element", out_stream=None)
    assert_check_partials(data, atol=1e-6, rtol=1e-5)
    # the chain's totals: kD and the level flight follow taper and sweep through CD0
    chain = om.Problem(reports=False)
    chain.model.add_subsystem("aero", uas.AeroGroup(**COARSE), promotes=["*"])
    chain.setup(force_alloc_complex=True)
    check_totals(chain, of=["kD", "alpha_0", "LD_cruise", "LD_max"],
                 wrt=["taper", "sweep_le", "twist_tip"], rtol=1e-5, atol=1e-10)
    tot = chain.compute_totals(of=["kD", "alpha_0"], wrt=["twist_tip"],
                               return_format="flat_dict")
    assert tot["kD", "twist_tip"][0, 0] == 0.0  # the profile drag is the planform's
    assert tot["alpha_0", "twist_tip"][0, 0] < 0  # washout raises the zero-lift angle


def test_a_given_cd0_is_an_input_of_the_group():
    prob = _aero_group(cd0=0.02, **COARSE)
    prob.run_model()
    q = 0.5 * 1.225 * prob.get_val("S")[0]
    assert prob.get_val("kD")[0] == pytest.approx(q * 0.02, rel=1e-12)
    prob.set_val("CD0", 0.015)  # one quantity: set (or connect) it like any input
    prob.run_model()
    assert prob.get_val("kD")[0] == pytest.approx(q * 0.015, rel=1e-12)
    with pytest.raises(ValueError, match=r"cd0 applies to drag_model='profile' only"):
        _aero_group(cd0=0.02, drag_model="paper", **COARSE)
    with pytest.raises(ValueError, match=r"cd0 \(zero-lift drag coefficient\) must be a "
                                         r"number in \[0.0001, 0.2\]; got 0.5"):
        _aero_group(cd0=0.5, **COARSE)


def test_stability_comp_analytic_partials():
    prob = _problem(uas.StabilityComp())
    prob.set_val("x_cg", 0.15)
    check_partials(prob, method="cs")


def _aero_group(**kw):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("aero", uas.AeroGroup(**kw), promotes=["*"])
    prob.setup()
    return prob


def test_aero_group_chains_the_pieces():
    prob = _aero_group(**COARSE)
    prob.run_model()
    d = NAMED_DESIGNS["default"]
    ref = analyze_design(**d, **COARSE)
    q = 0.5 * 1.225 * ref["S"]
    assert_near_equal(prob.get_val("kL"), q * ref["CL_alpha"], 1e-12)
    # kD is the zero-lift drag: q CD0 with the build-up's CD0
    cd0 = profile_drag(d["taper"], d["sweep_le"], PlanformOptions(**COARSE))["CD0"]
    assert_near_equal(prob.get_val("CD0"), cd0, 1e-14)
    assert_near_equal(prob.get_val("kD"), q * cd0, 1e-12)
    # the zero-lift angle of the lattice's lift line through the cruise point
    assert_near_equal(prob.get_val("alpha_0", units="rad"),
                      np.radians(6.0) - ref["CL"] / ref["CL_alpha"], 1e-12)
    # the paper's written formula, and no zero-lift angle, on request
    paper = _aero_group(drag_model="paper", zero_lift_angle="none", **COARSE)
    paper.run_model()
    assert_near_equal(paper.get_val("kD"),
                      q * 2 * ref["CL"] * ref["CL_alpha"] / (np.pi * ref["e"] * ref["AR"]),
                      1e-12)
    assert paper.get_val("alpha_0")[0] == 0.0
    with pytest.raises(KeyError):
        paper.get_val("CD0")  # that model has no CD0: nothing pretends it has
    # at the default CG, the constraints equal the lattice's own derivatives
    assert_near_equal(prob.get_val("Cm_alpha"), ref["Cm_alpha"], 1e-12)
    assert_near_equal(prob.get_val("Cn_beta"), ref["Cn_beta"], 1e-12)
    assert prob.get_val("Cm_alpha")[0] < 0 < prob.get_val("Cn_beta")[0]


def _coefficients_at(design, aero, x_cg, model):
    """The core's coefficients of a design (the build-up's CD0), alpha_0 in deg."""
    geo = planform_properties(design["taper"], design["sweep_le"], design["control_fraction"],
                              PlanformOptions(**COARSE))
    cd0 = profile_drag(design["taper"], design["sweep_le"], PlanformOptions(**COARSE))["CD0"]
    k = flat_model_coefficients(aero, design["control_fraction"], geo.elevon_x_centroid,
                                geo.elevon_y_centroid, x_cg, coefficient_model=model, cd0=cd0)
    return dict(k, alpha_0=np.degrees(k["alpha_0"]))


@pytest.mark.parametrize("model", ["paper", "vlm"])
def test_moved_cg_equals_rerunning_the_lattice_there(model):
    """One CG: every output of the group follows the input x_cg, as a lattice run there."""
    prob = _aero_group(coefficient_model=model, **COARSE)
    design = dict(NAMED_DESIGNS["default"], sweep_le=30.0)
    set_design(prob, design)
    prob.run_model()
    at_rule = {name: prob.get_val(name)[0] for name in list(VLM_OUTPUTS) + K_NAMES
               + ["S", "MAC"]}
    for x_cg in (0.10, 0.16):
        prob.set_val("x_cg", x_cg * 100.0, units="cm")
        prob.run_model()
        rerun = analyze_design(**design, **COARSE, x_cg=x_cg)
        assert rerun["x_ref"] == x_cg
        for name in VLM_OUTPUTS:
            assert prob.get_val(name)[0] == pytest.approx(rerun[name], rel=1e-12,
                                                          abs=1e-15), name
        k = _coefficients_at(design, rerun, x_cg, model)
        for name in K_NAMES:
            assert prob.get_val(name)[0] == pytest.approx(k[name], rel=1e-12), name
        # the pitch stiffness moves with the normal force: exact transfer
        dx = x_cg - 0.13
        assert prob.get_val("Cm_alpha")[0] == pytest.approx(
            at_rule["Cm_alpha"] + dx * at_rule["CN_alpha"] / at_rule["MAC"], rel=1e-10)
        # lift, drag and the body-axis rolling moments do not depend on the CG
        for name in ("CL", "CDi", "CL_alpha", "Cl_da_body", "kL", "kD", "k_l"):
            assert prob.get_val(name)[0] == pytest.approx(at_rule[name], rel=1e-12), name
        # the pitch torque does: the paper's lever arm shrinks as the CG moves aft,
        # the lattice's elevon moment about the CG likewise
        q = 0.5 * 1.225 * at_rule["S"]
        if model == "paper":
            assert prob.get_val("k_m")[0] - at_rule["k_m"] == pytest.approx(
                -q * dx * design["control_fraction"] * at_rule["CL_alpha"], rel=1e-10)
        assert (prob.get_val("k_m")[0] - at_rule["k_m"]) * dx < 0
        assert (prob.get_val("static_margin")[0] - at_rule["static_margin"]) * dx < 0
    # an aft CG destabilizes: far enough aft the design is unstable in pitch
    prob.set_val("x_cg", 0.2)
    prob.run_model()
    assert prob.get_val("Cm_alpha")[0] > 0


def test_cg_partials_are_the_moment_transfer():
    """d/dx_cg of the totals: Cm_alpha by CN_alpha/MAC, Cn_beta by cos(a) CY_beta/b."""
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("aero", uas.AeroGroup(**COARSE), promotes=["*"])
    prob.setup(force_alloc_complex=True)
    prob.run_model()
    of = ["Cm_alpha", "Cn_beta", "Cm", "k_m", "x_np", "CL"]
    tot = prob.compute_totals(of=of, wrt=["x_cg"], return_format="flat_dict")
    val = {name: prob.get_val(name)[0] for name in ("CN_alpha", "MAC", "CY_beta", "b", "S",
                                                    "CL_alpha", "CL", "CD_near")}
    cos_a, sin_a = np.cos(np.radians(6.0)), np.sin(np.radians(6.0))
    assert tot["Cm_alpha", "x_cg"][0, 0] == pytest.approx(val["CN_alpha"] / val["MAC"],
                                                          rel=1e-9)
    assert tot["Cn_beta", "x_cg"][0, 0] == pytest.approx(cos_a * val["CY_beta"] / val["b"],
                                                         rel=1e-9)
    # Cm moves with the normal force CN = CL cos(a) + CD sin(a)
    cn = val["CL"] * cos_a + val["CD_near"] * sin_a
    assert tot["Cm", "x_cg"][0, 0] == pytest.approx(cn / val["MAC"], rel=1e-9)
    q = 0.5 * 1.225 * val["S"]
    assert tot["k_m", "x_cg"][0, 0] == pytest.approx(-q * 0.7 * val["CL_alpha"], rel=1e-9)
    assert tot["CL", "x_cg"][0, 0] == 0.0
    # and the whole chain's totals against finite differences
    check_totals(prob, of=of, wrt=["x_cg"], rtol=1e-6, atol=1e-9)


def test_cg_is_an_input_not_an_option():
    for cls in (uas.AeroGroup, uas.VortexLatticeComp, uas.AeroCoefficientsComp):
        with pytest.raises(ValueError, match=r"x_cg is an input \[m\].*prob.set_val\('x_cg'"):
            cls(x_cg=0.15)


def test_inputs_and_outputs_take_units():
    """Angles in rad and the CG in cm give the numbers of deg and m; outputs convert."""
    prob = _aero_group(**COARSE)
    design = dict(NAMED_DESIGNS["default"], sweep_le=33.0, twist_tip=-2.0)
    ref = analyze_design(**design, **COARSE, x_cg=0.16)
    prob.set_val("taper", design["taper"])
    prob.set_val("control_fraction", design["control_fraction"])
    prob.set_val("sweep_le", np.radians(33.0), units="rad")
    prob.set_val("twist_tip", np.radians(-2.0), units="rad")
    prob.set_val("x_cg", 16.0, units="cm")
    prob.run_model()
    assert prob.get_val("sweep_le", units="deg")[0] == pytest.approx(33.0, rel=1e-14)
    for name in VLM_OUTPUTS:
        assert prob.get_val(name)[0] == pytest.approx(ref[name], rel=1e-12, abs=1e-15), name
    k = _coefficients_at(design, ref, 0.16, "paper")
    for name in K_NAMES:
        assert prob.get_val(name)[0] == pytest.approx(k[name], rel=1e-12), name
    # outputs read in other units are converted
    assert prob.get_val("kL", units="g/m")[0] == pytest.approx(1e3 * k["kL"], rel=1e-12)
    assert prob.get_val("k_m", units="g")[0] == pytest.approx(1e3 * k["k_m"], rel=1e-12)
    assert prob.get_val("Cm_alpha", units="1/deg")[0] == pytest.approx(
        ref["Cm_alpha"] * np.pi / 180.0, rel=1e-12)
    assert prob.get_val("x_np", units="mm")[0] == pytest.approx(1e3 * ref["x_np"], rel=1e-12)
    assert prob.get_val("S", units="cm**2")[0] == pytest.approx(1e4 * ref["S"], rel=1e-12)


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
    # the paper's approximation overstates roll authority many times over
    # (docs/departures.md section 4)
    paper = _aero_group(**COARSE)
    paper.run_model()
    assert paper.get_val("k_l")[0] / prob.get_val("k_l")[0] > 5


def test_avl_backend_totals_on_a_bound():
    """Its central differences stay inside the bound tolerance: they evaluate with taper
    and elevon on their upper bounds, and d/dx_cg is AVL's own moment transfer."""
    probs = {}
    for backend in ("avl", "builtin"):
        prob = om.Problem(reports=False)
        prob.model.add_subsystem("aero", uas.AeroGroup(backend=backend, **COARSE),
                                 promotes=["*"])
        prob.setup()
        set_design(prob, ON_BOUNDS[0])
        prob.run_model()
        probs[backend] = prob, prob.compute_totals(
            of=["Cm_alpha", "Cn_beta"], wrt=["taper", "sweep_le", "x_cg"],
            return_format="flat_dict")
    prob, avl = probs["avl"]
    assert avl["Cm_alpha", "x_cg"][0, 0] == pytest.approx(
        prob.get_val("CN_alpha")[0] / prob.get_val("MAC")[0], rel=1e-6)
    _, ours = probs["builtin"]
    for key in (("Cm_alpha", "taper"), ("Cm_alpha", "sweep_le"), ("Cn_beta", "x_cg")):
        assert avl[key][0, 0] == pytest.approx(ours[key][0, 0], rel=0.05), key


@pytest.mark.parametrize("f_c, inwards", [(1.0, -1), (0.0, 1), (0.5, 0)])
def test_avl_backend_control_fraction_derivative_steps_into_the_range(f_c, inwards):
    """One-sided into [0, 1] on a bound (a central difference would halve it: past a bound
    the elevon stays where the bound puts it), central inside."""
    from uas_codesign_mdao.aero.avl_backend import solve_avl
    from uas_codesign_mdao.components.vlm import _AVL_STEPS

    prob = om.Problem(reports=False)
    prob.model.add_subsystem("v", uas.VortexLatticeComp(backend="avl", **COARSE),
                             promotes=["*"])
    prob.setup()
    prob.set_val("control_fraction", f_c)
    prob.run_model()
    J = prob.compute_totals(["Cm_de", "CL_de"], ["control_fraction"])
    h = _AVL_STEPS["control_fraction"]
    a, b = {-1: (f_c - h, f_c), 1: (f_c, f_c + h), 0: (f_c - h, f_c + h)}[inwards]
    design = {n: prob.get_val(n, units=u)[0] for n, u in DESIGN_UNITS.items()
              if n != "control_fraction"}
    opts = uas.PlanformOptions(x_cg=prob.get_val("x_cg")[0], **{
        k: v for k, v in COARSE.items() if k in ("num_chordwise", "num_spanwise")})
    lo, hi = (solve_avl(**design, control_fraction=x, options=opts) for x in (a, b))
    for name in ("Cm_de", "CL_de"):
        expected = (hi[name] - lo[name]) / (b - a)
        assert J[name, "control_fraction"][0, 0] == pytest.approx(expected, rel=1e-9), name
        assert expected != 0.0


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
    prob.set_val("taper", 0.47)
    prob.set_val("x_cg", np.nan)
    with pytest.raises(ValueError, match=r"x_cg must be a finite number \[m\]; got nan"):
        prob.run_model()


def _bound_problem(design):
    """AeroGroup with the four design variables, on ``design`` (bounds active)."""
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("aero", uas.AeroGroup(**COARSE), promotes=["*"])
    for name, units in DESIGN_UNITS.items():
        low, high = DESIGN_BOUNDS[name]
        prob.model.add_design_var(name, lower=low, upper=high, units=units)
    prob.model.add_objective("kD")
    prob.model.add_constraint("Cm_alpha", upper=0.0)
    prob.model.add_constraint("Cn_beta", lower=0.0)
    # every output that depends on the elevon's extent
    for name in ("k_l", "k_m", "k_n", "Cm_de", "Cl_da", "Cn_da_body"):
        prob.model.add_constraint(name, lower=-10.0)
    prob.setup(force_alloc_complex=True)
    set_design(prob, design)
    prob.run_model()
    return prob


#: every design variable on a bound: upper taper, sweep, elevon; lower ones; the twist
#: on the paper's box (-5 deg, past which a warning would be given)
ON_BOUNDS = [dict(taper=1.0, sweep_le=45.0, twist_tip=-5.0, control_fraction=1.0),
             dict(taper=0.05, sweep_le=0.0, twist_tip=5.0, control_fraction=0.0)]


@pytest.mark.parametrize("design", ON_BOUNDS, ids=["upper", "lower"])
@pytest.mark.parametrize("method", ["fd", "cs"])
def test_check_totals_with_every_design_variable_on_a_bound(design, method):
    """On a bound the derivatives are the one-sided ones into the feasible range: finite
    differences stepping inwards (backward on the upper bounds, forward on the lower ones)
    match the analytic (complex-step partials) totals, and the model is left as it was."""
    prob = _bound_problem(design)
    before = {name: prob.get_val(name).copy() for name in ("kD", "Cm_de", "k_m")}
    inwards = {} if method == "cs" else dict(
        form="backward" if design["control_fraction"] == 1.0 else "forward")
    with warnings.catch_warnings():
        warnings.simplefilter("error", DesignOutOfBoundsWarning)
        # differences of step 1e-6 carry a truncation error ~ 1e-6 |f''|
        data = check_totals(prob, method=method, rtol=2e-4 if method == "fd" else 1e-9,
                            atol=1e-8, **inwards)
    # the checks are not trivially zero: the elevon derivatives move with f_C, on both
    # bounds (on the upper one, forward differences would step past it, where the elevon
    # covers the whole outer wing whatever f_C, and find zero)
    assert abs(data["Cm_de", "control_fraction"]["J_fwd"][0, 0]) > 1e-3
    assert abs(data["k_m", "control_fraction"]["J_fwd"][0, 0]) > 1e-3
    for name, units in DESIGN_UNITS.items():
        assert prob.get_val(name, units=units)[0] == design[name]
    prob.run_model()
    for name, value in before.items():
        assert prob.get_val(name) == pytest.approx(value, rel=1e-14)


def test_a_bad_value_leaves_nothing_behind():
    """After an out-of-range value raises, the next valid design gives a fresh run's numbers."""
    prob = _aero_group(**COARSE)
    prob.set_val("taper", 1.5)
    with pytest.raises(ValueError, match=r"taper must lie in \[0\.05, 1\.0\]; got 1\.5"):
        prob.run_model()
    prob.set_val("control_fraction", -0.2)
    prob.set_val("taper", 0.9)
    with pytest.raises(ValueError, match=r"control_fraction must lie in \[0\.0, 1\.0\]; got -0\.2"):
        prob.run_model()
    prob.set_val("control_fraction", 0.4)
    prob.run_model()
    fresh = _aero_group(**COARSE)
    fresh.set_val("taper", 0.9)
    fresh.set_val("control_fraction", 0.4)
    fresh.run_model()
    for name in list(VLM_OUTPUTS) + K_NAMES + ["S", "elevon_x_centroid"]:
        assert prob.get_val(name)[0] == fresh.get_val(name)[0], name
    ref = analyze_design(**dict(NAMED_DESIGNS["default"], taper=0.9, control_fraction=0.4),
                         **COARSE)
    assert prob.get_val("Cm_de")[0] == pytest.approx(ref["Cm_de"], rel=1e-12)


@pytest.mark.parametrize("level", ["totals", "partials"])
def test_a_finite_difference_step_past_the_tolerance_says_so_and_restores(level):
    """The step raises with the reason; the model keeps its design and its outputs, and
    the next run needs no resetting."""
    prob = _bound_problem(ON_BOUNDS[0])
    before = {name: prob.get_val(name).copy() for name in ("taper", "kD", "Cm_alpha")}
    message = (r"taper must lie in \[0\.05, 1\.0\]; got 1\.01 "
               r"\(a finite-difference step past the bound")
    message += r".*the model keeps the design it had before the step"
    with restoring_failed_steps(), pytest.raises(ValueError, match=message):
        if level == "totals":
            prob.check_totals(of=["kD"], wrt=["taper"], method="fd", step=1e-2,
                              out_stream=None)
        else:
            prob.check_partials(includes=["*geometry*"], method="fd", step=1e-2,
                                out_stream=None)
    for name, value in before.items():
        assert prob.get_val(name)[0] == value[0], name
    assert prob.get_val("aero.geometry.taper", from_src=False)[0] == 1.0
    prob.run_model()
    assert prob.get_val("kD")[0] == pytest.approx(
        _bound_problem(ON_BOUNDS[0]).get_val("kD")[0], rel=1e-14)
    # the model's own derivatives again (not the failed check's finite differences),
    # and a backward step of the same size is inside the bounds and works
    fresh = _bound_problem(ON_BOUNDS[0]).compute_totals(of=["kD"], wrt=["taper"])
    assert prob.compute_totals(of=["kD"], wrt=["taper"])["kD", "taper"][0, 0] == (
        pytest.approx(fresh["kD", "taper"][0, 0], rel=1e-12))
    data = prob.check_totals(of=["kD"], wrt=["taper"], method="fd", form="backward",
                             step=1e-2, out_stream=None)
    assert data["kD", "taper"]["J_fd"][0, 0] == pytest.approx(
        fresh["kD", "taper"][0, 0], rel=0.05)


def test_without_the_restore_the_step_error_says_how_to_keep_the_design():
    prob = _bound_problem(ON_BOUNDS[0])
    with pytest.raises(ValueError, match=r"OpenMDAO leaves the stepped value in the model: "
                                         r"run inside uas_codesign_mdao\.api\."
                                         r"restoring_failed_steps\(\)"):
        prob.check_partials(includes=["*geometry*"], method="fd", step=1e-2,
                            out_stream=None)
