"""Options and the problem's layout are checked at final_setup, before anything runs.

Each bad option raises at ``prob.final_setup()`` (OpenMDAO's ``Driver._setup_driver``)
with a message naming the option and what is allowed; nothing is evaluated and no
ledger is written. The run checks again (options may change after final_setup).
"""

import numpy as np
import openmdao.api as om
import pytest

from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.layout import ProblemLayout, feasible


class Counting(om.ExplicitComponent):
    """f1 = x^2, f2 = (x - 2)^2, h = x, y = 2 x; counts its evaluations."""

    def setup(self):
        self.add_input("x", 0.0)
        self.add_input("guess", 0.0)
        for name in ("f1", "f2", "h", "y"):
            self.add_output(name, 0.0)
        self.evaluations = 0

    def compute(self, inputs, outputs):
        self.evaluations += 1
        x = inputs["x"]
        outputs["f1"], outputs["f2"] = x ** 2, (x - 2.0) ** 2
        outputs["h"], outputs["y"] = x, 2.0 * x


def _problem(tmp_path, dv=None, objectives=("f1", "f2"), constraint=None, **options):
    prob = om.Problem(reports=False)
    comp = prob.model.add_subsystem("c", Counting(), promotes=["*"])
    prob.model.add_design_var("x", **(dv or dict(lower=-1.0, upper=3.0)))
    for name in objectives:
        kwargs = {}
        if isinstance(name, tuple):
            name, kwargs = name
        prob.model.add_objective(name, **kwargs)
    if constraint is not None:
        prob.model.add_constraint("h", **constraint)
    options.setdefault("ledger_file", str(tmp_path / "ledger.jsonl"))
    prob.driver = MultiObjectiveBayesianDriver(**options)
    prob.setup()
    return prob, comp


BAD = [
    (dict(ref_point=[1.0, 2.0, 3.0]),
     r"ref_point needs 2 finite values \(one per objective entry: \['f1', 'f2'\]\) or None; "
     r"got \[1\.0, 2\.0, 3\.0\]"),
    (dict(ref_point=[1.0, np.inf]), r"ref_point needs 2 finite values .* got \[1\.0, inf\]"),
    (dict(ref_point="far"), r"ref_point needs 2 finite values .*got 'far'"),
    (dict(doe_points=[[5.0], [0.0], [1.0]]),
     r"doe_points lie outside the design variable bounds \(rows \[0\]; allowed: lower "
     r"\[-1\.\] to upper \[3\.\]\)"),
    (dict(doe_points=np.zeros((4, 2))),
     r"doe_points must hold at least 2 designs of 1 values; got shape \(4, 2\)"),
    (dict(doe_points={"y": [[0.0], [1.0]]}),
     r"doe_points lacks \['x'\] \(a dict needs every design variable: \['x'\]\)"),
    (dict(doe_points=[["a"], ["b"]]), r"doe_points must be numbers"),
    (dict(failure_exceptions=(ValueError, "oops")),
     r"failure_exceptions must hold exception classes \(subclasses of BaseException\); "
     r"got \(<class 'ValueError'>, 'oops'\)"),
    (dict(max_infill=0), r"max_infill \(the infill budget\) must be >= 1; got 0"),
    (dict(n_initial=2),
     r"the linear Kriging trend in 1 dimensions needs at least 3 initial designs; got 2 "
     r"\(n_initial or doe_points\)"),
    (dict(poly="quadratic", doe_points=[[0.0], [1.0], [2.0]]),
     r"the quadratic Kriging trend in 1 dimensions needs at least 4 initial designs; got 3"),
    (dict(warm_start={"guess": "nope"}),
     r"warm_start names 'nope', which is not a variable of the model \(output expected\)"),
    (dict(warm_start={"nope": "y"}),
     r"warm_start names 'nope', which is not a variable of the model \(input expected\)"),
    (dict(warm_start={"guess": 3}), r"warm_start maps input names to output names; got 3"),
]


@pytest.mark.parametrize("options, message", BAD)
def test_a_bad_option_fails_at_final_setup_naming_it(tmp_path, options, message):
    prob, comp = _problem(tmp_path, **options)
    with pytest.raises(ValueError, match=message):
        prob.final_setup()
    assert comp.evaluations == 0 and not (tmp_path / "ledger.jsonl").exists()


@pytest.mark.parametrize("problem, message", [
    (dict(dv=dict(lower=-1.0)),
     r"design variable 'x' needs finite lower and upper bounds; got lower=-1\.0, upper=None"),
    (dict(dv=dict(lower=2.0, upper=1.0)), r"design variable 'x' needs lower < upper"),
    (dict(objectives=("f1",)),
     r"needs two or more objectives \(entries of add_objective\); got \['f1'\]"),
    (dict(constraint=dict(equals=1.0)),
     r"equality constraint 'h' is not supported \(allowed: lower and/or upper bounds"),
    (dict(objectives=("f1", ("f2", dict(scaler=0.0)))),
     r"objective 'f2' needs a finite, non-zero scaler and a finite adder \(ref != ref0\); "
     r"got scaler \[0\.\]"),
    (dict(constraint=dict(upper=1.0, scaler=np.inf)),
     r"constraint 'h' needs a finite, non-zero scaler"),
])
def test_a_bad_layout_fails_at_final_setup_naming_it(tmp_path, problem, message):
    prob, comp = _problem(tmp_path, **problem)
    with pytest.raises(ValueError, match=message):
        prob.final_setup()
    assert comp.evaluations == 0 and not (tmp_path / "ledger.jsonl").exists()


def test_the_layout_is_public_after_final_setup(tmp_path):
    prob, comp = _problem(tmp_path, constraint=dict(lower=0.0, upper=2.5, scaler=-2.0),
                          objectives=("f1", ("f2", dict(scaler=-1.0, adder=3.0))))
    prob.final_setup()
    layout = prob.driver.layout
    assert comp.evaluations == 0
    assert layout.dim == 1 and layout.n_obj == 2 and layout.n_con == 2
    np.testing.assert_array_equal(layout.to_physical([[0.0], [0.25], [1.0]]).ravel(),
                                  [-1.0, 0.0, 3.0])
    np.testing.assert_array_equal(layout.to_unit([-1.0, 0.0, 3.0]), [0.0, 0.25, 1.0])
    assert layout.row_names() == ["f1", "f2", "h:upper", "h:lower"]
    # g = value - upper, lower - value; |scaler| keeps the feasible side
    F, G = layout.responses({"f1": np.array([1.0]), "f2": np.array([4.0])},
                            {"h": np.array([3.0])})
    np.testing.assert_array_equal(G, [0.5, -3.0])
    Fs, Gs = layout.scaled(F[None], G[None])
    np.testing.assert_array_equal(Fs, [[1.0, -7.0]])
    np.testing.assert_array_equal(Gs, [[1.0, -6.0]])
    np.testing.assert_array_equal(layout.unscaled_f(Fs), [F])
    assert layout.volume_scale() == 1.0
    assert prob.driver.budget == 6 + 100 + 5  # 11 d - 5 initial designs


def test_options_changed_after_final_setup_are_checked_and_used_by_the_run(tmp_path):
    prob, comp = _problem(tmp_path, max_infill=0)
    with pytest.raises(ValueError, match=r"max_infill"):
        prob.final_setup()
    driver = prob.driver
    driver.options.update(dict(max_infill=1, n_initial=4, n_validate=0))
    prob.final_setup()
    assert driver.budget == 4 + 1
    driver.options["n_initial"] = 5  # after final_setup: the run rebuilds the plan
    driver.run()
    assert [e["phase"] for e in driver.evaluations] == ["doe"] * 5 + ["infill"]
    assert comp.evaluations == 6
    # run() itself checks again: a bad option set after final_setup stops it at once
    driver.options["ref_point"] = [1.0]
    with pytest.raises(ValueError, match=r"ref_point needs 2 finite values"):
        driver.run()
    assert comp.evaluations == 6


def test_a_layout_of_vector_and_two_sided_constraints():
    layout = ProblemLayout(
        {"x": dict(size=2, lower=[0.0, -1.0], upper=[1.0, 1.0], units="m")},
        {"f": dict(size=2, total_scaler=None, total_adder=None),
         "h": dict(size=1, total_scaler=-2.0, total_adder=1.0)},
        {"g": dict(size=2, lower=[0.0, -1.0], upper=[1.0, 2.0], equals=None,
                   total_scaler=np.array([2.0, -4.0]), total_adder=None),
         "c": dict(size=1, lower=None, upper=0.5, equals=None, total_scaler=None,
                   total_adder=None)}, where="test")
    assert layout.row_names() == ["f[0]", "f[1]", "h", "g[0]:upper", "g[1]:upper",
                                  "g[0]:lower", "g[1]:lower", "c"]
    assert layout.n_obj == 3 and layout.n_con == 5
    np.testing.assert_array_equal(layout.con_scale, [2.0, 4.0, 2.0, 4.0, 1.0])
    np.testing.assert_array_equal(layout.response_scale(), [1.0, 1.0, 2.0, 2.0, 4.0, 2.0,
                                                            4.0, 1.0])
    F, G = layout.responses({"f": np.array([1.0, 2.0]), "h": np.array([3.0])},
                            {"g": np.array([0.5, 3.0]), "c": np.array([0.0])})
    np.testing.assert_array_equal(G, [-0.5, 1.0, -0.5, -4.0, -0.5])
    assert layout.volume_scale() == 2.0
    evaluations = [dict(x=np.array([0.5, 0.5]), F=F, G=G, success=True),
                   dict(x=np.array([0.0, 1.0]), F=F, G=np.minimum(G, 0.0), success=True),
                   dict(x=np.array([1.0, 0.0]), F=F * np.nan, G=G * np.nan, success=False)]
    X, Fa, Ga, ok = layout.arrays(evaluations, scaled=True)
    np.testing.assert_array_equal(feasible(Ga, ok), [False, True, False])
    np.testing.assert_array_equal(Fa[0], [1.0, 2.0, -8.0])
    np.testing.assert_array_equal(layout.split_x(layout.to_physical(X))["x"][2], [1.0, -1.0])
    assert layout.split_f(Fa)["h"].shape == (3, 1)
