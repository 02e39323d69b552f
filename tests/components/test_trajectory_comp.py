"""TrajectoryComp: outputs, units, failures as AnalysisError, NLP built once."""

import numpy as np
import openmdao.api as om
import pytest

import uas_codesign_mdao.api as uas
from uas_codesign_mdao.flight import get_optimizer
from uas_codesign_mdao.flight.trajectory import TrajectoryOptimizer

#: the default design's coefficients (alpha_0 in rad, the flight core's unit)
AERO = dict(kL=0.5178, kD=0.001909, k_l=0.1257, k_m=0.0855, k_n=0.00613, alpha_0=0.01548,
            kDi=0.528, suction=1.0)


def _problem(**kw):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("traj", uas.TrajectoryComp(**kw), promotes=["*"])
    prob.setup()
    for name, value in AERO.items():
        prob.set_val(name, value, units="rad" if name == "alpha_0" else None)
    return prob


def test_component_reports_the_optimum():
    prob = _problem(objective="effectiveness")
    prob.run_model()
    # an independent optimizer (not the cached one the component used, whose last
    # cold solve would be handed back as is)
    fresh = TrajectoryOptimizer(objective="effectiveness")
    ref = fresh.solve(AERO)
    assert ref is not prob.model.traj.last_result
    assert prob.get_val("success")[0] == 1.0
    assert prob.get_val("J_time", units="s")[0] == pytest.approx(ref.flight_time, rel=1e-9)
    assert prob.get_val("J_energy", units="N*s")[0] == pytest.approx(ref.J_energy, rel=1e-9)
    assert prob.get_val("max_alpha", units="rad")[0] == pytest.approx(ref.maxima["alpha"])
    assert prob.get_val("max_beta", units="deg")[0] <= 5.0 + 1e-6
    assert prob.get_val("max_thrust", units="N")[0] <= 25.0 + 1e-6
    # the NLP is built once per setting and process, not per component or compute
    comp = prob.model.traj
    assert comp.optimizer is get_optimizer(objective="effectiveness")


def test_inputs_take_units():
    """kL given in g/m (and k_m in g) is the same design as in kg/m: same optimum."""
    prob = _problem(objective="effectiveness")
    prob.run_model()
    in_si = prob.get_val("J_time", units="s")[0]
    prob.set_val("kL", AERO["kL"] * 1000.0, units="g/m")
    prob.set_val("k_m", AERO["k_m"] * 1000.0, units="g")
    prob.run_model()
    assert prob.get_val("kL", units="kg/m")[0] == pytest.approx(AERO["kL"], rel=1e-12)
    assert prob.get_val("J_time", units="s")[0] == pytest.approx(in_si, rel=1e-9)
    # and a value that is really different in kg/m changes the optimum (measured: twice
    # the zero-lift drag, 0.9 % faster: the fastest survey is held by the sideslip limit
    # and thrust >= 0 before its turns, where drag helps to slow down)
    prob.set_val("kD", AERO["kD"] * 2000.0, units="g/m")
    prob.run_model()
    assert abs(prob.get_val("J_time", units="s")[0] - in_si) > 1e-3


def test_failed_solve_raises_analysis_error():
    # a budget of 10 s bounds the fallback chain of this hopeless design (tens of seconds)
    prob = _problem(objective="effectiveness",
                    trajectory_options=dict(max_iter=100, time_budget=10.0))
    prob.set_val("kL", 0.02)
    prob.set_val("kD", 2.0)
    with pytest.raises(om.AnalysisError, match=r"effectiveness trajectory did not converge"):
        prob.run_model()
    prob.set_val("kD", -1.0)
    with pytest.raises(om.AnalysisError, match=r"coefficient kD must be positive"):
        prob.run_model()


def test_partials_are_never_a_silent_zero():
    """Totals through the nested optimization match re-solves done independently.

    objective_value is exact (post-optimality -lambda_p); J_time and J_energy come from
    the component's central differences. The reference: a fresh optimizer, central
    differences of solves warm-started from the unperturbed optimum.
    """
    prob = _problem(objective="effectiveness")
    prob.run_model()
    totals = prob.compute_totals(["objective_value", "J_time", "J_energy"],
                                 ["kL", "kD", "alpha_0"])
    fresh = TrajectoryOptimizer(objective="effectiveness")
    base = fresh.solve(AERO)
    for name in ("kL", "kD", "alpha_0"):
        h = 1e-3 * AERO[name]
        up = fresh.solve(dict(AERO, **{name: AERO[name] + h}), initial_guess=base)
        down = fresh.solve(dict(AERO, **{name: AERO[name] - h}), initial_guess=base)
        # alpha_0 is an input in deg, the core's in rad
        per_unit = np.pi / 180.0 if name == "alpha_0" else 1.0
        for out, attr in (("objective_value", "objective_value"), ("J_time", "flight_time"),
                          ("J_energy", "J_energy")):
            fd = (getattr(up, attr) - getattr(down, attr)) / (2 * h) * per_unit
            assert totals[out, name][0, 0] != 0.0
            assert totals[out, name][0, 0] == pytest.approx(fd, rel=0.02), (out, name)
    # (no sign is claimed: measured, more drag makes this survey faster, 57 s per kg/m,
    # as the aircraft cannot brake with thrust >= 0 before the sideslip-limited turns)
    # the unperturbed result is what the component reports after differentiating
    assert prob.model.traj.last_result.design_coefficients[0] == AERO["kL"]
