"""TrajectoryComp: outputs, units, failures as AnalysisError, NLP built once."""

import openmdao.api as om
import pytest

import uas_codesign_mdao.api as uas
from uas_codesign_mdao.flight import get_optimizer
from uas_codesign_mdao.flight.trajectory import TrajectoryOptimizer

AERO = dict(kL=0.5178, kD=0.02527, k_l=0.1257, k_m=0.0855, k_n=0.00613)


def _problem(**kw):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("traj", uas.TrajectoryComp(**kw), promotes=["*"])
    prob.setup()
    for name, value in AERO.items():
        prob.set_val(name, value)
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
    assert comp._optimizer is get_optimizer(objective="effectiveness")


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
    # and a value that is really different in kg/m changes the optimum
    prob.set_val("kL", AERO["kL"] * 1100.0, units="g/m")
    prob.run_model()
    assert prob.get_val("J_time", units="s")[0] < in_si - 1e-3


def test_failed_solve_raises_analysis_error():
    prob = _problem(objective="effectiveness", trajectory_options=dict(max_iter=100))
    prob.set_val("kL", 0.02)
    prob.set_val("kD", 2.0)
    with pytest.raises(om.AnalysisError, match=r"effectiveness trajectory did not converge"):
        prob.run_model()
    prob.set_val("kD", -1.0)
    with pytest.raises(om.AnalysisError, match=r"coefficient kD must be positive"):
        prob.run_model()


def test_no_partials_are_declared():
    prob = _problem(objective="effectiveness")
    assert not prob.model.traj._declared_partials_patterns
