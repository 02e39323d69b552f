"""OpenMDAO's driver scaling: a negative objective scaler maximizes, constraints keep their
declared feasible set whatever their scaler, and everything reported is in model units."""

import json

import numpy as np
import openmdao.api as om
import pytest

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.ledger import LedgerError, read_ledger


def _sweep_hv(P, ref):
    """Independent 2-D hypervolume of minimization points P (n, 2): sorted rectangles."""
    P = P[np.all(P < ref, axis=1)]
    P = P[np.argsort(P[:, 0])]
    hv, best = 0.0, ref[1]
    for (a, b), a_next in zip(P, np.append(P[1:, 0], ref[0])):
        best = min(best, b)
        hv += (a_next - a) * (ref[1] - best)
    return hv


#: for the tests of bookkeeping, not of search quality: a short front search and the
#: paper's kernel alone ("auto", the default, fits three per response)
QUICK = dict(front_generations=5, corr="matern52")


def _problem(tmp_path, h1_scaler=-1.0, **options):
    """Maximize h1 = -(x1^2 + x2^2) (scaler -1), minimize f2 = (x1 - 2)^2 + x2^2 (ref/ref0),
    subject to c = x1 >= 0.5 (scaler -2, adder 1) and s = x1 + x2 <= 2.5 (ref -5, ref0 1).

    Pareto set: x2 = 0, 0.5 <= x1 <= 2; front h1 = -t^2, f2 = (2 - t)^2.
    """
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", om.ExecComp(["h1 = -(x[0]**2 + x[1]**2)",
                                               "f2 = (x[0] - 2)**2 + x[1]**2",
                                               "c = x[0]", "s = x[0] + x[1]"],
                                              x=np.zeros(2)), promotes=["*"])
    prob.model.add_design_var("x", lower=[-1.0, -1.5], upper=[3.0, 1.5])
    prob.model.add_objective("h1", scaler=h1_scaler)
    prob.model.add_objective("f2", ref=10.0, ref0=2.0)
    prob.model.add_constraint("c", lower=0.5, scaler=-2.0, adder=1.0)
    prob.model.add_constraint("s", upper=2.5, ref=-5.0, ref0=1.0)
    options.setdefault("ledger_file", str(tmp_path / "ledger.jsonl"))
    prob.driver = MultiObjectiveBayesianDriver(**options)
    prob.setup()
    return prob


def _to_min(F):
    """Model-unit (h1, f2) to the minimization coordinates (-h1, f2)."""
    return np.column_stack([-F[:, 0], F[:, 1]])


T = np.linspace(0.5, 2.0, 20001)
TRUE_FRONT = np.column_stack([-T ** 2, (2.0 - T) ** 2])  # (h1, f2)


def _distance_to_front(F):
    return np.min(np.linalg.norm(F[:, None, :] - TRUE_FRONT[None], axis=2), axis=1)


def test_a_maximized_objective_finds_the_known_front_and_reports_model_units(tmp_path):
    ref = np.array([-5.0, 3.0])  # model units: below the front in h1, above it in f2
    prob = _problem(tmp_path, max_infill=14, seed=3, ref_point=ref, n_validate=3,
                    front_generations=40)
    assert prob.run_driver().success
    d = prob.driver
    X, F = d.pareto["X"]["x"], np.column_stack([d.pareto["F"]["h1"], d.pareto["F"]["f2"]])
    np.testing.assert_array_equal(d.ref_point, ref)
    # feasible in the declared sense: x1 >= 0.5 (negative scaler), x1 + x2 <= 2.5
    assert np.all(X[:, 0] >= 0.5 - 1e-12) and np.all(X.sum(axis=1) <= 2.5 + 1e-12)
    # the reported values are the model's, in model units
    np.testing.assert_allclose(F[:, 0], -(X ** 2).sum(axis=1), rtol=1e-12)
    np.testing.assert_allclose(F[:, 1], (X[:, 0] - 2.0) ** 2 + X[:, 1] ** 2, rtol=1e-12)
    # on the known front, spread along it
    assert len(F) >= 5
    # (after 14 infills a non-dominated design or two may still lie a little off it)
    distance = _distance_to_front(F)
    assert np.quantile(distance, 0.8) < 0.01 and np.max(distance) < 0.1, distance
    exact = _sweep_hv(_to_min(TRUE_FRONT), _to_min(ref[None])[0])
    found = _sweep_hv(_to_min(F), _to_min(ref[None])[0])
    assert found >= 0.95 * exact, (found, exact)
    # hypervolume history: the evaluated front's, in model units, computed independently
    assert d.hv_history[-1] == pytest.approx(found, rel=1e-12)
    for k in (0, 5):  # after the DoE and after five infills
        ev = d.evaluations[:17 + k]
        Fk = np.array([e["F"] for e in ev])
        Xk = np.array([d.layout.to_physical(e["x"]) for e in ev])
        feasible = (Xk[:, 0] >= 0.5) & (Xk.sum(axis=1) <= 2.5)
        assert d.hv_history[k] == pytest.approx(
            _sweep_hv(_to_min(Fk[feasible]), _to_min(ref[None])[0]), rel=1e-12)
    # constraints as g <= 0 in model units: 0.5 - x1 and x1 + x2 - 2.5
    for e in d.evaluations:
        x = d.layout.to_physical(e["x"])
        np.testing.assert_allclose(e["G"], [0.5 - x[0], x.sum() - 2.5], rtol=0, atol=1e-15)
    # predicted front: model units, near the true one; validations evaluated there
    P = np.column_stack([d.predicted_front["F"]["h1"], d.predicted_front["F"]["f2"]])
    assert np.all(P[:, 0] < 0) and np.median(_distance_to_front(P)) < 0.1
    v = d.validated_front
    assert len(v["index"]) == 3 and np.sum(v["feasible"]) >= 2
    np.testing.assert_array_equal(v["F"]["h1"][:, 0],
                                  [d.evaluations[i]["F"][0] for i in v["index"]])
    # the ledger holds the model units as well
    done = read_ledger(tmp_path / "ledger.jsonl").done.values()
    for rec in done:
        np.testing.assert_array_equal(rec["F"], d.evaluations[rec["index"]]["F"])


def test_the_derived_reference_point_is_the_doe_worst_in_the_sense_optimized(tmp_path):
    prob = _problem(tmp_path, max_infill=1, seed=4, n_validate=0, **QUICK)
    prob.run_driver()
    d = prob.driver
    doe = [e for e in d.evaluations if e["phase"] == "doe"]
    X = np.array([d.layout.to_physical(e["x"]) for e in doe])
    h1 = -(X ** 2).sum(axis=1)
    f2 = (X[:, 0] - 2.0) ** 2 + X[:, 1] ** 2
    feasible = (X[:, 0] >= 0.5) & (X.sum(axis=1) <= 2.5)
    assert 0 < feasible.sum() < len(doe)
    h1, f2 = h1[feasible], f2[feasible]
    # h1 is maximized: its worst is its smallest value, the reference lies below
    expected = [h1.min() - 0.1 * (h1.max() - h1.min()), f2.max() + 0.1 * (f2.max() - f2.min())]
    np.testing.assert_allclose(d.ref_point, expected, rtol=1e-12)
    hv = _sweep_hv(_to_min(np.column_stack([h1, f2])), _to_min(np.array([expected]))[0])
    assert d.hv_history[0] == pytest.approx(hv, rel=1e-12)


def test_a_resume_with_other_scaling_is_refused(tmp_path):
    prob = _problem(tmp_path, max_infill=1, seed=4, n_validate=0, **QUICK)
    prob.run_driver()
    ledger = tmp_path / "ledger.jsonl"
    # the same problem with h1 minimized now
    other = _problem(tmp_path, h1_scaler=None, max_infill=1, seed=4, n_validate=0,
                     **QUICK, ledger_file=None, restart_from=str(ledger))
    with pytest.raises(LedgerError, match=r"differs in: scaling"):
        other.run_driver()
    # a ledger from before scaling was honoured (no scaling in its signature) is refused
    lines = ledger.read_text().splitlines()
    header = json.loads(lines[0])
    del header["signature"]["scaling"]
    ledger.write_text("\n".join([json.dumps(header)] + lines[1:]) + "\n")
    again = _problem(tmp_path, max_infill=1, seed=4, n_validate=0, **QUICK,
                     ledger_file=None, restart_from=str(ledger))
    with pytest.raises(LedgerError, match=r"differs in: scaling"):
        again.run_driver()


class _Doubling(om.Autoscaler):
    """Scales objectives twice as much as declared."""

    def apply_objective_scaling(self, vec):
        super().apply_objective_scaling(vec)
        for name in vec:
            vec[name] *= 2.0


def test_a_scaling_other_than_the_declared_one_stops_the_run(tmp_path):
    prob = _problem(tmp_path, max_infill=1, n_validate=0, corr=QUICK["corr"])
    prob.driver.autoscaler = _Doubling()
    prob.setup()
    with pytest.raises(RuntimeError, match=r"driver-scaled value of 'h1' is .* not \(value "
                                           r"\+ adder\) \* scaler .*an autoscaler"):
        prob.run_driver()


@pytest.mark.parametrize("kind, message", [
    ("objective", r"objective 'f2' needs a finite, non-zero scaler"),
    ("constraint", r"constraint 'f2' needs a finite, non-zero scaler"),
])
def test_a_scaler_that_cannot_be_undone_is_a_clear_error(tmp_path, kind, message):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", om.ExecComp(["f1 = x**2", "f2 = (x - 2)**2", "f3 = x"]),
                             promotes=["*"])
    prob.model.add_design_var("x", lower=-1.0, upper=3.0)
    prob.model.add_objective("f1")
    if kind == "objective":
        prob.model.add_objective("f2", scaler=0.0)
    else:
        prob.model.add_objective("f3")
        prob.model.add_constraint("f2", upper=1.0, scaler=0.0)
    prob.driver = MultiObjectiveBayesianDriver(ledger_file=str(tmp_path / "l.jsonl"))
    prob.setup()
    with pytest.raises(ValueError, match=message):
        prob.final_setup()
