"""The structured Jacobian and Hessian equal CasADi's AD of the inlined NLP."""

import casadi as ca
import numpy as np
import pytest

from uas_codesign_mdao.flight import flatness
from uas_codesign_mdao.flight.mission import load_mission
from uas_codesign_mdao.flight.trajectory import TrajectoryOptimizer

# with a zero-lift angle, so that its terms of the flat map are differentiated too
AERO = np.array([0.5178, 0.02527, 0.1257, 0.0855, 0.00613, 0.0154, 0.528, 0.0])


def _rugged_mission():
    """The survey with a ridge, a target with a radius and no end-speed equality."""
    m = load_mission(None)
    data = {
        "inlet": list(m.inlet), "outlet": list(m.outlet),
        "targets": [{"position": list(t.position)} for t in m.targets],
        "altitude": {"min": 1.0, "max": 50.0},
        "terrain": {"clearance": 1.0, "ridges": [
            {"start": [-50.0, 50.0], "end": [50.0, 50.0], "height": 2.0, "width": 5.0}]},
    }
    data["targets"][1]["radius"] = 3.0
    return data


def _compare(opt, seed=0):
    """Our derivatives and CasADi's at a perturbed guess with random multipliers."""
    reference = ca.nlpsol("reference", "ipopt", opt.nlp.problem, {"print_time": False})
    data = opt.problem_data(AERO, opt.initial_guess(AERO))
    rng = np.random.default_rng(seed)
    x0 = np.asarray(data["x0"]).ravel()
    x = x0 * (1.0 + 0.01 * rng.standard_normal(x0.size))
    lam_g = rng.standard_normal(opt.nlp.g_lb.size)
    args = {"jac_g": (x, data["p"]), "hess_lag": (x, data["p"], 0.7, lam_g)}
    names = {"jac_g": "nlp_jac_g", "hess_lag": "nlp_hess_l"}
    for option, call in args.items():
        ours = opt.nlp.options[option](*call)
        theirs = reference.get_function(names[option])(*call)
        ours = ours[-1] if isinstance(ours, tuple) else ours
        theirs = theirs[-1] if isinstance(theirs, tuple) else theirs
        a, b = np.array(ca.densify(ours)), np.array(ca.densify(theirs))
        assert np.max(np.abs(b)) > 1.0  # a real comparison, not of zeros
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * np.max(np.abs(b)),
                                   err_msg=option)
        if option == "jac_g":
            np.testing.assert_allclose(np.array(ours_g := opt.nlp.options[option](*call)[0]),
                                       np.array(reference.get_function(names[option])(
                                           *call)[0]), atol=1e-12)
            assert ours_g.shape[0] == opt.nlp.g_lb.size
        else:
            assert np.allclose(a, np.triu(a))  # IPOPT takes the upper triangle


@pytest.mark.parametrize("objective", ["efficiency", "effectiveness"])
def test_structured_derivatives_equal_casadis_on_the_survey(objective):
    # the structure is the grid's at any size; 51 points keep CasADi's reference quick
    _compare(TrajectoryOptimizer(objective=objective, num_points=51))


def test_structured_derivatives_equal_casadis_with_leading_edge_suction():
    global AERO
    saved, AERO = AERO, np.concatenate([AERO[:7], [0.7]])  # part tilt, part polar
    try:
        _compare(TrajectoryOptimizer(objective="efficiency", num_points=41), seed=3)
    finally:
        AERO = saved


def test_structured_derivatives_equal_casadis_with_terrain_radius_and_free_ends():
    opt = TrajectoryOptimizer(mission=_rugged_mission(), objective="efficiency",
                              level_ends=False, num_points=41)
    assert "terrain" in set(opt.nlp.names) and "target" in set(opt.nlp.names)
    _compare(opt, seed=1)


def test_without_a_compiler_the_blocks_are_interpreted(monkeypatch):
    monkeypatch.setenv("UAS_CODESIGN_NO_COMPILE", "1")
    f = flatness.flat_map()
    assert flatness.compiled(f) is f
    _compare(TrajectoryOptimizer(objective="effectiveness", num_points=31), seed=2)


def test_both_derivative_modes_reach_the_same_optimum():
    k = dict(kL=0.49, kD=2.66e-4, k_l=4.29e-2, k_m=1.46e-2, k_n=2.3e-3)
    ours = TrajectoryOptimizer(objective="effectiveness").solve(k)
    theirs = TrajectoryOptimizer(objective="effectiveness", derivatives="casadi").solve(k)
    assert ours.success and theirs.success
    assert ours.objective_value == pytest.approx(theirs.objective_value, rel=1e-6)
    assert ours.iterations == theirs.iterations
    with pytest.raises(ValueError, match=r"derivatives must be one of"):
        TrajectoryOptimizer(derivatives="finite-difference")
